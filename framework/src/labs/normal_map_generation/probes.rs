//! Probes: what a side's code produces on fixed inputs, run in the grading worker
//! process; [`super::grade`] compares the records.

use super::cases::{
    cast_cases, dilate_case, gradient_fields, height_at_cases, hit_normal_cases, map_params,
    random_field, raster_cases, ray_mesh, tangent_normal_cases, tangent_space_cases, waves,
    BORDERS, DILATE_PASSES, KERNELS, RASTER_SIZE,
};
#[cfg(feature = "truth")]
use super::expect;
use super::height::{self};
use super::{bake, grade, meshes, HeightParams};
use super::{NormalMapGeneration, Tasks};
use crate::cpu::{Bvh, Hit};
use crate::grading::catch;
use crate::grading::{flat, Failure, Record};
use crate::lab::{test, Probe, Run, Verdict};
use crate::labs::normal_mapping as nm;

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
    low.tangents = Some(crate::tangent_space::frames::build(frames, &low).tangents);
    low
}

fn hit_record(h: Option<Hit>) -> [f32; 4] {
    match h {
        Some(h) => [1.0, h.triangle as f32, h.u, h.v],
        None => [0.0; 4],
    }
}

/// What a normal map from heights runs: tasks 1a to 1c (and 1d, given).
pub const HEIGHT_TASKS: [&str; 4] = ["height_at", "gradient", "tangent_normal", "normal_rows"];

/// What a bake runs: tasks 2a to 3.
pub const BAKE_TASKS: [&str; 5] = [
    "rasterize_uv",
    "cast",
    "hit_normal",
    "to_tangent_space",
    "dilate",
];

/// Every probe of the lab, in grading order.
pub fn all<'a>(lab: &'a NormalMapGeneration<'a>) -> Vec<Probe<'a>> {
    let (tasks, frames) = (&lab.tasks, lab.frames);
    let mut v = vec![Probe::cpu("height_at", &["height_at"])
        .test("height.border", 1.0)
        .values("heights", |r| {
            let (side, f) = (&r.code(tasks), random_field(7, 5, 20));
            Ok(BORDERS
                .iter()
                .flat_map(|&b| height_at_cases().into_iter().map(move |(x, y)| (x, y, b)))
                .map(|(x, y, b)| side.height_at(&f, x, y, b))
                .collect())
        })
        .expects("heights", truth!(expect::heights))
        .check(|c| grade::height_at(c.reference, c.student))];
    for (kernel, name) in KERNELS.into_iter().zip(["central", "sobel"]) {
        v.push(
            Probe::cpu(format!("gradient.{name}"), &["gradient"])
                .test(&format!("height.gradient.{name}"), 2.0)
                .values("gradients", move |r| {
                    let code = r.code(tasks);
                    let mut v = vec![];
                    for f in gradient_fields() {
                        for border in BORDERS {
                            for y in 0..f.height as i64 {
                                for x in 0..f.width as i64 {
                                    let at = |dx, dy| code.height_at(&f, x + dx, y + dy, border);
                                    v.extend(code.gradient(&at, kernel).to_array());
                                }
                            }
                        }
                    }
                    Ok(v)
                })
                .expects("wave", truth!(move || expect::wave_gradients(kernel)))
                .check(move |c| grade::gradient(c.reference, c.student, kernel)),
        );
    }
    v.extend([
        Probe::cpu("tangent_normal", &["tangent_normal"])
            .test("height.tangent_normal", 1.0)
            .computes_each("normals", tasks, tangent_normal_cases, |side, (g, s, c)| {
                side.tangent_normal(g, s, c)
            })
            .expects("normals", truth!(|| expect::tangent_normals(false)))
            .expects("slip.swapped", truth!(|| expect::tangent_normals(true)))
            .check(|c| grade::tangent_normal(c.reference, c.student)),
        Probe::cpu("normal_map.waves", &HEIGHT_TASKS)
            .test("height.normal_map.waves", 1.0)
            .values("normals", |r| {
                let f = waves().field();
                let mut v = vec![];
                for p in map_params() {
                    v.extend(flat(height::normal_map(&r.code(tasks), &f, &p, 2)?));
                }
                Ok(v)
            })
            .expects("normals", truth!(expect::wave_normals))
            .check(|c| grade::normal_map_waves(c.reference, c.student)),
        Probe::cpu("normal_map.brick", &HEIGHT_TASKS)
            .test("height.normal_map.brick", 1.0)
            .run(|r| {
                let loaded = height::load(&crate::assets::asset("textures/brick.png"))?;
                let f = &loaded.field;
                let n = height::normal_map(&r.code(tasks), f, &HeightParams::default(), 2)?;
                let img = height::to_rgba8(&n, f.width, f.height);
                let mut rec = r.record();
                rec.put_image(r.dir, "image", image::imageops::flip_vertical(&img))?;
                rec.put("normals", flat(n));
                Ok(rec)
            })
            .check(|c| grade::normal_map_brick(c.reference, c.student, c.out)),
        Probe::cpu("rasterize_uv", &["rasterize_uv"])
            .test("bake.rasterize_uv", 2.0)
            .values("texels", |r| {
                let (side, (w, h)) = (&r.code(tasks), RASTER_SIZE);
                Ok({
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
                })
            })
            .expects("texels", truth!(expect::raster))
            .check(|c| grade::rasterize_uv(c.reference, c.student)),
        Probe::cpu("cast", &["cast"])
            .test("bake.cast", 2.0)
            .values("hits", |r| {
                let (side, m) = (&r.code(tasks), ray_mesh());
                Ok(cast_cases()
                    .into_iter()
                    .flat_map(|(p, n, cage)| hit_record(side.cast(&m.bvh, p, n, cage)))
                    .collect())
            })
            .expects("hits", truth!(expect::casts))
            .check(|c| grade::cast(c.reference, c.student)),
        Probe::cpu("hit_normal", &["hit_normal"])
            .test("bake.hit_normal", 1.0)
            .values("normals", |r| {
                let (side, m) = (&r.code(tasks), ray_mesh());
                let hits = hit_normal_cases(&m);
                Ok(flat(hits.iter().map(|h| side.hit_normal(&m.mesh, h))))
            })
            .expects("normals", truth!(expect::hit_normals))
            .check(|c| grade::hit_normal(c.reference, c.student)),
        Probe::cpu("to_tangent_space", &["to_tangent_space"])
            .test("bake.to_tangent_space", 1.0)
            .computes_each("normals", tasks, tangent_space_cases, |side, (o, n, t)| {
                side.to_tangent_space(o, n, t)
            })
            .expects("normals", truth!(|| expect::tangent_space(true, true)))
            .expects(
                "slip.handedness",
                truth!(|| expect::tangent_space(true, false)),
            )
            .expects(
                "slip.renormalise",
                truth!(|| expect::tangent_space(false, true)),
            )
            .check(|c| grade::to_tangent_space(c.reference, c.student)),
        Probe::cpu("dilate", &["dilate"])
            .test("bake.dilate", 2.0)
            .run(|r| {
                let (mut map, mut covered, w) = dilate_case();
                let code = r.code(tasks);
                catch(|| code.dilate(&mut map, &mut covered, w, DILATE_PASSES))?;
                let mut rec = r.record();
                rec.put("map", flat(map));
                rec.put("covered", covered.iter().map(|&c| c as u8 as f32).collect());
                Ok(rec)
            })
            .expects("map", truth!(expect::dilated_map))
            .expects("covered", truth!(expect::dilated_coverage))
            .check(|c| grade::dilate(c.reference, c.student)),
    ]);
    for pair in meshes::PAIRS {
        v.push(
            Probe::cpu(format!("bake.{pair}"), &BAKE_TASKS)
                .test(&format!("bake.end_to_end.{pair}"), 2.0)
                .run(move |r| bake_probe(r, &r.code(tasks), frames, pair))
                .check(move |c| grade::bake(pair, c.reference, c.student, c.out)),
        );
    }
    let render_tests =
        ["against_solution", "against_high_poly"].map(|t| test(&format!("bake.render.{t}"), 1.0));
    let [solution_test, high_poly_test] = render_tests.clone().map(|t| t.0);
    v.push(
        Probe::gl("render.bumpy_sphere", &BAKE_TASKS)
            .tests(render_tests.to_vec())
            .run(move |r| {
                let gl = r.gl()?;
                let (baked, low) = bake_pair("bumpy_sphere", &r.code(tasks), frames)?;
                let high = meshes::pair("bumpy_sphere")?.high;
                let mut rec = r.record();
                for (key, img) in [
                    ("image", super::render::baked(gl, &low, &baked)?),
                    (
                        "high",
                        super::render::render_mesh(gl, &high, None, super::render::IMAGE_SIZE)?,
                    ),
                ] {
                    rec.put_image(r.dir, key, img)?;
                }
                Ok(rec)
            })
            .verdicts(move |c| {
                vec![
                    Verdict::of(
                        solution_test.clone(),
                        crate::grading::image_test(
                            "render_bumpy_sphere",
                            c.reference,
                            c.student,
                            c.out,
                            crate::grading::SOLUTION_FLIP_MAX,
                        ),
                    ),
                    Verdict::of(
                        high_poly_test.clone(),
                        grade::against_high_poly(c.reference, c.student, c.out),
                    ),
                ]
            }),
    );
    v
}

