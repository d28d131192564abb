//! The ground truth of the bake: the bumpy sphere's analytic normals, and the
//! angular error against them (for the checks, the benchmark and the tests).

use super::meshes;
use glam::{DVec3, Vec3};

fn v3(c: &[f32]) -> Vec3 {
    Vec3::new(c[0], c[1], c[2])
}

/// The true normal of the bumpy sphere along each texel's ray, for the reference's
/// record (`rays`: origin and unit direction per texel, `Vec3::ZERO` where uncovered).
pub fn truth(rays: &[(Vec3, Vec3)], reach: f64) -> Vec<f32> {
    let s = meshes::BumpySphere::default();
    rays.iter()
        .flat_map(|&(p, n)| {
            if n == Vec3::ZERO {
                return [0.0; 3];
            }
            s.hit(p, n, reach)
                .map(|q: DVec3| s.normal(q).as_vec3().to_array())
                .unwrap_or([0.0; 3])
        })
        .collect()
}

/// Angles in degrees between unit vectors `a[i]` and `b[i]`, where `keep[i]`.
pub fn angles(a: &[f32], b: &[f32], keep: &[bool]) -> Vec<f64> {
    a.chunks(3)
        .zip(b.chunks(3))
        .zip(keep)
        .filter(|(_, &k)| k)
        .map(|((x, y), _)| {
            let (x, y) = (v3(x).as_dvec3(), v3(y).as_dvec3());
            let c = x
                .normalize_or_zero()
                .dot(y.normalize_or_zero())
                .clamp(-1.0, 1.0);
            if x.length() == 0.0 || !c.is_finite() {
                180.0
            } else {
                c.acos().to_degrees()
            }
        })
        .collect()
}

/// Mean, 99th percentile and maximum.
pub fn summary(mut v: Vec<f64>) -> (f64, f64, f64) {
    if v.is_empty() {
        return (0.0, 0.0, 0.0);
    }
    v.sort_by(f64::total_cmp);
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    (
        mean,
        v[((v.len() - 1) as f64 * 0.99).round() as usize],
        v[v.len() - 1],
    )
}
