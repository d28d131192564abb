//! The lab's checks: each compares the student's record with the exact answer
//! that [`super::expect`] recorded with the reference's outcome (f64, from the
//! slide, Bec 1997 and Fresnel's equations, the ray-traced scenes), and with the
//! reference's record itself for the GL state of a pass and for pictures. No
//! check computes an answer of its own.

use super::{cases, render};
use crate::grading::digests::{self, Pieces};
use crate::grading::{scene_picture, state_of, Finding, Mean, Outcome};
use crate::lab::{Check, Verdict};
use glam::{DVec3, Vec3};

fn verdict(name: &str, f: Finding) -> Verdict {
    Verdict::of(name, f)
}

fn d3(c: &[f32]) -> DVec3 {
    DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)
}

/// The vector of a recorded `[x, y, z, present]`, if present.
fn present(w: &[f64]) -> Option<DVec3> {
    (w.len() == 4 && w[3] == 1.0).then(|| DVec3::new(w[0], w[1], w[2]))
}

/// Every test of a probe failed for want of the reference's answers under `key`.
fn no_truth(tests: &[&str], key: &str) -> Vec<Verdict> {
    tests
        .iter()
        .map(|t| verdict(t, Finding::new(false, crate::grading::no_truth(key))))
        .collect()
}

/// The answers recorded for [`cases::refract_cases`]: each case's radicand and
/// Bec's `t` ([`super::expect::bec`]).
struct Exact<'o> {
    k2: &'o [f64],
    t: &'o [f64],
}

impl<'o> Exact<'o> {
    fn of(reference: &'o Outcome, cases: usize) -> Option<Self> {
        let (k2, t) = (reference.truth("k2"), reference.truth("t"));
        (k2.len() == cases && t.len() == 4 * cases).then_some(Self { k2, t })
    }

    fn t(&self, k: usize) -> Option<DVec3> {
        present(&self.t[4 * k..4 * k + 4])
    }
}

/// Where `|1 + (w - i)(w + i)|` is below this, f32 cannot tell refraction from
/// total internal reflection: either answer is taken there (finite).
pub const UNDECIDED: f64 = 1e-5;

/// The tolerance on Bec's `t` for a case of radicand `k²`: unit f32 inputs and
/// `i <= 2.42` leave an error of about 2e-6 in `k²` (its terms reach `i² ≈ 5.9`),
/// which the square root turns into `1e-6 / k`; 1e-5 covers the rest.
pub fn bec_tolerance(radicand: f64) -> f64 {
    1e-5 + 2e-6 / radicand.max(1e-12).sqrt()
}

/// Task 1a's tests and points.
pub const REFRACT_TESTS: [(&str, f64); 4] = [
    ("refract.formula", 2.0),
    ("refract.snell", 1.0),
    ("refract.total_internal", 2.0),
    ("refract.unit_ratio", 1.0),
];

