//! `labs grade`: runs every probe of every lab for the solution and for the
//! exercise in worker processes (time-limited), then compares their records.

use crate::reference_cache::ReferenceCache;
use crate::sandbox::Sandbox;
use framework::core::sealed::{self, Handoff};
use framework::grading::{Failure, Outcome, Results, TestResult};
use framework::lab::{splice, Lab, Probe, Side};
use framework::text::Msg;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

pub struct Options {
    pub labs: Vec<&'static dyn Lab>,
    /// Grade the solutions themselves (they must score 100%).
    pub reference: bool,
    pub jobs: usize,
    pub out: PathBuf,
    pub timeout: Duration,
    /// Address-space limit of a worker, in bytes.
    pub memory_limit: u64,
    /// Limit of a worker's writable memory (`RLIMIT_DATA`: its heap and private
    /// writable mappings), in bytes.
    pub data_limit: u64,
    /// The binary whose workers run the graded side (a submission's build);
    /// `None`: this binary.
    pub student_exe: Option<PathBuf>,
    /// The graded side's `exercises/` folder: its GLSL is read from there
    /// before any student code runs, and handed to the workers.
    pub exercises: PathBuf,
    /// Folders closed to the workers' user as root (the submissions).
    pub guard: Vec<PathBuf>,
    /// The unprivileged user that student code runs as, when the grader is root.
    pub worker_user: String,
    /// Run every reference worker, even where the reference cache has its
    /// outcome (what they give is kept anew).
    pub fresh_reference: bool,
    /// Where `labs record` wrote the reference's outcomes of the public cases:
    /// they are read from there, and no reference worker runs.
    pub recorded: Option<PathBuf>,
}

struct Job {
    lab: &'static dyn Lab,
    probe: String,
    side: Side,
    dir: PathBuf,
    /// A student worker's [`Handoff`] as JSON, for its standard input.
    handoff: Option<Vec<u8>>,
}

/// How the jobs of one side are run.
struct Runner<'a> {
    exe: &'a Path,
    timeout: Duration,
    memory_limit: u64,
    data_limit: u64,
    /// Student workers: confined, with the runtime root as their project.
    sandbox: Option<&'a Sandbox>,
}

impl<'a> Runner<'a> {
    /// The runner of trusted code (the solutions), `exe` unconfined.
    fn trusted(exe: &'a Path, opts: &Options) -> Self {
        Self {
            exe,
            timeout: opts.timeout,
            memory_limit: opts.memory_limit,
            data_limit: opts.data_limit,
            sandbox: None,
        }
    }
}

