//! Partial credit in GLSL: a side's `tasks.glsl` with the task functions a probe
//! does not grade replaced by the solution's, one function at a time. Each line
//! keeps where it came from (`#pragma labs_origin(file:line)`, which the
//! preprocessor turns into `#line`), so compile errors and `labs_todo` markers
//! still name the student's file and line.

use crate::{err, Result};
use std::path::{Path, PathBuf};

/// One line of GLSL and where it was written.
#[derive(Debug, Clone, PartialEq)]
struct Line {
    text: String,
    file: PathBuf,
    line: usize,
}

/// A top-level function definition: its name and its lines `[start, end)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Function {
    pub name: String,
    pub start: usize,
    pub end: usize,
}

pub const ORIGIN: &str = "#pragma labs_origin";

/// `(file, line)` of an origin pragma's argument `(file:line)`.
pub fn parse_origin(rest: &str) -> Option<(PathBuf, usize)> {
    let inner = rest.trim().strip_prefix('(')?.strip_suffix(')')?;
    let (file, line) = inner.rsplit_once(':')?;
    Some((PathBuf::from(file), line.trim().parse().ok()?))
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path)
        .map_err(|e| err!("{}: cannot read: {e}", crate::assets::display(path)))
}

/// `text`'s lines, each with where it was written (`path`, until an origin pragma).
fn lines(path: &Path, text: &str) -> Vec<Line> {
    let (mut file, mut next) = (path.to_path_buf(), 1);
    let mut out = vec![];
    for l in text.lines() {
        if let Some((f, n)) = l.trim_start().strip_prefix(ORIGIN).and_then(parse_origin) {
            (file, next) = (f, n);
            continue;
        }
        out.push(Line {
            text: l.to_string(),
            file: file.clone(),
            line: next,
        });
        next += 1;
    }
    out
}

/// The top-level function definitions of `lines`, found by brace depth outside
/// comments: a definition starts on a line at depth 0 that names `type name(`.
pub fn functions<S: AsRef<str>>(lines: &[S]) -> Vec<Function> {
    let (mut depth, mut in_block) = (0usize, false);
    let mut open: Option<(String, usize, bool)> = None;
    let mut out = vec![];
    for (i, raw) in lines.iter().enumerate() {
        let code = strip_comments(raw.as_ref(), &mut in_block);
        if depth == 0 && open.is_none() {
            if let Some(name) = header_name(&code) {
                open = Some((name, i, false));
            }
        }
        for c in code.chars() {
            match c {
                '{' => {
                    depth += 1;
                    if let Some(o) = open.as_mut() {
                        o.2 = true;
                    }
                }
                '}' => depth = depth.saturating_sub(1),
                // A prototype: a header that ends before any body.
                ';' if depth == 0 && open.as_ref().is_some_and(|o| !o.2) => open = None,
                _ => {}
            }
        }
        if depth == 0 && open.as_ref().is_some_and(|o| o.2) {
            if let Some((name, start, _)) = open.take() {
                out.push(Function {
                    name,
                    start,
                    end: i + 1,
                });
            }
        }
    }
    out
}

fn strip_comments(line: &str, in_block: &mut bool) -> String {
    let mut out = String::new();
    let mut rest = line;
    loop {
        if *in_block {
            match rest.find("*/") {
                Some(j) => {
                    rest = &rest[j + 2..];
                    *in_block = false;
                }
                None => return out,
            }
        }
        let (line_c, block_c) = (rest.find("//"), rest.find("/*"));
        match (line_c, block_c) {
            (Some(a), Some(b)) if a < b => return out + &rest[..a],
            (Some(a), None) => return out + &rest[..a],
            (_, Some(b)) => {
                out.push_str(&rest[..b]);
                rest = &rest[b + 2..];
                *in_block = true;
            }
            (None, None) => return out + rest,
        }
    }
}

/// `name` of a line `type name(`…, else `None`.
fn header_name(code: &str) -> Option<String> {
    let paren = code.find('(')?;
    let mut words = code[..paren].split_whitespace().rev();
    let name = words.next()?;
    let ty = words.next()?;
    let ident = |s: &str| {
        s.chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
    };
    (ident(name) && ident(ty) && !["return", "else"].contains(&ty)).then(|| name.to_string())
}

/// `student`'s file with each function that `solution` defines and `own` does
/// not name replaced by the solution's definition (appended where the student's
/// file lacks it), every line preceded by its origin where the origin jumps.
pub fn splice(student: &Path, solution: &Path, own: &[&str]) -> Result<String> {
    Ok(splice_texts(
        (student, &read(student)?),
        (solution, &read(solution)?),
        own,
    ))
}

/// [`splice`] of texts already read, each named by the path it is shown as: the
/// grader reads both files before any student code runs and hands the result
/// to the worker (see `core::sealed`).
pub fn splice_texts(student: (&Path, &str), solution: (&Path, &str), own: &[&str]) -> String {
    let (mine, theirs) = (lines(student.0, student.1), lines(solution.0, solution.1));
    let texts = |l: &[Line]| l.iter().map(|l| l.text.clone()).collect::<Vec<_>>();
    let (my_fns, their_fns) = (functions(&texts(&mine)), functions(&texts(&theirs)));
    let taken = |name: &str| {
        (!own.contains(&name))
            .then(|| their_fns.iter().find(|f| f.name == name))
            .flatten()
    };
    let mut out: Vec<&Line> = vec![];
    let mut i = 0;
    for f in &my_fns {
        if let Some(t) = taken(&f.name) {
            out.extend(&mine[i..f.start]);
            out.extend(&theirs[t.start..t.end]);
            i = f.end;
        }
    }
    out.extend(&mine[i..]);
    for t in &their_fns {
        if !my_fns.iter().any(|f| f.name == t.name) && taken(&t.name).is_some() {
            out.extend(&theirs[t.start..t.end]);
        }
    }
    let mut text = String::new();
    let mut at: Option<(&Path, usize)> = None;
    for l in out {
        if at != Some((l.file.as_path(), l.line)) {
            text.push_str(&format!("{ORIGIN}({}:{})\n", l.file.display(), l.line));
        }
        text.push_str(&l.text);
        text.push('\n');
        at = Some((l.file.as_path(), l.line + 1));
    }
    text
}

/// Writes [`splice`] of the two folders' `tasks.glsl` into `into/tasks.glsl`
/// and returns `into`; `student` itself where either side has no `tasks.glsl`.
pub fn splice_dir(student: &Path, solution: &Path, own: &[&str], into: &Path) -> Result<PathBuf> {
    let (mine, theirs) = (student.join("tasks.glsl"), solution.join("tasks.glsl"));
    if !mine.is_file() || !theirs.is_file() {
        return Ok(student.to_path_buf());
    }
    let text = splice(&mine, &theirs, own)?;
    std::fs::create_dir_all(into)
        .and_then(|_| std::fs::write(into.join("tasks.glsl"), text))
        .map_err(|e| err!("{}: cannot write: {e}", into.display()))?;
    Ok(into.to_path_buf())
}

/// The tasks a skeleton's GLSL marks `#pragma labs_todo(name)`, in file order.
pub fn todo_names(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| l.trim_start().strip_prefix("#pragma labs_todo"))
        .map(|r| {
            r.trim()
                .trim_start_matches('(')
                .trim_end_matches(')')
                .trim()
                .to_string()
        })
        .collect()
}
