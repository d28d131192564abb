//! `labs edition`: the students' edition holds no answer (no solution, no
//! trusted module, no solution task's body nor any trusted function's in its
//! sources, but for the leaks listed here), builds without this repository's
//! solutions, and grades against its recording: the skeleton scores nothing,
//! the solutions handed in score full marks.

use crate::common;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Bodies of answers that the edition still holds, each with where and why.
/// The test fails on any other, and on a listed one that is gone (so that
/// this list stays what the edition holds).
const LEAKS: &[(&str, &str)] = &[
    (
        "solutions/environment_mapping/src/lib.rs:lat_long in framework/src/envmap/directions.rs",
        "the city panorama's look-up, from which every environment lab's cube faces are made: \
         to become recorded faces, or the student's own task 2e",
    ),
    (
        "solutions/planar_mirror/src/lib.rs:reflection_direct in framework/src/labs/planar_mirror/scene.rs",
        "Householder's reflection, which draws the view cases' mirrors and the facing mirrors' \
         bounces: to become recorded inputs and the student's own task 1b",
    ),
];

/// Bodies shorter than this many tokens are too common to tell an answer
/// (`a * b`, `v.normalize()`): left out of the comparison.
const MIN_TOKENS: usize = 12;

/// The brace-delimited body starting at token `open` (a `{`), braces included.
fn body(t: &[String], open: usize) -> &[String] {
    let mut depth = 0;
    for (k, s) in t.iter().enumerate().skip(open) {
        depth += match s.as_str() {
            "{" => 1,
            "}" => -1,
            _ => 0,
        };
        if depth == 0 {
            return &t[open..=k];
        }
    }
    &t[open..]
}

/// Every function body of `text` (Rust: after `fn name …`; GLSL: after a
/// parameter list's `)`), by the function's name.
fn bodies(text: &str, glsl: bool) -> Vec<(String, Vec<String>)> {
    let t = common::tokens(text);
    let mut out = vec![];
    let mut i = 0;
    while i < t.len() {
        let named = if glsl {
            // `type name ( … ) {` at the top level.
            (t[i] == "(" && i > 0).then(|| t[i - 1].clone())
        } else {
            (t[i] == "fn" && i + 1 < t.len()).then(|| t[i + 1].clone())
        };
        let Some(name) = named else {
            i += 1;
            continue;
        };
        let open = (i..t.len()).find(|&k| t[k] == "{" || t[k] == ";");
        match open.filter(|&k| t[k] == "{") {
            Some(k) if !glsl || t[k - 1] == ")" => {
                let b = body(&t, k);
                out.push((name, b.to_vec()));
                // Nested functions are in the outer body: skip it.
                i = k + b.len();
            }
            _ => i += 1,
        }
    }
    out
}

/// A body as compared: f64's types and numbers read as f32's, and each local
/// name (a lowercase identifier that no `.` or `::` qualifies and that is not
/// called) replaced by the order it first appears in, so that a body copied
/// with other names, or in the other precision, is the same.
fn normalized(body: &[String]) -> Vec<String> {
    let mut names: Vec<&str> = vec![];
    let mut out = vec![];
    for (i, t) in body.iter().enumerate() {
        let t = match t.as_str() {
            "f64" => "f32",
            "DVec2" => "Vec2",
            "DVec3" => "Vec3",
            "DVec4" => "Vec4",
            "DMat3" => "Mat3",
            "DMat4" => "Mat4",
            "as_dvec2" | "as_dvec3" | "as_vec2" | "as_vec3" => "as_",
            t => t,
        };
        let qualified = i > 0 && matches!(body[i - 1].as_str(), "." | ":");
        let called = body
            .get(i + 1)
            .is_some_and(|n| n == "(" || n == "!" || n == ":");
        let local = t.starts_with(|c: char| c.is_ascii_lowercase() || c == '_')
            && !qualified
            && !called
            && !KEYWORDS.contains(&t);
        if local {
            let k = names.iter().position(|n| *n == t).unwrap_or_else(|| {
                names.push(t);
                names.len() - 1
            });
            out.push(format!("${k}"));
        } else {
            out.push(t.to_string());
        }
    }
    out
}

