//! The exact intersection of a ray with a height field's bilinear surface: the
//! ground truth that parallax, relief and displacement mapping approximate.
//!
//! The surface lives in texture space: `(u, v)` in texture units (the field repeats),
//! `z = scale · (h(u, v) - 1)`, so the tops (`h = 1`) lie on the plane `z = 0` and the
//! deepest points (`h = 0`) at `z = -scale`. Heights are interpolated bilinearly between
//! texel centres, so within one lattice cell the height along a ray is a quadratic in
//! `t` and each cell's intersection is the root of a quadratic: no step size, no
//! tolerance. Cells are walked in ray order (Amanatides & Woo 1987, "A Fast Voxel
//! Traversal Algorithm for Ray Tracing").

use glam::{DVec2, DVec3};

/// Heights in `[0, 1]` on a `width × height` lattice, rows from `v = 0` upwards,
/// repeating in both directions.
#[derive(Debug, Clone)]
pub struct HeightSurface {
    pub width: usize,
    pub height: usize,
    pub heights: Vec<f64>,
    /// The depth of `h = 0` below the plane `z = 0`, in texture units.
    pub scale: f64,
}

/// Where a ray meets the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceHit {
    pub t: f64,
    /// Texture coordinates of the hit (not wrapped).
    pub uv: DVec2,
    pub z: f64,
    /// The unit normal of the bilinear patch, in `(u, v, z)` space.
    pub normal: DVec3,
}

impl HeightSurface {
    fn texel(&self, i: i64, j: i64) -> f64 {
        let (w, h) = (self.width as i64, self.height as i64);
        self.heights[(j.rem_euclid(h) * w + i.rem_euclid(w)) as usize]
    }

    /// The bilinear height at `(u, v)`, and its gradient in texture units.
    pub fn sample(&self, uv: DVec2) -> (f64, DVec2) {
        let x = uv.x * self.width as f64 - 0.5;
        let y = uv.y * self.height as f64 - 0.5;
        let (i, j) = (x.floor(), y.floor());
        let (fx, fy) = (x - i, y - j);
        let (i, j) = (i as i64, j as i64);
        let (a, b, c, d) = (
            self.texel(i, j),
            self.texel(i + 1, j),
            self.texel(i, j + 1),
            self.texel(i + 1, j + 1),
        );
        let h = a + (b - a) * fx + (c - a) * fy + (a - b - c + d) * fx * fy;
        let dx = (b - a) + (a - b - c + d) * fy;
        let dy = (c - a) + (a - b - c + d) * fx;
        (
            h,
            DVec2::new(dx * self.width as f64, dy * self.height as f64),
        )
    }

    /// The surface's `z` at `(u, v)`.
    pub fn z(&self, uv: DVec2) -> f64 {
        self.scale * (self.sample(uv).0 - 1.0)
    }

    fn hit_at(&self, origin: DVec3, dir: DVec3, t: f64) -> SurfaceHit {
        let p = origin + t * dir;
        let (_, g) = self.sample(p.truncate());
        SurfaceHit {
            t,
            uv: p.truncate(),
            z: self.z(p.truncate()),
            normal: DVec3::new(-self.scale * g.x, -self.scale * g.y, 1.0).normalize(),
        }
    }

