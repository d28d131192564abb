//! The shape of a lab, written once (after wgpu's `Example` trait and its
//! `EXAMPLES` table): a lab is one implementation of [`Lab`] and one row in the
//! `labs` binary's table. The CLI, the worker, the grader, the submission builder,
//! the launcher and the tests take everything from that row.

pub mod background;
pub mod handout;
pub mod mixed;
pub mod splice;

pub use mixed::{names, Mixed};

use crate::grading::digests::{self, Pieces};
use crate::grading::{Failure, Finding, Outcome, Pictures, Record, TestResult};
use crate::Context;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Which side's code runs: the student's exercise or the reference solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    Exercise,
    Solution,
}

impl Side {
    pub const ALL: [Side; 2] = [Side::Solution, Side::Exercise];

    pub fn name(self) -> &'static str {
        match self {
            Side::Exercise => "exercise",
            Side::Solution => "solution",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|side| side.name() == s)
    }

    /// The side's folder of crates at the workspace root.
    pub fn folder(self) -> &'static str {
        match self {
            Side::Exercise => "exercises",
            Side::Solution => "solutions",
        }
    }
}

static EDITION: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Makes this process the students' edition's (see `labs edition`): it holds
/// no solution, so the solution's side of everything is the exercise's own
/// (its GLSL too), and the reference is what the edition recorded.
pub fn set_edition() {
    EDITION.store(true, std::sync::atomic::Ordering::Relaxed);
}

/// Whether this process is the students' edition's ([`set_edition`]).
pub fn edition() -> bool {
    EDITION.load(std::sync::atomic::Ordering::Relaxed)
}

/// The file name `labs render` gives scene `scene` of lab `lab` drawn by `side`
/// (and `labs edition` the recorded reference's).
pub fn picture_file(lab: &str, scene: &str, side: Side) -> String {
    format!("{lab}.{scene}.{}.png", side.name())
}

/// The folder of a side's `tasks.glsl`: derived by the runner, never asked of
/// student code (which could point it at the solution's). In the students'
/// edition, the exercise's on both sides.
pub fn glsl_dir(lab: &str, side: Side) -> PathBuf {
    let side = if edition() { Side::Exercise } else { side };
    crate::assets::root()
        .join(side.folder())
        .join(lab)
        .join("shaders")
}

/// A lab as `labs list` shows it.
#[derive(Debug, Clone, Copy)]
pub struct Info {
    pub name: &'static str,
    pub title: &'static str,
    /// The slides it follows, by their titles in `course/slides.md`.
    pub slides: &'static str,
    /// The scenes `labs render` draws, in order (none for a lab not implemented yet).
    pub scenes: &'static [&'static str],
    /// Of `scenes`, those drawn from the trusted side's ground truth alone: a
    /// build without it (the students' edition) leaves them out of `labs
    /// render`'s full set and says why, as it cannot draw them.
    pub truth_scenes: &'static [&'static str],
}

/// One graded test: its dotted, stable name and its points.
#[derive(Debug, Clone, PartialEq)]
pub struct Test {
    pub name: String,
    pub points: f64,
}

/// A test as [`Probe::scene`] takes its second: its name within the lab and
/// its points.
pub fn test(name: &str, points: f64) -> (String, f64) {
    (name.to_string(), points)
}

/// A check's verdict on one test, bound to the test by its name.
#[derive(Debug, Clone)]
pub struct Verdict {
    pub test: String,
    pub passed: bool,
    pub message: String,
    pub pictures: Option<Pictures>,
}

impl Verdict {
    /// The verdict on `test` of what a check found.
    pub fn of(test: impl Into<String>, found: Finding) -> Self {
        Self {
            test: test.into(),
            passed: found.passed,
            message: found.message,
            pictures: found.pictures,
        }
    }
}

/// What a probe's run is handed: the side whose code runs, the tasks whose code
/// it grades, where each side's GLSL is, a GL context where the probe asked for
/// one, and its output folder.
pub struct Run<'a> {
    pub side: Side,
    /// The probe's tasks: the running side's code runs for these, the
    /// solution's for every other (see [`Run::code`]).
    pub own: &'a [&'static str],
    /// The running side's GLSL folder, its functions of tasks not in `own`
    /// already the solution's.
    pub glsl: &'a Path,
    pub gl: Option<&'a Context>,
    pub dir: &'a Path,
}

