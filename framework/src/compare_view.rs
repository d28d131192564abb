//! The comparison window every lab opens in: the exercise / reference /
//! difference views (keys E, R, D, as Stanford CS248's viewers have them), each
//! side drawn into its own framebuffer, then composited into the window's
//! viewport. A lab gives its [`Comparison`]: controls, what to prepare when they
//! change, what to draw for a side.

use crate::camera::OrbitCamera;
use crate::core::shader::ShaderSpec;
use crate::core::{Framebuffer, Program, Texture2d};
use crate::lab::Side;
use crate::window::WindowApp;
use crate::Context;
use glam::Vec2;
use glow::HasContext;

#[derive(Clone, Copy, PartialEq, Eq, Debug, Default)]
pub enum View {
    #[default]
    Exercise,
    Reference,
    Difference,
}

#[derive(Default)]
pub struct CompareView {
    pub view: View,
    targets: Option<(Framebuffer, Framebuffer)>,
    composite: Option<Program>,
    vao: Option<glow::VertexArray>,
}

impl CompareView {
    /// The three views as buttons, and their keys.
    pub fn panel(&mut self, ui: &mut egui::Ui) {
        let v = &mut self.view;
        ui.label("View");
        ui.selectable_value(v, View::Exercise, "your exercise (E)");
        ui.selectable_value(v, View::Reference, "the reference (R)");
        ui.selectable_value(v, View::Difference, "their difference ×8 (D)");
        ui.input(|i| {
            for (key, view) in [
                (egui::Key::E, View::Exercise),
                (egui::Key::R, View::Reference),
                (egui::Key::D, View::Difference),
            ] {
                if i.key_pressed(key) {
                    *v = view;
                }
            }
        });
    }

