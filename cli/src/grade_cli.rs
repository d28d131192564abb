//! `labs grade`: this project's exercises, one submission, or a whole class.

use crate::{grade, submission};
use framework::grading::{Results, TestResult};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

#[derive(clap::Args)]
pub struct GradeArgs {
    /// Labs to grade (default: every implemented lab).
    labs: Vec<String>,
    /// Grade the reference solutions themselves; they must score 100%. Their
    /// outcomes are the reference's, run once (or taken from the cache); with
    /// --recorded, they run here and are graded against the recording.
    #[arg(long, conflicts_with_all = ["submission", "class"])]
    reference: bool,
    /// A student's copy of the project (or of its `exercises/`), built in a scratch copy.
    #[arg(long, conflicts_with = "class")]
    submission: Option<PathBuf>,
    /// A folder of submissions, one folder (or git checkout) per student.
    #[arg(long)]
    class: Option<PathBuf>,
    /// Where to write Gradescope's results.json (default: OUT/results.json).
    #[arg(long, conflicts_with = "class")]
    json: Option<PathBuf>,
    /// Folder for the report, pictures and worker logs (with --class: one folder per student and summary.csv).
    #[arg(long, default_value = "out/grade")]
    out: PathBuf,
    /// Worker processes at once (default: the number of cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Seconds one probe of student code may run before it is stopped.
    #[arg(long, default_value_t = 60)]
    timeout: u64,
    /// A JSON object from test-name prefixes to Gradescope visibility
    /// (`hidden`, `after_due_date`, `after_published`, `visible`); the longest prefix wins.
    #[arg(long)]
    visibility: Option<PathBuf>,
    /// GiB of address space one probe of student code may use.
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u64).range(1..))]
    memory_gib: u64,
    /// MiB of writable memory one probe of a worker may use (its heap and
    /// private writable mappings, `RLIMIT_DATA`): under a container's memory,
    /// so that a runaway probe fails alone.
    #[arg(long, default_value_t = 2048, value_parser = clap::value_parser!(u64).range(64..))]
    data_mib: u64,
    /// Official grades: refuse any GL driver but Mesa's llvmpipe, whose behaviour
    /// the expected results rely on (implied by --class; the Gradescope bundle passes it).
    #[arg(long)]
    official: bool,
    /// Grade on whatever driver there is, even with --official or --class.
    #[arg(long)]
    any_driver: bool,
    /// When the grader runs as root: the unprivileged user student code runs as.
    #[arg(long, default_value = "nobody")]
    worker_user: String,
    /// Run the reference solutions again rather than take their outcomes from
    /// the cache of earlier gradings (target/labs-cache/reference), and keep
    /// what they give there anew.
    #[arg(long)]
    fresh_reference: bool,
    /// The seed of the probes' random cases: `0`, the public cases that every
    /// copy of the labs draws (what students grade at home); any other number or
    /// word, a draw of its own (the server's hidden tests); `random`, one chosen
    /// now. Without it, the `LABS_SEED` variable's, else 0. It is written into results.json (`extra_data.seed`) and the report,
    /// so that a regrade with it draws the same cases.
    #[arg(long)]
    seed: Option<String>,
    /// With --class: each student's cases drawn from a seed of their own, made
    /// from --seed's (or `class`) and the student's folder name, and written
    /// into their results.json: no two students share a table of answers.
    #[arg(long, requires = "class")]
    seed_per_student: bool,
    /// Grade against the reference's outcomes that `labs record` wrote in this
    /// folder (the public cases) rather than run the reference solutions: how a
    /// copy of the labs without their solutions grades.
    #[arg(long)]
    recorded: Option<PathBuf>,
    /// The results file's format: Gradescope's, or PrairieLearn's (score in
    /// [0, 1]; a submission that does not build is not gradable).
    #[arg(long, value_enum, default_value_t = Format::Gradescope)]
    format: Format,
}

