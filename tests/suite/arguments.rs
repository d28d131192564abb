//! Strict on every argument of every task, in every lab: the solution with one
//! argument of one task fixed at a constant must fail a test of that task. A
//! task graded only on inputs where an argument happens to be constant (an
//! identity matrix, a unit ratio, one normal, every face) lets a student ignore
//! it; this finds such a grader whatever the mistake catalogues hold. GLSL
//! tasks are fixed in the source (the parameter assigned at the top of the
//! function, so that the rest never sees the value given), Rust tasks by
//! [`framework::lab::mixed::Fixed`] around the solution.

use crate::common;
use framework::grading::{Outcome, TestResult};
use framework::lab::{glsl_dir, probes, run_probe, Lab, Probe, Side};
use std::path::Path;

/// The value a parameter of type `ty` is fixed at: none that the probes' cases
/// hold on purpose (the identity where a matrix is ignored, as a student who
/// forgot it would have it); `None` where GLSL cannot assign one (a sampler).
fn constant(ty: &str) -> Option<&'static str> {
    Some(match ty {
        "float" => "0.37",
        "int" => "3",
        "uint" => "5u",
        "vec2" => "vec2(0.25, 0.75)",
        "vec3" => "vec3(0.0, 0.0, 1.0)",
        "vec4" => "vec4(0.0, 0.0, 1.0, 0.0)",
        "mat3" => "mat3(1.0)",
        t if t.starts_with("sampler") => return None,
        other => panic!("no constant for a GLSL parameter of type {other}"),
    })
}

/// A task function of `tasks.glsl`: its opening line and its parameters
/// (type, name), in qualifiers' absence (`in` is dropped, an `out` one is
/// left out: there is no value given to ignore).
struct Function {
    name: String,
    head: String,
    params: Vec<(String, String)>,
}

/// The functions defined at the top level of `source`, whose head is one line
/// that ends with `{` (the labs' style, which `rustfmt`'s GLSL peers keep).
fn functions(source: &str) -> Vec<Function> {
    source
        .lines()
        .filter(|l| !l.starts_with(char::is_whitespace) && l.trim_end().ends_with(") {"))
        .filter_map(|head| {
            let open = head.find('(')?;
            let name = head[..open].split_whitespace().last()?.to_string();
            let inside = &head[open + 1..head.rfind(')')?];
            let params = inside
                .split(',')
                .map(str::trim)
                .filter(|p| !p.is_empty())
                .filter_map(|p| {
                    let words: Vec<&str> = p.split_whitespace().collect();
                    match words.as_slice() {
                        ["out", ..] => None,
                        ["in" | "inout", ty, name] | [ty, name] => {
                            Some((ty.to_string(), name.to_string()))
                        }
                        _ => panic!(
                            "a parameter read as neither `type name` nor `in type name`: {p}"
                        ),
                    }
                })
                .collect();
            Some(Function {
                name,
                head: head.to_string(),
                params,
            })
        })
        .collect()
}

/// The probes that grade task `f`, those that name fewer tasks first: the
/// narrowest test of `f` that a mutant fails is found first.
pub fn probes_of<'a>(all: &'a [Probe<'a>], f: &str) -> Vec<&'a Probe<'a>> {
    let mut of: Vec<&Probe> = all.iter().filter(|p| p.tasks.contains(&f)).collect();
    of.sort_by_key(|p| p.tasks.len());
    of
}

/// The failed tests of `probe` for `lab`'s `side` with the GLSL of `glsl`,
/// against the suite's recording of the solution. Scratch files go in `dir`.
pub fn failed_tests(
    gl: &framework::Context,
    lab: &dyn Lab,
    probe: &Probe,
    (side, glsl): (Side, &Path),
    dir: &Path,
) -> Vec<TestResult> {
    let work = dir.join("work").join(&probe.name);
    std::fs::create_dir_all(&work).unwrap();
    let got = run_probe(lab, probe, side, glsl, Some(gl), &work)
        .and_then(|r| Outcome::from_record(r, &work));
    let want = common::solution_outcome(lab.info().name, &probe.name);
    probe
        .grade(Ok(&want), got.as_ref(), &dir.join("pictures"))
        .into_iter()
        .filter(|t| !t.passed())
        .collect()
}

