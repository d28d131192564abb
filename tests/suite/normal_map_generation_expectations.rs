//! The solution of `normal_map_generation` against what is known independently of
//! it: the exact gradient of an analytic height field, the analytic normals of the
//! bumpy sphere, the mip levels a dilated map must keep clean; and every bad input
//! a user can give, answered by an error or a counted warning, never a panic.

use crate::common;

use framework::cpu::Bvh;
use framework::geometry::{self, MeshData};
use framework::glam::{DVec3, Vec2, Vec3};
use framework::labs::normal_map_generation::{
    bake, grade, height, meshes, probes, truth, Border, Convention, HeightField, HeightParams,
    Kernel,
};
use normal_map_generation_solution::Solution;
use normal_mapping_solution::Solution as Frames;

fn params(kernel: Kernel) -> HeightParams {
    HeightParams {
        kernel,
        border: Border::Wrap,
        strength: 4.0,
        convention: Convention::OpenGl,
    }
}

/// Worst angle (degrees) between the map's normals and the wave field's true ones.
fn worst_truncation(w: height::Waves, kernel: Kernel) -> f64 {
    let p = params(kernel);
    let n = height::normal_map(&Solution, &w.field(), &p, 2).unwrap();
    let mut worst = 0f64;
    for y in 0..w.height {
        for x in 0..w.width {
            let g = w.gradient(x, y) * p.strength as f64;
            let truth = DVec3::new(-g.x, -g.y, 1.0).normalize();
            let got = n[y * w.width + x].as_dvec3();
            // atan2, not acos: acos near 1 would turn the f32 normal's length
            // error (1e-7) into 0.03°.
            let angle = truth.cross(got).length().atan2(truth.dot(got));
            worst = worst.max(angle.to_degrees());
        }
    }
    worst
}

/// Central differences are second order: on a wave of `ω` radians per texel the
/// slope is `sin ω / ω` of the truth (Taylor: `1 - ω²/6`); Sobel's cross smoothing
/// `(1 + cos ω) / 2 ≈ 1 - ω²/4` keeps the order. At a fixed strength in texels the
/// slope itself falls with `ω`, so doubling the resolution divides the angle error
/// by about 2³ = 8 (less while the slope is steep: the angle is `atan` of it).
#[test]
fn nmg_height_gradients_are_second_order_accurate() {
    for kernel in [Kernel::Central, Kernel::Sobel] {
        let errors: Vec<f64> = [64, 128, 256]
            .iter()
            .map(|&s| {
                worst_truncation(
                    height::Waves {
                        width: s,
                        height: s,
                        fx: 3.0,
                        fy: 2.0,
                    },
                    kernel,
                )
            })
            .collect();
        eprintln!("{kernel:?}: worst angle error at 64², 128², 256²: {errors:?} degrees");
        // The bound: the slope off by ω²/6 (ω²/6 + ω²/4 for Sobel) of at most
        // s ω / 2, turning the normal by at most that much (in radians).
        let omega = std::f64::consts::TAU * 3.0 / 64.0;
        let rel = match kernel {
            Kernel::Central => omega * omega / 6.0,
            Kernel::Sobel => omega * omega * (1.0 / 6.0 + 1.0 / 4.0),
        };
        let bound = (rel * 4.0 * omega / 2.0).to_degrees();
        assert!(errors[0] <= bound, "{kernel:?}: {} > {bound}", errors[0]);
        for pair in errors.windows(2) {
            let ratio = pair[0] / pair[1];
            assert!(
                (5.0..9.0).contains(&ratio),
                "{kernel:?}: error ratio {ratio} per halving of ω, expected about 8"
            );
        }
    }
}

