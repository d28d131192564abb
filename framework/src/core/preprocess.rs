//! GLSL `#include` and `#define` handling with a map back to the original files.
//!
//! Each included file gets a source-string number in `#line` directives, so the
//! driver's error `3:12(5): error: ...` can be reported as `tasks.glsl:12:5: error: ...`.
//! `#pragma labs_todo(name)` marks a task left undone in a skeleton; it is recorded
//! and removed (GLSL ignores unknown pragmas anyway). A `tasks.glsl`'s directives
//! are kept to it ([`super::contain`]).

use crate::{err, Result};
use std::path::{Path, PathBuf};

/// A preprocessed shader: the text sent to the driver and the file of each string number.
#[derive(Debug, Clone)]
pub struct Source {
    pub text: String,
    pub files: Vec<PathBuf>,
    /// Tasks still marked `#pragma labs_todo(name)`, with where the marker is.
    pub todos: Vec<Todo>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Todo {
    pub task: String,
    pub file: PathBuf,
    pub line: usize,
}

impl Todo {
    /// What a picture's notes say of it.
    pub fn note(&self) -> String {
        format!("not implemented yet: {self}")
    }
}

impl std::fmt::Display for Todo {
    /// "`name` (file:line)", the file relative to the workspace root.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "`{}` ({}:{})",
            self.task,
            crate::assets::display(&self.file),
            self.line
        )
    }
}

/// `Ok` where none of `todos` is left; else the failure of a probe that needs
/// every one of them done: "still marked `#pragma labs_todo`: …".
pub fn all_done(todos: &[Todo]) -> std::result::Result<(), crate::grading::Failure> {
    if todos.is_empty() {
        return Ok(());
    }
    Err(crate::grading::Failure::NotImplemented(format!(
        "still marked `#pragma labs_todo`: {}",
        list_todos(todos)
    )))
}

/// The markers left among `todos` (of a scene's programs) of the tasks the
/// scene runs, each once. A probe needs every one of them done (the failure
/// names them); a picture is drawn all the same and says what is left.
pub fn left_in_scene<'t>(
    todos: impl IntoIterator<Item = &'t Todo>,
    tasks: &[&str],
    probing: bool,
) -> std::result::Result<Vec<Todo>, crate::grading::Failure> {
    let mut left: Vec<Todo> = vec![];
    for t in todos {
        if tasks.contains(&t.task.as_str()) && !left.contains(t) {
            left.push(t.clone());
        }
    }
    if probing {
        all_done(&left)?;
    }
    Ok(left)
}

/// The markers as one list: "`a` (file:3), `b` (file:9)".
pub fn list_todos(todos: &[Todo]) -> String {
    list_todos_of(todos, None)
}

