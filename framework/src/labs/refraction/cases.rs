//! The probes' inputs: the cases, sizes and states every probe of the lab runs on,
//! which the runs (probes.rs) and the checks (`grade.rs`) both read.

#[cfg(feature = "truth")]
use super::truth;
use crate::rng::Rng;
use glam::{DVec3, Mat4, Vec3, Vec4};

/// Image size of the scene probes.
pub const IMAGE_SIZE: (u32, u32) = (256, 256);

/// The scene probes record every `EXIT_STRIDE`-th pixel's exit direction, both ways.
pub const EXIT_STRIDE: u32 = 2;

/// A table probe's entries (64×64).
pub(super) use crate::grading::table::TABLE;

/// The relative indices of the refraction cases: air to water, glass and
/// diamond, and back, and 1 (no bend).
pub const RATIOS: [f32; 7] = [1.0 / 1.33, 1.0 / 1.5, 1.0 / 2.42, 1.33, 1.5, 2.42, 1.0];

/// Task 1: `(v, n, i)`, `v` and `n` unit with `v·n >= 0`: incidence angles
/// spread over 0 to 90°, grazing ones (`v·n` of 1e-3 to 0), and for `i > 1`
/// the critical angle ± 1e-6 rad.
pub fn refract_cases() -> Vec<(Vec3, Vec3, f32)> {
    let mut rng = Rng::cases(41);
    let mut v = vec![];
    let at = |rng: &mut Rng, theta: f32, i: f32| {
        let n = rng.unit();
        let side = n.any_orthonormal_vector();
        let turn = glam::Quat::from_axis_angle(n, rng.range(0.0, std::f32::consts::TAU));
        let tangent = turn * side;
        (n * theta.cos() + tangent * theta.sin(), n, i)
    };
    for k in 0..2800 {
        let i = RATIOS[k % RATIOS.len()];
        let theta = rng.range(0.0, std::f32::consts::FRAC_PI_2);
        v.push(at(&mut rng, theta, i));
    }
    for i in RATIOS {
        for c in [1e-3f32, 1e-5, 0.0] {
            v.push(at(&mut rng, c.acos(), i));
        }
        v.push((Vec3::Z, Vec3::Z, i));
        if i > 1.0 {
            let critical = (1.0 / i as f64).asin();
            for d in [-1e-6, 1e-6, -1e-4, 1e-4] {
                v.push(at(&mut rng, (critical + d) as f32, i));
            }
            // Just past the band f32 cannot decide (radicand ±1e-5), on both
            // sides: a total-internal-reflection threshold off by little shows.
            for k2 in [2e-5f64, 5e-5, 2e-4, 1e-3] {
                for k2 in [k2, -k2] {
                    let theta = ((1.0 - k2).sqrt() / i as f64).asin();
                    v.push(at(&mut rng, theta as f32, i));
                }
            }
        }
    }
    v
}

/// The radicand `1 + (w - i)(w + i)` of a case in f64, from its f32 inputs.
pub fn radicand((v, n, i): (Vec3, Vec3, f32)) -> f64 {
    let (v, n, i) = (v.as_dvec3(), n.as_dvec3(), i as f64);
    let w = i * v.dot(n);
    1.0 + (w - i) * (w + i)
}

/// Task 3: `(cos θ, n₁, n₂)`: cosines 0 to 1, entering (`n₁ <= n₂`, water to
/// glass among them) and leaving a denser medium, past the critical angle too.
pub fn fresnel_cases() -> Vec<(f32, f32, f32)> {
    let pairs: [(f32, f32); 8] = [
        (1.0, 1.5),
        (1.0, 1.33),
        (1.0, 2.42),
        (1.33, 1.5),
        (1.0, 1.0),
        (1.5, 1.0),
        (2.42, 1.0),
        (1.5, 1.33),
    ];
    let mut v = vec![];
    for (n1, n2) in pairs {
        for k in 0..=40 {
            let c = k as f32 / 40.0;
            // Not within 1e-3 of the critical angle, where cos θ₂ → 0 and
            // f32's square root is ill-conditioned.
            if n1 > n2 {
                let s2 = (n1 as f64 / n2 as f64).powi(2) * (1.0 - (c as f64).powi(2));
                if (s2 - 1.0).abs() < 1e-3 {
                    continue;
                }
            }
            // Grazing with no interface: Fresnel's equations are 0/0 there.
            if n1 == n2 && c == 0.0 {
                continue;
            }
            v.push((c, n1, n2));
        }
    }
    v
}

