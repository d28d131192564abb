//! `labs`: the one command-line entry point of the course framework. The
//! binary (`src/main.rs`) hands in the course's table of labs; this crate
//! names no lab's crate, so that a submission's build recompiles the student's
//! crates and that table, not the grader.

mod bench_doc;
mod edition;
mod grade;
mod grade_cli;
mod gradescope;
mod launcher;
mod prairielearn;
mod reference_cache;
mod sandbox;
mod scan;
pub mod submission;
mod tools;
mod watch_cli;
mod worker;

use clap::{Parser, Subcommand};
use framework::lab::{Info, Lab, Side};
use framework::labs::normal_map_generation::NormalMapGeneration;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "labs",
    version,
    about = "Real-time rendering labs: run, render, grade and benchmark.\n\nWith no command: a launcher window where there is a display; without one, renders every lab, grades the exercises and writes out/."
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Cmd>,
}

#[derive(Subcommand)]
enum Cmd {
    /// Every lab of the course, and whether it is implemented yet.
    List,
    /// Opens a lab in a window (egui panel: variants, parameters, exercise / reference / difference).
    Run {
        lab: String,
        /// Run the reference solution instead of your exercise.
        #[arg(long)]
        solution: bool,
        /// Save the window to this PNG after a few frames, and close it.
        #[arg(long)]
        screenshot: Option<PathBuf>,
        /// Write the window's state (frame, a hash of the view, reloads, shader
        /// errors, notes) to this JSON file after each frame: for tests.
        #[arg(long)]
        report: Option<PathBuf>,
        /// Start from the scene, camera and view saved in this JSON file, if it
        /// exists, and keep them there as they change (what `labs watch` uses).
        #[arg(long)]
        resume: Option<PathBuf>,
        /// Write `{"pid": …}` to this file once the first frame is drawn.
        #[arg(long)]
        ready: Option<PathBuf>,
        /// Grade the lab as soon as the window opens (what its key G does).
        #[arg(long)]
        grade: bool,
        /// With --grade: show this test's pictures once graded, as if clicked.
        #[arg(long, requires = "grade")]
        show_test: Option<String>,
    },
    /// The launcher window (what `labs` with no command opens where there is a
    /// display): the course as cards, each lab's picture, tasks done, last
    /// grade and next step, with its window, handout and grade a click away.
    Launcher {
        /// Save the window to this PNG after a few frames, and close it.
        #[arg(long)]
        screenshot: Option<PathBuf>,
        /// Write the window's state (each lab's) to this JSON file after each frame: for tests.
        #[arg(long)]
        report: Option<PathBuf>,
    },
    /// Opens a lab's window and, each time one of the side's Rust sources is
    /// saved, rebuilds and reopens it at the same scene, camera and view; a build
    /// error prints the compiler's first error. Closing the window ends it.
    Watch {
        lab: String,
        /// Watch and run the reference solution instead of your exercise.
        #[arg(long)]
        solution: bool,
    },
    /// Renders a lab's scenes headlessly to PNGs, with a render.json naming the GL renderer.
    Render {
        lab: String,
        #[arg(long)]
        solution: bool,
        /// One scene only (default: all).
        #[arg(long)]
        scene: Option<String>,
        /// Image size, WIDTHxHEIGHT.
        #[arg(long, default_value = "512x512", value_parser = parse_size)]
        size: (u32, u32),
        #[arg(long)]
        out: PathBuf,
    },
    /// Grades the exercises (or, with --reference, the solutions) against the solutions.
    Grade(grade_cli::GradeArgs),
    /// Writes the Gradescope autograder bundle (setup.sh, run_autograder, the project).
    Gradescope {
        #[arg(long)]
        out: PathBuf,
        /// Test-name prefixes whose results students never see.
        #[arg(long)]
        hidden: Vec<String>,
        /// Test-name prefixes shown after the due date.
        #[arg(long)]
        after_due_date: Vec<String>,
    },
    /// Records the reference's outcomes of the public cases, for `labs grade --recorded`.
    Record(grade_cli::RecordArgs),
    /// Writes PrairieLearn's entrypoint (grade.sh) and a question's grading options (info.json).
    Prairielearn {
        #[arg(long)]
        out: PathBuf,
    },
    /// Measures run time against error of the lab's techniques; writes CSV and PNG.
    Bench {
        /// A lab, or `all`.
        lab: String,
        /// The output folder (with `all` or `--doc`, a folder per lab in it).
        #[arg(long, default_value = "out/bench")]
        out: PathBuf,
        /// Write each benchmark's report into this Markdown file (its section
        /// per lab; the others' are kept): docs/BENCHMARKS.md.
        #[arg(long)]
        doc: Option<PathBuf>,
    },
    /// normal_map_generation: a tangent-space normal map from a height image (your tasks 1a-1d, or the solution's).
    NormalMap(tools::NormalMapArgs),
    /// normal_map_generation: bakes a high-poly mesh's normals into normal maps, on a low-poly simplified and unwrapped from it or on your own (tasks 2-3).
    Bake(tools::BakeArgs),
    /// Writes the students' edition: a workspace without the solutions and the
    /// framework's trusted side, grading against the recorded reference.
    Edition {
        /// The folder: empty, or an earlier edition (its `.git` is kept).
        #[arg(long)]
        out: PathBuf,
        /// Copy this recording (`labs record --into`) instead of recording anew.
        #[arg(long)]
        recorded: Option<PathBuf>,
        /// Leave out the named scenes' reference pictures.
        #[arg(long)]
        no_pictures: bool,
    },
    /// Internal: runs one probe of student or solution code in its own process.
    #[command(hide = true)]
    Worker {
        lab: String,
        probe: String,
        #[arg(long)]
        side: String,
        #[arg(long)]
        dir: PathBuf,
    },
}

pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("`{s}` is not WIDTHxHEIGHT, e.g. 512x512"))?;
    let p = |v: &str| {
        v.trim()
            .parse::<u32>()
            .ok()
            .filter(|&n| (1..=8192).contains(&n))
            .ok_or_else(|| format!("`{v}` in `{s}` is not a size from 1 to 8192"))
    };
    Ok((p(w)?, p(h)?))
}

pub fn side(solution: bool) -> Side {
    if solution {
        Side::Solution
    } else {
        Side::Exercise
    }
}

/// The course as the `labs` binary's table hands it in (the root crate's
/// `src/lib.rs`).
pub struct Course {
    pub labs: &'static [&'static dyn Lab],
    /// Named apart for `labs normal-map` and `labs bake`, which run its tasks on
    /// a user's own files.
    pub normal_map_generation: &'static NormalMapGeneration<'static>,
    /// The students' edition (`labs edition`): the table names no solution
    /// (each lab's exercise stands on both sides), `labs grade` grades against
    /// the recording in `recorded/`, and no command runs a reference.
    pub edition: bool,
}

static COURSE: std::sync::OnceLock<Course> = std::sync::OnceLock::new();

fn course() -> &'static Course {
    COURSE
        .get()
        .expect("labs_cli::main is handed the course before anything runs")
}

fn labs() -> &'static [&'static dyn Lab] {
    course().labs
}

/// The lab of `labs` named `name`, or a message that says why there is none.
pub fn find_in(labs: &'static [&'static dyn Lab], name: &str) -> Result<&'static dyn Lab, String> {
    if let Some(lab) = labs.iter().find(|l| l.info().name == name) {
        return Ok(*lab);
    }
    if framework::labs::PLANNED.iter().any(|l| l.name == name) {
        return Err(format!(
            "lab `{name}` is not implemented yet (see `labs list`)"
        ));
    }
    Err(format!(
        "no lab `{name}`; the labs are: {}",
        all_of(labs)
            .map(|(l, _)| l.name)
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

/// Every lab of the course in the order of the slides (`labs`, then the
/// planned ones), and whether it is implemented.
pub fn all_of(labs: &'static [&'static dyn Lab]) -> impl Iterator<Item = (Info, bool)> {
    labs.iter()
        .map(|l| (l.info(), true))
        .chain(framework::labs::PLANNED.iter().map(|i| (*i, false)))
}

fn find(name: &str) -> Result<&'static dyn Lab, String> {
    find_in(labs(), name)
}

fn all() -> impl Iterator<Item = (Info, bool)> {
    all_of(labs())
}

