//! The desktop paths, on Linux under Xvfb: each lab's window through GLX (the
//! platform API glutin prefers there), and grading on a hidden window's
//! context, the path of a machine without an EGL device (macOS, Windows).

mod common;

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};

/// An X server of its own, on the display number it picked.
struct Xvfb {
    child: Child,
    display: String,
}

impl Xvfb {
    fn start() -> Self {
        let mut child = Command::new("Xvfb")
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
        Self {
            child,
            display: format!(":{}", line.trim()),
        }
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
    let x = Xvfb::start();
    let dir = common::scratch("desktop_windows");
    for lab in labs::LABS {
        let name = lab.info().name;
        // The solution, and the skeleton: with no task done, a lab's window
        // still shows its scene (what the scaffold can draw without them).
        for (side, flag) in [("solution", Some("--solution")), ("exercise", None)] {
            let shot = dir.join(format!("{name}.{side}.png"));
            let mut args = vec!["run", name, "--screenshot", shot.to_str().unwrap()];
            args.extend(flag);
            let (ok, text) = x.labs(&args, &[]);
            assert!(ok, "labs run {name} ({side}) under Xvfb:\n{text}");
            assert!(
                text.contains("GLX"),
                "{name}: the window's context is not GLX's:\n{text}"
            );
            let img = image::open(&shot).expect("the screenshot").to_rgb8();
            // The view, right of the panel: a shaded scene has hundreds of
            // colours, a black view one (the panel's text has many: left out).
            let (w, h) = img.dimensions();
            let view = image::imageops::crop_imm(&img, w / 2, 0, w / 2, h).to_image();
            let colours: std::collections::HashSet<_> = view.pixels().map(|p| p.0).collect();
            assert!(
                colours.len() > 100,
                "{name} ({side}): the view shows {} colours only",
                colours.len()
            );
        }
    }
}

#[test]
fn grading_on_a_hidden_window_scores_the_solutions_in_full() {
    let x = Xvfb::start();
    let out = common::scratch("desktop_hidden_grade");
    let (ok, text) = x.labs(
        &["grade", "--reference", "--out", out.to_str().unwrap()],
        &[("LABS_CONTEXT", "window")],
    );
    assert!(ok, "grade --reference on a hidden window:\n{text}");
    assert!(
        text.contains("GLX 1.4, window"),
        "the grade does not name the hidden window's GLX context:\n{text}"
    );
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    common::assert_golden("reference", &common::rows_of_json(&r));
}

/// A window's live reload, driven as a student would: the exercise's
/// `tasks.glsl` (a copy, in a workspace of its own) saved under a running
/// window changes the view; a save that does not compile shows the error with
/// the student's file and line and keeps the last picture that compiled; the
/// fix clears it.
#[test]
fn a_saved_shader_reloads_under_a_running_window() {
    let x = Xvfb::start();
    let root = common::scratch("desktop_reload");
    let real = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let lab = "environment_mapping";
    for shared in ["shaders", "assets", "solutions"] {
        std::os::unix::fs::symlink(real.join(shared), root.join(shared)).unwrap();
    }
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
    let child = Command::new(env!("CARGO_BIN_EXE_labs"))
        .args(["run", lab, "--report", report.to_str().unwrap()])
        .env("DISPLAY", &x.display)
        .env("LABS_ROOT", &root)
        .env_remove("WAYLAND_DISPLAY")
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
    // The report once `done` holds (or the window's last, in the failure).
    let wait_for = |what: &str, done: &dyn Fn(&serde_json::Value) -> bool| -> serde_json::Value {
        let start = std::time::Instant::now();
        let mut last = serde_json::Value::Null;
        while start.elapsed() < std::time::Duration::from_secs(60) {
            if let Ok(text) = std::fs::read_to_string(&report) {
                last = serde_json::from_str(&text).expect("the report is JSON");
                if done(&last) {
                    return last;
                }
            }
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        panic!("{what}: not seen within 60 s; the window's last report: {last:#}");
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
