//! The lab's tests: each compares the student's record with the solution's and,
//! wherever one exists, with an independent expectation (a formula computed here,
//! the analytic surface, the high-poly's own picture).

use super::{cases, Kernel};
use crate::grading::{compare_vectors, Finding, Outcome};
use glam::{Vec2, Vec3};
use std::path::Path;

/// Angular error bounds of the bumpy-sphere bake against the analytic normals, in
/// degrees. The high-poly's flat triangles (500×250 over the sphere, edges
/// h ≈ 2π/500 ≈ 0.0126) interpolate normals with an error of order h²/8 times
/// the normals' second derivative (a k³ = 30 for a = 0.03, k = 10): about 0.03°.
/// The solution measures a mean of 0.021° and a 99th percentile of 0.060°, and
/// the error falls by 3.9-4.0 each time h halves
/// (`tests/suite/normal_map_generation_expectations.rs`). The bounds are three times
/// that; facet normals instead of interpolated ones, a frame or a triangle
/// wrong, give tenths of a degree to tens of degrees.
pub const BAKE_MEAN_MAX_DEG: f64 = 0.06;
pub const BAKE_P99_MAX_DEG: f64 = 0.2;

/// FLIP bound of the low-poly under its baked map against the high-poly under its
/// own normals, over the pixels both cover. What remains is the bake's real error:
/// the 8-bit quantisation of the map (up to half a level a channel, about 0.2°),
/// its bilinear magnification (a 256×128 map over a sphere about 170 pixels
/// across), and parallax: the low-poly's surface is up to 0.04 off the high-poly's,
/// so a bump's shading is drawn up to a few pixels from where the high-poly shows
/// it. The solution measures 0.031: the bound is twice that. Object-space normals
/// stored as tangent-space ones score 0.25, the green channel flipped 0.17
/// (`nmg_high_poly_image_bound_separates_wrong_frames`).
pub const HIGH_POLY_FLIP_MEAN_MAX: f32 = 0.06;

/// The brick map: the values against the solution's decide, the picture shows.
pub fn normal_map_brick(r: &Outcome, s: &Outcome, out: &Path) -> Finding {
    with_values(
        crate::grading::image_test(
            "normal_map_brick",
            r,
            s,
            out,
            crate::grading::SOLUTION_FLIP_MAX,
        ),
        compare_vectors(
            r.get("normals"),
            s.get("normals"),
            3,
            1e-4,
            "normals of brick.png",
        ),
    )
}

/// An image test that also needs the values to agree: the values decide, the
/// pictures show.
fn with_values(image: Finding, (ok, msg): (bool, String)) -> Finding {
    Finding {
        passed: image.passed && ok,
        message: format!("{msg}; {}", image.message),
        ..image
    }
}

fn v3(c: &[f32]) -> Vec3 {
    Vec3::new(c[0], c[1], c[2])
}

fn length_check(got: &[f32], want: usize, what: &str) -> Option<Finding> {
    if got.len() != want {
        return Some(Finding::new(
            false,
            format!("{what}: expected {want} values, got {}", got.len()),
        ));
    }
    if let Some(i) = got.iter().position(|v| !v.is_finite()) {
        return Some(Finding::new(
            false,
            format!("{what}: value {i} is NaN or infinite"),
        ));
    }
    None
}

pub fn height_at(r: &Outcome, s: &Outcome) -> Finding {
    let want = r.truth("heights");
    let got = s.get("heights");
    if let Some(v) = length_check(got, want.len(), "height_at") {
        return v;
    }
    let per_border = want.len() / cases::BORDERS.len();
    let mut wrong = [0usize; 2];
    for (i, (&g, &w)) in got.iter().zip(want).enumerate() {
        // A recording of another length fills the last border's count, never past it.
        wrong[(i / per_border.max(1)).min(1)] += (g as f64 != w) as usize;
    }
    Finding::new(wrong == [0, 0], format!(
            "of {per_border} texels on a 7×5 field, {} wrong with Border::Wrap (x mod width), {} wrong with Border::Clamp (the nearest texel inside)",
            wrong[0],
            wrong[1]
        ))
}