/// Task 3c: `(reflected, refracted, (cos θ, n₁, n₂))`, HDR colours to 10, `n₁ <= n₂`,
/// cosines over [0, 1] and a few just outside it.
pub fn mix_cases() -> Vec<(Vec3, Vec3, Vec3)> {
    let mut rng = Rng::cases(43);
    let pairs = [
        (1.0f32, 1.5f32),
        (1.0, 1.33),
        (1.33, 1.5),
        (1.0, 2.42),
        (1.0, 1.0),
    ];
    (0..TABLE)
        .map(|k| {
            let (n1, n2) = pairs[k % pairs.len()];
            let c = match k % 97 {
                0 => 0.0,
                1 => -0.2,
                2 => 1.1,
                _ => rng.f32(),
            };
            (
                rng.vec3(0.0, 10.0),
                rng.vec3(0.0, 10.0),
                Vec3::new(c, n1, n2),
            )
        })
        .collect()
}

/// Task 4: `(p, n, ior)`: view-space points in front of the eye, normals of
/// lengths 0.5 to 2, a tenth of them facing away from the eye (interpolated
/// normals at a silhouette do), indices 1 to 2.42.
pub fn one_cases() -> Vec<(Vec3, Vec3, f32)> {
    let mut rng = Rng::cases(44);
    let iors = [1.5f32, 1.33, 2.42, 1.0, 1.1];
    (0..TABLE)
        .map(|k| {
            let p = rng.in_box(Vec3::new(-2.0, -2.0, -8.0), Vec3::new(2.0, 2.0, -0.5));
            let v = -p.normalize();
            let mut n = rng.unit();
            let away = k % 10 == 0;
            if (n.dot(v) < 0.0) != away {
                n = -n;
            }
            (p, n * rng.range(0.5, 2.0), iors[k % iors.len()])
        })
        .collect()
}

/// Task 5c: `(t, nb, ior)`: `t` unit, inside, going out through a back face of
/// outward normal `nb` (lengths 0.5 to 2); a tenth of the normals stored the
/// wrong way round.
pub fn exit_cases() -> Vec<(Vec3, Vec3, f32)> {
    let mut rng = Rng::cases(45);
    let iors = [1.5f32, 1.33, 2.42];
    (0..TABLE)
        .map(|k| {
            let t = rng.unit();
            let mut nb = rng.unit();
            if (nb.dot(t) < 0.0) != (k % 10 == 0) {
                nb = -nb;
            }
            (t, nb * rng.range(0.5, 2.0), iors[k % iors.len()])
        })
        .collect()
}

/// The march probe's back-face buffer: the exact far side of a sphere of
/// radius 1 at view-space `(0, 0, -4)`, seen through [`march_projection`].
pub const MARCH_BUFFER: u32 = 128;

pub const MARCH_CENTRE: Vec3 = Vec3::new(0.0, 0.0, -4.0);

pub fn march_projection() -> Mat4 {
    Mat4::perspective_rh_gl(45f32.to_radians(), 1.0, 0.05, 100.0)
}

/// The view-space ray through the centre of pixel `(x, y)` of the march buffer.
pub(super) fn pixel_ray(x: f32, y: f32) -> DVec3 {
    let inverse = march_projection().inverse();
    let ndc = glam::Vec2::new(
        x / MARCH_BUFFER as f32 * 2.0 - 1.0,
        y / MARCH_BUFFER as f32 * 2.0 - 1.0,
    );
    let far = inverse * ndc.extend(1.0).extend(1.0);
    (far.truncate() / far.w).as_dvec3().normalize()
}

/// The buffer's texels: the far hit's outward normal and distance `-z`, zero where the ray misses.
pub fn march_buffer() -> Vec<f32> {
    given!("refraction/march_buffer", traced_march_buffer())
}

