//! The lab's checks: each compares the student's record with the exact answer
//! that [`super::expect`] recorded with the reference's outcome (f64: the
//! lobes, the estimator on the same samples, the quadrature over every source
//! texel), and with the reference's record itself for the passes' GL state
//! and for pictures. No check computes an answer of its own.

use super::cases::lobe_of;
use super::given::{self, Lobe};
use super::{cases, render};
use crate::grading::digests;
use crate::grading::{scene_picture, Finding, Mean, Outcome};
use crate::lab::{Check, Verdict};
use glam::{DVec3, Vec3};

pub const RADICAL_TESTS: [(&str, f64); 1] = [("lobes.radical_inverse", 2.0)];
pub const PHONG_TESTS: [(&str, f64); 2] =
    [("lobes.phong_direction", 1.0), ("lobes.phong_pdf", 1.0)];
pub const GGX_TESTS: [(&str, f64); 2] = [("lobes.ggx_direction", 1.0), ("lobes.ggx_pdf", 2.0)];
pub const LEVEL_TESTS: [(&str, f64); 1] = [("prefilter.roughness_of_level", 1.0)];
pub const PASS_TESTS: [(&str, f64); 3] = [
    ("prefilter.passes.attachments", 2.0),
    ("prefilter.passes.viewport", 1.0),
    ("prefilter.passes.restore", 1.0),
];
pub const HAMMERSLEY_TESTS: [(&str, f64); 1] = [("sampling.hammersley", 1.0)];
pub const LOBE_TESTS: [(&str, f64); 2] = [("sampling.lobe_phong", 1.0), ("sampling.lobe_ggx", 1.0)];
pub const ESTIMATOR_TESTS: [(&str, f64); 3] = [
    ("sampling.estimator", 2.0),
    ("sampling.mirror", 1.0),
    ("sampling.converges", 1.0),
];
pub const LOOKUP_TESTS: [(&str, f64); 1] = [("lookup.level", 2.0)];
pub const FIS_TESTS: [(&str, f64); 1] = [("fis.lod", 1.0)];
pub const FIS_ESTIMATOR_TESTS: [(&str, f64); 1] = [("fis.estimator", 1.0)];
pub const REFRACTION_TESTS: [(&str, f64); 2] =
    [("refraction.direction", 1.0), ("refraction.roughness", 1.0)];

pub(super) fn verdict(name: &str, f: Finding) -> Verdict {
    Verdict::of(name, f)
}

/// A count of the cases that break a rule: the test passes where none does.
struct Tally {
    total: usize,
    bad: usize,
    nan: usize,
    first: Option<String>,
}

impl Tally {
    fn new() -> Self {
        Self {
            total: 0,
            bad: 0,
            nan: 0,
            first: None,
        }
    }

    /// One case: `ok`, or a failure described by `why` (the first one kept).
    fn case(&mut self, ok: bool, why: impl FnOnce() -> String) {
        self.total += 1;
        if !ok {
            self.bad += 1;
            if self.first.is_none() {
                self.first = Some(why());
            }
        }
    }

    fn not_finite(&mut self) {
        self.total += 1;
        self.nan += 1;
    }

    fn finding(&self, pass: &str, fail: &str) -> Finding {
        let ok = self.bad == 0 && self.nan == 0 && self.total > 0;
        let nan = if self.nan > 0 {
            format!(" ({} results are NaN or infinite)", self.nan)
        } else {
            String::new()
        };
        let first = self
            .first
            .as_ref()
            .map(|f| format!("; first: {f}"))
            .unwrap_or_default();
        if ok {
            Finding::new(true, format!("all {} cases: {pass}", self.total))
        } else {
            Finding::new(
                false,
                format!(
                    "{} of {} cases: {fail}{nan}{first}",
                    self.bad + self.nan,
                    self.total
                ),
            )
        }
    }
}

/// The reference's answers under `key`, `n` numbers a case, if it holds them
/// for every case; else every test of the probe fails as the grader's fault.
fn answers<'o>(
    reference: &'o Outcome,
    key: &str,
    (cases, n): (usize, usize),
    tests: &[(&str, f64)],
) -> Result<&'o [f64], Vec<Verdict>> {
    let a = reference.truth(key);
    if a.len() == cases * n {
        return Ok(a);
    }
    Err(tests
        .iter()
        .map(|(t, _)| verdict(t, Finding::new(false, crate::grading::no_truth(key))))
        .collect())
}

fn wrong_count(tests: &[(&str, f64)], want: usize, got: usize) -> Vec<Verdict> {
    let m = format!("expected {want} values, got {got}");
    tests
        .iter()
        .map(|(n, _)| verdict(n, Finding::new(false, m.clone())))
        .collect()
}

fn d3(c: &[f32]) -> DVec3 {
    DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)
}