/// One pair baked end to end: the maps, their coverage, and on the bumpy sphere
/// the analytic normals along the texels' rays.
fn bake_probe(
    r: &Run,
    side: &dyn Tasks,
    frames: &dyn nm::Tasks,
    pair: &str,
) -> Result<Record, Failure> {
    let (baked, _) = bake_pair(pair, side, frames)?;
    let mut rec = r.record();
    let img = height::to_rgba8(&baked.tangent, baked.width, baked.height);
    rec.put_image(r.dir, "image", image::imageops::flip_vertical(&img))?;
    rec.put("object", flat(baked.object));
    rec.put("tangent", flat(baked.tangent));
    rec.put(
        "covered",
        baked.covered.iter().map(|&c| c as u8 as f32).collect(),
    );
    // The check reads the analytic normals from the reference's record only.
    #[cfg(feature = "truth")]
    if pair == "bumpy_sphere" && r.side == crate::lab::Side::Solution {
        let cage = meshes::pair(pair)?.cage;
        rec.put("truth", super::truth::truth(&baked.rays, cage as f64));
    }
    rec.put("misses", vec![baked.misses as f32]);
    rec.put("overlaps", vec![baked.overlaps as f32]);
    Ok(rec)
}

/// Bakes one of [`meshes::PAIRS`] at the probes' settings; also returns the low-poly.
pub fn bake_pair(
    pair: &str,
    side: &dyn Tasks,
    frames: &dyn nm::Tasks,
) -> Result<(bake::Baked, crate::geometry::MeshData), Failure> {
    let p = meshes::pair(pair)?;
    let low = with_tangents(p.low.clone(), frames);
    let bvh = Bvh::new(&p.high);
    let baked = bake::bake(side, &low, &p.high, &bvh, &bake_settings(&p), None)?;
    Ok((baked, low))
}