#[cfg(feature = "truth")]
fn traced_march_buffer() -> Vec<f32> {
    let sphere = truth::Body::Sphere {
        centre: MARCH_CENTRE.as_dvec3(),
        radius: 1.0,
    };
    let mut out = vec![];
    for y in 0..MARCH_BUFFER {
        for x in 0..MARCH_BUFFER {
            let d = pixel_ray(x as f32 + 0.5, y as f32 + 0.5);
            let texel = sphere.hit(DVec3::ZERO, d).and_then(|front| {
                let back = sphere.hit(d * front.t, d)?;
                let p = d * (front.t + back.t);
                Some(back.normal.as_vec3().extend(-p.z as f32))
            });
            out.extend(texel.unwrap_or(Vec4::ZERO).to_array());
        }
    }
    out
}

/// Task 5b: `(p, t, (len, steps, refinements))`: points of the sphere's front
/// face and their refracted rays (index 1.5), marched with 4 to 64 steps and 0
/// to 8 bisections; the last entries with a march too short to leave.
/// Their refracted rays take task 4's answer: recorded for the students' edition.
pub fn march_cases() -> Vec<(Vec3, Vec3, Vec3)> {
    given!("refraction/march_cases", refracted_march_cases())
}

#[cfg(feature = "truth")]
fn refracted_march_cases() -> Vec<(Vec3, Vec3, Vec3)> {
    let mut rng = Rng::cases(46);
    let sphere = truth::Body::Sphere {
        centre: MARCH_CENTRE.as_dvec3(),
        radius: 1.0,
    };
    let plans = [
        (4.0, 0.0),
        (8.0, 0.0),
        (16.0, 0.0),
        (4.0, 3.0),
        (8.0, 6.0),
        (16.0, 8.0),
        (64.0, 0.0),
        (64.0, 4.0),
    ];
    let mut v = vec![];
    while v.len() < TABLE {
        let (x, y) = (rng.range(30.0, 98.0), rng.range(30.0, 98.0));
        let d = pixel_ray(x, y);
        let Some(front) = sphere.hit(DVec3::ZERO, d) else {
            continue;
        };
        let p = d * front.t;
        let Some(t) = truth::bec(-d, front.normal, 1.0 / 1.5) else {
            continue;
        };
        let k = v.len();
        let (steps, refinements) = plans[k % plans.len()];
        let len = if k >= TABLE - 64 { 0.01 } else { 2.0 };
        v.push((
            p.as_vec3(),
            t.normalize().as_vec3(),
            Vec3::new(len, steps, refinements),
        ));
    }
    v
}

/// The GL state the back-face probe reads during and after task 5a, in this order.
pub const BACK_STATE: [&str; 12] = [
    "framebuffer",
    "viewport_x",
    "viewport_y",
    "viewport_w",
    "viewport_h",
    "cull_face",
    "cull_mode",
    "front_face",
    "depth_test",
    "depth_func",
    "depth_mask",
    "draws",
];

/// The back-face probe's target (not square, so that a viewport of the wrong
/// size shows) and the main viewport it must give back.
pub const BACK_SIZE: (u32, u32) = (64, 48);

pub const MAIN_VIEWPORT: [i32; 4] = [3, 5, 40, 30];

/// The sphere the back-face probe draws: view-space centre, radius 1.
pub const BACK_CENTRE: Vec3 = Vec3::new(0.2, -0.1, -4.0);

pub fn back_projection() -> Mat4 {
    Mat4::perspective_rh_gl(
        45f32.to_radians(),
        BACK_SIZE.0 as f32 / BACK_SIZE.1 as f32,
        0.05,
        100.0,
    )
}

/// The pixels of the exit record: every [`EXIT_STRIDE`]-th, both ways, GL's order.
pub fn exit_pixels() -> impl Iterator<Item = (u32, u32)> {
    crate::compare::grid(IMAGE_SIZE, EXIT_STRIDE)
}

/// The slips of task 4 the check names.
pub const ONE_SLIPS: [&str; 3] = ["ior", "towards", "towards_flipped"];