fn finite(c: &[f32]) -> bool {
    c.iter().all(|x| x.is_finite())
}

/// Relative difference of densities, against `1e-6` where the density is ~0.
fn pdf_off(got: f64, want: f64, tol: f64) -> bool {
    (got - want).abs() > tol * want.abs() + 1e-6
}

/// One unit in the last place of an f32 of `x`'s magnitude (x > 0).
fn ulp_f32(x: f64) -> f64 {
    2f64.powi(x.log2().floor() as i32 - 23)
}

/// Task 1a: within one ulp of the exact 32-bit fraction, at its own magnitude
/// (the nearest f32 or a neighbour; 0 exactly for 0): an absolute bound would
/// let the small values of the high bits go (2^-32 for i = 2^31).
pub fn radical_inverse(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let got = student.get("x");
    let cases = cases::radical_cases();
    if got.len() != cases.len() {
        return wrong_count(&RADICAL_TESTS, cases.len(), got.len());
    }
    let exact = match answers(reference, "x", (cases.len(), 1), &RADICAL_TESTS) {
        Ok(a) => a,
        Err(v) => return v,
    };
    let mut t = Tally::new();
    let mut forward = 0;
    for ((i, g), want) in cases.iter().zip(got).zip(exact) {
        if !g.is_finite() {
            t.not_finite();
            continue;
        }
        let want = *want;
        if (*g as f64 - *i as f64 / 4_294_967_296.0).abs() < 6e-8 && *i != i.reverse_bits() {
            forward += 1;
        }
        let close = if want == 0.0 {
            *g == 0.0
        } else {
            (*g as f64 - want).abs() <= ulp_f32(want)
        };
        t.case(close, || {
            format!("i = {i}: expected {want:.3e}, got {g:.3e}")
        });
    }
    let mut f = t.finding(
        "the bits mirrored about the binary point, to one ulp of each value",
        "differ from i's bits mirrored about the binary point (Σ b_k 2^-(k+1))",
    );
    if forward > t.total / 2 {
        f.message.push_str("; they look like i / 2³², the bits in their own order: the radical inverse reverses them");
    }
    vec![verdict(RADICAL_TESTS[0].0, f)]
}

/// Tolerances of the lobes' f32 answers: directions to 1e-4 (cos θ from
/// `u.x^(1/(s+1))` in f32, then `sqrt(1 - c²)`), densities relatively to 3e-3
/// (`c^s` turns c's rounding of 6e-8 into `s · 6e-8`, 6e-4 at s = 10⁴).
const DIRECTION_TOL: f64 = 1e-4;
const PDF_TOL: f64 = 3e-3;

/// The tolerance on a sampled direction whose angle to its lobe's axis has
/// sine `sin_theta`, moved `gain` times as far by the step after (1 for Phong's
/// `l` itself, up to 4 for GGX's `l = 2 (v·h) h - v` from `h`): f32's
/// `sqrt(1 - c²)` carries the few ulps `δ` of `c²` (8 × 2⁻²⁴, its own rounding
/// and `c`'s from `u.x`) as `δ / (2 sin θ)`, and as `√δ` at most where
/// `sin θ < √δ`. Near the axis (`u.x` within 1e-6 of 0 at a small `α` or a
/// large exponent), this is f32's own limit, up to 2.8e-3 for GGX; elsewhere it
/// adds under 1e-5 to [`DIRECTION_TOL`].
pub fn direction_tol(sin_theta: f64, gain: f64) -> f64 {
    let delta = 8.0 * 2f64.powi(-24);
    DIRECTION_TOL + gain * (delta / (2.0 * sin_theta)).min(delta.sqrt())
}

/// The sine of the angle between unit vectors `a` and `b`.
fn sin_between(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length()
}

/// Task 1b against [`truth::phong`].
pub fn phong(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let got = student.get("l");
    let cases = cases::phong_cases();
    if got.len() != cases.len() * 4 {
        return wrong_count(&PHONG_TESTS, cases.len() * 4, got.len());
    }
    let exact = match answers(reference, "l", (cases.len(), 4), &PHONG_TESTS) {
        Ok(a) => a,
        Err(v) => return v,
    };
    let (mut dir, mut pdf) = (Tally::new(), Tally::new());
    for (((u, s), g), w) in cases.iter().zip(got.chunks(4)).zip(exact.chunks(4)) {
        if !finite(g) {
            dir.not_finite();
            pdf.not_finite();
            continue;
        }
        let (l, p) = (DVec3::from_slice(w), w[3]);
        let tol = direction_tol(sin_between(l, DVec3::Z), 1.0);
        dir.case((d3(g) - l).length() <= tol, || {
            format!(
                "u = {u:?}, s = {s}: expected {:?}, got {:?}",
                l.as_vec3(),
                &g[..3]
            )
        });
        pdf.case(!pdf_off(g[3] as f64, p, PDF_TOL), || {
            format!("u = {u:?}, s = {s}: expected {p:.6}, got {}", g[3])
        });
    }
    vec![
        verdict(PHONG_TESTS[0].0, dir.finding("cos θ = (1 - u.x)^(1/(s+1)), φ = 2π u.y, to 1e-4", "directions differ from cos θ = (1 - u.x)^(1/(s+1)), φ = 2π u.y (x = sin θ cos φ, y = sin θ sin φ)")),
        verdict(PHONG_TESTS[1].0, pdf.finding("density (s+1)/(2π) cos^s θ, to 0.3 %", "densities differ from (s+1)/(2π) cos^s θ, the lobe normalised over the hemisphere")),
    ]
}

