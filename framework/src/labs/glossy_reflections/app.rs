//! `labs run glossy_reflections`: the lab in the comparison window. The panel
//! picks the object, the environment, the method, the lobe and the samples;
//! the roughness and the exposure change the picture without prefiltering again
//! (the map holds every roughness).

use super::given::Lobe;
use super::render::{Method, Mode, Prepared, Scene, Shape};
use super::Tasks;
use crate::camera::OrbitCamera;
use crate::compare_view::{combo, exposure, number_combo};
use crate::envmap::window::{Code, Ready, SceneWindow};
use crate::labs::environment_mapping as em;
use crate::Context;

const SHAPES: [(Shape, &str); 2] = [(Shape::Sphere, "sphere"), (Shape::Torus, "torus")];
const METHODS: [(Method, &str); 3] = [
    (Method::Prefiltered, "prefiltered map (task 3)"),
    (Method::Sampled, "sampled per pixel (task 2)"),
    (Method::Refracted, "glossy refraction (task 5)"),
];
const ENVIRONMENTS: [(&str, &str); 2] = [
    ("city", "city (Poly Haven, CC0)"),
    ("sun", "small bright sun (fireflies)"),
];
const LOBES: [(Lobe, &str); 2] = [
    (Lobe::Ggx, "GGX"),
    (Lobe::Phong, "Phong (Ashikhmin & Ghosh)"),
];

/// The source cube maps are made by environment_mapping's solution.
pub struct Window<'a>(pub &'a dyn em::Tasks);

impl<'a> SceneWindow<'a> for Window<'a> {
    type Tasks = dyn Tasks + 'a;
    type Scene = Scene;
    type Prepared = Prepared;

    /// The roughness, the exposure and the index change only the look-up
    /// ([`SceneWindow::follow`]): the prefiltered map stays.
    fn controls(&self, s: &mut Scene, ui: &mut egui::Ui) -> bool {
        let mut changed = combo(ui, "Object", &mut s.shape, &SHAPES);
        changed |= combo(ui, "Environment", &mut s.environment, &ENVIRONMENTS);
        changed |= combo(ui, "Method", &mut s.method, &METHODS);
        changed |= combo(ui, "Lobe", &mut s.lobe, &LOBES);
        let samples = [4, 16, 32, 64, 128, 256, 512, 1024];
        changed |= number_combo(ui, "Samples", &mut s.samples, &samples);
        changed |= ui
            .checkbox(
                &mut s.filtered,
                crate::text::tr("filtered importance sampling (task 4)"),
            )
            .changed();
        ui.add(egui::Slider::new(&mut s.roughness, 0.0..=1.0).text(crate::text::tr("roughness")));
        exposure(ui, &mut s.exposure, 0.05);
        if s.method == Method::Refracted {
            ui.add(
                egui::Slider::new(&mut s.ior, 1.0..=2.42)
                    .text(crate::text::tr("index of refraction")),
            );
        }
        changed
    }

    fn prepare(&self, gl: &Context, code: Code<'a, Self::Tasks>, s: &Scene) -> Ready<Prepared> {
        let p = Prepared::new(gl, &code, self.0, s)?;
        let mut said = p.notes.clone();
        if p.scene.prefilters() && code.mode == Mode::Window {
            let ms = p.prefilter_seconds * 1e3;
            said.push(format!("prefiltered in {ms:.0} ms"));
        }
        Ok((p, said))
    }

    fn draw(p: &Prepared, s: &Scene, (w, h): (i32, i32)) {
        p.draw(&s.camera, [0, 0, w, h]);
    }

    fn camera(s: &mut Scene) -> &mut OrbitCamera {
        &mut s.camera
    }

    fn follow(p: &mut Prepared, s: &Scene) {
        (p.scene.roughness, p.scene.exposure, p.scene.ior) = (s.roughness, s.exposure, s.ior);
    }
}