impl Run<'_> {
    pub fn gl(&self) -> Result<&Context, Failure> {
        self.gl
            .ok_or_else(|| Failure::Error("this probe needs GL and was given none".into()))
    }

    /// An empty record, named by the renderer where the probe has GL.
    pub fn record(&self) -> Record {
        Record::on(self.gl)
    }

    /// The code this probe runs: the running side's for its own tasks, the
    /// solution's for the others.
    pub fn code<'s, T: ?Sized>(&'s self, sides: &Sides<'s, T>) -> Mixed<'s, T> {
        Mixed {
            side: sides.of(self.side),
            solution: sides.solution,
            own: self.own,
        }
    }
}

/// What a probe's check is handed: both records, and where pictures go.
pub struct Check<'a> {
    pub reference: &'a Outcome,
    pub student: &'a Outcome,
    pub out: &'a Path,
}

type RunFn<'a> = Box<dyn Fn(&Run) -> Result<Record, Failure> + Sync + 'a>;
type CheckFn<'a> = Box<dyn Fn(&Check) -> Vec<Verdict> + Sync + 'a>;
type PiecesFn<'a> = Box<dyn Fn(&Outcome) -> Vec<(&'static str, Pieces)> + Sync + 'a>;

/// One probe, declared once: its name, whether it needs GL, the tasks whose code
/// it runs (one for a task's own tests, several for an end-to-end test), the
/// tests it grades with their points, how it runs (in a worker, on one side's
/// code) and how its two records are checked (in the grader, running no
/// student code).
pub struct Probe<'a> {
    pub name: String,
    pub gl: bool,
    pub tasks: Vec<&'static str>,
    pub tests: Vec<Test>,
    /// Record keys whose student values must be as many as the reference's
    /// before the check runs (see [`Probe::same_length`]).
    lengths: Vec<&'static str>,
    /// `lab.`, once [`probes`] has named the tests within their lab: the
    /// check's verdicts keep the names within the lab.
    prefix: String,
    run: RunFn<'a>,
    check: CheckFn<'a>,
    /// The record's keys and the pieces of them each test reads, where the
    /// probe is graded by digest ([`Probe::by_digest`]).
    digested: Option<(Vec<&'static str>, PiecesFn<'a>)>,
}

/// A probe being declared: its name, where it runs, its tasks and its tests,
/// before its run (see [`Probe::cpu`]).
pub struct Head {
    name: String,
    gl: bool,
    tasks: Vec<&'static str>,
    tests: Vec<Test>,
}

/// A probe declared up to its run; its check makes it a [`Probe`].
pub struct Ran<'a> {
    head: Head,
    run: RunFn<'a>,
}

impl Head {
    /// One more test of this probe, named within the lab, with its points.
    pub fn test(mut self, name: &str, points: f64) -> Self {
        self.tests.push(Test {
            name: name.to_string(),
            points,
        });
        self
    }

    /// Tests of this probe from a table of names and points.
    pub fn tests<N: AsRef<str>, T: std::borrow::Borrow<(N, f64)>>(
        self,
        table: impl IntoIterator<Item = T>,
    ) -> Self {
        table.into_iter().fold(self, |head, t| {
            let (name, points) = t.borrow();
            head.test(name.as_ref(), *points)
        })
    }

