//! Paths resolved from the workspace root, whatever the working directory.

use std::path::{Path, PathBuf};

/// The workspace root: `LABS_ROOT` if set, else the folder above this crate.
/// Read once: a grading worker's root is the grader's choice, fixed before
/// student code runs (which may change its own environment).
pub fn root() -> PathBuf {
    static ROOT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    ROOT.get_or_init(|| {
        if let Some(dir) = std::env::var_os("LABS_ROOT") {
            return PathBuf::from(dir);
        }
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .expect("framework/ has a parent folder")
            .to_path_buf()
    })
    .clone()
}

/// A file under `assets/`.
pub fn asset(relative: &str) -> PathBuf {
    root().join("assets").join(relative)
}

/// The framework's shader folder, `shaders/`.
pub fn shader_dir() -> PathBuf {
    root().join("shaders")
}

/// A program of the scaffold's `vert` and `frag` (paths in [`shader_dir`]) with
/// `defines`, its includes found first in `tasks` (a side's `tasks.glsl` folder),
/// then in the shader folder; a shader that does not build is a
/// [`Failure::Shader`](crate::grading::Failure::Shader).
pub fn program(
    gl: &crate::Context,
    (vert, frag): (&str, &str),
    defines: &[String],
    tasks: &Path,
) -> Result<crate::core::Program, crate::grading::Failure> {
    let dir = shader_dir();
    let spec = crate::core::shader::ShaderSpec {
        stages: &[
            (glow::VERTEX_SHADER, dir.join(vert)),
            (glow::FRAGMENT_SHADER, dir.join(frag)),
        ],
        defines,
        search: &[tasks.to_path_buf(), dir.clone()],
    };
    crate::core::Program::new(gl, &spec).map_err(|e| crate::grading::Failure::Shader(e.0))
}

/// A path shown to a user: relative to the workspace root where it lies below it.
pub fn display(path: &Path) -> String {
    let root = root();
    path.strip_prefix(&root)
        .unwrap_or(path)
        .display()
        .to_string()
}

/// Writes `contents` to `path` whole: into a file beside it (named for this
/// process), then renamed over it, so that a reader in another process (a test
/// polling a window's report, parallel graders sharing a cache) never reads
/// half a file.
pub fn write_whole(path: &Path, contents: impl AsRef<[u8]>) -> std::io::Result<()> {
    let aside = path.with_extension(format!("{}.part", std::process::id()));
    std::fs::write(&aside, contents).and_then(|_| std::fs::rename(&aside, path))
}
