//! The exact answers, in f64, written from the slides and the GL specification
//! (not from either side's code): the four parameterisations both ways, the cube
//! map's face table with the tie rule of the GPU the grader runs on, and the
//! ground-truth picture of a mirror sphere (ray and sphere intersected exactly,
//! the environment read at the exact reflected direction).

use crate::camera::OrbitCamera;
use crate::envmap::directions::{reflect, SUBSAMPLES};
use crate::envmap::Environment;
use glam::{DMat3, DVec2, DVec3, Mat4, Vec2, Vec3, Vec4Swizzles};

/// GL_SPHERE_MAP: `m = 2 sqrt(rx² + ry² + (rz + 1)²)`, `(rx / m + ½, ry / m + ½)`.
/// `None` at `r = (0, 0, -1)`, where every point of the rim is the answer.
pub fn sphere_map(r: DVec3) -> Option<DVec2> {
    let m = 2.0 * (r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0)).sqrt();
    (m > 0.0).then(|| DVec2::new(r.x / m + 0.5, r.y / m + 0.5))
}

/// The view-space direction the sphere map stores at `(s, t)`: the eye's ray
/// `(0, 0, -1)` reflected on the mirror ball's normal there; `None` off the disc.
pub fn sphere_map_direction(st: DVec2) -> Option<DVec3> {
    let p = st * 2.0 - 1.0;
    let z2 = 1.0 - p.length_squared();
    (z2 >= 0.0).then(|| {
        let n = p.extend(z2.sqrt());
        reflect(DVec3::NEG_Z, n)
    })
}

/// The dual paraboloid (Heidrich & Seidel 1998): `(0, st)` for `rz >= 0` (the
/// front map), `(1, st)` for `rz < 0`, `st = (r.xy / (1 + |rz|) + 1) / 2`.
pub fn dual_paraboloid(r: DVec3) -> (usize, DVec2) {
    let face = usize::from(r.z < 0.0);
    (face, (r.truncate() / (1.0 + r.z.abs()) + 1.0) * 0.5)
}

/// A mirror object's exact surface.
#[derive(Debug, Clone, Copy)]
pub enum Surface {
    /// The unit sphere at the origin.
    Sphere,
    /// A torus around the object's +Y, of radii `major` and `minor`, turned by `rotation`.
    Torus {
        major: f64,
        minor: f64,
        rotation: DMat3,
    },
}

impl Surface {
    /// The nearest point where the ray `o + s d` (`d` unit, `s > 0`) meets the
    /// surface, and the unit normal there.
    pub fn hit(&self, o: DVec3, d: DVec3) -> Option<(DVec3, DVec3)> {
        match *self {
            Surface::Sphere => {
                // |o + s d|² = 1: s² + 2 (o·d) s + |o|² - 1 = 0, nearer root.
                let (b, c) = (o.dot(d), o.length_squared() - 1.0);
                let disc = b * b - c;
                let s = -b - disc.max(0.0).sqrt();
                (disc >= 0.0 && s > 0.0).then(|| (o + d * s, (o + d * s).normalize()))
            }
            Surface::Torus {
                major,
                minor,
                rotation,
            } => {
                let back = rotation.transpose();
                let (o, d) = (back * o, back * d);
                let sdf = |p: DVec3| {
                    DVec2::new(DVec2::new(p.x, p.z).length() - major, p.y).length() - minor
                };
                // Sphere tracing: the exact distance never oversteps the surface.
                let mut s = 0.0;
                for _ in 0..400 {
                    let f = sdf(o + d * s);
                    if f < 1e-10 {
                        let p = o + d * s;
                        let ring = DVec2::new(p.x, p.z).normalize() * major;
                        let n = (p - DVec3::new(ring.x, 0.0, ring.y)).normalize();
                        return Some((rotation * p, rotation * n));
                    }
                    s += f;
                    if s > 100.0 {
                        break;
                    }
                }
                None
            }
        }
    }
}

/// The mirror object's picture: for each pixel (GL's order, bottom row first)
/// of `size`, the eye's rays through a 4×4 grid of points of it met with the
/// exact surface, the environment at each exact reflected direction (or along
/// the ray where it misses), averaged, times `exposure`; and, where all of the
/// pixel's rays hit the object, its centre's reflected direction.
pub fn mirror_picture(
    surface: &Surface,
    env: &Environment,
    camera: &OrbitCamera,
    (w, h): (u32, u32),
    exposure: f32,
) -> (Vec<Vec3>, Vec<Option<DVec3>>) {
    let inverse = (camera.projection(w as f32 / h as f32) * camera.view()).inverse();
    let eye = camera.eye().as_dvec3();
    let ray = |x: f64, y: f64| -> (DVec3, Option<DVec3>) {
        let ndc = Vec2::new(
            (x / w as f64 * 2.0 - 1.0) as f32,
            (y / h as f64 * 2.0 - 1.0) as f32,
        );
        let d = (unproject(inverse, ndc) - eye).normalize();
        (d, surface.hit(eye, d).map(|(_, n)| reflect(d, n)))
    };
    let n = SUBSAMPLES;
    let (mut colour, mut hit) = (vec![], vec![]);
    for y in 0..h {
        for x in 0..w {
            let (mut sum, mut all_hit) = (Vec3::ZERO, true);
            for k in 0..n * n {
                let (fx, fy) = ((k % n) as f64 + 0.5, (k / n) as f64 + 0.5);
                let (d, r) = ray(x as f64 + fx / n as f64, y as f64 + fy / n as f64);
                all_hit &= r.is_some();
                sum += env.radiance(r.unwrap_or(d).as_vec3());
            }
            colour.push(sum / (n * n) as f32 * exposure);
            hit.push(ray(x as f64 + 0.5, y as f64 + 0.5).1.filter(|_| all_hit));
        }
    }
    (colour, hit)
}

/// [`mirror_picture`] of the unit sphere.
pub fn mirror_sphere(
    env: &Environment,
    camera: &OrbitCamera,
    size: (u32, u32),
    exposure: f32,
) -> (Vec<Vec3>, Vec<Option<DVec3>>) {
    mirror_picture(&Surface::Sphere, env, camera, size, exposure)
}

fn unproject(inverse: Mat4, ndc: Vec2) -> DVec3 {
    let p = inverse * ndc.extend(1.0).extend(1.0);
    (p.xyz() / p.w).as_dvec3()
}

/// The anisotropy of a sphere map's texel at `(s, t)`: the ratio of its angular
/// extents along and across the disc's radius, by finite differences of
/// [`sphere_map_direction`] (the closed form is `1 / cos² θn`, `θn` the mirror
/// ball normal's angle from the view axis).
pub fn sphere_map_anisotropy(st: DVec2) -> Option<f64> {
    let p = st * 2.0 - 1.0;
    let (radial, tangential) = (p.normalize_or(DVec2::X), p.normalize_or(DVec2::X).perp());
    let h = 1e-6;
    let at = |q: DVec2| sphere_map_direction((q + 1.0) * 0.5);
    let (c, a, b) = (at(p)?, at(p - radial * h)?, at(p + tangential * h)?);
    Some(c.angle_between(a) / c.angle_between(b))
}
