//! Lab `relief_mapping`: bump, parallax, steep parallax, parallax occlusion, relief
//! and displacement mapping (slide "Bump vs. Normal Map" and its extensions), each
//! measured against the exact ray-traced height field ([`crate::cpu::HeightSurface`]).
//!
//! The student's part is GLSL only (`tasks.glsl`); [`Tasks`] says where it is.

pub mod app;
pub mod gpu;
pub mod maps;
pub mod scene;
pub mod uv_error;
answers!(cases, displaced, grade, probes);
trusted!(bench, expect, truth);

use crate::lab::{Lab, Rendered, Side};
use crate::labs::normal_mapping as nm;
use crate::Context;
use std::path::Path;

crate::tasks! {
    /// The student's tasks: all GLSL, the functions of each side's
    /// `shaders/tasks.glsl`; the crates have no Rust task.
    pub trait Tasks: Sync {}
}

crate::lab! {
    /// The lab. Its tasks are each side's GLSL, which the runner finds; the curved
    /// scenes' tangent frames are the normal_mapping lab's solution's.
    pub struct ReliefMapping { frames: nm::Tasks }
    info: "relief_mapping", "Bump, parallax and displacement mapping", "Bump vs. Normal Map", RENDER_SCENES,
        truth: ["uv_error", "ground_truth", "sphere_uv_error", "cylinder_uv_error"];
    probes: probes::all; render: Self::picture; bench: bench::run; window: app::run;
}

impl ReliefMapping<'_> {
    /// `labs render`'s picture of `scene` with `side`'s code.
    fn picture(&self, gl: &Context, side: Side, scene: &str, size: (u32, u32)) -> Rendered {
        render(gl, &self.glsl(side), self.frames, scene, size)
    }
}

/// One technique: one `#define` of the lab's one fragment shader.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variant {
    /// The stored normal map at the interpolated uv: what every other variant
    /// must equal at height scale 0.
    NormalMap,
    Bump,
    Parallax,
    ParallaxLimited,
    Steep,
    Occlusion,
    Relief,
    Displacement,
}

impl Variant {
    pub const ALL: [Variant; 8] = [
        Variant::NormalMap,
        Variant::Bump,
        Variant::Parallax,
        Variant::ParallaxLimited,
        Variant::Steep,
        Variant::Occlusion,
        Variant::Relief,
        Variant::Displacement,
    ];

    /// The name in test names, file names and the CSV.
    pub fn name(self) -> &'static str {
        match self {
            Variant::NormalMap => "normal_map",
            Variant::Bump => "bump",
            Variant::Parallax => "parallax",
            Variant::ParallaxLimited => "parallax_limited",
            Variant::Steep => "steep",
            Variant::Occlusion => "occlusion",
            Variant::Relief => "relief",
            Variant::Displacement => "displacement",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Variant::NormalMap => "normal mapping (stored normals)",
            Variant::Bump => "bump mapping (gradient on the fly)",
            Variant::Parallax => "parallax mapping",
            Variant::ParallaxLimited => "parallax, offset limiting",
            Variant::Steep => "steep parallax (linear search)",
            Variant::Occlusion => "parallax occlusion (interpolated)",
            Variant::Relief => "relief (binary search)",
            Variant::Displacement => "displacement (tessellation)",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|v| v.name() == s)
    }

    fn define(self) -> &'static str {
        match self {
            Variant::NormalMap | Variant::Displacement => "NORMAL_MAP",
            Variant::Bump => "BUMP",
            Variant::Parallax => "PARALLAX",
            Variant::ParallaxLimited => "PARALLAX_LIMITED",
            Variant::Steep => "STEEP",
            Variant::Occlusion => "OCCLUSION",
            Variant::Relief => "RELIEF",
        }
    }

    /// Whether the variant searches in layers (its time depends on them).
    pub fn searches(self) -> bool {
        matches!(self, Variant::Steep | Variant::Occlusion | Variant::Relief)
    }
}

