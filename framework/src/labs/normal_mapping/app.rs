//! `labs run normal_mapping`: the lab in the comparison window. The panel picks the
//! scene and the material variant.

use super::render::{self, Material, Prepared};
use super::{NormalMapping, Tasks};
use crate::camera::OrbitCamera;
use crate::compare_view::{combo, prepare_sides, slot, Comparison};
use crate::lab::Side;
use crate::{Context, Result};
use std::path::PathBuf;

struct App<'a> {
    /// The side shown and the reference: tasks and GLSL folder.
    sides: [(&'a dyn Tasks, PathBuf); 2],
    scene: &'static str,
    material: Material,
    camera: OrbitCamera,
    light: glam::Vec3,
    prepared: [Option<Prepared>; 2],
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
    crate::compare_view::run(
        super::INFO,
        side,
        App {
            sides: lab.tasks.shown(side, super::INFO.name),
            scene: render::SCENES[0],
            material: Material::Bricks,
            camera: scene.camera,
            light: scene.light,
            prepared: [None, None],
        },
    )
}

impl Comparison for App<'_> {
    fn controls(&mut self, ui: &mut egui::Ui) -> bool {
        let scenes = render::SCENES.map(|s| (s, s));
        let scene_changed = combo(ui, "Scene", &mut self.scene, &scenes);
        if scene_changed {
            if let Some(s) = render::scene(self.scene, None) {
                self.camera = s.camera;
            }
        }
        scene_changed | combo(ui, "Material", &mut self.material, &MATERIALS)
    }

    fn prepare(&mut self, gl: &Context, _size: (u32, u32), notes: &mut Vec<String>) {
        let Some(scene) = render::scene(self.scene, Some(self.material)) else {
            return;
        };
        self.light = scene.light;
        self.prepared = prepare_sides(notes, |i| {
            let (tasks, glsl) = &self.sides[i];
            let p = Prepared::new(gl, *tasks, glsl, &scene, false)?;
            let mut said = p.notes.clone();
            said.extend(p.todos.iter().map(|t| format!("not done yet: {t}")));
            if p.fallback_vertices > 0 {
                said.push(format!(
                    "{} vertices given a fallback frame",
                    p.fallback_vertices
                ));
            }
            Ok((p, said))
        });
    }

    fn draw(&mut self, gl: &Context, side: Side, (w, h): (i32, i32), _notes: &mut Vec<String>) {
        if let Some(p) = &self.prepared[slot(side)] {
            p.draw(gl, &self.camera, self.light, w as f32 / h as f32);
        }
    }

    fn camera(&mut self) -> Option<&mut OrbitCamera> {
        Some(&mut self.camera)
    }

    fn scene(&self) -> Option<&'static str> {
        Some(self.scene)
    }

    fn select_scene(&mut self, name: &str) {
        if let (Some(s), Some(scene)) = (
            render::SCENES.iter().find(|s| **s == name),
            render::scene(name, None),
        ) {
            self.scene = s;
            self.camera = scene.camera;
        }
    }
}
