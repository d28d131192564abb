//! `labs gradescope --out DIR`: the Gradescope autograder bundle. Zip the folder's
//! contents (`cd DIR && zip -r ../autograder.zip .`) and upload it as the autograder.
//! Each submission is graded in its own container, so a class of any size runs there.

use std::path::Path;

const SETUP: &str = r#"#!/usr/bin/env bash
# Gradescope setup: system packages, Rust, and a first build (the dependencies of
# every later submission build are compiled here, once).
set -euo pipefail
apt-get update -q
DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
  ca-certificates curl build-essential pkg-config libegl1 libegl-mesa0 libgl1-mesa-dri libgles2
if ! command -v cargo >/dev/null; then
  curl -sSf https://sh.rustup.rs | sh -s -- -y --profile minimal
fi
source "$HOME/.cargo/env"
# The unprivileged user student code runs as (the grader drops to it as root).
id -u nobody >/dev/null 2>&1 || useradd --system --no-create-home nobody
cd /autograder/source
cargo build --release --bin labs
# Warm the submission build folder with the skeleton, so a student's build is incremental.
target/release/labs grade --submission /autograder/source --out /tmp/labs-warmup >/dev/null || true
"#;

const RUN: &str = r#"#!/usr/bin/env bash
# Gradescope: grade /autograder/submission, write /autograder/results/results.json.
set -uo pipefail
AUTOGRADER="${AUTOGRADER:-/autograder}"
[ -f "$HOME/.cargo/env" ] && source "$HOME/.cargo/env"
LABS="${LABS:-$AUTOGRADER/source/target/release/labs}"
mkdir -p "$AUTOGRADER/results"
# Student code runs as `nobody`: nothing of the project (the solutions, the
# build folders, the grader) is readable by it.
chmod -R go-rwx "$AUTOGRADER/source"
# The hidden tests: the probes' random cases drawn from a seed of this
# submission's own (LABS_SEED to choose it), written into results.json's
# extra_data.seed; `labs grade --submission DIR --seed N` regrades the same.
# One worker at a time under half a CPU; each may write 384 MiB (the largest
# probe takes under 256), so that a runaway probe fails alone, not the container.
"$LABS" grade --official --seed "${LABS_SEED:-random}" --submission "$AUTOGRADER/submission" \
  --data-mib 384 --visibility "$AUTOGRADER/source/visibility.json" \
  --json "$AUTOGRADER/results/results.json" --out /tmp/labs-grade
status=$?
if [ ! -s "$AUTOGRADER/results/results.json" ]; then
  # The grader itself failed: say so to the student rather than show nothing.
  printf '{"score": 0, "output": "The autograder failed (exit %s); please tell your instructor.", "tests": []}\n' "$status" \
    > "$AUTOGRADER/results/results.json"
fi
"#;

/// Writes `setup.sh`, `run_autograder`, `source/` (this project, without build
/// outputs) and `source/visibility.json` (test-name prefixes → visibility).
pub fn write_bundle(
    out: &Path,
    hidden: &[String],
    after_due_date: &[String],
) -> Result<(), String> {
    let root = framework::assets::root();
    let io = |e: std::io::Error| format!("{}: {e}", out.display());
    std::fs::create_dir_all(out).map_err(io)?;
    for (name, text) in [("setup.sh", SETUP), ("run_autograder", RUN)] {
        let p = out.join(name);
        std::fs::write(&p, text).map_err(io)?;
        make_executable(&p).map_err(io)?;
    }
    let source = out.join("source");
    for item in [
        "Cargo.toml",
        "Cargo.lock",
        "src",
        "cli",
        "framework",
        "exercises",
        "solutions",
        "shaders",
        "assets",
    ] {
        crate::submission::sync(&root.join(item), &source.join(item)).map_err(io)?;
    }
    let mut visibility = serde_json::Map::new();
    for (list, v) in [(hidden, "hidden"), (after_due_date, "after_due_date")] {
        for prefix in list {
            visibility.insert(prefix.clone(), v.into());
        }
    }
    let text = serde_json::to_string_pretty(&visibility).map_err(|e| e.to_string())?;
    std::fs::write(source.join("visibility.json"), text).map_err(io)?;
    println!("wrote {}; zip its contents (cd {0} && zip -r ../autograder.zip .) and upload it to Gradescope", out.display());
    Ok(())
}

#[cfg(unix)]
pub(crate) fn make_executable(p: &Path) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(p, std::fs::Permissions::from_mode(0o755))
}

#[cfg(not(unix))]
pub(crate) fn make_executable(_p: &Path) -> std::io::Result<()> {
    Ok(())
}