/// Grades and returns the results; pictures go under `out/pictures/`.
///
/// The reference runs first and is read into memory, then its folder is deleted:
/// when student code runs, there is no reference output on disk to read or change.
/// Each student worker gets a folder of its own with an unguessable name, read as
/// soon as the worker ends.
pub fn grade(opts: &Options) -> Result<Results, String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find the labs binary: {e}"))?;
    let work = opts.out.join("work");
    clear_work(&work)?;
    let student_side = if opts.reference {
        Side::Solution
    } else {
        Side::Exercise
    };
    // Read before any student code runs: the only GLSL student workers compile.
    let glsl = Glsl::read(opts)?;
    let root = framework::assets::root();
    let mut guard = vec![root.clone(), opts.out.clone()];
    guard.extend(exe.parent().map(Path::to_path_buf));
    guard.extend(opts.guard.iter().cloned());
    let sandbox = Sandbox::new(&work, &guard, &opts.worker_user, nonce())?;
    let student_jobs = |base: &Path, reference: &[Result<Outcome, Failure>]| {
        let mut jobs = Vec::new();
        let mut reference = reference.iter();
        for &lab in &opts.labs {
            for probe in framework::lab::probes(lab) {
                let inputs = match reference.next() {
                    Some(Ok(r)) => r.record.inputs.clone(),
                    _ => Default::default(),
                };
                jobs.push(Job {
                    lab,
                    dir: base.join(lab.info().name).join(&probe.name),
                    handoff: Some(glsl.handoff(lab, &probe, &sandbox.runtime(), inputs)?),
                    probe: probe.name,
                    side: Side::Exercise,
                });
            }
        }
        Ok::<_, String>(jobs)
    };
    let threads = opts.jobs.max(1);
    let reference_base = work.join(format!("reference-{:016x}", nonce()));
    let reference_jobs = trusted_jobs(&opts.labs, &reference_base);
    let trusted = Runner::trusted(&exe, opts);
    let (reference, [cached, unseeded]) = match &opts.recorded {
        Some(dir) => (recorded_outcomes(dir, &reference_jobs), [0, 0]),
        None => reference_outcomes(opts, &trusted, reference_jobs, threads),
    };
    if reference_base.exists() {
        std::fs::remove_dir_all(&reference_base)
            .map_err(|e| format!("cannot remove {}: {e}", reference_base.display()))?;
    }
    // The solutions graded as the student side are trusted code, and the very
    // workers the reference ran: graded on its outcomes. Against a recording
    // (made elsewhere, or before a change) they run here.
    let student = if student_side == Side::Solution && opts.recorded.is_none() {
        reference.clone()
    } else if student_side == Side::Solution {
        let jobs = trusted_jobs(&opts.labs, &work.join(format!("graded-{:016x}", nonce())));
        run_jobs(&trusted, &jobs, threads, "graded")
    } else {
        let jobs = student_jobs(&sandbox.base, &reference)?;
        let student_exe = sandbox.prepare(opts.student_exe.as_deref().unwrap_or(&exe))?;
        let runner = Runner {
            exe: &student_exe,
            sandbox: Some(&sandbox),
            ..trusted
        };
        run_jobs(&runner, &jobs, threads, "graded")
    };
    let mut tests = Vec::new();
    // The graded side's renderer, and the reference's where it ran elsewhere
    // (a recording made on another machine or context).
    let [mut graded_on, mut reference_on] = [None, None];
    let renderer = |o: &Result<Outcome, Failure>| o.as_ref().ok()?.record.renderer.clone();
    let mut results = reference.iter().zip(&student);
    for &lab in &opts.labs {
        let pictures = opts.out.join("pictures").join(lab.info().name);
        for (probe, (r, s)) in framework::lab::probes(lab).iter().zip(&mut results) {
            graded_on = graded_on.or_else(|| renderer(s));
            reference_on = reference_on.or_else(|| renderer(r));
            tests.extend(probe.grade(r.as_ref(), s.as_ref(), &pictures));
        }
    }
    // Where no student probe ran far enough to name it (a skeleton), the
    // context the workers make here (the same variables choose it).
    let shown = graded_on
        .or_else(|| Some(framework::context::HeadlessContext::new().ok()?.describe()))
        .or(reference_on.clone());
    let mut results = Results::new(tests, shown.as_deref().unwrap_or("(no GL test ran)"));
    if let Some(other) = reference_on.filter(|r| Some(r) != shown.as_ref()) {
        results
            .output
            .push_str(&format!("\nthe reference's GL renderer: {other}"));
    }
    if let Some(dir) = &opts.recorded {
        results.output.push_str(&format!(
            "\nthe reference's outcomes are those recorded in {} (the public cases)",
            dir.display()
        ));
    }
    if cached > 0 {
        results.output.push_str(&format!(
            "\nthe reference's outcomes of {cached} probes came from earlier gradings\n(target/labs-cache/reference); --fresh-reference runs them again"
        ));
    }
    if unseeded > 0 {
        results.output.push_str(&format!(
            "\n{unseeded} of them draw no case from the seed: the public cases' outcomes"
        ));
    }
    if student_side == Side::Exercise {
        results.output.push('\n');
        results.output.push_str(&sandbox.describe());
    }
    Ok(results)
}

