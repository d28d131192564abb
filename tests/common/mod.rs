//! Shared by the integration tests: GL contexts, at most one per core at a time
//! in each test binary.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::{Condvar, Mutex, MutexGuard};

/// How many of this binary's GL tests hold a context now.
static HELD: Mutex<usize> = Mutex::new(0);
static FREED: Condvar = Condvar::new();

/// A test's turn at GL: one core's share of the machine. llvmpipe draws on every
/// core, but a grading test spends much of its time in one thread (compiling
/// shaders, computing truths, comparing pictures), so one test per core keeps
/// both busy without running more contexts than there are cores.
pub struct Turn(());

impl Drop for Turn {
    fn drop(&mut self) {
        *HELD.lock().unwrap_or_else(|e| e.into_inner()) -= 1;
        FREED.notify_one();
    }
}

/// Waits for a turn at GL and gives the test its own headless context.
pub fn gl() -> (Turn, framework::context::HeadlessContext) {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut held = HELD.lock().unwrap_or_else(|e| e.into_inner());
    while *held >= cores {
        held = FREED.wait(held).unwrap_or_else(|e| e.into_inner());
    }
    *held += 1;
    drop(held);
    (Turn(()), own_gl())
}

/// A headless context on llvmpipe, for [`gl`].
fn own_gl() -> framework::context::HeadlessContext {
    let ctx =
        framework::context::HeadlessContext::new().expect("headless EGL context (Mesa llvmpipe)");
    // The catalogues' expected failures rely on llvmpipe's behaviour (its clip
    // distances, its loop limits): on another driver they would not mean much.
    assert!(
        ctx.renderer.contains("llvmpipe"),
        "the tests expect Mesa's llvmpipe, not {}",
        ctx.describe()
    );
    ctx
}

/// The environment variable that turns a skipped check into a failure: CI sets
/// it, having installed every program the tests use.
pub const REQUIRE_ALL: &str = "LABS_TESTS_REQUIRE_ALL";

/// The first of `candidates` (names looked up on `PATH`, or absolute paths) that
/// this machine has, for a check that needs a program the README's set-up does
/// not promise (Chromium, Xvfb). Where there is none, says on the terminal that
/// `check` was skipped and why, and gives `None`; under [`REQUIRE_ALL`] it fails.
pub fn program(candidates: &[&str], package: &str, check: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    let found = candidates.iter().find_map(|c| {
        let c = std::path::Path::new(c);
        if c.is_absolute() {
            return c.is_file().then(|| c.to_path_buf());
        }
        std::env::split_paths(&path)
            .map(|d| d.join(c))
            .find(|p| p.is_file())
    });
    if found.is_none() {
        let why = format!(
            "{check}: skipped, no {} on this machine (Debian's `{package}`; `bash .ci/run` installs it)",
            candidates.join(" or ")
        );
        assert!(
            std::env::var_os(REQUIRE_ALL).is_none(),
            "{why}, and {REQUIRE_ALL} is set"
        );
        skipped(&why);
    }
    found
}

/// Writes past the test harness's capture, so that a skip shows in a plain
/// `cargo test` (a passing test's captured output is never printed).
pub fn skipped(why: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "note: {why}");
}

/// The one build slot (`target/grading-slot`) that `labs grade --submission`,
/// `--class` and the Gradescope bundle build submissions in: the tests that
/// build there take turns, as the grader's own runs do.
pub fn slot() -> MutexGuard<'static, ()> {
    static SLOT: Mutex<()> = Mutex::new(());
    SLOT.lock().unwrap_or_else(|e| e.into_inner())
}