/// What results.json is written for.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    Gradescope,
    Prairielearn,
}

impl GradeArgs {
    /// What `cargo run --release` without a display grades.
    pub fn default_tour() -> Self {
        Self {
            labs: vec![],
            reference: false,
            submission: None,
            class: None,
            json: None,
            visibility: None,
            out: "out/grade".into(),
            jobs: None,
            timeout: 60,
            memory_gib: 8,
            data_mib: 2048,
            official: false,
            any_driver: false,
            worker_user: "nobody".into(),
            fresh_reference: false,
            seed: None,
            seed_per_student: false,
            recorded: None,
            format: Format::Gradescope,
        }
    }

    /// Grading options; `exercises`: the graded side's `exercises/` folder
    /// (`None`: this checkout's), `guard`: the submissions' folders.
    fn options(
        &self,
        out: &Path,
        exercises: Option<PathBuf>,
        guard: Vec<PathBuf>,
    ) -> Result<grade::Options, String> {
        let labs = if self.labs.is_empty() {
            crate::labs().to_vec()
        } else {
            self.labs
                .iter()
                .map(|l| crate::find(l))
                .collect::<Result<_, _>>()?
        };
        Ok(grade::Options {
            labs,
            reference: self.reference,
            jobs: self
                .jobs
                .unwrap_or_else(|| std::thread::available_parallelism().map_or(2, |n| n.get())),
            out: out.to_path_buf(),
            timeout: Duration::from_secs(self.timeout),
            memory_limit: self.memory_gib << 30,
            data_limit: self.data_mib << 20,
            student_exe: None,
            exercises: exercises.unwrap_or_else(|| framework::assets::root().join("exercises")),
            guard,
            worker_user: self.worker_user.clone(),
            fresh_reference: self.fresh_reference,
            recorded: self.recorded.clone(),
        })
    }
}

/// Official grades come from llvmpipe: the grading context must be Mesa's
/// software rasteriser (the workers open theirs the same way).
fn official_driver() -> Result<(), String> {
    let ctx = framework::context::HeadlessContext::new()?;
    if ctx.renderer.contains("llvmpipe") {
        return Ok(());
    }
    Err(format!(
        "official grading runs on Mesa's llvmpipe, whose behaviour the expected results rely on; this machine's grading context is {}. Grade on llvmpipe (the project's Dockerfile), or pass --any-driver for indicative grades",
        ctx.describe()
    ))
}

pub fn run(mut args: GradeArgs) -> Result<(), String> {
    if crate::course().edition {
        edition(&mut args)?;
    }
    if let Some(seed) = &args.seed {
        choose_seed(seed)?;
    }
    if args.recorded.is_some() && framework::rng::case_seed() != 0 {
        return Err(
            "--recorded grades the public cases, which are seed 0: a recording holds no other seed's outcomes"
                .into(),
        );
    }
    if (args.official || args.class.is_some()) && !args.any_driver {
        official_driver()?;
    }
    if let Some(class) = &args.class {
        return grade_class(&args, class);
    }
    let mut results = match &args.submission {
        Some(dir) => grade_submission(&args, dir, &args.out)?,
        None => grade::grade(&args.options(&args.out, None, vec![])?)?,
    };
    if let Some(path) = &args.visibility {
        apply_visibility(&mut results, path)?;
    }
    let json = args
        .json
        .clone()
        .unwrap_or_else(|| args.out.join("results.json"));
    write_outputs(&results, &args.out, &json, args.format)?;
    // A closed pipe (`labs grade | head`) is not an error: the files are written.
    let summary = format!(
        "{}wrote {} and {}\n",
        grade::table(&results),
        json.display(),
        args.out.join("report.html").display()
    );
    let _ = std::io::Write::write_all(&mut std::io::stdout(), summary.as_bytes());
    if args.reference {
        let failed = grade::failures(&results);
        if !failed.is_empty() {
            let names: Vec<&str> = failed.iter().map(|t| t.name.as_str()).collect();
            return Err(format!(
                "the reference solutions fail {} tests: {}",
                failed.len(),
                names.join(", ")
            ));
        }
    }
    Ok(())
}

