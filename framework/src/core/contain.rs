//! A task file's preprocessor directives kept to the task file. The student's
//! `tasks.glsl` is spliced in before the scaffold's and the probes' code, so a
//! macro it leaves defined would rewrite what follows: `#define refract(I, N,
//! eta) …` would make a probe that compares the student's `bec_refract` with
//! GLSL's `refract` compare the student's code with itself. After the file,
//! every macro it defined is undefined again; it may not undefine or redefine a
//! macro of the code around it, nor close or leave open a conditional that is
//! not its own. What the file does to its own code is its own business.

use std::collections::BTreeSet;
use std::path::PathBuf;

/// One preprocessor directive: its name (`define`), its first word (the
/// macro's name, up to a `(`), and where it is (source-string number, line).
#[derive(Debug, PartialEq)]
#[doc(hidden)]
pub struct Directive {
    pub name: String,
    pub word: String,
    pub at: (usize, usize),
}

/// The directives of `text` as the preprocessor sees them: lines ending in a
/// backslash joined first, then comments removed; `#line a b` sets where the
/// next line is (the preprocessor's own markers say which file a line is of).
#[doc(hidden)]
pub fn directives(text: &str) -> Vec<Directive> {
    // Logical lines, each with how many physical lines it spans.
    let mut logical: Vec<(String, usize)> = vec![];
    let mut open: Option<(String, usize)> = None;
    for line in text.split('\n') {
        let (mut text, mut span) = open.take().unwrap_or_default();
        text.push_str(line);
        span += 1;
        if text.ends_with('\\') {
            text.pop();
            open = Some((text, span));
        } else {
            logical.push((text, span));
        }
    }
    logical.extend(open);
    let joined: Vec<&str> = logical.iter().map(|(l, _)| l.as_str()).collect();
    let cleaned = strip_comments(&joined.join("\n"));
    let (mut file, mut line) = (0, 1);
    let mut out = vec![];
    for (text, (_, span)) in cleaned.split('\n').zip(&logical) {
        let directive = text.trim_start().strip_prefix('#').map(str::trim_start);
        let Some(rest) = directive else {
            line += span;
            continue;
        };
        let name: String = rest
            .chars()
            .take_while(char::is_ascii_alphanumeric)
            .collect();
        let word: String = rest[name.len()..]
            .trim_start()
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        if name == "line" {
            let mut n = rest[4..].split_whitespace().map(str::parse::<usize>);
            if let Some(Ok(a)) = n.next() {
                line = a;
                file = n.next().and_then(|f| f.ok()).unwrap_or(file);
                continue;
            }
        }
        out.push(Directive {
            name,
            word,
            at: (file, line),
        });
        line += span;
    }
    out
}

/// `text` with its comments replaced by spaces (the newlines kept).
fn strip_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, chars.peek()) {
            ('/', Some('/')) => {
                while chars.peek().is_some_and(|c| *c != '\n') {
                    chars.next();
                }
                out.push(' ');
            }
            ('/', Some('*')) => {
                chars.next();
                let mut last = ' ';
                for c in chars.by_ref() {
                    if c == '\n' {
                        out.push('\n');
                    }
                    if last == '*' && c == '/' {
                        break;
                    }
                    last = c;
                }
                out.push(' ');
            }
            _ => out.push(c),
        }
    }
    out
}

/// The macros defined at the end of `text`.
fn defined(text: &str) -> BTreeSet<String> {
    let mut set = BTreeSet::new();
    for d in directives(text) {
        match d.name.as_str() {
            "define" => set.insert(d.word),
            "undef" => set.remove(&d.word),
            _ => false,
        };
    }
    set
}

/// Checks the task file's text `region` (its includes expanded) against the
/// code before it, `before`, and returns the lines that undefine its macros
/// again; an error names the file and line of the directive it refuses.
pub fn contain(before: &str, region: &str, files: &[PathBuf]) -> Result<String, String> {
    let outer = defined(before);
    let (mut own, mut ever) = (BTreeSet::new(), BTreeSet::new());
    let mut depth = 0usize;
    for d in directives(region) {
        let refuse = |why: String| -> Result<String, String> {
            let file = files
                .get(d.at.0)
                .map_or_else(String::new, |f| crate::assets::display(f));
            Err(format!(
                "{file}:{}: {why}: a task's file may not change the code after it \
                 (the scaffold's and the grader's)",
                d.at.1
            ))
        };
        let word = d.word.clone();
        match d.name.as_str() {
            "define" if outer.contains(&word) => {
                return refuse(format!(
                    "#define {word} redefines a macro of the scaffold's"
                ))
            }
            "define" => {
                own.insert(word.clone());
                ever.insert(word);
            }
            "undef" if outer.contains(&word) && !own.contains(&word) => {
                return refuse(format!("#undef {word} removes a macro of the scaffold's"))
            }
            "undef" => {
                own.remove(&word);
            }
            "if" | "ifdef" | "ifndef" => depth += 1,
            "else" | "elif" if depth == 0 => {
                return refuse(format!(
                    "#{} of a conditional the file did not open",
                    d.name
                ))
            }
            "endif" if depth == 0 => {
                return refuse("#endif of a conditional the file did not open".into())
            }
            "endif" => depth -= 1,
            _ => {}
        }
    }
    if depth > 0 {
        let file = files
            .last()
            .map_or_else(String::new, |f| crate::assets::display(f));
        return Err(format!(
            "{file}: {depth} conditional(s) (#if, #ifdef, #ifndef) left open at the end: \
             a task's file may not change the code after it"
        ));
    }
    Ok(ever.iter().map(|m| format!("#undef {m}\n")).collect())
}