/// Task 1a on [`cases::refract_cases`]: Bec's `t` in f64; Snell's law on the
/// angles (`sin θ₂ = i sin θ₁`, `t` in the plane of `v` and `n`, on the far
/// side, unit); `None` exactly where the radicand is negative; and `t = -v`
/// exactly where `i = 1`, where f32's `1 + (w - 1)(w + 1)` cancels at grazing.
pub fn refract(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let got = student.get("t");
    let cases = cases::refract_cases();
    let Some(exact) = Exact::of(reference, cases.len()) else {
        return no_truth(&REFRACT_TESTS.map(|t| t.0), "t");
    };
    let (mut formula, mut snell, mut none_wrong, mut some_wrong, mut nan) = (0, 0, 0, 0, 0);
    let (mut unit_bad, mut unit_count) = (0, 0);
    let same_medium = reference.truth("same_medium");
    let mut first_formula = None;
    let mut graded = 0;
    for (k, (case, g)) in cases.iter().zip(got.chunks(4)).enumerate() {
        let (k2, bec) = (exact.k2[k], exact.t(k));
        let (v, n, i) = (case.0.as_dvec3(), case.1.as_dvec3(), case.2 as f64);
        let present = g[3] == 1.0;
        if g.iter().any(|x| !x.is_finite()) {
            nan += 1;
            continue;
        }
        if case.2 == 1.0 {
            let want = same_medium.get(3 * unit_count..3 * unit_count + 3);
            unit_count += 1;
            if !present || want.is_none_or(|w| (d3(g) - DVec3::from_slice(w)).length() > 1e-7) {
                unit_bad += 1;
            }
        }
        if k2.abs() < UNDECIDED {
            continue;
        }
        graded += 1;
        if k2 < 0.0 {
            none_wrong += usize::from(present);
            continue;
        }
        if !present {
            some_wrong += 1;
            continue;
        }
        let t = d3(g);
        let Some(want) = bec else {
            formula += 1;
            continue;
        };
        let tol = bec_tolerance(k2);
        if (t - want).length() > tol {
            formula += 1;
            first_formula.get_or_insert(format!(
                "v = {:?}, n = {:?}, i = {}: expected {:?}, got {:?}",
                case.0,
                case.1,
                case.2,
                want.as_vec3(),
                t.as_vec3()
            ));
        }
        let (sin1, sin2) = (v.cross(n).length(), t.cross(n).length());
        let plane = t.dot(v.cross(n).normalize_or_zero()).abs();
        if (sin2 - i * sin1).abs() > tol
            || plane > tol
            || (t.length() - 1.0).abs() > tol
            || t.dot(n) > tol
        {
            snell += 1;
        }
    }
    let nan_note = if nan > 0 {
        format!(" ({nan} results are NaN or infinite)")
    } else {
        String::new()
    };
    let decided = exact.k2.iter().filter(|k2| **k2 >= UNDECIDED).count();
    let hint = inverted_hint(reference, &cases, got);
    vec![
        verdict(
            REFRACT_TESTS[0].0,
            Finding::either(
                formula == 0 && nan == 0,
                format!("all {decided} refracted cases equal t = (w - k) n - i v in f64, each within its tolerance"),
                format!("{formula} of {decided} refracted cases differ from t = (w - k) n - i v, w = i (v·n), k = sqrt(1 + (w - i)(w + i)){nan_note}{hint}; first: {}", first_formula.unwrap_or_default()),
            ),
        ),
        verdict(
            REFRACT_TESTS[1].0,
            Finding::either(
                snell == 0 && nan == 0,
                format!("all {decided} refracted cases: sin θ₂ = i sin θ₁, t unit, in the plane of v and n, past the surface"),
                format!("{snell} of {decided} refracted cases break Snell's law as the vector formula needs it (sin θ₂ = (n₁/n₂) sin θ₁, t unit, in the plane of v and n, on the other side of the surface){nan_note}"),
            ),
        ),
        verdict(
            REFRACT_TESTS[2].0,
            Finding::either(
                none_wrong + some_wrong == 0 && nan == 0,
                format!("None exactly where 1 + (w - i)(w + i) < 0, over {graded} cases (those within {UNDECIDED:e} of 0 excepted)"),
                format!("{none_wrong} cases past the critical angle return a vector (there is no refracted ray where 1 + (w - i)(w + i) < 0: return None); {some_wrong} refracted cases return None{nan_note}"),
            ),
        ),
        verdict(
            REFRACT_TESTS[3].0,
            Finding::either(
                unit_bad == 0,
                format!("i = 1: t = -v to 1e-7 in all {unit_count} cases"),
                format!("{unit_bad} of {unit_count} cases with i = 1 do not give t = -v to 1e-7 (the same medium on both sides does not bend the ray; in f32, 1 + (w - 1)(w + 1) cancels at grazing incidence: return -v there)"),
            ),
        ),
    ]
}

/// "; it looks like i is n₂/n₁" where the student's results match Bec's with `1/i`.
fn inverted_hint(reference: &Outcome, cases: &[(Vec3, Vec3, f32)], got: &[f32]) -> String {
    let mut matched = 0;
    let mut decided = 0;
    let inverted = reference.truth("inverted");
    for (w, g) in inverted.chunks(4).zip(got.chunks(4)) {
        let Some(want) = present(w) else {
            continue;
        };
        decided += 1;
        if g[3] == 1.0 && (d3(g) - want).length() < 1e-3 {
            matched += 1;
        }
    }
    if decided > 0 && matched * 10 >= decided * 9 && cases.iter().any(|c| c.2 != 1.0) {
        "; it looks like the ratio is inverted: i = n₁/n₂, n₁ on v's side (the slide's Snell line has it the other way round, see the handout's erratum)".into()
    } else {
        String::new()
    }
}

