//! Probes: what a side's code produces on fixed inputs, run in the grading worker
//! process; [`super::grade`] compares the records.

use super::height::{self, Waves};
use super::{bake, meshes, Border, Convention, HeightField, HeightParams, Kernel, Tasks};
use crate::cpu::{Bvh, Hit};
use crate::grading::{Failure, Record};
use crate::labs::catch;
use crate::labs::normal_mapping as nm;
use crate::rng::Rng;
use crate::Context;
use glam::{Vec2, Vec3, Vec4};
use std::path::Path;

pub const BORDERS: [Border; 2] = [Border::Wrap, Border::Clamp];
pub const KERNELS: [Kernel; 2] = [Kernel::Central, Kernel::Sobel];

/// Every probe of the lab, in grading order.
pub fn names() -> Vec<String> {
    let mut v: Vec<String> = [
        "height_at",
        "gradient.central",
        "gradient.sobel",
        "tangent_normal",
        "normal_map.waves",
        "normal_map.brick",
        "rasterize_uv",
        "cast",
        "hit_normal",
        "to_tangent_space",
        "dilate",
    ]
    .map(String::from)
    .to_vec();
    for p in meshes::PAIRS {
        v.push(format!("bake.{p}"));
    }
    v.push("render.bumpy_sphere".into());
    v
}

pub fn needs_gl(probe: &str) -> bool {
    probe.starts_with("render.")
}

/// A small field of random heights, odd sizes so that wrap and clamp differ everywhere.
pub fn random_field(w: usize, h: usize, seed: u64) -> HeightField {
    let mut rng = Rng::new(seed);
    HeightField {
        width: w,
        height: h,
        data: (0..w * h).map(|_| rng.f32()).collect(),
    }
}

/// Texels asked of `height_at`: inside, just outside, and several sizes away.
pub fn height_at_cases() -> Vec<(i64, i64)> {
    let mut rng = Rng::new(21);
    let mut v: Vec<(i64, i64)> = (0..300)
        .map(|_| (rng.below(41) as i64 - 20, rng.below(31) as i64 - 15))
        .collect();
    v.extend([(0, 0), (-1, -1), (7, 5), (6, 4), (-7, -5), (-8, 0), (0, -6)]);
    v
}

/// The fields the gradient probes run on: an analytic wave and random noise.
pub fn gradient_fields() -> [HeightField; 2] {
    [waves().field(), random_field(13, 9, 22)]
}

pub fn waves() -> Waves {
    Waves {
        width: 64,
        height: 48,
        fx: 3.0,
        fy: 2.0,
    }
}

/// `(gradient, strength, convention)` inputs of task 1c.
pub fn tangent_normal_cases() -> Vec<(Vec2, f32, Convention)> {
    let mut rng = Rng::new(23);
    let mut v: Vec<_> = (0..300)
        .map(|i| {
            let c = if i % 2 == 0 {
                Convention::OpenGl
            } else {
                Convention::DirectX
            };
            (rng.vec2(-0.5, 0.5), rng.range(0.0, 20.0), c)
        })
        .collect();
    v.push((Vec2::ZERO, 5.0, Convention::OpenGl));
    v.push((Vec2::new(1e3, -1e3), 1e3, Convention::DirectX)); // a cliff
    v.push((Vec2::new(0.3, 0.2), 0.0, Convention::DirectX)); // no relief
    v
}

/// The parameters of the whole-map probes, one per wave map.
pub fn map_params() -> Vec<HeightParams> {
    let mut v = vec![];
    for kernel in KERNELS {
        for border in BORDERS {
            for convention in [Convention::OpenGl, Convention::DirectX] {
                v.push(HeightParams {
                    kernel,
                    border,
                    strength: 6.0,
                    convention,
                });
            }
        }
    }
    v
}

