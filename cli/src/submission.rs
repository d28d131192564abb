//! Building a student's submission: their `exercises/<lab>/{src,shaders}` on top of
//! this project's own files, in a build slot that persists between submissions so
//! that only their crates and the `labs` binary are rebuilt (the dependencies stay
//! compiled in the slot's shared target folder).

use framework::lab::Side;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The project's files a submission is built with: everything but `exercises/`.
const TRUSTED: [&str; 8] = [
    "assets",
    "Cargo.toml",
    "Cargo.lock",
    "src",
    "cli",
    "framework",
    "solutions",
    "shaders",
];

/// The workspace's own packages: the binary, the command line, the framework,
/// and each lab's two crates (`<lab>_exercise`, `<lab>_solution`). Cargo hashes
/// a path package by its path relative to the workspace, so the slot's copies
/// would overwrite the project's compiled ones in the shared target folder; a
/// profile setting of their own (a codegen-unit count that changes nothing
/// else) gives them other hashes,
/// while every registry dependency keeps its hash and is shared.
fn members() -> Vec<String> {
    let mut v = vec![
        "labs".to_string(),
        "labs-cli".to_string(),
        "labs-framework".to_string(),
    ];
    for lab in crate::labs() {
        for side in Side::ALL {
            v.push(format!("{}_{}", lab.info().name, side.name()));
        }
    }
    v
}

/// Where a submission's `exercises/` is: `DIR/exercises`, or `DIR` itself when it
/// holds the lab folders directly.
pub fn exercises_of(dir: &Path) -> Result<PathBuf, String> {
    if !dir.is_dir() {
        return Err(format!("{}: no such folder", dir.display()));
    }
    let nested = dir.join("exercises");
    if nested.is_dir() {
        return Ok(nested);
    }
    if crate::labs()
        .iter()
        .any(|l| dir.join(l.info().name).is_dir())
    {
        return Ok(dir.to_path_buf());
    }
    Err(format!(
        "{}: neither an `exercises/` folder nor a lab folder (e.g. normal_mapping/) in it",
        dir.display()
    ))
}

/// Copies `from` to `to` only where the bytes differ, and removes what `from` lacks,
/// so that unchanged files keep their times and cargo does not rebuild them.
pub fn sync(from: &Path, to: &Path) -> std::io::Result<()> {
    sync_with(from, to, &|p| std::fs::read(p).map(Some))
}

/// [`sync`] of what `bytes` gives for each file of `from`: its bytes to
/// write, or `None` for a file to leave out (and remove from `to`).
pub fn sync_with(
    from: &Path,
    to: &Path,
    bytes: &dyn Fn(&Path) -> std::io::Result<Option<Vec<u8>>>,
) -> std::io::Result<()> {
    if from.is_file() {
        match bytes(from)? {
            Some(new) if std::fs::read(to).ok().as_deref() != Some(new.as_slice()) => {
                if let Some(p) = to.parent() {
                    std::fs::create_dir_all(p)?;
                }
                std::fs::write(to, new)?;
            }
            Some(_) => {}
            None if to.is_file() => std::fs::remove_file(to)?,
            None => {}
        }
        return Ok(());
    }
    std::fs::create_dir_all(to)?;
    let mut names = std::collections::BTreeSet::new();
    for entry in std::fs::read_dir(from)? {
        let entry = entry?;
        let name = entry.file_name();
        // Build outputs and version control never travel.
        if name == "target" || name == ".git" {
            continue;
        }
        let kind = entry.file_type()?;
        if kind.is_symlink() {
            continue;
        }
        sync_with(&entry.path(), &to.join(&name), bytes)?;
        names.insert(name);
    }
    for entry in std::fs::read_dir(to)? {
        let entry = entry?;
        if !names.contains(&entry.file_name()) {
            let p = entry.path();
            if p.is_dir() {
                std::fs::remove_dir_all(p)?;
            } else {
                std::fs::remove_file(p)?;
            }
        }
    }
    Ok(())
}

/// Removes every entry of `dir` not named in `keep`.
fn remove_others(dir: &Path, keep: &[&str]) -> std::io::Result<()> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    for entry in entries {
        let entry = entry?;
        if keep.iter().any(|k| entry.file_name() == *k) {
            continue;
        }
        let p = entry.path();
        if entry.file_type()?.is_dir() {
            std::fs::remove_dir_all(p)?;
        } else {
            std::fs::remove_file(p)?;
        }
    }
    Ok(())
}

/// A built submission: the binary whose `labs worker` runs the student's code.
pub struct Built {
    pub exe: PathBuf,
}