    /// How the probe runs, in a worker, on one side's code.
    pub fn run<'a>(self, run: impl Fn(&Run) -> Result<Record, Failure> + Sync + 'a) -> Ran<'a> {
        Ran {
            head: self,
            run: Box::new(run),
        }
    }

    /// A run that records one list of numbers under `key`: `values` computes
    /// them with the running side's code, its panics caught as that code's
    /// failure (`todo!()`: not implemented).
    pub fn values<'a>(
        self,
        key: &'static str,
        values: impl Fn(&Run) -> Result<Vec<f32>, Failure> + Sync + 'a,
    ) -> Ran<'a> {
        self.run(move |r: &Run| {
            let v = crate::grading::catch(|| values(r))??;
            Ok(r.record().with(key, v))
        })
    }

    /// A run that records under `key` the numbers that `values` computes with
    /// the code this probe runs of `tasks` ([`Run::code`]), on the CPU.
    pub fn computes<'a, T: ?Sized + Sync + 'a>(
        self,
        key: &'static str,
        tasks: &'a Sides<'a, T>,
        values: impl Fn(&Mixed<'_, T>) -> Vec<f32> + Sync + 'a,
    ) -> Ran<'a> {
        self.values(key, move |r| Ok(values(&r.code(tasks))))
    }

    /// [`Head::computes`] case by case: `cases` draws the probe's inputs (in
    /// the worker, from its seed), `each` runs the code on one of them, and
    /// the record holds every case's numbers one after the other.
    pub fn computes_each<'a, T: ?Sized + Sync + 'a, C, N: crate::grading::numbers::Numbers>(
        self,
        key: &'static str,
        tasks: &'a Sides<'a, T>,
        cases: impl Fn() -> Vec<C> + Sync + 'a,
        each: impl Fn(&Mixed<'_, T>, C) -> N + Sync + 'a,
    ) -> Ran<'a> {
        self.computes(key, tasks, move |code| {
            crate::grading::numbers::flat(cases().into_iter().map(|c| each(code, c)))
        })
    }
}

impl<'a> Ran<'a> {
    /// Numbers that only the trusted side computes, after the run, from the
    /// probe's cases: the answers its check compares with (`c.reference.truth(key)`),
    /// in f64. They are kept with the reference's outcome, so that a grading
    /// from recorded outcomes (`labs grade --recorded`) compares with them
    /// without the code that computes them.
    pub fn expects(self, key: &'static str, truth: impl Fn() -> Vec<f64> + Sync + 'a) -> Self {
        let Ran { head, run } = self;
        Ran {
            head,
            run: Box::new(move |r: &Run| {
                let mut record = run(r)?;
                if r.side == Side::Solution {
                    record.truth.insert(key.to_string(), truth());
                }
                Ok(record)
            }),
        }
    }

