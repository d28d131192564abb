//! Shared by the integration tests: one GL context at a time per test binary.

#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};

static GL: Mutex<()> = Mutex::new(());

/// Serialises the GL tests of one binary (llvmpipe already uses every core) and
/// gives each its own headless context.
pub fn gl() -> (MutexGuard<'static, ()>, framework::context::HeadlessContext) {
    let guard = GL.lock().unwrap_or_else(|e| e.into_inner());
    let ctx =
        framework::context::HeadlessContext::new().expect("headless EGL context (Mesa llvmpipe)");
    // The catalogues' expected failures rely on llvmpipe's behaviour (its clip
    // distances, its loop limits): on another driver they would not mean much.
    assert!(
        ctx.renderer.contains("llvmpipe"),
        "the tests expect Mesa's llvmpipe, not {}",
        ctx.describe()
    );
    (guard, ctx)
}

/// A fresh scratch folder under the target directory.
pub fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// One graded test as the golden files keep it: name, score, points, message.
pub type Row = (String, f64, f64, String);

pub fn rows(results: &[framework::grading::TestResult]) -> Vec<Row> {
    results
        .iter()
        .map(|t| (t.name.clone(), t.score, t.max_score, t.output.clone()))
        .collect()
}

/// The rows of a `results.json`.
pub fn rows_of_json(results: &serde_json::Value) -> Vec<Row> {
    results["tests"]
        .as_array()
        .expect("tests[]")
        .iter()
        .map(|t| {
            (
                t["name"].as_str().unwrap_or_default().to_string(),
                t["score"].as_f64().unwrap_or(f64::NAN),
                t["max_score"].as_f64().unwrap_or(f64::NAN),
                t["output"].as_str().unwrap_or_default().to_string(),
            )
        })
        .collect()
}

/// `text` with each number replaced by `#`: the measured values in messages (FLIP,
/// errors in texels or degrees) may move in their last digits on another CPU's
/// llvmpipe, while their wording may not.
pub fn masked(text: &str) -> String {
    let mut out = String::new();
    let mut in_number = false;
    for c in text.chars() {
        let digit = c.is_ascii_digit() || (in_number && c == '.');
        if digit && !in_number {
            out.push('#');
        } else if !digit {
            out.push(c);
        }
        in_number = digit;
    }
    out
}

/// Checks a grading against `tests/golden/<name>.json`, written by the grader as it
/// was before the lab shape became one type (every test name, every point, every
/// score and, numbers aside, every message a student sees must stay). With
/// `LABS_GOLDEN_EXACT=1` the numbers must match too (on the machine that wrote them).
pub fn assert_golden(name: &str, got: &[Row]) {
    let path = framework::assets::root().join(format!("tests/golden/{name}.json"));
    // After a change of the grader's outcomes that was meant: write them as the
    // new golden copy (and review its diff before committing it).
    if std::env::var_os("LABS_GOLDEN_WRITE").is_some() {
        let text = serde_json::to_string_pretty(got).expect("json");
        std::fs::write(&path, text).expect("write the golden copy");
        return;
    }
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let want: Vec<Row> = serde_json::from_str(&text).expect("golden JSON");
    let exact = std::env::var_os("LABS_GOLDEN_EXACT").is_some();
    let key = |r: &Row| {
        let msg = if exact { r.3.clone() } else { masked(&r.3) };
        (r.0.clone(), r.1, r.2, msg)
    };
    let differ: Vec<String> = want
        .iter()
        .zip(got)
        .filter(|(w, g)| key(w) != key(g))
        .map(|(w, g)| format!("want {:?}\n got {:?}", key(w), key(g)))
        .collect();
    assert!(
        want.len() == got.len() && differ.is_empty(),
        "{name}: {} rows expected, {} got; {} of them differ:\n{}",
        want.len(),
        got.len(),
        differ.len(),
        differ.join("\n")
    );
}