/// Task 1b on the GPU: against Bec in f64 (the zero vector past the critical
/// angle), and against GLSL's own `refract(-v, n, i)` on the same GPU (the
/// reference's record), each to twice task 1a's tolerance (GLSL's square root
/// may be an inverse square root times `x`).
pub fn bec_glsl(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let cases = cases::refract_cases();
    let Some(exact) = Exact::of(reference, cases.len()) else {
        return no_truth(&["refract.glsl_formula", "refract.glsl_builtin"], "t");
    };
    let (got, builtin) = (student.get("t"), student.get("builtin"));
    let bad_len = got.len() != cases.len() * 4 || builtin.len() != cases.len() * 4;
    let (mut formula, mut zero_wrong, mut against, mut nan, mut graded) = (0, 0, 0, 0, 0);
    let (mut unit_bad, mut unit_count) = (0, 0);
    let same_medium = reference.truth("same_medium");
    if !bad_len {
        for (k, ((case, g), b)) in cases
            .iter()
            .zip(got.chunks(4))
            .zip(builtin.chunks(4))
            .enumerate()
        {
            let (k2, bec) = (exact.k2[k], exact.t(k));
            if g.iter().any(|x| !x.is_finite()) {
                nan += 1;
                continue;
            }
            if case.2 == 1.0 {
                let want = same_medium.get(3 * unit_count..3 * unit_count + 3);
                unit_count += 1;
                if want.is_none_or(|w| (d3(g) - DVec3::from_slice(w)).length() > 1e-6) {
                    unit_bad += 1;
                }
            }
            if k2.abs() < UNDECIDED {
                continue;
            }
            graded += 1;
            let tol = 2.0 * bec_tolerance(k2);
            let (t, b) = (d3(g), d3(b));
            match bec {
                None => zero_wrong += usize::from(t != DVec3::ZERO),
                Some(want) => formula += usize::from((t - want).length() > tol),
            }
            against +=
                usize::from((t - b).length() > tol || (t == DVec3::ZERO) != (b == DVec3::ZERO));
        }
    }
    let nan_note = if nan > 0 {
        format!("; {nan} results are NaN or infinite")
    } else {
        String::new()
    };
    let (ok_formula, ok_builtin) = (
        !bad_len && formula + zero_wrong + unit_bad + nan == 0,
        !bad_len && against + nan == 0,
    );
    let unit_note = if unit_bad > 0 {
        format!("; {unit_bad} cases with i = 1 are not -v to 1e-6 (return -v: the formula cancels at grazing)")
    } else {
        String::new()
    };
    vec![
        verdict(
            "refract.glsl_formula",
            Finding::either(
                ok_formula,
                format!("all {graded} cases equal Bec's t, the zero vector past the critical angle, -v where i = 1"),
                format!("{formula} refracted cases differ from t = (w - k) n - i v; {zero_wrong} cases past the critical angle are not the zero vector (as GLSL's refract returns){unit_note}{nan_note}"),
            ),
        ),
        verdict(
            "refract.glsl_builtin",
            Finding::either(
                ok_builtin,
                format!("all {graded} cases equal GLSL's refract(-v, n, i) on this GPU"),
                format!("{against} of {graded} cases differ from GLSL's refract(-v, n, i) (its incident vector goes towards the surface: -v){nan_note}"),
            ),
        ),
    ]
}

