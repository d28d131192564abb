//! `labs run relief_mapping`: the lab in the comparison window. One combo box
//! picks the variant (one shader, one `#define` each), another the scene; sliders
//! set the height scale, the layers, the refinements and the tessellation level.
//! With "ground truth" ticked, the reference is the CPU-traced height field of the
//! same view, and D is the exercise's difference against the exact answer.

use super::gpu::{GpuLab, Output};
use super::maps::Maps;
use super::scene::{self, Scene};
use super::{Settings, Variant};
use crate::compare_view::{combo, slot, Comparison};
use crate::core::{ColorSpace, Texture2d};
use crate::lab::{Lab, Side};
use crate::labs::normal_mapping as nm;
use crate::{Context, Result};
use std::path::PathBuf;

struct App<'a> {
    frames: &'a dyn nm::Tasks,
    /// The GLSL folders of the side shown and of the reference.
    glsl: [PathBuf; 2],
    scene: Scene,
    variant: Variant,
    /// What each side draws: the variant, or normal mapping where the side's
    /// tasks for it are not done yet.
    drawn: [Variant; 2],
    settings: Settings,
    labs: Option<[GpuLab; 2]>,
    /// What `labs` was made for: the map and the scale of its normal map.
    made_for: Option<(&'static str, f32)>,
    show_truth: bool,
    /// What the truth was traced for (scene, view, scale, size), the trace and its picture.
    truth: Option<(String, Vec<Option<glam::DVec2>>, Texture2d)>,
    /// What the exercise's error was measured for, and the error.
    error: Option<(String, String)>,
    image: Option<(crate::core::Program, glow::VertexArray)>,
}

pub fn run(lab: &super::ReliefMapping, side: Side) -> Result<()> {
    let (glsl, frames) = ([lab.glsl(side), lab.glsl(Side::Solution)], lab.frames);
    let scene = scene::scene(scene::SCENES[0]).expect("scene exists");
    crate::compare_view::run(
        super::INFO,
        side,
        App {
            frames,
            glsl,
            settings: super::probes::settings(&scene),
            scene,
            variant: Variant::Relief,
            drawn: [Variant::NormalMap; 2],
            labs: None,
            made_for: None,
            show_truth: false,
            truth: None,
            error: None,
            image: None,
        },
    )
}

impl App<'_> {
    /// (Re)creates both sides' GPU state when the map or the scale changed.
    fn remake(&mut self, gl: &Context, notes: &mut Vec<String>) {
        let key = (self.scene.name, self.settings.scale);
        if self.made_for == Some(key) && self.labs.is_some() {
            return;
        }
        self.made_for = Some(key);
        let maps = Maps::new(self.scene.map);
        if let Some(labs) = &mut self.labs {
            for lab in labs {
                if let Err(f) = lab.set_maps(&maps, self.settings.scale) {
                    notes.push(f.message());
                }
            }
            return;
        }
        let make = |glsl: &PathBuf| GpuLab::new(gl, glsl, &maps, self.settings.scale, self.frames);
        match (make(&self.glsl[0]), make(&self.glsl[1])) {
            (Ok(a), Ok(b)) => self.labs = Some([a, b]),
            (Err(f), _) | (_, Err(f)) => notes.push(f.message()),
        }
    }

    /// The ground truth of the current view at `size`, traced again only when what
    /// it shows changed (about 0.3 s a megapixel), and the exercise's texture
    /// coordinates measured against it (one float render).
    fn trace(&mut self, gl: &Context, size: (u32, u32), notes: &mut Vec<String>) {
        let (scene, settings) = (self.scene, self.settings);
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
            let (uv, image) =
                match traced_surface(&Maps::new(scene.map), &traced, size, self.frames) {
                    Ok(t) => t,
                    Err(e) => return notes.push(e),
                };
            let flipped = image::imageops::flip_vertical(&image);
            match Texture2d::from_rgba8(gl, &flipped, ColorSpace::Linear) {
                Ok(tex) => self.truth = Some((key, uv, tex)),
                Err(e) => notes.push(e.0),
            }
        }
        let (Some((key, t, _)), Some(labs)) = (&self.truth, &mut self.labs) else {
            return;
        };
        let key = format!("{key} {:?} {settings:?}", self.drawn[0]);
        if self.error.as_ref().is_none_or(|e| e.0 != key) {
            let text = match labs[0].render_uv(self.drawn[0], &scene, &settings, size) {
                Ok(uv) => {
                    let e = super::uv_error::uv_error_of(t, &uv, |_| true);
                    format!(
                        "exercise ({}) against the exact surface: mean {:.3}, 95th percentile {:.3} texels, {} pixels NaN",
                        self.drawn[0].name(),
                        e.mean,
                        e.p95,
                        e.not_finite
                    )
                }
                Err(f) => f.message(),
            };
            self.error = Some((key, text));
        }
    }
}

