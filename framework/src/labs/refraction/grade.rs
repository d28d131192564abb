//! The lab's checks: each compares the student's record with the exact answer
//! of [`super::truth`] (f64, from the slide, Bec 1997 and Fresnel's equations),
//! and with the reference's record only for pictures and for the reference's
//! own error against the ray-traced truth.

use super::{cases, render, truth};
use crate::grading::memo::Memo;
use crate::grading::{scene_picture, state_of, Finding, Mean, Outcome};
use crate::lab::{Check, Verdict};
use glam::{DVec3, Vec3};
use std::sync::Arc;

fn verdict(name: &str, f: Finding) -> Verdict {
    Verdict::of(name, f)
}

fn d3(c: &[f32]) -> DVec3 {
    DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)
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
pub fn refract(student: &Outcome) -> Vec<Verdict> {
    let got = student.get("t");
    let cases = cases::refract_cases();
    let (mut formula, mut snell, mut none_wrong, mut some_wrong, mut nan) = (0, 0, 0, 0, 0);
    let (mut unit_bad, mut unit_count) = (0, 0);
    let mut first_formula = None;
    let mut graded = 0;
    for (case, g) in cases.iter().zip(got.chunks(4)) {
        let k2 = cases::radicand(*case);
        let (v, n, i) = (case.0.as_dvec3(), case.1.as_dvec3(), case.2 as f64);
        let present = g[3] == 1.0;
        if g.iter().any(|x| !x.is_finite()) {
            nan += 1;
            continue;
        }
        if case.2 == 1.0 {
            unit_count += 1;
            if !present || (d3(g) + v).length() > 1e-7 {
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
        let want = truth::bec(v, n, i).expect("a positive radicand");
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
    let decided = cases
        .iter()
        .filter(|c| cases::radicand(**c) >= UNDECIDED)
        .count();
    let hint = inverted_hint(&cases, got);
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
fn inverted_hint(cases: &[(Vec3, Vec3, f32)], got: &[f32]) -> String {
    let mut matched = 0;
    let mut decided = 0;
    for (c, g) in cases.iter().zip(got.chunks(4)) {
        let Some(want) = truth::bec(c.0.as_dvec3(), c.1.as_dvec3(), 1.0 / c.2 as f64) else {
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
pub fn bec_glsl(student: &Outcome) -> Vec<Verdict> {
    let cases = cases::refract_cases();
    let (got, builtin) = (student.get("t"), student.get("builtin"));
    let bad_len = got.len() != cases.len() * 4 || builtin.len() != cases.len() * 4;
    let (mut formula, mut zero_wrong, mut against, mut nan, mut graded) = (0, 0, 0, 0, 0);
    let mut unit_bad = 0;
    if !bad_len {
        for ((case, g), b) in cases.iter().zip(got.chunks(4)).zip(builtin.chunks(4)) {
            let k2 = cases::radicand(*case);
            if g.iter().any(|x| !x.is_finite()) {
                nan += 1;
                continue;
            }
            if case.2 == 1.0 && (d3(g) + case.0.as_dvec3()).length() > 1e-6 {
                unit_bad += 1;
            }
            if k2.abs() < UNDECIDED {
                continue;
            }
            graded += 1;
            let tol = 2.0 * bec_tolerance(k2);
            let (t, b) = (d3(g), d3(b));
            match truth::bec(case.0.as_dvec3(), case.1.as_dvec3(), case.2 as f64) {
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
pub fn transmitted(student: &Outcome) -> Vec<Verdict> {
    let cases = cases::refract_cases();
    let got = student.get("t");
    let bad_len = got.len() != cases.len() * 4;
    let (mut refracted, mut n_refracted, mut reflected, mut zero, mut n_tir) = (0, 0, 0, 0, 0);
    if !bad_len {
        for (case, g) in cases.iter().zip(got.chunks(4)) {
            let k2 = cases::radicand(*case);
            let (v, n) = (case.0.as_dvec3(), case.1.as_dvec3());
            let t = d3(g);
            if k2 > UNDECIDED {
                n_refracted += 1;
                let want = truth::bec(v, n, case.2 as f64).expect("a positive radicand");
                refracted +=
                    usize::from(!t.is_finite() || (t - want).length() > 2.0 * bec_tolerance(k2));
            } else if k2 < -UNDECIDED {
                n_tir += 1;
                zero += usize::from(t == DVec3::ZERO);
                reflected +=
                    usize::from(!t.is_finite() || (t - truth::reflect(-v, n)).length() > 1e-5);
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
pub fn fresnel(student: &Outcome, schlick: bool) -> [Finding; 2] {
    let cases = cases::fresnel_cases();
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
    for ((c, n1, n2), g) in cases.iter().zip(got) {
        let leaving = usize::from(n1 > n2);
        let (c64, a, b) = (*c as f64, *n1 as f64, *n2 as f64);
        let want = if schlick {
            truth::schlick(c64, a, b)
        } else {
            truth::fresnel(c64, a, b)
        };
        let tol = if leaving == 1 { 2e-5 } else { 2e-6 };
        count[leaving] += 1;
        if !g.is_finite() || (*g as f64 - want).abs() > tol {
            bad[leaving] += 1;
            tir_bad += usize::from(truth::cos_transmitted(c64, a, b).is_none());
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
pub fn fresnel_mix(student: &Outcome) -> Finding {
    let cases = cases::mix_cases();
    let got = student.get("c");
    let bad = cases
        .iter()
        .zip(got.chunks(4))
        .filter(|((reflected, refracted, p), g)| {
            let f = truth::schlick((p.x as f64).clamp(0.0, 1.0), p.y as f64, p.z as f64);
            let want = refracted.as_dvec3() * (1.0 - f) + reflected.as_dvec3() * f;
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
pub fn one_interface(student: &Outcome) -> Vec<Verdict> {
    let cases = cases::one_cases();
    let got = student.get("t");
    let bad_len = got.len() != cases.len() * 4;
    let mut bad = [0usize; 2];
    let mut count = [0usize; 2];
    let mut like = [0usize; 2];
    if !bad_len {
        for (k, ((p, n, ior), g)) in cases.iter().zip(got.chunks(4)).enumerate() {
            let facing_away = usize::from(k % 10 == 0);
            let v = -p.as_dvec3().normalize();
            let raw = n.as_dvec3().normalize();
            let n = if raw.dot(v) < 0.0 { -raw } else { raw };
            let i = 1.0 / *ior as f64;
            let want = truth::bec(v, n, i).expect("entering a denser medium always refracts");
            count[facing_away] += 1;
            let t = d3(g);
            if !t.is_finite() || (t - want).length() > 2e-5 {
                bad[facing_away] += 1;
                let near = |w: Option<DVec3>| w.is_some_and(|w| (t - w).length() < 1e-3);
                like[0] += usize::from(near(truth::bec(v, n, *ior as f64)));
                like[1] += usize::from(near(truth::bec(-v, n, i)) || near(truth::bec(-v, -n, i)));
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

/// The exact back face of the probe's sphere at pixel `(x, y)` of the target:
/// its distance `-z`, `None` where the pixel's ray misses the sphere or grazes
/// it (within 3% of the radius, where the 64×32 mesh's silhouette differs).
fn exact_back(x: u32, y: u32) -> Option<Option<f64>> {
    let (w, h) = cases::BACK_SIZE;
    let inverse = cases::back_projection().inverse();
    let ndc = glam::Vec2::new(
        (x as f32 + 0.5) / w as f32 * 2.0 - 1.0,
        (y as f32 + 0.5) / h as f32 * 2.0 - 1.0,
    );
    let far = inverse * ndc.extend(1.0).extend(1.0);
    let d = (far.truncate() / far.w).as_dvec3().normalize();
    let c = cases::BACK_CENTRE.as_dvec3();
    let closest = (c - d * d.dot(c)).length();
    if (closest - 1.0).abs() < 0.03 {
        return None;
    }
    if closest > 1.0 {
        return Some(None);
    }
    let s = d.dot(c) + (1.0 - closest * closest).sqrt();
    Some(Some(-(d * s).z))
}

pub fn back_faces(student: &Outcome) -> Vec<Verdict> {
    let (during, after) = (student.get("during"), student.get("after"));
    let at = |v: &[f32], name: &str| state_of(&cases::BACK_STATE, v, name) as f32;
    let fbo = student.get("target_fbo").first().copied().unwrap_or(-1.0);
    let (w, h) = cases::BACK_SIZE;
    let draws = at(after, "draws");
    let never = (draws < 1.0).then(|| {
        Finding::new(
            false,
            "draw was never called: the scaffold's draw() draws the object's faces".to_string(),
        )
    });
    let target = never.clone().unwrap_or_else(|| {
        let vp = [at(during, "viewport_x"), at(during, "viewport_y"), at(during, "viewport_w"), at(during, "viewport_h")];
        let mut wrong = vec![];
        if at(during, "framebuffer") != fbo {
            wrong.push(format!("the draw framebuffer is {} where the target's is {fbo}: glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target.fbo)", at(during, "framebuffer")));
        }
        if vp != [0.0, 0.0, w as f32, h as f32] {
            wrong.push(format!("the viewport is {vp:?} where the target is {w}×{h}: glViewport(0, 0, target.width, target.height)"));
        }
        if draws != 1.0 {
            wrong.push(format!("draw() is called {draws} times: the pass draws the object once"));
        }
        Finding::either(wrong.is_empty(), format!("drawn into the target's framebuffer, viewport 0, 0, {w}, {h}"), wrong.join("; "))
    });
    let state = never.clone().unwrap_or_else(|| {
        let mut wrong = vec![];
        if at(during, "cull_face") != 1.0 || at(during, "cull_mode") != glow::FRONT as f32 {
            wrong.push("the front faces are not culled: glEnable(GL_CULL_FACE), glCullFace(GL_FRONT)".to_string());
        }
        // GL_LEQUAL, the depth cleared to 1, keeps the nearest back face as well.
        let func = at(during, "depth_func");
        let nearest = [(glow::LESS, "GL_LESS"), (glow::LEQUAL, "GL_LEQUAL")].into_iter().find(|(f, _)| *f as f32 == func);
        if at(during, "depth_test") != 1.0 || nearest.is_none() {
            wrong.push(format!("the depth test is {} with function 0x{:04X}: glEnable(GL_DEPTH_TEST), glDepthFunc(GL_LESS) (or GL_LEQUAL) keeps the nearest back face", if at(during, "depth_test") == 1.0 { "on" } else { "off" }, func as u32));
        }
        if at(during, "depth_mask") != 1.0 {
            wrong.push("depth writes are off (the pass was handed glDepthMask(GL_FALSE)): without glDepthMask(GL_TRUE) the depth test keeps no face".to_string());
        }
        let func_name = nearest.map_or("", |(_, n)| n);
        Finding::either(wrong.is_empty(), format!("front faces culled, depth test {func_name}"), wrong.join("; "))
    });
    let texels = student.get("texels");
    let contents = never.clone().unwrap_or_else(|| {
        // Four channels a texel.
        if let Some(f) = Finding::miscounted("channels", (w * h * 4) as usize, texels.len()) {
            return f;
        }
        let (mut stale, mut wrong, mut count) = (0, 0, 0);
        for y in 0..h {
            for x in 0..w {
                let t = &texels[((y * w + x) * 4) as usize..][..4];
                match exact_back(x, y) {
                    None => {}
                    Some(None) => stale += usize::from(t.iter().any(|v| *v != 0.0)),
                    Some(Some(depth)) => {
                        count += 1;
                        wrong += usize::from((t[3] as f64 - depth).abs() > 0.02);
                    }
                }
            }
        }
        Finding::either(
            stale + wrong == 0,
            format!("all {count} texels of the sphere hold its far side's distance; the rest cleared to 0"),
            format!("{wrong} of {count} texels the sphere covers do not hold its far side's distance -z to 0.02 (front faces culled, the depth cleared to 1, GL_LESS); {stale} texels it does not cover are not cleared to 0 (glClearColor(0, 0, 0, 0), glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT))"),
        )
    });
    let restored = {
        let main = cases::MAIN_VIEWPORT.map(|v| v as f32);
        let vp = [
            at(after, "viewport_x"),
            at(after, "viewport_y"),
            at(after, "viewport_w"),
            at(after, "viewport_h"),
        ];
        let mut wrong = vec![];
        if at(after, "framebuffer") != 0.0 {
            wrong.push("the target's framebuffer is left bound (glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0))".to_string());
        }
        if vp != main {
            wrong.push(format!(
                "the viewport is left at {vp:?}, not the main one {main:?}"
            ));
        }
        if at(after, "cull_face") != 0.0 || at(after, "cull_mode") != glow::BACK as f32 {
            wrong.push(
                "culling is not given back (glCullFace(GL_BACK), glDisable(GL_CULL_FACE))"
                    .to_string(),
            );
        }
        Finding::either(wrong.is_empty(), "framebuffer 0, the main viewport, glCullFace(GL_BACK) and culling disabled after the pass".into(), wrong.join("; "))
    };
    [target, state, contents, restored]
        .into_iter()
        .zip(BACK_TESTS)
        .map(|(f, (name, _))| verdict(name, f))
        .collect()
}

/// The march probe's `outside(q)` on the CPU, as `refraction/back.glsl` has it.
fn outside(buffer: &[f32], q: Vec3) -> bool {
    if q.z >= 0.0 {
        return true;
    }
    let c = cases::march_projection() * q.extend(1.0);
    let uv = glam::Vec2::new(c.x, c.y) / c.w * 0.5 + 0.5;
    if uv.x < 0.0 || uv.y < 0.0 || uv.x > 1.0 || uv.y > 1.0 {
        return true;
    }
    let n = cases::MARCH_BUFFER as i32;
    let (x, y) = ((uv.x * n as f32) as i32, (uv.y * n as f32) as i32);
    let (x, y) = (x.clamp(0, n - 1), y.clamp(0, n - 1));
    let depth = buffer[((y * n + x) * 4 + 3) as usize];
    depth == 0.0 || -q.z >= depth
}

/// The march of the handout on the CPU: `(a, b)` or `None`.
pub fn march_cpu(
    buffer: &[f32],
    p: Vec3,
    t: Vec3,
    len: f32,
    steps: u32,
    refinements: u32,
) -> Option<(f32, f32)> {
    let step = len / steps as f32;
    let mut a = 0.0;
    for k in 1..=steps {
        let mut b = k as f32 * step;
        if outside(buffer, p + t * b) {
            for _ in 0..refinements {
                let m = 0.5 * (a + b);
                if outside(buffer, p + t * m) {
                    b = m;
                } else {
                    a = m;
                }
            }
            return Some((a, b));
        }
        a = b;
    }
    None
}

/// Task 5b against the march on the CPU over the same buffer: the same exit
/// or none, `a` and `b` to 1e-4. The GPU's projection and the CPU's round
/// differently where a sample falls within a few 1e-7 of a texel's edge or of
/// the stored depth: 0.5% of the cases may differ.
pub fn march(student: &Outcome) -> Vec<Verdict> {
    let cases = cases::march_cases();
    let got = student.get("ab");
    let buffer = cases::march_buffer();
    let bad_len = got.len() != cases.len() * 4;
    let mut bad = [0usize; 2];
    let mut count = [0usize; 2];
    let mut missed_last = 0;
    if !bad_len {
        for ((p, t, plan), g) in cases.iter().zip(got.chunks(4)) {
            let refined = usize::from(plan.z > 0.0);
            count[refined] += 1;
            let want = march_cpu(&buffer, *p, *t, plan.x, plan.y as u32, plan.z as u32);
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
pub fn exit_direction(student: &Outcome) -> Vec<Verdict> {
    let cases = cases::exit_cases();
    let got = student.get("t");
    let bad_len = got.len() != cases.len() * 4;
    let (mut bad, mut count, mut flipped_bad) = ([0usize; 2], [0usize; 2], 0);
    if !bad_len {
        for (k, ((t, nb, ior), g)) in cases.iter().zip(got.chunks(4)).enumerate() {
            let (t, ior) = (t.as_dvec3(), *ior as f64);
            let mut n = -nb.as_dvec3().normalize();
            if n.dot(-t) < 0.0 {
                n = -n;
            }
            let w = ior * (-t).dot(n);
            let k2 = 1.0 + (w - ior) * (w + ior);
            if k2.abs() < UNDECIDED {
                continue;
            }
            let (want, code, kind) = match truth::bec(-t, n, ior) {
                Some(t2) => (t2, 1.0, 0),
                None => (truth::reflect(t, n), 2.0, 1),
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

type Traces = Arc<Vec<Option<truth::Trace>>>;

/// The truth's paths at the scene probes' recorded pixels, once a process.
fn traces(name: &str) -> Option<Traces> {
    static CACHE: Memo<String, Vec<Option<truth::Trace>>> = Memo::new();
    CACHE.get(name.to_string(), || {
        let scene = render::scene(name)?;
        let body = truth::Body::mesh(scene.shape.mesh().ok()?);
        Some(truth::traces(
            &body,
            &scene.camera,
            cases::IMAGE_SIZE,
            scene.ior as f64,
            cases::exit_pixels(),
        ))
    })
}

/// The exit directions' error against the truth, in degrees: the mean over
/// the recorded pixels inside the object (their four neighbours too) whose
/// path the method can follow ([`truth::Class::Clean`]; for one interface,
/// against the first refraction), the count of such pixels, and the interior
/// pixels of any class with no usable direction (zero, NaN or not covered).
pub fn exit_error(o: &Outcome, name: &str) -> Option<(f64, usize, usize)> {
    let scene = render::scene(name)?;
    let traces = traces(name)?;
    let exits = o.get("exits");
    let cols = cases::IMAGE_SIZE.0 / cases::EXIT_STRIDE;
    let rows = cases::IMAGE_SIZE.1 / cases::EXIT_STRIDE;
    if exits.len() != (cols * rows * 4) as usize {
        return None;
    }
    let at = |x: i64, y: i64| {
        (x >= 0 && y >= 0 && x < cols as i64 && y < rows as i64)
            .then(|| traces[(y * cols as i64 + x) as usize])
            .flatten()
    };
    let mut mean = Mean::default();
    for y in 0..rows as i64 {
        for x in 0..cols as i64 {
            let Some(t) = at(x, y) else { continue };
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
            if !one && t.class != truth::Class::Clean {
                continue;
            }
            let want = if one { t.first } else { t.exit };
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
    let directions = match [c.reference, c.student].map(|o| exit_error(o, name)) {
        [Some((r, _, _)), Some((s, count, unusable))] => {
            let bound = 1.5 * r + 0.1;
            Finding::new(s <= bound && unusable == 0, format!("mean exit direction error against the ray-traced truth {s:.3}° over {count} pixels (the reference's {r:.3}°; at most {bound:.3}°); {unusable} pixels without a usable direction (zero or NaN)"))
        }
        _ => Finding::new(false, "no exit directions were recorded".into()),
    };
    (image, Some(directions))
}