/// Task 1c against [`truth::ggx`]; densities only where `|v·h| > 1e-3` (below,
/// f32's `v·h` decides the quotient).
pub fn ggx(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let got = student.get("l");
    let cases = cases::ggx_cases();
    if got.len() != cases.len() * 4 {
        return wrong_count(&GGX_TESTS, cases.len() * 4, got.len());
    }
    let exact = match answers(reference, "l", (cases.len(), 6), &GGX_TESTS) {
        Ok(a) => a,
        Err(v) => return v,
    };
    let (mut dir, mut pdf) = (Tally::new(), Tally::new());
    let mut no_jacobian = 0;
    for (((u, a, v), g), w) in cases.iter().zip(got.chunks(4)).zip(exact.chunks(6)) {
        if !finite(g) {
            dir.not_finite();
            pdf.not_finite();
            continue;
        }
        let (l, p) = (DVec3::from_slice(w), w[3]);
        let h = (v.as_dvec3() + l).normalize_or_zero();
        let tol = direction_tol(sin_between(h, DVec3::Z), 4.0);
        dir.case((d3(g) - l).length() <= tol, || {
            format!(
                "u = {u:?}, α = {a}, v = {v:?}: expected {:?}, got {:?}",
                l.as_vec3(),
                &g[..3]
            )
        });
        let (vh, d) = (w[4], w[5]);
        if vh.abs() > 1e-3 {
            if !pdf_off(g[3] as f64, d, PDF_TOL) {
                no_jacobian += 1;
            }
            pdf.case(!pdf_off(g[3] as f64, p, PDF_TOL), || {
                format!(
                    "u = {u:?}, α = {a}, v = {v:?}: expected {p:.6}, got {}",
                    g[3]
                )
            });
        }
    }
    let mut density = pdf.finding(
        "l's density D(h) cos θ_h / (4 |v·h|), to 0.3 %",
        "densities differ from l's density D(h) cos θ_h / (4 |v·h|)",
    );
    if no_jacobian > pdf.total / 2 {
        density.message.push_str("; they are h's density D(h) cos θ_h: the Jacobian 1 / (4 |v·h|) from h to l = reflect(-v, h) is missing");
    }
    vec![
        verdict(GGX_TESTS[0].0, dir.finding("h from cos² θ_h = (1 - u.x)/(1 + (α² - 1) u.x), l = 2 (v·h) h - v, to 1e-4", "directions differ from l = 2 (v·h) h - v, h from cos² θ_h = (1 - u.x)/(1 + (α² - 1) u.x), φ = 2π u.y")),
        verdict(GGX_TESTS[1].0, density),
    ]
}

/// Task 3a: `k / (n - 1)`, 0 for a single level, to 1e-6.
pub fn roughness_of_level(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let got = student.get("roughness");
    let cases = cases::level_cases();
    if got.len() != cases.len() {
        return wrong_count(&LEVEL_TESTS, cases.len(), got.len());
    }
    let exact = match answers(reference, "roughness", (cases.len(), 1), &LEVEL_TESTS) {
        Ok(a) => a,
        Err(v) => return v,
    };
    let mut t = Tally::new();
    for (((k, n), g), want) in cases.iter().zip(got).zip(exact) {
        if !g.is_finite() {
            t.not_finite();
            continue;
        }
        let want = *want;
        t.case((*g as f64 - want).abs() <= 1e-6, || {
            format!("level {k} of {n}: expected {want:.6}, got {g}")
        });
    }
    vec![verdict(
        LEVEL_TESTS[0].0,
        t.finding(
            "roughness level / (levels - 1), 0 at the first level and 1 at the last",
            "differ from level / (levels - 1) (0 at the first level, 1 at the last)",
        ),
    )]
}

pub(super) fn state_at(draw: &[f32], name: &str) -> i64 {
    crate::grading::state_of(&cases::DRAW_STATE, draw, name)
}

