//! What the relief_mapping lab's curved scenes must show, checked independently
//! of its grader: the ray-traced displaced mesh converges as it is cut finer, is
//! the rasterized mesh itself at scale 0, and agrees with the GPU's tessellated
//! displacement; the fragment techniques pay for assuming the surface flat.

use crate::common;

use framework::labs::relief_mapping::gpu::GpuLab;
use framework::labs::relief_mapping::maps::Maps;
use framework::labs::relief_mapping::{probes, scene, truth, Settings, Variant};

const SIZE: (u32, u32) = (320, 240);
const FRAMES: normal_mapping_solution::Solution = normal_mapping_solution::Solution;
const CURVED: [&str; 2] = ["sphere", "cylinder"];

fn glsl() -> std::path::PathBuf {
    framework::lab::glsl_dir("relief_mapping", framework::lab::Side::Solution)
}

/// Mean texel distance between two truths where both hit, and the pixels where
/// one hits and the other does not.
fn apart(a: &truth::Truth, b: &truth::Truth) -> (f64, usize) {
    let got: Vec<_> = b.uv.iter().map(|u| u.map(|u| u.as_vec2())).collect();
    let e = truth::uv_error(a, &got);
    (e.mean, e.coverage_mismatch)
}

/// Cut 8, 16 and 32 times finer (6, 12, 24 for the cylinder), the truth moves
/// less and less: the last step by under 0.03 texel on average and by at most
/// 0.6 of the step before, on under 0.1 % of the pixels' coverage. (Measured:
/// sphere 0.055 then 0.021 texel, cylinder 0.023 then 0.012: about first order,
/// not the square of the cut one might expect, because a few rays grazing a
/// brick's bevel change the brick they hit.) Falling at least so, what the truth
/// has left to move is at most 1.5 times its last step, under 0.045 texel: a
/// seventh of the fragment techniques' errors on these scenes (0.33 texel and
/// more). Displacement's error at level 16 (0.014 to 0.028) is of the truth's
/// own size: it is graded against the solution's, not against zero.
#[test]
fn relief_mapping_curved_truth_converges_as_it_is_cut_finer() {
    for name in CURVED {
        let s = scene::scene(name).unwrap();
        let maps = Maps::new(s.map);
        let k = truth::subdivisions(s.shape);
        let t = |k| truth::trace_curved(&maps, &s, SIZE, &FRAMES, k);
        let (coarse, middle, fine) = (t(k / 4), t(k / 2), t(k));
        let (d1, c1) = apart(&coarse, &middle);
        let (d2, c2) = apart(&middle, &fine);
        println!(
            "{name}: k {} -> {}: {d1:.4} texel, {c1} pixels; {} -> {k}: {d2:.4} texel, {c2} pixels",
            k / 4,
            k / 2,
            k / 2
        );
        assert!(
            d2 < 0.03 && d2 <= 0.6 * d1 && c2 < 77,
            "{name}: the truth moves {d1:.4} then {d2:.4} texels, {c1} then {c2} pixels"
        );
    }
}

/// At scale 0 the displaced mesh is the mesh: its ray-traced texture coordinates
/// are the rasterizer's interpolated ones (normal mapping draws them unmoved), to
/// a hundredth of a texel, with the same pixels covered but for a few on the
/// silhouette (the rasterizer's sample rule against the ray's exact hit).
#[test]
fn relief_mapping_curved_truth_at_scale_zero_is_the_rasterized_mesh() {
    let (_lock, gl) = common::gl();
    for name in CURVED {
        let s = scene::Scene {
            scale: 0.0,
            ..scene::scene(name).unwrap()
        };
        let maps = Maps::new(s.map);
        let t = truth::trace(&maps, &s, SIZE, &FRAMES);
        let mut lab = GpuLab::new(&gl, &glsl(), &maps, 0.0, &FRAMES).unwrap();
        let settings = Settings {
            scale: 0.0,
            ..probes::settings(&s)
        };
        let uv = lab
            .render_uv(Variant::NormalMap, &s, &settings, SIZE)
            .unwrap();
        let e = truth::uv_error(&t, &uv);
        assert!(
            e.compared > 30_000 && e.mean < 0.01 && e.coverage_mismatch < 80,
            "{name}: {e:?}"
        );
    }
}

