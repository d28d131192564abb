//! What the relief_mapping lab must show, checked independently of its grader:
//! the ground truth has the closed forms of the flat maps, the solution's variants
//! order and converge as the theory says, and the early exit changes nothing.

use crate::common;

use framework::glam::DVec2;
use framework::labs::relief_mapping::gpu::GpuLab;
use framework::labs::relief_mapping::maps::{Maps, TILE};
use framework::labs::relief_mapping::{probes, scene, truth, Settings, Variant};

const SIZE: (u32, u32) = (320, 240);
/// The curved meshes' tangent frames: the normal_mapping lab's solution's.
const FRAMES: normal_mapping_solution::Solution = normal_mapping_solution::Solution;

/// The solution's GLSL tasks.
fn glsl() -> std::path::PathBuf {
    framework::lab::glsl_dir("relief_mapping", framework::lab::Side::Solution)
}

/// On the map of zeros the surface is the plane z = -scale: the hit is the
/// polygon's point followed down by `scale / -d.z`; on the map of ones, the
/// polygon's point itself. The exact tracer must give both to 1e-9 texture units.
#[test]
fn relief_mapping_truth_flat_maps_have_closed_forms() {
    for (name, depth) in [("zeros", 1.0), ("ones", 0.0)] {
        let s = scene::scene(name).unwrap();
        let t = truth::trace(&Maps::new(s.map), &s, SIZE, &FRAMES);
        let mut worst = 0.0f64;
        let mut hits = 0;
        let rays = truth::PixelRays::new(&s, SIZE);
        for (i, uv) in t.uv.iter().enumerate() {
            let (o, d) = rays.ray(i as u32 % SIZE.0, i as u32 / SIZE.0);
            let p = o - o.z / d.z * d;
            let Some(uv) = uv else { continue };
            hits += 1;
            let want = DVec2::new(p.x, p.y) + d.truncate() * (s.scale as f64 * depth / -d.z);
            worst = worst.max((*uv - want).length());
        }
        assert!(hits > 60_000, "{name}: {hits} pixels hit the polygon");
        assert!(
            worst < 1e-9,
            "{name}: the tracer is {worst} texture units off the closed form"
        );
    }
}

fn uv_error(
    lab: &mut GpuLab,
    t: &truth::Truth,
    v: Variant,
    s: &scene::Scene,
    settings: &Settings,
) -> f64 {
    let uv = lab.render_uv(v, s, settings, SIZE).unwrap();
    let e = truth::uv_error(t, &uv);
    assert_eq!(e.not_finite, 0, "{v:?}: NaN texture coordinates");
    e.mean
}

/// Parallax < steep < occlusion ≈ relief in accuracy on the bricks; the linear
/// search's error halves as the layers double (its step does, and the error is
/// under a step); displacement converges as its level grows.
#[test]
fn relief_mapping_solution_variants_order_and_converge() {
    let (_lock, gl) = common::gl();
    let s = scene::scene("bricks").unwrap();
    let maps = Maps::new(s.map);
    let t = truth::trace(&maps, &s, SIZE, &FRAMES);
    let mut lab = GpuLab::new(&gl, &glsl(), &maps, s.scale, &FRAMES).unwrap();
    let at = |layers: f32| Settings {
        min_layers: layers,
        max_layers: layers,
        ..probes::settings(&s)
    };
    let e = |lab: &mut GpuLab, v, settings: Settings| uv_error(lab, &t, v, &s, &settings);
    let parallax = e(&mut lab, Variant::Parallax, at(32.0));
    let steep16 = e(&mut lab, Variant::Steep, at(16.0));
    let steep32 = e(&mut lab, Variant::Steep, at(32.0));
    let occlusion = e(&mut lab, Variant::Occlusion, at(32.0));
    let relief = e(&mut lab, Variant::Relief, at(32.0));
    assert!(
        parallax > steep32 && steep32 > occlusion,
        "parallax {parallax}, steep {steep32}, occlusion {occlusion}"
    );
    let ratio = steep16 / steep32;
    assert!(
        (1.6..2.5).contains(&ratio),
        "steep: 16 -> 32 layers divides the error by {ratio}"
    );
    assert!(
        relief < 0.1 && occlusion < 0.1,
        "relief {relief}, occlusion {occlusion} texels"
    );
    let level = |n: f32| Settings {
        tess_level: n,
        ..probes::settings(&s)
    };
    let (d4, d16, d32) = (
        e(&mut lab, Variant::Displacement, level(4.0)),
        e(&mut lab, Variant::Displacement, level(16.0)),
        e(&mut lab, Variant::Displacement, level(32.0)),
    );
    assert!(
        d4 > 2.0 * d16 && d32 < 0.01,
        "displacement: {d4}, {d16}, {d32} texels at levels 4, 16, 32"
    );
}

