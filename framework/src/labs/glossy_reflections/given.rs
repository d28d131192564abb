//! What the scaffold gives both sides and the checks: the lobes' names and
//! codes, GGX's `α` and the Phong exponent of a roughness, the frame about a
//! direction (the shaders' `lobe_frame`), and the relative error the checks and
//! the benchmarks measure. None of it is a task.

use glam::DVec3;

/// A lobe: Phong's `cos^s` about the reflected direction, or GGX's microfacet
/// distribution about the normal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Lobe {
    Phong,
    Ggx,
}

impl Lobe {
    pub const ALL: [Lobe; 2] = [Lobe::Phong, Lobe::Ggx];

    pub fn name(self) -> &'static str {
        match self {
            Lobe::Phong => "Phong",
            Lobe::Ggx => "GGX",
        }
    }

    /// The shaders' `lobe` argument.
    pub fn code(self) -> i32 {
        match self {
            Lobe::Phong => 0,
            Lobe::Ggx => 1,
        }
    }
}

/// GGX's `α` of a roughness: `α = ρ²` (Burley 2012's remapping, which makes
/// the roughness perceptually linear).
pub fn alpha(roughness: f64) -> f64 {
    roughness * roughness
}

/// The Phong exponent of a roughness: Walter et al. 2007's Blinn-Phong
/// exponent `2/α² - 2` of the half vector, over 4 for the reflected vector (the
/// half angle is half the reflected one: `cos^s(θ/2) ≈ cos^(s/4) θ` near 0).
pub fn exponent(roughness: f64) -> f64 {
    let a = alpha(roughness).max(1e-4);
    ((2.0 / (a * a) - 2.0) / 4.0).max(0.0)
}

/// An orthonormal frame `(x, y)` about unit `z`, right-handed (Duff et al.
/// 2017, "Building an Orthonormal Basis, Revisited"); the shaders' `lobe_frame`.
pub fn frame(z: DVec3) -> (DVec3, DVec3) {
    let s = if z.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (s + z.z);
    let b = z.x * z.y * a;
    (
        DVec3::new(1.0 + s * z.x * z.x * a, s * b, -s * z.x),
        DVec3::new(b, s + z.y * z.y * a, -z.y),
    )
}

/// Relative error of `got` against `want` (RGB), in luminance-weighted
/// terms: `|got - want|` over `want`'s mean plus `floor`.
pub fn relative_error(got: DVec3, want: DVec3, floor: f64) -> f64 {
    let diff = (got - want).abs().dot(DVec3::ONE);
    if diff == 0.0 {
        return 0.0;
    }
    diff / (want.abs().dot(DVec3::ONE) + 3.0 * floor).max(1e-30)
}