/// The bake of the bumpy sphere against its analytic normals: within the grader's
/// bounds, and converging as the high-poly is refined (the interpolation error of
/// flat triangles is O(h²)).
#[test]
fn nmg_bake_converges_to_the_analytic_normals() {
    let s = meshes::BumpySphere::default();
    let low = probes::with_tangents(geometry::uv_sphere(64, 32), &Frames);
    let mut means = vec![];
    // Resolutions unrelated to the map's, so that texel centres fall anywhere in
    // the high-poly's triangles (at 512×256 they would fall on its vertices,
    // where interpolation is exact).
    for (slices, stacks) in [(90, 45), (180, 90), (360, 180), (500, 250)] {
        let high = s.mesh(slices, stacks);
        let bvh = Bvh::new(&high);
        let settings = bake::BakeSettings {
            width: 256,
            height: 128,
            cage: 0.1,
            dilation: 0,
            threads: 2,
        };
        let b = bake::bake(&Solution, &low, &high, &bvh, &settings, None).unwrap();
        assert_eq!(
            b.misses, 0,
            "{slices}×{stacks}: every ray within the cage hits"
        );
        assert_eq!(b.overlaps, 0);
        let truth = truth::truth(&b.rays, 0.1);
        let obj: Vec<f32> = b.object.iter().flat_map(|v| v.to_array()).collect();
        let (mean, p99, max) = grade::summary(grade::angles(&truth, &obj, &b.covered));
        eprintln!("high-poly {slices}×{stacks}: mean {mean:.4}°, p99 {p99:.4}°, max {max:.4}° over {} texels", b.texels);
        means.push(mean);
        if slices == 500 {
            assert!(
                mean * 2.5 <= grade::BAKE_MEAN_MAX_DEG && p99 * 2.5 <= grade::BAKE_P99_MAX_DEG,
                "the grader's bounds must leave a margin over the solution: mean {mean}, p99 {p99}"
            );
        }
    }
    for pair in means[..3].windows(2) {
        let ratio = pair[0] / pair[1];
        assert!(
            (3.0..5.5).contains(&ratio),
            "mean error ratio {ratio} per halving of h, expected about 4"
        );
    }
}

/// Box-filtered mip levels of a baked map: with `d` rounds of dilation, every texel
/// of level `l ≤ log2(d + 1)` that sees any baked texel sees no background.
#[test]
fn nmg_dilation_keeps_background_out_of_the_mip_levels() {
    let pair = meshes::pair("bumpy_sphere").unwrap();
    let low = probes::with_tangents(pair.low.clone(), &Frames);
    let bvh = Bvh::new(&pair.high);
    let bleed = |dilation: u32| {
        let settings = bake::BakeSettings {
            width: 256,
            height: 128,
            cage: pair.cage,
            dilation,
            threads: 2,
        };
        let b = bake::bake(&Solution, &low, &pair.high, &bvh, &settings, None).unwrap();
        // Level 2: 4×4 footprints. A footprint mixing filled and empty texels bleeds.
        let filled: Vec<bool> = b.tangent.iter().map(|n| *n != Vec3::ZERO).collect();
        let mut mixed = 0;
        for by in 0..b.height / 4 {
            for bx in 0..b.width / 4 {
                let cells: Vec<bool> = (0..16)
                    .map(|i| filled[(by * 4 + i / 4) * b.width + bx * 4 + i % 4])
                    .collect();
                mixed += (cells.contains(&true) && cells.contains(&false)) as usize;
            }
        }
        mixed
    };
    // The UV sphere covers its whole UV square but for the pole slivers' triangles.
    let (without, with) = (bleed(0), bleed(4));
    eprintln!("level-2 texels mixing baked and background texels: {without} without dilation, {with} with 4 rounds");
    assert!(without > 10, "the test needs a margin to fill: {without}");
    assert_eq!(with, 0);
}