/// Task 3b's pieces, for its digests ([`crate::grading::digests`]), keyed by
/// face and level since the draws may come in any order: for the attachments,
/// the draws of no face or level, then for each face and level its number of
/// draws and the state they share (the target's framebuffer or not, the
/// attachment's type, whether it is the target's cube, its face and level;
/// `-1` where it has no draw, `-2` where its draws differ), and whether every
/// texel holds its own draw's clear; for the viewport, whether every draw of
/// each face and level has its level's viewport (a face and level not drawn
/// has none wrong: the attachments' count tells it apart); the state after.
pub fn passes_pieces(o: &Outcome) -> Vec<(&'static str, digests::Pieces)> {
    let b = digests::flag;
    let (size, levels) = (cases::PASS_SIZE, cases::PASS_LEVELS);
    let fbo = o.get("target_fbo").first().copied().unwrap_or(-1.0) as i64;
    let draws: Vec<&[f32]> = o.get("draws").chunks(cases::DRAW_STATE.len()).collect();
    let slot_of = |d: &[f32]| {
        let (face, level) = (state_at(d, "face_arg"), state_at(d, "level_arg"));
        ((0..6).contains(&face) && (0..levels as i64).contains(&level))
            .then_some((level * 6 + face) as usize)
    };
    let invalid = draws.iter().filter(|d| slot_of(d).is_none()).count();
    let mut attachments = vec![(
        "draws of no face or level of the map".to_string(),
        invalid as f32,
    )];
    let mut viewport = vec![];
    for slot in 0..6 * levels as usize {
        let (face, level) = (slot % 6, slot / 6);
        let of: Vec<&&[f32]> = draws.iter().filter(|d| slot_of(d) == Some(slot)).collect();
        let state = |d: &[f32]| {
            [
                b(state_at(d, "framebuffer") == fbo),
                state_at(d, "attached_type") as f32,
                state_at(d, "attached_cube") as f32,
                state_at(d, "attached_face") as f32,
                state_at(d, "attached_level") as f32,
            ]
        };
        let shared = match of.split_first() {
            None => [-1.0; 5],
            Some((first, rest)) if rest.iter().all(|d| state(d) == state(first)) => state(first),
            Some(_) => [-2.0; 5],
        };
        let at = format!("face {face} level {level}");
        attachments.push((format!("how many draws of {at}"), of.len() as f32));
        for (what, v) in [
            "framebuffer",
            "attachment type",
            "cube",
            "attached face",
            "attached level",
        ]
        .iter()
        .zip(shared)
        {
            attachments.push((format!("the {what} of the draws of {at}"), v));
        }
        let m = (size >> level).max(1) as i64;
        let right = |d: &&&[f32]| {
            ["viewport_x", "viewport_y", "viewport_w", "viewport_h"]
                .iter()
                .map(|n| state_at(d, n))
                .eq([0, 0, m, m])
        };
        viewport.push((
            format!("the viewport of the draws of {at}"),
            b(of.iter().all(right)),
        ));
    }
    // Each draw clears its attachment to (face + 1, level + 1, 7).
    let texels = o.get("texels");
    let mut want = vec![];
    for level in 0..levels {
        let m = (size >> level).max(1) as usize;
        for face in 0..6 {
            for _ in 0..m * m {
                want.extend([face as f32 + 1.0, level as f32 + 1.0, 7.0]);
            }
        }
    }
    attachments.push((
        "whether every texel of the levels holds its own draw's clear".to_string(),
        b(texels == want.as_slice()),
    ));
    // `target_state`'s order: the framebuffer bound, then the viewport.
    let after = [
        "framebuffer",
        "viewport_x",
        "viewport_y",
        "viewport_w",
        "viewport_h",
    ]
    .iter()
    .enumerate()
    .map(|(k, n)| {
        let v = o.get("after").get(k).copied().unwrap_or(f32::NAN);
        (format!("the {n} after the passes"), v)
    })
    .collect();
    vec![
        (PASS_TESTS[0].0, attachments),
        (PASS_TESTS[1].0, viewport),
        (PASS_TESTS[2].0, after),
    ]
}

/// Task 1d: `i/n` to 1e-6 relatively, the radical inverse to 6e-8.
pub fn hammersley(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let got = student.get("u");
    let cases = cases::hammersley_cases();
    if got.len() != cases.len() * 4 {
        return wrong_count(&HAMMERSLEY_TESTS, cases.len() * 4, got.len());
    }
    let exact = match answers(reference, "u", (cases.len(), 2), &HAMMERSLEY_TESTS) {
        Ok(a) => a,
        Err(v) => return v,
    };
    let mut t = Tally::new();
    for (((i, n), g), w) in cases.iter().zip(got.chunks(4)).zip(exact.chunks(2)) {
        if !finite(g) {
            t.not_finite();
            continue;
        }
        let want = glam::DVec2::new(w[0], w[1]);
        let ok = (g[0] as f64 - want.x).abs() <= 1e-6 * want.x + 1e-7
            && (g[1] as f64 - want.y).abs() <= 6e-8;
        t.case(ok, || {
            format!(
                "i = {i}, n = {n}: expected ({:.8}, {:.8}), got ({}, {})",
                want.x, want.y, g[0], g[1]
            )
        });
    }
    vec![verdict(
        HAMMERSLEY_TESTS[0].0,
        t.finding(
            "(i/n, radical inverse of i)",
            "differ from (i/n, the radical inverse of i: its 32 bits reversed, over 2³²)",
        ),
    )]
}

