//! The comparison window's runner: the panel, the live reload, the grade view,
//! `labs run --resume`'s settings, and when a lab's [`Comparison`] prepares and draws.

use super::compositor::{CompareView, View};
use super::widgets::{errors_panel, note, notes_panel};
use super::Comparison;
use crate::camera::OrbitCamera;
use crate::lab::Side;
use crate::text::Msg;
use crate::window::WindowApp;
use crate::Context;

/// Opens `comparison` of lab `info` in a window (titled by the lab's name, the
/// panel headed by its title), shown on `side`; returns when it is closed.
pub fn run(info: crate::lab::Info, side: Side, comparison: impl Comparison) -> crate::Result<()> {
    crate::core::shader::live::start();
    crate::window::run(Box::new(Window {
        info,
        lab: comparison,
        view: CompareView::default(),
        notes: vec![],
        measured: None,
        stale: true,
        again: false,
        watch: crate::watch::Watch::shaders(&crate::assets::root()),
        reload: Reload::default(),
        resumed: None,
        grade: crate::grade_view::GradeView::new(info.name, side),
        recorded: super::recorded::Recorded::default(),
        own_eye: None,
    }))
}

impl<C: Comparison> Window<C> {
    /// The settings `labs run --resume` keeps: the scene, the camera, the view.
    fn settings(&mut self) -> serde_json::Value {
        let view = match self.view.view {
            View::Exercise => "exercise",
            View::Reference => "reference",
            View::Difference => "difference",
        };
        let camera = self.lab.camera().map(|c| {
            serde_json::json!({
                "target": c.target.to_array(),
                "distance": c.distance,
                "yaw": c.yaw,
                "pitch": c.pitch,
                "fov_y": c.fov_y,
            })
        });
        serde_json::json!({ "scene": self.lab.scene(), "camera": camera, "view": view })
    }

    /// The named scene and the camera's eye now.
    fn scene_eye(&mut self) -> Option<(&'static str, glam::Vec3)> {
        let scene = self.lab.scene()?;
        Some((scene, self.lab.camera()?.eye()))
    }

    /// At the first frame, the settings saved in `file`, if any; then, each
    /// frame they changed, saved there (a lost or unreadable file starts afresh).
    fn resume(&mut self, file: &std::path::Path) {
        if self.resumed.is_none() {
            let saved: serde_json::Value = std::fs::read_to_string(file)
                .ok()
                .and_then(|t| serde_json::from_str(&t).ok())
                .unwrap_or_default();
            if let Some(name) = saved["scene"].as_str() {
                self.lab.select_scene(name);
                self.stale = true;
                self.own_eye = self.scene_eye();
            }
            let f = |v: &serde_json::Value| v.as_f64().map(|x| x as f32);
            let c = &saved["camera"];
            if let (Some(cam), Some(distance), Some(yaw), Some(pitch), Some(fov_y)) = (
                self.lab.camera(),
                f(&c["distance"]),
                f(&c["yaw"]),
                f(&c["pitch"]),
                f(&c["fov_y"]),
            ) {
                let t = |i: usize| f(&c["target"][i]).unwrap_or(0.0);
                *cam = OrbitCamera {
                    target: glam::Vec3::new(t(0), t(1), t(2)),
                    distance,
                    yaw,
                    pitch,
                    fov_y,
                };
            }
            self.view.view = match saved["view"].as_str() {
                Some("reference") => View::Reference,
                Some("difference") => View::Difference,
                _ => View::Exercise,
            };
        }
        let now = self.settings().to_string();
        if self.resumed.as_ref() != Some(&now) {
            let _ = crate::assets::write_whole(file, &now);
            self.resumed = Some(now);
        }
    }
}

/// The live reload's state: shader files saved, programs remade.
#[derive(Default)]
struct Reload {
    /// The last save's time, until the frame that shows it is drawn.
    saved: Option<std::time::SystemTime>,
    /// Saves shown so far.
    count: u32,
    /// From the last save to the end of the frame that shows it, seconds.
    seconds: Option<f64>,
    /// Shader errors since the last prepare: the view shows the last programs
    /// that compiled meanwhile (or none, if they never did).
    errors: Vec<String>,
}

struct Window<C> {
    info: crate::lab::Info,
    lab: C,
    view: CompareView,
    notes: Vec<String>,
    measured: Option<String>,
    /// The settings changed since the last prepare.
    stale: bool,
    /// The panel has something new to show: one more frame.
    again: bool,
    watch: crate::watch::Watch,
    reload: Reload,
    /// The settings last saved for `labs run --resume` (read from the file at
    /// the first frame).
    resumed: Option<String>,
    grade: crate::grade_view::GradeView,
    /// The students' edition's reference (it runs none).
    recorded: super::recorded::Recorded,
    /// The named scene shown and its own camera's eye, taken when the scene
    /// was chosen (by the panel, or by `--resume` before it moves the camera):
    /// where the edition's reference was recorded.
    own_eye: Option<(&'static str, glam::Vec3)>,
}

impl<C: Comparison> WindowApp for Window<C> {
    fn title(&self) -> String {
        self.info.name.into()
    }