/// The students' edition grades this checkout's exercises on the public
/// cases, against the recording it holds: it has no reference to run.
fn edition(args: &mut GradeArgs) -> Result<(), String> {
    let refused = [
        (args.reference, "--reference"),
        (args.submission.is_some(), "--submission"),
        (args.class.is_some(), "--class"),
        (args.fresh_reference, "--fresh-reference"),
    ];
    if let Some((_, flag)) = refused.iter().find(|r| r.0) {
        return Err(format!(
            "{flag}: the students' edition grades your exercises against the recorded reference only"
        ));
    }
    if args
        .seed
        .as_deref()
        .is_some_and(|s| framework::rng::parse_seed(s) != 0)
    {
        return Err(
            "--seed: the students' edition holds the public cases' reference (seed 0); the server draws the hidden ones"
                .into(),
        );
    }
    let recorded = framework::assets::root().join("recorded");
    if !recorded.join("recorded.json").is_file() {
        return Err(format!(
            "{}: the recorded reference is missing; the edition's repository holds it",
            recorded.display()
        ));
    }
    args.recorded.get_or_insert(recorded);
    Ok(())
}

/// Makes `text` (see `--seed`) the seed of this process's cases and its
/// workers'. Before anything draws a case: the seed is read once.
fn choose_seed(text: &str) -> Result<(), String> {
    let seed = match text.trim() {
        "random" => {
            let now = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos() as u64);
            framework::rng::Rng::new(now ^ u64::from(std::process::id()))
                .next_u64()
                .max(1)
        }
        t => framework::rng::parse_seed(t),
    };
    // Set before the grading's threads start: `set_var` is not thread-safe.
    std::env::set_var(framework::rng::SEED_VARIABLE, seed.to_string());
    if framework::rng::case_seed() != seed {
        return Err(format!(
            "the cases' seed was read before --seed {text} was applied (from {}); unset it",
            framework::rng::SEED_VARIABLE
        ));
    }
    Ok(())
}

/// Sets each test's visibility from the longest matching prefix in the file.
fn apply_visibility(results: &mut Results, path: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let map: std::collections::BTreeMap<String, String> = serde_json::from_str(&text)
        .map_err(|e| format!("{}: line {}: {e}", path.display(), e.line()))?;
    const KNOWN: [&str; 4] = ["visible", "hidden", "after_due_date", "after_published"];
    if let Some((k, v)) = map.iter().find(|(_, v)| !KNOWN.contains(&v.as_str())) {
        return Err(format!(
            "{}: `{k}`: visibility `{v}` is not one of {}",
            path.display(),
            KNOWN.join(", ")
        ));
    }
    for t in &mut results.tests {
        if let Some((_, v)) = map
            .iter()
            .filter(|(k, _)| t.name.starts_with(k.as_str()))
            .max_by_key(|(k, _)| k.len())
        {
            t.visibility = v.clone();
        }
    }
    Ok(())
}

fn write_outputs(results: &Results, out: &Path, json: &Path, format: Format) -> Result<(), String> {
    match format {
        Format::Gradescope => grade::write_json(results, json)?,
        Format::Prairielearn => {
            let value = crate::prairielearn::results_json(results);
            grade::write_value(&value, json)?
        }
    }
    grade::write_report(results, out)?;
    // With each test's pictures: what the window shows when a test is clicked.
    let tests = out.join("tests.json");
    let text = serde_json::to_string(results).map_err(|e| e.to_string())?;
    std::fs::write(&tests, text).map_err(|e| format!("{}: {e}", tests.display()))?;
    Ok(())
}