/// Task 1e against [`truth::lobe_sample`], each lobe apart.
pub fn lobe_sample(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let got = student.get("l");
    let cases = cases::lobe_cases();
    if got.len() != cases.len() * 4 {
        return wrong_count(&LOBE_TESTS, cases.len() * 4, got.len());
    }
    let exact = match answers(reference, "l", (cases.len(), 5), &LOBE_TESTS) {
        Ok(a) => a,
        Err(v) => return v,
    };
    let mut tallies = [Tally::new(), Tally::new()];
    for (((s, n, v), g), w) in cases.iter().zip(got.chunks(4)).zip(exact.chunks(5)) {
        let lobe = lobe_of(s.z);
        let t = &mut tallies[lobe.code() as usize];
        if !finite(g) {
            t.not_finite();
            continue;
        }
        let (l, p, vh) = (DVec3::from_slice(w), w[3], w[4]);
        let pdf_ok = lobe == Lobe::Ggx && vh.abs() <= 1e-3 || !pdf_off(g[3] as f64, p, PDF_TOL);
        // About r = 2 (n·v) n - v for Phong, h about n for GGX.
        let (nd, vd) = (n.as_dvec3(), v.as_dvec3());
        let sin_theta = match lobe {
            Lobe::Phong => sin_between(l, (2.0 * nd.dot(vd) * nd - vd).normalize()),
            Lobe::Ggx => sin_between((vd + l).normalize_or_zero(), nd),
        };
        let tol =
            DIRECTION_TOL + direction_tol(sin_theta, if lobe == Lobe::Ggx { 4.0 } else { 1.0 });
        t.case((d3(g) - l).length() <= tol && pdf_ok, || format!("u = ({}, {}), roughness {}, n = {n:?}, v = {v:?}: expected {:?} of density {p:.5}, got {g:?}", s.x, s.y, s.w, l.as_vec3()));
    }
    let [phong, ggx] = tallies;
    vec![
        verdict(LOBE_TESTS[0].0, phong.finding("Phong about r = 2 (n·v) n - v in lobe_frame(r), exponent phong_exponent(roughness)", "differ from Phong's sample about r = 2 (n·v) n - v in lobe_frame(r) with phong_exponent(roughness), or its density")),
        verdict(LOBE_TESTS[1].0, ggx.finding("GGX's h in lobe_frame(n), α = ggx_alpha(roughness), l = 2 (v·h) h - v", "differ from GGX's sample (h in lobe_frame(n), α = ggx_alpha(roughness), l = 2 (v·h) h - v) or its density D(h) (n·h) / (4 |v·h|)")),
    ]
}

/// The estimator's tolerance: f32 sums of up to 64 terms of radiance ~1-5
/// with f32 directions, against f64: 2e-3 relative covers both.
const ESTIMATE_TOL: f64 = 2e-3;

/// Cases of `(n, v, settings)` against the estimates recorded with the
/// probe's radiance ([`super::expect::estimates`]), those of a lobe or the
/// mirror's (`mirror`).
fn estimates(
    cases: &[(Vec3, Vec3, glam::Vec4)],
    got: &[f32],
    exact: &[f64],
    mirror: bool,
) -> Tally {
    let mut t = Tally::new();
    for (((n, v, s), g), w) in cases.iter().zip(got.chunks(4)).zip(exact.chunks(3)) {
        if (s.x == 0.0) != mirror {
            continue;
        }
        if !finite(g) {
            t.not_finite();
            continue;
        }
        let want = DVec3::from_slice(w);
        t.case(given::relative_error(d3(g), want, 0.0) <= ESTIMATE_TOL, || format!("n = {n:?}, v = {v:?}, roughness {}, {} lobe, {} samples{}: expected {:?}, got {:?}", s.x, lobe_of(s.y).name(), s.z, if s.w > 0.0 { format!(", filtered for {}²", s.w) } else { String::new() }, want.as_vec3(), &g[..3]));
    }
    t
}