/// `labs grade`'s arguments for every lab of the table: the report into `out`,
/// the results also into `json`.
pub fn grade_every_lab<'a>(out: &'a Path, json: &'a Path) -> Vec<&'a str> {
    let mut args = vec!["grade"];
    args.extend(labs::LABS.iter().map(|l| l.info().name));
    args.extend([
        "--out",
        out.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    args
}

/// `labs record`'s recording of every lab's public cases (seed 0), made once
/// per test binary on the headless context and kept in the reference cache.
/// The tests that grade the seed-0 reference call it first, so that the
/// reference runs once, not once per test that happens to start before the
/// cache holds it; the tests that grade on another context (a window, GL 4.1)
/// grade against it and compare their own outcomes with it.
pub fn recorded() -> &'static Path {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("recorded-public");
        let _ = std::fs::remove_dir_all(&dir);
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_labs"))
            .args(["record", "--into"])
            .arg(&dir)
            .arg("--out")
            .arg(dir.with_extension("work"))
            .env_remove(framework::rng::SEED_VARIABLE)
            .output()
            .expect("run labs record");
        assert!(
            out.status.success(),
            "labs record failed:\n{}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        dir
    })
}

/// `labs grade --reference`'s results.json on the headless context against the
/// reference of [`recorded`] (from the cache), graded once per test binary:
/// the gradings on other contexts and against recordings must give the same
/// names, scores and messages.
pub fn graded_reference() -> &'static serde_json::Value {
    static RESULTS: std::sync::OnceLock<serde_json::Value> = std::sync::OnceLock::new();
    RESULTS.get_or_init(|| {
        recorded();
        let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("graded-reference");
        let _ = std::fs::remove_dir_all(&out);
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_labs"))
            .args(["grade", "--reference", "--out"])
            .arg(&out)
            .env_remove(framework::rng::SEED_VARIABLE)
            .output()
            .expect("run labs grade");
        assert!(
            o.status.success(),
            "labs grade --reference failed:\n{}\n{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(out.join("report.html").is_file(), "no report.html");
        let text = std::fs::read_to_string(out.join("results.json")).expect("results.json");
        serde_json::from_str(&text).expect("results.json is JSON")
    })
}

/// Asserts that `results` give each test of [`graded_reference`] its name,
/// score and message, exactly (numbers included); `what` says which grading.
pub fn assert_graded_as_headless(what: &str, results: &serde_json::Value) {
    let key = |r: Row| (r.0, r.1, r.3);
    let want: Vec<_> = rows_of_json(graded_reference())
        .into_iter()
        .map(key)
        .collect();
    let got: Vec<_> = rows_of_json(results).into_iter().map(key).collect();
    let differ: Vec<String> = want
        .iter()
        .zip(&got)
        .filter(|(w, g)| w != g)
        .map(|(w, g)| format!("want {w:?}\n got {g:?}"))
        .collect();
    assert!(
        want.len() == got.len() && differ.is_empty(),
        "{what}: {} tests graded where the headless grading has {}; {} of them differ:\n{}",
        got.len(),
        want.len(),
        differ.len(),
        differ.join("\n")
    );
}

/// Lab `lab`'s solution handed in as a student's exercise under `exercises`
/// (`exercises/<lab>/src/lib.rs`, renamed as the exercise, and its
/// `tasks.glsl` where the lab has GLSL tasks).
pub fn hand_in_solution(lab: &str, exercises: &Path) {
    let from = framework::assets::root().join("solutions").join(lab);
    let to = exercises.join(lab);
    std::fs::create_dir_all(to.join("src")).expect("the lab's folder");
    let text = std::fs::read_to_string(from.join("src/lib.rs"))
        .expect("the solution")
        .replace("pub struct Solution;", "pub struct Exercise;")
        .replace("impl Tasks for Solution", "impl Tasks for Exercise");
    std::fs::write(to.join("src/lib.rs"), text).expect("written");
    let glsl = from.join("shaders/tasks.glsl");
    if glsl.is_file() {
        std::fs::create_dir_all(to.join("shaders")).expect("the shaders' folder");
        std::fs::copy(glsl, to.join("shaders/tasks.glsl")).expect("copied");
    }
}

/// The points a `results.json` offers: its tests' maximum scores summed.
pub fn max_score(r: &serde_json::Value) -> f64 {
    r["tests"]
        .as_array()
        .expect("tests")
        .iter()
        .map(|t| t["max_score"].as_f64().expect("a maximum score"))
        .sum()
}

