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
    }
    framework::window::run(Box::new(Launcher {
        labs,
        message: String::new(),
    }))
}