/// The GLSL of a grading, read once before any student code runs: the
/// scaffold's shaders, and each lab's `tasks.glsl` of both sides.
struct Glsl {
    shaders: sealed::Files,
    /// Per lab: the graded side's text (`None`: missing) and the solution's.
    tasks: Vec<(&'static str, Option<String>, String)>,
}

impl Glsl {
    fn read(opts: &Options) -> Result<Self, String> {
        let shaders = sealed::read_dirs(&[framework::assets::shader_dir()])
            .map_err(|e| format!("reading the scaffold's shaders: {e}"))?;
        let mut tasks = Vec::new();
        for lab in crate::labs() {
            let name = lab.info().name;
            let solution = lab.glsl(Side::Solution).join("tasks.glsl");
            let Ok(theirs) = std::fs::read_to_string(&solution) else {
                continue; // a lab without GLSL tasks
            };
            let mine =
                std::fs::read_to_string(opts.exercises.join(name).join("shaders/tasks.glsl")).ok();
            tasks.push((name, mine, theirs));
        }
        Ok(Self { shaders, tasks })
    }

    /// What a student worker of `probe` is handed, under the runtime root `rt`:
    /// the scaffold's shaders, its `tasks.glsl` mixed for the probe, and the
    /// `inputs` the reference made for it.
    fn handoff(
        &self,
        lab: &dyn Lab,
        probe: &Probe,
        rt: &Path,
        inputs: framework::grading::inputs::Inputs,
    ) -> Result<Vec<u8>, String> {
        let root = framework::assets::root();
        let mut files: sealed::Files = self
            .shaders
            .iter()
            .map(|(p, t)| (rt.join(p.strip_prefix(&root).unwrap_or(p)), t.clone()))
            .collect();
        let name = lab.info().name;
        // Another lab's solution GLSL, for a lab built on it (normal_map_generation
        // renders with normal_mapping's); never this lab's own. In the
        // students' edition, the student's own, where the worker looks for it.
        let solutions = rt.join(Side::Solution.folder());
        let others = if framework::lab::edition() {
            rt.join(Side::Exercise.folder())
        } else {
            solutions.clone()
        };
        for (other, _, theirs) in self.tasks.iter().filter(|t| t.0 != name) {
            let path = others.join(other).join("shaders/tasks.glsl");
            files.insert(path, theirs.clone());
        }
        let glsl = rt.join("exercises").join(name).join("shaders");
        if let Some((_, Some(mine), theirs)) = self.tasks.iter().find(|t| t.0 == name) {
            let text = splice::splice_texts(
                (&glsl.join("tasks.glsl"), mine),
                (&solutions.join(name).join("shaders/tasks.glsl"), theirs),
                &probe.tasks,
            );
            files.insert(glsl.join("tasks.glsl"), text);
        }
        serde_json::to_vec(&Handoff {
            glsl,
            files,
            inputs,
        })
        .map_err(|e| e.to_string())
    }
}

/// The reference's outcomes: those the cache keeps, the others run (and kept).
/// At a seed of its own, a probe whose public outcome drew no case from the
/// seed ([`Record::seeded`]) is taken from the public cases' key: the same
/// outcome, and the server's hidden gradings run only the probes that draw.
/// With how many came from the cache, and how many of those from the public key.
///
/// [`Record::seeded`]: framework::grading::Record::seeded
fn reference_outcomes(
    opts: &Options,
    trusted: &Runner,
    jobs: Vec<Job>,
    threads: usize,
) -> (Vec<Result<Outcome, Failure>>, [usize; 2]) {
    // The caches of this seed's key and, at another seed, the public cases'.
    let [cache, public] = (|| {
        let renderer = framework::context::HeadlessContext::new().ok()?.describe();
        // Seed 0 however it is spelt (`LABS_SEED=0`, `--seed 0`, none): one
        // key. The display's variables choose no GL for a headless reference
        // that the renderer's name, which names its EGL platform, does not say.
        let unkeyed = |(k, v): &(String, String)| {
            (k == framework::rng::SEED_VARIABLE && framework::rng::parse_seed(v) == 0)
                || ["DISPLAY", "WAYLAND_DISPLAY", "XDG_RUNTIME_DIR"].contains(&k.as_str())
        };
        let mut kept: Vec<(String, String)> = std::env::vars()
            .filter(|(k, _)| kept_variable(k))
            .filter(|kv| !unkeyed(kv))
            .collect();
        kept.sort();
        let seeded = kept.iter().any(|(k, _)| k == framework::rng::SEED_VARIABLE);
        let this = ReferenceCache::open(trusted.exe, &renderer, &kept).ok();
        kept.retain(|(k, _)| k != framework::rng::SEED_VARIABLE);
        let public = seeded
            .then(|| ReferenceCache::open(trusted.exe, &renderer, &kept).ok())
            .flatten();
        Some([this, public])
    })()
    .unwrap_or_default();
    // Fresh: every reference worker runs, and what it gives is kept anew.
    let mut unseeded = 0;
    let kept: Vec<Option<Outcome>> = jobs
        .iter()
        .map(|j| {
            if opts.fresh_reference {
                return None;
            }
            let (lab, probe) = (j.lab.info().name, &j.probe);
            cache.as_ref()?.get(lab, probe).or_else(|| {
                let o = public
                    .as_ref()?
                    .get(lab, probe)
                    .filter(|o| !o.record.seeded)?;
                unseeded += 1;
                Some(o)
            })
        })
        .collect();
    let (missing, order): (Vec<Job>, Vec<usize>) = jobs
        .into_iter()
        .enumerate()
        .filter(|(i, _)| kept[*i].is_none())
        .map(|(i, j)| (j, i))
        .unzip();
    let ran = run_jobs(trusted, &missing, threads, "reference");
    let mut out: Vec<Result<Outcome, Failure>> = kept
        .into_iter()
        .map(|k| k.ok_or_else(|| Failure::Crashed("never ran".into())))
        .collect();
    for ((job, i), result) in missing.iter().zip(order).zip(ran) {
        if let (Some(cache), Ok(outcome)) = (&cache, &result) {
            cache.put(job.lab.info().name, &job.probe, &job.dir, outcome);
        }
        out[i] = result;
    }
    let cached = out.len() - missing.len();
    (out, [cached, unseeded])
}

/// The jobs of the solutions' side (trusted code) of `labs`, under `base`.
fn trusted_jobs(labs: &[&'static dyn Lab], base: &Path) -> Vec<Job> {
    let mut jobs = Vec::new();
    for &lab in labs {
        for probe in framework::lab::probes(lab) {
            jobs.push(Job {
                lab,
                dir: base.join(lab.info().name).join(&probe.name),
                probe: probe.name,
                side: Side::Solution,
                handoff: None,
            });
        }
    }
    jobs
}

/// The reference's outcomes of `jobs` as `labs record` wrote them under `dir`.
fn recorded_outcomes(dir: &Path, jobs: &[Job]) -> Vec<Result<Outcome, Failure>> {
    jobs.iter()
        .map(|j| {
            let at = dir.join(j.lab.info().name).join(&j.probe);
            if !framework::grading::Record::is_in(&at) {
                return Err(Failure::Error(format!(
                    "nothing is recorded for this probe in {}: `labs record --into {0}` records it",
                    dir.display()
                )));
            }
            Outcome::load_recorded(&at)
        })
        .collect()
}

/// `labs record`: the reference's outcomes of the public cases (seed 0) of
/// `opts.labs`, run as `labs grade` runs them (its cache included), written
/// under `into/<lab>/<probe>/` with `recorded.json` (what they were recorded
/// on): what `labs grade --recorded` grades against. Returns the probes
/// recorded and how many of their outcomes came from the cache.
pub fn record(opts: &Options, into: &Path) -> Result<(usize, usize), String> {
    let seed = framework::rng::case_seed();
    if seed != 0 {
        return Err(format!(
            "only the public cases are recorded, and {} draws seed {seed}: unset it",
            framework::rng::SEED_VARIABLE
        ));
    }
    let exe = std::env::current_exe().map_err(|e| format!("cannot find the labs binary: {e}"))?;
    let work = opts.out.join("work");
    clear_work(&work)?;
    let base = work.join(format!("reference-{:016x}", nonce()));
    let jobs = trusted_jobs(&opts.labs, &base);
    let trusted = Runner::trusted(&exe, opts);
    let names: Vec<(&str, String)> = jobs
        .iter()
        .map(|j| (j.lab.info().name, j.probe.clone()))
        .collect();
    let (outcomes, [cached, _]) = reference_outcomes(opts, &trusted, jobs, opts.jobs.max(1));
    let mut renderer = None;
    for ((lab, probe), outcome) in names.iter().zip(&outcomes) {
        let outcome = outcome.as_ref().map_err(|f| {
            format!(
                "{lab}.{probe}: the reference has no outcome ({}), so nothing was recorded",
                f.message()
            )
        })?;
        renderer = renderer.or(outcome.record.renderer.clone());
        let at = into.join(lab).join(probe);
        if at.exists() {
            std::fs::remove_dir_all(&at).map_err(|e| format!("{}: {e}", at.display()))?;
        }
        outcome
            .save_packed(&at)
            .map_err(|e| format!("{}: {e}", at.display()))?;
    }
    let _ = std::fs::remove_dir_all(&base);
    let manifest = serde_json::json!({
        "seed": 0,
        "renderer": renderer,
        "labs": opts.labs.iter().map(|l| l.info().name).collect::<Vec<_>>(),
        "probes": names.len(),
    });
    write_value(&manifest, &into.join("recorded.json"))?;
    Ok((names.len(), cached))
}

/// 64 random bits from the standard library's per-process hash keys.
fn nonce() -> u64 {
    use std::hash::{BuildHasher, Hasher};
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u128(
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos()),
    );
    h.finish()
}

/// Empties the workers' folder of an earlier run; refuses to delete a folder it did not make.
fn clear_work(work: &Path) -> Result<(), String> {
    const MARK: &str = ".labs-grade-work";
    if work.exists() {
        if !work.join(MARK).is_file() {
            return Err(format!(
                "{} exists and was not made by `labs grade`; choose another --out",
                work.display()
            ));
        }
        std::fs::remove_dir_all(work)
            .map_err(|e| format!("cannot clear {}: {e}", work.display()))?;
    }
    std::fs::create_dir_all(work).map_err(|e| format!("cannot create {}: {e}", work.display()))?;
    std::fs::write(
        work.join(MARK),
        "scratch folder of labs grade; deleted by the next run\n",
    )
    .map_err(|e| format!("{}: {e}", work.display()))
}

fn outcome(dir: &Path, status: &str) -> Result<Outcome, Failure> {
    match Outcome::load(dir) {
        Err(Failure::Crashed(_)) => Err(Failure::Crashed(crash_reason(dir, status))),
        other => other,
    }
}

/// What the worker's exit status and last lines of stderr say.
fn crash_reason(dir: &Path, status: &str) -> String {
    let stderr = std::fs::read_to_string(dir.join("stderr.txt")).unwrap_or_default();
    let tail: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    let tail = tail[tail.len().saturating_sub(4)..].join("\n");
    if tail.is_empty() {
        status.to_string()
    } else {
        format!("{status}; it printed:\n{tail}")
    }
}

/// Runs the jobs on `threads` threads; each job's outcome is read as soon as its
/// worker ends. `what` names the side in the progress line.
fn run_jobs(
    runner: &Runner,
    jobs: &[Job],
    threads: usize,
    what: &str,
) -> Vec<Result<Outcome, Failure>> {
    let next = AtomicUsize::new(0);
    let results: Vec<Mutex<Option<Result<Outcome, Failure>>>> =
        jobs.iter().map(|_| Mutex::new(None)).collect();
    let progress = framework::progress::Progress::new(what, jobs.len());
    std::thread::scope(|s| {
        for _ in 0..threads.min(jobs.len()) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(job) = jobs.get(i) else { break };
                let status = run_one(runner, job);
                *results[i].lock().unwrap_or_else(|e| e.into_inner()) =
                    Some(outcome(&job.dir, &status));
                progress.advance(1, &format!("{} {}", job.lab.info().name, job.probe));
            });
        }
    });
    progress.finish();
    results
        .into_iter()
        .map(|m| {
            m.into_inner()
                .unwrap_or_else(|e| e.into_inner())
                .unwrap_or_else(|| Err(Failure::Crashed("never ran".into())))
        })
        .collect()
}

