//! `labs run relief_mapping`: the lab in a window. One combo box picks the
//! variant (one shader, one `#define` each), another the scene; sliders set the
//! height scale, the layers, the refinements and the tessellation level. The view
//! shows the exercise, the reference or their difference (keys E, R, D); with
//! "ground truth" ticked, the reference is the CPU-traced height field of the same
//! view, and D is the exercise's difference against the exact answer.

use super::gpu::{GpuLab, Output};
use super::maps::Maps;
use super::scene::{self, Scene};
use super::{Settings, Variant};
use crate::compare_view::CompareView;
use crate::core::{ColorSpace, Texture2d};
use crate::window::WindowApp;
use crate::{Context, Result};
use std::path::PathBuf;

struct App {
    /// The GLSL folders of the side shown and of the reference.
    glsl: [PathBuf; 2],
    scene: Scene,
    variant: Variant,
    /// What each side draws (see [`App::check`]).
    drawn: [Variant; 2],
    settings: Settings,
    view: CompareView,
    labs: Option<[GpuLab; 2]>,
    /// What `labs` was made for: the map and the scale of its normal map.
    made_for: Option<(&'static str, f32)>,
    notes: Vec<String>,
    show_truth: bool,
    /// What the truth was traced for (scene, view, scale, size), the trace and its picture.
    truth: Option<(String, super::truth::Truth, Texture2d)>,
    /// What the exercise's error was measured for, and the error.
    error: Option<(String, String)>,
    /// The error was measured in the last `draw`, after the panel showed the old one.
    error_changed: bool,
    image: Option<(crate::core::Program, glow::VertexArray)>,
}

pub fn run(glsl: [PathBuf; 2]) -> Result<()> {
    let scene = scene::scene(scene::SCENES[0]).expect("scene exists");
    crate::window::run(Box::new(App {
        glsl,
        settings: super::probes::settings(&scene),
        scene,
        variant: Variant::Relief,
        drawn: [Variant::NormalMap; 2],
        view: CompareView::default(),
        labs: None,
        made_for: None,
        notes: vec![],
        show_truth: false,
        truth: None,
        error: None,
        error_changed: false,
        image: None,
    }))
}

impl App {
    /// (Re)creates both sides' GPU state when the map or the scale changed.
    fn prepare(&mut self, gl: &Context) {
        let key = (self.scene.name, self.settings.scale);
        if self.made_for == Some(key) && self.labs.is_some() {
            return;
        }
        self.made_for = Some(key);
        let maps = Maps::new(self.scene.map);
        if let Some(labs) = &mut self.labs {
            for lab in labs {
                if let Err(f) = lab.set_maps(&maps, self.settings.scale) {
                    crate::compare_view::note(&mut self.notes, f.message());
                }
            }
            return;
        }
        let make = |glsl: &PathBuf| GpuLab::new(gl, glsl, &maps, self.settings.scale);
        match (make(&self.glsl[0]), make(&self.glsl[1])) {
            (Ok(a), Ok(b)) => self.labs = Some([a, b]),
            (Err(f), _) | (_, Err(f)) => crate::compare_view::note(&mut self.notes, f.message()),
        }
    }

    /// What each side draws: the chosen variant, or normal mapping where the
    /// side's tasks for it are not done yet (a note says which, for the exercise).
    fn check(&mut self) {
        self.notes.clear();
        let Some(labs) = &mut self.labs else { return };
        for (side, lab) in labs.iter_mut().enumerate() {
            let missing = lab.missing(self.variant);
            self.drawn[side] = match &missing {
                Ok(m) if m.is_empty() => self.variant,
                _ => Variant::NormalMap,
            };
            match missing {
                Ok(m) if side == 0 && !m.is_empty() => self.notes.push(format!(
                    "exercise: {} is not done yet: {m}",
                    self.variant.name()
                )),
                Err(f) if side == 0 => self.notes.push(format!("exercise: {}", f.message())),
                _ => {}
            }
        }
    }
}

impl WindowApp for App {
    fn title(&self) -> String {
        "relief_mapping".into()
    }