/// A fresh scratch folder `name` under the target directory, in a folder of
/// the calling test's own (its dotted name): tests running side by side that
/// named one folder alike emptied each other's mid-run, a failure that showed
/// only under load.
pub fn scratch(name: &str) -> PathBuf {
    let test = std::thread::current()
        .name()
        .map_or_else(|| "main".to_string(), |t| t.replace("::", "."));
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(test)
        .join(name);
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
    let differing: Vec<String> = runs
        .iter()
        .enumerate()
        .skip(1)
        .flat_map(|(i, run)| {
            let first = &runs[0];
            let rows = first.len().max(run.len());
            (0..rows).filter_map(move |k| match (first.get(k), run.get(k)) {
                (a, b) if a == b => None,
                (a, b) => Some(format!("grading {i}, row {k}: {a:?} then {b:?}")),
            })
        })
        .collect();
    assert!(
        differing.is_empty(),
        "{label}: {} rows of {times} gradings differ from the first's:\n{}",
        differing.len(),
        differing.join("\n")
    );
    runs.into_iter().next().unwrap_or_default()
}

/// The solution's outcome of `lab`'s probe `probe` as the suite's recording
/// ([`recorded`]) holds it: what the grader's checks read as the reference's.
pub fn solution_outcome(lab: &str, probe: &str) -> framework::grading::Outcome {
    let at = recorded().join(lab).join(probe);
    framework::grading::Outcome::load(&at)
        .unwrap_or_else(|f| panic!("the solution's {lab}.{probe}: {}", f.message()))
}

/// The solution's outcomes of `lab` as the suite's recording holds them: a
/// mistake catalogue's reference, with no run of the solution.
#[allow(dead_code)]
pub fn recorded_reference(lab: &str) -> framework::lab::Reference {
    framework::lab::Reference::read_from(recorded().join(lab))
}

/// Each of `lab`'s graded scenes, in order, checked against its bound on the
/// solution's outcome of its scene probe: `over` says what exceeds the bound
/// (nothing where the scene is within it); fails with every excess.
pub fn assert_scenes_within<B: Copy>(
    lab: &str,
    graded: &[&str],
    bounds: &[(&str, B)],
    over: impl Fn(&framework::grading::Outcome, &str, B) -> Vec<String>,
) {
    let named: Vec<&str> = bounds.iter().map(|b| b.0).collect();
    assert_eq!(named, graded, "{lab}: a bound per graded scene");
    let excess: Vec<String> = bounds
        .iter()
        .flat_map(|&(name, bound)| {
            over(
                &solution_outcome(lab, &format!("scene.{name}")),
                name,
                bound,
            )
        })
        .collect();
    assert!(
        excess.is_empty(),
        "{lab}: {} over their bound: {excess:?}",
        excess.len()
    );
}

/// A source's tokens: identifiers, numbers, string literals and single
/// punctuation characters, without comments or spaces.
pub fn tokens(text: &str) -> Vec<String> {
    let c: Vec<char> = text.chars().collect();
    let (mut out, mut i) = (vec![], 0);
    while i < c.len() {
        let start = i;
        if c[i] == '/' && c.get(i + 1) == Some(&'/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
            continue;
        }
        if c[i] == '/' && c.get(i + 1) == Some(&'*') {
            i += 2;
            while i + 1 < c.len() && !(c[i] == '*' && c[i + 1] == '/') {
                i += 1;
            }
            i += 2;
            continue;
        }
        if c[i].is_whitespace() {
            i += 1;
            continue;
        }
        if c[i].is_alphanumeric() || c[i] == '_' {
            while i < c.len()
                && (c[i].is_alphanumeric()
                    || c[i] == '_'
                    || c[i] == '.' && c[start].is_ascii_digit())
            {
                i += 1;
            }
        } else if c[i] == '"' {
            i += 1;
            while i < c.len() && c[i] != '"' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
        } else {
            i += 1;
        }
        out.push(c[start..i.min(c.len())].iter().collect());
    }
    out
}