#[test]
fn nmg_threads_do_not_change_results() {
    let f = height::load(&framework::assets::asset("textures/brick.png"))
        .unwrap()
        .field;
    let p = HeightParams::default();
    let one = height::normal_map(&Solution, &f, &p, 1).unwrap();
    assert_eq!(one, height::normal_map(&Solution, &f, &p, 2).unwrap());
    assert_eq!(one, height::normal_map(&Solution, &f, &p, 7).unwrap());
    // The banded 8-bit path encodes exactly what the float path computes.
    let rgba8 = height::normal_map_rgba8(&Solution, &f, &p, 2).unwrap();
    assert!(rgba8 == height::to_rgba8(&one, f.width, f.height));
    let pair = meshes::pair("bunny").unwrap();
    let low = probes::with_tangents(pair.low.clone(), &Frames);
    let bvh = Bvh::new(&pair.high);
    let run = |threads| {
        let s = bake::BakeSettings {
            width: 128,
            height: 64,
            cage: pair.cage,
            dilation: 2,
            threads,
        };
        let b = bake::bake(&Solution, &low, &pair.high, &bvh, &s, None).unwrap();
        (b.object, b.tangent, b.misses)
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn nmg_tiny_fields_work_with_both_borders() {
    for (w, h) in [(1, 1), (1, 5), (4, 1), (2, 2)] {
        let f = HeightField {
            width: w,
            height: h,
            data: (0..w * h).map(|i| i as f32 / 7.0).collect(),
        };
        for kernel in [Kernel::Central, Kernel::Sobel] {
            for border in [Border::Wrap, Border::Clamp] {
                let p = HeightParams {
                    kernel,
                    border,
                    ..Default::default()
                };
                let n = height::normal_map(&Solution, &f, &p, 2).unwrap();
                assert_eq!(n.len(), w * h);
                assert!(
                    n.iter().all(|v| (v.length() - 1.0).abs() < 1e-5),
                    "{w}×{h} {p:?}: {n:?}"
                );
            }
        }
    }
}

fn write_png(name: &str, img: image::DynamicImage) -> std::path::PathBuf {
    let path = common::scratch("nmg_images").parent().unwrap().join(name);
    img.save(&path).unwrap();
    path
}

#[test]
fn nmg_height_images_grey_16_bit_colour_and_alpha() {
    // 16-bit grey keeps its 65536 levels.
    let g16 = image::ImageBuffer::<image::Luma<u16>, _>::from_fn(4, 2, |x, y| {
        image::Luma([(x * 10000 + y * 7 + 3) as u16])
    });
    let l = height::load(&write_png("nmg_g16.png", g16.into())).unwrap();
    assert!(l.warnings.is_empty(), "{:?}", l.warnings);
    // The file's top row is the field's last (rows go up in v).
    assert_eq!(l.field.get(1, 1), 10003.0 / 65535.0);
    assert_eq!(l.field.get(1, 0), 10010.0 / 65535.0);
    // Colour: read as luminance, and counted.
    let rgb = image::RgbImage::from_fn(5, 4, |x, _| {
        if x == 0 {
            image::Rgb([200, 10, 10])
        } else {
            image::Rgb([9, 9, 9])
        }
    });
    let l = height::load(&write_png("nmg_rgb.png", rgb.into())).unwrap();
    assert_eq!(l.warnings.len(), 1);
    assert!(
        l.warnings[0].contains("4 of 20 pixels are not grey")
            && l.warnings[0].contains("nmg_rgb.png"),
        "{:?}",
        l.warnings
    );
    assert!(
        (l.field.get(0, 0) - (0.2126 * 200.0 + 0.7152 * 10.0 + 0.0722 * 10.0) / 255.0).abs() < 1e-6
    );
    // Alpha: ignored, counted.
    let la = image::ImageBuffer::<image::LumaA<u8>, _>::from_fn(3, 3, |x, _| {
        image::LumaA([50, if x == 1 { 0 } else { 255 }])
    });
    let l = height::load(&write_png("nmg_la.png", la.into())).unwrap();
    assert!(
        l.warnings
            .iter()
            .any(|w| w.contains("3 of 9 pixels are not opaque")),
        "{:?}",
        l.warnings
    );
    // Missing and broken files: errors naming the file.
    let e = height::load(std::path::Path::new("/nonexistent/h.png")).unwrap_err();
    assert!(e.0.contains("/nonexistent/h.png"), "{e}");
    let bad = common::scratch("nmg_images")
        .parent()
        .unwrap()
        .join("nmg_not.png");
    std::fs::write(&bad, b"not a png").unwrap();
    let e = height::load(&bad).unwrap_err();
    assert!(
        e.0.contains("nmg_not.png") && e.0.contains("cannot load image"),
        "{e}"
    );
}

/// A map whose texel centres fall off the low-poly's edges (at 64×32, every
/// centre of the 64×32 sphere would lie on a quad's diagonal).
fn settings(cage: f32) -> bake::BakeSettings {
    bake::BakeSettings {
        width: 100,
        height: 50,
        cage,
        dilation: 0,
        threads: 2,
    }
}

#[test]
fn nmg_bad_bakes_are_errors_or_counted_warnings() {
    let pair = meshes::pair("bumpy_sphere").unwrap();
    let bvh = Bvh::new(&pair.high);
    // No tangents, no UVs: errors a user can act on.
    let e = bake::bake(&Solution, &pair.low, &pair.high, &bvh, &settings(0.1), None).unwrap_err();
    assert!(e.message().contains("no tangents"), "{}", e.message());
    let mut flat = probes::with_tangents(pair.low.clone(), &Frames);
    flat.uvs.iter_mut().for_each(|u| *u = Vec2::ZERO);
    let e = bake::bake(&Solution, &flat, &pair.high, &bvh, &settings(0.1), None).unwrap_err();
    assert!(
        e.message().contains("no texture coordinates"),
        "{}",
        e.message()
    );
    let obj = common::scratch("nmg_obj").join("nouv.obj");
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let e = geometry::load_obj(&obj, true).unwrap_err();
    assert!(
        e.0.contains("no texture coordinates") && e.0.contains("nouv.obj"),
        "{e}"
    );

    // A cage that reaches nothing: every texel a miss, counted and explained.
    let low = probes::with_tangents(pair.low.clone(), &Frames);
    let b = bake::bake(&Solution, &low, &pair.high, &bvh, &settings(1e-4), None).unwrap();
    assert!(b.misses * 10 > b.texels * 9, "{} of {}", b.misses, b.texels);
    assert!(
        b.warnings()[0].contains(&format!(
            "{} of {} texels found no high-poly",
            b.misses, b.texels
        )),
        "{:?}",
        b.warnings()
    );

    // Overlapping UVs: every triangle twice, the second copy slightly shifted in UV.
    let mut twice: MeshData = low.clone();
    let n = twice.positions.len() as u32;
    twice.positions.extend(low.positions.clone());
    twice.normals.extend(low.normals.clone());
    twice
        .uvs
        .extend(low.uvs.iter().map(|u| *u + Vec2::splat(0.002)));
    twice
        .tangents
        .as_mut()
        .unwrap()
        .extend(low.tangents.clone().unwrap());
    twice
        .indices
        .extend(low.indices.iter().map(|t| t.map(|i| i + n)));
    let b = bake::bake(&Solution, &twice, &pair.high, &bvh, &settings(0.1), None).unwrap();
    assert!(
        b.overlaps * 2 > b.texels,
        "{} overlaps of {} texels",
        b.overlaps,
        b.texels
    );
    assert!(
        b.warnings().iter().any(|w| w.contains("overlapping UVs")),
        "{:?}",
        b.warnings()
    );
    // The plain low-poly has none.
    let b = bake::bake(&Solution, &low, &pair.high, &bvh, &settings(0.1), None).unwrap();
    assert_eq!((b.misses, b.overlaps), (0, 0));
    assert!(b.warnings().is_empty());
}

/// The bunny (a real scan) over its blob: a real asset, baked with misses where
/// the blob's rays cannot reach (between the ears), counted.
#[test]
fn nmg_bunny_bakes_with_counted_misses() {
    let pair = meshes::pair("bunny").unwrap();
    assert_eq!(
        (pair.high.positions.len(), pair.high.indices.len()),
        (1839, 3674),
        "the npm package bunny 1.0.1"
    );
    let low = probes::with_tangents(pair.low.clone(), &Frames);
    let bvh = Bvh::new(&pair.high);
    let b = bake::bake(
        &Solution,
        &low,
        &pair.high,
        &bvh,
        &settings(pair.cage),
        None,
    )
    .unwrap();
    assert!(
        b.misses > 0 && b.misses * 10 < b.texels,
        "{} of {}",
        b.misses,
        b.texels
    );
    assert!(b
        .object
        .iter()
        .zip(&b.covered)
        .all(|(n, &c)| !c || (n.length() - 1.0).abs() < 1e-4));
}

/// The bound of `bake.render.against_high_poly` separates a right bake from the
/// wrong frames a student may store: object-space normals in the tangent-space
/// map, or the green channel flipped.
#[test]
fn nmg_high_poly_image_bound_separates_wrong_frames() {
    use framework::labs::normal_map_generation::render;
    let (_guard, ctx) = common::gl();
    let (baked, low) = probes::bake_pair("bumpy_sphere", &Solution, &Frames).unwrap();
    let pair = meshes::pair("bumpy_sphere").unwrap();
    let high = render::render_mesh(&ctx, &pair.high, None, render::IMAGE_SIZE).unwrap();
    let score = |tangent: Vec<Vec3>| {
        let b = bake::Baked {
            tangent,
            ..baked.clone()
        };
        let img = render::baked(&ctx, &low, &b).unwrap();
        grade::covered_flip(&high, &img).1.mean
    };
    let right = score(baked.tangent.clone());
    let object = score(baked.object.clone());
    let flipped = score(
        baked
            .tangent
            .iter()
            .map(|n| Vec3::new(n.x, -n.y, n.z))
            .collect(),
    );
    eprintln!("FLIP mean against the high-poly: right {right:.4}, object-space normals {object:.4}, green flipped {flipped:.4}");
    let bound = grade::HIGH_POLY_FLIP_MEAN_MAX;
    assert!(
        right * 1.5 <= bound,
        "right bake {right} too near the bound {bound}"
    );
    assert!(
        object > 2.0 * bound && flipped > 1.5 * bound,
        "object {object}, flipped {flipped}, bound {bound}"
    );
}