    fn panel(&mut self, ui: &mut egui::Ui, gl: &Context) {
        match crate::text::Lang::ui() {
            crate::text::Lang::Fr => {
                ui.heading(self.info.name);
                ui.label(Msg::Slides(self.info.slides).text());
            }
            crate::text::Lang::En => {
                ui.heading(self.info.title);
            }
        }
        ui.weak(Msg::Gl(&gl.describe()).text());
        ui.separator();
        self.stale |= self.lab.controls(ui);
        if let Some(m) = &self.measured {
            ui.label(m);
        }
        self.view.panel(ui);
        ui.separator();
        self.grade.panel(ui, gl);
        ui.separator();
        if self.lab.camera().is_some() {
            ui.label(Msg::DragHint.text());
        }
        ui.separator();
        if let Some(t) = self.reload.seconds {
            ui.weak(
                Msg::Reloaded {
                    count: self.reload.count,
                    seconds: t,
                }
                .text(),
            );
        }
        errors_panel(ui, &self.reload.errors);
        // Nothing noted but an error is no task done.
        if self.reload.errors.is_empty() || !self.notes.is_empty() {
            notes_panel(ui, &self.notes);
        }
    }

    fn poll(&mut self) -> bool {
        if crate::grade_view::take_grade_at_start() {
            self.grade.start();
        }
        if self.grade.poll() {
            return true;
        }
        let Some(saved) = self.watch.changed() else {
            return false;
        };
        self.reload.saved = Some(saved);
        self.stale = true;
        true
    }

    fn overlay(&mut self, ctx: &egui::Context, view: egui::Rect) {
        if self.reload.errors.is_empty() {
            return;
        }
        egui::Area::new(egui::Id::unique("shader_errors"))
            .fixed_pos(view.min + egui::vec2(8.0, 8.0))
            .interactable(false)
            .show(ctx, |ui| {
                egui::Frame::popup(ui.style()).show(ui, |ui| {
                    ui.set_max_width(view.width() - 32.0);
                    errors_panel(ui, &self.reload.errors);
                });
            });
    }

    fn busy(&self) -> bool {
        self.grade.running()
    }

    fn report(&mut self) -> serde_json::Value {
        serde_json::json!({
            "settings": self.settings(),
            "grade": self.grade.report(),
            "reloads": self.reload.count,
            "reload_seconds": self.reload.seconds,
            "shader_errors": self.reload.errors,
            "notes": self.notes,
        })
    }

    fn draw(&mut self, gl: &Context, (x, y, w, h): (i32, i32, i32, i32)) {
        if let Some(file) = crate::window::resume_file() {
            self.resume(file);
        }
        if std::mem::take(&mut self.stale) {
            self.notes.clear();
            crate::core::shader::live::take_errors();
            self.lab.prepare(gl, (w as u32, h as u32), &mut self.notes);
            self.reload.errors = crate::core::shader::live::take_errors();
            let mut seen = std::collections::HashSet::new();
            self.notes.retain(|n| seen.insert(n.clone()));
            self.again = true;
        }
        let mut notes = vec![];
        if self
            .grade
            .draw(gl, self.view.view, (x, y, w, h), &mut notes)
        {
            for n in notes {
                note(&mut self.notes, n);
            }
            return;
        }
        self.lab.update(gl, (w as u32, h as u32), &mut notes);
        if self.lab.scene() != self.own_eye.map(|o| o.0) {
            self.own_eye = self.scene_eye();
        }
        let own = self.own_eye.map(|o| o.1);
        let (lab, recorded, name) = (&mut self.lab, &mut self.recorded, self.info.name);
        let result = self.view.draw(gl, (x, y, w, h), |i| {
            if i == 1 && crate::lab::edition() {
                let (scene, eye) = (lab.scene(), lab.camera().map(|c| c.eye()));
                return recorded.draw(gl, (name, scene), (own, eye), (w, h), &mut notes);
            }
            let side = [Side::Exercise, Side::Solution][i];
            lab.draw(gl, side, (w, h), &mut notes)
        });
        for n in notes.into_iter().chain(result.err()) {
            note(&mut self.notes, n);
        }
        for e in crate::core::shader::live::take_errors() {
            note(&mut self.reload.errors, e);
        }
        // An error is shown once, in red, not again among the notes.
        let errors = &self.reload.errors;
        self.notes
            .retain(|n| !errors.iter().any(|e| n.contains(e.as_str())));
        if let Some(saved) = self.reload.saved.take() {
            self.reload.count += 1;
            self.reload.seconds = saved.elapsed().ok().map(|d| d.as_secs_f64());
            self.again = true;
        }
        if let Some(m) = self.lab.measured() {
            self.again |= self.measured.as_ref() != Some(&m);
            self.measured = Some(m);
        }
    }

    fn camera(&mut self) -> Option<&mut OrbitCamera> {
        self.lab.camera()
    }

    fn redraw_again(&mut self) -> bool {
        std::mem::take(&mut self.again)
    }
}