/// The first of `probes`, in order, that [`failed_tests`] finds failing, with
/// its failed tests; `None` where every test passes.
fn first_failing(
    gl: &framework::Context,
    lab: &dyn Lab,
    probes: &[&Probe],
    code: (Side, &Path),
    dir: &Path,
) -> Option<(String, Vec<TestResult>)> {
    probes.iter().find_map(|p| {
        let failed = failed_tests(gl, lab, p, code, dir);
        (!failed.is_empty()).then(|| (p.name.clone(), failed))
    })
}

/// `lab`'s solution GLSL copied into `dir`, its `tasks.glsl` replaced by `tasks`.
pub fn glsl_in(lab: &str, tasks: &str, dir: &Path) {
    for entry in std::fs::read_dir(glsl_dir(lab, Side::Solution)).unwrap() {
        let entry = entry.unwrap();
        if entry.file_type().unwrap().is_file() {
            std::fs::copy(entry.path(), dir.join(entry.file_name())).unwrap();
        }
    }
    std::fs::write(dir.join("tasks.glsl"), tasks).unwrap();
}

/// Fails where fewer than `least` of the `tried` mutants of `what` tasks were
/// found (the parser or the table lost some) or any `survived`.
pub fn assert_all_failed(what: &str, (tried, least): (usize, usize), survived: &[String]) {
    assert!(
        tried >= least,
        "only {tried} arguments of {what} tasks found"
    );
    assert!(
        survived.is_empty(),
        "{} of {tried} {what} tasks pass with an argument ignored:\n{}",
        survived.len(),
        survived.join("\n")
    );
}

/// Prints what `mutant` failed, or keeps it in `survived`.
fn tally(mutant: String, failed: Option<(String, Vec<TestResult>)>, survived: &mut Vec<String>) {
    match failed {
        Some((probe, failed)) => println!(
            "{mutant}: fails {} tests of {probe}, first {}",
            failed.len(),
            failed[0].name
        ),
        None => survived.push(mutant),
    }
}

#[test]
fn glsl_every_argument_of_every_task_matters() {
    let (_lock, gl) = common::gl();
    let (mut tried, mut survived) = (0, vec![]);
    for &lab in labs::LABS {
        let name = lab.info().name;
        let solution = glsl_dir(name, Side::Solution);
        let Ok(source) = std::fs::read_to_string(solution.join("tasks.glsl")) else {
            continue;
        };
        let all = probes(lab);
        for f in functions(&source) {
            let graded = probes_of(&all, &f.name);
            assert!(!graded.is_empty(), "{name}: no probe grades `{}`", f.name);
            for (ty, param) in &f.params {
                let Some(value) = constant(ty) else { continue };
                let mutant =
                    source.replacen(&f.head, &format!("{}\n    {param} = {value};", f.head), 1);
                let dir = common::scratch(&format!("argument_{name}_{}_{param}", f.name));
                glsl_in(name, &mutant, &dir);
                tried += 1;
                let mutant = format!("{name}.{} with `{param}` fixed at {value}", f.name);
                let failed = first_failing(&gl, lab, &graded, (Side::Solution, &dir), &dir);
                tally(mutant, failed, &mut survived);
            }
        }
    }
    assert_all_failed("GLSL", (tried, 60), &survived);
}

/// The Rust tasks' arguments that can be fixed (values; not what a reference
/// lends: a GL context, a mesh, a callback), each fixed in turn
/// ([`framework::lab::mixed::FixedArgument`] gives the values).
#[test]
fn rust_every_argument_of_every_task_matters() {
    let (_lock, gl) = common::gl();
    let (mut tried, mut survived) = (0, vec![]);
    for &lab in labs::LABS {
        let name = lab.info().name;
        let glsl = glsl_dir(name, Side::Solution);
        let given = |task: &str| lab.rust_tasks().iter().any(|&(t, g)| t == task && g);
        for &(task, arguments) in lab.rust_arguments() {
            if given(task) {
                continue;
            }
            for (k, &(argument, fixable)) in arguments.iter().enumerate() {
                if !fixable {
                    continue;
                }
                let dir = common::scratch(&format!("argument_{name}_{task}_{argument}"));
                let mut failed = None;
                lab.fixing(task, k, &mut |fixed| {
                    let all = probes(fixed);
                    let graded = probes_of(&all, task);
                    assert!(!graded.is_empty(), "{name}: no probe grades `{task}`");
                    failed = first_failing(&gl, fixed, &graded, (Side::Exercise, &glsl), &dir);
                });
                tried += 1;
                let mutant = format!("{name}.{task} with `{argument}` fixed");
                tally(mutant, failed, &mut survived);
            }
        }
    }
    assert_all_failed("Rust", (tried, 60), &survived);
}
