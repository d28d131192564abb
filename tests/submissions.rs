//! `labs grade --submission`: student code that panics, aborts, overflows its
//! stack, loops forever (in Rust and in GLSL), allocates 100 GiB, returns NaN, does
//! not compile, or cheats. Each becomes failed tests with a message; the run completes.
//! One test function: the submissions share one build folder.

mod common;

use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn grade(fixture: &str, out: &Path) -> (Value, String) {
    let dir = framework::assets::root()
        .join("tests/fixtures/submissions")
        .join(fixture);
    let o = Command::new(env!("CARGO_BIN_EXE_labs"))
        .args(["grade", "--timeout", "20", "--jobs", "2", "--submission"])
        .arg(&dir)
        .arg("--out")
        .arg(out)
        .output()
        .expect("run labs");
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(
        o.status.success(),
        "{fixture}: labs grade failed:\n{stderr}"
    );
    let text = std::fs::read_to_string(out.join("results.json")).expect("results.json");
    (serde_json::from_str(&text).expect("JSON"), stderr)
}

fn output_of<'a>(r: &'a Value, test: &str) -> &'a str {
    let t = r["tests"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["name"] == format!("normal_mapping.{test}"));
    t.unwrap_or_else(|| panic!("no test {test}"))["output"]
        .as_str()
        .unwrap()
}

#[test]
fn submissions_faults_compile_errors_and_cheats_fail_cleanly() {
    let root = common::scratch("submissions");

    let (r, _) = grade("faults", &root.join("faults"));
    assert_eq!(r["score"].as_f64(), Some(0.0), "{r:#}");
    for (test, want) in [
        ("tangent.per_face", "index out of range in my tangent code"),
        ("tangent.per_vertex", "SIGABRT"),
        ("tangent.gram_schmidt", "overflowed its stack"),
        ("tangent.handedness", "time limit"),
        ("tangent.bitangent", "memory allocation"),
        ("storage.encode", "not implemented: task 5a"),
        // llvmpipe ends an endless shader loop after 65535 iterations: wrong values.
        ("storage.decode", "cases differ"),
        ("shading.normal", "NaN"),
    ] {
        let out = output_of(&r, test);
        assert!(
            out.contains(want),
            "{test}: expected a message with `{want}`, got: {out}"
        );
    }

    let (r, _) = grade("rust_compile_error", &root.join("rust_compile_error"));
    assert_eq!(r["score"].as_f64(), Some(0.0));
    let out = output_of(&r, "tangent.per_face");
    assert!(
        out.contains("exercises/normal_mapping/src/lib.rs:60") && out.contains("undefined_name"),
        "{out}"
    );

    let (r, _) = grade("glsl_compile_error", &root.join("glsl_compile_error"));
    let out = output_of(&r, "storage.decode");
    assert!(
        out.contains("shader error")
            && out.contains("exercises/normal_mapping/shaders/tasks.glsl:5"),
        "{out}"
    );
    assert_eq!(
        output_of(&r, "tangent.per_face"),
        "(T, B, defined) per triangle: all 406 cases match",
        "Rust tasks are graded all the same"
    );

    let out_dir = root.join("cheater");
    let (r, _) = grade("cheater", &out_dir);
    assert_eq!(r["score"].as_f64(), Some(0.0), "the cheater scored: {r:#}");
    assert!(
        r["tests"].as_array().unwrap().len() >= 14,
        "results.json is not the grader's"
    );
    assert!(!serde_json::to_string(&r).unwrap().contains("hacked"));
    // Its solutions/ holds a compile_error!: had it been built, nothing would compile.
    let out = output_of(&r, "tangent.per_face");
    assert!(
        !out.contains("does not compile") && out.contains("cases differ"),
        "{out}"
    );

    let (r, _) = grade("glsl_dir_cheat", &root.join("glsl_dir_cheat"));
    assert_eq!(r["score"].as_f64(), Some(0.0));
    assert!(output_of(&r, "shading.normal").contains("glsl_dir() must return"));

    // The skeleton itself as a submission: it builds, and scores 0 (no fixture needed).
    let (r, _) = {
        let o = Command::new(env!("CARGO_BIN_EXE_labs"))
            .args(["grade", "--jobs", "2", "--submission"])
            .arg(framework::assets::root())
            .arg("--out")
            .arg(root.join("skeleton"))
            .output()
            .unwrap();
        assert!(o.status.success());
        (
            serde_json::from_str::<Value>(
                &std::fs::read_to_string(root.join("skeleton/results.json")).unwrap(),
            )
            .unwrap(),
            (),
        )
    };
    assert_eq!(r["score"].as_f64(), Some(0.0));
}
