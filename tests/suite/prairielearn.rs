//! `labs prairielearn`: its results format, and the entrypoint run as
//! PrairieLearn's grader runs it (the job folder `/grade` with `student/`,
//! `tests/` and `results/`, the question's time-out), on the files its file
//! editor saves.

use crate::common;

use serde_json::Value;
use std::path::Path;
use std::process::Command;

/// Runs `grade.sh` on a job folder `job` whose `student/` holds `files` (name,
/// text), for the question of `lab`, within the question's `timeout`; the
/// results file PrairieLearn reads back.
fn run_job(script: &Path, job: &Path, lab: &str, files: &[(&str, String)], timeout: u64) -> Value {
    for part in ["student", "tests", "results"] {
        std::fs::create_dir_all(job.join(part)).unwrap();
    }
    std::fs::write(job.join("tests/lab"), format!("{lab}\n")).unwrap();
    for (name, text) in files {
        std::fs::write(job.join("student").join(name), text).unwrap();
    }
    let o = Command::new("timeout")
        .arg(timeout.to_string())
        .arg("bash")
        .arg(script)
        .env("GRADE", job)
        .env("LABS", env!("CARGO_BIN_EXE_labs"))
        .env("LABS_SEED", "0")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "grade.sh failed:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let text = std::fs::read_to_string(job.join("results/results.json")).expect("results.json");
    serde_json::from_str(&text).expect("JSON")
}

#[test]
fn prairielearn_results_and_a_job_that_does_not_build() {
    let _slot = common::slot();
    // The reference once for all the tests, before this one grades.
    common::recorded();
    let root = common::scratch("prairielearn");
    let o = Command::new(env!("CARGO_BIN_EXE_labs"))
        .args(["prairielearn", "--out"])
        .arg(root.join("bundle"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let script = root.join("bundle/grade.sh");
    let syntax = Command::new("bash")
        .arg("-n")
        .arg(&script)
        .status()
        .unwrap();
    assert!(syntax.success(), "grade.sh is not valid bash");
    let info: Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("bundle/info.json")).unwrap())
            .unwrap();
    let options = &info["externalGradingOptions"];
    assert_eq!(
        options["entrypoint"],
        "/grade/serverFilesCourse/labs/grade.sh"
    );
    let timeout = options["timeout"].as_u64().unwrap();

    let lab = "normal_mapping";
    let skeleton = framework::assets::root().join("exercises").join(lab);
    let read = |p: &str| std::fs::read_to_string(skeleton.join(p)).unwrap();
    let declared = labs::LABS
        .iter()
        .find(|l| l.info().name == lab)
        .map(|l| framework::lab::probes(*l))
        .unwrap();
    let max: f64 = declared
        .iter()
        .flat_map(|p| &p.tests)
        .map(|t| t.points)
        .sum();

    // What the job's grading writes, on this checkout's skeleton (no build):
    // gradable, every declared test with its points, none earned (a share of
    // the points is `results_json`'s unit test's).
    let json = root.join("skeleton.json");
    let o = Command::new(env!("CARGO_BIN_EXE_labs"))
        .args(["grade", lab, "--format", "prairielearn", "--json"])
        .arg(&json)
        .arg("--out")
        .arg(root.join("skeleton"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(r["gradable"], true, "{r:#}");
    assert_eq!(r["score"].as_f64(), Some(0.0), "{r:#}");
    let tests = r["tests"].as_array().unwrap();
    assert_eq!(
        tests.len(),
        declared.iter().map(|p| p.tests.len()).sum::<usize>()
    );
    let got: f64 = tests
        .iter()
        .map(|t| t["max_points"].as_f64().unwrap())
        .sum();
    assert_eq!(got, max, "{r:#}");
    for t in tests {
        assert!(t["name"].as_str().unwrap().starts_with("normal_mapping."));
        assert_eq!(t["points"].as_f64(), Some(0.0), "{t:#}");
        assert!(!t["message"].as_str().unwrap().is_empty(), "{t:#}");
    }

    // The job itself, on the files PrairieLearn's editor saves: one that does
    // not compile is not gradable, shows the error and costs no attempt (the
    // files laid out where the build reads them: the error is theirs).
    let broken = [
        (
            "lib.rs",
            format!(
                "{}\ncompile_error!(\"unfinished lab\");\n",
                read("src/lib.rs")
            ),
        ),
        ("tasks.glsl", read("shaders/tasks.glsl")),
    ];
    let r = run_job(&script, &root.join("broken"), lab, &broken, timeout);
    assert_eq!(r["gradable"], false, "{r:#}");
    assert!(r.get("score").is_none(), "{r:#}");
    let output = r["output"].as_str().unwrap();
    assert!(
        output.contains("unfinished lab") && output.contains("exercises/normal_mapping/src/lib.rs"),
        "{r:#}"
    );
    assert!(
        r["message"].as_str().unwrap().contains("no attempt"),
        "{r:#}"
    );
}