/// Runs the command line on `course`.
pub fn main(course: Course) -> ExitCode {
    if COURSE.set(course).is_err() {
        eprintln!("error: labs_cli::main runs once per process");
        return ExitCode::FAILURE;
    }
    if crate::course().edition {
        framework::lab::set_edition();
    }
    let cli = Cli::parse();
    // A submission's build runs its student code for the grader, nothing else:
    // no command of it runs the solutions as the reference.
    #[cfg(not(feature = "reference"))]
    if !crate::course().edition
        && !matches!(&cli.command, Some(Cmd::Worker { side, .. }) if side == Side::Exercise.name())
    {
        eprintln!("error: this build of labs runs a submission's code for the grader only");
        return ExitCode::FAILURE;
    }
    if let Some(why) = crate::course()
        .edition
        .then(|| cli.command.as_ref().and_then(edition_refuses))
        .flatten()
    {
        eprintln!("error: {why}");
        return ExitCode::FAILURE;
    }
    let result = match cli.command {
        None => default_main(),
        Some(Cmd::List) => {
            list();
            Ok(())
        }
        Some(Cmd::Run {
            lab,
            solution,
            screenshot,
            report,
            resume,
            grade,
            show_test,
            ready,
        }) => {
            if let Some(path) = ready {
                framework::window::ready_to(path);
            }
            if grade {
                framework::grade_view::grade_at_start();
            }
            if let Some(name) = show_test {
                framework::grade_view::show_test(name);
            }
            if let Some(path) = resume {
                framework::window::resume_from(path);
            }
            if let Some(path) = screenshot {
                framework::window::screenshot_to(path);
            }
            if let Some(path) = report {
                framework::window::report_to(path);
            }
            crate::find(&lab).and_then(|l| Ok(l.window(side(solution))?))
        }
        Some(Cmd::Launcher { screenshot, report }) => {
            if let Some(path) = screenshot {
                framework::window::screenshot_to(path);
            }
            if let Some(path) = report {
                framework::window::report_to(path);
            }
            launcher::launcher(crate::all().collect()).map_err(|e| e.to_string())
        }
        Some(Cmd::Watch { lab, solution }) => {
            crate::find(&lab).and_then(|_| Ok(watch_cli::watch(&lab, solution)?))
        }
        Some(Cmd::Render {
            lab,
            solution,
            scene,
            size,
            out,
        }) => {
            crate::find(&lab).and_then(|l| render(l, side(solution), scene.as_deref(), size, &out))
        }
        Some(Cmd::Grade(args)) => grade_cli::run(args),
        Some(Cmd::Gradescope {
            out,
            hidden,
            after_due_date,
        }) => gradescope::write_bundle(&out, &hidden, &after_due_date),
        Some(Cmd::Record(args)) => grade_cli::record(args),
        Some(Cmd::Prairielearn { out }) => prairielearn::write_bundle(&out),
        Some(Cmd::Edition {
            out,
            recorded,
            no_pictures,
        }) => edition::write(&out, recorded.as_deref(), !no_pictures),
        Some(Cmd::Bench { lab, out, doc }) => match (lab.as_str(), doc) {
            ("all", doc) => bench_doc::run(crate::labs(), &out, doc.as_deref()),
            (_, Some(doc)) => {
                crate::find(&lab).and_then(|l| bench_doc::run(&[l], &out, Some(&doc)))
            }
            (_, None) => crate::find(&lab).and_then(|l| bench(l, &out)),
        },
        Some(Cmd::NormalMap(args)) => tools::normal_map(&args),
        Some(Cmd::Bake(args)) => tools::bake(&args),
        Some(Cmd::Worker {
            lab,
            probe,
            side,
            dir,
        }) => Side::parse(&side)
            .ok_or_else(|| format!("--side must be exercise or solution, not `{side}`"))
            .and_then(|s| crate::find(&lab).and_then(|l| worker::main(l, &probe, s, &dir))),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Why the students' edition does not run `cmd`: it holds no solution.
fn edition_refuses(cmd: &Cmd) -> Option<String> {
    let no = |what: &str| {
        Some(format!(
            "{what}: the students' edition holds no solution (the course's project does)"
        ))
    };
    match cmd {
        Cmd::Run { solution: true, .. }
        | Cmd::Watch { solution: true, .. }
        | Cmd::Render { solution: true, .. } => no("--solution"),
        Cmd::Gradescope { .. } => no("labs gradescope"),
        Cmd::Record(_) => no("labs record"),
        Cmd::Prairielearn { .. } => no("labs prairielearn"),
        Cmd::Bench { .. } => no("labs bench (it measures against the trusted side's truths)"),
        Cmd::Edition { .. } => no("labs edition"),
        Cmd::Worker { side, .. } if side != Side::Exercise.name() => no("a reference worker"),
        _ => None,
    }
}

fn list() {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    for (l, implemented) in crate::all() {
        let state = if implemented {
            ""
        } else {
            "  (not implemented yet)"
        };
        // A closed pipe (`labs list | head -1`) ends the listing, not in a panic.
        let line = writeln!(
            out,
            "{:<24} {}{state}\n{:<24} slides: {}",
            l.name, l.title, "", l.slides
        );
        if line.is_err() {
            return;
        }
    }
}

fn bench(lab: &dyn Lab, out: &std::path::Path) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let ctx = framework::context::HeadlessContext::new()?;
    Ok(lab.bench(&ctx, out)?)
}

/// Why a students' edition draws no scene of the trusted side's ground truth.
const NO_TRUTH_SCENE: &str =
    "drawn from the ground truth, which the students' edition does not hold";

fn render(
    lab: &dyn Lab,
    side: Side,
    scene: Option<&str>,
    size: (u32, u32),
    out: &std::path::Path,
) -> Result<(), String> {
    let ctx = framework::context::HeadlessContext::new()?;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let name = lab.info().name;
    let all = lab.info().scenes.to_vec();
    let scenes: Vec<&str> = match scene {
        Some(s) if all.contains(&s) => vec![s],
        Some(s) => {
            return Err(format!(
                "lab {name} has no scene `{s}`; its scenes: {}",
                all.join(", ")
            ))
        }
        None => all.clone(),
    };
    let (mut entries, mut undrawn, mut left_out) = (Vec::new(), Vec::new(), 0);
    for &s in &scenes {
        // Asked for by name, such a scene is an error (below); in the full set,
        // it is what this build lacks, not what the student has left to do.
        if scene.is_none() && crate::course().edition && lab.info().truth_scenes.contains(&s) {
            let note = format!("left out: {NO_TRUTH_SCENE}");
            eprintln!("note: {s}: {note}");
            entries.push(serde_json::json!({ "scene": s, "notes": [note] }));
            left_out += 1;
            continue;
        }
        // A scene that needs what this side cannot give yet (a task of another
        // lab, the student's own in the students' edition, that panics or is
        // not done; the trusted side's ground truth) is left out and said so,
        // rather than every picture after it.
        let rendered = framework::grading::catch(|| lab.render(&ctx, side, s, size))
            .map_err(|f| f.message())
            .and_then(|r| r.map_err(String::from));
        let (img, notes) = match rendered {
            Ok(rendered) => rendered,
            Err(why) => {
                let note = format!("not drawn: {why}");
                eprintln!("note: {s}: {note}");
                entries.push(serde_json::json!({ "scene": s, "notes": [note] }));
                undrawn.push(s);
                continue;
            }
        };
        let file = framework::lab::picture_file(name, s, side);
        img.save(out.join(&file))
            .map_err(|e| format!("{}: {e}", out.join(&file).display()))?;
        for n in &notes {
            eprintln!("note: {s}: {n}");
        }
        println!("{}", out.join(&file).display());
        entries.push(serde_json::json!({ "scene": s, "file": file, "notes": notes }));
    }
    let meta = serde_json::json!({
        "lab": name, "side": side.name(), "size": [size.0, size.1],
        "gl_renderer": ctx.renderer, "gl_version": ctx.version, "glsl": ctx.glsl, "gl_context": ctx.via, "scenes": entries,
    });
    let path = out.join("render.json");
    std::fs::write(&path, serde_json::to_string_pretty(&meta).expect("json"))
        .map_err(|e| format!("{}: {e}", path.display()))?;
    if undrawn.is_empty() {
        return Ok(());
    }
    Err(format!(
        "{} of {} scenes not drawn, each for the reason its note gives: {}",
        undrawn.len(),
        scenes.len() - left_out,
        undrawn.join(", ")
    ))
}

/// `cargo run --release`: a launcher with a display, else the headless tour.
fn default_main() -> Result<(), String> {
    let has_display = ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|x| !x.is_empty()));
    if has_display {
        return Ok(launcher::launcher(crate::all().collect())?);
    }
    println!("No display (neither DISPLAY nor WAYLAND_DISPLAY is set): rendering every lab headlessly and grading the exercises into out/.");
    // The edition's reference pictures are recorded (recorded/scenes/).
    let sides: &[Side] = if crate::course().edition {
        &[Side::Exercise]
    } else {
        &Side::ALL
    };
    // A lab with pictures that need a task not done yet (in the students'
    // edition, another lab's: environment_mapping's upload for the three labs
    // built on it, normal_mapping's frames for relief_mapping's curved scenes)
    // or the trusted side's ground truth is said so, and the tour goes on.
    let mut undrawn = vec![];
    for &lab in crate::labs() {
        for &s in sides {
            let name = lab.info().name;
            let out = PathBuf::from("out/render").join(name).join(s.name());
            if let Err(e) = render(lab, s, None, (512, 512), &out) {
                eprintln!("note: {name} ({}): {e}", s.name());
                undrawn.push(format!("{name} ({})", s.name()));
            }
        }
    }
    if !undrawn.is_empty() {
        println!(
            "Scenes not drawn, for the reasons their notes give: {}.",
            undrawn.join(", ")
        );
    }
    grade_cli::run(grade_cli::GradeArgs::default_tour())?;
    println!("Pictures are in out/render/, the grade report is out/grade/report.html.");
    Ok(())
}
