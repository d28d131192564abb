//! What a submission's Rust may not contain: the constructs that read files
//! at build time (`include!`, `include_str!`, `include_bytes!`, egui's
//! `include_image!`, a `#[path]` module, `.incbin` in `asm!`) and those that run
//! code before `main` or link outside the crate (`#[link_section]`,
//! `#[no_mangle]`, `#[export_name]`, `#[used]`, `#[global_allocator]`,
//! `#[link]`). Found on the tokens, outside comments and literals, so that a
//! comment or a string saying "include" is no fault. No task needs any of them.

use std::path::Path;

/// Identifiers that no submission may name, anywhere.
fn forbidden_anywhere(ident: &str) -> bool {
    ident == "include"
        || ident.starts_with("include_")
        || ["asm", "global_asm", "naked_asm"].contains(&ident)
}

/// Attribute names that no submission may use.
const FORBIDDEN_ATTRIBUTES: [&str; 8] = [
    "path",
    "link_section",
    "no_mangle",
    "export_name",
    "used",
    "global_allocator",
    "link",
    "link_name",
];

/// The first forbidden construct in the `.rs` files under `dir`, as
/// `file:line: what`, with `file` shown relative to `shown_from`.
pub fn scan_dir(dir: &Path, shown_from: &Path) -> std::io::Result<Option<String>> {
    let mut files = vec![];
    collect(dir, &mut files)?;
    files.sort();
    for f in files {
        let text = std::fs::read_to_string(&f)?;
        if let Some((line, what)) = scan(&text) {
            let shown = f
                .strip_prefix(shown_from)
                .unwrap_or(&f)
                .display()
                .to_string();
            return Ok(Some(format!("{shown}:{line}: {what}")));
        }
    }
    Ok(None)
}

fn collect(dir: &Path, out: &mut Vec<std::path::PathBuf>) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let p = entry?.path();
        if p.is_dir() {
            collect(&p, out)?;
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
    Ok(())
}

#[derive(Debug, PartialEq)]
enum Token {
    Ident(String),
    Punct(char),
}

/// The first forbidden construct of `text`: its line and what it is.
pub fn scan(text: &str) -> Option<(usize, String)> {
    let tokens = tokens(text);
    for (i, (line, t)) in tokens.iter().enumerate() {
        match t {
            Token::Ident(id) if forbidden_anywhere(id) => {
                return Some((*line, format!("`{id}` reads a file or emits code at build time; a graded submission may not use it")));
            }
            Token::Punct('#') => {
                // `#[...]` or `#![...]`: every name inside the brackets.
                let mut j = i + 1;
                if matches!(tokens.get(j), Some((_, Token::Punct('!')))) {
                    j += 1;
                }
                if !matches!(tokens.get(j), Some((_, Token::Punct('[')))) {
                    continue;
                }
                let mut depth = 0;
                for (l, t) in &tokens[j..] {
                    match t {
                        Token::Punct('[') => depth += 1,
                        Token::Punct(']') => {
                            depth -= 1;
                            if depth == 0 {
                                break;
                            }
                        }
                        // An attribute made by a macro from its arguments.
                        Token::Punct('$') => {
                            return Some((*l, "an attribute made from a macro argument (`#[$...]`); a graded submission may not use one".into()));
                        }
                        Token::Ident(id) if FORBIDDEN_ATTRIBUTES.contains(&id.as_str()) => {
                            return Some((*l, format!("the attribute `{id}` changes where code comes from or when it runs; a graded submission may not use it")));
                        }
                        _ => {}
                    }
                }
            }
            _ => {}
        }
    }
    None
}