const KEYWORDS: &[&str] = &[
    "as", "break", "const", "continue", "else", "false", "fn", "for", "if", "in", "let", "loop",
    "match", "mut", "return", "self", "true", "while", "f32", "u32", "i32", "usize", "u8", "bool",
    "float", "int", "vec2", "vec3", "vec4", "mat3", "mat4", "uniform", "out", "inout",
];

/// Every brace-delimited block of `t`, normalized, of at least [`MIN_TOKENS`].
fn blocks(t: &[String]) -> Vec<Vec<String>> {
    (0..t.len())
        .filter(|&k| t[k] == "{")
        .map(|k| body(t, k))
        .filter(|b| b.len() >= MIN_TOKENS)
        .map(normalized)
        .collect()
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        let name = e.file_name();
        if p.is_dir() && name != "target" && name != "recorded" && name != ".git" {
            files(&p, out);
        } else if matches!(
            p.extension().and_then(|x| x.to_str()),
            Some("rs" | "glsl" | "vert" | "frag")
        ) {
            out.push(p);
        }
    }
}

/// The answers: each solution's function bodies (Rust and GLSL) and each
/// trusted module's, named `file:function`.
fn answers(root: &Path, trusted: &[PathBuf]) -> Vec<(String, Vec<String>)> {
    let mut sources: Vec<PathBuf> = vec![];
    files(&root.join("solutions"), &mut sources);
    sources.extend(trusted.iter().map(|t| root.join(t)));
    let mut out = vec![];
    for s in sources {
        let text = std::fs::read_to_string(&s).unwrap();
        let glsl = s.extension().is_some_and(|x| x != "rs");
        let shown = s.strip_prefix(root).unwrap().display().to_string();
        for (name, b) in bodies(&text, glsl) {
            if b.len() >= MIN_TOKENS {
                out.push((format!("{shown}:{name}"), normalized(&b)));
            }
        }
    }
    out
}

/// The edition's `labs args` in `edition`, without a display: whether it
/// succeeded, and what it wrote.
fn run(edition: &Path, args: &[&str]) -> (bool, String) {
    let o = Command::new(edition.join("labs-edition"))
        .args(args)
        .current_dir(edition)
        .env_remove("LABS_ROOT")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove(framework::rng::SEED_VARIABLE)
        .output()
        .expect("run the edition's labs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    (o.status.success(), text)
}

/// Builds the edition as `labs-edition` in the submissions' build folder,
/// where a submission's build left the framework an edition holds (the same
/// files, built the same way), so that only the edition's own crates compile;
/// returns the folder it runs in.
fn build(edition: &Path) -> PathBuf {
    use labs_cli::submission::{build_dirs, cargo_build, slot_manifest, sync};
    let (slot, target) = build_dirs();
    // The edition's files over the folder's (what it lacks, the solutions, stays).
    for e in std::fs::read_dir(edition).unwrap().flatten() {
        if e.file_name() != "out" && e.file_name() != ".git" {
            sync(&e.path(), &slot.join(e.file_name())).unwrap();
        }
    }
    let mut members = vec![
        "labs".to_string(),
        "labs-cli".into(),
        "labs-framework".into(),
    ];
    members.extend(
        labs::LABS
            .iter()
            .map(|l| format!("{}_exercise", l.info().name)),
    );
    let manifest = std::fs::read_to_string(edition.join("Cargo.toml")).unwrap();
    let manifest = slot_manifest(&manifest, "labs-edition", &members);
    std::fs::write(slot.join("Cargo.toml"), manifest).unwrap();
    let (o, exe) = cargo_build(&slot, &target, "labs-edition").expect("run cargo");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "the edition does not build:\n{stderr}");
    // A student builds it too: no warning (cargo repeats those of crates
    // built before).
    assert!(
        !stderr.contains("warning"),
        "the edition's build warns:\n{stderr}"
    );
    std::fs::copy(exe, slot.join("labs-edition")).unwrap();
    slot
}

fn results(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("results.json")).expect("JSON")
}