/// Task 2: the estimator on the same samples as the CPU's (2e-3), the mirror
/// exactly one look-up (1e-5), and 1024 samples within 2 % of the quadrature.
pub fn estimator(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let (got, converged) = (student.get("c"), student.get("converged"));
    let (cases, far) = (cases::estimator_cases(false), cases::converge_cases());
    if got.len() != cases.len() * 4 || converged.len() != far.len() * 4 {
        return wrong_count(&ESTIMATOR_TESTS, cases.len() * 4, got.len());
    }
    let (exact, integrals) = match (
        answers(reference, "c", (cases.len(), 3), &ESTIMATOR_TESTS),
        answers(reference, "converged", (far.len(), 3), &ESTIMATOR_TESTS),
    ) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(v), _) | (_, Err(v)) => return v,
    };
    let lobe = estimates(&cases, got, exact, false);
    let mirror = {
        let mut t = Tally::new();
        for ((n, v, _), g, w) in cases
            .iter()
            .zip(got.chunks(4))
            .zip(exact.chunks(3))
            .map(|((c, g), w)| (c, g, w))
            .filter(|(c, _, _)| c.2.x == 0.0)
        {
            let want = DVec3::from_slice(w);
            t.case(finite(g) && given::relative_error(d3(g), want, 0.0) <= 1e-5, || format!("n = {n:?}, v = {v:?}: expected radiance(2 (n·v) n - v, 0) = {:?}, got {:?}", want.as_vec3(), &g[..3]));
        }
        t
    };
    let mut conv = Tally::new();
    for (((n, v, s), g), w) in far.iter().zip(converged.chunks(4)).zip(integrals.chunks(3)) {
        if !finite(g) {
            conv.not_finite();
            continue;
        }
        let want = DVec3::from_slice(w);
        conv.case(given::relative_error(d3(g), want, 0.0) <= 0.02, || format!("n = {n:?}, v = {v:?}, roughness {}, {} lobe: the integral is {:?}, 1024 samples give {:?}", s.x, lobe_of(s.y).name(), want.as_vec3(), &g[..3]));
    }
    vec![
        verdict(ESTIMATOR_TESTS[0].0, lobe.finding("Σ radiance(l) (n·l) / Σ (n·l) over the Hammersley samples with n·l > 0, to 0.2 %", "differ from Σ radiance(l, 0) (n·l) / Σ (n·l) over the count Hammersley samples of the lobe, those with n·l <= 0 left out")),
        verdict(ESTIMATOR_TESTS[1].0, mirror.finding("roughness 0: radiance(2 (n·v) n - v, 0), one look-up", "roughness 0 is not radiance(2 (n·v) n - v, 0) (a mirror samples no lobe)")),
        verdict(ESTIMATOR_TESTS[2].0, conv.finding("1024 samples within 2 % of the lobe's integral over every direction", "1024 samples are more than 2 % from the lobe's integral over every direction (weight D(h)(n·h)/(4 v·h) · (n·l) for GGX, cos^s(r·l) · (n·l) for Phong)")),
    ]
}

/// Task 4 within task 2: the same estimator with every sample at its FIS level.
pub fn fis_estimator(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let got = student.get("c");
    let cases = cases::estimator_cases(true);
    if got.len() != cases.len() * 4 {
        return wrong_count(&FIS_ESTIMATOR_TESTS, cases.len() * 4, got.len());
    }
    let exact = match answers(reference, "c", (cases.len(), 3), &FIS_ESTIMATOR_TESTS) {
        Ok(a) => a,
        Err(v) => return v,
    };
    let t = estimates(&cases, got, exact, false);
    vec![verdict(FIS_ESTIMATOR_TESTS[0].0, t.finding("each sample at radiance(l, fis_lod(pdf, count, filter_size)), to 0.2 %", "differ from the estimator with each sample read at lod = fis_lod(its pdf, count, filter_size)"))]
}