    fn panel(&mut self, ui: &mut egui::Ui, gl: &Context) {
        ui.heading("Bump, parallax, displacement");
        ui.weak(format!("GL: {}", gl.renderer));
        ui.separator();
        let before = (self.scene.name, self.variant, self.settings);
        ui.label("Variant");
        egui::ComboBox::from_id_salt("variant")
            .width(260.0)
            .selected_text(self.variant.label())
            .show_ui(ui, |ui| {
                for v in Variant::ALL {
                    ui.selectable_value(&mut self.variant, v, v.label());
                }
            });
        ui.label("Scene");
        egui::ComboBox::from_id_salt("scene")
            .selected_text(self.scene.name)
            .show_ui(ui, |ui| {
                for name in scene::SCENES.iter().chain(&scene::STRESS_SCENES) {
                    if ui
                        .selectable_label(self.scene.name == *name, *name)
                        .clicked()
                    {
                        if let Some(s) = scene::scene(name) {
                            self.scene = s;
                            self.settings.scale = s.scale;
                        }
                    }
                }
            });
        let s = &mut self.settings;
        ui.add(egui::Slider::new(&mut s.scale, 0.0..=0.15).text("scale"));
        if self.variant.searches() {
            ui.add(egui::Slider::new(&mut s.min_layers, 1.0..=128.0).text("min layers"));
            ui.add(egui::Slider::new(&mut s.max_layers, 1.0..=128.0).text("max layers"));
        }
        if self.variant == Variant::Relief {
            ui.add(egui::Slider::new(&mut s.refinements, 0..=10).text("refinements"));
        }
        if self.variant == Variant::Displacement {
            ui.add(egui::Slider::new(&mut s.tess_level, 1.0..=64.0).text("tess. level"));
        }
        ui.checkbox(
            &mut self.show_truth,
            "reference = ground truth (CPU ray tracing)",
        );
        if let (true, Some((_, text))) = (self.show_truth, &self.error) {
            ui.label(text);
        }
        self.view.panel(ui);
        ui.label("Drag to orbit, scroll to zoom.");
        if before != (self.scene.name, self.variant, self.settings) || self.labs.is_none() {
            self.prepare(gl);
            self.check();
        }
        ui.separator();
        crate::compare_view::notes_panel(ui, &self.notes);
    }

    fn draw(&mut self, gl: &Context, (x, y, w, h): (i32, i32, i32, i32)) {
        let Some(labs) = &mut self.labs else { return };
        let (scene, settings, variants) = (self.scene, self.settings, self.drawn);
        let size = (w as u32, h as u32);
        if self.show_truth {
            // Traced again only when what it shows changed: about 0.3 s a megapixel.
            let key = format!(
                "{} {:?} {} {size:?}",
                scene.name,
                scene.camera.eye(),
                settings.scale
            );
            if self.truth.as_ref().is_none_or(|t| t.0 != key) {
                let traced = Scene {
                    scale: settings.scale,
                    ..scene
                };
                let t = super::truth::trace(&Maps::new(scene.map), &traced, size);
                let flipped = image::imageops::flip_vertical(&t.image);
                match Texture2d::from_rgba8(gl, &flipped, ColorSpace::Linear) {
                    Ok(tex) => self.truth = Some((key, t, tex)),
                    Err(e) => crate::compare_view::note(&mut self.notes, e.0),
                }
            }
            // The exercise's texture coordinates against the trace: cheap (one
            // float render), measured again whenever a parameter moves.
            if let Some((key, t, _)) = &self.truth {
                let key = format!("{key} {:?} {settings:?}", variants[0]);
                if self.error.as_ref().is_none_or(|e| e.0 != key) {
                    let text = match labs[0].render_uv(variants[0], &scene, &settings, size) {
                        Ok(uv) => {
                            let e = super::truth::uv_error(t, &uv);
                            format!(
                                "exercise ({}) against the exact surface: mean {:.3}, 95th percentile {:.3} texels, {} pixels NaN",
                                variants[0].name(),
                                e.mean,
                                e.p95,
                                e.not_finite
                            )
                        }
                        Err(f) => f.message(),
                    };
                    self.error = Some((key, text));
                    self.error_changed = true;
                }
            }
        }
        let truth = if self.show_truth {
            self.truth.as_ref().map(|t| &t.2)
        } else {
            None
        };
        let image = &mut self.image;
        let mut notes = vec![];
        let result = self.view.draw(gl, (x, y, w, h), |side| {
            if side == 1 && truth.is_some() {
                crate::compare_view::draw_flat(gl, image, &mut notes, truth, (w, h));
                return;
            }
            if let Err(f) = labs[side].draw(variants[side], &scene, &settings, size, Output::Color)
            {
                notes.push(f.message());
            }
        });
        for n in notes.into_iter().chain(result.err()) {
            crate::compare_view::note(&mut self.notes, n);
        }
    }

    fn camera(&mut self) -> Option<&mut crate::camera::OrbitCamera> {
        Some(&mut self.scene.camera)
    }

    fn redraw_again(&mut self) -> bool {
        std::mem::take(&mut self.error_changed)
    }
}
