//! The lab's tests. GLSL tasks: against the solution on the same 4096 inputs, and
//! against what holds whatever the implementation (scale 0 moves nothing; the
//! layer count's formula). Variants: the picture against the solution's, the
//! texture coordinates against the ray-traced truth (no worse than the
//! solution's), and at scale 0 exactly normal mapping's picture.

use super::cases;
use super::Variant;
use crate::grading::{compare_vectors, Finding, Outcome, Pictures};
use crate::lab::Verdict;
use std::path::Path;

/// Tolerance on a task's outputs (texture coordinates up to 2.2, normals): float
/// arithmetic in another order differs by a few ulps, a wrong formula by far more.
pub const TABLE_TOL: f32 = 1e-4;
/// Searches compare a layer's depth with the map's: an equivalent search in
/// another order of operations may fall on the other side of a tie in a few
/// cases. Up to 1 in 100 may differ, and each by one layer at most: its texture
/// coordinates by one step `delta` of the ray, its depth by `1 / layers`.
/// Measured on llvmpipe: the search with its steps summed (the catalogue's
/// `search_sums_the_steps`) differs in 0 of the 4096 cases; the allowance is for
/// drivers that round otherwise, and the one-layer bound keeps it from hiding
/// a wrong search (skipping the top layer breaks it).
pub const SEARCH_MISMATCH_MAX: usize = 41;

/// A variant's texture coordinates may be off the truth by the solution's error,
/// 5 % and 0.02 texel more on average, 0.05 texel more at the 95th percentile.
pub fn accuracy_bound(solution: f32, slack: f32) -> f32 {
    solution * 1.05 + slack
}

/// A variant's test on scene `s`: `image` or `accuracy`.
fn variant_test(v: Variant, s: &str, kind: &str) -> String {
    format!("{}.{s}.{kind}", v.name())
}

fn scale_zero_test(v: Variant) -> String {
    format!("{}.stress.scale_zero", v.name())
}

/// The tests of variant `v`'s probe: per probe scene the picture (graded scenes
/// only) and the accuracy, then scale 0.
pub fn variant_tests(v: Variant) -> Vec<(String, f64)> {
    let mut tests = vec![];
    for s in cases::probe_scenes() {
        if super::scene::SCENES.contains(&s) {
            tests.push((variant_test(v, s, "image"), 1.0));
        }
        if moves_uv(v) {
            tests.push((variant_test(v, s, "accuracy"), 1.0));
        }
    }
    tests.push((scale_zero_test(v), 1.0));
    tests
}

pub fn task(t: &str, reference: &Outcome, student: &Outcome) -> Finding {
    let (want, got) = (reference.get("out"), student.get("out"));
    let (a, b) = cases::table_inputs(t);
    let search = matches!(
        t,
        "linear_search" | "occlusion_interpolate" | "binary_refine"
    );
    let (ok, msg) = compare_vectors(want, got, 3, TABLE_TOL, t);
    let (mut differing, mut beyond_a_layer) = (0, 0);
    if want.len() == got.len() && want.len() == 64 * 64 * 3 {
        for (i, (w, g)) in want.chunks(3).zip(got.chunks(3)).enumerate() {
            let off = |x: f32, y: f32| (x - y).abs() >= TABLE_TOL * x.abs().max(1.0) && x != y;
            if !w.iter().zip(g).any(|(x, y)| off(*x, *y)) {
                continue;
            }
            differing += 1;
            // One layer of the case: the ray's step in texture space, and in depth.
            let (scale, layers) = (a[i * 4 + 2], a[i * 4 + 3].max(1.0));
            let v = glam::Vec3::new(b[i * 4], b[i * 4 + 1], b[i * 4 + 2]);
            let step_uv = (v.truncate() / v.z * scale / layers).length();
            let uv = glam::Vec2::new(w[0] - g[0], w[1] - g[1]).length();
            let depth_ok = t != "linear_search" || (w[2] - g[2]).abs() <= 1.0 / layers + TABLE_TOL;
            beyond_a_layer += (uv > step_uv + TABLE_TOL || !depth_ok) as usize;
        }
    } else {
        differing = usize::MAX;
    }
    let mut passed = ok || (search && differing <= SEARCH_MISMATCH_MAX && beyond_a_layer == 0);
    let mut msg = if !ok && passed {
        format!("{msg} (up to {SEARCH_MISMATCH_MAX} ties allowed, each within a layer)")
    } else if search && beyond_a_layer > 0 {
        format!("{msg}; {beyond_a_layer} of them by more than one layer (a tie moves the result one layer at most)")
    } else {
        msg
    };
    if got.len() == 64 * 64 * 3 {
        // Whatever the implementation: at scale 0 the texture coordinates stay.
        let moved = (0..64 * 64)
            .filter(|&i| {
                let uses_uv = !matches!(t, "bump_normal" | "layer_count" | "displace");
                uses_uv
                    && a[i * 4 + 2] == 0.0
                    && (got[i * 3] != a[i * 4] || got[i * 3 + 1] != a[i * 4 + 1])
            })
            .count();
        if moved > 0 {
            passed = false;
            msg = format!("{moved} cases with scale 0 return other texture coordinates than the ones given (they must be returned exactly); {msg}");
        }
        if t == "layer_count" {
            let layers = reference.truth("layers");
            let bad = (0..64 * 64)
                .filter(|&i| {
                    let Some(want) = layers.get(i).map(|w| *w as f32) else {
                        return true;
                    };
                    (got[i * 3] - want).abs() > 0.0 && (got[i * 3] - want).abs() != 1.0
                        || got[i * 3].is_nan()
                })
                .count();
            if bad > 0 {
                passed = false;
                msg = format!(
                    "{bad} layer counts are not lerp(max, min, clamp(N.V, 0, 1)) rounded; {msg}"
                );
            }
        }
    }
    Finding::new(passed, msg)
}