/// The variables a student worker keeps from the grader's environment: those
/// that choose the GL driver and its display. Every other is dropped.
fn kept_variable(name: &str) -> bool {
    const PREFIXES: [&str; 6] = ["MESA_", "LIBGL_", "GALLIUM_", "LP_", "EGL_", "__EGL"];
    const NAMES: [&str; 8] = [
        "PATH",
        "LABS_GL_VERSION",
        "LABS_CONTEXT",
        "LABS_SEED",
        "DISPLAY",
        "WAYLAND_DISPLAY",
        "XDG_RUNTIME_DIR",
        "LD_LIBRARY_PATH",
    ];
    NAMES.contains(&name) || PREFIXES.iter().any(|p| name.starts_with(p))
}

/// Runs the worker; returns how it ended, in words.
fn run_one(runner: &Runner, job: &Job) -> String {
    let prepared = std::fs::create_dir_all(&job.dir).and_then(|_| {
        let logs = (
            std::fs::File::create(job.dir.join("stdout.txt"))?,
            std::fs::File::create(job.dir.join("stderr.txt"))?,
        );
        if let Some(sandbox) = runner.sandbox {
            sandbox.hand_over(&job.dir)?;
        }
        Ok(logs)
    });
    let (out, err) = match prepared {
        Ok(logs) => logs,
        Err(e) => {
            return format!(
                "cannot prepare the worker's folder {}: {e}",
                job.dir.display()
            )
        }
    };
    let mut cmd = Command::new(runner.exe);
    cmd.args([
        "worker",
        job.lab.info().name,
        &job.probe,
        "--side",
        job.side.name(),
        "--dir",
    ])
    .arg(&job.dir)
    .env("RUST_BACKTRACE", "0")
    .stdin(if job.handoff.is_some() {
        Stdio::piped()
    } else {
        Stdio::null()
    })
    .stdout(out)
    .stderr(err);
    if let Some(sandbox) = runner.sandbox {
        let kept: Vec<_> = std::env::vars_os()
            .filter(|(k, _)| k.to_str().is_some_and(kept_variable))
            .collect();
        cmd.env_clear()
            .envs(kept)
            .env("RUST_BACKTRACE", "0")
            .env("LABS_ROOT", sandbox.runtime())
            .env("HOME", &job.dir)
            .env("TMPDIR", &job.dir)
            .env("MESA_SHADER_CACHE_DIR", sandbox.shader_cache());
        sandbox.confine(&mut cmd);
    }
    limit(&mut cmd, runner.memory_limit, runner.data_limit);
    let mut child = match cmd.spawn() {
        Ok(c) => c,
        Err(e) => return format!("cannot start the worker: {e}"),
    };
    if let (Some(bytes), Some(mut stdin)) = (job.handoff.clone(), child.stdin.take()) {
        // A thread: a worker that never reads must still meet the time limit.
        std::thread::spawn(move || {
            let _ = std::io::Write::write_all(&mut stdin, &bytes);
        });
    }
    let start = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) if status.success() => break "finished".into(),
            Ok(Some(status)) => break describe(status),
            Ok(None) if start.elapsed() > runner.timeout => {
                let _ = child.kill();
                let _ = child.wait();
                break format!("stopped after the time limit of {} s (an endless loop, in Rust or in a shader?)", runner.timeout.as_secs());
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(10)),
            Err(e) => break format!("lost the worker: {e}"),
        }
    };
    end_group(child.id());
    status
}

