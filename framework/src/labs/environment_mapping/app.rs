//! `labs run environment_mapping`: the lab in the comparison window. The panel
//! picks the object, the environment, how it is stored, at which size, and
//! whether the reflected vector is found per vertex or per fragment.

use super::render::{Mapping, Prepared, Scene, Shape};
use super::Tasks;
use crate::camera::OrbitCamera;
use crate::compare_view::{combo, exposure, number_combo};
use crate::core::preprocess::Todo;
use crate::envmap::environment;
use crate::envmap::window::{Code, Ready, SceneWindow};
use crate::Context;

const MAPPINGS: [(Mapping, &str); 4] = [
    (Mapping::Cube, "cube map"),
    (Mapping::SphereMap, "sphere map (one hemisphere's image)"),
    (Mapping::DualParaboloid, "dual paraboloid (two hemispheres)"),
    (Mapping::LatLong, "latitude-longitude"),
];
const SHAPES: [(Shape, &str); 2] = [(Shape::Sphere, "sphere"), (Shape::Torus, "torus")];

pub struct Window;

impl<'a> SceneWindow<'a> for Window {
    type Tasks = dyn Tasks + 'a;
    type Scene = Scene;
    type Prepared = Prepared;

    /// The object, the environment, how it is stored, at which size, and whether
    /// the reflected vector is found per vertex or per fragment.
    fn controls(&self, s: &mut Scene, ui: &mut egui::Ui) -> bool {
        let mut changed = combo(ui, "Object", &mut s.shape, &SHAPES);
        changed |= environment::combo(ui, &mut s.environment);
        changed |= combo(ui, "Stored as", &mut s.mapping, &MAPPINGS);
        let sizes = [16, 32, 64, 128, 256, 512, 1024];
        let size_label = "Size (a face's side, a map's height)";
        changed |= number_combo(ui, size_label, &mut s.size, &sizes);
        changed |= ui
            .checkbox(
                &mut s.per_vertex,
                crate::text::tr("reflected vector per vertex"),
            )
            .changed();
        changed |= exposure(ui, &mut s.exposure, 0.1);
        if s.mapping == Mapping::SphereMap {
            // The sphere map holds view-space directions: made for one view.
            changed |= ui.button("Make the sphere map for this view").clicked();
        }
        changed
    }

    fn prepare(&self, gl: &Context, code: Code<'a, Self::Tasks>, s: &Scene) -> Ready<Prepared> {
        let p = Prepared::new(gl, &code, s)?;
        let mut said = p.notes.clone();
        said.extend(p.todos.iter().map(Todo::note));
        Ok((p, said))
    }

    fn draw(p: &Prepared, s: &Scene, (w, h): (i32, i32)) {
        p.draw(&s.camera, w as f32 / h as f32, false);
    }

    fn camera(s: &mut Scene) -> &mut OrbitCamera {
        &mut s.camera
    }

    fn notes(s: &Scene) -> Vec<String> {
        let mut notes = vec![];
        if s.mapping == Mapping::SphereMap {
            notes.push(
                "the sphere map is made for the view it was made in: orbit, and it goes wrong"
                    .into(),
            );
        }
        notes
    }
}