/// UV triangles for a 32×24 map: random ones in both windings, and edge cases.
pub fn raster_cases() -> Vec<[Vec2; 3]> {
    let mut rng = Rng::new(24);
    let mut v: Vec<[Vec2; 3]> = (0..60)
        .map(|_| {
            [
                rng.vec2(-0.1, 1.1),
                rng.vec2(-0.1, 1.1),
                rng.vec2(-0.1, 1.1),
            ]
        })
        .collect();
    let (a, b, c) = (
        Vec2::new(0.1, 0.1),
        Vec2::new(0.9, 0.2),
        Vec2::new(0.4, 0.8),
    );
    v.push([a, b, c]);
    v.push([a, c, b]); // the other winding
    v.push([a, b, (a + b) * 0.5]); // no area
    v.push([Vec2::splat(0.5); 3]);
    // Edges through texel centres: x = 4.5/32, y = 2.5/24.
    v.push([
        Vec2::new(4.5 / 32.0, 2.5 / 24.0),
        Vec2::new(20.5 / 32.0, 2.5 / 24.0),
        Vec2::new(4.5 / 32.0, 18.5 / 24.0),
    ]);
    v.push([
        Vec2::new(0.50, 0.50),
        Vec2::new(0.51, 0.50),
        Vec2::new(0.50, 0.51),
    ]); // tiny
    v.push([
        Vec2::new(2.0, 2.0),
        Vec2::new(3.0, 2.0),
        Vec2::new(2.0, 3.0),
    ]); // outside
    v
}

pub const RASTER_SIZE: (u32, u32) = (32, 24);

/// The high-poly of the ray probes: the bumpy sphere, coarse (fast to build).
pub fn ray_mesh() -> MeshAndBvh {
    let mesh = meshes::BumpySphere::default().mesh(64, 32);
    let bvh = Bvh::new(&mesh);
    MeshAndBvh { mesh, bvh }
}

pub struct MeshAndBvh {
    pub mesh: crate::geometry::MeshData,
    pub bvh: Bvh,
}

/// `(p, n, cage)`: points inside, outside and on the sphere of radius 1 with
/// normals in and out, cages from none to ample.
pub fn cast_cases() -> Vec<(Vec3, Vec3, f32)> {
    let mut rng = Rng::new(25);
    let mut v: Vec<_> = (0..300)
        .map(|i| {
            let d = rng.unit();
            let r = rng.range(0.85, 1.15);
            let n = match i % 3 {
                0 => d,
                1 => -d,
                _ => (d + rng.vec3(-0.3, 0.3)).normalize(),
            };
            (d * r, n, [0.02, 0.1, 0.3][i % 3])
        })
        .collect();
    v.push((Vec3::ZERO, Vec3::X, 0.5)); // the cage reaches nothing
    v.push((Vec3::new(0.0, 0.0, 3.0), Vec3::Z, 0.5)); // far outside
    v.push((Vec3::new(0.0, 0.0, 1.0), Vec3::Z, 0.0)); // no cage
    v
}

/// `(n_obj, normal, tangent)` inputs of task 2d, as interpolation leaves them.
pub fn tangent_space_cases() -> Vec<(Vec3, Vec3, Vec4)> {
    let mut rng = Rng::new(26);
    (0..300)
        .map(|i| {
            let n = rng.unit();
            let t =
                (rng.unit() - n * 0.8 * n.dot(rng.unit())).normalize_or(n.any_orthonormal_vector());
            let m = if i % 2 == 0 { 1.0 } else { -1.0 };
            let n_obj = (n + rng.vec3(-0.6, 0.6)).normalize();
            (
                n_obj,
                n * rng.range(0.7, 1.3),
                (t * rng.range(0.7, 1.3)).extend(m),
            )
        })
        .collect()
}

/// A 48×32 map: three covered discs with random unit normals, the rest empty.
pub fn dilate_case() -> (Vec<Vec3>, Vec<bool>, usize) {
    let (w, h) = (48usize, 32usize);
    let mut rng = Rng::new(27);
    let discs = [(10.0, 10.0, 6.0), (30.0, 20.0, 8.0), (44.0, 4.0, 3.0)];
    let mut map = vec![Vec3::ZERO; w * h];
    let mut covered = vec![false; w * h];
    for y in 0..h {
        for x in 0..w {
            if discs
                .iter()
                .any(|(cx, cy, r)| (x as f32 - cx).powi(2) + (y as f32 - cy).powi(2) <= r * r)
            {
                map[y * w + x] = rng.unit();
                covered[y * w + x] = true;
            }
        }
    }
    (map, covered, w)
}