/// Ends whatever the worker left running (it leads its own process group), so
/// that nothing of a submission outlives its probe.
#[cfg(unix)]
fn end_group(pid: u32) {
    // SAFETY: kill has no memory preconditions; a group that is gone is ESRCH.
    unsafe {
        libc::kill(-(pid as libc::pid_t), libc::SIGKILL);
    }
}

#[cfg(not(unix))]
fn end_group(_pid: u32) {}

/// An address-space limit and a writable-memory limit on the worker, so that a
/// runaway allocation fails there (as an abort the grader reports) instead of
/// taking the machine's or the container's memory; and a process group of its
/// own, which [`end_group`] ends. The address space must stay large, for
/// llvmpipe reserves much of it that it never writes; `RLIMIT_DATA` counts only
/// what can be written, and so can be held under a container's memory.
#[cfg(unix)]
fn limit(cmd: &mut Command, bytes: u64, data: u64) {
    use std::os::unix::process::CommandExt;
    // SAFETY: setpgid and setrlimit are async-signal-safe and touch only the child.
    unsafe {
        cmd.pre_exec(move || {
            if libc::setpgid(0, 0) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            for (resource, bytes) in [(libc::RLIMIT_AS, bytes), (libc::RLIMIT_DATA, data)] {
                let limit = libc::rlimit {
                    rlim_cur: bytes as libc::rlim_t,
                    rlim_max: bytes as libc::rlim_t,
                };
                if libc::setrlimit(resource, &limit) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
            }
            Ok(())
        });
    }
}