    /// The first point at `t >= 0` where the ray `origin + t dir` is on or under the
    /// surface, or `None` if it leaves the slab `[-scale, 0]` without meeting it.
    pub fn intersect(&self, origin: DVec3, dir: DVec3) -> Option<SurfaceHit> {
        if origin.z <= self.z(origin.truncate()) {
            return Some(self.hit_at(origin, dir, 0.0));
        }
        // The slab: rays meet the surface only for z in [-scale, 0].
        let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
        for bound in [0.0, -self.scale] {
            if dir.z == 0.0 {
                continue;
            }
            let t = (bound - origin.z) / dir.z;
            if (dir.z < 0.0) == (bound == 0.0) {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
        if dir.z == 0.0 && (origin.z > 0.0 || origin.z < -self.scale) {
            return None;
        }
        if t0 > t1 {
            return None;
        }
        if origin.z + t0 * dir.z <= self.z((origin + t0 * dir).truncate()) {
            return Some(self.hit_at(origin, dir, t0));
        }
        // Lattice coordinates: texel centre i at x = i.
        let (w, h) = (self.width as f64, self.height as f64);
        let lat = |t: f64| {
            DVec2::new(
                (origin.x + t * dir.x) * w - 0.5,
                (origin.y + t * dir.y) * h - 0.5,
            )
        };
        let d = DVec2::new(dir.x * w, dir.y * h);
        let start = lat(t0);
        let mut cell = start.floor();
        let step = d.signum();
        let next = |c: f64, s: f64| if s > 0.0 { c + 1.0 } else { c };
        let t_to = |axis: usize, cell: DVec2| {
            if d[axis] == 0.0 {
                f64::INFINITY
            } else {
                t0 + (next(cell[axis], step[axis]) - start[axis]) / d[axis]
            }
        };
        let mut t_enter = t0;
        loop {
            let t_exit = t_to(0, cell).min(t_to(1, cell)).min(t1);
            if let Some(t) = self.cell_root(origin, dir, cell, t_enter, t_exit) {
                return Some(self.hit_at(origin, dir, t));
            }
            if t_exit >= t1 {
                return None;
            }
            if t_to(0, cell) <= t_to(1, cell) {
                cell.x += step.x;
            } else {
                cell.y += step.y;
            }
            t_enter = t_exit;
        }
    }

    /// The smallest `t` in `[ta, tb]` where the ray meets the cell's bilinear patch.
    fn cell_root(&self, o: DVec3, dir: DVec3, cell: DVec2, ta: f64, tb: f64) -> Option<f64> {
        let (i, j) = (cell.x as i64, cell.y as i64);
        let (a, b, c, d) = (
            self.texel(i, j),
            self.texel(i + 1, j),
            self.texel(i, j + 1),
            self.texel(i + 1, j + 1),
        );
        let (w, h) = (self.width as f64, self.height as f64);
        // fx = px + qx t, fy = py + qy t within the cell.
        let (px, qx) = (o.x * w - 0.5 - cell.x, dir.x * w);
        let (py, qy) = (o.y * h - 0.5 - cell.y, dir.y * h);
        let (k1, k2, k3) = (b - a, c - a, a - b - c + d);
        // f(t) = o.z + t dir.z - scale (a + k1 fx + k2 fy + k3 fx fy - 1) = A t² + B t + C
        let s = self.scale;
        let qa = -s * k3 * qx * qy;
        let qb = dir.z - s * (k1 * qx + k2 * qy + k3 * (px * qy + py * qx));
        let qc = o.z - s * (a + k1 * px + k2 * py + k3 * px * py - 1.0);
        let f = |t: f64| (qa * t + qb) * t + qc;
        if f(ta) <= 0.0 {
            return Some(ta);
        }
        let roots = quadratic_roots(qa, qb, qc);
        roots
            .into_iter()
            .flatten()
            .filter(|t| *t >= ta && *t <= tb)
            .reduce(f64::min)
    }
}

/// Real roots of `a t² + b t + c`, without cancellation (the larger-magnitude root
/// from the formula, the other from the product of the roots).
fn quadratic_roots(a: f64, b: f64, c: f64) -> [Option<f64>; 2] {
    if a.abs() < 1e-300 {
        return [(b != 0.0).then(|| -c / b), None];
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return [None, None];
    }
    let sign = if b >= 0.0 { 1.0 } else { -1.0 };
    let q = -0.5 * (b + sign * disc.sqrt());
    let r1 = q / a;
    let r2 = if q != 0.0 { c / q } else { r1 };
    [Some(r1), Some(r2)]
}