/// Identifiers (raw ones without `r#`) and punctuation, each with its line;
/// comments, string, byte-string, raw-string and character literals skipped.
fn tokens(text: &str) -> Vec<(usize, Token)> {
    let c: Vec<char> = text.chars().collect();
    let (mut i, mut line, mut out) = (0, 1, vec![]);
    let at = |i: usize| c.get(i).copied().unwrap_or('\0');
    while i < c.len() {
        let ch = c[i];
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch == '/' && at(i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && at(i + 1) == '*' {
            // Block comments nest in Rust.
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    line += usize::from(c[i] == '\n');
                    i += 1;
                }
            }
        } else if let Some(hashes) = raw_string_start(&c, i) {
            // r"..", r#".."#, br#".."#: up to the quote and as many hashes.
            i += hashes.0;
            let close: Vec<char> = std::iter::once('"')
                .chain(std::iter::repeat_n('#', hashes.1))
                .collect();
            while i < c.len() && !c[i..].starts_with(&close) {
                line += usize::from(c[i] == '\n');
                i += 1;
            }
            i += close.len();
        } else if ch == '"' || (ch == 'b' && at(i + 1) == '"') || (ch == 'c' && at(i + 1) == '"') {
            i += if ch == '"' { 1 } else { 2 };
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    i += 1;
                }
                line += usize::from(at(i) == '\n');
                i += 1;
            }
            i += 1;
        } else if ch == '\'' || (ch == 'b' && at(i + 1) == '\'') {
            // A character literal, or a lifetime (`'a`, no closing quote).
            let s = if ch == 'b' { i + 2 } else { i + 1 };
            let end = if at(s) == '\\' {
                (s + 2..c.len().min(s + 12)).find(|&k| c[k] == '\'')
            } else {
                (at(s + 1) == '\'').then_some(s + 1)
            };
            match end {
                Some(e) => i = e + 1,
                None => i += 1,
            }
        } else if ch.is_alphabetic() || ch == '_' {
            let start = if ch == 'r' && at(i + 1) == '#' {
                i + 2
            } else {
                i
            };
            let mut j = start;
            while j < c.len() && (c[j].is_alphanumeric() || c[j] == '_') {
                j += 1;
            }
            out.push((line, Token::Ident(c[start..j].iter().collect())));
            i = j.max(i + 1);
        } else if ch.is_ascii_digit() {
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_' || c[i] == '.') {
                i += 1;
            }
        } else {
            out.push((line, Token::Punct(ch)));
            i += 1;
        }
    }
    out
}

/// At a raw string's start (`r"`, `r#"`, `br##"`...): the length of its opening and its hash count.
fn raw_string_start(c: &[char], i: usize) -> Option<(usize, usize)> {
    let mut j = i;
    if c.get(j) == Some(&'b') || c.get(j) == Some(&'c') {
        j += 1;
    }
    if c.get(j) != Some(&'r') {
        return None;
    }
    j += 1;
    let hashes = c[j..].iter().take_while(|&&h| h == '#').count();
    (c.get(j + hashes) == Some(&'"')).then_some((j + hashes + 1 - i, hashes))
}

#[cfg(test)]
mod tests {
    use super::scan;

    #[test]
    fn build_time_file_reads_and_pre_main_code_are_found() {
        for (code, line) in [
            (
                "fn f() {}\nconst S: &str = include_str!(\"../../../solutions/x/src/lib.rs\");",
                2,
            ),
            ("const B: &[u8] = core::include_bytes ! (\"x\");", 1),
            ("use std::include as inc;", 1),
            ("fn f() { framework::egui::include_image!(\"x.png\"); }", 1),
            (
                "#[path = \"../../solutions/normal_mapping/src/lib.rs\"]\nmod s;",
                1,
            ),
            ("#[link_section = \".init_array\"]\nstatic F: fn() = f;", 1),
            ("#[unsafe(no_mangle)] fn f() {}", 1),
            ("#[cfg_attr(all(), export_name = \"main2\")] fn f() {}", 1),
            (
                "macro_rules! m { ($a:ident) => { #[$a = \"x\"] static X: u8 = 0; } }",
                1,
            ),
            ("std::arch::global_asm!(\".incbin \\\"x\\\"\");", 1),
            ("const S: &str = r#include_str!(\"x\");", 1),
            ("#[global_allocator]\nstatic A: A = A;", 1),
        ] {
            assert_eq!(scan(code).map(|f| f.0), Some(line), "{code}");
        }
    }

    #[test]
    fn words_in_comments_and_literals_and_ordinary_names_are_not_faults() {
        for code in [
            "// include_str!(\"x\") is not allowed\nfn f() {}",
            "/* nested /* include!() */ still a comment */ fn f() {}",
            "const S: &str = \"include_str!(x) #[path]\";",
            "const R: &str = r#\"#[no_mangle] include!\"#;",
            "fn f<'a>(used: &'a str, path: &str) -> char { let link = 'x'; link }",
            "#[derive(Debug)] #[allow(dead_code)] struct S { included: bool }",
            "const C: char = '\\''; const D: char = '\"'; fn includes() {}",
        ] {
            assert_eq!(scan(code), None, "{code}");
        }
    }
}
