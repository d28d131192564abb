//! `labs run normal_mapping`: the lab in a window. The panel picks the scene and
//! the material variant, and shows the exercise, the reference or their difference
//! (keys E, R, D); it lists the tasks not done yet.

use super::render::{self, Material, Prepared};
use super::{NormalMapping, Tasks};
use crate::camera::OrbitCamera;
use crate::compare_view::CompareView;
use crate::lab::{Lab, Side};
use crate::window::WindowApp;
use crate::{Context, Result};
use std::path::PathBuf;

struct App<'a> {
    /// The exercise's (or, with `--solution`, the solution's) side, then the reference.
    sides: [(&'a dyn Tasks, PathBuf); 2],
    scene: usize,
    material: Material,
    view: CompareView,
    camera: OrbitCamera,
    light: glam::Vec3,
    prepared: Option<(Prepared, Prepared)>,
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

pub fn run(lab: &NormalMapping, side: Side) -> Result<()> {
    let scene = render::scene(render::SCENES[0], None).expect("scene exists");
    crate::window::run(Box::new(App {
        sides: [side, Side::Solution].map(|s| (lab.0.of(s), lab.glsl(s))),
        scene: 0,
        material: Material::Bricks,
        view: CompareView::default(),
        camera: scene.camera,
        light: scene.light,
        prepared: None,
        notes: vec![],
    }))
}

impl App<'_> {
    fn prepare(&mut self, gl: &Context) {
        let Some(scene) = render::scene(render::SCENES[self.scene], Some(self.material)) else {
            return;
        };
        self.light = scene.light;
        self.notes.clear();
        let prepare =
            |(tasks, glsl): &(&dyn Tasks, PathBuf), notes: &mut Vec<String>, who: &str| {
                match Prepared::new(gl, *tasks, glsl, &scene, false) {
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
                }
            };
        let a = prepare(&self.sides[0], &mut self.notes, "exercise");
        let b = prepare(&self.sides[1], &mut self.notes, "reference");
        self.prepared = a.zip(b);
        let mut seen = std::collections::HashSet::new();
        self.notes.retain(|n| seen.insert(n.clone()));
    }
}

impl WindowApp for App<'_> {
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
        self.view.panel(ui);
        ui.label("Drag to orbit, scroll to zoom.");
        if before != (self.scene, self.material) || self.prepared.is_none() && self.notes.is_empty()
        {
            self.prepare(gl);
        }
        ui.separator();
        crate::compare_view::notes_panel(ui, &self.notes);
    }

    fn draw(&mut self, gl: &Context, (x, y, w, h): (i32, i32, i32, i32)) {
        let Some((a, b)) = &self.prepared else { return };
        let aspect = w as f32 / h as f32;
        let (camera, light) = (&self.camera, self.light);
        if let Err(e) = self.view.draw(gl, (x, y, w, h), |side| {
            [a, b][side].draw(gl, camera, light, aspect);
        }) {
            crate::compare_view::note(&mut self.notes, e);
        }
    }

    fn camera(&mut self) -> Option<&mut OrbitCamera> {
        Some(&mut self.camera)
    }
}
