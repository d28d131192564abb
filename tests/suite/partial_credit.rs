//! The partial-credit rule, for every lab of the table: a task done alone earns
//! its own tests' points, and a task left undone costs its own tests and the
//! end-to-end tests that need it, nothing else. The submissions are made from
//! the exercise and solution of each lab, task by task: each Rust method from
//! one crate or the other (through the lab's mixed exercise side), each GLSL
//! function from one file or the other (spliced as a student would paste it).
//! A new lab is covered by its row in the table.

use crate::common;

use framework::grading::{Outcome, TestResult};
use framework::lab::{glsl_dir, run_probe, splice, Lab, Probe, Side};
use std::collections::BTreeSet;
use std::path::Path;

/// Grades `lab`'s probes that `keep` selects, its exercise side's GLSL in
/// `glsl`, against the `reference` outcomes.
fn grade(
    lab: &dyn Lab,
    gl: &framework::Context,
    glsl: &Path,
    reference: &[Result<Outcome, String>],
    keep: &dyn Fn(&Probe) -> bool,
    work: &Path,
) -> Vec<(Vec<&'static str>, TestResult)> {
    let mut out = vec![];
    for (probe, reference) in framework::lab::probes(lab)
        .iter()
        .zip(reference)
        .filter(|(p, _)| keep(p))
    {
        let dir = work.join(&probe.name);
        let _ = std::fs::create_dir_all(&dir);
        let student = run_probe(lab, probe, Side::Exercise, glsl, Some(gl), &dir)
            .and_then(|r| Outcome::from_record(r, &dir));
        let reference = reference
            .as_ref()
            .map_err(|m| framework::grading::Failure::Error(m.clone()));
        for t in probe.grade(
            reference.as_ref().copied(),
            student.as_ref(),
            &work.join("pictures"),
        ) {
            out.push((probe.tasks.clone(), t));
        }
    }
    out
}

/// The reference outcome of every probe, as the suite recorded it.
fn reference(lab: &dyn Lab) -> Vec<Result<Outcome, String>> {
    let dir = common::recorded().join(lab.info().name);
    framework::lab::probes(lab)
        .iter()
        .map(|p| Outcome::load(&dir.join(&p.name)).map_err(|f| f.message()))
        .collect()
}

/// The exercise's `tasks.glsl` with the functions of the tasks not in
/// `exercise` pasted from the solution, in `into`; the exercise's folder where
/// the lab has no GLSL.
fn glsl_of(lab: &str, exercise: &[&str], into: &Path) -> std::path::PathBuf {
    splice::splice_dir(
        &glsl_dir(lab, Side::Exercise),
        &glsl_dir(lab, Side::Solution),
        exercise,
        into,
    )
    .expect("splicing the skeleton")
}

/// The probe's tasks that are tasks (not given methods).
fn needs<'a>(probe_tasks: &[&'a str], tasks: &[String]) -> Vec<&'a str> {
    probe_tasks
        .iter()
        .filter(|t| tasks.iter().any(|u| u == *t))
        .copied()
        .collect()
}

#[test]
fn every_probe_declares_tasks_and_every_task_has_tests_of_its_own() {
    for lab in labs::LABS {
        let (name, tasks) = (lab.info().name, lab.tasks());
        let given: Vec<&str> = lab
            .rust_tasks()
            .iter()
            .filter(|(_, g)| *g)
            .map(|(n, _)| *n)
            .collect();
        let probes = framework::lab::probes(*lab);
        let mut problems = vec![];
        for p in &probes {
            if needs(&p.tasks, &tasks).is_empty() {
                problems.push(format!("probe {} runs no task", p.name));
            }
            for t in &p.tasks {
                if !tasks.iter().any(|u| u == t) && !given.contains(t) {
                    problems.push(format!("probe {} names `{t}`, which is no task", p.name));
                }
            }
        }
        for t in &tasks {
            if !probes.iter().any(|p| p.tasks == [t.as_str()]) {
                problems.push(format!("task `{t}` has no test of its own"));
            }
        }
        assert!(
            problems.is_empty(),
            "{name}: {} problems:\n{}",
            problems.len(),
            problems.join("\n")
        );
    }
}

/// The labs share out over the machine's cores, each thread with a context and
/// a GL turn of its own (a lab's grading leaves llvmpipe's threads idle while
/// it compiles shaders and computes truths).
#[test]
fn a_task_earns_its_own_points_whatever_the_others() {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let found = std::sync::Mutex::new(vec![]);
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    std::thread::scope(|s| {
        for _ in 0..threads.min(labs::LABS.len()) {
            s.spawn(|| {
                let (_turn, gl) = common::gl();
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(lab) = labs::LABS.get(i) else { break };
                    let outcome = partial_credit_of(*lab, &gl);
                    found.lock().unwrap().push((i, outcome));
                }
            });
        }
    });
    let mut found = found.into_inner().unwrap();
    found.sort_by_key(|(i, _)| *i);
    let checked: usize = found.iter().map(|(_, (_, n))| n).sum();
    let broken: Vec<String> = found.into_iter().flat_map(|(_, (b, _))| b).collect();
    assert!(
        broken.is_empty(),
        "{} of {checked} graded tests break the rule:\n{}",
        broken.len(),
        broken.join("\n")
    );
}

