//! `labs run refraction`: the lab in the comparison window. The panel picks
//! the object, the environment, the method (one interface, two, Wyman's
//! guess), the index, and the march's steps and bisections.

use super::render::{Prepared, Scene, Shape, Variant};
use super::Tasks;
use crate::camera::OrbitCamera;
use crate::compare_view::{combo, exposure};
use crate::envmap::environment;
use crate::envmap::window::{Code, Ready, SceneWindow};
use crate::labs::environment_mapping as em;
use crate::Context;

const SHAPES: [(Shape, &str); 3] = [
    (Shape::Sphere, "sphere"),
    (Shape::Torus, "torus"),
    (Shape::Bunny, "bunny (Stanford scan)"),
];
const VARIANTS: [(Variant, &str); 3] = [
    (Variant::One, "one interface (front faces only)"),
    (Variant::Two, "two interfaces (Oliveira & Brauwers)"),
    (Variant::Wyman, "two, exit guessed (Wyman's d_V)"),
];
const IORS: [(f32, &str); 5] = [
    (1.0, "1.0 (no bend)"),
    (1.33, "1.33 water"),
    (1.5, "1.5 glass"),
    (1.8, "1.8 dense flint"),
    (2.42, "2.42 diamond"),
];
const STEPS: [(u32, &str); 7] = [
    (0, "from its size on screen"),
    (4, "4"),
    (8, "8"),
    (16, "16"),
    (32, "32"),
    (64, "64"),
    (128, "128"),
];

/// Both sides' environment maps are made by environment_mapping's solution.
pub struct Window<'a>(pub &'a dyn em::Tasks);

impl<'a> SceneWindow<'a> for Window<'a> {
    type Tasks = dyn Tasks + 'a;
    type Scene = Scene;
    type Prepared = Prepared<'a>;

    /// The object, the environment, the method (one interface, two, Wyman's
    /// guess), the index, and the march's steps and bisections.
    fn controls(&self, s: &mut Scene, ui: &mut egui::Ui) -> bool {
        let mut changed = combo(ui, "Object", &mut s.shape, &SHAPES);
        changed |= environment::combo(ui, &mut s.environment);
        changed |= combo(ui, "Method", &mut s.variant, &VARIANTS);
        changed |= combo(ui, "Index of refraction", &mut s.ior, &IORS);
        if s.variant == Variant::Two {
            changed |= combo(ui, "March steps", &mut s.steps, &STEPS);
            changed |= ui
                .add(
                    egui::Slider::new(&mut s.refinements, 0..=10)
                        .text(crate::text::tr("bisections")),
                )
                .changed();
        }
        changed |= exposure(ui, &mut s.exposure, 0.1);
        changed
    }

    fn prepare(&self, gl: &Context, code: Code<'a, Self::Tasks>, s: &Scene) -> Ready<Prepared<'a>> {
        let p = Prepared::new(gl, &code, self.0, s)?;
        let said = p.notes.clone();
        Ok((p, said))
    }

    fn draw(p: &Prepared<'a>, s: &Scene, (w, h): (i32, i32)) {
        p.draw(&s.camera, [0, 0, w, h], false);
    }

    fn camera(s: &mut Scene) -> &mut OrbitCamera {
        &mut s.camera
    }
}