/// The markers of the tasks in `tasks` (of every task for `None`) as one list;
/// empty when none of them is marked.
pub fn list_todos_of(todos: &[Todo], tasks: Option<&[&str]>) -> String {
    todos
        .iter()
        .filter(|t| tasks.is_none_or(|n| n.contains(&t.task.as_str())))
        .map(Todo::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}

/// Reads `path`, prepends `#version {glsl} core` (the context's, e.g. 410 or
/// 450) and the `defines`, resolves includes: first against the including file's
/// folder, then against each of `search`.
pub fn preprocess(
    path: &Path,
    glsl: u32,
    defines: &[String],
    search: &[PathBuf],
) -> Result<Source> {
    let mut src = Source {
        text: format!("#version {glsl} core\n"),
        files: Vec::new(),
        todos: Vec::new(),
    };
    for d in defines {
        src.text.push_str(&format!("#define {d}\n"));
    }
    let mut stack = Vec::new();
    include(path, search, &mut src, &mut stack)?;
    Ok(src)
}

fn include(
    path: &Path,
    search: &[PathBuf],
    src: &mut Source,
    stack: &mut Vec<PathBuf>,
) -> Result<()> {
    let text = super::sealed::read(path)
        .unwrap_or_else(|| std::fs::read_to_string(path).map_err(|e| e.to_string()))
        .map_err(|e| err!("{}: cannot read shader: {e}", crate::assets::display(path)))?;
    if stack.iter().any(|p| p == path) {
        return Err(err!(
            "{}: includes itself (through {})",
            crate::assets::display(path),
            stack.len()
        ));
    }
    stack.push(path.to_path_buf());
    let id = src.files.len();
    src.files.push(path.to_path_buf());
    src.text.push_str(&format!("#line 1 {id}\n"));
    // Where the lines come from: this file, until an origin pragma (a spliced
    // file's) says they are another file's from some line on.
    let (mut id, mut file, mut shift) = (id, path.to_path_buf(), 0isize);
    for (n, line) in text.lines().enumerate() {
        let lineno = (n as isize + 1 + shift) as usize;
        let trimmed = line.trim_start();
        if let Some((from, at)) = trimmed
            .strip_prefix(crate::lab::splice::ORIGIN)
            .and_then(crate::lab::splice::parse_origin)
        {
            id = src.files.len();
            src.files.push(from.clone());
            file = from;
            shift = at as isize - (n as isize + 2);
            src.text.push_str(&format!("#line {at} {id}\n"));
        } else if trimmed.starts_with("#version") {
            src.text.push('\n');
        } else if let Some(rest) = trimmed.strip_prefix("#include") {
            let name = rest.trim().trim_matches('"');
            let here = path.parent().map(|p| p.join(name));
            let found = here
                .into_iter()
                .chain(search.iter().map(|d| d.join(name)))
                .find(|p| super::sealed::is_file(p))
                .ok_or_else(|| {
                    err!(
                        "{}:{lineno}: #include \"{name}\" not found (looked beside it and in {})",
                        crate::assets::display(path),
                        search
                            .iter()
                            .map(|p| crate::assets::display(p))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                })?;
            let start = src.text.len();
            include(&found, search, src, stack)?;
            if found.file_name().is_some_and(|n| n == "tasks.glsl") {
                let (before, region) = src.text.split_at(start);
                let undo =
                    super::contain::contain(before, region, &src.files).map_err(crate::Error)?;
                src.text.push_str(&undo);
            }
            src.text.push_str(&format!("#line {} {id}\n", lineno + 1));
        } else if let Some(rest) = trimmed.strip_prefix("#pragma labs_todo") {
            let task = rest
                .trim()
                .trim_start_matches('(')
                .trim_end_matches(')')
                .trim();
            src.todos.push(Todo {
                task: task.to_string(),
                file: file.clone(),
                line: lineno,
            });
            src.text.push('\n');
        } else {
            src.text.push_str(line);
            src.text.push('\n');
        }
    }
    stack.pop();
    Ok(())
}

/// Rewrites a driver log so each `N:L(C)` (Mesa) or `N(L)` (NVIDIA) prefix names the file.
pub fn map_log(log: &str, files: &[PathBuf]) -> String {
    log.lines()
        .map(|line| map_line(line, files).unwrap_or_else(|| line.to_string()))
        .collect::<Vec<_>>()
        .join("\n")
}

fn map_line(line: &str, files: &[PathBuf]) -> Option<String> {
    let t = line
        .trim_start_matches("ERROR: ")
        .trim_start_matches("WARNING: ");
    let digits = |s: &str| s.bytes().take_while(u8::is_ascii_digit).count();
    let n = digits(t);
    let id: usize = t.get(..n)?.parse().ok()?;
    let rest = &t[n..];
    let (lineno, col, msg) = if let Some(r) = rest.strip_prefix(':') {
        let k = digits(r);
        let l = &r[..k];
        let r = &r[k..];
        let (col, r) = match r.strip_prefix('(') {
            Some(c) => {
                let j = c.find(')')?;
                (Some(&c[..j]), &c[j + 1..])
            }
            None => (None, r),
        };
        (l, col, r)
    } else if let Some(r) = rest.strip_prefix('(') {
        let j = r.find(')')?;
        (&r[..j], None, &r[j + 1..])
    } else {
        return None;
    };
    let file = crate::assets::display(files.get(id)?);
    let msg = msg.trim_start_matches([':', ' ']);
    Some(match col {
        Some(c) => format!("{file}:{lineno}:{c}: {msg}"),
        None => format!("{file}:{lineno}: {msg}"),
    })
}