/// Task 3c: `10 · roughness · (levels - 1) + 5` in red and blue, to 0.06
/// (llvmpipe's trilinear weights are 8-bit: 10/256 = 0.04 at worst); in green,
/// the index of the face `r` points into, where the coarser level's footprint
/// stays a texel inside that face (seamless filtering mixes faces nearer).
pub fn lookup(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let got = student.get("c");
    let cases = cases::lookup_cases();
    if got.len() != cases.len() * 4 {
        return wrong_count(&LOOKUP_TESTS, cases.len() * 4, got.len());
    }
    let exact = match answers(reference, "c", (cases.len(), 4), &LOOKUP_TESTS) {
        Ok(a) => a,
        Err(v) => return v,
    };
    let mut t = Tally::new();
    let mut off_by_one = 0;
    for (((r, s), g), w) in cases.iter().zip(got.chunks(4)).zip(exact.chunks(4)) {
        if !finite(g) {
            t.not_finite();
            continue;
        }
        let (want, face, inside, mapped) = (w[0], w[1], w[2] == 1.0, w[3]);
        let lod = (want - 5.0) / 10.0;
        if (g[0] as f64 - mapped).abs() <= 0.06 && (mapped - want).abs() > 0.5 {
            off_by_one += 1;
        }
        let face_ok = !inside || (g[1] as f64 - face).abs() <= 1e-3;
        let level_ok = [0, 2].iter().all(|&k| (g[k] as f64 - want).abs() <= 0.06);
        t.case(level_ok && face_ok, || format!("r = {r:?}, roughness {}, {} levels: expected level {lod:.3} (value {want:.2}) of face {face}, got {:?}", s.x, s.y, &g[..3]));
    }
    let mut f = t.finding("textureLod at roughness · (levels - 1) in direction r, linear values kept", "differ from textureLod(prefiltered, r, roughness · (levels - 1)) (in direction r, linear HDR, trilinear between levels)");
    if off_by_one > 0 && !f.passed {
        f.message.push_str(&format!(
            "; {off_by_one} of them read level roughness · levels: the last level is levels - 1"
        ));
    }
    vec![verdict(LOOKUP_TESTS[0].0, f)]
}

/// Task 4 against [`truth::fis_lod`], to 1e-4 levels.
pub fn fis_lod(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let got = student.get("lod");
    let cases = cases::fis_cases();
    if got.len() != cases.len() * 4 {
        return wrong_count(&FIS_TESTS, cases.len() * 4, got.len());
    }
    let exact = match answers(reference, "lod", (cases.len(), 1), &FIS_TESTS) {
        Ok(a) => a,
        Err(v) => return v,
    };
    let mut t = Tally::new();
    for ((c, g), want) in cases.iter().zip(got.chunks(4)).zip(exact) {
        if !g[0].is_finite() {
            t.not_finite();
            continue;
        }
        let want = *want;
        t.case((g[0] as f64 - want).abs() <= 1e-4 * want.max(1.0), || {
            format!(
                "pdf {}, {} samples, {}² faces: expected {want:.5}, got {}",
                c.x, c.y, c.z, g[0]
            )
        });
    }
    vec![verdict(FIS_TESTS[0].0, t.finding("max(½ log₂(Ω_s/Ω_p) - 1, 0), Ω_s = 1/(count·pdf), Ω_p = 4π/(6 size²)", "differ from max(½ log₂(Ω_s/Ω_p) - 1, 0) with Ω_s = 1/(count · pdf) and Ω_p = 4π/(6 size²), a texel's mean solid angle"))]
}

/// Task 5: GLSL's `refract(-v, n, 1/ior)` (or the reflection past the critical
/// angle) to 1e-5, and the roughness `ρ sqrt(|1 - 1/ior| / 2)` (ρ where reflected).
pub fn refraction(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let got = student.get("t");
    let cases = cases::refraction_cases();
    if got.len() != cases.len() * 4 {
        return wrong_count(&REFRACTION_TESTS, cases.len() * 4, got.len());
    }
    let exact = match answers(reference, "t", (cases.len(), 5), &REFRACTION_TESTS) {
        Ok(a) => a,
        Err(v) => return v,
    };
    let (mut dir, mut rough) = (Tally::new(), Tally::new());
    for (((v, n, s), g), w) in cases.iter().zip(got.chunks(4)).zip(exact.chunks(5)) {
        if !finite(g) {
            dir.not_finite();
            rough.not_finite();
            continue;
        }
        if w[4].abs() < 1e-5 {
            continue;
        }
        let (t, r) = (DVec3::from_slice(w), w[3]);
        dir.case((d3(g) - t).length() <= 1e-5, || {
            format!(
                "v = {v:?}, n = {n:?}, ior {}: expected {:?}, got {:?}",
                s.x,
                t.as_vec3(),
                &g[..3]
            )
        });
        rough.case((g[3] as f64 - r).abs() <= 1e-5, || {
            format!(
                "ior {}, roughness {}: expected {r:.6}, got {}",
                s.x, s.y, g[3]
            )
        });
    }
    vec![
        verdict(REFRACTION_TESTS[0].0, dir.finding("refract(-v, n, 1/ior), reflect(-v, n) past the critical angle", "differ from refract(-v, n, 1/ior) (into the object), or reflect(-v, n) past the critical angle")),
        verdict(REFRACTION_TESTS[1].0, rough.finding("roughness ρ sqrt(|1 - 1/ior| / 2), ρ where reflected", "differ from the refracted lobe's roughness ρ sqrt(|1 - 1/ior| / 2) (ρ itself where the light is reflected)")),
    ]
}

