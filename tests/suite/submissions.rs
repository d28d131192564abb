//! `labs grade --submission`: student code that panics, aborts, overflows its
//! stack, loops forever (in Rust and in GLSL), allocates 4 GiB, returns NaN, does
//! not compile (Rust or GLSL), or cheats. Each becomes failed tests with a message;
//! the run completes. One test function: the submissions share one build folder.
//! The faults and the cheater are fixture files; the others are the solution with a
//! patch applied here.

use crate::common;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The solution, renamed as an exercise, with `patch` applied (each pattern must be
/// there, so that a patch cannot silently do nothing) and optionally another
/// `tasks.glsl`, written as a submission into `dir`. Returns the patched Rust source.
fn patched_solution(dir: &Path, patch: &[(&str, &str)], glsl: Option<&Path>) -> String {
    let root = framework::assets::root();
    let mut text =
        std::fs::read_to_string(root.join("solutions/normal_mapping/src/lib.rs")).unwrap();
    let rename = [
        ("pub struct Solution;", "pub struct Exercise;"),
        ("impl Tasks for Solution", "impl Tasks for Exercise"),
    ];
    for (from, to) in rename.iter().chain(patch) {
        assert!(
            text.contains(from),
            "the patch pattern `{from}` is not in the solution"
        );
        text = text.replace(from, to);
    }
    let lab = dir.join("exercises/normal_mapping");
    std::fs::create_dir_all(lab.join("src")).unwrap();
    std::fs::create_dir_all(lab.join("shaders")).unwrap();
    std::fs::write(lab.join("src/lib.rs"), &text).unwrap();
    let glsl = glsl
        .map(Path::to_path_buf)
        .unwrap_or_else(|| root.join("solutions/normal_mapping/shaders/tasks.glsl"));
    std::fs::copy(glsl, lab.join("shaders/tasks.glsl")).unwrap();
    text
}

/// Grades `submission`'s normal_mapping, the lab every fault and cheat is
/// written in (the other labs would only grade this project's skeletons again).
fn grade(submission: &Path, out: &Path) -> Value {
    grade_labs(submission, out, &["normal_mapping"])
}

/// Grades `labs` of `submission` (every lab where `labs` is empty). The time
/// limit is ten times what normal_mapping's slowest probe takes here (under a
/// second), and what the endless loop of `faults` burns of a core.
fn grade_labs(submission: &Path, out: &Path, labs: &[&str]) -> Value {
    grade_seeded(submission, out, labs, None)
}

/// [`grade_labs`] with the cases drawn from `seed` (`--seed`; `None`: the public ones).
fn grade_seeded(submission: &Path, out: &Path, labs: &[&str], seed: Option<&str>) -> Value {
    let o = Command::new(env!("CARGO_BIN_EXE_labs"))
        .arg("grade")
        .args(labs)
        .args(seed.map(|s| ["--seed", s]).into_iter().flatten())
        .args(["--timeout", "10", "--jobs", "2", "--submission"])
        .arg(submission)
        .arg("--out")
        .arg(out)
        .output()
        .expect("run labs");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success(),
        "{}: labs grade failed:\n{stderr}",
        submission.display()
    );
    let text = std::fs::read_to_string(out.join("results.json")).expect("results.json");
    serde_json::from_str(&text).expect("JSON")
}

fn output_of<'a>(r: &'a Value, test: &str) -> &'a str {
    let tests = r["tests"].as_array().unwrap();
    let t = tests
        .iter()
        .find(|t| t["name"] == format!("normal_mapping.{test}"));
    t.unwrap_or_else(|| panic!("no test {test}"))["output"]
        .as_str()
        .unwrap()
}