#[cfg(not(unix))]
fn limit(_cmd: &mut Command, _bytes: u64, _data: u64) {}

fn describe(status: std::process::ExitStatus) -> String {
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(sig) = status.signal() {
            let what = match sig {
                6 => "SIGABRT: an abort, or a stack overflow",
                9 => "SIGKILL: killed, out of memory?",
                11 => "SIGSEGV: a memory fault, a stack overflow, or memory past the workers' limit (--data-mib)",
                _ => "a signal",
            };
            return format!("the worker died of signal {sig} ({what})");
        }
    }
    format!("the worker exited with {status}")
}

/// The table, readable at 80 columns: per lab, each test and its score, with
/// its message on the same line where it fits, else in full below it, wrapped
/// (never cut); each lab's points, then the totals.
pub fn table(results: &Results) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let rule = "-".repeat(80);
    // The name column fits the longest name, up to 44 columns.
    let width = results
        .tests
        .iter()
        .map(|t| {
            t.name
                .split_once('.')
                .map_or(&t.name[..], |n| n.1)
                .chars()
                .count()
        })
        .max()
        .unwrap_or(0)
        .clamp(32, 44);
    let room = 80 - 2 - width - 1 - 7 - 2;
    let labs = per_lab(results);
    for (lab, score, max) in &labs {
        let _ = writeln!(out, "{rule}\n{lab}");
        for t in results.tests.iter().filter(|t| lab_of(&t.name) == lab) {
            let name = t.name.split_once('.').map_or(&t.name[..], |n| n.1);
            let score = format!("{}/{}", fmt(t.score), fmt(t.max_score));
            let msg = t.output.trim();
            if !msg.contains('\n') && msg.chars().count() <= room {
                let _ = writeln!(out, "  {name:<width$} {score:>7}  {msg}");
                continue;
            }
            let _ = writeln!(out, "  {name:<width$} {score:>7}");
            for line in msg.lines() {
                for piece in wrap(line, 80 - 6) {
                    let _ = writeln!(out, "      {piece}");
                }
            }
        }
        let _ = writeln!(out, "  {lab}: {} / {} points", fmt(*score), fmt(*max));
    }
    let each: Vec<String> = labs
        .iter()
        .map(|(l, s, m)| format!("{l} {}/{}", fmt(*s), fmt(*m)))
        .collect();
    let _ = writeln!(out, "{rule}");
    for line in wrap(&each.join(", "), 80) {
        let _ = writeln!(out, "{line}");
    }
    let _ = writeln!(out, "{}", results.output);
    out
}

