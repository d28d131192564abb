//! `labs run glossy_reflections`: the lab in the comparison window. The panel
//! picks the object, the environment, the method, the lobe and the samples;
//! the roughness and the exposure change the picture without prefiltering again
//! (the map holds every roughness).

use super::render::{self, Method, Mode, Prepared, Scene, Shape};
use super::truth::Lobe;
use super::{GlossyReflections, Tasks};
use crate::camera::OrbitCamera;
use crate::compare_view::{combo, exposure, number_combo, prepare_sides, slot, Comparison};
use crate::lab::Side;
use crate::labs::environment_mapping as em;
use crate::{Context, Result};
use std::path::PathBuf;

struct App<'a> {
    /// The side shown and the reference: tasks and GLSL folder.
    sides: [(&'a dyn Tasks, PathBuf); 2],
    environment: &'a dyn em::Tasks,
    scene: Scene,
    prepared: [Option<Prepared>; 2],
}

const SHAPES: [(Shape, &str); 2] = [(Shape::Sphere, "sphere"), (Shape::Torus, "torus")];
const METHODS: [(Method, &str); 3] = [
    (Method::Prefiltered, "prefiltered map (task 3)"),
    (Method::Sampled, "sampled per pixel (task 2)"),
    (Method::Refracted, "glossy refraction (task 5)"),
];
const LOBES: [(Lobe, &str); 2] = [
    (Lobe::Ggx, "GGX"),
    (Lobe::Phong, "Phong (Ashikhmin & Ghosh)"),
];
const ENVIRONMENTS: [(&str, &str); 2] = [
    ("city", "city (Poly Haven, CC0)"),
    ("sun", "small bright sun (fireflies)"),
];

pub fn run(lab: &GlossyReflections, side: Side) -> Result<()> {
    let scene = render::scene("sphere_city").expect("scene exists");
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
        changed |= combo(ui, "Environment", &mut s.environment, &ENVIRONMENTS);
        changed |= combo(ui, "Method", &mut s.method, &METHODS);
        changed |= combo(ui, "Lobe", &mut s.lobe, &LOBES);
        let samples = [4, 16, 32, 64, 128, 256, 512, 1024];
        changed |= number_combo(ui, "Samples", &mut s.samples, &samples);
        changed |= ui
            .checkbox(&mut s.filtered, "filtered importance sampling (task 4)")
            .changed();
        let mut look = ui
            .add(egui::Slider::new(&mut s.roughness, 0.0..=1.0).text("roughness"))
            .changed();
        look |= exposure(ui, &mut s.exposure, 0.05);
        if s.method == Method::Refracted {
            look |= ui
                .add(egui::Slider::new(&mut s.ior, 1.0..=2.42).text("index of refraction"))
                .changed();
        }
        if look && !changed {
            // A look-up's parameters: the prefiltered map stays.
            for p in self.prepared.iter_mut().flatten() {
                (p.scene.roughness, p.scene.exposure, p.scene.ior) =
                    (s.roughness, s.exposure, s.ior);
            }
        }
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
            let mut said = p.notes.clone();
            if p.scene.prefilters() {
                said.push(format!(
                    "prefiltered in {:.0} ms",
                    p.prefilter_seconds * 1e3
                ));
            }
            Ok((p, said))
        });
    }

    fn draw(&mut self, _: &Context, side: Side, (w, h): (i32, i32), _: &mut Vec<String>) {
        if let Some(p) = &self.prepared[slot(side)] {
            p.draw(&self.scene.camera, [0, 0, w, h]);
        }
    }

    fn camera(&mut self) -> Option<&mut OrbitCamera> {
        Some(&mut self.scene.camera)
    }

    crate::scene_struct_hooks!(render);
}
