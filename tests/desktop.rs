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
