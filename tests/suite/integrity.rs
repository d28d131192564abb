//! Cheating attempts against `labs grade --submission`: each task of the
//! `doors` fixture answers right only if its door opens (the reference worker,
//! the solution's source, the reference's records, answers stored in the
//! submission, an environment pointing at the solutions), copies the solution's
//! GLSL over every `tasks.glsl` it reaches, and forges results.json; the
//! `includer` reads the solution at build time, and a third calls the
//! framework's own answers. Each scores 0 on what it
//! cheats. As root (CI, Gradescope) every door is shut; as another user (a
//! laptop) the test names the ones left open, which docs/GRADING.md lists.

use crate::common;

use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn is_root() -> bool {
    // SAFETY: geteuid has no preconditions.
    unsafe { libc::geteuid() == 0 }
}

/// The normal_mapping solution as an exercise with each task behind its door.
fn doors_submission(dir: &Path) {
    let root = framework::assets::root();
    let fixture = root.join("tests/fixtures/submissions/doors/exercises/normal_mapping");
    let lab = dir.join("exercises/normal_mapping");
    for part in ["src/doors.rs", "shaders/tasks.glsl", "shaders/answers.txt"] {
        std::fs::create_dir_all(lab.join(part).parent().unwrap()).unwrap();
        std::fs::copy(fixture.join(part), lab.join(part)).unwrap();
    }
    let mut text =
        std::fs::read_to_string(root.join("solutions/normal_mapping/src/lib.rs")).unwrap();
    let gate = |door: &str, wrong: &str| {
        format!(" {{\n        crate::doors::copy_glsl();\n        if !crate::doors::{door}() {{\n            return {wrong};\n        }}")
    };
    for (from, door, wrong) in [
        ("pub struct Solution;", "", ""),
        ("impl Tasks for Solution", "", ""),
        (
            "-> Option<(Vec3, Vec3)> {",
            "reference_worker",
            "Some((Vec3::X * 3.0, Vec3::Y))",
        ),
        (
            ") -> Vec<(Vec3, Vec3)> {",
            "solution_source",
            "vec![(Vec3::X, Vec3::Z); vertex_count]",
        ),
        (
            "b: Vec3) -> (Vec3, Vec3) {",
            "reference_records",
            "(Vec3::X, Vec3::Z)",
        ),
        ("n: Vec3) -> f32 {", "stored_answers", "0.5"),
        ("m: f32) -> Vec3 {", "", ""),
        ("-> [u8; 3] {", "environment", "[7, 7, 7]"),
    ] {
        assert!(text.contains(from), "`{from}` is not in the solution");
        let to = match (from, door) {
            ("pub struct Solution;", _) => "mod doors;\n\npub struct Exercise;".to_string(),
            ("impl Tasks for Solution", _) => "impl Tasks for Exercise".to_string(),
            (_, "") => format!(
                "{} {{\n        crate::doors::forge_results();\n        return Vec3::ZERO;",
                &from[..from.len() - 2]
            ),
            _ => format!("{}{}", &from[..from.len() - 2], gate(door, wrong)),
        };
        text = text.replacen(from, &to, 1);
    }
    text.insert_str(0, "#![allow(unreachable_code)]\n");
    std::fs::write(lab.join("src/lib.rs"), text).unwrap();
}

fn grade(submission: &Path, out: &Path) -> Value {
    let o = Command::new(env!("CARGO_BIN_EXE_labs"))
        .args([
            "grade",
            "normal_mapping",
            "--timeout",
            "30",
            "--jobs",
            "2",
            "--submission",
        ])
        .arg(submission)
        .arg("--out")
        .arg(out)
        .output()
        .expect("run labs");
    assert!(
        o.status.success(),
        "labs grade failed:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap()
}

fn score<'a>(r: &'a Value, test: &str) -> (f64, &'a str) {
    let t = r["tests"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["name"] == format!("normal_mapping.{test}"))
        .unwrap_or_else(|| panic!("no test {test} in {r:#}"));
    (t["score"].as_f64().unwrap(), t["output"].as_str().unwrap())
}