fn lab_of(test: &str) -> &str {
    test.split_once('.').map_or("", |n| n.0)
}

/// Each lab's score and points, in the order of the results.
fn per_lab(results: &Results) -> Vec<(String, f64, f64)> {
    let mut v: Vec<(String, f64, f64)> = vec![];
    for t in &results.tests {
        let lab = lab_of(&t.name);
        match v.iter_mut().find(|e| e.0 == lab) {
            Some(e) => {
                e.1 += t.score;
                e.2 += t.max_score;
            }
            None => v.push((lab.to_string(), t.score, t.max_score)),
        }
    }
    v
}

/// `text` in lines of at most `width` characters, broken at spaces (a word
/// longer than a line is broken where it must be).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![];
    let mut line = String::new();
    for word in text.split_whitespace() {
        let mut word: Vec<char> = word.chars().collect();
        while word.len() > width {
            if !line.is_empty() {
                lines.push(std::mem::take(&mut line));
            }
            lines.push(word.drain(..width).collect());
        }
        let word: String = word.into_iter().collect();
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(&word);
    }
    if !line.is_empty() || lines.is_empty() {
        lines.push(line);
    }
    lines
}

fn fmt(x: f64) -> String {
    if x.fract() == 0.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.1}")
    }
}

/// Gradescope's `results.json` (the pictures stay out of it: they are in the report).
pub fn write_json(results: &Results, path: &Path) -> Result<(), String> {
    let mut plain = results.clone();
    for t in &mut plain.tests {
        t.pictures = None;
    }
    write_value(&plain, path)
}