/// Against the exact discrete formula on the wave field (wrapping), and against
/// the solution everywhere (the noise field, the clamped borders).
pub fn gradient(r: &Outcome, s: &Outcome, kernel: Kernel) -> Finding {
    let got = s.get("gradients");
    let fields = cases::gradient_fields();
    let total: usize = fields.iter().map(|f| f.width * f.height * 2 * 2).sum();
    if let Some(v) = length_check(got, total, "gradient") {
        return v;
    }
    // The wave field comes first: its exact discrete gradient, texel by texel.
    let wave = r.truth("wave");
    let (mut wave_bad, mut scale) = (0, vec![]);
    for (w, g) in wave.chunks(2).zip(got.chunks(2)) {
        let want = Vec2::new(w[0] as f32, w[1] as f32);
        let g = Vec2::new(g[0], g[1]);
        if (g - want).length() > 1e-4 {
            wave_bad += 1;
            if want.length() > 0.05 {
                scale.push(g.length() / want.length());
            }
        }
    }
    let w = cases::waves();
    let (ok, msg) = compare_vectors(
        r.get("gradients"),
        got,
        2,
        1e-5,
        "gradients on the wave and noise fields, wrapped and clamped",
    );
    let name = match kernel {
        Kernel::Central => "central differences (h(x+1) - h(x-1)) / 2",
        Kernel::Sobel => "the Sobel kernel divided by 8",
    };
    if wave_bad == 0 && ok {
        return Finding::new(true, format!("{name}: exact on the wave field; {msg}"));
    }
    let median = |mut v: Vec<f32>| {
        v.sort_by(f32::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(1.0)
    };
    let hint = match median(scale) {
        m if (m - 8.0).abs() < 0.5 => " (8 times too large: divide the Sobel sum by 8)",
        m if (m - 2.0).abs() < 0.2 => " (twice too large: divide the difference by 2)",
        m if (m - 0.5).abs() < 0.05 => " (half as large as it should be)",
        _ => "",
    };
    Finding::new(false, format!("{name}: {wave_bad} of {} texels of the wave field ½ + ½ sin(ωx x) cos(ωy y) differ from the exact discrete gradient{hint}; {msg}", w.width * w.height))
}

pub fn tangent_normal(r: &Outcome, s: &Outcome) -> Finding {
    let want = r.truth_f32("normals");
    let got = s.get("normals");
    if let Some(v) = length_check(got, want.len(), "tangent_normal") {
        return v;
    }
    let (ok, msg) = compare_vectors(
        &want,
        got,
        3,
        1e-5,
        "normalize(-s hx, -s hy, 1), y negated for DirectX",
    );
    if ok {
        return Finding::new(true, msg);
    }
    let hint = if r.against_truth("slip.swapped", got, 3, 1e-5, "").0 {
        "; the conventions are swapped: OpenGL's +Y is up the texture (+v), DirectX's is down"
    } else {
        ""
    };
    Finding::new(false, format!("{msg}{hint}"))
}

pub fn normal_map_waves(r: &Outcome, s: &Outcome) -> Finding {
    let want = r.truth("normals");
    let params = cases::map_params();
    let got = s.get("normals");
    if let Some(v) = length_check(got, want.len(), "normal maps of the wave field") {
        return v;
    }
    let per_map = want.len() / params.len();
    let mut bad = vec![];
    for (k, p) in params.iter().enumerate() {
        let range = k * per_map..(k + 1) * per_map;
        // NaN: a border texel under Border::Clamp, where the exact formula does not hold.
        let count = want[range.clone()]
            .chunks(3)
            .zip(got[range].chunks(3))
            .filter(|(w, g)| {
                !w[0].is_nan()
                    && (v3(g) - Vec3::new(w[0] as f32, w[1] as f32, w[2] as f32)).length() > 1e-4
            })
            .count();
        if count > 0 {
            bad.push(format!(
                "{count} texels with {:?}, {:?}, {:?}",
                p.kernel, p.border, p.convention
            ));
        }
    }
    if bad.is_empty() {
        Finding::new(true, format!("the {} whole maps (task 1d, on 2 threads) match the exact normals of the wave field", params.len()))
    } else {
        Finding::new(false, format!("whole maps of the wave field (task 1d, on 2 threads) differ from the exact normals: {}", bad.join("; ")))
    }
}

/// `(count, x, y, w0, w1, w2…)` per triangle into per-triangle lists.
fn raster_lists(v: &[f32]) -> Option<Vec<Vec<(u32, u32, Vec3)>>> {
    let mut out = vec![];
    let mut i = 0;
    while i < v.len() {
        let n = v[i] as usize;
        let body = v.get(i + 1..i + 1 + n * 5)?;
        out.push(
            body.chunks(5)
                .map(|c| (c[0] as u32, c[1] as u32, Vec3::new(c[2], c[3], c[4])))
                .collect(),
        );
        i += 1 + n * 5;
    }
    Some(out)
}

/// Within this distance of an edge, in texels, a centre may fall either way:
/// f32 arithmetic on coordinates below 36 texels errs by a few 1e-6 texels. A
/// centre exactly on an edge is covered (the handout's rule).
pub const RASTER_EDGE_EPS: f64 = 1e-4;

/// Task 2a's texels per triangle as the trusted side keeps them (see
/// `expect::raster`): each with its distance inside, in texels.
fn raster_truth(v: &[f64]) -> Vec<std::collections::BTreeMap<(u32, u32), f64>> {
    let mut out = vec![];
    let mut i = 0;
    while i < v.len() {
        let n = v[i] as usize;
        // A recording cut short gives the triangles it holds whole.
        let Some(body) = v.get(i + 1..i + 1 + n * 3) else {
            break;
        };
        out.push(
            body.chunks(3)
                .map(|c| ((c[0] as u32, c[1] as u32), c[2]))
                .collect(),
        );
        i += 1 + n * 3;
    }
    out
}

/// Task 2a against the rule itself (exact), then the weights.
pub fn rasterize_uv(r: &Outcome, s: &Outcome) -> Finding {
    let Some(got) = raster_lists(s.get("texels")) else {
        return Finding::new(false, "rasterize_uv's output could not be read".into());
    };
    let cases = cases::raster_cases();
    if got.len() != cases.len() {
        return Finding::new(
            false,
            format!(
                "{} triangles rasterised, expected {}",
                got.len(),
                cases.len()
            ),
        );
    }
    let (w, h) = cases::RASTER_SIZE;
    let size = Vec2::new(w as f32, h as f32);
    let (mut missing, mut extra, mut weights, mut dup) = (0, 0, 0, 0);
    for ((uv, b), truth) in cases.iter().zip(&got).zip(raster_truth(r.truth("texels"))) {
        let theirs: std::collections::BTreeSet<_> = b.iter().map(|t| (t.0, t.1)).collect();
        dup += b.len() - theirs.len();
        let covered = |d: f64| d == 0.0 || d > RASTER_EDGE_EPS;
        missing += truth
            .iter()
            .filter(|(t, &d)| covered(d) && !theirs.contains(t))
            .count();
        extra += theirs
            .iter()
            .filter(|t| truth.get(t).is_none_or(|&d| d < -RASTER_EDGE_EPS))
            .count();
        // Independent of the solution: the weights sum to 1 and give the texel centre.
        for &(x, y, wt) in b {
            let centre = (Vec2::new(x as f32, y as f32) + 0.5) / size;
            let at = uv[0] * wt.x + uv[1] * wt.y + uv[2] * wt.z;
            let ok = wt.is_finite()
                && (wt.element_sum() - 1.0).abs() < 1e-4
                && ((at - centre) * size).length() < 1e-3;
            weights += !ok as usize;
        }
    }
    let ok = missing + extra + weights + dup == 0;
    Finding::new(ok, format!("over {} UV triangles on a {w}×{h} map: {missing} covered texels missing, {extra} texels outside their triangle, {dup} given twice, {weights} with weights that do not sum to 1 or do not reproduce the texel centre", cases.len()))
}

/// Task 2b against the rule itself: the same triangle, and the barycentric
/// point within 1e-4 (the BVH's own f32 rounding is far below).
pub fn cast(r: &Outcome, s: &Outcome) -> Finding {
    let want = r.truth_f32("hits");
    let rays = want.len() / 5;
    let got = s.get("hits");
    if let Some(v) = length_check(got, rays * 4, "cast") {
        return v;
    }
    let (mut lost, mut invented, mut other, mut only_back) = (0, 0, 0, 0);
    for (g, w) in got.chunks(4).zip(want.chunks(5)) {
        match (w[0] > 0.5, g[0] > 0.5) {
            (true, false) => {
                lost += 1;
                only_back += (w[4] < 0.5) as usize;
            }
            (false, true) => invented += 1,
            (true, true)
                if w[1] != g[1] || (w[2] - g[2]).abs() > 1e-4 || (w[3] - g[3]).abs() > 1e-4 =>
            {
                other += 1
            }
            _ => {}
        }
    }
    let ok = lost + invented + other == 0;
    let hint = if only_back > 0 {
        format!(" ({only_back} of the missed ones hit only behind the point: cast along -n too)")
    } else if other > 0 {
        " (keep the nearer of the two hits)".to_string()
    } else {
        String::new()
    };
    Finding::new(ok, format!("of {rays} rays: {lost} hits missed{hint}, {invented} hits where the cage reaches no surface, {other} on another triangle or point"))
}

pub fn hit_normal(r: &Outcome, s: &Outcome) -> Finding {
    r.against_truth(
        "normals",
        s.get("normals"),
        3,
        1e-5,
        "normalize(w0 n_a + w1 n_b + w2 n_c)",
    )
    .into()
}

pub fn to_tangent_space(r: &Outcome, s: &Outcome) -> Finding {
    let what = "(T'·n, B'·n, N·n), N renormalised, T' by Gram-Schmidt, B' = m (N × T')";
    let slips = [
        ("slip.handedness", "B' ignores the handedness m = tangent.w"),
        (
            "slip.renormalise",
            "the interpolated normal is used without renormalising it",
        ),
    ];
    r.against_truth_or_slips(("normals", s.get("normals")), (3, 1e-4), what, &slips)
}

/// Task 3 against the rule itself (in f64: the student's f32 means of up to 8
/// unit vectors are within 1e-5 of it).
pub fn dilate(r: &Outcome, s: &Outcome) -> Finding {
    let (map0, cov0, _) = cases::dilate_case();
    let (map, cov) = (s.get("map"), s.get("covered"));
    if let Some(v) = length_check(map, map0.len() * 3, "dilated map").or(length_check(
        cov,
        cov0.len(),
        "coverage",
    )) {
        return v;
    }
    let passes = cases::DILATE_PASSES as usize;
    let near = r.truth("covered");
    let changed = (0..cov0.len())
        .filter(|&i| cov0[i] && v3(&map[i * 3..]) != map0[i])
        .count();
    let coverage = cov
        .iter()
        .zip(near)
        .filter(|(c, n)| (**c > 0.5) != (**n > 0.5))
        .count();
    let (ok, msg) = r.against_truth("map", map, 3, 1e-5, "dilated texels");
    let all = ok && changed == 0 && coverage == 0;
    Finding::new(all, format!("{changed} baked texels changed (they must not), {coverage} texels whose coverage after {passes} rounds is not 'within {passes} texels of a baked one'; {msg}"))
}

pub fn bake(pair: &str, r: &Outcome, s: &Outcome, out: &Path) -> Finding {
    let covered: Vec<bool> = r.get("covered").iter().map(|&c| c > 0.5).collect();
    let n = covered.len();
    for key in ["object", "tangent"] {
        if let Some(v) = length_check(s.get(key), n * 3, key) {
            return v;
        }
    }
    let pictures = r
        .images
        .get("image")
        .zip(s.images.get("image"))
        .map(|(a, b)| {
            let (_, heat) = crate::compare::flip(a, b);
            crate::grading::save_pictures(&format!("bake_{pair}"), a, b, &heat, out)
        });
    let (om, op, _) = summary(angles(r.get("object"), s.get("object"), &covered));
    let (tm, tp, _) = summary(angles(r.get("tangent"), s.get("tangent"), &covered));
    let against_solution = om < 0.05 && op < 0.5 && tm < 0.05 && tp < 0.5;
    let mut msg = format!(
        "against the solution over {} baked texels: object space mean {om:.3}°, p99 {op:.3}°; tangent space mean {tm:.3}°, p99 {tp:.3}°",
        covered.iter().filter(|&&c| c).count()
    );
    let mut ok = against_solution;
    if !r.get("truth").is_empty() {
        let (m, p, _) = summary(angles(r.get("truth"), s.get("object"), &covered));
        ok &= m <= BAKE_MEAN_MAX_DEG && p <= BAKE_P99_MAX_DEG;
        msg = format!(
            "against the analytic normals: mean {m:.3}° (max {BAKE_MEAN_MAX_DEG}°), p99 {p:.3}° (max {BAKE_P99_MAX_DEG}°); {msg}"
        );
    }
    let misses = (r.get("misses"), s.get("misses"));
    msg += &format!("; cage misses: {:?} (solution {:?})", misses.1, misses.0);
    Finding::new(ok, msg).with(pictures)
}

/// The baked low-poly against the high-poly itself: FLIP over the pixels both cover.
pub fn against_high_poly(r: &Outcome, s: &Outcome, out: &Path) -> Finding {
    let (Some(high), Some(got)) = (r.images.get("high"), s.images.get("image")) else {
        return Finding::new(false, "no image was rendered".into());
    };
    if high.dimensions() != got.dimensions() {
        return Finding::new(false, "the images differ in size".into());
    }
    let (count, stats, heat) = covered_flip(high, got);
    let pictures = crate::grading::save_pictures("render_against_high_poly", high, got, &heat, out);
    Finding::new(
        count > 1000 && stats.mean <= HIGH_POLY_FLIP_MEAN_MAX,
        format!(
            "the low-poly under your baked map against the high-poly under its own normals, over the {count} pixels both cover: FLIP mean {:.4} (max {HIGH_POLY_FLIP_MEAN_MAX}), p99 {:.3}",
            stats.mean, stats.p99
        ),
    )
    .with(Some(pictures))
}

/// FLIP of `got` against `high` over the pixels both cover (not the black
/// background): how many, their statistics, and the whole heat map.
pub fn covered_flip(
    high: &image::RgbaImage,
    got: &image::RgbaImage,
) -> (usize, crate::compare::FlipStats, image::RgbImage) {
    let (values, heat) = crate::compare::flip_values(high, got);
    let inside = |p: &image::Rgba<u8>| p[0] > 0 || p[1] > 0 || p[2] > 0;
    let mut masked: Vec<f32> = values
        .iter()
        .zip(high.pixels().zip(got.pixels()))
        .filter(|(_, (a, b))| inside(a) && inside(b))
        .map(|(v, _)| *v)
        .collect();
    (masked.len(), crate::compare::stats_of(&mut masked, 0), heat)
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