#[test]
fn edition_holds_no_answer_builds_and_grades_from_its_recording() {
    let _slot = common::slot();
    let root = framework::assets::root();
    let scratch = common::scratch("edition");
    let edition = scratch.join("course");
    write_edition(&edition);
    // Its lock file is its manifest's: a student's first build leaves it as it is.
    let mut cargo = Command::new(env!("CARGO"));
    cargo
        .args(["tree", "--locked", "--offline", "--quiet"])
        .current_dir(&edition);
    output_of(cargo, "cargo tree --locked in the edition");

    // No solution and no trusted module; what it keeps, as the project has it.
    assert!(!edition.join("solutions").exists());
    assert!(!edition.join("tests").exists());
    assert!(edition.join("recorded/recorded.json").is_file());
    // A probe graded by digest has digests in its reference's record in place
    // of the values they are read from.
    let mut digested = vec![];
    for lab in labs::LABS {
        let name = lab.info().name;
        for probe in framework::lab::probes(*lab) {
            let full =
                framework::grading::Outcome::load(&common::recorded().join(name).join(&probe.name));
            let at = edition.join("recorded").join(name).join(&probe.name);
            let record = framework::grading::Record::load(&at).expect("a recorded probe");
            // Graded on the students' own CPUs.
            assert!(record.portable, "{}: not marked portable", at.display());
            // Every picture kept, those another probe holds read from there.
            let back = framework::grading::Outcome::load_recorded(&at).expect("a recorded outcome");
            if let Ok(full) = &full {
                assert!(
                    back.images == full.images,
                    "{}: pictures differ",
                    at.display()
                );
            }
            let Some(mut want) = full.as_ref().ok().and_then(|o| probe.digested(o)) else {
                continue;
            };
            want.record.portable = true;
            want.record.beside = record.beside.clone();
            let json = |r: &framework::grading::Record| serde_json::to_string(r).unwrap();
            assert_eq!(json(&record), json(&want.record), "{}", at.display());
            let full = &full.as_ref().unwrap().record;
            assert!(
                !record.digests.is_empty() && record.values.len() < full.values.len(),
                "{}: {} digested tests, {} of {} values kept",
                at.display(),
                record.digests.len(),
                record.values.len(),
                full.values.len()
            );
            digested.push(probe.name.clone());
        }
    }
    assert!(digested.len() >= 3, "probes graded by digest: {digested:?}");
    // relief_mapping's seven variants record one ray-traced truth a scene: it
    // is kept once.
    let relief = edition.join("recorded/relief_mapping");
    let truths: usize = std::fs::read_dir(&relief)
        .unwrap()
        .flatten()
        .flat_map(|probe| {
            std::fs::read_dir(probe.path())
                .into_iter()
                .flatten()
                .flatten()
        })
        .filter(|f| f.file_name().to_string_lossy().ends_with(".truth_uv.png"))
        .count();
    let scenes = framework::labs::relief_mapping::cases::probe_scenes().len();
    assert_eq!(truths, scenes, "relief_mapping's truths, one a scene");
    let trusted: Vec<PathBuf> = [
        "framework/src/labs/refraction/truth.rs",
        "framework/src/labs/refraction/expect.rs",
        "framework/src/labs/planar_mirror/reference.rs",
        "framework/src/labs/glossy_reflections/bench.rs",
    ]
    .iter()
    .map(PathBuf::from)
    .collect();
    for t in &trusted {
        assert!(root.join(t).is_file(), "{} moved", t.display());
        assert!(
            !edition.join(t).exists(),
            "{} is in the edition",
            t.display()
        );
    }
    let mut kept = vec![];
    files(&edition, &mut kept);
    assert!(kept.len() > 100, "{} sources kept", kept.len());
    let manifest = std::fs::read_to_string(edition.join("Cargo.toml")).unwrap();
    assert!(!manifest.contains("solution") && !manifest.contains("answers"));

    // No answer's body in any source the edition keeps.
    let mut trusted_all = vec![];
    files(&root.join("framework/src"), &mut trusted_all);
    let trusted_all: Vec<PathBuf> = trusted_all
        .into_iter()
        .map(|p| p.strip_prefix(&root).unwrap().to_path_buf())
        .filter(|p| !edition.join(p).exists())
        .collect();
    assert!(
        trusted_all.len() >= 20,
        "the framework's trusted modules: {trusted_all:?}"
    );
    let answers = answers(&root, &trusted_all);
    assert!(answers.len() > 150, "{} answers' bodies", answers.len());
    let sources: Vec<(String, Vec<Vec<String>>)> = kept
        .iter()
        .map(|p| {
            (
                p.strip_prefix(&edition).unwrap().display().to_string(),
                blocks(&common::tokens(&std::fs::read_to_string(p).unwrap())),
            )
        })
        .collect();
    let mut found = vec![];
    for (name, b) in &answers {
        for (file, t) in &sources {
            if t.contains(b) {
                found.push(format!("{name} in {file}"));
            }
        }
    }
    let listed: Vec<String> = LEAKS.iter().map(|l| l.0.to_string()).collect();
    let unlisted: Vec<&String> = found.iter().filter(|f| !listed.contains(f)).collect();
    let gone: Vec<&String> = listed.iter().filter(|l| !found.contains(l)).collect();
    assert!(
        unlisted.is_empty() && gone.is_empty(),
        "{} answers' bodies are in the edition and not listed: {unlisted:#?}\n{} listed are gone: {gone:#?}",
        unlisted.len(),
        gone.len()
    );

    // It builds without the solutions.
    let slot = build(&edition);

    // It refuses what needs the solutions.
    let (ok, text) = run(&slot, &["grade", "--reference"]);
    assert!(!ok && text.contains("recorded reference only"), "{text}");
    let (ok, text) = run(
        &slot,
        &["render", "refraction", "--solution", "--out", "out/r"],
    );
    assert!(!ok && text.contains("holds no solution"), "{text}");

    // The README's first command, without a display: every lab's skeleton
    // rendered (those built on another lab's tasks not yet done said so) and
    // graded, and no panic for a student to read.
    let (ok, text) = run(&slot, &[]);
    assert!(ok && !text.contains("panicked"), "{text}");
    assert!(
        text.contains(
            "Scenes not drawn, for the reasons their notes give: relief_mapping (exercise), \
             dynamic_reflections (exercise), refraction (exercise), glossy_reflections (exercise)."
        ),
        "{text}"
    );
    // relief_mapping's plane scenes are drawn before normal_mapping is done;
    // its curved ones say what they wait for.
    assert!(
        text.contains("relief_mapping.comparison.exercise.png")
            && text.contains("note: sphere: not drawn: error: the sphere and the cylinder take their tangent frames from the normal_mapping lab's tasks 1 to 4: not implemented: task 1"),
        "{text}"
    );

    // Alone, relief_mapping says which scenes wait for normal_mapping, and
    // leaves out without blame the four that only the ground truth draws.
    let args = [
        "render",
        "relief_mapping",
        "--size",
        "64x48",
        "--out",
        "out/relief",
    ];
    let (ok, text) = run(&slot, &args);
    assert!(
        !ok && text.contains(
            "2 of 12 scenes not drawn, each for the reason its note gives: sphere, cylinder"
        ),
        "{text}"
    );
    let left_out = text
        .lines()
        .filter(|l| {
            l.ends_with(
                "left out: drawn from the ground truth, which the students' edition does not hold",
            )
        })
        .count();
    assert_eq!(left_out, 4, "{text}");

    // The skeleton scores nothing, every test named, against the recording.
    let (ok, text) = run(&slot, &["grade", "--jobs", "2", "--out", "out/skeleton"]);
    assert!(ok, "{text}");
    assert!(text.contains("recorded in"), "{text}");
    let r = results(&slot.join("out/skeleton/results.json"));
    let tests = r["tests"].as_array().unwrap();
    let probes: usize = labs::LABS
        .iter()
        .map(|l| {
            framework::lab::probes(*l)
                .iter()
                .map(|p| p.tests.len())
                .sum::<usize>()
        })
        .sum();
    assert_eq!(tests.len(), probes, "{r:#}");
    assert_eq!(r["score"].as_f64(), Some(0.0), "{r:#}");
    // relief_mapping's curved meshes take normal_mapping's tangent frames, the
    // student's own here: their `todo!()` ends no worker and hides none of
    // relief_mapping's own tasks, which each test names as not done (the
    // curved scenes alone wait for normal_mapping:
    // `relief_mapping_curved_scenes_alone_wait_for_normal_mapping`).
    let output = |t: &serde_json::Value| t["output"].as_str().unwrap_or("").to_string();
    let relief: Vec<String> = tests
        .iter()
        .filter(|t| {
            t["name"]
                .as_str()
                .unwrap_or("")
                .starts_with("relief_mapping.")
        })
        .map(|t| format!("{}: {}", t["name"], output(t)))
        .collect();
    let otherwise: Vec<&String> = relief
        .iter()
        .filter(|t| !t.contains("not implemented") || t.contains("normal_mapping"))
        .collect();
    assert!(
        relief.len() > 50 && otherwise.is_empty(),
        "{} of {} relief_mapping tests do not name its own task not done: {otherwise:#?}",
        otherwise.len(),
        relief.len()
    );

    window_shows_the_recorded_reference(&slot);

    // The solutions handed in score full marks in every lab, the march's inputs
    // (made with an answer), the labs built on another lab's tasks and the GL
    // state graded by digest included.
    for lab in labs::LABS {
        common::hand_in_solution(lab.info().name, &edition.join("exercises"));
    }
    build(&edition);
    let args = ["grade", "--jobs", "2", "--out", "out/solutions"];
    let (ok, text) = run(&slot, &args);
    assert!(ok, "{text}");
    let r = results(&slot.join("out/solutions/results.json"));
    let failed: Vec<String> = r["tests"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|t| t["score"] != t["max_score"])
        .map(|t| format!("{}: {}", t["name"], t["output"]))
        .collect();
    assert!(
        failed.is_empty(),
        "{} tests failed: {failed:#?}",
        failed.len()
    );
    // Every public test of every lab.
    assert_eq!(r["tests"].as_array().unwrap().len(), probes, "{r:#}");
}