/// Whether the variant moves the texture coordinates. Bump mapping does not:
/// its coordinates' error is normal mapping's whatever a student writes, so an
/// accuracy test of it could not fail.
fn moves_uv(v: Variant) -> bool {
    v != Variant::Bump
}

pub fn variant(v: Variant, reference: &Outcome, student: &Outcome, out: &Path) -> Vec<Verdict> {
    let mut verdicts = vec![];
    for s in cases::probe_scenes() {
        let not_drawn = student.record.notes.get(&super::cases::not_drawn(s));
        let not_drawn = not_drawn.map(|why| Finding::new(false, why.clone()));
        if super::scene::SCENES.contains(&s) {
            verdicts.push(Verdict::of(
                variant_test(v, s, "image"),
                not_drawn.clone().unwrap_or_else(|| {
                    crate::grading::image_test_of(
                        s,
                        &format!("{}.{}.{s}", super::INFO.name, v.name()),
                        reference,
                        student,
                        out,
                        crate::grading::SOLUTION_FLIP_MAX,
                    )
                }),
            ));
        }
        if !moves_uv(v) {
            continue;
        }
        let test = variant_test(v, s, "accuracy");
        if let Some(f) = not_drawn {
            verdicts.push(Verdict::of(test, f));
            continue;
        }
        let truth = reference
            .images
            .get(&format!("{s}.truth_uv"))
            .map(super::cases::image_uv);
        let uv = |o: &Outcome| o.images.get(&format!("{s}.uv")).map(super::cases::image_uv);
        let found = match (truth, uv(reference), uv(student)) {
            (Some(t), Some(r), Some(g)) if t.len() == r.len() && t.len() == g.len() => {
                let t: Vec<_> = t.iter().map(|p| p.map(|p| p.as_dvec2())).collect();
                let error = |uv: &[Option<glam::Vec2>]| {
                    let e = super::uv_error::uv_error_of(&t, uv, |_| true);
                    [e.mean, e.p95, e.max]
                        .map(|x| x as f32)
                        .into_iter()
                        .chain([e.compared, e.coverage_mismatch, e.not_finite].map(|n| n as f32))
                        .collect::<Vec<f32>>()
                };
                let pictures = error_pictures(&test, [(&t, &r), (&t, &g)], out);
                accuracy(s, &error(&r), &error(&g)).with(pictures)
            }
            (None, _, _) => Finding::new(false, crate::grading::no_truth(&format!("{s}.truth_uv"))),
            _ => accuracy(s, &[], &[]),
        };
        verdicts.push(Verdict::of(test, found));
    }
    let zero = |o: &Outcome, key: &str| o.images.get(key).cloned();
    let differ = match (zero(student, "normal_mapping"), zero(student, "scale_zero")) {
        (Some(want), Some(got)) if want.dimensions() == got.dimensions() => {
            let n = want
                .pixels()
                .zip(got.pixels())
                .filter(|(a, b)| a != b)
                .count();
            vec![n as f32, crate::compare::max_abs_diff(&want, &got) as f32]
        }
        _ => vec![],
    };
    verdicts.push(Verdict::of(
        scale_zero_test(v),
        scale_zero(v.name(), &differ),
    ));
    verdicts
}