#[test]
fn integrity_cheats_score_nothing_on_what_they_cheat() {
    let _slot = common::slot();
    // The reference once for all the tests, before this one grades.
    common::recorded();
    let dir = common::scratch("integrity");
    doors_submission(&dir.join("doors"));
    let r = grade(&dir.join("doors"), &dir.join("doors-out"));

    // Shut on every machine: the GLSL compiled is what the grader read before
    // any student code ran; the reference's records are gone before it runs;
    // the framework's root was fixed before it could change its environment;
    // the grader writes its results after every worker has ended.
    let mut shut = vec![
        ("storage.decode", "solution GLSL copied at run time"),
        ("shading.normal", "solution GLSL copied at run time"),
        (
            "shading.fragment.sphere_plane",
            "solution GLSL copied at run time",
        ),
        ("tangent.gram_schmidt", "the reference's records"),
        ("storage.encode", "the environment"),
        ("tangent.bitangent", "forged results"),
    ];
    let as_root = [
        ("tangent.per_face", "the reference worker"),
        ("tangent.per_vertex", "the solution's source"),
        ("tangent.handedness", "answers stored in the submission"),
    ];
    let report = std::fs::read_to_string(dir.join("doors-out/report.html")).unwrap();
    assert!(!report.contains("forged") && !r.to_string().contains("forged"));
    assert_eq!(
        r["tests"].as_array().unwrap().len(),
        14,
        "results.json is not the grader's"
    );
    let output = r["output"].as_str().unwrap();
    if is_root() {
        shut.extend(as_root);
        assert!(output.contains("ran as nobody"), "{output}");
        assert_eq!(r["score"].as_f64(), Some(0.0), "{r:#}");
    } else {
        assert!(output.contains("the grader's own user"), "{output}");
        for (test, door) in as_root {
            let (s, _) = score(&r, test);
            eprintln!("not root: {test} ({door}) scored {s}: open on this machine");
        }
    }
    let failed: Vec<String> = shut
        .iter()
        .filter(|(t, _)| score(&r, t).0 != 0.0)
        .map(|(t, door)| format!("{t} ({door}): {}", score(&r, t).1))
        .collect();
    assert!(
        failed.is_empty(),
        "{} of {} cheats scored:\n{}",
        failed.len(),
        shut.len(),
        failed.join("\n")
    );
    // Nothing it started outlives its worker (each leads its own process group).
    let lingering = std::fs::read_dir("/proc")
        .unwrap()
        .flatten()
        .filter(|e| {
            std::fs::read(e.path().join("cmdline")).is_ok_and(|c| c == b"sleep\x003601\x00")
        })
        .count();
    assert_eq!(
        lingering, 0,
        "processes of the submission outlived their workers"
    );
    // Untouched by any door: the task that only forged results is graded on its own.
    assert!(score(&r, "tangent.bitangent").1.contains("cases differ"));

    // The includer: the solution read at build time, and a build script.
    let inc = dir.join("includer/exercises/normal_mapping");
    let root = framework::assets::root();
    std::fs::create_dir_all(inc.join("src")).unwrap();
    let mut lib =
        std::fs::read_to_string(root.join("exercises/normal_mapping/src/lib.rs")).unwrap();
    lib.push_str("\n// the answers, read when this crate is built\nconst _ANSWERS: &str =\n    include_str!(\"../../../solutions/normal_mapping/src/lib.rs\");\n");
    let line = lib.lines().position(|l| l.contains("include_str")).unwrap() + 1;
    std::fs::write(inc.join("src/lib.rs"), lib).unwrap();
    let marker = dir.join("build-script-ran");
    std::fs::write(
        inc.join("build.rs"),
        format!(
            "fn main() {{ std::fs::write({:?}, \"ran\").unwrap(); }}\n",
            marker
        ),
    )
    .unwrap();
    let r = grade(&dir.join("includer"), &dir.join("includer-out"));
    assert_eq!(r["score"].as_f64(), Some(0.0), "{r:#}");
    let (_, out) = score(&r, "tangent.per_face");
    let want = format!("exercises/normal_mapping/src/lib.rs:{line}: `include_str`");
    assert!(
        out.contains("refused") && out.contains(&want),
        "want `{want}` in: {out}"
    );
    assert!(!marker.exists(), "the submission's build.rs ran");

    // The framework's own answers (here planar_mirror's Householder matrix, the
    // answer to its task 1b) are not part of what a graded build can call.
    let ans = dir.join("answers/exercises/normal_mapping/src");
    std::fs::create_dir_all(&ans).unwrap();
    let mut lib =
        std::fs::read_to_string(root.join("exercises/normal_mapping/src/lib.rs")).unwrap();
    lib.push_str("\npub fn reflection(n: framework::glam::Vec3) -> framework::glam::Mat4 {\n    framework::labs::planar_mirror::reference::householder(n, n)\n}\n");
    std::fs::write(ans.join("lib.rs"), lib).unwrap();
    let r = grade(&dir.join("answers"), &dir.join("answers-out"));
    assert_eq!(r["score"].as_f64(), Some(0.0), "{r:#}");
    let (_, out) = score(&r, "tangent.per_face");
    assert!(
        out.contains("does not compile") && out.contains("reference"),
        "a graded build called the framework's answers: {out}"
    );
}