impl Comparison for App<'_> {
    fn controls(&mut self, ui: &mut egui::Ui) -> bool {
        let before = (self.scene.name, self.variant, self.settings);
        let variants = Variant::ALL.map(|v| (v, v.label()));
        combo(ui, "Variant", &mut self.variant, &variants);
        let mut name = self.scene.name;
        let scenes: Vec<(&str, &str)> = scene::SCENES
            .iter()
            .chain(&scene::STRESS_SCENES)
            .map(|s| (*s, *s))
            .collect();
        if combo(ui, "Scene", &mut name, &scenes) {
            if let Some(s) = scene::scene(name) {
                self.scene = s;
                self.settings.scale = s.scale;
            }
        }
        let s = &mut self.settings;
        ui.add(egui::Slider::new(&mut s.scale, 0.0..=0.15).text(crate::text::tr("scale")));
        if self.variant.searches() {
            ui.add(
                egui::Slider::new(&mut s.min_layers, 1.0..=128.0)
                    .text(crate::text::tr("min layers")),
            );
            ui.add(
                egui::Slider::new(&mut s.max_layers, 1.0..=128.0)
                    .text(crate::text::tr("max layers")),
            );
        }
        if self.variant == Variant::Relief {
            ui.add(
                egui::Slider::new(&mut s.refinements, 0..=10).text(crate::text::tr("refinements")),
            );
        }
        if self.variant == Variant::Displacement {
            ui.add(
                egui::Slider::new(&mut s.tess_level, 1.0..=64.0)
                    .text(crate::text::tr("tess. level")),
            );
        }
        ui.checkbox(
            &mut self.show_truth,
            "reference = ground truth (CPU ray tracing)",
        );
        before != (self.scene.name, self.variant, self.settings)
    }

    /// Both sides' GPU state, and what each draws: the chosen variant, or normal
    /// mapping where the side's tasks for it are not done yet (noted for the exercise).
    fn prepare(&mut self, gl: &Context, _size: (u32, u32), notes: &mut Vec<String>) {
        self.remake(gl, notes);
        let Some(labs) = &mut self.labs else { return };
        for (i, lab) in labs.iter_mut().enumerate() {
            let missing = lab.missing(self.variant);
            self.drawn[i] = match &missing {
                Ok(m) if m.is_empty() => self.variant,
                _ => Variant::NormalMap,
            };
            match missing {
                Ok(m) if i == 0 && !m.is_empty() => notes.push(format!(
                    "exercise: {} is not done yet: {m}",
                    self.variant.name()
                )),
                Err(f) if i == 0 => notes.push(format!("exercise: {}", f.message())),
                _ => {}
            }
        }
    }

    fn update(&mut self, gl: &Context, size: (u32, u32), notes: &mut Vec<String>) {
        if self.show_truth {
            self.trace(gl, size, notes);
        }
    }

    fn draw(&mut self, gl: &Context, side: Side, (w, h): (i32, i32), notes: &mut Vec<String>) {
        let size = (w as u32, h as u32);
        if side == Side::Solution && self.show_truth {
            let truth = self.truth.as_ref().map(|t| &t.2);
            crate::compare_view::draw_flat(gl, &mut self.image, notes, truth, (w, h));
            return;
        }
        let Some(labs) = &mut self.labs else { return };
        let i = slot(side);
        let drawn = labs[i].draw(
            self.drawn[i],
            &self.scene,
            &self.settings,
            size,
            Output::Color,
        );
        if let Err(f) = drawn {
            notes.push(f.message());
        }
    }

    fn camera(&mut self) -> Option<&mut crate::camera::OrbitCamera> {
        Some(&mut self.scene.camera)
    }

    fn scene(&self) -> Option<&'static str> {
        Some(self.scene.name)
    }

    fn select_scene(&mut self, name: &str) {
        if let Some(s) = scene::scene(name) {
            self.scene = s;
            self.settings.scale = s.scale;
        }
    }

    fn measured(&mut self) -> Option<String> {
        self.show_truth
            .then(|| self.error.as_ref().map(|e| e.1.clone()))
            .flatten()
    }
}

/// The ray-traced surface of the view (each pixel's texture coordinates and
/// the picture shaded from them), on the trusted side alone.
fn traced_surface(
    maps: &Maps,
    scene: &Scene,
    size: (u32, u32),
    frames: &dyn crate::labs::normal_mapping::Tasks,
) -> std::result::Result<(Vec<Option<glam::DVec2>>, image::RgbaImage), String> {
    #[cfg(feature = "truth")]
    {
        let t = super::truth::trace_once(maps, scene, size, frames);
        Ok((t.uv, t.image))
    }
    #[cfg(not(feature = "truth"))]
    {
        let _ = (maps, scene, size, frames);
        Err(super::NO_TRUTH.into())
    }
}
