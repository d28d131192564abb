//! The environments, in linear HDR radiance: a closed form (every direction known
//! exactly, for the tests) and a CC0 panorama (`assets/environment_mapping/city.hdr`,
//! see `assets/LICENSES.md`), read at its full resolution. Also six face files of a
//! user's own cube map, checked before any is uploaded.

use super::directions as truth;
use crate::{err, Result};
use glam::{DVec2, Vec3};
use std::path::Path;
use std::sync::{Arc, OnceLock};

/// The environments by name, as scenes, the window and `labs bench` pick them.
pub const NAMES: [&str; 2] = ["analytic", "city"];

/// The environments a window picks from, with their labels.
pub const ENVIRONMENTS: [(&str, &str); 2] = [
    ("analytic", "analytic (closed form)"),
    ("city", "city (Poly Haven, CC0)"),
];

/// The panel's combo box of [`ENVIRONMENTS`]; returns whether the choice changed.
pub fn combo(ui: &mut egui::Ui, environment: &mut &'static str) -> bool {
    crate::compare_view::combo(ui, "Environment", environment, &ENVIRONMENTS)
}

#[derive(Clone)]
pub enum Environment {
    /// [`analytic`]: a sky, a ground, a pattern of 8 cycles around, a sun and
    /// tints that tell +X from -X and +Z from -Z.
    Analytic,
    /// A latitude-longitude panorama (row 0 at +Y), bilinear between texel centres.
    Panorama(Arc<Panorama>),
}

pub struct Panorama {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<Vec3>,
}

impl Environment {
    /// The environment named `name` (one of [`NAMES`]); the panorama is read once.
    pub fn named(name: &str) -> Result<Self> {
        static CITY: OnceLock<std::result::Result<Arc<Panorama>, String>> = OnceLock::new();
        match name {
            "analytic" => Ok(Self::Analytic),
            "city" => CITY
                .get_or_init(|| {
                    Panorama::load(&crate::assets::asset("environment_mapping/city.hdr"))
                        .map(Arc::new)
                        .map_err(|e| e.0)
                })
                .clone()
                .map(Self::Panorama)
                .map_err(crate::Error),
            _ => Err(err!(
                "no environment `{name}`; the environments are: {}",
                NAMES.join(", ")
            )),
        }
    }

    /// Linear radiance towards direction `d` (any length but zero).
    pub fn radiance(&self, d: Vec3) -> Vec3 {
        match self {
            Self::Analytic => analytic(d),
            Self::Panorama(p) => p.sample(d),
        }
    }
}

const SUN: Vec3 = Vec3::new(0.48, 0.6, -0.64);

/// The closed-form environment: smooth everywhere but at the horizon's 0.1-wide
/// blend, with detail at 8 cycles a turn (which small maps blur) and a sun of
/// radiance up to 40 (which only HDR storage keeps).
pub fn analytic(d: Vec3) -> Vec3 {
    let d = d.normalize();
    let (zenith, horizon) = (Vec3::new(0.25, 0.45, 0.9), Vec3::new(0.8, 0.85, 0.95));
    let base = sky_over_ground(d, (zenith, horizon, 4), Vec3::new(0.35, 0.28, 0.2));
    let phi = d.x.atan2(-d.z);
    let theta = d.y.clamp(-1.0, 1.0).acos();
    let pattern = 0.65 + 0.35 * (8.0 * phi).sin() * (8.0 * theta).sin();
    let tint = Vec3::new(1.0 + 0.4 * d.x, 1.0 + 0.3 * d.z, 1.0 - 0.2 * d.x);
    let sun = 40.0 * ((d.dot(SUN.normalize()) - 1.0) / 0.0015).exp();
    base * pattern * tint + Vec3::splat(sun)
}

/// For the unit direction `d`: the sky, from `horizon` to `zenith` as
/// `(1 - y)^power`, over the ground, blended across the horizon's 0.1-wide band
/// (a smoothstep).
pub fn sky_over_ground(d: Vec3, (zenith, horizon, power): (Vec3, Vec3, i32), ground: Vec3) -> Vec3 {
    let sky = zenith.lerp(horizon, (1.0 - d.y.max(0.0)).powi(power));
    let k = ((d.y + 0.05) / 0.1).clamp(0.0, 1.0);
    ground.lerp(sky, k * k * (3.0 - 2.0 * k))
}