/// The benchmark's baselines draw the same pictures: the search without its early
/// exit finds the same layer, and tessellating the patches out of view as well adds
/// nothing to the picture (the culled patches were really out of view). The savings
/// it measures are at equal error, to the bit.
#[test]
fn relief_mapping_solution_skips_change_nothing() {
    let (_lock, gl) = common::gl();
    for name in ["bricks_grazing", "bricks"] {
        let s = scene::scene(name).unwrap();
        let maps = Maps::new(s.map);
        let mut lab = GpuLab::new(&gl, &glsl(), &maps, s.scale, &FRAMES).unwrap();
        for v in [Variant::Steep, Variant::Occlusion, Variant::Displacement] {
            let settings = Settings {
                tess_level: 8.0,
                ..probes::settings(&s)
            };
            let skip = lab.render_uv(v, &s, &settings, SIZE).unwrap();
            let all = lab
                .render_uv(
                    v,
                    &s,
                    &Settings {
                        baseline: true,
                        ..settings
                    },
                    SIZE,
                )
                .unwrap();
            let differ = skip.iter().zip(&all).filter(|(a, b)| a != b).count();
            let drawn = skip.iter().filter(|u| u.is_some()).count();
            assert!(drawn > 30_000, "{name}, {v:?}: {drawn} pixels drawn");
            assert_eq!(
                differ, 0,
                "{name}, {v:?}: {differ} pixels differ from the baseline"
            );
        }
    }
}

/// The normal map is task 1's formula at the texel centres: bump mapping (the
/// gradient on the fly) and normal mapping (stored) shade the same normals there.
#[test]
fn relief_mapping_normal_map_is_the_bump_formula() {
    let maps = Maps::new(framework::labs::relief_mapping::maps::MapKind::Bumps);
    let n = maps.normal_map(0.08);
    // Texel (10, 20): the height is 0.5 + 0.5 sin(4 pi u) sin(4 pi v); its central
    // difference one texel apart is within (2 pi / TILE)^2 / 6 of the derivative.
    let (x, y) = (10usize, 20usize);
    let h = |x: f64, y: f64| {
        let tau = std::f64::consts::TAU;
        0.5 + 0.5 * (2.0 * tau * x).sin() * (2.0 * tau * y).sin()
    };
    let (u, v) = (
        (x as f64 + 0.5) / TILE as f64,
        (y as f64 + 0.5) / TILE as f64,
    );
    let d = 1e-6;
    let hu = (h(u + d, v) - h(u - d, v)) / (2.0 * d);
    let hv = (h(u, v + d) - h(u, v - d)) / (2.0 * d);
    let want = framework::glam::DVec3::new(-0.08 * hu, -0.08 * hv, 1.0).normalize();
    let k = (y * TILE + x) * 4;
    let got = framework::glam::DVec3::new(n[k] as f64, n[k + 1] as f64, n[k + 2] as f64);
    let rel = (4.0 * std::f64::consts::PI / TILE as f64).powi(2) / 6.0;
    assert!(
        (got - want).length() < rel * 0.5 + 1e-6,
        "normal {got} against {want}"
    );
}

/// The ground truth's picture is shaded on the CPU as the GPU shades: where the
/// texture coordinates agree (the map of ones, where nothing moves), the two
/// pictures differ only by the filters' rounding (llvmpipe weighs texels with 8
/// fractional bits): a level or two on a few pixels, FLIP mean under 0.01.
#[test]
fn relief_mapping_truth_is_shaded_as_the_gpu_shades() {
    let (_lock, gl) = common::gl();
    let s = scene::scene("ones").unwrap();
    let maps = Maps::new(s.map);
    let t = truth::trace(&maps, &s, SIZE, &FRAMES);
    let mut lab = GpuLab::new(&gl, &glsl(), &maps, s.scale, &FRAMES).unwrap();
    let img = lab
        .render(Variant::NormalMap, &s, &probes::settings(&s), SIZE)
        .unwrap();
    let (stats, _) = framework::compare::flip(&t.image, &img);
    let worst = framework::compare::max_abs_diff(&t.image, &img);
    assert!(
        stats.mean < 0.01 && worst <= 4,
        "FLIP mean {}, worst channel {worst} levels",
        stats.mean
    );
    let uv = lab
        .render_uv(Variant::NormalMap, &s, &probes::settings(&s), SIZE)
        .unwrap();
    let e = truth::uv_error(&t, &uv);
    assert!(e.max < 1e-3 && e.coverage_mismatch == 0, "{e:?}");
}