/// Task 2: where there is a refracted ray, Bec's; past the critical angle the
/// mirror direction `reflect(-v, n)`, never the zero vector.
pub fn transmitted(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let cases = cases::refract_cases();
    let tests = ["transmitted.refraction", "transmitted.total_internal"];
    let Some(exact) = Exact::of(reference, cases.len()) else {
        return no_truth(&tests, "t");
    };
    let mirror = reference.truth("mirror");
    if mirror.len() != 3 * cases.len() {
        return no_truth(&tests, "mirror");
    }
    let got = student.get("t");
    let bad_len = got.len() != cases.len() * 4;
    let (mut refracted, mut n_refracted, mut reflected, mut zero, mut n_tir) = (0, 0, 0, 0, 0);
    if !bad_len {
        for (k, g) in got.chunks(4).enumerate() {
            let k2 = exact.k2[k];
            let t = d3(g);
            if k2 > UNDECIDED {
                n_refracted += 1;
                refracted += usize::from(exact.t(k).is_none_or(|want| {
                    !t.is_finite() || (t - want).length() > 2.0 * bec_tolerance(k2)
                }));
            } else if k2 < -UNDECIDED {
                n_tir += 1;
                zero += usize::from(t == DVec3::ZERO);
                let want = DVec3::from_slice(&mirror[3 * k..3 * k + 3]);
                reflected += usize::from(!t.is_finite() || (t - want).length() > 1e-5);
            }
        }
    }
    vec![
        verdict(
            "transmitted.refraction",
            Finding::either(
                !bad_len && refracted == 0,
                format!("all {n_refracted} cases with a refracted ray give Bec's t"),
                format!("{refracted} of {n_refracted} cases with a refracted ray do not give Bec's t"),
            ),
        ),
        verdict(
            "transmitted.total_internal",
            Finding::either(
                !bad_len && reflected == 0,
                format!("all {n_tir} cases past the critical angle give reflect(-v, n)"),
                format!("{reflected} of {n_tir} cases past the critical angle do not give the reflected direction reflect(-v, n){}", if zero > 0 { format!("; {zero} give the zero vector, which texture(cube, vec3(0)) would look up") } else { String::new() }),
            ),
        ),
    ]
}

/// Task 3a (`schlick`) or 3b on [`cases::fresnel_cases`], entering (`n₁ <=
/// n₂`) and leaving: within 2e-6 of the f64 value entering, 2e-5 leaving (the
/// cases keep `cos θ₂ >= 0.03`, where f32's square root adds at most 1e-6 to
/// it and `(1 - c)⁵` five times that), 1 past the critical angle.
pub fn fresnel(reference: &Outcome, student: &Outcome, schlick: bool) -> [Finding; 2] {
    let cases = cases::fresnel_cases();
    let (exact, past) = (reference.truth("f"), reference.truth("past_critical"));
    if exact.len() != cases.len() || past.len() != cases.len() {
        return std::array::from_fn(|_| Finding::new(false, crate::grading::no_truth("f")));
    }
    let got = student.get("f");
    let what = if schlick {
        "Schlick's F₀ + (1 - F₀)(1 - c)⁵, F₀ = ((n₁ - n₂)/(n₁ + n₂))²"
    } else {
        "Fresnel's (R_s + R_p) / 2"
    };
    let mut bad = [0usize; 2];
    let mut count = [0usize; 2];
    let mut tir_bad = 0;
    let mut first: [Option<String>; 2] = [None, None];
    for (((c, n1, n2), g), (want, past)) in cases.iter().zip(got).zip(exact.iter().zip(past)) {
        let leaving = usize::from(n1 > n2);
        let want = *want;
        let tol = if leaving == 1 { 2e-5 } else { 2e-6 };
        count[leaving] += 1;
        if !g.is_finite() || (*g as f64 - want).abs() > tol {
            bad[leaving] += 1;
            tir_bad += usize::from(*past == 1.0);
            first[leaving].get_or_insert(format!(
                "cos θ = {c}, n₁ = {n1}, n₂ = {n2}: expected {want:.6}, got {g}"
            ));
        }
    }
    let side = [
        "entering a denser medium (n₁ <= n₂)",
        "leaving it (n₁ > n₂; c is then cos θ₂)",
    ];
    std::array::from_fn(|k| {
        let tir = if k == 1 && tir_bad > 0 {
            format!("; {tir_bad} past the critical angle are not 1 (all the light is reflected)")
        } else {
            String::new()
        };
        Finding::either(
            bad[k] == 0,
            format!("{what}: all {} cases {}", count[k], side[k]),
            format!(
                "{} of {} cases {} differ from {what}{tir}; first: {}",
                bad[k],
                count[k],
                side[k],
                first[k].clone().unwrap_or_default()
            ),
        )
    })
}

