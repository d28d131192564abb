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
use framework::lab::mixed::Change;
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
/// that ends with `{` (the labs' style).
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

/// Fails where fewer than `least` of the `tried` mutants of `what` tasks were
/// found (the parser or the table lost some) or any `survived`.
pub fn assert_all_failed(what: &str, (tried, least): (usize, usize), survived: &[String]) {
    assert!(
        tried >= least,
        "only {tried} arguments of {what} tasks found"
    );
    assert!(
        survived.is_empty(),
        "{} of {tried} {what} tasks pass with an argument ignored or swapped:\n{}",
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

/// A lab, a task and two of its parameters.
type Pair = (&'static str, &'static str, &'static str, &'static str);

/// The pairs of a task's parameters that its answer does not tell apart, and
/// why: swapped, the task gives the same answer.
const SYMMETRIC: [(Pair, &str); 1] = [(
    ("refraction", "fresnel_mix", "n1", "n2"),
    "Schlick's F0 = ((n1 - n2) / (n1 + n2))^2 is the same both ways, and the cosine is \
     the one given, on the air's side",
)];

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
            // Each parameter fixed, then each two of one type swapped.
            let mut mutants = vec![];
            for (ty, param) in &f.params {
                let Some(value) = constant(ty) else { continue };
                let what = format!("`{param}` fixed at {value}");
                mutants.push((what, format!("{param} = {value};"), param.clone()));
            }
            for (i, (ty, a)) in f.params.iter().enumerate() {
                for (uy, b) in &f.params[i + 1..] {
                    let symmetric = SYMMETRIC
                        .iter()
                        .any(|s| s.0 == (name, f.name.as_str(), a, b));
                    if ty == uy && constant(ty).is_some() && !symmetric {
                        let swap = format!("{{ {ty} t_ = {a}; {a} = {b}; {b} = t_; }}");
                        mutants.push((
                            format!("`{a}` and `{b}` swapped"),
                            swap,
                            format!("{a}_{b}"),
                        ));
                    }
                }
            }
            for (what, statement, tag) in mutants {
                let scratch = format!("argument_{name}_{}_{tag}", f.name);
                let head = format!("{}\n    {statement}", f.head);
                let dir = common::patched_glsl(name, &scratch, &[(&f.head, &head)]);
                tried += 1;
                let mutant = format!("{name}.{} with {what}", f.name);
                let failed = first_failing(&gl, lab, &graded, (Side::Solution, &dir), &dir);
                tally(mutant, failed, &mut survived);
            }
        }
    }
    assert_all_failed("GLSL", (tried, 100), &survived);
}

/// The Rust tasks' arguments passed by value (not what a reference lends: a GL
/// context, a mesh, a callback), each fixed in turn
/// ([`framework::lab::mixed::FixedArgument`] gives the values), then each two
/// of one type swapped.
#[test]
fn rust_every_argument_of_every_task_matters() {
    let (_lock, gl) = common::gl();
    let (mut tried, mut survived) = (0, vec![]);
    for &lab in labs::LABS {
        let name = lab.info().name;
        let glsl = glsl_dir(name, Side::Solution);
        let given = |task: &str| lab.rust_tasks().iter().any(|&(t, g)| t == task && g);
        for (task, arguments) in lab.rust_arguments() {
            if given(task) {
                continue;
            }
            let mut changes = vec![];
            for (k, &(argument, kind)) in arguments.iter().enumerate() {
                if kind.is_some() {
                    changes.push((Change::Fix(k), format!("`{argument}` fixed")));
                }
                for (j, &(other, its)) in arguments.iter().enumerate().skip(k + 1) {
                    if kind.is_some() && kind == its {
                        let what = format!("`{argument}` and `{other}` swapped");
                        changes.push((Change::Swap(k, j), what));
                    }
                }
            }
            for (change, what) in changes {
                let dir = common::scratch(&format!("argument_{name}_{task}_{change:?}"));
                let mut failed = None;
                lab.fixing(task, change, &mut |fixed| {
                    let all = probes(fixed);
                    let graded = probes_of(&all, task);
                    assert!(!graded.is_empty(), "{name}: no probe grades `{task}`");
                    failed = first_failing(&gl, fixed, &graded, (Side::Exercise, &glsl), &dir);
                });
                tried += 1;
                tally(format!("{name}.{task} with {what}"), failed, &mut survived);
            }
        }
    }
    assert_all_failed("Rust", (tried, 100), &survived);
}
