//! The launcher of `cargo run --release` with a display: a window listing the labs.

use framework::camera::OrbitCamera;
use framework::egui;
use framework::glow::{self, HasContext};
use framework::lab::Info;
use framework::window::WindowApp;
use framework::{Context, Result};

/// The launcher of `cargo run --release` with a display: one button per lab and
/// side, each opening `labs run` in its own process. `labs`: every lab of the
/// course, and whether it is implemented.
pub fn launcher(labs: Vec<(Info, bool)>) -> Result<()> {
    struct Launcher {
        labs: Vec<(Info, bool)>,
        message: String,
    }
    impl WindowApp for Launcher {
        fn title(&self) -> String {
            "Rendering labs".into()
        }
        fn panel(&mut self, ui: &mut egui::Ui, gl: &Context) {
            ui.heading("Rendering labs");
            ui.label(format!("GL: {}", gl.describe()));
            ui.separator();
            for (lab, implemented) in self.labs.clone() {
                ui.horizontal(|ui| {
                    ui.label(lab.name);
                    if implemented {
                        if ui.button("handout").clicked() {
                            let handout = framework::assets::root()
                                .join("docs/labs")
                                .join(format!("{}.md", lab.name));
                            self.message = open_file(&handout);
                        }
                        for (label, extra) in [("exercise", None), ("solution", Some("--solution"))]
                        {
                            if ui.button(label).clicked() {
                                let exe = std::env::current_exe();
                                let mut cmd = std::process::Command::new(
                                    exe.unwrap_or_else(|_| "labs".into()),
                                );
                                cmd.args(["run", lab.name]).args(extra);
                                self.message = match cmd.spawn() {
                                    Ok(_) => format!("opened {} ({label})", lab.name),
                                    Err(e) => format!("cannot start labs run: {e}"),
                                };
                            }
                        }
                    } else {
                        ui.weak("not implemented yet");
                    }
                });
                if implemented {
                    ui.weak(state(lab.name));
                }
            }
            ui.separator();
            ui.label(&self.message);
        }
        fn draw(&mut self, gl: &Context, _viewport: (i32, i32, i32, i32)) {
            // SAFETY: clearing the default framebuffer of the current context.
            unsafe {
                gl.clear_color(0.1, 0.1, 0.12, 1.0);
                gl.clear(glow::COLOR_BUFFER_BIT);
            }
        }
        fn camera(&mut self) -> Option<&mut OrbitCamera> {
            None
        }
        fn report(&mut self) -> serde_json::Value {
            let labs: Vec<_> = self
                .labs
                .iter()
                .filter(|(_, implemented)| *implemented)
                .map(|(lab, _)| serde_json::json!({ "name": lab.name, "state": state(lab.name) }))
                .collect();
            serde_json::json!({ "labs": labs })
        }
    }
    framework::window::run(Box::new(Launcher {
        labs,
        message: String::new(),
    }))
}

/// A lab's state for the launcher: the Rust tasks whose method in its
/// exercise's `lib.rs` still calls `todo!()` (of those the student writes), the GLSL tasks still
/// marked `#pragma labs_todo`, and the points of the last `labs grade` here
/// (`out/grade/results.json`, as `labs grade` writes it by default).
fn state(lab: &str) -> String {
    let root = framework::assets::root();
    let exercise = root.join("exercises").join(lab);
    let read = |p: std::path::PathBuf| std::fs::read_to_string(p).unwrap_or_default();
    let tasks: Vec<&str> = crate::find(lab)
        .map(|l| {
            l.rust_tasks()
                .iter()
                .filter(|(_, given)| !given)
                .map(|(n, _)| *n)
                .collect()
        })
        .unwrap_or_default();
    let total = tasks.len();
    let lib = read(exercise.join("src/lib.rs"));
    // A task is left while its method's body (up to the next method) calls todo!().
    let left = tasks
        .iter()
        .filter(|name| {
            lib.find(&format!("fn {name}(")).is_none_or(|at| {
                let body = &lib[at + 3..];
                let body = &body[..body.find("\n    fn ").unwrap_or(body.len())];
                body.contains("todo!(")
            })
        })
        .count();
    let glsl = std::fs::read_dir(exercise.join("shaders"))
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| read(e.path()).matches("#pragma labs_todo").count())
        .sum::<usize>();
    let mut parts = vec![];
    if total > 0 {
        parts.push(format!("Rust tasks done: {} of {total}", total - left));
    }
    if glsl > 0 {
        parts.push(format!("GLSL tasks still marked: {glsl}"));
    }
    let results: serde_json::Value = std::fs::read_to_string("out/grade/results.json")
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default();
    let prefix = format!("{lab}.");
    let (mut score, mut max) = (0.0, 0.0);
    for t in results["tests"].as_array().into_iter().flatten() {
        if t["name"].as_str().is_some_and(|n| n.starts_with(&prefix)) {
            score += t["score"].as_f64().unwrap_or(0.0);
            max += t["max_score"].as_f64().unwrap_or(0.0);
        }
    }
    parts.push(if max > 0.0 {
        format!("last grade {score} / {max} points")
    } else {
        "not graded yet (labs grade)".into()
    });
    parts.join("; ")
}

/// Opens `path` with the desktop's viewer for its type; what happened, in words.
fn open_file(path: &std::path::Path) -> String {
    let (program, first): (&str, &[&str]) = if cfg!(target_os = "macos") {
        ("open", &[])
    } else if cfg!(windows) {
        ("cmd", &["/C", "start", ""])
    } else {
        ("xdg-open", &[])
    };
    match std::process::Command::new(program)
        .args(first)
        .arg(path)
        .spawn()
    {
        Ok(_) => format!("opened {}", framework::assets::display(path)),
        Err(e) => format!(
            "cannot open {} with {program} ({e}): open it yourself",
            framework::assets::display(path)
        ),
    }
}