/// Task 3c: `mix(refracted, reflected, F)`, `F` Schlick's with the cosine
/// clamped to [0, 1] (the cases hold cosines a little outside it, as
/// interpolation gives), to 1e-5 of the colour's size (f32's `pow` and `mix`).
pub fn fresnel_mix(reference: &Outcome, student: &Outcome) -> Finding {
    let cases = cases::mix_cases();
    let exact = reference.truth("c");
    if exact.len() != 3 * cases.len() {
        return Finding::new(false, crate::grading::no_truth("c"));
    }
    let got = student.get("c");
    let bad = exact
        .chunks(3)
        .zip(got.chunks(4))
        .filter(|(want, g)| {
            let want = DVec3::from_slice(want);
            let g = d3(g);
            !g.is_finite() || (g - want).length() > 1e-5 * want.length().max(1.0)
        })
        .count();
    Finding::either(
        bad == 0,
        format!("all {} cases mix the lookups by Schlick's F", cases.len()),
        format!("{bad} of {} cases differ from mix(refracted, reflected, F), F = F₀ + (1 - F₀)(1 - cos θ)⁵, F₀ = ((n₁ - n₂)/(n₁ + n₂))², cos θ clamped to [0, 1]", cases.len()),
    )
}

/// Task 4: `v = -normalize(p)`, `n` normalised and turned to `v`'s side,
/// `i = 1 / ior`: Bec's `t` to 2e-5 (GLSL's `normalize`); the normals facing
/// away from the eye graded apart.
pub fn one_interface(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let cases = cases::one_cases();
    let answers = ["t"]
        .iter()
        .chain(&cases::ONE_SLIPS)
        .map(|k| reference.truth(k));
    let answers: Vec<&[f64]> = answers.collect();
    if let Some(k) = answers.iter().position(|a| a.len() != 4 * cases.len()) {
        let key = ["t"]
            .iter()
            .chain(&cases::ONE_SLIPS)
            .nth(k)
            .copied()
            .unwrap_or("t");
        return no_truth(&["one_interface.direction", "one_interface.facing"], key);
    }
    let at = |a: usize, k: usize| present(&answers[a][4 * k..4 * k + 4]);
    let got = student.get("t");
    let bad_len = got.len() != cases.len() * 4;
    let mut bad = [0usize; 2];
    let mut count = [0usize; 2];
    let mut like = [0usize; 2];
    if !bad_len {
        for (k, g) in got.chunks(4).enumerate() {
            let facing_away = usize::from(k % 10 == 0);
            count[facing_away] += 1;
            let t = d3(g);
            if at(0, k).is_none_or(|want| !t.is_finite() || (t - want).length() > 2e-5) {
                bad[facing_away] += 1;
                let near = |w: Option<DVec3>| w.is_some_and(|w| (t - w).length() < 1e-3);
                like[0] += usize::from(near(at(1, k)));
                like[1] += usize::from(near(at(2, k)) || near(at(3, k)));
            }
        }
    }
    let hint = if like[0] * 2 > bad[0] + bad[1] {
        "; it looks like i = ior: entering the object from air, i = n₁/n₂ = 1 / ior"
    } else if like[1] * 2 > bad[0] + bad[1] {
        "; it looks like v goes from the eye to the point: Bec's v goes from the point towards the eye, -normalize(p)"
    } else {
        ""
    };
    vec![
        verdict(
            "one_interface.direction",
            Finding::either(
                !bad_len && bad[0] == 0,
                format!("all {} points give Bec's t with v = -p/|p|, n unit, i = 1/ior", count[0]),
                format!("{} of {} points with the normal on the eye's side do not give Bec's t with v = -normalize(p), n normalised, i = 1 / ior{hint}", bad[0], count[0]),
            ),
        ),
        verdict(
            "one_interface.facing",
            Finding::either(
                !bad_len && bad[1] == 0,
                format!("all {} normals facing away are turned to the eye's side first", count[1]),
                format!("{} of {} points whose interpolated normal faces away from the eye do not refract on the normal turned to v's side (n = -n where v·n < 0){hint}", bad[1], count[1]),
            ),
        ),
    ]
}

/// Task 5a's tests and points, each a piece of the state the slide's pass needs.
pub const BACK_TESTS: [(&str, f64); 4] = [
    ("back_faces.target", 1.0),
    ("back_faces.state", 1.0),
    ("back_faces.contents", 2.0),
    ("back_faces.restored", 1.0),
];

/// Whether the scaffold's `draw()` was called in task 5a: no test of the
/// pass has anything to read otherwise.
fn back_never(student: &Outcome) -> Option<Finding> {
    let draws = state_of(&cases::BACK_STATE, student.get("after"), "draws");
    (draws < 1).then(|| {
        Finding::new(
            false,
            "draw was never called: the scaffold's draw() draws the object's faces".to_string(),
        )
    })
}

