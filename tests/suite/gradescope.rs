//! `labs gradescope`: the bundle's scripts, and `run_autograder` grading a
//! submission into results.json with per-test visibility.

use crate::common;

use serde_json::Value;
use std::process::Command;

#[test]
fn gradescope_bundle_grades_a_submission_with_visibility() {
    let _slot = common::slot();
    let root = common::scratch("gradescope");
    let labs = env!("CARGO_BIN_EXE_labs");
    let o = Command::new(labs)
        .args(["gradescope", "--out"])
        .arg(&root)
        .args([
            "--hidden",
            "normal_mapping.scene",
            "--after-due-date",
            "normal_mapping.shading.fragment",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for script in ["setup.sh", "run_autograder"] {
        let p = root.join(script);
        let syntax = Command::new("bash").arg("-n").arg(&p).status().unwrap();
        assert!(syntax.success(), "{script} is not valid bash");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            assert!(
                std::fs::metadata(&p).unwrap().permissions().mode() & 0o111 != 0,
                "{script} is not executable"
            );
        }
    }
    assert!(
        root.join("source/Cargo.lock").is_file()
            && root
                .join("source/exercises/normal_mapping/src/lib.rs")
                .is_file()
    );
    assert!(
        !root.join("source/target").exists(),
        "build outputs were bundled"
    );

    // Gradescope's layout: the submission is the student's upload (here: the skeleton).
    let sub = root.join("submission/exercises/normal_mapping");
    std::fs::create_dir_all(&sub).unwrap();
    for part in ["src/lib.rs", "shaders/tasks.glsl"] {
        let from = framework::assets::root()
            .join("exercises/normal_mapping")
            .join(part);
        std::fs::create_dir_all(sub.join(part).parent().unwrap()).unwrap();
        std::fs::copy(from, sub.join(part)).unwrap();
    }
    let o = Command::new("bash")
        .arg(root.join("run_autograder"))
        .env("AUTOGRADER", &root)
        .env("LABS", labs)
        // The public cases, whose reference outcomes the cache holds: the
        // seeded draw is `cli_grade_reference`'s and the submissions' test.
        .env("LABS_SEED", "0")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The script's status is its last command's: the grader's own errors
    // (a report it could not write, say) show only on its output.
    let stderr = String::from_utf8_lossy(&o.stderr);
    let failed = |l: &str| l.starts_with("error: ") || l.starts_with("Error: ");
    assert!(!stderr.lines().any(failed), "the grader failed:\n{stderr}");
    let r: Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("results/results.json")).unwrap())
            .unwrap();
    let tests = r["tests"].as_array().unwrap();
    assert!(tests.len() >= 14);
    let run = std::fs::read_to_string(root.join("run_autograder")).unwrap();
    assert!(run.contains(r#"--seed "${LABS_SEED:-random}""#), "{run}");
    assert!(
        r.get("extra_data").is_none(),
        "seed 0 is the public draw: {r:#}"
    );
    solutions_closed_to_student_code(&root.join("source"));
    for t in tests {
        let name = t["name"].as_str().unwrap();
        let want = if name.starts_with("normal_mapping.scene") {
            "hidden"
        } else if name.starts_with("normal_mapping.shading.fragment") {
            "after_due_date"
        } else {
            "visible"
        };
        assert_eq!(t["visibility"], want, "{name}");
    }
}

/// As root (Gradescope's case), the user student code runs as cannot read the
/// solutions or list the project once `run_autograder` has run.
fn solutions_closed_to_student_code(source: &std::path::Path) {
    // SAFETY: geteuid has no preconditions.
    if unsafe { libc::geteuid() } != 0 {
        eprintln!("not root: the permissions of a Gradescope container are not checked here");
        return;
    }
    use std::os::unix::process::CommandExt;
    let modes = |p: &std::path::Path| {
        let o = Command::new("ls").arg("-ld").arg(p).output().unwrap();
        String::from_utf8_lossy(&o.stdout).trim().to_string()
    };
    for p in [
        source.join("solutions/normal_mapping/src/lib.rs"),
        source.join("solutions/normal_mapping/shaders/tasks.glsl"),
        source.to_path_buf(),
    ] {
        let id = |flag: &str| -> u32 {
            let o = Command::new("id").args([flag, "nobody"]).output().unwrap();
            String::from_utf8_lossy(&o.stdout).trim().parse().unwrap()
        };
        let read = Command::new("cat")
            .arg(&p)
            .uid(id("-u"))
            .gid(id("-g"))
            .output()
            .unwrap();
        assert!(
            !read.status.success(),
            "{} is readable by nobody:\n{}\n{}",
            p.display(),
            modes(source),
            modes(&p)
        );
        eprintln!("closed to nobody: {}", modes(&p));
    }
}