/// Builds the submission in `slot` (created on first use) with `target` as cargo's
/// target folder. `Err` carries what a student should read: the compiler's first error.
pub fn build(submission: &Path, slot: &Path, target: &Path) -> Result<Built, String> {
    let root = framework::assets::root();
    let exercises = exercises_of(submission)?;
    let io = |e: std::io::Error| format!("preparing the build folder {}: {e}", slot.display());
    for item in TRUSTED {
        if item == "framework" {
            // The framework as the students' edition has it: without its trusted
            // side, which a submission's build does not compile (the same files,
            // so that the edition's own build reuses the framework built here).
            crate::edition::sync_framework(&root, &slot.join(item))?;
        } else {
            sync(&root.join(item), &slot.join(item)).map_err(io)?;
        }
    }
    let manifest = std::fs::read_to_string(root.join("Cargo.toml")).map_err(io)?;
    let manifest = slot_manifest(&manifest, BIN, &members());
    if std::fs::read_to_string(slot.join("Cargo.toml"))
        .ok()
        .as_deref()
        != Some(manifest.as_str())
    {
        std::fs::write(slot.join("Cargo.toml"), manifest).map_err(io)?;
    }
    // Nothing an earlier submission's code left in the slot survives: only the
    // project's files and the graded folders are there when cargo runs, and no
    // cargo configuration in the build folders above it.
    if let Some(above) = slot.parent() {
        let _ = std::fs::remove_dir_all(above.join(".cargo"));
    }
    let _ = std::fs::remove_dir_all(target.join(".cargo"));
    let mut kept: Vec<&str> = TRUSTED.to_vec();
    kept.extend(["exercises", "build.log"]);
    remove_others(slot, &kept).map_err(io)?;
    let names: Vec<&str> = crate::labs().iter().map(|l| l.info().name).collect();
    remove_others(&slot.join("exercises"), &names).map_err(io)?;
    for lab in crate::labs() {
        let name = lab.info().name;
        let theirs = exercises.join(name);
        let ours = root.join("exercises").join(name);
        let dest = slot.join("exercises").join(name);
        remove_others(&dest, &["Cargo.toml", "src", "shaders"]).map_err(io)?;
        // Their code and shaders; our manifest, so no dependency can be added.
        sync(&ours.join("Cargo.toml"), &dest.join("Cargo.toml")).map_err(io)?;
        for part in ["src", "shaders"] {
            let from = if theirs.join(part).is_dir() {
                theirs.join(part)
            } else {
                ours.join(part)
            };
            // A lab without GLSL tasks has no shaders/ folder.
            if !from.is_dir() {
                let _ = std::fs::remove_dir_all(dest.join(part));
                continue;
            }
            sync(&from, &dest.join(part)).map_err(io)?;
        }
    }
    for lab in crate::labs() {
        let src = slot.join("exercises").join(lab.info().name).join("src");
        if let Some(fault) = crate::scan::scan_dir(&src, slot).map_err(io)? {
            return Err(format!("the submission is refused:\n{fault}"));
        }
    }
    let (out, exe) =
        cargo_build(slot, target, BIN).map_err(|e| format!("cannot run cargo: {e}"))?;
    if !out.status.success() {
        let stderr = String::from_utf8_lossy(&out.stderr);
        let _ = std::fs::write(slot.join("build.log"), stderr.as_bytes());
        return Err(format!(
            "the submission does not compile:\n{}",
            first_error(&stderr, slot)
        ));
    }
    Ok(Built { exe })
}

/// The name of a submission's binary.
const BIN: &str = "labs-submission";

/// The build folder's workspace manifest from a workspace root's `manifest`:
/// its binary named `bin`, so that it shares the project's target folder (and
/// so every compiled dependency) without replacing the project's own `labs`,
/// and the workspace's own packages `members` given hashes of their own: a
/// codegen-units setting the project's build never has, one fewer than the
/// profiles' non-incremental 16 (255 cost the framework's build 16 % more
/// CPU time: 115.6 CPU-s against 99.3).
pub fn slot_manifest(manifest: &str, bin: &str, members: &[String]) -> String {
    manifest.replacen(
        "default-run = \"labs\"",
        &format!("default-run = \"{bin}\"\nautobins = false"),
        1,
    ) + &format!("\n[[bin]]\nname = \"{bin}\"\npath = \"src/main.rs\"\n")
        + &members
            .iter()
            .flat_map(|m| {
                ["dev", "release"]
                    .map(|p| format!("\n[profile.{p}.package.{m}]\ncodegen-units = 15\n"))
            })
            .collect::<String>()
}

/// Builds `bin` of the build folder `dir` into `target` as a submission is
/// built; returns cargo's output and the binary's path.
pub fn cargo_build(dir: &Path, target: &Path, bin: &str) -> std::io::Result<(Output, PathBuf)> {
    let profile = if cfg!(debug_assertions) {
        "dev"
    } else {
        "release"
    };
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(cargo)
        .args([
            "build",
            "--quiet",
            "--bin",
            bin,
            "--profile",
            profile,
            "--message-format",
            "short",
            // Without the commands that run the solutions (see main.rs).
            "--no-default-features",
            // A worker's messages take their file and line from the panic, not
            // from debug information, which would only slow the build and link.
            "--config",
            &format!("profile.{profile}.debug=false"),
        ])
        .current_dir(dir)
        .env("CARGO_TARGET_DIR", target)
        // A submission is built as plain cargo builds it, whatever lint driver
        // the grader's own build runs through (CI's clippy, see .ci/run).
        .env_remove("RUSTC_WORKSPACE_WRAPPER")
        .env_remove("CLIPPY_ARGS")
        .output()?;
    let folder = if profile == "dev" { "debug" } else { "release" };
    Ok((out, target.join(folder).join(bin)))
}

/// The build folder submissions are built in, and the target folder: the
/// project's own, so that the dependencies compiled for it serve every submission.
pub fn build_dirs() -> (PathBuf, PathBuf) {
    let root = framework::assets::root();
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    (target.join("grading-slot"), target)
}

/// The first `error` line of cargo's short messages and the one after it, with the
/// build folder's path turned back into the submission's relative path.
pub fn first_error(stderr: &str, slot: &Path) -> String {
    let slot = format!("{}/", slot.display());
    let lines: Vec<&str> = stderr.lines().collect();
    let first = lines.iter().position(|l| l.contains("error")).unwrap_or(0);
    lines[first..]
        .iter()
        .take(3)
        .map(|l| l.replace(&slot, ""))
        .collect::<Vec<_>>()
        .join("\n")
}