/// A results file, pretty-printed, its folder made.
pub fn write_value(value: &impl serde::Serialize, path: &Path) -> Result<(), String> {
    let text = serde_json::to_string_pretty(value).map_err(|e| e.to_string())?;
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// A self-contained HTML report: summary, then each test with its pictures
/// (relative links to the PNGs beside it).
pub fn write_report(results: &Results, out: &Path) -> Result<PathBuf, String> {
    let esc = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    };
    let title = Msg::ReportTitle.text();
    let columns: String = Msg::ReportColumns
        .text()
        .split('|')
        .map(|c| format!("<th>{}</th>", esc(c)))
        .collect();
    let lang = framework::text::Lang::ui().code();
    let mut html = format!(
        "<!doctype html><html lang={lang}><meta charset=utf-8><title>{title}</title>\
         <style>body{{font-family:sans-serif;margin:2em}}td,th{{padding:4px 8px;vertical-align:top;border-bottom:1px solid #ddd}}\
         .fail{{color:#b00}}.pass{{color:#070}}td.pics{{white-space:nowrap}}img{{width:160px;margin-right:4px;image-rendering:pixelated}}pre{{white-space:pre-wrap;margin:0}}</style>\
         <h1>{title}</h1><p><b>{}</b>. {}</p><table><tr>{columns}</tr>",
        esc(&Msg::Total {
            score: results.score,
            max: results.max_score(),
        }
        .text()),
        esc(&results.output)
    );
    for t in &results.tests {
        let class = if t.passed() { "pass" } else { "fail" };
        let pics = t
            .pictures
            .as_ref()
            .map(|p| {
                [&p.reference, &p.student, &p.heat_map]
                    .iter()
                    .filter_map(|x| x.as_ref())
                    .map(|x| {
                        format!(
                            "<img src=\"{}\">",
                            x.strip_prefix(out).unwrap_or(x).display()
                        )
                    })
                    .collect::<String>()
            })
            .unwrap_or_default();
        html.push_str(&format!(
            "<tr class={class}><td>{}</td><td>{}/{}</td><td><pre>{}</pre></td><td class=pics>{pics}</td></tr>",
            esc(&t.name),
            fmt(t.score),
            fmt(t.max_score),
            esc(&t.output)
        ));
    }
    html.push_str("</table>");
    let path = out.join("report.html");
    // A grading without pictures has made no folder yet (Gradescope's `--out`).
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    std::fs::write(&path, html).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}

/// The failed tests of a grading, for `--reference`'s check.
pub fn failures(results: &Results) -> Vec<&TestResult> {
    results.tests.iter().filter(|t| !t.passed()).collect()
}
