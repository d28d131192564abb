//! The lab's environments, as the source cube map's faces: the environment_mapping
//! lab's CC0 panorama, and a dim sky with a small, very bright sun (the case
//! where plain sampling gives fireflies). Input texels that are NaN, infinite
//! or negative are set to zero and counted, never passed on.

use crate::envmap::directions::{cube_faces, cube_faces_of};
use crate::envmap::environment::{sky_over_ground, Environment};
use crate::{err, Result};
use glam::Vec3;

/// The environments by name.
pub const NAMES: [&str; 2] = ["city", "sun"];

/// The sun's direction, its angular radius and its radiance: about 4·10⁴
/// times the sky's mean, within one texel of a 64² face.
pub const SUN: Vec3 = Vec3::new(0.45, 0.55, -0.7);
pub const SUN_RADIUS_DEG: f32 = 0.8;
pub const SUN_RADIANCE: f32 = 2.0e4;

/// The dim sky: blue above, brown below, an 8-cycle pattern around, and the sun.
pub fn sun_sky(d: Vec3) -> Vec3 {
    let d = d.normalize();
    let (zenith, horizon) = (Vec3::new(0.2, 0.35, 0.7), Vec3::new(0.6, 0.65, 0.75));
    let pattern = 0.8 + 0.2 * (8.0 * d.x.atan2(-d.z)).sin();
    let base = sky_over_ground(d, (zenith, horizon, 3), Vec3::new(0.3, 0.24, 0.18)) * pattern;
    let angle = d.dot(SUN.normalize()).clamp(-1.0, 1.0).acos().to_degrees();
    let disc = ((SUN_RADIUS_DEG - angle) / 0.1 + 0.5).clamp(0.0, 1.0);
    base + Vec3::new(1.0, 0.95, 0.85) * SUN_RADIANCE * disc
}

/// What [`sanitize`] found in a source.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Bad {
    pub not_finite: usize,
    pub negative: usize,
}

impl Bad {
    /// A note for the user, `None` where every texel was good.
    pub fn note(&self) -> Option<String> {
        (self.not_finite + self.negative > 0).then(|| {
            format!(
                "the environment has {} NaN or infinite and {} negative texel values; set to 0",
                self.not_finite, self.negative
            )
        })
    }
}

/// Sets NaN, infinite and negative values to zero, and counts them.
pub fn sanitize(faces: &mut [Vec<f32>; 6]) -> Bad {
    let mut bad = Bad::default();
    for x in faces.iter_mut().flatten() {
        if !x.is_finite() {
            bad.not_finite += 1;
            *x = 0.0;
        } else if *x < 0.0 {
            bad.negative += 1;
            *x = 0.0;
        }
    }
    bad
}

/// The source faces of environment `name` at `size`, sanitized.
pub fn faces(name: &str, size: u32) -> Result<([Vec<f32>; 6], Bad)> {
    let mut faces = match name {
        "city" => {
            let env = Environment::named("city")?;
            cube_faces(&env, size)
        }
        "sun" => cube_faces_of(size, sun_sky),
        _ => {
            return Err(err!(
                "no environment `{name}`; the environments are: {}",
                NAMES.join(", ")
            ))
        }
    };
    let bad = sanitize(&mut faces);
    Ok((faces, bad))
}
