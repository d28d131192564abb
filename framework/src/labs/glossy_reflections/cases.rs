//! The probes' inputs: the cases, sizes and states every probe of the lab runs on,
//! which the runs (probes.rs) and the checks (`grade.rs`) both read.

use crate::rng::Rng;
use glam::{Vec2, Vec3, Vec4};

/// Image size of the scene probes.
pub const IMAGE_SIZE: (u32, u32) = (256, 256);

/// The sampled scene's truth is checked at every `PIXEL_STRIDE`-th pixel, both ways.
pub const PIXEL_STRIDE: u32 = 8;

/// A table probe's entries (64×64).
pub use crate::grading::table::TABLE;

/// Task 1a: 0 to 4095, powers of two, all ones, and random words.
pub fn radical_cases() -> Vec<u32> {
    let mut rng = Rng::cases(51);
    let mut v: Vec<u32> = (0..4096).collect();
    v.extend((0..32).map(|k| 1u32 << k));
    v.extend([
        u32::MAX,
        u32::MAX - 1,
        0x8000_0001,
        0x5555_5555,
        0xAAAA_AAAA,
    ]);
    v.extend((0..2000).map(|_| rng.next_u64() as u32));
    v
}

/// Task 1b: `(u, s)`, exponents 0 to 10⁴, `u` at its ends too.
pub fn phong_cases() -> Vec<(Vec2, f32)> {
    let mut rng = Rng::cases(52);
    let exponents = [0.0f32, 1.0, 4.0, 19.0, 100.0, 1000.0, 1.0e4];
    let mut v = vec![];
    for k in 0..2800 {
        v.push((rng.vec2(0.0, 1.0), exponents[k % exponents.len()]));
    }
    for s in exponents {
        for u in [
            Vec2::new(0.0, 0.3),
            Vec2::new(1.0, 0.7),
            Vec2::new(0.5, 0.0),
        ] {
            v.push((u, s));
        }
    }
    v
}

/// GGX's `α` of the cases: roughness 0.2 to 1 (below, f32's `1 - cos²` loses
/// the peak's density: see the handout).
pub const ALPHAS: [f32; 5] = [0.04, 0.09, 0.25, 0.5, 1.0];

