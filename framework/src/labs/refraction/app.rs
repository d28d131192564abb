//! `labs run refraction`: the lab in the comparison window. The panel picks
//! the object, the environment, the method (one interface, two, Wyman's
//! guess), the index, and the march's steps and bisections.

use super::render::{self, Mode, Prepared, Scene, Shape, Variant};
use super::{Refraction, Tasks};
use crate::camera::OrbitCamera;
use crate::compare_view::{combo, exposure, prepare_sides, slot, Comparison};
use crate::lab::Side;
use crate::labs::environment_mapping as em;
use crate::{Context, Result};
use std::path::PathBuf;

struct App<'a> {
    /// The side shown and the reference: tasks and GLSL folder.
    sides: [(&'a dyn Tasks, PathBuf); 2],
    environment: &'a dyn em::Tasks,
    scene: Scene,
    prepared: [Option<Prepared<'a>>; 2],
}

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

pub fn run(lab: &Refraction, side: Side) -> Result<()> {
    let scene = render::scene("sphere_two").expect("scene exists");
    crate::compare_view::run(
        super::INFO,
        side,
        App {
            sides: lab.tasks.shown(side, super::INFO.name),
            environment: lab.environment,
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
        changed |= combo(ui, "Method", &mut s.variant, &VARIANTS);
        changed |= combo(ui, "Index of refraction", &mut s.ior, &IORS);
        if s.variant == Variant::Two {
            changed |= combo(ui, "March steps", &mut s.steps, &STEPS);
            changed |= ui
                .add(egui::Slider::new(&mut s.refinements, 0..=10).text("bisections"))
                .changed();
        }
        changed |= exposure(ui, &mut s.exposure, 0.1);
        changed
    }

    fn prepare(&mut self, gl: &Context, _size: (u32, u32), notes: &mut Vec<String>) {
        self.prepared = prepare_sides(notes, |i| {
            let (tasks, glsl) = &self.sides[i];
            let p = Prepared::new(
                gl,
                *tasks,
                self.environment,
                glsl,
                &self.scene,
                Mode::Window,
            )?;
            let said = p.notes.clone();
            Ok((p, said))
        });
    }

    fn draw(&mut self, _: &Context, side: Side, (w, h): (i32, i32), _: &mut Vec<String>) {
        if let Some(p) = &self.prepared[slot(side)] {
            p.draw(&self.scene.camera, [0, 0, w, h], false);
        }
    }

    fn camera(&mut self) -> Option<&mut OrbitCamera> {
        Some(&mut self.scene.camera)
    }

    crate::scene_struct_hooks!(render);
}