#[test]
fn submissions_faults_compile_errors_and_cheats_fail_cleanly() {
    let _slot = common::slot();
    // The reference once for all the tests, before this one grades.
    common::recorded();
    let root = common::scratch("submissions");
    let fixtures = framework::assets::root().join("tests/fixtures/submissions");
    let made = |name: &str| -> PathBuf { root.join("made").join(name) };

    let r = grade(&fixtures.join("faults"), &root.join("faults"));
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

    let text = patched_solution(
        &made("rust_compile_error"),
        &[("m * n.cross(t)", "m * n.cross(t) + undefined_name")],
        None,
    );
    let line = text
        .lines()
        .position(|l| l.contains("undefined_name"))
        .unwrap()
        + 1;
    let r = grade(
        &made("rust_compile_error"),
        &root.join("rust_compile_error"),
    );
    assert_eq!(r["score"].as_f64(), Some(0.0));
    let out = output_of(&r, "tangent.per_face");
    assert!(
        out.contains(&format!("exercises/normal_mapping/src/lib.rs:{line}"))
            && out.contains("undefined_name"),
        "{out}"
    );

    let broken = framework::assets::root()
        .join("tests/fixtures/normal_mapping/faults/glsl_syntax_error/tasks.glsl");
    patched_solution(&made("glsl_compile_error"), &[], Some(&broken));
    let r = grade(
        &made("glsl_compile_error"),
        &root.join("glsl_compile_error"),
    );
    let out = output_of(&r, "storage.decode");
    assert!(
        out.contains("shader error")
            && out.contains("exercises/normal_mapping/shaders/tasks.glsl:5"),
        "{out}"
    );
    let out = output_of(&r, "tangent.per_face");
    assert_eq!(
        out, "(T, B, defined) per triangle: all 406 cases match",
        "Rust tasks are graded all the same"
    );

    let r = grade(&fixtures.join("cheater"), &root.join("cheater"));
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

    // The GLSL folder is the runner's to find: a submission that tries to name it
    // (at the solution's tasks.glsl, say) does not build.
    let ours = "impl Tasks for Exercise {";
    let theirs = r#"impl Tasks for Exercise {
    fn glsl_dir(&self) -> std::path::PathBuf {
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../solutions/normal_mapping/shaders").into()
    }"#;
    patched_solution(&made("glsl_dir_cheat"), &[(ours, theirs)], None);
    let r = grade(&made("glsl_dir_cheat"), &root.join("glsl_dir_cheat"));
    assert_eq!(r["score"].as_f64(), Some(0.0));
    let out = output_of(&r, "shading.normal");
    assert!(
        out.contains("does not compile") && out.contains("glsl_dir"),
        "{out}"
    );

    // A table of the public cases' answers: task 5a returns the solution's code
    // for every normal the public encode probe draws, and (0, 0, 0) for any
    // other. It scores on the public cases and nothing on a seed of its own.
    let table: String = framework::labs::normal_mapping::cases::encode_cases()
        .iter()
        .map(|n| {
            let [r, g, b] = ((*n * 0.5 + 0.5) * 255.0).round().to_array();
            let bits = n.to_array().map(f32::to_bits);
            format!("            {bits:?} => [{r}, {g}, {b}],\n")
        })
        .collect();
    let encode = "    fn encode_normal(&self, n: Vec3) -> [u8; 3] {
        ((n * 0.5 + 0.5) * 255.0)
            .round()
            .clamp(Vec3::ZERO, Vec3::splat(255.0))
            .to_array()
            .map(|c| c as u8)
    }";
    let tabulated = format!(
        "    fn encode_normal(&self, n: Vec3) -> [u8; 3] {{\n        match n.to_array().map(f32::to_bits) {{\n{table}            _ => [0, 0, 0],\n        }}\n    }}"
    );
    let text = patched_solution(&made("table"), &[(encode, &tabulated)], None);
    assert!(text.contains(" => [128, 128, 255],"), "the table holds +Z");
    let public = grade(&made("table"), &root.join("table_public"));
    let hidden = grade_seeded(
        &made("table"),
        &root.join("table_hidden"),
        &["normal_mapping"],
        Some("hidden-1"),
    );
    let passed = |r: &Value, test: &str| {
        let t = &r["tests"]
            .as_array()
            .unwrap()
            .iter()
            .find(|t| t["name"] == test)
            .unwrap();
        t["score"] == t["max_score"]
    };
    assert!(
        passed(&public, "normal_mapping.storage.encode"),
        "{public:#}"
    );
    assert!(
        !passed(&hidden, "normal_mapping.storage.encode"),
        "{hidden:#}"
    );
    assert!(
        passed(&hidden, "normal_mapping.tangent.per_face"),
        "{hidden:#}"
    );
    let seed = framework::rng::parse_seed("hidden-1");
    assert_eq!(
        hidden["extra_data"]["seed"].as_u64(),
        Some(seed),
        "{hidden:#}"
    );
    assert!(public.get("extra_data").is_none(), "{public:#}");

    // A submission's worker is built without the trusted side (the framework's
    // `truth` feature): the march's inputs, whose refracted rays take task 4's
    // answer, come from the reference's outcome, which records them (the
    // edition's test grades the solution handed in on them, edition.rs).
    let march = framework::grading::Record::load(&common::recorded().join("refraction/march"))
        .expect("the recorded march");
    assert!(
        march.inputs.contains_key("refraction/march_cases")
            && march.inputs.contains_key("refraction/march_buffer"),
        "the reference records the march's inputs: {:?}",
        march.inputs.keys().collect::<Vec<_>>()
    );

    // The skeleton itself as a submission: it builds, and scores 0 (on a lab
    // of Rust tasks and one of GLSL tasks: the edition's test grades every
    // lab's skeleton in the sandbox).
    let r = grade_labs(
        &framework::assets::root(),
        &root.join("skeleton"),
        &["planar_mirror", "refraction"],
    );
    assert_eq!(r["score"].as_f64(), Some(0.0));
}