/// A unit view above the z plane, grazing down to `v.z = 0.02`.
pub(super) fn view_above(rng: &mut Rng) -> Vec3 {
    let z = rng.range(0.02, 1.0);
    let phi = rng.range(0.0, std::f32::consts::TAU);
    let r = (1.0 - z * z).sqrt();
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Task 1c: `(u, α, v)`, `v` unit above the z plane, normal incidence too.
pub fn ggx_cases() -> Vec<(Vec2, f32, Vec3)> {
    let mut rng = Rng::cases(53);
    let mut v = vec![];
    for k in 0..3000 {
        let view = if k % 50 == 0 {
            Vec3::Z
        } else {
            view_above(&mut rng)
        };
        v.push((rng.vec2(0.0, 1.0), ALPHAS[k % ALPHAS.len()], view));
    }
    v
}

/// Task 3a: every level of maps of 1 to 12 levels.
pub fn level_cases() -> Vec<(u32, u32)> {
    (1..=12u32)
        .flat_map(|n| (0..n).map(move |k| (k, n)))
        .collect()
}

/// A unit normal and a unit view on its side (`n·v` from 0.02 to 1).
pub(super) fn normal_and_view(rng: &mut Rng) -> (Vec3, Vec3) {
    let n = rng.unit();
    let (x, y) = super::given::frame(n.as_dvec3());
    let local = view_above(rng);
    let v = (x * local.x as f64 + y * local.y as f64 + n.as_dvec3() * local.z as f64)
        .normalize()
        .as_vec3();
    (n, v)
}

/// Task 1e: `(u, lobe, roughness, n, v)`: Phong from roughness 0.4, GGX from 0.2.
pub fn lobe_cases() -> Vec<(Vec4, Vec3, Vec3)> {
    let mut rng = Rng::cases(54);
    (0..TABLE)
        .map(|k| {
            let lobe = (k % 2) as f32;
            let low = if lobe == 0.0 { 0.4 } else { 0.2 };
            let roughness = if k % 37 == 0 {
                1.0
            } else {
                rng.range(low, 1.0)
            };
            let (n, v) = normal_and_view(&mut rng);
            (Vec4::new(rng.f32(), rng.f32(), lobe, roughness), n, v)
        })
        .collect()
}

/// Task 2 (and 4 where `filtered`): `(n, v, (roughness, lobe, count, filter size))`,
/// counts 1 to 64, a fifth of them of roughness 0 (the mirror), half of those
/// with each lobe.
pub fn estimator_cases(filtered: bool) -> Vec<(Vec3, Vec3, Vec4)> {
    let mut rng = Rng::cases(if filtered { 56 } else { 55 });
    let counts = [1.0f32, 2.0, 7.0, 16.0, 33.0, 64.0];
    (0..TABLE)
        .map(|k| {
            let (n, v) = normal_and_view(&mut rng);
            let lobe = (k % 2) as f32;
            // Roughness 0 (the mirror) with either lobe: k odd is GGX, even Phong.
            let roughness = if (k % 10 == 3 || k % 10 == 6) && !filtered {
                0.0
            } else {
                rng.range(if lobe == 0.0 { 0.4 } else { 0.2 }, 1.0)
            };
            let size = if filtered {
                [16.0, 64.0, 256.0][k % 3]
            } else {
                0.0
            };
            (
                n,
                v,
                Vec4::new(roughness, lobe, counts[k % counts.len()], size),
            )
        })
        .collect()
}

/// Task 2's convergence: 256 cases of 1024 samples, roughness 0.3 to 1.
pub fn converge_cases() -> Vec<(Vec3, Vec3, Vec4)> {
    let mut rng = Rng::cases(57);
    (0..256)
        .map(|k| {
            let (n, v) = normal_and_view(&mut rng);
            let lobe = (k % 2) as f32;
            let roughness = rng.range(if lobe == 0.0 { 0.4 } else { 0.3 }, 1.0);
            (n, v, Vec4::new(roughness, lobe, 1024.0, 0.0))
        })
        .collect()
}

/// The probe's closed-form radiance (`probe.frag`'s `radiance`).
pub fn probe_radiance(l: glam::DVec3, lod: f64) -> glam::DVec3 {
    use glam::DVec3;
    let base = DVec3::new(
        1.0 + 0.5 * l.x + 0.5 * l.z * l.z,
        0.6 + 0.4 * l.y + 0.3 * l.x * l.y,
        1.0 + 0.8 * l.z * l.z * l.z,
    );
    let bump = 4.0 * (12.0 * (l.dot(DVec3::new(0.3, 0.8, 0.5).normalize()) - 1.0)).exp();
    (base + DVec3::splat(bump)) * (1.0 + 0.25 * lod)
}

/// Task 3c's cube map: [`LOOKUP_LEVELS`] levels of 16² faces, every texel of
/// level `k` `(10k + 5)` in all three channels: a look-up returns `10·lod + 5`.
pub const LOOKUP_LEVELS: u32 = 5;

/// Task 3c: `(r, (roughness, levels))`, `levels` the map's own or fewer.
pub fn lookup_cases() -> Vec<(Vec3, Vec2)> {
    let mut rng = Rng::cases(58);
    (0..TABLE)
        .map(|k| {
            let levels = [LOOKUP_LEVELS, LOOKUP_LEVELS, 3][k % 3] as f32;
            let roughness = if k % 11 == 0 {
                (k / 11 % 5) as f32 / 4.0
            } else {
                rng.f32()
            };
            (
                rng.unit() * rng.range(0.5, 2.0),
                Vec2::new(roughness, levels),
            )
        })
        .collect()
}

/// Task 4: `(pdf, count, size)`: densities 10⁻³ to 10⁴, counts 1 to 1024, faces 16² to 512².
pub fn fis_cases() -> Vec<Vec3> {
    let mut rng = Rng::cases(59);
    (0..TABLE)
        .map(|k| {
            let pdf = 10f32.powf(rng.range(-3.0, 4.0));
            let count = [1.0f32, 4.0, 16.0, 64.0, 256.0, 1024.0][k % 6];
            let size = [16.0f32, 64.0, 128.0, 512.0][k % 4];
            Vec3::new(pdf, count, size)
        })
        .collect()
}

/// Task 5: `(v, n, (ior, roughness))`: into glass, water and diamond, and out
/// of glass (where total internal reflection happens), `v` on `n`'s side.
pub fn refraction_cases() -> Vec<(Vec3, Vec3, Vec2)> {
    let mut rng = Rng::cases(60);
    let iors = [1.5f32, 1.33, 2.42, 1.0 / 1.5, 1.0];
    (0..TABLE)
        .map(|k| {
            let (n, v) = normal_and_view(&mut rng);
            (v, n, Vec2::new(iors[k % iors.len()], rng.f32()))
        })
        .collect()
}

/// Task 1d: `(i, n)`: every `i` below `n` for small `n`, and `i` up to 2²⁴.
pub fn hammersley_cases() -> Vec<(u32, u32)> {
    let mut rng = Rng::cases(61);
    let mut v = vec![];
    for n in [1u32, 2, 3, 16, 64, 1000] {
        v.extend((0..n.min(600)).map(|i| (i, n)));
    }
    while v.len() < TABLE {
        let n = 1 + rng.below(1 << 24) as u32;
        v.push((rng.below(n as usize) as u32, n));
    }
    v
}

/// The prefilter probe's target: not the scenes' size nor their levels.
pub const PASS_SIZE: u32 = 32;

pub const PASS_LEVELS: u32 = 5;

/// What the probe reads at each draw, in this order.
pub const DRAW_STATE: [&str; 11] = [
    "face_arg",
    "level_arg",
    "framebuffer",
    "attached_type",
    "attached_cube",
    "attached_face",
    "attached_level",
    "viewport_x",
    "viewport_y",
    "viewport_w",
    "viewport_h",
];

/// The pixels the sampled scene's truth is checked at, GL's order.
pub fn truth_pixels() -> impl Iterator<Item = (u32, u32)> {
    crate::compare::grid(IMAGE_SIZE, PIXEL_STRIDE)
}

/// The lobe a case's code names: 0 Phong, else GGX.
pub fn lobe_of(code: f32) -> super::given::Lobe {
    if code == 0.0 {
        super::given::Lobe::Phong
    } else {
        super::given::Lobe::Ggx
    }
}

/// The number of values in each level of a scene's prefiltered map.
pub fn level_lengths(scene: &super::render::Scene) -> Vec<usize> {
    (0..scene.levels)
        .map(|k| 6 * 3 * ((scene.source_size >> k).max(1) as usize).pow(2))
        .collect()
}