impl Panorama {
    /// Reads a Radiance `.hdr` latitude-longitude panorama twice as wide as high.
    pub fn load(path: &Path) -> Result<Self> {
        let shown = crate::assets::display(path);
        let img = image::open(path)
            .map_err(|e| err!("{shown}: cannot read the panorama: {e}"))?
            .into_rgb32f();
        let (width, height) = img.dimensions();
        if width != 2 * height {
            return Err(err!(
                "{shown}: a latitude-longitude panorama is twice as wide as high; this one is {width}×{height}"
            ));
        }
        let texels = img.pixels().map(|p| Vec3::from_array(p.0)).collect();
        Ok(Self {
            width,
            height,
            texels,
        })
    }

    /// Bilinear between texel centres: wraps around in `s`, clamps in `t`.
    pub fn sample(&self, d: Vec3) -> Vec3 {
        let st = truth::lat_long(d.as_dvec3());
        let (w, h) = (self.width as i64, self.height as i64);
        let x = st.x * w as f64 - 0.5;
        let y = (st.y * h as f64 - 0.5).clamp(0.0, (h - 1) as f64);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = ((x - x0) as f32, (y - y0) as f32);
        let at = |i: i64, j: i64| self.texels[(j.clamp(0, h - 1) * w + i.rem_euclid(w)) as usize];
        let (i, j) = (x0 as i64, y0 as i64);
        let top = at(i, j).lerp(at(i + 1, j), fx);
        let bottom = at(i, j + 1).lerp(at(i + 1, j + 1), fx);
        top.lerp(bottom, fy)
    }
}

/// The file names of a cube map's faces in a folder, in GL's face order.
pub const FACE_FILES: [&str; 6] = ["px", "nx", "py", "ny", "pz", "nz"];

/// Six faces `px.hdr` … `nz.hdr` (or `.png`) from `dir`, as RGB rows: every
/// face present, readable, square and of one size, or an error naming the file.
pub fn load_faces(dir: &Path) -> Result<(u32, [Vec<f32>; 6])> {
    let mut faces: Vec<(u32, Vec<f32>)> = vec![];
    for (name, what) in FACE_FILES.iter().zip(truth::FACES) {
        let path = ["hdr", "png"]
            .iter()
            .map(|ext| dir.join(format!("{name}.{ext}")))
            .find(|p| p.is_file())
            .ok_or_else(|| {
                err!(
                    "{}: no face {what} (`{name}.hdr` or `{name}.png`)",
                    crate::assets::display(dir)
                )
            })?;
        let shown = crate::assets::display(&path);
        let img = image::open(&path)
            .map_err(|e| err!("{shown}: cannot read face {what}: {e}"))?
            .into_rgb32f();
        let (w, h) = img.dimensions();
        if w != h {
            return Err(err!(
                "{shown}: face {what} is {w}×{h}; cube map faces are square"
            ));
        }
        if let Some((size, _)) = faces.first() {
            if *size != w {
                return Err(err!(
                    "{shown}: face {what} is {w}×{w}, face +X is {size}×{size}; the six faces are of one size"
                ));
            }
        }
        // The file's first row is the face's t = 0, uploaded as it is: cube map
        // faces are not flipped as 2D textures are (GL's faces follow RenderMan's
        // convention, t growing down the picture).
        let rows: Vec<f32> = img.pixels().flat_map(|p| p.0).collect();
        faces.push((w, rows));
    }
    let size = faces[0].0;
    let mut it = faces.into_iter().map(|(_, f)| f);
    Ok((size, std::array::from_fn(|_| it.next().unwrap_or_default())))
}

/// The direction of the centre of texel `(i, j)` of a `w`×`h` image, `j = 0` at
/// `t` = its first row's centre.
pub fn texel_centre(i: u32, j: u32, (w, h): (u32, u32)) -> DVec2 {
    DVec2::new((i as f64 + 0.5) / w as f64, (j as f64 + 0.5) / h as f64)
}