/// Task 5a's texels against the exact back face ([`super::expect::back_faces`]).
pub fn back_contents(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let (w, h) = cases::BACK_SIZE;
    let never = back_never(student);
    let texels = student.get("texels");
    let back = reference.truth("back");
    let contents = never.clone().unwrap_or_else(|| {
        // Four channels a texel.
        if let Some(f) = Finding::miscounted("channels", (w * h * 4) as usize, texels.len()) {
            return f;
        }
        if back.len() != (w * h * 2) as usize {
            return Finding::new(false, crate::grading::no_truth("back"));
        }
        let (mut stale, mut wrong, mut count) = (0, 0, 0);
        for (t, b) in texels.chunks(4).zip(back.chunks(2)) {
            match b[0] {
                1.0 => stale += usize::from(t.iter().any(|v| *v != 0.0)),
                2.0 => {
                    count += 1;
                    wrong += usize::from((t[3] as f64 - b[1]).abs() > 0.02);
                }
                // Grazing: the mesh's silhouette and the sphere's differ there.
                0.0 => {}
                _ => return Finding::new(false, crate::grading::no_truth("back")),
            }
        }
        Finding::either(
            stale + wrong == 0,
            format!("all {count} texels of the sphere hold its far side's distance; the rest cleared to 0"),
            format!("{wrong} of {count} texels the sphere covers do not hold its far side's distance -z to 0.02 (front faces culled, the depth cleared to 1, GL_LESS); {stale} texels it does not cover are not cleared to 0 (glClearColor(0, 0, 0, 0), glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT))"),
        )
    });
    vec![verdict(BACK_TESTS[2].0, contents)]
}

/// Whether a state of task 5a's probe (read by `at`) culls the front faces as
/// GL reckons them: `GL_FRONT` with counter-clockwise front faces, or
/// `GL_BACK` with clockwise ones (the handout leaves the choice).
pub fn culls_front(at: impl Fn(&str) -> f32) -> bool {
    let (mode, front) = (at("cull_mode") as u32, at("front_face") as u32);
    at("cull_face") == 1.0
        && matches!(
            (mode, front),
            (glow::FRONT, glow::CCW) | (glow::BACK, glow::CW)
        )
}

/// Task 5a's pieces of state, for its digests ([`crate::grading::digests`]):
/// during the pass, whether it draws into the target's framebuffer with the
/// target's viewport, once, whether it culls the front faces
/// ([`culls_front`]), the depth test and writes the full check (the trusted
/// side's `back_check`) compares with the reference's, the depth function as
/// whether it keeps the nearest face; after it, the framebuffer, viewport,
/// culling and winding given back.
pub fn back_pieces(o: &Outcome) -> Vec<(&'static str, Pieces)> {
    let at = |key: &str, name: &str| state_of(&cases::BACK_STATE, o.get(key), name) as f32;
    let b = digests::flag;
    let fbo = o.get("target_fbo").first().copied().unwrap_or(-1.0);
    let draws = at("after", "draws");
    let drawn = ("whether draw() is called".to_string(), b(draws >= 1.0));
    let during = |names: &[&str]| {
        digests::named(
            names,
            |n| format!("{n} during the pass"),
            |n| at("during", n),
        )
    };
    let viewport = ["viewport_x", "viewport_y", "viewport_w", "viewport_h"];
    let mut target = vec![
        drawn.clone(),
        (
            "whether the pass draws into the target's framebuffer".to_string(),
            b(at("during", "framebuffer") == fbo),
        ),
        ("how many times draw() is called".to_string(), draws),
    ];
    target.extend(during(&viewport));
    let func = at("during", "depth_func");
    let mut state = vec![
        drawn,
        (
            "whether the front faces are culled".to_string(),
            b(culls_front(|n| at("during", n))),
        ),
    ];
    state.extend(during(&["depth_test", "depth_mask"]));
    state.push((
        "whether the depth function keeps the nearest face".to_string(),
        b([glow::LESS, glow::LEQUAL].iter().any(|f| *f as f32 == func)),
    ));
    let after: Vec<&str> = ["framebuffer", "cull_face", "cull_mode", "front_face"]
        .into_iter()
        .chain(viewport)
        .collect();
    let restored = digests::named(
        &after,
        |n| format!("{n} after the pass"),
        |n| at("after", n),
    );
    vec![
        (BACK_TESTS[0].0, target),
        (BACK_TESTS[1].0, state),
        (BACK_TESTS[3].0, restored),
    ]
}