/// The edition's window runs no reference: under R it shows the picture
/// recorded of the named scene at the scene's own camera and says so, and
/// where the camera has moved (`--resume` moves it before the first frame)
/// it says that the reference is recorded elsewhere.
fn window_shows_the_recorded_reference(slot: &Path) {
    let Some(x) = crate::desktop::Xvfb::start("edition.window_shows_the_recorded_reference") else {
        return;
    };
    let (lab, scene) = ("refraction", "sphere_two");
    // Recorded as `labs edition` records them, smaller: the window's scene,
    // and the lab's first, its card's in the launcher.
    for scene in [scene, "sphere_one"] {
        let o = Command::new(env!("CARGO_BIN_EXE_labs"))
            .args(["render", lab, "--solution", "--scene", scene])
            .args(["--size", "128x128", "--out"])
            .arg(slot.join("recorded/scenes").join(lab))
            .output()
            .expect("run labs render");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let camera = |yaw: f32| {
        serde_json::json!({
            "target": [0.0, 0.0, 0.0], "distance": 3.4, "yaw": yaw, "pitch": 0.3, "fov_y": 0.8
        })
    };
    for (moved, said) in [
        (None, "the reference as recorded for the students' edition"),
        (Some(camera(1.5)), "the view has moved"),
    ] {
        let resume = slot.join("resume.json");
        let mut saved = serde_json::json!({ "scene": scene, "view": "reference" });
        if let Some(c) = &moved {
            saved["camera"] = c.clone();
        }
        std::fs::write(&resume, saved.to_string()).unwrap();
        let resume = resume.to_str().unwrap();
        let notes = on_screen(slot, &x, &["run", lab, "--resume", resume])["notes"].to_string();
        assert!(
            notes.contains(said),
            "camera {moved:?}: the window's notes do not say {said:?}: {notes}"
        );
    }
    // The edition's first screen: its launcher shows the recorded picture and
    // renders none, and offers no solution (this folder, where submissions are
    // built, holds the solutions' crates: the edition must not use them).
    let app = on_screen(slot, &x, &["launcher"]);
    let card = |name: &str| crate::desktop::launcher_card(&app, name);
    assert_eq!(card(lab)["picture"], "recorded", "{app:#}");
    assert_eq!(card("normal_mapping")["picture"], "none", "{app:#}");
    assert!(
        app["labs"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| c["solution"] == false),
        "the edition's launcher offers a solution: {app:#}"
    );
    assert!(
        !slot.join("out/launcher").exists(),
        "the edition's launcher rendered pictures"
    );
}

/// The edition's window `args` (`run LAB …` or `launcher`) on `x`'s display,
/// saved as `<args[0]>.png` after a few frames: its app's last report.
fn on_screen(slot: &Path, x: &crate::desktop::Xvfb, args: &[&str]) -> Value {
    let report = slot.join(format!("{}.json", args[0]));
    let mut window = Command::new(slot.join("labs-edition"));
    window
        .args(args)
        .arg("--report")
        .arg(&report)
        .arg("--screenshot")
        .arg(slot.join(format!("{}.png", args[0])))
        .current_dir(slot)
        .env("DISPLAY", &x.display)
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("LABS_ROOT");
    output_of(window, &format!("labs {args:?} in the edition"));
    results(&report)["app"].clone()
}

/// `labs edition --no-pictures` into `out` from the suite's recording; what it says.
fn write_edition(out: &Path) -> String {
    let mut labs = Command::new(env!("CARGO_BIN_EXE_labs"));
    labs.args(["edition", "--no-pictures", "--out"])
        .arg(out)
        .arg("--recorded")
        .arg(common::recorded());
    output_of(labs, "labs edition")
}

/// `git args` in `dir`, with a name of its own to commit under; its output.
fn git(dir: &Path, args: &[&str]) -> String {
    let mut git = Command::new("git");
    git.args([
        "-c",
        "user.name=student",
        "-c",
        "user.email=student@localhost",
    ])
    .args(args)
    .current_dir(dir);
    output_of(git, &format!("git {args:?} in {}", dir.display()))
}

/// What `command` writes, where it succeeds.
fn output_of(mut command: Command, what: &str) -> String {
    let o = command.output().unwrap_or_else(|e| panic!("{what}: {e}"));
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        o.status.success(),
        "{what} failed:\n{text}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    text
}

/// A later edition written into the same repository commits on top of the
/// earlier one and leaves `exercises/` as it was, so that a student's pull of
/// a framework fix merges with their own commits; the student's clone is a
/// submission as a copy of this project is.
#[test]
fn edition_update_commits_on_top_and_keeps_the_students_work() {
    let scratch = common::scratch("update");
    let (course, student) = (scratch.join("course"), scratch.join("student"));
    let edition = || write_edition(&course);
    let commits = || {
        git(&course, &["rev-list", "--count", "HEAD"])
            .trim()
            .to_string()
    };
    let said = edition();
    assert!(said.contains("committed the edition"), "{said}");
    assert_eq!(commits(), "1");
    // The term's first edition, as it was before a fix of the framework, and the
    // skeleton as it was handed out then.
    let (lib, exercise) = (
        Path::new("framework/src/lib.rs"),
        Path::new("exercises/normal_mapping/src/lib.rs"),
    );
    let append = |dir: &Path, file: &Path, line: &str| {
        let mut text = std::fs::read_to_string(dir.join(file)).unwrap();
        text.push_str(line);
        std::fs::write(dir.join(file), text).unwrap();
    };
    append(&course, lib, "// before the fix\n");
    append(&course, exercise, "// as first handed out\n");
    git(&course, &["commit", "-qam", "the term's first edition"]);
    git(&scratch, &["clone", "-q", "course", "student"]);
    append(&student, exercise, "// the student's work\n");
    git(&student, &["commit", "-qam", "task 1"]);

    let said = edition();
    let kept = format!("kept the exercises of {} labs", labs::LABS.len());
    assert!(said.contains(&kept), "{said}");
    assert_eq!(commits(), "3", "{said}");
    let read = |dir: &Path, file: &Path| std::fs::read_to_string(dir.join(file)).unwrap();
    let root = framework::assets::root();
    assert_eq!(
        read(&course, lib),
        read(&root, lib),
        "the framework is fixed"
    );
    assert!(read(&course, exercise).ends_with("// as first handed out\n"));
    // Nothing changed since: no commit.
    assert!(edition().contains("as the last commit had it"));
    assert_eq!(commits(), "3");

    git(&student, &["pull", "-q", "--no-rebase", "--no-edit"]);
    assert_eq!(read(&student, lib), read(&root, lib), "the fix is pulled");
    let work = read(&student, exercise);
    assert!(
        work.ends_with("// as first handed out\n// the student's work\n"),
        "{work}"
    );

    // The student's clone is handed in as it is: the server's grader takes its
    // exercises, full marks for a lab done.
    let _slot = common::slot();
    common::hand_in_solution("normal_mapping", &student.join("exercises"));
    let out = scratch.join("graded");
    let mut labs = Command::new(env!("CARGO_BIN_EXE_labs"));
    labs.args(["grade", "normal_mapping", "--jobs", "2", "--submission"])
        .arg(&student)
        .arg("--out")
        .arg(&out)
        .env_remove(framework::rng::SEED_VARIABLE);
    output_of(labs, "labs grade --submission (the student's clone)");
    let r = results(&out.join("results.json"));
    assert_eq!(r["score"].as_f64(), Some(common::max_score(&r)), "{r:#}");
}
