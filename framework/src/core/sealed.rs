//! The GLSL a grading worker was handed: held in memory from the worker's
//! start, before any student code runs, and from then on the only shader text
//! the process reads. Student code that rewrites files on disk at run time (its
//! own `tasks.glsl`, the scaffold's shaders) changes nothing that is compiled.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Shader files by path, and their texts.
pub type Files = BTreeMap<PathBuf, String>;

static SEALED: OnceLock<Files> = OnceLock::new();

/// Seals this process's shaders to `files`; once per process, so that code
/// running later cannot hand itself others.
pub fn seal(files: Files) -> Result<(), String> {
    SEALED
        .set(files)
        .map_err(|_| "this process's shaders are sealed already".to_string())
}

/// The files of `dirs` (each recursively) under their paths.
pub fn read_dirs(dirs: &[PathBuf]) -> std::io::Result<Files> {
    fn walk(dir: &Path, out: &mut Files) -> std::io::Result<()> {
        for entry in std::fs::read_dir(dir)? {
            let path = entry?.path();
            if path.is_dir() {
                walk(&path, out)?;
            } else if path.is_file() {
                out.insert(path.clone(), std::fs::read_to_string(&path)?);
            }
        }
        Ok(())
    }
    let mut out = Files::new();
    for d in dirs {
        walk(d, &mut out)?;
    }
    Ok(out)
}

/// In a sealed process, `path`'s text (or why there is none); `None` otherwise.
pub(crate) fn read(path: &Path) -> Option<Result<String, String>> {
    let files = SEALED.get()?;
    Some(
        files
            .get(path)
            .cloned()
            .ok_or_else(|| "not among the shaders the grader handed this worker".to_string()),
    )
}

/// Whether `path` is a shader file this process may read.
pub(crate) fn is_file(path: &Path) -> bool {
    match SEALED.get() {
        Some(files) => files.contains_key(path),
        None => path.is_file(),
    }
}

/// What the grader writes to a student worker's standard input: the folder its
/// probe reads `tasks.glsl` from, every shader file it may read, and the
/// inputs the reference made for it.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
pub struct Handoff {
    pub glsl: PathBuf,
    pub files: Files,
    /// The inputs of the probe that the reference made with an answer
    /// ([`crate::grading::inputs`]).
    #[serde(default)]
    pub inputs: crate::grading::inputs::Inputs,
}