    /// The check of a probe of one test: its finding is that test's verdict.
    pub fn check(self, check: impl Fn(&Check) -> Finding + Sync + 'a) -> Probe<'a> {
        assert!(
            self.head.tests.len() == 1,
            "probe `{}`: `check` binds one test, and it has {}; use `verdicts`",
            self.head.name,
            self.head.tests.len()
        );
        let bound = self.head.tests[0].name.clone();
        self.verdicts(move |c| vec![Verdict::of(bound.clone(), check(c))])
    }

    /// The check of a probe of several tests: a verdict per test, each bound
    /// to its test by name.
    pub fn verdicts(self, check: impl Fn(&Check) -> Vec<Verdict> + Sync + 'a) -> Probe<'a> {
        let Head {
            name,
            gl,
            tasks,
            tests,
        } = self.head;
        Probe {
            name,
            gl,
            tasks,
            tests,
            lengths: vec![],
            prefix: String::new(),
            run: self.run,
            check: Box::new(check),
            digested: None,
        }
    }
}

impl<'a> Probe<'a> {
    /// The declaration of a probe that runs on the CPU alone, running the code
    /// of `tasks` (one for a task's own tests, several for an end-to-end test).
    pub fn cpu(name: impl Into<String>, tasks: &[&'static str]) -> Head {
        Self::head(name.into(), false, tasks)
    }

    /// The declaration of a probe that runs on a worker with a GL context.
    pub fn gl(name: impl Into<String>, tasks: &[&'static str]) -> Head {
        Self::head(name.into(), true, tasks)
    }

    fn head(name: String, gl: bool, tasks: &[&'static str]) -> Head {
        Head {
            name,
            gl,
            tasks: tasks.to_vec(),
            tests: vec![],
        }
    }

    /// The probe `scene.<name>` of a named scene, on GL, running `tasks`' code:
    /// its picture against the reference's, `scene.end_to_end.<name>` (1 point),
    /// and a second test where one is given with its points (in most labs
    /// `scene.truth.<name>`, the picture against the exact scene). `check` finds
    /// both; its second finding is not used without a second test.
    pub fn scene(
        name: &str,
        tasks: &[&'static str],
        second: Option<(String, f64)>,
        run: impl Fn(&Run) -> Result<Record, Failure> + Sync + 'a,
        check: impl Fn(&Check) -> (Finding, Option<Finding>) + Sync + 'a,
    ) -> Self {
        let first = format!("scene.end_to_end.{name}");
        let mut head = Self::gl(format!("scene.{name}"), tasks).test(&first, 1.0);
        if let Some((test, points)) = &second {
            head = head.test(test, *points);
        }
        head.run(run).verdicts(move |c| {
            let (image, other) = check(c);
            let mut v = vec![Verdict::of(first.clone(), image)];
            if let (Some((test, _)), Some(found)) = (&second, other) {
                v.push(Verdict::of(test.clone(), found));
            }
            v
        })
    }

    /// This probe with `keys` checked by the grader before its check runs: the
    /// student's record holds as many values under each as the reference's, or
    /// every test of the probe fails with "expected N values, got M" (a task
    /// that returned too few or too many answers per case), and the check is
    /// written for records of the right length.
    pub fn same_length(mut self, keys: &[&'static str]) -> Self {
        self.lengths.extend_from_slice(keys);
        self
    }

    /// This probe graded by digest ([`crate::grading::digests`]): `pieces`
    /// gives, for each test it grades so (named within the lab), the pieces of
    /// one side's outcome that the test compares with the reference's, folded
    /// where the task allows several answers; `keys` are the record's values
    /// they are read from. The check must pass those tests exactly where every
    /// piece equals the reference's; the students' edition records their
    /// digests in place of `keys`, and grades the probe's other tests by its
    /// check.
    pub fn by_digest(
        mut self,
        keys: &[&'static str],
        pieces: impl Fn(&Outcome) -> Vec<(&'static str, Pieces)> + Sync + 'a,
    ) -> Self {
        self.digested = Some((keys.to_vec(), Box::new(pieces)));
        self
    }

    /// `reference` as the students' edition records it, where this probe is
    /// graded by digest: the digests of its pieces in place of the values they
    /// are read from.
    pub fn digested(&self, reference: &Outcome) -> Option<Outcome> {
        let (keys, pieces) = self.digested.as_ref()?;
        let mut o = reference.clone();
        o.record.digests = digests::of(owned(pieces(reference)));
        o.record.values.retain(|k, _| !keys.contains(&k.as_str()));
        Some(o)
    }

    pub fn run(&self, r: &Run) -> Result<Record, Failure> {
        (self.run)(r)
    }

    /// This probe's tests named `lab.test`, as the grader and the reports name them.
    fn in_lab(mut self, lab: &str) -> Self {
        self.prefix = format!("{lab}.");
        for t in &mut self.tests {
            t.name = format!("{}{}", self.prefix, t.name);
        }
        self
    }

    /// Whether `verdict` is on `test` (named within the lab, as checks name it).
    fn judges(&self, verdict: &Verdict, test: &Test) -> bool {
        test.name
            .strip_prefix(self.prefix.as_str())
            .is_some_and(|name| name == verdict.test)
    }

    /// Grades this probe's tests: a missing reference or a failed student run
    /// fails them all with the reason; otherwise each test takes the verdict that
    /// names it. A test without a verdict fails (a grader bug, reported as such).
    pub fn grade(
        &self,
        reference: Result<&Outcome, &Failure>,
        student: Result<&Outcome, &Failure>,
        out: &Path,
    ) -> Vec<TestResult> {
        let each = |f: &dyn Fn(&Test) -> TestResult| self.tests.iter().map(f).collect();
        let reference = match reference {
            Ok(r) => r,
            Err(f) => {
                return each(&|t| {
                    TestResult::new(&t.name, t.points, false, format!("the reference solution has no result for this test ({}); run `labs grade --reference`", f.message()))
                })
            }
        };
        let student = match student {
            Ok(s) => s,
            Err(f) => {
                let lab = self.prefix.trim_end_matches('.');
                let message = match f {
                    Failure::NotImplemented(m) => match sibling(lab, m) {
                        Some(other) => format!(
                            "this lab builds on {other}'s tasks, and one of them is not done yet: {m}"
                        ),
                        // An end-to-end test says what it needs, then what is missing.
                        None if self.tasks.len() > 1 => {
                            format!("this test needs {}; {}", quoted(&self.tasks), f.message())
                        }
                        None => f.message(),
                    },
                    _ => f.message(),
                };
                return each(&|t| TestResult::new(&t.name, t.points, false, message.clone()));
            }
        };
        // A reference graded by digest has no values under the digested keys.
        let by_digest = (self.digested.as_ref()).filter(|_| !reference.record.digests.is_empty());
        let digested = |key: &str| by_digest.is_some_and(|(keys, _)| keys.contains(&key));
        for key in self.lengths.iter().filter(|k| !digested(k)) {
            let (want, got) = (reference.get(key).len(), student.get(key).len());
            if want != got {
                let message = format!("expected {want} values, got {got}");
                return each(&|t| TestResult::new(&t.name, t.points, false, message.clone()));
            }
        }
        // A check that draws the probe's inputs again reads those the reference
        // made with an answer, where this build cannot make them.
        crate::grading::inputs::provide(&reference.record.inputs);
        let mut verdicts = (self.check)(&Check {
            reference,
            student,
            out,
        });
        if let Some((_, pieces)) = by_digest {
            // The tests graded by digest take their verdict from the digests.
            let found = digests::findings(&reference.record.digests, owned(pieces(student)));
            verdicts.retain(|v| !found.iter().any(|(t, _)| *t == v.test));
            verdicts.extend(found.into_iter().map(|(t, f)| Verdict::of(t, f)));
        }
        self.results(verdicts)
    }

    /// Each test with the verdict that names it.
    fn results(&self, verdicts: Vec<Verdict>) -> Vec<TestResult> {
        let each = |f: &dyn Fn(&Test) -> TestResult| self.tests.iter().map(f).collect();
        debug_assert!(
            verdicts
                .iter()
                .all(|v| self.tests.iter().any(|t| self.judges(v, t))),
            "probe {}: a verdict names a test it does not declare",
            self.name
        );
        each(&|t| match verdicts.iter().find(|v| self.judges(v, t)) {
            Some(v) => TestResult {
                pictures: v.pictures.clone(),
                ..TestResult::new(&t.name, t.points, v.passed, v.message.clone())
            },
            None => TestResult::new(
                &t.name,
                t.points,
                false,
                "error: the grader gave this test no verdict (a bug of the lab's grader)".into(),
            ),
        })
    }
}

/// A lab's probes as the grader, the reports and the tests know them: its
/// [`Lab::probes`], each test named `lab.test` (`refraction.refract.cases`).
pub fn probes<'a>(lab: &'a dyn Lab) -> Vec<Probe<'a>> {
    let name = lab.info().name;
    lab.probes().into_iter().map(|p| p.in_lab(name)).collect()
}

/// The other lab whose exercise a `todo!()` stood in (its location, as
/// [`crate::grading::catch`] writes it, in `exercises/<lab>/`), where not `lab`.
#[doc(hidden)]
pub fn sibling<'m>(lab: &str, message: &'m str) -> Option<&'m str> {
    let (_, at) = message.rsplit_once("(at ")?;
    let other = at
        .split(['/', '\\'])
        .skip_while(|p| *p != "exercises")
        .nth(1)?;
    (other != lab).then_some(other)
}

/// "`a`, `b` and `c`".
pub fn quoted(names: &[&str]) -> String {
    let q: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match q.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => q.concat(),
    }
}

/// A picture of a scene and its notes (the tasks not done yet, NaN pixels).
pub type Rendered = crate::Result<(image::RgbaImage, Vec<String>)>;

/// [`Lab::render`]'s answer: `image` and `notes`, and a note where pixels are
/// NaN or infinite.
pub fn rendered(image: image::RgbaImage, mut notes: Vec<String>, nan_pixels: usize) -> Rendered {
    if nan_pixels > 0 {
        notes.push(format!("{nan_pixels} pixels are NaN or infinite"));
    }
    Ok((image, notes))
}

/// What [`crate::lab!`] writes for a lab from its declaration: its `INFO`, its
/// Rust trait's tasks, and the lab on a mixed exercise side.
pub trait Declared {
    fn info(&self) -> Info;

    /// Its Rust trait's methods and whether each is given (the trait's
    /// `RUST_TASKS`, see [`crate::tasks!`]).
    fn rust_tasks(&self) -> &'static [(&'static str, bool)];

    /// Calls `then` with this lab whose exercise side runs the exercise crate's
    /// code for the Rust tasks in `exercise` and the solution crate's for the
    /// others (a [`Mixed`] exercise side): for the test of partial credit.
    fn mixing(&self, exercise: &[&str], then: &mut dyn FnMut(&dyn Lab));

    /// Each Rust task's arguments, and which an argument mutant can change
    /// (the trait's `rust_arguments`).
    #[doc(hidden)]
    fn rust_arguments(&self) -> mixed::Arguments;

    /// Calls `then` with this lab whose exercise side is the solution with
    /// `change` made to `task`'s arguments ([`mixed::Fixed`]): for the test
    /// that every argument of every task is graded.
    #[doc(hidden)]
    fn fixing(&self, task: &str, change: mixed::Change, then: &mut dyn FnMut(&dyn Lab));
}

/// Everything the CLI, the worker, the grader, the submission builder, the
/// launcher and the tests need of a lab (after wgpu's `Example` and bevy's
/// `Material`): a lab's `impl Lab` names the hooks it provides; the others keep
/// their defaults, written here. The runners in this module and in the `labs`
/// binary do the rest.
pub trait Lab: Declared + Sync {
    /// Every probe, in grading order, its tests named within the lab
    /// (`scene.end_to_end.front`): [`probes`] prefixes them with the lab's name.
    fn probes(&self) -> Vec<Probe<'_>>;

    /// Renders `scene` (one of [`Info::scenes`]) with `side`'s code, leniently: a
    /// task not done yet becomes a note, not an error. By default, a lab draws
    /// no scenes.
    fn render(&self, _gl: &Context, _side: Side, scene: &str, _size: (u32, u32)) -> Rendered {
        Err(crate::err!(
            "lab `{}` draws no scenes (asked for `{scene}`)",
            self.info().name
        ))
    }

    /// `labs bench` on `gl`: writes its CSV and plots into `out`, which exists.
    /// By default, a lab has no benchmark.
    fn bench(&self, _gl: &Context, _out: &Path) -> crate::Result<()> {
        Err(crate::err!("lab `{}` has no benchmark", self.info().name))
    }

    /// `labs run`: the lab in a window, `side` against the solution. By
    /// default, its named scenes side by side, drawn by [`Lab::render`].
    fn window(&self, side: Side) -> crate::Result<()> {
        crate::compare_view::scenes(self, side)
    }

    /// Every task, Rust then GLSL: the trait's tasks and the functions the
    /// skeleton's `tasks.glsl` marks `#pragma labs_todo`.
    fn tasks(&self) -> Vec<String> {
        let skeleton = glsl_dir(self.info().name, Side::Exercise).join("tasks.glsl");
        let glsl = std::fs::read_to_string(skeleton).unwrap_or_default();
        names(self.rust_tasks())
            .into_iter()
            .map(String::from)
            .chain(splice::todo_names(&glsl))
            .collect()
    }

    /// The folder of `side`'s GLSL tasks.
    fn glsl(&self, side: Side) -> PathBuf {
        glsl_dir(self.info().name, side)
    }
}

/// Runs `probe` of `lab` in this process on `side`'s code with its GLSL from
/// `glsl` (the exercise's with the functions of the tasks the probe does not
/// grade taken from the solution's), `gl` only where the probe asked for GL:
/// the in-process grader's (the project's tests); grading workers run [`run_mixed`].
pub fn run_probe(
    lab: &dyn Lab,
    probe: &Probe,
    side: Side,
    glsl: &Path,
    gl: Option<&Context>,
    dir: &Path,
) -> Result<Record, Failure> {
    let glsl = match side {
        Side::Solution => glsl.to_path_buf(),
        Side::Exercise => mixed_glsl(lab, probe, glsl, &dir.join("glsl"))?,
    };
    run_mixed(probe, side, &glsl, gl, dir)
}

/// [`run_probe`] on GLSL mixed already: a grading worker's, which the grader
/// mixed from the files it read before any student code ran.
pub fn run_mixed(
    probe: &Probe,
    side: Side,
    glsl: &Path,
    gl: Option<&Context>,
    dir: &Path,
) -> Result<Record, Failure> {
    // A panic the probe's own `catch`es did not meet (a sibling lab's task
    // that the scaffold calls, a `todo!()` there) is the probe's failure, not
    // the end of its worker.
    crate::grading::catch(|| {
        probe.run(&Run {
            side,
            own: &probe.tasks,
            glsl,
            gl: gl.filter(|_| probe.gl),
            dir,
        })
    })
    .and_then(|record| record)
}

/// The GLSL folder a probe of the exercise runs: `exercise`'s `tasks.glsl` with
/// the functions of the tasks the probe does not grade spliced in from the
/// solution's, written under `into` (the grader does the same in memory).
pub fn mixed_glsl(
    lab: &dyn Lab,
    probe: &Probe,
    exercise: &Path,
    into: &Path,
) -> Result<PathBuf, Failure> {
    splice::splice_dir(exercise, &lab.glsl(Side::Solution), &probe.tasks, into)
        .map_err(Failure::from)
}

/// Runs the probes of `lab` that `keep` selects twice in this process, the
/// solution's as the reference and the exercise's (with its GLSL from
/// `exercise_glsl`) as the student's, and grades them: for the project's own
/// tests of a lab's grader. `labs grade` never runs student code in-process.
pub fn grade_in_process(
    lab: &dyn Lab,
    gl: &Context,
    keep: impl Fn(&str) -> bool,
    exercise_glsl: &Path,
    work: &Path,
) -> Vec<TestResult> {
    grade_against(&Reference::new(), lab, gl, keep, exercise_glsl, work)
}

/// The reference's outcomes of one lab's probes, each run once in this process
/// (or read from a recording) and kept: for a mistake catalogue, which grades
/// many exercises of a lab against the same solution. Hold one per lab, for
/// labs whose solution side is that lab's solution.
pub struct Reference {
    outcomes: std::sync::Mutex<std::collections::BTreeMap<String, Arc<Result<Outcome, Failure>>>>,
    /// The probes whose outcomes were recorded and read back whole.
    recorded: std::sync::Mutex<std::collections::BTreeSet<String>>,
    /// The lab's folder of a `labs record`, whose outcomes are read in place
    /// of running the solution.
    from: Option<PathBuf>,
}

impl Reference {
    pub const fn new() -> Self {
        Self {
            outcomes: std::sync::Mutex::new(std::collections::BTreeMap::new()),
            recorded: std::sync::Mutex::new(std::collections::BTreeSet::new()),
            from: None,
        }
    }

    /// The outcomes that `labs record` wrote for one lab under `dir`
    /// (`<recording>/<lab>`), each read the first time it is asked for: the
    /// solution's outcomes as `labs grade --recorded` grades against them,
    /// with no run of the solution.
    pub fn read_from(dir: PathBuf) -> Self {
        Self {
            from: Some(dir),
            ..Self::new()
        }
    }

    /// Saves `outcome` of `probe` under `dir` and reads it back, the first
    /// time it is asked for; panics where what comes back differs (a record
    /// that `labs record` would not keep whole, so that `labs grade --recorded`
    /// would grade otherwise).
    fn recorded(&self, probe: &str, outcome: &Outcome, dir: &Path) {
        let mut kept = self.recorded.lock().unwrap_or_else(|e| e.into_inner());
        if kept.insert(probe.to_string()) {
            let at = dir.join(probe);
            outcome.save_packed(&at).expect("the outcome is saved");
            let back = Outcome::load(&at).expect("the saved outcome is read back");
            if let Some(difference) = outcome.differs_from(&back) {
                panic!(
                    "probe `{probe}`: its outcome, recorded and read back, differs: {difference}"
                );
            }
        }
    }

    /// The outcome of `probe`, run by `run` the first time it is asked for.
    fn of(
        &self,
        probe: &str,
        run: impl FnOnce() -> Result<Outcome, Failure>,
    ) -> Arc<Result<Outcome, Failure>> {
        let kept = self.lock().get(probe).cloned();
        kept.unwrap_or_else(|| {
            let outcome = Arc::new(run());
            self.lock().insert(probe.to_string(), outcome.clone());
            outcome
        })
    }

    fn lock(
        &self,
    ) -> std::sync::MutexGuard<'_, std::collections::BTreeMap<String, Arc<Result<Outcome, Failure>>>>
    {
        self.outcomes.lock().unwrap_or_else(|e| e.into_inner())
    }
}

impl Default for Reference {
    fn default() -> Self {
        Self::new()
    }
}

/// [`grade_in_process`] with the reference's outcomes taken from `reference`
/// (and kept there): one lab's mistakes graded against one run of its solution.
pub fn grade_against(
    reference: &Reference,
    lab: &dyn Lab,
    gl: &Context,
    keep: impl Fn(&str) -> bool,
    exercise_glsl: &Path,
    work: &Path,
) -> Vec<TestResult> {
    let solution_glsl = lab.glsl(Side::Solution);
    let mut out = Vec::new();
    for probe in probes(lab).iter().filter(|p| keep(&p.name)) {
        let run = |side: Side, role: &str, glsl: &Path| {
            let dir = work.join(role).join(&probe.name);
            let _ = std::fs::create_dir_all(&dir);
            run_probe(lab, probe, side, glsl, Some(gl), &dir)
                .and_then(|r| Outcome::from_record(r, &dir))
        };
        let want = reference.of(&probe.name, || match &reference.from {
            Some(dir) => Outcome::load_recorded(&dir.join(&probe.name)),
            None => run(Side::Solution, "reference", &solution_glsl),
        });
        if let (Ok(outcome), None) = (want.as_ref(), &reference.from) {
            // What `labs grade --recorded` grades against must be this outcome.
            reference.recorded(&probe.name, outcome, &work.join("recorded"));
        }
        let got = run(Side::Exercise, "student", exercise_glsl);
        let graded = probe.grade(want.as_ref().as_ref(), got.as_ref(), &work.join("pictures"));
        let want = want.as_ref().as_ref().ok();
        if let Some(digested) = want.and_then(|w| probe.digested(w)) {
            let by_digest = probe.grade(Ok(&digested), got.as_ref(), &work.join("digested"));
            agree("by their check", "by digest", &graded, &by_digest);
        }
        // The edition's slack on pictures ([`crate::grading::CROSS_CPU_LEVELS`])
        // only passes more: graded again where a picture test failed.
        if let Some(w) = want.filter(|_| graded.iter().any(|t| !t.passed() && t.pictures.is_some()))
        {
            let mut portable = w.clone();
            portable.record.portable = true;
            let slack = probe.grade(Ok(&portable), got.as_ref(), &work.join("portable"));
            agree("here", "against a portable recording", &graded, &slack);
        }
        out.extend(graded);
    }
    out
}

/// Panics where the students' edition's grading of a probe (by digest,
/// [`Probe::by_digest`], or with another CPU's slack on pictures) passes
/// another test than the full grader does.
fn agree(full: &str, edition: &str, graded: &[TestResult], theirs: &[TestResult]) {
    let differ: Vec<String> = graded
        .iter()
        .zip(theirs)
        .filter(|(f, s)| f.passed() != s.passed())
        .map(|(f, s)| {
            format!(
                "{}: {full} {:?}, {edition} {:?}",
                f.name, f.output, s.output
            )
        })
        .collect();
    assert!(
        differ.is_empty(),
        "{} tests graded otherwise {edition} than {full}: {differ:?}",
        differ.len()
    );
}

/// A probe's pieces with their tests' names owned.
fn owned(pieces: Vec<(&'static str, Pieces)>) -> Vec<(String, Pieces)> {
    pieces
        .into_iter()
        .map(|(t, p)| (t.to_string(), p))
        .collect()
}

/// Both sides' implementations of a lab's tasks: the exercise crate's and the
/// solution crate's, handed in by the `labs` binary's table (the scaffold never
/// names either crate).
pub struct Sides<'a, T: ?Sized> {
    pub exercise: &'a T,
    pub solution: &'a T,
}

impl<'a, T: ?Sized> Sides<'a, T> {
    pub fn of(&self, side: Side) -> &'a T {
        match side {
            Side::Exercise => self.exercise,
            Side::Solution => self.solution,
        }
    }

    /// A window's two sides, each with its GLSL folder: `side` (the one shown)
    /// and the solution (the reference), of lab `lab`.
    pub fn shown(&self, side: Side, lab: &str) -> [(&'a T, PathBuf); 2] {
        [side, Side::Solution].map(|s| (self.of(s), glsl_dir(lab, s)))
    }
}
