//! The mesh pairs baked in this lab: a bumpy sphere whose true normals are known
//! in closed form (the ground truth), and the Stanford bunny onto a coarse blob.

use crate::cpu::Bvh;
use crate::geometry::{self, MeshData};
use glam::{DVec3, Vec3};

/// The sphere `r(d) = 1 + a sin(k dx) sin(k dy) sin(k dz)` over unit directions `d`.
#[derive(Debug, Clone, Copy)]
pub struct BumpySphere {
    pub amplitude: f64,
    pub frequency: f64,
}

impl Default for BumpySphere {
    fn default() -> Self {
        Self {
            amplitude: 0.03,
            frequency: 10.0,
        }
    }
}

impl BumpySphere {
    pub fn radius(&self, d: DVec3) -> f64 {
        let k = self.frequency;
        1.0 + self.amplitude * (k * d.x).sin() * (k * d.y).sin() * (k * d.z).sin()
    }

    /// The true unit normal at the surface point in direction `d`: for
    /// `S(d) = r(d) d`, `n ∝ r d - ∇s r`, with `∇s r` the gradient of `r` along the
    /// unit sphere (the gradient of its extension minus the radial part).
    pub fn normal(&self, d: DVec3) -> DVec3 {
        let d = d.normalize();
        let (k, a) = (self.frequency, self.amplitude);
        let (s, c) = (
            DVec3::new((k * d.x).sin(), (k * d.y).sin(), (k * d.z).sin()),
            DVec3::new((k * d.x).cos(), (k * d.y).cos(), (k * d.z).cos()),
        );
        let grad = a * k * DVec3::new(c.x * s.y * s.z, s.x * c.y * s.z, s.x * s.y * c.z);
        let tangential = grad - grad.dot(d) * d;
        (self.radius(d) * d - tangential).normalize()
    }

    /// The high-poly: the UV sphere's grid displaced, with the true normals as
    /// vertex normals.
    pub fn mesh(&self, slices: u32, stacks: u32) -> MeshData {
        geometry::radial_sphere(slices, stacks, |d| {
            let d = d.as_dvec3();
            ((self.radius(d) * d).as_vec3(), self.normal(d).as_vec3())
        })
    }

    /// Where the ray `p + t n` (`t` in `[-reach, reach]`) meets the true surface,
    /// by bisection on `|q| - r(q/|q|)`, or `None` if it does not change sign.
    pub fn hit(&self, p: Vec3, n: Vec3, reach: f64) -> Option<DVec3> {
        let (p, n) = (p.as_dvec3(), n.as_dvec3());
        let f = |t: f64| {
            let q = p + t * n;
            q.length() - self.radius(q.normalize())
        };
        let (mut lo, mut hi) = (-reach, reach);
        if f(lo).signum() == f(hi).signum() {
            return None;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if f(mid).signum() == f(lo).signum() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(p + 0.5 * (lo + hi) * n)
    }
}

/// A bake: the low-poly (UVs, no tangents yet), the high-poly, and the cage.
pub struct Pair {
    pub low: MeshData,
    pub high: MeshData,
    pub cage: f32,
    /// The UVs are an atlas of charts: a square map, clamped to its edge, and
    /// dilated far enough for the mip levels a render reads; otherwise a 2:1
    /// latitude-longitude layout that wraps round.
    pub atlas: bool,
}

impl Pair {
    /// The size of a map `width` texels wide: square for an atlas, 2:1 otherwise.
    pub fn map(&self, width: u32) -> (u32, u32) {
        (width, if self.atlas { width } else { width / 2 })
    }
}

/// The names of [`pair`] that are graded.
pub const PAIRS: [&str; 2] = ["bumpy_sphere", "bunny"];

/// The pair made by `labs bake`'s whole chain, shown but not graded: the
/// [`super::scan`] high-poly onto its own simplified, unwrapped low-poly.
pub const SCAN: &str = "scan";

/// How the scan's low-poly is made and baked: 1 % of its triangles, a 512² atlas,
/// and 64 rounds of dilation: mip levels 0 to 5 clean, since a 256² render reads up
/// to level 4.3 (trilinear: levels 4 and 5) on its steepest triangles.
pub const SCAN_CHAIN: super::chain::ChainSettings = super::chain::ChainSettings {
    triangles: 588,
    size: (512, 512),
    padding: 4,
    cage: super::chain::CageSize::Auto,
    dilation: 64,
    threads: 0,
};

/// The scan high-poly, unit-sized.
pub fn scan_high() -> crate::Result<MeshData> {
    let path = crate::assets::asset("meshes/bunny.obj");
    Ok(super::scan::scan(
        &geometry::load_obj(&path, false)?.fitted_unit(),
    ))
}

/// `bumpy_sphere`: a 64×32 UV sphere under the bumpy sphere at 500×250
/// (249,000 triangles; a resolution unrelated to the maps', so that texel centres
/// do not fall on its vertices); `bunny`: the Stanford bunny over a 48×24 blob fitted to it.
pub fn pair(name: &str) -> crate::Result<Pair> {
    match name {
        "bumpy_sphere" => Ok(Pair {
            low: geometry::uv_sphere(64, 32),
            high: BumpySphere::default().mesh(500, 250),
            cage: 0.1,
            atlas: false,
        }),
        "bunny" => {
            let path = crate::assets::asset("meshes/bunny.obj");
            let high = geometry::load_obj(&path, false)?.fitted_unit();
            Ok(Pair {
                low: blob(&high, 48, 24),
                high,
                cage: 0.25,
                atlas: false,
            })
        }
        SCAN => {
            let high = scan_high()?;
            let s = SCAN_CHAIN;
            let simplified = crate::geometry::remesh::simplify(&high, s.triangles)?;
            Ok(Pair {
                low: crate::geometry::remesh::unwrap(&simplified.mesh, s.size.0, s.padding, None)?,
                cage: s.cage.distance(&high, Some(simplified.error)),
                high,
                atlas: true,
            })
        }
        _ => Err(crate::err!(
            "no mesh pair `{name}`; the pairs are: {}, {SCAN}",
            PAIRS.join(", ")
        )),
    }
}

/// A UV sphere whose vertices are moved out to the outermost surface of `high`
/// seen from the origin (a star-shaped hull), with smooth normals: a low-poly
/// with UVs for any closed mesh around the origin.
fn blob(high: &MeshData, slices: u32, stacks: u32) -> MeshData {
    let bvh = Bvh::new(high);
    let mut m = geometry::radial_sphere(slices, stacks, |d| {
        let r = bvh.intersect(d * 4.0, -d, 4.0).map_or(0.5, |h| 4.0 - h.t);
        (d * r, d)
    });
    let flat: Vec<u32> = m.indices.iter().flatten().copied().collect();
    m.normals = geometry::smooth_normals(&m.positions, &flat);
    m
}