pub const DILATE_PASSES: u32 = 3;

/// The bake settings of the bake probes: small maps, so that grading stays quick.
pub fn bake_settings(pair: &meshes::Pair) -> bake::BakeSettings {
    bake::BakeSettings {
        width: 256,
        height: 128,
        cage: pair.cage,
        dilation: 2,
        threads: 2,
    }
}

/// The low-poly of a pair with the normal_mapping lab's tangents (the solution's).
pub fn with_tangents(
    mut low: crate::geometry::MeshData,
    frames: &dyn nm::Tasks,
) -> crate::geometry::MeshData {
    low.tangents = Some(nm::tangents::build(frames, &low).tangents);
    low
}

fn flat3(v: impl IntoIterator<Item = Vec3>) -> Vec<f32> {
    v.into_iter().flat_map(|x| x.to_array()).collect()
}

fn hit_record(h: Option<Hit>) -> [f32; 4] {
    match h {
        Some(h) => [1.0, h.triangle as f32, h.u, h.v],
        None => [0.0; 4],
    }
}

/// Runs `probe` with `side`'s tasks; `frames` builds the low-poly tangents.
/// Images are written into `dir`.
pub fn run(
    probe: &str,
    side: &dyn Tasks,
    frames: &dyn nm::Tasks,
    gl: Option<&Context>,
    dir: &Path,
) -> Result<Record, Failure> {
    let mut r = Record::on(gl);
    match probe {
        "height_at" => {
            let f = random_field(7, 5, 20);
            let out = catch(|| {
                BORDERS
                    .iter()
                    .flat_map(|&b| height_at_cases().into_iter().map(move |(x, y)| (x, y, b)))
                    .map(|(x, y, b)| side.height_at(&f, x, y, b))
                    .collect()
            })?;
            r.put("heights", out);
        }
        "gradient.central" | "gradient.sobel" => {
            let kernel = if probe.ends_with("central") {
                Kernel::Central
            } else {
                Kernel::Sobel
            };
            let out = catch(|| {
                let mut v = vec![];
                for f in gradient_fields() {
                    for border in BORDERS {
                        for y in 0..f.height {
                            for x in 0..f.width {
                                v.extend(side.gradient(&f, x, y, kernel, border).to_array());
                            }
                        }
                    }
                }
                v
            })?;
            r.put("gradients", out);
        }
        "tangent_normal" => {
            let out = catch(|| {
                flat3(
                    tangent_normal_cases()
                        .into_iter()
                        .map(|(g, s, c)| side.tangent_normal(g, s, c)),
                )
            })?;
            r.put("normals", out);
        }
        "normal_map.waves" => {
            let f = waves().field();
            let mut v = vec![];
            for p in map_params() {
                v.extend(flat3(height::normal_map(side, &f, &p, 2)?));
            }
            r.put("normals", v);
        }
        "normal_map.brick" => {
            let loaded = height::load(&crate::assets::asset("textures/brick.png"))
                .map_err(|e| Failure::Error(e.0))?;
            let f = &loaded.field;
            let n = height::normal_map(side, f, &HeightParams::default(), 2)?;
            let img = height::to_rgba8(&n, f.width, f.height);
            r.put_image(dir, "image", image::imageops::flip_vertical(&img))?;
            r.put("normals", flat3(n));
        }
        "rasterize_uv" => {
            let (w, h) = RASTER_SIZE;
            let out = catch(|| {
                let mut v = vec![];
                for uv in raster_cases() {
                    let mut texels = side.rasterize_uv(uv, w, h);
                    texels.sort_by_key(|t| (t.1, t.0));
                    v.push(texels.len() as f32);
                    for (x, y, wt) in texels {
                        v.extend([x as f32, y as f32, wt.x, wt.y, wt.z]);
                    }
                }
                v
            })?;
            r.put("texels", out);
        }
        "cast" => {
            let m = ray_mesh();
            let out = catch(|| {
                cast_cases()
                    .into_iter()
                    .flat_map(|(p, n, cage)| hit_record(side.cast(&m.bvh, p, n, cage)))
                    .collect()
            })?;
            r.put("hits", out);
        }
        "hit_normal" => {
            let m = ray_mesh();
            let hits = hit_normal_cases(&m);
            let out = catch(|| flat3(hits.iter().map(|h| side.hit_normal(&m.mesh, h))))?;
            r.put("normals", out);
        }
        "to_tangent_space" => {
            let out = catch(|| {
                flat3(
                    tangent_space_cases()
                        .into_iter()
                        .map(|(o, n, t)| side.to_tangent_space(o, n, t)),
                )
            })?;
            r.put("normals", out);
        }
        "dilate" => {
            let (mut map, mut covered, w) = dilate_case();
            catch(|| side.dilate(&mut map, &mut covered, w, DILATE_PASSES))?;
            r.put("map", flat3(map));
            r.put("covered", covered.iter().map(|&c| c as u8 as f32).collect());
        }
        "render.bumpy_sphere" => {
            let gl = gl.ok_or_else(|| Failure::Error(format!("{probe} needs GL")))?;
            let (baked, low) = bake_pair("bumpy_sphere", side, frames)?;
            let high = meshes::pair("bumpy_sphere")
                .map_err(|e| Failure::Error(e.0))?
                .high;
            for (key, img) in [
                ("image", super::render::baked(gl, frames, &low, &baked)?),
                (
                    "high",
                    super::render::render_mesh(gl, frames, &high, None, super::render::IMAGE_SIZE)?,
                ),
            ] {
                r.put_image(dir, key, img)?;
            }
        }
        _ => {
            let Some(("bake", pair)) = probe.split_once('.') else {
                return Err(Failure::Error(format!("no probe `{probe}`")));
            };
            let (baked, _) = bake_pair(pair, side, frames)?;
            let img = height::to_rgba8(&baked.tangent, baked.width, baked.height);
            r.put_image(dir, "image", image::imageops::flip_vertical(&img))?;
            r.put("object", flat3(baked.object));
            r.put("tangent", flat3(baked.tangent));
            r.put(
                "covered",
                baked.covered.iter().map(|&c| c as u8 as f32).collect(),
            );
            if pair == "bumpy_sphere" {
                let cage = meshes::pair(pair).map_err(|e| Failure::Error(e.0))?.cage;
                r.put("truth", super::grade::truth(&baked.rays, cage as f64));
            }
            r.put("misses", vec![baked.misses as f32]);
            r.put("overlaps", vec![baked.overlaps as f32]);
        }
    }
    Ok(r)
}

/// Bakes one of [`meshes::PAIRS`] at the probes' settings; also returns the low-poly.
pub fn bake_pair(
    pair: &str,
    side: &dyn Tasks,
    frames: &dyn nm::Tasks,
) -> Result<(bake::Baked, crate::geometry::MeshData), Failure> {
    let p = meshes::pair(pair).map_err(|e| Failure::Error(e.0))?;
    let low = with_tangents(p.low.clone(), frames);
    let bvh = Bvh::new(&p.high);
    let baked = bake::bake(side, &low, &p.high, &bvh, &bake_settings(&p), None)?;
    Ok((baked, low))
}

/// Hits on the ray mesh, found by the BVH (not by the student's cast).
pub fn hit_normal_cases(m: &MeshAndBvh) -> Vec<Hit> {
    let mut rng = Rng::new(28);
    (0..300)
        .filter_map(|_| {
            let d = rng.unit();
            m.bvh.intersect(d * 2.0, -d, 2.0)
        })
        .collect()
}