    /// Draws side 0 (the exercise) and side 1 (the reference) with `draw_side`
    /// into framebuffers of the viewport's size (bound, viewport set, cleared to
    /// black), then the
    /// chosen view into the viewport `(x, y, w, h)` of the default framebuffer.
    pub fn draw(
        &mut self,
        gl: &Context,
        (x, y, w, h): (i32, i32, i32, i32),
        mut draw_side: impl FnMut(usize),
    ) -> Result<(), String> {
        // SAFETY: plain GL calls on the current context: the whole window cleared.
        unsafe {
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            gl.viewport(0, 0, x + w, y + h);
            gl.clear_color(0.1, 0.1, 0.12, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
        let stale = self
            .targets
            .as_ref()
            .is_none_or(|(t, _)| (t.width, t.height) != (w as u32, h as u32));
        if stale {
            let make = || Framebuffer::new(gl, w as u32, h as u32, false).map_err(|e| e.0);
            self.targets = Some((make()?, make()?));
        }
        if self.composite.is_none() {
            let dir = crate::assets::shader_dir();
            let spec = ShaderSpec {
                stages: &[
                    (glow::VERTEX_SHADER, dir.join("common/fullscreen.vert")),
                    (glow::FRAGMENT_SHADER, dir.join("common/composite.frag")),
                ],
                defines: &[],
                search: std::slice::from_ref(&dir),
            };
            self.composite = Some(Program::new(gl, &spec).map_err(|e| e.0)?);
            // SAFETY: a VAO for the attribute-less fullscreen triangle.
            self.vao = unsafe { gl.create_vertex_array().ok() };
        }
        let (Some((ta, tb)), Some(prog)) = (&self.targets, &self.composite) else {
            return Ok(());
        };
        for (i, target) in [ta, tb].into_iter().enumerate() {
            target.bind();
            // SAFETY: clearing the framebuffer just bound.
            unsafe {
                gl.clear_color(0.0, 0.0, 0.0, 1.0);
                gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
            }
            draw_side(i);
        }
        // SAFETY: plain GL calls; the textures belong to the framebuffers just drawn.
        unsafe {
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            gl.viewport(x, y, w, h);
            gl.disable(glow::DEPTH_TEST);
            gl.disable(glow::CULL_FACE);
            prog.bind();
            gl.active_texture(glow::TEXTURE0);
            gl.bind_texture(glow::TEXTURE_2D, Some(ta.color));
            gl.active_texture(glow::TEXTURE1);
            gl.bind_texture(glow::TEXTURE_2D, Some(tb.color));
            prog.set_i32("u_a", 0);
            prog.set_i32("u_b", 1);
            prog.set_i32("u_mode", self.view as i32);
            gl.uniform_2_i32(gl.get_uniform_location(prog.raw, "u_origin").as_ref(), x, y);
            gl.bind_vertex_array(self.vao);
            gl.draw_arrays(glow::TRIANGLES, 0, 3);
            gl.bind_vertex_array(None);
            gl.active_texture(glow::TEXTURE0);
        }
        Ok(())
    }
}

/// A picture (a map, a stencil buffer) drawn flat, fitted into the bound
/// framebuffer of size `(w, h)`; `image` holds its program, compiled on first use.
pub fn draw_flat(
    gl: &Context,
    image: &mut Option<(Program, glow::VertexArray)>,
    notes: &mut Vec<String>,
    tex: Option<&Texture2d>,
    (w, h): (i32, i32),
) {
    draw_flat_at(gl, image, notes, tex, (0, 0, w, h));
}

/// [`draw_flat`] into the viewport `(x, y, w, h)` of the bound framebuffer.
pub fn draw_flat_at(
    gl: &Context,
    image: &mut Option<(Program, glow::VertexArray)>,
    notes: &mut Vec<String>,
    tex: Option<&Texture2d>,
    (x, y, w, h): (i32, i32, i32, i32),
) {
    if image.is_none() {
        let dir = crate::assets::shader_dir();
        let spec = ShaderSpec {
            stages: &[
                (glow::VERTEX_SHADER, dir.join("common/fullscreen.vert")),
                (glow::FRAGMENT_SHADER, dir.join("common/image.frag")),
            ],
            defines: &[],
            search: std::slice::from_ref(&dir),
        };
        // SAFETY: a VAO for the attribute-less fullscreen triangle.
        let vao = unsafe { gl.create_vertex_array() };
        match (Program::new(gl, &spec), vao) {
            (Ok(p), Ok(v)) => *image = Some((p, v)),
            (Err(e), _) => notes.push(e.0),
            (_, Err(e)) => notes.push(e),
        }
    }
    // SAFETY: plain GL calls on the current context.
    unsafe {
        gl.viewport(x, y, w, h);
        gl.clear_color(0.1, 0.1, 0.12, 1.0);
        gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
    }
    let (Some((prog, vao)), Some(tex)) = (&*image, tex) else {
        return;
    };
    prog.bind();
    tex.bind(0);
    prog.set_i32("u_image", 0);
    prog.set_vec2("u_viewport", Vec2::new(w as f32, h as f32));
    prog.set_vec2(
        "u_image_size",
        Vec2::new(tex.width as f32, tex.height as f32),
    );
    // SAFETY: as above.
    unsafe {
        gl.disable(glow::DEPTH_TEST);
        gl.bind_vertex_array(Some(*vao));
        gl.draw_arrays(glow::TRIANGLES, 0, 3);
        gl.bind_vertex_array(None);
    }
}

/// A window's notes, or that every task is done when there are none.
pub fn notes_panel(ui: &mut egui::Ui, notes: &[String]) {
    if notes.is_empty() {
        ui.label("Every task is done.");
    }
    for n in notes {
        ui.colored_label(egui::Color32::from_rgb(230, 160, 60), n);
    }
}

/// Shader errors, red, in a monospace font (paths and lines, as a compiler's).
fn errors_panel(ui: &mut egui::Ui, errors: &[String]) {
    if errors.is_empty() {
        return;
    }
    ui.colored_label(
        egui::Color32::from_rgb(240, 90, 80),
        "Shader error: the view keeps the last version that compiled, if one did.",
    );
    for e in errors {
        ui.add(
            egui::Label::new(
                egui::RichText::new(e)
                    .monospace()
                    .color(egui::Color32::from_rgb(240, 120, 110)),
            )
            .wrap(),
        );
    }
}

/// Adds `message` to a window's notes unless it is there already (a failing draw
/// reports once, not once a frame).
pub fn note(notes: &mut Vec<String>, message: String) {
    if !notes.contains(&message) {
        notes.push(message);
    }
}

/// What a lab puts in the comparison window: its controls, what to prepare when
/// they change, and what to draw for a side. The window owns the rest: the
/// heading and the renderer's name, the exercise / reference / difference views,
/// the orbit camera's mouse, the notes (tasks not done yet, errors), and when to
/// prepare again.
pub trait Comparison {
    /// The lab's controls (scene, variant, parameters); returns whether a setting
    /// changed that needs [`Comparison::prepare`].
    fn controls(&mut self, ui: &mut egui::Ui) -> bool;
    /// Rebuilds both sides' state for the current settings and a view of `size`,
    /// noting what is not done yet or failed (the window shows the notes).
    fn prepare(&mut self, gl: &Context, size: (u32, u32), notes: &mut Vec<String>);
    /// Called every frame before the sides are drawn, for what follows the camera
    /// (the window's own framebuffer is bound; a lab may render off screen here).
    fn update(&mut self, _gl: &Context, _size: (u32, u32), _notes: &mut Vec<String>) {}
    /// Draws `side` into the bound target of `size` (its viewport set, its
    /// colour cleared to black and its depth to 1):
    /// [`Side::Exercise`] is the side the window was opened on (the exercise, or
    /// the solution with `--solution`), [`Side::Solution`] the reference.
    fn draw(&mut self, gl: &Context, side: Side, size: (i32, i32), notes: &mut Vec<String>);
    /// The camera the mouse moves, if the view has one.
    fn camera(&mut self) -> Option<&mut OrbitCamera> {
        None
    }
    /// The scene's name, for a window reopened where it was (`labs watch`);
    /// `None` where the lab's scenes have no names.
    fn scene(&self) -> Option<&'static str> {
        None
    }
    /// Picks the scene named `name` (one [`Comparison::scene`] gave), as the
    /// panel's combo box would.
    fn select_scene(&mut self, _name: &str) {}
    /// A measurement the panel shows, made by the last draw (shown one frame later).
    fn measured(&mut self) -> Option<String> {
        None
    }
}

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
}

