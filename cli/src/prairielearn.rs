//! PrairieLearn's external grading: its results format (`labs grade --format
//! prairielearn`) and `labs prairielearn --out DIR`, the entrypoint and the
//! question options a course copies into its repository. PrairieLearn runs the
//! entrypoint in the course's image (this project's Dockerfile) with the job
//! mounted at `/grade`: the student's files in `student/`, the question's
//! `tests/`, the results expected in `results/results.json`.

use framework::grading::Results;
use serde_json::{json, Value};
use std::path::Path;

/// PrairieLearn's `results.json` of a grading: the score in [0, 1], each test
/// with its points; a submission that does not build is not gradable, so that
/// it costs the student no attempt. A test hidden from students (`--visibility`)
/// keeps its name and points and loses its message.
pub fn results_json(results: &Results) -> Value {
    if let Some(error) = &results.unbuildable {
        return json!({
            "gradable": false,
            "message": "Your code does not build, so it was not graded (this submission costs you no attempt). The compiler's first error is below.",
            "output": error,
        });
    }
    let max = results.max_score();
    let tests: Vec<Value> = results
        .tests
        .iter()
        .map(|t| {
            let shown = t.visibility != "hidden";
            json!({
                "name": t.name,
                "points": t.score,
                "max_points": t.max_score,
                "message": if shown { t.output.lines().next().unwrap_or("") } else { "hidden" },
                "output": if shown { t.output.as_str() } else { "" },
            })
        })
        .collect();
    json!({
        "gradable": true,
        "score": if max > 0.0 { results.score / max } else { 0.0 },
        "message": results.output.lines().next().unwrap_or(""),
        "output": results.output,
        "tests": tests,
    })
}

/// The entrypoint: grades the job's `student/` into `results/results.json`.
/// `GRADE` and `LABS` stand for `/grade` and the image's binary where the job
/// runs elsewhere (the project's test runs it so).
const GRADE_SH: &str = r#"#!/usr/bin/env bash
# PrairieLearn external grading: grade $GRADE/student, write $GRADE/results/results.json.
set -uo pipefail
GRADE="${GRADE:-/grade}"
LABS="${LABS:-/labs/target/release/labs}"
RESULTS="$GRADE/results/results.json"
mkdir -p "$GRADE/results"
# A question grades one lab (its tests/lab file names it); the student hands in
# exercises/<lab>/..., the <lab>/ folder, or its files as PrairieLearn's file
# editor saves them (lib.rs, tasks.glsl), laid out here as a submission.
LAB="$(tr -d '[:space:]' < "$GRADE/tests/lab" 2>/dev/null || true)"
SUBMISSION="$GRADE/student"
if [ -n "$LAB" ] && [ ! -d "$SUBMISSION/exercises" ] && [ ! -d "$SUBMISSION/$LAB" ]; then
  SUBMISSION="$(mktemp -d)"
  mkdir -p "$SUBMISSION/exercises/$LAB/src" "$SUBMISSION/exercises/$LAB/shaders"
  [ -f "$GRADE/student/lib.rs" ] && cp "$GRADE/student/lib.rs" "$SUBMISSION/exercises/$LAB/src/"
  [ -f "$GRADE/student/tasks.glsl" ] && cp "$GRADE/student/tasks.glsl" "$SUBMISSION/exercises/$LAB/shaders/"
fi
# Stop ahead of the question's time-out (LABS_TIME_LIMIT seconds), so that the
# student reads why rather than PrairieLearn's bare time-out.
timeout --kill-after=5 "${LABS_TIME_LIMIT:-570}" "$LABS" grade $LAB --official \
  --format prairielearn --seed "${LABS_SEED:-random}" \
  --submission "$SUBMISSION" --json "$RESULTS" --out "$(mktemp -d)"
status=$?
if [ ! -s "$RESULTS" ]; then
  if [ "$status" = 124 ] || [ "$status" = 137 ]; then
    why="The grader ran out of time"
  else
    why="The grader failed (exit $status)"
  fi
  printf '{"gradable": false, "message": "%s; this submission costs you no attempt. Please tell your instructor."}\n' "$why" > "$RESULTS"
fi
"#;

/// Writes `grade.sh` (the entrypoint, for `serverFilesCourse/labs/`) and
/// `info.json` (a question's external grading options) into `out`.
pub fn write_bundle(out: &Path) -> Result<(), String> {
    let io = |e: std::io::Error| format!("{}: {e}", out.display());
    std::fs::create_dir_all(out).map_err(io)?;
    let script = out.join("grade.sh");
    std::fs::write(&script, GRADE_SH).map_err(io)?;
    crate::gradescope::make_executable(&script).map_err(io)?;
    let info = json!({
        "title": "A lab of the rendering course",
        "gradingMethod": "External",
        "singleVariant": true,
        "externalGradingOptions": {
            "enabled": true,
            "image": "YOUR-DOCKER-HUB-NAME/labs",
            "serverFilesCourse": ["labs/"],
            "entrypoint": "/grade/serverFilesCourse/labs/grade.sh",
            "timeout": 600
        }
    });
    let text = serde_json::to_string_pretty(&info).map_err(|e| e.to_string())?;
    std::fs::write(out.join("info.json"), text).map_err(io)?;
    println!(
        "wrote {0}/grade.sh (copy it to serverFilesCourse/labs/) and {0}/info.json (a question's \
         options: set its image to this project's Dockerfile built and pushed, and write the \
         lab's name in the question's tests/lab)",
        out.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use framework::grading::TestResult;

    #[test]
    fn the_score_is_the_share_of_points_and_a_hidden_test_keeps_its_points_only() {
        let mut hidden = TestResult::new("lab.b", 2.0, true, "b's message\nmore".into());
        hidden.visibility = "hidden".into();
        let tests = vec![
            TestResult::new("lab.a", 1.0, false, "a is wrong".into()),
            hidden,
            TestResult::new("lab.c", 1.0, true, "c is right".into()),
        ];
        let v = results_json(&Results::new(tests, "llvmpipe"));
        assert_eq!(v["gradable"], true);
        assert_eq!(v["score"].as_f64(), Some(3.0 / 4.0), "{v:#}");
        let t = v["tests"].as_array().unwrap();
        let points: Vec<_> = t.iter().map(|t| t["points"].as_f64().unwrap()).collect();
        assert_eq!(points, [0.0, 2.0, 1.0]);
        assert_eq!(t[0]["message"], "a is wrong");
        assert_eq!(
            (&t[1]["message"], &t[1]["output"]),
            (&json!("hidden"), &json!(""))
        );
        assert_eq!(t[1]["max_points"].as_f64(), Some(2.0));
        let none = results_json(&Results::new(vec![], "llvmpipe"));
        assert_eq!(none["score"].as_f64(), Some(0.0), "no points: 0, not NaN");
        let broken = Results {
            unbuildable: Some("error[E0425]: x".into()),
            ..Results::new(vec![], "(not run)")
        };
        let b = results_json(&broken);
        assert_eq!(b["gradable"], false);
        assert!(
            b.get("score").is_none() && b["output"] == "error[E0425]: x",
            "{b:#}"
        );
    }
}