/// The GPU's tessellated displacement and the CPU's finely cut mesh are two
/// implementations of one surface: as the level grows the first converges to the
/// second, to 0.05 texel on average at level 16.
#[test]
fn relief_mapping_curved_displacement_converges_to_the_truth() {
    let (_lock, gl) = common::gl();
    for name in CURVED {
        let s = scene::scene(name).unwrap();
        let maps = Maps::new(s.map);
        let t = truth::trace(&maps, &s, SIZE, &FRAMES);
        let mut lab = GpuLab::new(&gl, &glsl(), &maps, s.scale, &FRAMES).unwrap();
        let at = |lab: &mut GpuLab, level: f32| {
            let settings = Settings {
                tess_level: level,
                ..probes::settings(&s)
            };
            let uv = lab
                .render_uv(Variant::Displacement, &s, &settings, SIZE)
                .unwrap();
            truth::uv_error(&t, &uv).mean
        };
        let (d2, d4, d16) = (at(&mut lab, 2.0), at(&mut lab, 4.0), at(&mut lab, 16.0));
        assert!(
            d2 > d4 && d4 > 2.0 * d16 && d16 < 0.05,
            "{name}: displacement {d2:.3}, {d4:.3}, {d16:.3} texels at levels 2, 4, 16"
        );
    }
}

/// The fragment techniques assume the surface flat where they look: on the
/// curved scenes the searches are further from the truth than on the flat
/// bricks, and every technique further than displacement, which moves the surface itself. Near the true
/// silhouette they draw the undisplaced outline: many more pixels where the
/// surface is not than displacement. And none gives a NaN where the interpolated
/// normal turns from the eye.
#[test]
fn relief_mapping_curved_scenes_cost_the_flat_techniques() {
    let (_lock, gl) = common::gl();
    let errors = |name: &str, v: Variant, lab: &mut GpuLab| {
        let s = scene::scene(name).unwrap();
        let t = truth::trace(&Maps::new(s.map), &s, SIZE, &FRAMES);
        let uv = lab.render_uv(v, &s, &probes::settings(&s), SIZE).unwrap();
        let band = truth::silhouette_band(&t, 3);
        (
            truth::uv_error(&t, &uv),
            truth::uv_error_where(&t, &uv, |i| band[i]),
        )
    };
    let maps = Maps::new(scene::scene("bricks").unwrap().map);
    let mut lab = GpuLab::new(&gl, &glsl(), &maps, 0.06, &FRAMES).unwrap();
    for name in CURVED {
        let scale = scene::scene(name).unwrap().scale;
        lab.set_maps(&maps, scale).unwrap();
        let (d, d_edge) = errors(name, Variant::Displacement, &mut lab);
        for v in [Variant::Parallax, Variant::Occlusion, Variant::Relief] {
            lab.set_maps(&maps, 0.06).unwrap();
            let (flat, _) = errors("bricks", v, &mut lab);
            lab.set_maps(&maps, scale).unwrap();
            let (e, edge) = errors(name, v, &mut lab);
            assert_eq!(e.not_finite, 0, "{name}, {v:?}: NaN texture coordinates");
            // Plain parallax is far off on the flat bricks already (its steeper
            // views): only the searches, exact on a plane, are compared with it.
            let flat_bound = if v == Variant::Parallax {
                0.0
            } else {
                flat.mean
            };
            assert!(
                e.mean > flat_bound && e.mean > 5.0 * d.mean,
                "{name}, {v:?}: {:.3} texels, flat {:.3}, displacement {:.3}",
                e.mean,
                flat.mean,
                d.mean
            );
            assert!(
                edge.coverage_mismatch > 3 * d_edge.coverage_mismatch.max(10),
                "{name}, {v:?}: {} pixels wrongly drawn near the silhouette, displacement {}",
                edge.coverage_mismatch,
                d_edge.coverage_mismatch
            );
        }
    }
}