/// Builds and grades one submission. A submission that does not build scores 0
/// on every test, each saying why; that is a result, not an error.
fn grade_submission(args: &GradeArgs, dir: &Path, out: &Path) -> Result<Results, String> {
    submission::exercises_of(dir)?;
    let (slot, target) = submission::build_dirs();
    // The build folders (the trusted binary, the solutions compiled), the
    // reports of earlier students, and the submissions themselves.
    let mut guard = vec![dir.to_path_buf(), target.clone(), args.out.clone()];
    guard.extend(args.class.clone());
    let opts = args.options(out, Some(slot.join("exercises")), guard)?;
    match submission::build(dir, &slot, &target) {
        Ok(built) => grade::grade(&grade::Options {
            student_exe: Some(built.exe),
            ..opts
        }),
        Err(message) => {
            let tests: Vec<TestResult> = opts
                .labs
                .iter()
                .flat_map(|lab| {
                    framework::lab::probes(*lab)
                        .into_iter()
                        .flat_map(|p| p.tests)
                })
                .map(|t| TestResult::new(&t.name, t.points, false, message.clone()))
                .collect();
            Ok(Results {
                unbuildable: Some(message),
                ..Results::new(tests, "(not run: the submission does not build)")
            })
        }
    }
}

/// Grades every submission of a class folder, one after the other (each uses all
/// `--jobs`), writing `OUT/<student>/` and `OUT/summary.csv`; none stops the batch.
fn grade_class(args: &GradeArgs, class: &Path) -> Result<(), String> {
    let mut students: Vec<PathBuf> = std::fs::read_dir(class)
        .map_err(|e| format!("{}: {e}", class.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .collect();
    students.sort();
    if students.is_empty() {
        return Err(format!("{}: no student folders in it", class.display()));
    }
    let mut rows: Vec<(String, Results)> = Vec::new();
    let start = Instant::now();
    for (i, dir) in students.iter().enumerate() {
        let name = dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        eprintln!(
            "[{:>3}/{}] {name} ({:.0} s so far)",
            i + 1,
            students.len(),
            start.elapsed().as_secs_f64()
        );
        let out = args.out.join(&name);
        let graded = if args.seed_per_student {
            grade_apart(args, dir, &out, &student_seed(args, &name))
        } else {
            grade_submission(args, dir, &out)
        };
        let results = match graded {
            Ok(r) => r,
            Err(e) => Results {
                score: 0.0,
                tests: vec![],
                output: format!("not graded: {e}"),
                extra_data: None,
                unbuildable: None,
            },
        };
        if let Err(e) = write_outputs(&results, &out, &out.join("results.json"), args.format) {
            eprintln!("  {name}: {e}");
        }
        eprintln!("  {name}: {} / {}", results.score, results.max_score());
        rows.push((name, results));
    }
    let csv = summary_csv(&rows);
    let path = args.out.join("summary.csv");
    std::fs::write(&path, csv).map_err(|e| format!("{}: {e}", path.display()))?;
    println!(
        "graded {} submissions in {:.0} s; wrote {}",
        rows.len(),
        start.elapsed().as_secs_f64(),
        path.display()
    );
    Ok(())
}

/// A student's own seed (`--seed-per-student`): `BASE/NAME`, hashed.
fn student_seed(args: &GradeArgs, name: &str) -> String {
    let base = args.seed.as_deref().unwrap_or("class");
    framework::rng::parse_seed(&format!("{base}/{name}")).to_string()
}

/// Grades one submission in a process of its own, its cases drawn from
/// `seed` (a process draws from one seed only), with the class's options.
fn grade_apart(args: &GradeArgs, dir: &Path, out: &Path, seed: &str) -> Result<Results, String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find the labs binary: {e}"))?;
    let mut cmd = std::process::Command::new(exe);
    cmd.arg("grade")
        .args(&args.labs)
        .arg("--submission")
        .arg(dir)
        .arg("--out")
        .arg(out)
        .args(["--seed", seed])
        .args(["--timeout", &args.timeout.to_string()])
        .args(["--memory-gib", &args.memory_gib.to_string()])
        .args(["--data-mib", &args.data_mib.to_string()])
        .args(["--worker-user", &args.worker_user]);
    if let Some(j) = args.jobs {
        cmd.args(["--jobs", &j.to_string()]);
    }
    if let Some(v) = &args.visibility {
        cmd.arg("--visibility").arg(v);
    }
    if args.format == Format::Prairielearn {
        cmd.args(["--format", "prairielearn"]);
    }
    // The class's driver was checked once; a student's process need not again.
    cmd.arg("--any-driver");
    if args.fresh_reference {
        cmd.arg("--fresh-reference");
    }
    cmd.env_remove(framework::rng::SEED_VARIABLE);
    let o = cmd
        .output()
        .map_err(|e| format!("cannot run labs grade: {e}"))?;
    let tests = out.join("tests.json");
    match std::fs::read_to_string(&tests) {
        Ok(text) => serde_json::from_str(&text).map_err(|e| format!("{}: {e}", tests.display())),
        Err(_) => Err(format!(
            "the grading of {} stopped: {}",
            dir.display(),
            String::from_utf8_lossy(&o.stderr).trim()
        )),
    }
}

/// One row per student, one column per test (the union of all tests, in order).
fn summary_csv(rows: &[(String, Results)]) -> String {
    let mut names: Vec<String> = Vec::new();
    for (_, r) in rows {
        for t in &r.tests {
            if !names.contains(&t.name) {
                names.push(t.name.clone());
            }
        }
    }
    let quote = |s: &str| {
        if s.contains([',', '"', '\n']) {
            format!("\"{}\"", s.replace('"', "\"\""))
        } else {
            s.to_string()
        }
    };
    let mut out = format!("student,score,max_score,{}\n", names.join(","));
    for (student, r) in rows {
        let cells: Vec<String> = names
            .iter()
            .map(|n| {
                r.tests
                    .iter()
                    .find(|t| &t.name == n)
                    .map_or(String::new(), |t| t.score.to_string())
            })
            .collect();
        out.push_str(&format!(
            "{},{},{},{}\n",
            quote(student),
            r.score,
            r.max_score(),
            cells.join(",")
        ));
    }
    out
}

/// `labs record`: the reference's outcomes of the public cases, for `labs
/// grade --recorded`.
#[derive(clap::Args)]
pub struct RecordArgs {
    /// Labs to record (default: every implemented lab).
    labs: Vec<String>,
    /// The folder the outcomes are written in.
    #[arg(long)]
    into: PathBuf,
    /// Folder for the workers' logs.
    #[arg(long, default_value = "out/record")]
    out: PathBuf,
    /// Worker processes at once (default: the number of cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Run the reference solutions again rather than take their outcomes from
    /// the cache of earlier gradings.
    #[arg(long)]
    fresh_reference: bool,
}

/// Every lab's reference outcomes of the public cases, recorded into `into`
/// (the workers' logs under `out`).
pub fn record_all(into: &Path, out: &Path) -> Result<(), String> {
    record(RecordArgs {
        labs: vec![],
        into: into.to_path_buf(),
        out: out.to_path_buf(),
        jobs: None,
        fresh_reference: false,
    })
}

pub fn record(args: RecordArgs) -> Result<(), String> {
    let grade = GradeArgs {
        labs: args.labs,
        out: args.out.clone(),
        jobs: args.jobs,
        fresh_reference: args.fresh_reference,
        ..GradeArgs::default_tour()
    };
    let opts = grade.options(&args.out, None, vec![])?;
    let (n, cached) = grade::record(&opts, &args.into)?;
    println!(
        "recorded the reference's outcomes of {n} probes in {} ({cached} of them from earlier gradings)",
        args.into.display()
    );
    Ok(())
}