/// The tessellated mesh at scale 0 is the polygon cut into other triangles: its
/// interpolated texture coordinates differ in the last bits, which moves a few
/// pixels by a level or two (20 pixels of 76,800, up to 2 levels, measured on
/// llvmpipe). Every other variant draws the polygon itself: exactly.
pub const DISPLACEMENT_SCALE_ZERO: (f32, f32) = (77.0, 2.0);

fn scale_zero(v: &str, z: &[f32]) -> Finding {
    let (pixels, levels) = if v == "displacement" {
        DISPLACEMENT_SCALE_ZERO
    } else {
        (0.0, 0.0)
    };
    match z {
        [n, m] if n <= &pixels && m <= &levels => Finding::new(true, format!("at scale 0 the picture is normal mapping's: {n} pixels differ (at most {pixels}), by up to {m} levels (at most {levels})")),
        [n, m] => Finding::new(false, format!("at scale 0, {n} pixels differ from normal mapping's picture (at most {pixels}), by up to {m} levels (at most {levels}): with no depth, the texture coordinates must not move at all (look for a 0/0, or an interpolation that is not exact when both ends agree)")),
        _ => Finding::new(false, "no scale-0 result was recorded".into()),
    }
}

/// Texture coordinates a pixel, `None` where nothing is drawn.
type Uv = [Option<glam::Vec2>];

/// The reference's and the student's maps of the texture-coordinate error
/// against the truth (black exact, white 2 texels or more), saved for the
/// report as `base.{reference,student}.png`.
fn error_pictures(
    base: &str,
    [reference, student]: [(&[Option<glam::DVec2>], &Uv); 2],
    out: &Path,
) -> Option<Pictures> {
    let _ = std::fs::create_dir_all(out);
    let size = super::cases::IMAGE_SIZE;
    let [reference, student] =
        [("reference", reference), ("student", student)].map(|(side, (t, uv))| {
            let p = out.join(format!("{base}.{side}.png"));
            super::uv_error::uv_error_picture(size, t, uv)
                .save(&p)
                .ok()
                .map(|_| p)
        });
    Some(Pictures {
        reference,
        student,
        heat_map: None,
    })
}

/// `[mean, p95, max, compared, coverage mismatch, not finite]` in texels.
fn accuracy(scene: &str, want: &[f32], got: &[f32]) -> Finding {
    let ([wm, wp, _, _, wc, _], [gm, gp, gx, n, gc, gn]) = (want, got) else {
        return Finding::new(
            false,
            format!("no error against the ground truth was recorded for {scene}"),
        );
    };
    let (mb, pb) = (accuracy_bound(*wm, 0.02), accuracy_bound(*wp, 0.05));
    let cb = wc + n * 0.001;
    let mut problems = vec![];
    if *gn > 0.0 {
        problems.push(format!(
            "{gn} pixels have NaN or infinite texture coordinates"
        ));
    }
    if gm.is_nan() || gm > &mb {
        problems.push(format!("mean error {gm:.3} texels (at most {mb:.3})"));
    }
    if gp.is_nan() || gp > &pb {
        problems.push(format!("95th percentile {gp:.3} texels (at most {pb:.3})"));
    }
    if gc > &cb {
        problems.push(format!("{gc} pixels drawn where the surface is not, or not drawn where it is (at most {cb:.0})"));
    }
    let summary = format!(
        "texture coordinates against the ray-traced surface on {n} pixels: mean {gm:.3}, 95th percentile {gp:.3}, max {gx:.2} texels (solution: {wm:.3}, {wp:.3})"
    );
    if problems.is_empty() {
        Finding::new(true, summary)
    } else {
        Finding::new(false, format!("{}; {summary}", problems.join("; ")))
    }
}