/// Writes a grading's results (name, score, points, message) to
/// `target/grades-now/<label>.json`, and checks them against the golden copy of
/// that mistake's outcome (see [`assert_golden`]).
pub fn keep(label: &str, results: &[framework::grading::TestResult]) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("../grades-now");
    let _ = std::fs::create_dir_all(&dir);
    let text = serde_json::to_string_pretty(&rows(results)).expect("json");
    std::fs::write(dir.join(format!("{label}.json")), text).expect("write the grades");
    assert_golden(&format!("mistakes/{label}"), &rows(results));
}

/// A catalogued mistake's grading against its declaration: `expected` are the
/// tests that must fail, each a whole name after `lab.` or a prefix ending in
/// `.`; every other test must pass; some failing test's message must mention `hint`.
pub fn check_mistake(
    lab: &str,
    label: &str,
    results: &[framework::grading::TestResult],
    expected: &[&str],
    hint: &str,
) {
    let matches = |f: &str, e: &str| {
        if e.ends_with('.') {
            f.starts_with(e)
        } else {
            f == e
        }
    };
    let prefix = format!("{lab}.");
    let failed: Vec<String> = results
        .iter()
        .filter(|t| !t.passed())
        .map(|t| t.name.trim_start_matches(prefix.as_str()).to_string())
        .collect();
    let unexpected: Vec<&String> = failed
        .iter()
        .filter(|f| !expected.iter().any(|e| matches(f, e)))
        .collect();
    let missed: Vec<&&str> = expected
        .iter()
        .filter(|e| !failed.iter().any(|f| matches(f, e)))
        .collect();
    assert!(
        unexpected.is_empty() && missed.is_empty(),
        "{label}: failed {failed:?}; expected failures {expected:?}; unexpected {unexpected:?}; not caught {missed:?}"
    );
    let messages: String = results
        .iter()
        .filter(|t| !t.passed())
        .map(|t| t.output.as_str())
        .collect::<Vec<_>>()
        .join("\n");
    assert!(
        messages.contains(hint),
        "{label}: no message mentions `{hint}`:\n{messages}"
    );
}

/// `lab`'s solution `tasks.glsl` with `patch` applied (each pattern must be
/// there), written to a scratch folder named after the mistake: its GLSL folder.
#[allow(dead_code)]
pub fn patched_glsl(lab: &str, name: &str, patch: &[(&str, &str)]) -> PathBuf {
    let solution = framework::lab::glsl_dir(lab, framework::lab::Side::Solution);
    let mut text = std::fs::read_to_string(solution.join("tasks.glsl")).unwrap();
    for (from, to) in patch {
        assert!(
            text.contains(from),
            "{name}: the pattern `{from}` is not in the solution's tasks.glsl"
        );
        text = text.replace(from, to);
    }
    let dir = scratch(&format!("glsl_{name}"));
    std::fs::write(dir.join("tasks.glsl"), text).unwrap();
    dir
}

/// A catalogue entry's expected failures: `first`, then `more`.
#[allow(dead_code)]
pub fn with(first: &[&'static str], more: &[&'static str]) -> Vec<&'static str> {
    first.iter().chain(more).copied().collect()
}

/// Grades `times` times, each into a scratch folder of its own (`grade(dir)`),
/// and checks that every grading gives the first's scores and messages;
/// the first's (name, score, message) rows.
pub fn assert_deterministic(
    label: &str,
    times: usize,
    grade: impl Fn(&std::path::Path) -> Vec<framework::grading::TestResult>,
) -> Vec<(String, f64, String)> {
    let runs: Vec<Vec<(String, f64, String)>> = (0..times)
        .map(|i| {
            let dir = scratch(&format!("determinism_{label}_{i}"));
            grade(&dir)
                .into_iter()
                .map(|t| (t.name, t.score, t.output))
                .collect()
        })
        .collect();
    let differing = runs.iter().filter(|r| *r != &runs[0]).count();
    assert_eq!(
        differing, 0,
        "{label}: {differing} of {times} gradings differ from the first"
    );
    runs.into_iter().next().unwrap_or_default()
}