/// Task 5b against the march on the CPU over the same buffer: the same exit
/// or none, `a` and `b` to 1e-4. The GPU's projection and the CPU's round
/// differently where a sample falls within a few 1e-7 of a texel's edge or of
/// the stored depth: 0.5% of the cases may differ.
pub fn march(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let cases = cases::march_cases();
    let exact = reference.truth("ab");
    if exact.len() != 2 * cases.len() {
        return no_truth(&["march.linear", "march.refined"], "ab");
    }
    let got = student.get("ab");
    let bad_len = got.len() != cases.len() * 4;
    let mut bad = [0usize; 2];
    let mut count = [0usize; 2];
    let mut missed_last = 0;
    if !bad_len {
        for (((_, _, plan), g), w) in cases.iter().zip(got.chunks(4)).zip(exact.chunks(2)) {
            let refined = usize::from(plan.z > 0.0);
            count[refined] += 1;
            let want = (w[0] != -1.0 || w[1] != -1.0).then_some((w[0] as f32, w[1] as f32));
            let ok = match want {
                None => g[0] == -1.0 && g[1] == -1.0,
                Some((a, b)) => (g[0] - a).abs() <= 1e-4 && (g[1] - b).abs() <= 1e-4,
            };
            if !ok {
                bad[refined] += 1;
                missed_last += usize::from(
                    want.is_some_and(|(_, b)| b > plan.x * (1.0 - 1.0 / plan.y)) && g[0] == -1.0,
                );
            }
        }
    }
    let last = if missed_last > 0 {
        format!("; {missed_last} exits in the last step are missed (k runs from 1 to steps, s = k len / steps)")
    } else {
        String::new()
    };
    let allowed = |n: usize| n / 200;
    let what = [
        "linear steps alone (no bisection)",
        "linear steps then bisections",
    ];
    (0..2)
        .map(|k| {
            let name = if k == 0 { "march.linear" } else { "march.refined" };
            verdict(
                name,
                Finding::either(
                    !bad_len && bad[k] <= allowed(count[k]),
                    format!("{} of {} marches, {}, give the handout's (a, b) or (-1, -1)", count[k] - bad[k], count[k], what[k]),
                    format!("{} of {} marches, {}, do not give the handout's (a, b): a the last s inside, b the first outside, to 1e-4, or (-1, -1) where no step leaves (at most {} may differ by rounding){last}", bad[k], count[k], what[k], allowed(count[k])),
                ),
            )
        })
        .collect()
}

/// Task 5c: `n = -normalize(nb)` turned to `v = -t`'s side, `i = ior`: Bec's
/// `t₂` and code 1, or past the critical angle `reflect(t, n)` and code 2.
pub fn exit_direction(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let cases = cases::exit_cases();
    let exact = reference.truth("exits");
    if exact.len() != 5 * cases.len() {
        return no_truth(&["exit.refraction", "exit.total_internal"], "exits");
    }
    let got = student.get("t");
    let bad_len = got.len() != cases.len() * 4;
    let (mut bad, mut count, mut flipped_bad) = ([0usize; 2], [0usize; 2], 0);
    if !bad_len {
        for (k, (g, e)) in got.chunks(4).zip(exact.chunks(5)).enumerate() {
            let k2 = e[0];
            if k2.abs() < UNDECIDED {
                continue;
            }
            let (want, code) = (DVec3::new(e[2], e[3], e[4]), e[1] as f32);
            let kind = match code {
                1.0 => 0,
                2.0 => 1,
                _ => return no_truth(&["exit.refraction", "exit.total_internal"], "exits"),
            };
            count[kind] += 1;
            let tol = if kind == 0 {
                2.0 * bec_tolerance(k2)
            } else {
                1e-5
            };
            if !d3(g).is_finite() || (d3(g) - want).length() > tol || g[3] != code {
                bad[kind] += 1;
                flipped_bad += usize::from(k % 10 == 0);
            }
        }
    }
    let flipped = if flipped_bad > 0 {
        format!(" ({flipped_bad} of them with the normal stored the wrong way round: turn n to v's side)")
    } else {
        String::new()
    };
    vec![
        verdict(
            "exit.refraction",
            Finding::either(
                !bad_len && bad[0] == 0,
                format!("all {} exits refract with v = -t, n = -normalize(nb), i = ior, code 1", count[0]),
                format!("{} of {} exits do not refract out with v = -t, n = -normalize(nb) on v's side (the normal flipped inside), i = ior, w = 1{flipped}", bad[0], count[0]),
            ),
        ),
        verdict(
            "exit.total_internal",
            Finding::either(
                !bad_len && bad[1] == 0,
                format!("all {} rays past the critical angle are reflected inside, code 2", count[1]),
                format!("{} of {} rays past the critical angle inside are not reflect(t, n) with w = 2 (total internal reflection)", bad[1], count[1]),
            ),
        ),
    ]
}

