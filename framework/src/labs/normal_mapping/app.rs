//! `labs run normal_mapping`: the lab in a window. The panel picks the scene and
//! the material variant, and shows the exercise, the reference or their difference
//! (keys E, R, D); it lists the tasks not done yet.

use super::render::{self, Material, Prepared};
use super::Tasks;
use crate::camera::OrbitCamera;
use crate::core::shader::ShaderSpec;
use crate::core::{Framebuffer, Program};
use crate::window::WindowApp;
use crate::{Context, Result};
use glow::HasContext;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum View {
    Exercise,
    Reference,
    Difference,
}

struct App {
    side: &'static dyn Tasks,
    solution: &'static dyn Tasks,
    scene: usize,
    material: Material,
    view: View,
    camera: OrbitCamera,
    light: glam::Vec3,
    prepared: Option<(Prepared, Prepared)>,
    targets: Option<(Framebuffer, Framebuffer)>,
    composite: Option<Program>,
    vao: Option<glow::VertexArray>,
    notes: Vec<String>,
}

const MATERIALS: [(Material, &str); 4] = [
    (Material::Bricks, "brick normal map (tangent space)"),
    (Material::Plain, "no normal map (vertex normals)"),
    (Material::FlatFloat, "flat normal map"),
    (
        Material::SphereObjectSpace,
        "object-space map of the sphere",
    ),
];

pub fn run(side: &'static dyn Tasks, solution: &'static dyn Tasks) -> Result<()> {
    let scene = render::scene(render::SCENES[0], None).expect("scene exists");
    crate::window::run(Box::new(App {
        side,
        solution,
        scene: 0,
        material: Material::Bricks,
        view: View::Exercise,
        camera: scene.camera,
        light: scene.light,
        prepared: None,
        targets: None,
        composite: None,
        vao: None,
        notes: vec![],
    }))
}

impl App {
    fn prepare(&mut self, gl: &Context) {
        let Some(scene) = render::scene(render::SCENES[self.scene], Some(self.material)) else {
            return;
        };
        self.light = scene.light;
        self.notes.clear();
        let prepare = |tasks: &dyn Tasks, notes: &mut Vec<String>, who: &str| match Prepared::new(
            gl, tasks, &scene, false,
        ) {
            Ok(p) => {
                notes.extend(p.notes.iter().map(|n| format!("{who}: {n}")));
                notes.extend(p.todos.iter().map(|t| format!("{who}: not done yet: {t}")));
                if p.fallback_vertices > 0 {
                    notes.push(format!(
                        "{who}: {} vertices given a fallback frame",
                        p.fallback_vertices
                    ));
                }
                Some(p)
            }
            Err(f) => {
                notes.push(format!("{who}: {}", f.message()));
                None
            }
        };
        let a = prepare(self.side, &mut self.notes, "exercise");
        let b = prepare(self.solution, &mut self.notes, "reference");
        self.prepared = a.zip(b);
        let mut seen = std::collections::HashSet::new();
        self.notes.retain(|n| seen.insert(n.clone()));
    }
}

impl WindowApp for App {
    fn title(&self) -> String {
        "normal_mapping".into()
    }

    fn panel(&mut self, ui: &mut egui::Ui, gl: &Context) {
        ui.heading("Normal mapping");
        ui.weak(format!("GL: {}", gl.renderer));
        ui.separator();
        let before = (self.scene, self.material);
        ui.label("Scene");
        egui::ComboBox::from_id_salt("scene")
            .selected_text(render::SCENES[self.scene])
            .show_ui(ui, |ui| {
                for (i, s) in render::SCENES.iter().enumerate() {
                    if ui.selectable_value(&mut self.scene, i, *s).clicked() {
                        if let Some(sc) = render::scene(s, None) {
                            self.camera = sc.camera;
                        }
                    }
                }
            });
        let label = MATERIALS
            .iter()
            .find(|m| m.0 == self.material)
            .map_or("", |m| m.1);
        ui.label("Material");
        egui::ComboBox::from_id_salt("material")
            .width(240.0)
            .selected_text(label)
            .show_ui(ui, |ui| {
                for (m, name) in MATERIALS {
                    ui.selectable_value(&mut self.material, m, name);
                }
            });
        ui.label("View");
        ui.selectable_value(&mut self.view, View::Exercise, "your exercise (E)");
        ui.selectable_value(&mut self.view, View::Reference, "the reference (R)");
        ui.selectable_value(&mut self.view, View::Difference, "their difference ×8 (D)");
        ui.input(|i| {
            for (key, view) in [
                (egui::Key::E, View::Exercise),
                (egui::Key::R, View::Reference),
                (egui::Key::D, View::Difference),
            ] {
                if i.key_pressed(key) {
                    self.view = view;
                }
            }
        });
        ui.label("Drag to orbit, scroll to zoom.");
        if before != (self.scene, self.material) || self.prepared.is_none() && self.notes.is_empty()
        {
            self.prepare(gl);
        }
        ui.separator();
        if self.notes.is_empty() {
            ui.label("Every task is done.");
        }
        for n in &self.notes {
            ui.colored_label(egui::Color32::from_rgb(230, 160, 60), n);
        }
    }

    fn draw(&mut self, gl: &Context, (x, y, w, h): (i32, i32, i32, i32)) {
        // SAFETY: plain GL state calls on the current context.
        unsafe {
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            gl.viewport(0, 0, x + w, y + h);
            gl.clear_color(0.1, 0.1, 0.12, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
        let Some((a, b)) = &self.prepared else { return };
        let stale = self
            .targets
            .as_ref()
            .is_none_or(|(t, _)| (t.width, t.height) != (w as u32, h as u32));
        if stale {
            self.targets = Framebuffer::new(gl, w as u32, h as u32, false)
                .ok()
                .zip(Framebuffer::new(gl, w as u32, h as u32, false).ok());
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
            self.composite = Program::new(gl, &spec)
                .map_err(|e| self.notes.push(e.0))
                .ok();
            // SAFETY: a VAO for the attribute-less fullscreen triangle.
            self.vao = unsafe { gl.create_vertex_array().ok() };
        }
        let (Some((ta, tb)), Some(prog)) = (&self.targets, &self.composite) else {
            return;
        };
        let aspect = w as f32 / h as f32;
        for (target, prepared) in [(ta, a), (tb, b)] {
            target.bind();
            prepared.draw(gl, &self.camera, self.light, aspect);
        }
        // SAFETY: as above; the textures belong to the framebuffers just drawn.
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
    }

    fn camera(&mut self) -> Option<&mut OrbitCamera> {
        Some(&mut self.camera)
    }
}
