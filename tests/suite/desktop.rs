//! The desktop paths, on Linux under Xvfb: each lab's window through GLX (the
//! platform API glutin prefers there), and grading on a hidden window's
//! context, the path of a machine without an EGL device (macOS, Windows).

use crate::common;

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};

/// An X server of its own, on the display number it picked.
pub(crate) struct Xvfb {
    child: Child,
    pub(crate) display: String,
}

impl Xvfb {
    /// An X server, or `None` (with the skip said) on a machine without Xvfb.
    pub(crate) fn start(check: &str) -> Option<Self> {
        let xvfb = common::program(&["Xvfb"], "xvfb", &format!("desktop.{check}"))?;
        let mut child = Command::new(xvfb)
            // -noreset: the server would reset whenever its last client (a
            // grading worker) leaves, and refuse the next one while it does.
            .args([
                "-displayfd",
                "1",
                "-noreset",
                "-screen",
                "0",
                "1280x800x24",
                "-nolisten",
                "tcp",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("Xvfb (Debian's xvfb; `.ci/run` installs it)");
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .expect("Xvfb's display number");
        Some(Self {
            child,
            display: format!(":{}", line.trim()),
        })
    }

    /// `labs` on this display, in the workspace at `root` (`LABS_ROOT`).
    fn command(&self, root: &std::path::Path) -> Command {
        let mut c = Command::new(env!("CARGO_BIN_EXE_labs"));
        c.env("DISPLAY", &self.display)
            .env("LABS_ROOT", root)
            .env_remove("WAYLAND_DISPLAY");
        c
    }

    fn labs(&self, args: &[&str], env: &[(&str, &str)]) -> (bool, String) {
        let out = Command::new(env!("CARGO_BIN_EXE_labs"))
            .args(args)
            .env("DISPLAY", &self.display)
            .env_remove("WAYLAND_DISPLAY")
            .envs(env.iter().copied())
            .output()
            .expect("run labs");
        let text = String::from_utf8_lossy(&out.stdout).to_string()
            + &String::from_utf8_lossy(&out.stderr);
        (out.status.success(), text)
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[test]
fn each_lab_window_draws_through_glx() {
    let Some(x) = Xvfb::start("each_lab_window_draws_through_glx") else {
        return;
    };
    let dir = common::scratch("desktop_windows");
    for lab in labs::LABS {
        let name = lab.info().name;
        // The skeleton: with no task done, a lab's window still shows its
        // scene (what the scaffold can draw without them). The solution's
        // windows of a lab with named scenes are those of
        // `each_named_scene_shows_its_own_picture`.
        let mut sides = vec![("exercise", None)];
        if lab.info().scenes.is_empty() {
            sides.push(("solution", Some("--solution")));
        }
        for (side, flag) in sides {
            let shot = dir.join(format!("{name}.{side}.png"));
            let mut args = vec!["run", name, "--screenshot", shot.to_str().unwrap()];
            args.extend(flag);
            let (ok, text) = x.labs(&args, &[]);
            // A lab that names no scene and opens no window of its own (the
            // framework's default window shows the named scenes) says so.
            if lab.info().scenes.is_empty()
                && !ok
                && text.contains(&format!("lab `{name}` has no window"))
            {
                continue;
            }
            assert!(ok, "labs run {name} ({side}) under Xvfb:\n{text}");
            assert_shows_a_scene(&format!("{name} ({side})"), &text, &shot);
        }
    }
    // The skeleton's refracting sphere, at the view's centre, is the striped
    // grey placeholder (shaders/common/placeholder.glsl), not the sky behind it.
    assert_placeholder_at_the_centre(&dir.join("refraction.exercise.png"));
}

/// The middle of the view (right of the panel) shows grey stripes: every
/// pixel grey within a few levels, of two greys at least 16 levels apart.
fn assert_placeholder_at_the_centre(shot: &std::path::Path) {
    let img = image::open(shot).expect("the screenshot").to_rgb8();
    let (w, h) = img.dimensions();
    // The panel is some 260 pixels wide; the sphere fills the view's middle.
    let (cx, cy) = ((w + 260) / 2, h / 2);
    let middle = image::imageops::crop_imm(&img, cx - 20, cy - 20, 40, 40).to_image();
    let coloured = middle
        .pixels()
        .filter(|p| p.0.iter().max().unwrap() - p.0.iter().min().unwrap() > 6)
        .count();
    let greys: Vec<u8> = middle.pixels().map(|p| p.0[1]).collect();
    let (lo, hi) = (greys.iter().min().unwrap(), greys.iter().max().unwrap());
    assert!(
        coloured == 0 && hi - lo >= 16,
        "{}: the view's middle is not the striped grey placeholder: {coloured} of 1600 \
         pixels coloured, greys from {lo} to {hi}",
        shot.display()
    );
}

/// The window ran on GLX and its view, right of the panel, shows a shaded
/// scene: hundreds of colours, where a black view has one (the panel's text
/// has many: left out).
fn assert_shows_a_scene(what: &str, text: &str, shot: &std::path::Path) {
    assert!(
        text.contains("GLX"),
        "{what}: the window's context is not GLX's:\n{text}"
    );
    let img = image::open(shot).expect("the screenshot").to_rgb8();
    let (w, h) = img.dimensions();
    let view = image::imageops::crop_imm(&img, w / 2, 0, w / 2, h).to_image();
    let colours: std::collections::HashSet<_> = view.pixels().map(|p| p.0).collect();
    assert!(
        colours.len() > 100,
        "{what}: the view shows {} colours only",
        colours.len()
    );
}

/// A window opened at another scene (`--resume` names it, as `labs watch`
/// does) shows another picture, in every lab: the scene reaches the view, the
/// view is not one picture whatever is asked.
#[test]
fn each_named_scene_shows_its_own_picture() {
    let Some(x) = Xvfb::start("each_named_scene_shows_its_own_picture") else {
        return;
    };
    let dir = common::scratch("desktop_scenes");
    let cases = [
        ("normal_mapping", ["sphere_plane", "uv_seam"]),
        ("normal_map_generation", ["brick.png", "waves (analytic)"]),
        ("relief_mapping", ["bricks", "steps"]),
        ("planar_mirror", ["front", "grazing"]),
        ("environment_mapping", ["sphere_cube", "torus_cube"]),
        ("dynamic_reflections", ["static", "moving"]),
        ("refraction", ["sphere_one", "torus_two"]),
        ("glossy_reflections", ["sphere_city", "torus_sun"]),
    ];
    // A lab without named scenes has no window of its own to show them in.
    let names: Vec<&str> = labs::LABS
        .iter()
        .map(|l| l.info())
        .filter(|i| !i.scenes.is_empty())
        .map(|i| i.name)
        .collect();
    assert_eq!(
        names,
        cases.map(|c| c.0),
        "every lab with scenes, in the table's order"
    );
    for (lab, scenes) in cases {
        let mut views = vec![];
        for scene in scenes {
            let settings = dir.join(format!("{lab}.{scene}.json"));
            let report = dir.join(format!("{lab}.{scene}.report.json"));
            let shot = dir.join(format!("{lab}.{scene}.png"));
            std::fs::write(&settings, serde_json::json!({ "scene": scene }).to_string()).unwrap();
            let path = |p: &std::path::Path| p.to_str().unwrap().to_string();
            let args = [
                "run".to_string(),
                lab.into(),
                "--solution".into(),
                "--resume".into(),
                path(&settings),
                "--report".into(),
                path(&report),
                "--screenshot".into(),
                path(&shot),
            ];
            let (ok, text) = x.labs(&args.iter().map(String::as_str).collect::<Vec<_>>(), &[]);
            assert!(ok, "labs run {lab} at {scene}:\n{text}");
            // The first of each pair is a shaded scene; the second may be
            // a view with few colours (planar_mirror's grazing mirror).
            if views.is_empty() {
                assert_shows_a_scene(&format!("{lab} (solution) at {scene}"), &text, &shot);
            } else {
                assert!(
                    text.contains("GLX"),
                    "{lab} at {scene}: not on GLX:\n{text}"
                );
            }
            let r: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
            assert_eq!(r["app"]["settings"]["scene"], scene, "{lab}: {r:#}");
            views.push(r["view_hash"].clone());
        }
        assert_ne!(
            views[0], views[1],
            "{lab}: {scenes:?} show the same picture"
        );
    }
}

#[test]
fn grading_on_a_hidden_window_scores_the_solutions_in_full() {
    let Some(x) = Xvfb::start("grading_on_a_hidden_window_scores_the_solutions_in_full") else {
        return;
    };
    let out = common::scratch("desktop_hidden_grade");
    // Against the headless reference: the solutions, drawn on the window's
    // context, must earn there what they earn headless.
    let (ok, text) = x.labs(
        &[
            "grade",
            "--reference",
            "--recorded",
            common::recorded().to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &[("LABS_CONTEXT", "window")],
    );
    assert!(ok, "grade --reference on a hidden window:\n{text}");
    assert!(
        text.contains("GLX 1.4, window"),
        "the grade does not name the hidden window's GLX context:\n{text}"
    );
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    common::assert_graded_as_headless(
        "the solutions on a hidden window, against the recording",
        &r,
    );
}

/// A window's live reload, driven as a student would: the exercise's
/// `tasks.glsl` (a copy, in a workspace of its own) saved under a running
/// window changes the view; a save that does not compile shows the error with
/// the student's file and line and keeps the last picture that compiled; the
/// fix clears it.
#[test]
fn a_saved_shader_reloads_under_a_running_window() {
    let Some(x) = Xvfb::start("a_saved_shader_reloads_under_a_running_window") else {
        return;
    };
    let (root, real) = workspace("desktop_reload");
    let lab = "environment_mapping";
    let shaders = root.join("exercises").join(lab).join("shaders");
    std::fs::create_dir_all(&shaders).unwrap();
    let tasks = shaders.join("tasks.glsl");
    let skeleton =
        std::fs::read_to_string(real.join("exercises").join(lab).join("shaders/tasks.glsl"))
            .unwrap();
    let solved =
        std::fs::read_to_string(real.join("solutions").join(lab).join("shaders/tasks.glsl"))
            .unwrap();
    std::fs::write(&tasks, &skeleton).unwrap();
    let report = root.join("report.json");
    let child = x
        .command(&root)
        .args(["run", lab, "--report", report.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("labs run");
    struct Kill(Child);
    impl Drop for Kill {
        fn drop(&mut self) {
            let _ = self.0.kill();
            let _ = self.0.wait();
        }
    }
    let _window = Kill(child);
    let wait_for = |what: &str, done: &dyn Fn(&serde_json::Value) -> bool| {
        wait_for_report(&report, what, &String::new, &|r, _| done(r))
    };
    let reloads = |r: &serde_json::Value| r["app"]["reloads"].as_u64().unwrap_or(0);
    let first = wait_for("the first frame", &|r| r["frame"].as_u64().is_some());
    assert_eq!(
        first["app"]["shader_errors"],
        serde_json::json!([]),
        "{first:#}"
    );
    let skeleton_view = first["view_hash"].clone();

    std::fs::write(&tasks, &solved).unwrap();
    let solved_report = wait_for("the solved shader's picture", &|r| {
        reloads(r) >= 1 && r["view_hash"] != skeleton_view
    });
    let seconds = solved_report["app"]["reload_seconds"].as_f64().unwrap();
    println!("save to new picture: {seconds:.3} s");
    assert!(seconds < 10.0, "the reload took {seconds} s");
    let solved_view = solved_report["view_hash"].clone();

    let broken = format!("{solved}\nthis is not GLSL;\n");
    let bad_line = broken.lines().count();
    std::fs::write(&tasks, &broken).unwrap();
    let error = wait_for("the syntax error", &|r| {
        reloads(r) >= 2
            && r["app"]["shader_errors"]
                .as_array()
                .is_some_and(|e| !e.is_empty())
    });
    let text = error["app"]["shader_errors"].to_string();
    let place = format!("exercises/{lab}/shaders/tasks.glsl:{bad_line}:");
    assert!(
        text.contains(&place),
        "the error does not name {place}: {text}"
    );
    assert_eq!(
        error["view_hash"], solved_view,
        "the view did not keep the last program that compiled"
    );

    std::fs::write(&tasks, &solved).unwrap();
    let fixed = wait_for("the fix", &|r| {
        reloads(r) >= 3 && r["app"]["shader_errors"] == serde_json::json!([])
    });
    assert_eq!(fixed["view_hash"], solved_view);
}

/// `labs watch`, with a stand-in for cargo (`LABS_WATCH_BUILD`: a real build
/// of the workspace would take minutes here): the window opens at the scene,
/// camera and view saved; a saved source rebuilds it and reopens the window
/// from the settings as they are then; a build that fails prints the first
/// error, with the file and line, and leaves the window open; closing the
/// window ends the watch.
#[test]
fn a_saved_rust_source_reopens_the_window_where_it_was() {
    use std::sync::{Arc, Mutex};
    let Some(x) = Xvfb::start("a_saved_rust_source_reopens_the_window_where_it_was") else {
        return;
    };
    let (root, real) = workspace("desktop_watch");
    let lab = "dynamic_reflections";
    let exercise = root.join("exercises").join(lab);
    std::fs::create_dir_all(exercise.join("src")).unwrap();
    std::os::unix::fs::symlink(
        real.join("exercises").join(lab).join("shaders"),
        exercise.join("shaders"),
    )
    .unwrap();
    let lib = exercise.join("src/lib.rs");
    std::fs::write(&lib, "// the student's tasks\n").unwrap();
    let cache = root.join("target/labs-cache/watch");
    std::fs::create_dir_all(&cache).unwrap();
    let settings = cache.join(format!("{lab}.json"));
    // The window's `--ready` file: its pid once its first frame is drawn.
    let report = cache.join(format!("{lab}.ready.json"));
    let saved = |distance: f32| {
        serde_json::json!({
            "scene": "static",
            "camera": {"target": [0.0, 0.0, 0.0], "distance": distance, "yaw": 1.0, "pitch": 0.25, "fov_y": 0.75},
            "view": "reference",
        })
    };
    std::fs::write(&settings, saved(7.5).to_string()).unwrap();
    let error = format!("exercises/{lab}/src/lib.rs:3:5: error[E0308]: mismatched types");
    let mut watch = x
        .command(&root)
        .args(["watch", lab])
        .env(
            "LABS_WATCH_BUILD",
            format!("test ! -e broken || {{ echo '{error}' >&2; exit 101; }}"),
        )
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("labs watch");
    let said = Arc::new(Mutex::new(String::new()));
    for pipe in [
        Box::new(watch.stdout.take().unwrap()) as Box<dyn std::io::Read + Send>,
        Box::new(watch.stderr.take().unwrap()),
    ] {
        let said = said.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(pipe).lines().map_while(Result::ok) {
                said.lock().unwrap().push_str(&(line + "\n"));
            }
        });
    }
    let log = || said.lock().unwrap().clone();
    let wait_for = |what: &str, done: &dyn Fn(&serde_json::Value, &str) -> bool| {
        wait_for_report(&report, what, &log, done)
    };
    // What the window keeps for `--resume`, written by its first frame.
    let where_ = |_: &serde_json::Value| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(&settings).unwrap()).unwrap()
    };
    let first = wait_for("the first window", &|r, _| r["pid"].is_u64());
    assert_eq!(where_(&first), saved(7.5), "the first window's settings");
    // As if the student had turned the camera in the first window.
    std::fs::write(&settings, saved(9.25).to_string()).unwrap();
    std::fs::write(&lib, "// the student's tasks, saved\n").unwrap();
    let second = wait_for("the reopened window", &|r, out| {
        r["pid"].is_u64() && r["pid"] != first["pid"] && out.contains("reopened")
    });
    assert_eq!(
        where_(&second),
        saved(9.25),
        "the reopened window's settings"
    );

    std::fs::write(root.join("broken"), "").unwrap();
    std::fs::write(&lib, "// the student's tasks, broken\n").unwrap();
    wait_for("the build error", &|_, out| {
        out.contains("does not compile")
    });
    let out = said.lock().unwrap().clone();
    assert!(
        out.contains(&error),
        "the first error is not shown whole:\n{out}"
    );
    let still: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(still["pid"], second["pid"], "the window did not stay open");

    let pid = second["pid"].to_string();
    assert!(Command::new("kill").arg(&pid).status().unwrap().success());
    let start = std::time::Instant::now();
    while watch.try_wait().unwrap().is_none() {
        assert!(
            start.elapsed() < std::time::Duration::from_secs(20),
            "labs watch did not end with its window"
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert!(watch.wait().unwrap().success());
}

/// A window's `--report` (or `--ready`) once `done` holds of it and of `log()` (what the
/// command said so far), within a minute; else a failure with the last of both.
fn wait_for_report(
    report: &std::path::Path,
    what: &str,
    log: &dyn Fn() -> String,
    done: &dyn Fn(&serde_json::Value, &str) -> bool,
) -> serde_json::Value {
    let start = std::time::Instant::now();
    let mut last = serde_json::Value::Null;
    while start.elapsed() < std::time::Duration::from_secs(60) {
        // Written aside and renamed: a report read is whole.
        if let Ok(text) = std::fs::read_to_string(report) {
            last = serde_json::from_str(&text).expect("the report is JSON");
        }
        if done(&last, &log()) {
            return last;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    panic!(
        "{what}: not seen within 60 s; the window's last report: {last:#}\nthe command said:\n{}",
        log()
    );
}

/// A workspace of its own for a window (`LABS_ROOT`): the scaffold's shaders,
/// the assets and the solutions linked from this one, `exercises/` left to the
/// test; and this workspace's root.
fn workspace(name: &str) -> (std::path::PathBuf, &'static std::path::Path) {
    let root = common::scratch(name);
    let real = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for shared in ["shaders", "assets", "solutions"] {
        std::os::unix::fs::symlink(real.join(shared), root.join(shared)).unwrap();
    }
    (root, real)
}

/// The launcher's cards, from the files: one Rust task's `todo!()` gone, one
/// GLSL task's marker gone, the last grade's points in `out/grade/results.json`
/// and the two files saved since; a lab never graded says to read the handout.
/// Each card's picture rendered once with the solution, then kept; French by
/// default, English where `LABS_LANG` asks.
/// Lab `name`'s card in a launcher's report (`app`, its `--report`'s).
pub(crate) fn launcher_card(app: &serde_json::Value, name: &str) -> serde_json::Value {
    app["labs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["name"] == name)
        .cloned()
        .unwrap_or_else(|| panic!("no card of {name}: {app:#}"))
}

#[test]
fn the_launcher_shows_each_labs_card() {
    let Some(x) = Xvfb::start("the_launcher_shows_each_labs_card") else {
        return;
    };
    let (root, real) = workspace("desktop_launcher");
    let lab = "normal_mapping";
    let (from, to) = (
        real.join("exercises").join(lab),
        root.join("exercises").join(lab),
    );
    for dir in ["src", "shaders"] {
        std::fs::create_dir_all(to.join(dir)).unwrap();
    }
    // The other labs' skeletons as they are, where the handout's numbers are read.
    for other in std::fs::read_dir(real.join("exercises")).unwrap().flatten() {
        if other.file_name() != lab {
            std::os::unix::fs::symlink(
                other.path(),
                root.join("exercises").join(other.file_name()),
            )
            .unwrap();
        }
    }
    let cwd = root.join("cwd");
    std::fs::create_dir_all(cwd.join("out/grade")).unwrap();
    let results = serde_json::json!({"score": 3.0, "output": "", "tests": [
        {"name": format!("{lab}.decode"), "score": 1.0, "max_score": 2.0},
        {"name": format!("{lab}.shading"), "score": 2.0, "max_score": 8.0},
        {"name": "planar_mirror.other", "score": 5.0, "max_score": 5.0},
    ]});
    std::fs::write(cwd.join("out/grade/results.json"), results.to_string()).unwrap();
    // Saved after the grade: the card counts them.
    std::thread::sleep(std::time::Duration::from_millis(20));
    let lib = std::fs::read_to_string(from.join("src/lib.rs")).unwrap();
    let glsl = std::fs::read_to_string(from.join("shaders/tasks.glsl")).unwrap();
    // The module's doc names `todo!()` once, the GLSL file's header the
    // marker: neither is a task.
    let marker = "\n#pragma labs_todo(";
    let (rust_tasks, marked) = (
        lib.matches("todo!(\"").count(),
        glsl.matches(marker).count(),
    );
    assert!(rust_tasks > 1 && marked > 1, "the skeleton has its tasks");
    std::fs::write(
        to.join("src/lib.rs"),
        lib.replacen("todo!(\"", "unimplemented!(\"", 1),
    )
    .unwrap();
    let pragma = glsl.find(marker).unwrap() + 1;
    let end = pragma + glsl[pragma..].find('\n').unwrap();
    std::fs::write(
        to.join("shaders/tasks.glsl"),
        format!("{}{}", &glsl[..pragma], &glsl[end..]),
    )
    .unwrap();
    let open = |lang: &str| {
        let report = root.join(format!("launcher_{lang}.json"));
        let out = x
            .command(&root)
            .args(["launcher", "--screenshot"])
            .arg(root.join(format!("launcher_{lang}.png")))
            .arg("--report")
            .arg(&report)
            .env("LABS_LANG", lang)
            .current_dir(&cwd)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let r: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
        r["app"].clone()
    };
    let fr = open("fr");
    assert_eq!(fr["lang"], "fr");
    let nm = launcher_card(&fr, lab);
    assert_eq!(nm["rust"], serde_json::json!([1, rust_tasks]), "{nm:#}");
    assert_eq!(nm["glsl"], serde_json::json!([1, marked]), "{nm:#}");
    assert_eq!(nm["grade"], serde_json::json!([3.0, 10.0]), "{nm:#}");
    assert_eq!(nm["changed"], 2, "{nm:#}");
    let next: Vec<&str> = nm["next"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    // The first task not done, by the handout's numbers: task 1 is done.
    assert!(
        next[0].starts_with("La tâche ")
            && next[0].ends_with("est la suivante.")
            && !next[0].contains("tâche 1 "),
        "{next:?}"
    );
    assert_eq!(
        next[1], "Notez à nouveau : 2 fichiers ont changé depuis la dernière note.",
        "{next:?}"
    );
    let refraction = launcher_card(&fr, "refraction");
    assert_eq!(refraction["grade"], serde_json::Value::Null);
    assert_eq!(
        refraction["next"][0],
        "Lisez l'énoncé, puis commencez par la tâche 1a (refract)."
    );
    let labs = fr["labs"].as_array().unwrap();
    assert_eq!(labs.len(), labs::LABS.len(), "{fr:#}");
    // A card's picture is its lab's first scene's; a lab that names none has none.
    let pictured = |l: &serde_json::Value| {
        labs::LABS
            .iter()
            .any(|lab| lab.info().name == l["name"] && !lab.info().scenes.is_empty())
    };
    let unpictured: Vec<&serde_json::Value> = labs
        .iter()
        .filter(|l| pictured(l) && l["picture"] != "kept")
        .collect();
    assert!(
        unpictured.is_empty(),
        "cards without their picture: {unpictured:#?}"
    );
    for l in labs.iter().filter(|l| pictured(l)) {
        let name = l["name"].as_str().unwrap();
        let file = std::fs::read_dir(cwd.join("out/launcher"))
            .unwrap()
            .flatten()
            .any(|e| {
                e.file_name()
                    .to_string_lossy()
                    .starts_with(&format!("{name}."))
            });
        assert!(file, "{name}: no picture kept under out/launcher/");
    }
    // English, the pictures kept from the first time.
    let en = open("en");
    assert_eq!(en["lang"], "en");
    let nm = launcher_card(&en, lab);
    assert_eq!(
        nm["next"][1], "Grade again: 2 files changed since the last grade.",
        "{nm:#}"
    );
    assert!(en["labs"]
        .as_array()
        .unwrap()
        .iter()
        .all(|l| !pictured(l) || l["picture"] == "kept"));
}

/// Grading from the window (`--grade` does what its key G does): the grade runs
/// in its own processes while the window stays open, and the window holds the
/// same results as `labs grade --reference` (the golden copy) for the side it
/// shows, the solution's, each image test with its pictures.
#[test]
fn the_window_grades_its_lab_in_the_background() {
    let Some(x) = Xvfb::start("the_window_grades_its_lab_in_the_background") else {
        return;
    };
    let (root, real) = workspace("desktop_window_grade");
    let lab = "normal_mapping";
    std::os::unix::fs::symlink(real.join("exercises"), root.join("exercises")).unwrap();
    let report = root.join("report.json");
    // The solution's window, graded as it opens, with `more` arguments.
    let open = |more: &[&str]| {
        let _ = std::fs::remove_file(&report);
        x.command(&root)
            .args(["run", lab, "--solution", "--grade", "--report"])
            .arg(&report)
            .args(more)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap()
    };
    let mut window = open(&[]);
    let running = wait_for_report(&report, "the grade running", &String::new, &|r, _| {
        r["app"]["grade"]["running"] == true
    });
    let done = wait_for_report(&report, "the grade's end", &String::new, &|r, _| {
        r["app"]["grade"]["last"].is_object()
    });
    assert!(window.try_wait().unwrap().is_none(), "the window closed");
    let _ = window.kill();
    let _ = window.wait();
    assert!(running["frame"].as_u64() <= done["frame"].as_u64());
    let tests = root
        .join("target/labs-cache/window-grade")
        .join(lab)
        .join("tests.json");
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&tests).unwrap()).unwrap();
    let golden: Vec<common::Row> = serde_json::from_str(
        &std::fs::read_to_string(real.join("tests/golden/reference.json")).unwrap(),
    )
    .unwrap();
    let key = |r: &common::Row| (r.0.clone(), r.1, r.2, common::masked(&r.3));
    let want: Vec<_> = golden
        .iter()
        .filter(|r| r.0.starts_with(&format!("{lab}.")))
        .map(key)
        .collect();
    let got: Vec<_> = common::rows_of_json(&results).iter().map(key).collect();
    assert_eq!(
        got, want,
        "the window's grade against labs grade's golden copy"
    );
    assert_eq!(done["app"]["grade"]["last"]["tests"], want.len());
    let tests = results["tests"].as_array().unwrap();
    let (shown, test) = tests
        .iter()
        .enumerate()
        .find(|(_, t)| t["pictures"].is_object())
        .expect("a test with pictures to show");
    // Its pictures, as if clicked (`--show-test`), under E and D: each reaches
    // the view in place of the scene, and they are not the same picture.
    let views: Vec<serde_json::Value> = ["exercise", "difference"]
        .iter()
        .map(|view| {
            let settings = root.join(format!("{view}.json"));
            std::fs::write(&settings, serde_json::json!({ "view": view }).to_string()).unwrap();
            let mut window = open(&[
                "--show-test",
                test["name"].as_str().unwrap(),
                "--resume",
                settings.to_str().unwrap(),
            ]);
            let r = wait_for_report(&report, "the test's pictures", &String::new, &|r, _| {
                r["app"]["grade"]["shown"] == shown
            });
            let _ = window.kill();
            let _ = window.wait();
            r["view_hash"].clone()
        })
        .collect();
    let scene = &running["view_hash"];
    assert!(
        views[0] != *scene && views[1] != *scene && views[0] != views[1],
        "the scene {scene}, the test's picture {} and its FLIP map {}",
        views[0],
        views[1]
    );
}