/// Per level, the mean relative error of a record's prefiltered map against
/// the quadrature that [`super::expect::prefiltered`] recorded (`truth`: the
/// levels, then the floor, a thousandth of the source's mean), and its count of
/// values that are not finite.
pub fn level_errors(
    o: &Outcome,
    truth: &[f64],
    scene: &render::Scene,
) -> Option<(Vec<f64>, usize)> {
    let lengths = cases::level_lengths(scene);
    let total: usize = lengths.iter().sum();
    let got = o.get("levels");
    if got.len() != total || truth.len() != total + 1 {
        return None;
    }
    let floor = truth[total];
    let (mut at, mut nan) = (0, 0);
    let errors = lengths
        .iter()
        .map(|&n| {
            let (part, level) = (&got[at..at + n], &truth[at..at + n]);
            at += n;
            let mut sum = 0.0;
            for (g, w) in part.chunks(3).zip(level.chunks(3)) {
                if !finite(g) {
                    nan += 1;
                    continue;
                }
                sum += given::relative_error(d3(g), DVec3::from_slice(w), floor);
            }
            sum / (n / 3) as f64
        })
        .collect();
    Some((errors, nan))
}

/// The sampled scene's pixels against the quadrature of the true,
/// view-dependent lobe (times the exposure) that [`super::expect::pixels`]
/// recorded (`truth`): the mean relative error and the pixels counted.
pub fn pixel_error(o: &Outcome, truth: &[f64]) -> Option<(f64, usize, usize)> {
    let got = o.get("pixels");
    let pixels = cases::truth_pixels().count();
    if got.len() != pixels * 3 || truth.len() != pixels * 4 {
        return None;
    }
    let mut mean = Mean::default();
    for (g, w) in got.chunks(3).zip(truth.chunks(4)) {
        if w[0] != 1.0 {
            continue;
        }
        if finite(g) {
            mean.add(given::relative_error(
                d3(g),
                DVec3::from_slice(&w[1..]),
                1e-3,
            ));
        } else {
            mean.unusable();
        }
    }
    Some(mean.summary())
}

/// A scene: the picture against the reference's (FLIP, no NaN pixel); and
/// against the quadrature: the prefiltered map level by level, or the sampled
/// pixels, within 1.1 times the reference's own error plus 0.5 % (the task
/// fixes the samples, so the same code has the same error up to f32 rounding,
/// about 1e-4; a wrong weight, level or lobe adds to it), no value NaN or infinite.
pub fn scene(c: &Check, name: &str) -> (Finding, Option<Finding>) {
    let image = scene_picture(c, name);
    let Some(scene) = render::scene(name) else {
        return (
            image,
            Some(Finding::new(false, format!("no scene `{name}`"))),
        );
    };
    let exact = c.reference.truth("scene");
    if exact.is_empty() {
        return (
            image,
            Some(Finding::new(false, crate::grading::no_truth("scene"))),
        );
    }
    let truth = if scene.prefilters() {
        match [c.reference, c.student].map(|o| level_errors(o, exact, &scene)) {
            [Some((r, _)), Some((s, nan))] => {
                let over: Vec<String> = r
                    .iter()
                    .zip(&s)
                    .enumerate()
                    .filter(|(_, (r, s))| s.is_nan() || **s > 1.1 * **r + 0.005)
                    .map(|(k, (r, s))| {
                        format!(
                            "level {k}: {:.2} % (the reference's {:.2} %, at most {:.2} %)",
                            s * 100.0,
                            r * 100.0,
                            (1.1 * r + 0.005) * 100.0
                        )
                    })
                    .collect();
                let levels = s
                    .iter()
                    .map(|e| format!("{:.2}", e * 100.0))
                    .collect::<Vec<_>>()
                    .join(", ");
                if over.is_empty() && nan == 0 {
                    Finding::new(true, format!("the prefiltered map's mean relative error against the quadrature, level by level: {levels} % (each within 1.1 times the reference's plus 0.5 %)"))
                } else {
                    Finding::new(false, format!("the prefiltered map against the quadrature: {} of {} levels too far: {}; {nan} values NaN or infinite", over.len(), s.len(), over.join("; ")))
                }
            }
            _ => Finding::new(
                false,
                "no prefiltered map of the expected size was recorded".into(),
            ),
        }
    } else {
        match [c.reference, c.student].map(|o| pixel_error(o, exact)) {
            [Some((r, _, _)), Some((s, count, nan))] => {
                let bound = 1.1 * r + 0.005;
                Finding::new(s <= bound && nan == 0, format!("mean relative error against the quadrature of the view-dependent lobe {:.2} % over {count} pixels (the reference's {:.2} %, at most {:.2} %); {nan} pixels NaN or infinite", s * 100.0, r * 100.0, bound * 100.0))
            }
            _ => Finding::new(false, "no pixels of the expected size were recorded".into()),
        }
    };
    (image, Some(truth))
}