/// What the variants' parameters are set to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// The depth of height 0 under the polygon, in texture units.
    pub scale: f32,
    pub min_layers: f32,
    pub max_layers: f32,
    pub refinements: i32,
    /// Tessellation level of each displacement patch, both ways.
    pub tess_level: f32,
    /// The benchmark's baseline: what the variant skips done anyway (the linear
    /// search without its early exit; every displacement patch tessellated, also
    /// those out of view).
    pub baseline: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            scale: 0.06,
            min_layers: 8.0,
            max_layers: 32.0,
            refinements: 6,
            tess_level: 16.0,
            baseline: false,
        }
    }
}

/// What `labs render relief_mapping` draws: the slide's four-way comparison
/// (diffuse texture only, normal, parallax, displacement mapping) in one picture,
/// the searches' error maps against the truth, the ray-traced ground truth, every
/// variant of the bricks scene alone, and the curved scenes (the truth beside the
/// techniques, and their error maps).
pub const RENDER_SCENES: [&str; 16] = [
    "comparison",
    "uv_error",
    "ground_truth",
    "diffuse",
    "normal_map",
    "bump",
    "parallax",
    "parallax_limited",
    "steep",
    "occlusion",
    "relief",
    "displacement",
    "sphere",
    "sphere_uv_error",
    "cylinder",
    "cylinder_uv_error",
];

/// The variants the curved scenes' pictures compare with the truth.
const CURVED_PANELS: [Variant; 5] = [
    Variant::NormalMap,
    Variant::Parallax,
    Variant::Occlusion,
    Variant::Relief,
    Variant::Displacement,
];

/// Why a build without the trusted side shows no ray-traced surface.
pub const NO_TRUTH: &str =
    "the ray-traced surface is the trusted side's: a students' edition does not hold it";

/// The ray-traced picture of `s` and each pixel's texture coordinates, on the
/// trusted side alone.
fn traced(
    maps: &maps::Maps,
    s: &scene::Scene,
    size: (u32, u32),
    frames: &dyn nm::Tasks,
) -> crate::Result<(image::RgbaImage, Vec<Option<glam::DVec2>>)> {
    #[cfg(feature = "truth")]
    {
        let t = truth::trace(maps, s, size, frames);
        Ok((t.image.clone(), t.uv.clone()))
    }
    #[cfg(not(feature = "truth"))]
    {
        let _ = (maps, s, size, frames);
        Err(crate::err!("{NO_TRUTH}"))
    }
}