/// The exit directions' error against the truth, in degrees: the mean over
/// the recorded pixels inside the object (their four neighbours too) whose
/// path the method can follow (clean; for one interface, against the first
/// refraction), the count of such pixels, and the interior pixels of any class
/// with no usable direction (zero, NaN or not covered). `traces`: the paths
/// [`super::expect::traces`] recorded with the reference.
pub fn exit_error(o: &Outcome, traces: &[f64], name: &str) -> Option<(f64, usize, usize)> {
    let scene = render::scene(name)?;
    let exits = o.get("exits");
    let cols = cases::IMAGE_SIZE.0 / cases::EXIT_STRIDE;
    let rows = cases::IMAGE_SIZE.1 / cases::EXIT_STRIDE;
    let pixels = (cols * rows) as usize;
    if exits.len() != pixels * 4 || traces.len() != pixels * 7 {
        return None;
    }
    // A pixel's path: whether it is clean, its first and its exit direction.
    let at = |x: i64, y: i64| {
        (x >= 0 && y >= 0 && x < cols as i64 && y < rows as i64)
            .then(|| &traces[(y * cols as i64 + x) as usize * 7..][..7])
            .filter(|t| t[0] != -1.0)
            .map(|t| {
                (
                    t[0] == 1.0,
                    DVec3::from_slice(&t[1..4]),
                    DVec3::from_slice(&t[4..7]),
                )
            })
    };
    let mut mean = Mean::default();
    for y in 0..rows as i64 {
        for x in 0..cols as i64 {
            let Some((clean, first, exit)) = at(x, y) else {
                continue;
            };
            if [(1, 0), (-1, 0), (0, 1), (0, -1)]
                .iter()
                .any(|(dx, dy)| at(x + dx, y + dy).is_none())
            {
                continue;
            }
            let g = &exits[((y * cols as i64 + x) * 4) as usize..][..4];
            let d = d3(g);
            // A zero or NaN direction is wrong whatever the path: it is looked up.
            if !d.is_finite() || d.length() == 0.0 || g[3] == 0.0 {
                mean.unusable();
                continue;
            }
            let one = scene.variant == render::Variant::One;
            if !one && !clean {
                continue;
            }
            let want = if one { first } else { exit };
            mean.add(d.normalize().dot(want).clamp(-1.0, 1.0).acos().to_degrees());
        }
    }
    Some(mean.summary())
}

/// A scene: the picture against the reference's (FLIP, no NaN pixel), and the
/// exit directions against the ray-traced truth: within 1.5 times the
/// reference's mean error plus 0.1° (the same mesh and buffer give the same
/// error up to rounding; a wrong index or a skipped interface adds degrees),
/// no pixel without a usable direction.
pub fn scene(c: &Check, name: &str) -> (Finding, Option<Finding>) {
    let image = scene_picture(c, name);
    let traces = c.reference.truth("traces");
    if traces.is_empty() {
        return (
            image,
            Some(Finding::new(false, crate::grading::no_truth("traces"))),
        );
    }
    let directions = match [c.reference, c.student].map(|o| exit_error(o, traces, name)) {
        [Some((r, _, _)), Some((s, count, unusable))] => {
            let bound = 1.5 * r + 0.1;
            Finding::new(s <= bound && unusable == 0, format!("mean exit direction error against the ray-traced truth {s:.3}° over {count} pixels (the reference's {r:.3}°; at most {bound:.3}°); {unusable} pixels without a usable direction (zero or NaN)"))
        }
        _ => Finding::new(false, "no exit directions were recorded".into()),
    };
    (image, Some(directions))
}
