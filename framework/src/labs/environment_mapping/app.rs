//! `labs run environment_mapping`: the lab in the comparison window. The panel
//! picks the object, the environment, how it is stored, at which size, and
//! whether the reflected vector is found per vertex or per fragment.

use super::render::{self, Mapping, Prepared, Scene, Shape};
use super::{EnvironmentMapping, Tasks};
use crate::camera::OrbitCamera;
use crate::compare_view::{combo, exposure, number_combo, prepare_sides, slot, Comparison};
use crate::envmap::Mode;
use crate::lab::Side;
use crate::{Context, Result};
use std::path::PathBuf;

struct App<'a> {
    /// The side shown and the reference: tasks and GLSL folder.
    sides: [(&'a dyn Tasks, PathBuf); 2],
    scene: Scene,
    prepared: [Option<Prepared>; 2],
}

const MAPPINGS: [(Mapping, &str); 4] = [
    (Mapping::Cube, "cube map"),
    (Mapping::SphereMap, "sphere map (one hemisphere's image)"),
    (Mapping::DualParaboloid, "dual paraboloid (two hemispheres)"),
    (Mapping::LatLong, "latitude-longitude"),
];
const SHAPES: [(Shape, &str); 2] = [(Shape::Sphere, "sphere"), (Shape::Torus, "torus")];
pub fn run(lab: &EnvironmentMapping, side: Side) -> Result<()> {
    let scene = render::scene(render::SCENES[0]).expect("scene exists");
    crate::compare_view::run(
        super::INFO,
        side,
        App {
            sides: lab.tasks.shown(side, super::INFO.name),
            scene,
            prepared: [None, None],
        },
    )
}

impl Comparison for App<'_> {
    fn controls(&mut self, ui: &mut egui::Ui) -> bool {
        let s = &mut self.scene;
        let mut changed = combo(ui, "Object", &mut s.shape, &SHAPES);
        changed |= combo(
            ui,
            "Environment",
            &mut s.environment,
            &crate::envmap::environment::ENVIRONMENTS,
        );
        changed |= combo(ui, "Stored as", &mut s.mapping, &MAPPINGS);
        let sizes = [16, 32, 64, 128, 256, 512, 1024];
        changed |= number_combo(
            ui,
            "Size (a face's side, a map's height)",
            &mut s.size,
            &sizes,
        );
        changed |= ui
            .checkbox(&mut s.per_vertex, "reflected vector per vertex")
            .changed();
        changed |= exposure(ui, &mut s.exposure, 0.1);
        if s.mapping == Mapping::SphereMap {
            // The sphere map holds view-space directions: made for one view.
            changed |= ui.button("Make the sphere map for this view").clicked();
        }
        changed
    }

    fn prepare(&mut self, gl: &Context, _size: (u32, u32), notes: &mut Vec<String>) {
        if self.scene.mapping == Mapping::SphereMap {
            notes.push(
                "the sphere map is made for the view it was made in: orbit, and it goes wrong"
                    .into(),
            );
        }
        self.prepared = prepare_sides(notes, |i| {
            let (tasks, glsl) = &self.sides[i];
            let p = Prepared::new(gl, *tasks, glsl, &self.scene, Mode::Window)?;
            let mut said = p.notes.clone();
            said.extend(p.todos.iter().map(|t| format!("not done yet: {t}")));
            Ok((p, said))
        });
    }

    fn draw(&mut self, _: &Context, side: Side, (w, h): (i32, i32), _: &mut Vec<String>) {
        if let Some(p) = &self.prepared[slot(side)] {
            p.draw(&self.scene.camera, w as f32 / h as f32, false);
        }
    }

    fn camera(&mut self) -> Option<&mut OrbitCamera> {
        Some(&mut self.scene.camera)
    }

    crate::scene_struct_hooks!(render);
}