/// `labs render relief_mapping`: one of [`RENDER_SCENES`] with the GLSL of
/// `glsl`, leniently: a variant whose tasks are not done yet is drawn as normal
/// mapping, with a note.
pub fn render(
    gl: &crate::Context,
    glsl: &Path,
    frames: &dyn nm::Tasks,
    name: &str,
    size: (u32, u32),
) -> crate::Result<(image::RgbaImage, Vec<String>)> {
    let on = name.strip_suffix("_uv_error").unwrap_or(name);
    let curved = matches!(on, "sphere" | "cylinder");
    let s = scene::scene(if curved { on } else { "bricks" })
        .ok_or_else(|| crate::err!("no scene bricks"))?;
    let maps = maps::Maps::new(s.map);
    let settings = probes::settings(&s);
    let mut notes = vec![];
    let mut lab = gpu::GpuLab::new(gl, glsl, &maps, s.scale, frames)?;
    let draw = |lab: &mut gpu::GpuLab,
                v: Variant,
                notes: &mut Vec<String>|
     -> crate::Result<image::RgbaImage> {
        let missing = lab.missing(v)?;
        let v = if missing.is_empty() {
            v
        } else {
            notes.push(format!(
                "{} drawn as normal mapping: not implemented yet: {missing}",
                v.name()
            ));
            Variant::NormalMap
        };
        Ok(lab.render(v, &s, &settings, size)?)
    };
    // The texture alone: normal mapping with the flat normal map of scale 0.
    let diffuse = |lab: &mut gpu::GpuLab| -> crate::Result<image::RgbaImage> {
        lab.set_maps(&maps, 0.0)?;
        let img = lab.render(Variant::NormalMap, &s, &settings, size)?;
        lab.set_maps(&maps, s.scale)?;
        Ok(img)
    };
    // Where each search goes wrong, against the exact surface.
    let uv_errors = |lab: &mut gpu::GpuLab,
                     variants: &[Variant],
                     notes: &mut Vec<String>|
     -> crate::Result<image::RgbaImage> {
        let (_, truth_uv) = traced(&maps, &s, size, frames)?;
        let mut panels = vec![];
        for &v in variants {
            let missing = lab.missing(v)?;
            if !missing.is_empty() {
                notes.push(format!(
                    "{}: not implemented yet: {missing} (its panel grey and striped)",
                    v.name()
                ));
                panels.push((v.name(), uv_error::placeholder_panel(size)));
                continue;
            }
            let uv = lab.render_uv(v, &s, &settings, size)?;
            panels.push((v.name(), uv_error::uv_error_picture(size, &truth_uv, &uv)));
        }
        notes.push(format!(
            "texture-coordinate error against the ray-traced surface: black 0, red, yellow, white {} texels or more; cyan where only one of the two is drawn",
            uv_error::ERROR_IMAGE_MAX
        ));
        montage(&panels, size)
    };
    let img = match name {
        "ground_truth" => {
            notes.push("the exact ray-traced height field (CPU)".into());
            traced(&maps, &s, size, frames)?.0
        }
        "diffuse" => diffuse(&mut lab)?,
        "comparison" => {
            // The slide's four pictures, left to right and top to bottom.
            let mut panels = vec![];
            panels.push(("diffuse", diffuse(&mut lab)?));
            for (label, v) in [
                ("normal mapping", Variant::NormalMap),
                ("parallax occlusion", Variant::Occlusion),
                ("displacement", Variant::Displacement),
            ] {
                panels.push((label, draw(&mut lab, v, &mut notes)?));
            }
            montage(&panels, size)?
        }
        "uv_error" => uv_errors(
            &mut lab,
            &[
                Variant::Parallax,
                Variant::Steep,
                Variant::Occlusion,
                Variant::Relief,
            ],
            &mut notes,
        )?,
        "sphere" | "cylinder" => {
            notes.push(format!(
                "the displaced {on} ray-traced (CPU), then each technique on its mesh"
            ));
            // The students' edition has no truth: the techniques are drawn beside
            // its placeholder.
            let truth = traced(&maps, &s, size, frames).unwrap_or_else(|e| {
                notes.push(format!("the ground truth's panel grey and striped: {e}"));
                (uv_error::placeholder_panel(size), vec![])
            });
            let mut panels = vec![("ground truth", truth.0)];
            for v in CURVED_PANELS {
                panels.push((v.name(), draw(&mut lab, v, &mut notes)?));
            }
            montage(&panels, size)?
        }
        _ if curved => uv_errors(&mut lab, &CURVED_PANELS, &mut notes)?,
        v => {
            let v = Variant::parse(v).ok_or_else(|| crate::err!("no scene `{name}`"))?;
            draw(&mut lab, v, &mut notes)?
        }
    };
    Ok((img, notes))
}

/// Pictures of `size` two a row, each labelled in its top left corner.
fn montage(
    panels: &[(&str, image::RgbaImage)],
    size: (u32, u32),
) -> crate::Result<image::RgbaImage> {
    let rows = panels.len().div_ceil(2).max(1) as u32;
    // An odd count leaves the last cell empty: the scenes' background there.
    let [r, g, b, _] = scene::BACKGROUND;
    let mut out = image::RgbImage::from_pixel(size.0 * 2, size.1 * rows, image::Rgb([r, g, b]));
    for (i, (label, p)) in panels.iter().enumerate() {
        let (x, y) = ((i as u32 % 2) * size.0, (i as u32 / 2) * size.1);
        let rgb = image::DynamicImage::ImageRgba8(p.clone()).to_rgb8();
        image::imageops::replace(&mut out, &rgb, x as i64, y as i64);
        crate::plot::text(
            &mut out,
            x as i32 + 8,
            y as i32 + 8,
            label,
            image::Rgb([255, 255, 255]),
        )?;
    }
    Ok(image::DynamicImage::ImageRgb8(out).to_rgba8())
}