/// One submission of the rule's: the tasks left as the skeleton has them (the
/// others are the solution's), the probes graded, and what it is called in a
/// failure message.
struct Made<'a> {
    label: String,
    undone: Vec<&'a str>,
    probes: Vec<String>,
}

/// The submissions that check the rule for `lab`. For each task, the skeleton
/// with that task alone done and the solution with it alone undone, each graded
/// on the probes that declare the task: a task's own tests pass on its own, and
/// every test that needs it fails without it. For each test that needs several
/// tasks, the skeleton with exactly those done: it passes, so it depends on no
/// task it does not declare (and, the solution's other tasks taking nothing
/// away, it passes with any one of them undone; grading the whole lab without
/// each task in turn would show nothing more, at the lab's probes times its
/// tasks).
fn submissions<'a>(lab: &dyn Lab, tasks: &'a [String]) -> Vec<Made<'a>> {
    let probes = framework::lab::probes(lab);
    let declaring = |t: &str| -> Vec<String> {
        probes
            .iter()
            .filter(|p| p.tasks.contains(&t))
            .map(|p| p.name.clone())
            .collect()
    };
    let all: Vec<&str> = tasks.iter().map(String::as_str).collect();
    let mut made = vec![];
    for t in &all {
        made.push(Made {
            label: format!("with `{t}` alone done"),
            undone: all.iter().copied().filter(|u| u != t).collect(),
            probes: declaring(t),
        });
        made.push(Made {
            label: format!("with `{t}` alone undone"),
            undone: vec![*t],
            probes: declaring(t),
        });
    }
    for p in &probes {
        let needed = needs(&p.tasks, tasks);
        if needed.len() > 1 {
            made.push(Made {
                label: format!("with only {} done", needed.join(", ")),
                undone: all
                    .iter()
                    .copied()
                    .filter(|u| !needed.contains(u))
                    .collect(),
                probes: vec![p.name.clone()],
            });
        }
    }
    made
}

/// [`submissions`] graded: the tests whose outcome breaks the rule, and how many
/// tests were graded.
fn partial_credit_of(lab: &dyn Lab, gl: &framework::Context) -> (Vec<String>, usize) {
    let mut broken = vec![];
    let mut checked = 0;
    let name = lab.info().name;
    let tasks = lab.tasks();
    let work = common::scratch(&format!("partial_credit_{name}"));
    let reference = reference(lab);
    let rust: BTreeSet<&str> = framework::lab::names(lab.rust_tasks())
        .into_iter()
        .collect();
    for (i, made) in submissions(lab, &tasks).iter().enumerate() {
        let dir = work.join(i.to_string());
        let glsl = glsl_of(name, &made.undone, &dir.join("glsl"));
        let rust_exercise: Vec<&str> = made
            .undone
            .iter()
            .copied()
            .filter(|u| rust.contains(u))
            .collect();
        let keep = |p: &Probe| made.probes.contains(&p.name);
        let mut results = vec![];
        lab.mixing(&rust_exercise, &mut |mixed| {
            results = grade(mixed, gl, &glsl, &reference, &keep, &dir);
        });
        for (probe_tasks, r) in results {
            checked += 1;
            let done = |u: &&str| !made.undone.contains(u);
            let expected = needs(&probe_tasks, &tasks).iter().all(done);
            if r.passed() != expected {
                broken.push(format!(
                    "{name}: {}: {} {} ({}/{} points; it needs {}): {}",
                    made.label,
                    r.name,
                    if expected { "fails" } else { "passes" },
                    r.score,
                    r.max_score,
                    needs(&probe_tasks, &tasks).join(", "),
                    r.output.lines().next().unwrap_or_default()
                ));
            }
        }
    }
    (broken, checked)
}

/// A Rust task that calls another through `self` runs the student's other task
/// even where the probe took it from the solution: its points would depend on
/// that other task. The scaffold hands in what a task needs instead.
#[test]
fn no_rust_task_calls_another_through_self() {
    let mut calls = vec![];
    for lab in labs::LABS {
        let name = lab.info().name;
        let tasks = framework::lab::names(lab.rust_tasks());
        for side in Side::ALL {
            let path = framework::assets::root()
                .join(side.folder())
                .join(name)
                .join("src/lib.rs");
            let text = std::fs::read_to_string(&path).unwrap();
            for t in &tasks {
                let Some(body) = method_body(&text, t) else {
                    calls.push(format!("{}: no method `{t}`", path.display()));
                    continue;
                };
                let uses_self = body
                    .match_indices("self")
                    .filter(|(i, _)| {
                        let before = body[..*i].chars().last();
                        let after = body[i + 4..].chars().next();
                        !before.is_some_and(|c| c.is_alphanumeric() || c == '_')
                            && !after.is_some_and(|c| c.is_alphanumeric() || c == '_')
                    })
                    .count();
                if uses_self > 0 {
                    calls.push(format!(
                        "{}: `{t}` uses `self` {uses_self} times",
                        framework::assets::display(&path)
                    ));
                }
            }
        }
    }
    assert!(calls.is_empty(), "{}", calls.join("\n"));
}

/// The body of `fn name(` in `text`, between its braces.
fn method_body<'a>(text: &'a str, name: &str) -> Option<&'a str> {
    let start = text.find(&format!("fn {name}("))?;
    let open = start + text[start..].find('{')?;
    let mut depth = 0;
    for (i, c) in text[open..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return Some(&text[open + 1..open + i]);
                }
            }
            _ => {}
        }
    }
    None
}