impl<C: Comparison> WindowApp for Window<C> {
    fn title(&self) -> String {
        self.info.name.into()
    }

    fn panel(&mut self, ui: &mut egui::Ui, gl: &Context) {
        ui.heading(self.info.title);
        ui.weak(format!("GL: {}", gl.describe()));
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
            ui.label("Drag to orbit, scroll to zoom.");
        }
        ui.separator();
        if let Some(t) = self.reload.seconds {
            ui.weak(format!(
                "shaders reloaded {} times, the last {:.2} s after the save",
                self.reload.count, t
            ));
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
        let lab = &mut self.lab;
        let result = self.view.draw(gl, (x, y, w, h), |i| {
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

/// A combo box of `options` labelled `label`; returns whether the choice changed.
pub fn combo<T: PartialEq + Copy>(
    ui: &mut egui::Ui,
    label: &str,
    value: &mut T,
    options: &[(T, impl AsRef<str>)],
) -> bool {
    let before = *value;
    let shown = options
        .iter()
        .find(|o| o.0 == *value)
        .map_or("", |o| o.1.as_ref());
    ui.label(label);
    egui::ComboBox::from_id_salt(label)
        .width(240.0)
        .selected_text(shown)
        .show_ui(ui, |ui| {
            for (v, name) in options {
                ui.selectable_value(value, *v, name.as_ref());
            }
        });
    before != *value
}

/// A combo box of numbers, each shown as itself.
pub fn number_combo(ui: &mut egui::Ui, label: &str, value: &mut u32, options: &[u32]) -> bool {
    let named: Vec<(u32, String)> = options.iter().map(|&n| (n, n.to_string())).collect();
    combo(ui, label, value, &named)
}

/// The exposure's slider, logarithmic from `min` to 4; returns whether it moved.
pub fn exposure(ui: &mut egui::Ui, value: &mut f32, min: f32) -> bool {
    let slider = egui::Slider::new(value, min..=4.0).logarithmic(true);
    ui.add(slider.text("exposure")).changed()
}

/// For [`Comparison::scene`] where a window's settings are a scene struct:
/// the name among `names` whose scene (`make(name)`) is `current`, its camera
/// aside (the window keeps the camera apart).
pub fn named_scene<S: PartialEq + Clone>(
    current: &S,
    names: &[&'static str],
    make: impl Fn(&str) -> Option<S>,
    camera: impl Fn(&mut S) -> &mut OrbitCamera,
) -> Option<&'static str> {
    names.iter().copied().find(|n| {
        make(n).is_some_and(|mut s| {
            *camera(&mut s) = *camera(&mut current.clone());
            s == *current
        })
    })
}

/// [`Comparison::scene`] and [`Comparison::select_scene`] for a window whose
/// settings are `self.scene`, a struct that `$module::scene(name)` makes for
/// each of `$module::SCENES`.
#[macro_export]
macro_rules! scene_struct_hooks {
    ($module:ident) => {
        fn scene(&self) -> Option<&'static str> {
            $crate::compare_view::named_scene(&self.scene, &$module::SCENES, $module::scene, |s| {
                &mut s.camera
            })
        }

        fn select_scene(&mut self, name: &str) {
            if let Some(s) = $module::scene(name) {
                self.scene = s;
            }
        }
    };
}

/// The index of `side` in a lab's `[shown, reference]` pair.
pub fn slot(side: Side) -> usize {
    match side {
        Side::Exercise => 0,
        Side::Solution => 1,
    }
}

/// Both sides' scenes for a window's `prepare`: `make(slot)` prepares one side
/// (slot 0 the side shown, 1 the reference) and says what the panel should note
/// of it; its notes, or its failure, go to `notes` under the side's name.
pub fn prepare_sides<P>(
    notes: &mut Vec<String>,
    mut make: impl FnMut(usize) -> Result<(P, Vec<String>), crate::grading::Failure>,
) -> [Option<P>; 2] {
    let mut each = |i: usize, who: &str| match make(i) {
        Ok((p, said)) => {
            notes.extend(said.into_iter().map(|n| format!("{who}: {n}")));
            Some(p)
        }
        Err(f) => {
            notes.push(format!("{who}: {}", f.message()));
            None
        }
    };
    let shown = each(0, "exercise");
    [shown, each(1, "reference")]
}
