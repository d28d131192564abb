//! Grading from the comparison window: `labs grade LAB` started in the
//! background as its own process (the same workers as on the command line: a
//! crash in student code cannot take the window down); then its table in the
//! panel, with the whole messages, and a test's pictures in the view (E yours,
//! R the reference, D the FLIP heat map) when the student clicks it.

use crate::compare_view::View;
use crate::core::texture::ColorSpace;
use crate::core::{Program, Texture2d};
use crate::grading::Results;
use crate::lab::Side;
use crate::text::Msg;
use crate::Context;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::Instant;

/// Set by `labs run --grade`: the window grades its lab as it opens.
static GRADE_AT_START: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Makes the next window grade its lab as soon as it opens (what its key G
/// does): for tests, and for a grade with the lab in view.
pub fn grade_at_start() {
    GRADE_AT_START.store(true, std::sync::atomic::Ordering::Relaxed);
}

/// Set by `labs run --show-test`: the test whose pictures the view shows once
/// the grade has ended, as if clicked.
static SHOW_TEST: std::sync::OnceLock<String> = std::sync::OnceLock::new();

/// Makes the next window show test `name`'s pictures once its grade has ended.
pub fn show_test(name: String) {
    let _ = SHOW_TEST.set(name);
}

/// Whether [`grade_at_start`] was asked, once.
pub fn take_grade_at_start() -> bool {
    GRADE_AT_START.swap(false, std::sync::atomic::Ordering::Relaxed)
}

pub struct GradeView {
    lab: &'static str,
    side: Side,
    running: Option<(Child, Instant)>,
    results: Option<std::result::Result<Results, String>>,
    /// The test whose pictures the view shows, and their textures (yours,
    /// the reference's, the heat map).
    shown: Option<(usize, [Option<Texture2d>; 3])>,
    image: Option<(Program, glow::VertexArray)>,
    /// Whether [`show_test`]'s test was looked for.
    asked_shown: bool,
}

impl GradeView {
    pub fn new(lab: &'static str, side: Side) -> Self {
        Self {
            lab,
            side,
            running: None,
            results: None,
            shown: None,
            image: None,
            asked_shown: false,
        }
    }

    fn out(&self) -> PathBuf {
        crate::assets::root()
            .join("target/labs-cache/window-grade")
            .join(self.lab)
    }

    /// Starts `labs grade` on this lab (the reference's grade on the solution's
    /// side), unless it is running.
    pub fn start(&mut self) {
        if self.running.is_some() {
            return;
        }
        let exe = std::env::current_exe().unwrap_or_else(|_| "labs".into());
        // Its progress and errors to a file: a pipe nobody reads while it runs
        // would fill and stop it.
        let out = self.out();
        let log = std::fs::create_dir_all(&out)
            .and_then(|_| std::fs::File::create(out.join("grade.log")));
        let log = match log {
            Ok(f) => f,
            Err(e) => {
                self.results = Some(Err(format!("{}: {e}", out.display())));
                return;
            }
        };
        let mut cmd = Command::new(exe);
        cmd.args(["grade", self.lab, "--out"])
            .arg(&out)
            .args((self.side == Side::Solution).then_some("--reference"))
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(log);
        self.shown = None;
        match cmd.spawn() {
            Ok(child) => {
                self.running = Some((child, Instant::now()));
                self.results = None;
            }
            Err(e) => self.results = Some(Err(format!("cannot start labs grade: {e}"))),
        }
    }

    pub fn running(&self) -> bool {
        self.running.is_some()
    }

    /// Whether a grade just ended (the window draws again to show it).
    pub fn poll(&mut self) -> bool {
        let Some((child, _)) = self.running.as_mut() else {
            return false;
        };
        let Ok(Some(status)) = child.try_wait() else {
            return false;
        };
        let stderr = std::fs::read_to_string(self.out().join("grade.log")).unwrap_or_default();
        self.running = None;
        let file = self.out().join("tests.json");
        let read = std::fs::read_to_string(&file)
            .map_err(|e| e.to_string())
            .and_then(|t| serde_json::from_str::<Results>(&t).map_err(|e| e.to_string()));
        self.results = Some(match read {
            // A grade that fails tests exits with an error: its results stand.
            Ok(r) => Ok(r),
            Err(e) if status.success() => Err(format!("{}: {e}", file.display())),
            Err(_) => {
                // The end of the log: its last lines say why.
                let tail: Vec<&str> = stderr.lines().rev().take(8).collect();
                let tail: Vec<&str> = tail.into_iter().rev().collect();
                Err(format!("labs grade failed:\n{}", tail.join("\n")))
            }
        });
        true
    }

    /// The button (and key G), then the running grade or the last one's table.
    pub fn panel(&mut self, ui: &mut egui::Ui, gl: &Context) {
        let key = ui.input(|i| i.key_pressed(egui::Key::G));
        if ui.button(Msg::GradeThisLab.text()).clicked() || key {
            self.start();
        }
        if let Some((_, since)) = &self.running {
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label(
                    Msg::GradeRunning {
                        lab: self.lab,
                        seconds: since.elapsed().as_secs_f64(),
                    }
                    .text(),
                );
            });
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(250));
        }
        let results = match &self.results {
            None => return,
            Some(Err(e)) => {
                ui.colored_label(egui::Color32::from_rgb(240, 90, 80), e);
                return;
            }
            Some(Ok(r)) => r,
        };
        ui.strong(
            Msg::Total {
                score: results.score,
                max: results.max_score(),
            }
            .text(),
        );
        if self.shown.is_some() && ui.button(Msg::BackToScene.text()).clicked() {
            self.shown = None;
        }
        let mut clicked = None;
        egui::ScrollArea::vertical()
            .max_height(320.0)
            .show(ui, |ui| {
                for (i, t) in results.tests.iter().enumerate() {
                    let colour = if t.passed() {
                        egui::Color32::from_rgb(110, 200, 110)
                    } else {
                        egui::Color32::from_rgb(240, 110, 100)
                    };
                    let name = format!("{} {} / {}", t.name, t.score, t.max_score);
                    if t.pictures.is_some() {
                        let selected = self.shown.as_ref().is_some_and(|(s, _)| *s == i);
                        let text =
                            egui::RichText::new(format!("{name}  {}", Msg::WithPictures.text()))
                                .color(colour);
                        if ui.selectable_label(selected, text).clicked() {
                            clicked = Some(i);
                        }
                    } else {
                        ui.colored_label(colour, name);
                    }
                    ui.add(egui::Label::new(egui::RichText::new(&t.output).weak()).wrap());
                }
            });
        if let Some(name) = SHOW_TEST.get().filter(|_| !self.asked_shown) {
            self.asked_shown = true;
            clicked = clicked.or(results.tests.iter().position(|t| t.name == *name));
        }
        if let Some(i) = clicked {
            let p = results.tests[i].pictures.clone().unwrap_or_default();
            let load = |path: &Option<PathBuf>| {
                path.as_ref()
                    .and_then(|p| Texture2d::load(gl, p, ColorSpace::Srgb).ok())
            };
            self.shown = Some((i, [load(&p.student), load(&p.reference), load(&p.heat_map)]));
        }
    }

    /// Draws the shown test's picture for `view` into the viewport of the
    /// default framebuffer; false when no test is shown (the scene is drawn).
    pub fn draw(
        &mut self,
        gl: &Context,
        view: View,
        viewport: (i32, i32, i32, i32),
        notes: &mut Vec<String>,
    ) -> bool {
        let Some((_, textures)) = &self.shown else {
            return false;
        };
        let k = match view {
            View::Exercise => 0,
            View::Reference => 1,
            View::Difference => 2,
        };
        crate::compare_view::draw_flat_at(
            gl,
            &mut self.image,
            notes,
            textures[k].as_ref(),
            viewport,
        );
        true
    }

    /// For `labs run --report`: whether a grade runs, and the last one's points.
    pub fn report(&self) -> serde_json::Value {
        let last = match &self.results {
            Some(Ok(r)) => serde_json::json!({
                "score": r.score,
                "max_score": r.max_score(),
                "tests": r.tests.len(),
            }),
            Some(Err(e)) => serde_json::json!({ "error": e }),
            None => serde_json::Value::Null,
        };
        serde_json::json!({
            "running": self.running.is_some(),
            "last": last,
            "shown": self.shown.as_ref().map(|(i, _)| *i),
        })
    }
}

impl Drop for GradeView {
    /// A grade still running when the window closes is stopped with it.
    fn drop(&mut self) {
        if let Some((child, _)) = self.running.as_mut() {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}
