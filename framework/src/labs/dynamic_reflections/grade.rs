//! The lab's checks: against the exact answers that [`super::expect`] recorded
//! with the reference's outcome (GL's face table, the frustum test in f64), and
//! against the reference's record itself for the GL state the scaffold read and
//! for pictures. No check computes an answer of its own.

use super::{cases, scene};
use crate::core::state::FLOAT_FORMATS;
use crate::grading::digests::{self, Pieces};
use crate::grading::{
    finite_picture, image_test, image_test_of, Finding, Outcome, SOLUTION_FLIP_MAX,
};
use crate::lab::Check;
use glam::{DVec2, Mat4};

pub(super) fn finding(bad: Vec<String>, ok: impl Into<String>, what: &str) -> Finding {
    if bad.is_empty() {
        Finding::new(true, ok.into())
    } else {
        Finding::new(false, format!("{what}: {}", bad.join("; ")))
    }
}

/// Task 1a: no message for `GL_FRAMEBUFFER_COMPLETE`; for each other status a
/// message with its GL name; for 0 and an undefined value, some message.
pub fn status_messages(student: &Outcome) -> Finding {
    let got = cases::decode(student.get("messages"));
    let names: Vec<&str> = cases::STATUSES.iter().filter_map(|s| s.1).collect();
    // Each status's own name and no other's (one message naming them all names
    // none), and words of what it means besides the name: two at least, as
    // terse as "attachment incomplete", in whichever language.
    let others = |m: &str, own: Option<&str>| {
        names
            .iter()
            .filter(|n| Some(**n) != own && m.contains(**n))
            .count()
    };
    let explains = |m: &str, own: &str| {
        m.replace(own, " ")
            .split_whitespace()
            .filter(|w| w.chars().any(char::is_alphabetic))
            .count()
            >= 2
    };
    let mut bad = vec![];
    for (i, (status, name)) in cases::STATUSES.iter().enumerate() {
        match (i, got.get(i).cloned().flatten(), name) {
            (0, Some(m), _) => bad.push(format!(
                "GL_FRAMEBUFFER_COMPLETE is no error, yet gives \"{m}\""
            )),
            (0, None, _) => {}
            (_, None, _) => bad.push(format!("0x{status:04X} gives no message")),
            (_, Some(m), _) if m.trim().is_empty() => {
                bad.push(format!("0x{status:04X} gives an empty message"))
            }
            (_, Some(m), Some(n)) if !m.contains(n) => bad.push(format!(
                "the message of 0x{status:04X} does not name {n}: \"{m}\""
            )),
            (_, Some(m), own) if others(&m, *own) > 0 => bad.push(format!(
                "the message of 0x{status:04X} names another status than its own: \"{m}\""
            )),
            (_, Some(m), Some(n)) if !explains(&m, n) => bad.push(format!(
                "the message of 0x{status:04X} names {n} but does not say what it means: \"{m}\""
            )),
            _ => {}
        }
    }
    let n = cases::STATUSES.len();
    finding(
        bad,
        format!("all {n} statuses: none for complete, each other named"),
        &format!("of {n} statuses"),
    )
}

/// A piece of the state as recorded, not rounded to a GL enum.
pub(super) fn raw(state: &[f32], name: &str) -> f32 {
    cases::CREATE_STATE
        .iter()
        .position(|n| *n == name)
        .and_then(|i| state.get(i).copied())
        .unwrap_or(f32::NAN)
}

/// Task 1b's pieces, for its digests ([`crate::grading::digests`]): each piece
/// of the target's state that the full check (the trusted side's
/// `target_check`) compares with the reference's, the internal format as
/// whether it is a float format (any of them is right) and the depth bits as
/// whether there are some.
pub fn create_pieces(o: &Outcome) -> Vec<(&'static str, Pieces)> {
    let s = o.get("state");
    let raw_pieces =
        |names: &[&str]| digests::named(names, |n| format!("the target's {n}"), |n| raw(s, n));
    let b = digests::flag;
    let format = raw(s, "internal_format");
    let mut colour = raw_pieces(&[
        "colour_type",
        "colour_is_cube",
        "colour_face",
        "colour_level",
        "faces_of_size",
        "formats_agree",
        "min_filter",
        "mag_filter",
        "wrap_s",
        "wrap_t",
        "wrap_r",
    ]);
    colour.push((
        "whether the target's internal format is a float format".into(),
        b(FLOAT_FORMATS.iter().any(|f| *f as f32 == format)),
    ));
    let mut depth = raw_pieces(&["depth_type", "depth_is_renderbuffer", "depth_size_ok"]);
    depth.push((
        "whether the target's render buffer has depth bits".into(),
        b(raw(s, "depth_bits") as i64 > 0),
    ));
    vec![
        ("fbo.complete", raw_pieces(&["complete", "bound_after"])),
        ("fbo.colour_attachment", colour),
        ("fbo.depth_attachment", depth),
    ]
}

/// Task 2b against `perspective(90°, 1, near, far)`, each entry to 1e-5 of its size.
pub fn projection(reference: &Outcome, student: &Outcome) -> Finding {
    let got = student.get("projection");
    let want = reference.truth_f32("projection");
    let bad = want
        .iter()
        .zip(got)
        .filter(|(w, g)| (*w - *g).abs() > 1e-5 * w.abs().max(1.0))
        .count();
    if want.len() != 16 {
        return Finding::new(false, crate::grading::no_truth("projection"));
    }
    if got.len() == 16 && bad == 0 {
        Finding::new(
            true,
            "the projection of a 90° field of view, aspect 1".into(),
        )
    } else {
        Finding::new(false, format!("{bad} of 16 entries differ from the perspective projection of a 90° field of view, aspect 1, near and far as given"))
    }
}

/// Task 2a: each face's rotation takes the directions of that face's texels to
/// their place in NDC, `2 (s, t) - 1` (checked through the exact projection, on
/// directions, so that the centre does not enter); and the view puts the centre
/// at the eye.
pub fn views(reference: &Outcome, student: &Outcome) -> (Finding, Finding) {
    let got = student.get("views");
    if got.len() != 96 {
        let m = format!("expected 6 matrices, got {} values", got.len());
        return (Finding::new(false, m.clone()), Finding::new(false, m));
    }
    let grid = super::cases::view_grid();
    let exact = reference.truth_f32("directions");
    if exact.len() != 16 + 6 * grid.len() * 3 {
        let m = crate::grading::no_truth("directions");
        return (Finding::new(false, m.clone()), Finding::new(false, m));
    }
    let p = Mat4::from_cols_slice(&exact[..16]);
    let mut directions = exact[16..].chunks(3).map(glam::Vec3::from_slice);
    let mut wrong = vec![];
    let mut off_centre = vec![];
    for f in 0..6 {
        let v = Mat4::from_cols_slice(&got[f * 16..(f + 1) * 16]);
        // Each direction's NDC, and where each way of getting the face wrong
        // would put it: the one that fits all 25 names the mistake.
        let mut landed = vec![];
        for st in &grid {
            let d = directions.next().unwrap_or_default();
            let clip = p * (v * d.extend(0.0));
            let ndc = (clip.w > 0.0).then(|| glam::Vec2::new(clip.x, clip.y) / clip.w);
            landed.push((ndc, (*st * 2.0 - 1.0).as_vec2()));
        }
        let fits = |h: &dyn Fn(glam::Vec2) -> glam::Vec2| {
            landed
                .iter()
                .all(|(ndc, want)| ndc.is_some_and(|n| (n - h(*want)).length() < 1e-3))
        };
        let name = crate::envmap::directions::FACES[f];
        let off = landed
            .iter()
            .filter(|(ndc, want)| !ndc.is_some_and(|n| (n - *want).length() < 1e-3))
            .count();
        if off > 0 {
            let how = if fits(&|w| -w) {
                "is turned half a turn: its up vector is the opposite of the face's".to_string()
            } else if fits(&|w| glam::Vec2::new(w.x, -w.y)) {
                "is upside down (mirrored top to bottom)".to_string()
            } else if fits(&|w| glam::Vec2::new(-w.x, w.y)) {
                "is mirrored left to right".to_string()
            } else {
                format!("looks another way than the face's texels ({off} of 25 directions off)")
            };
            wrong.push(format!("{name} {how}"));
        }
        // Where the reference's view of the face puts the centre: the eye.
        let eye = reference
            .get("views")
            .get(f * 16..(f + 1) * 16)
            .map(|m| Mat4::from_cols_slice(m) * cases::CAMERA_CENTRE.extend(1.0));
        let c = v * cases::CAMERA_CENTRE.extend(1.0);
        if eye.is_none_or(|eye| (c - eye).length() > 1e-4) {
            off_centre.push(format!(
                "{name} puts the centre at {:?}, not at the eye",
                c.truncate()
            ));
        }
    }
    (
        finding(wrong, "every face looks along its axis, the right way up, unmirrored", "faces not oriented as the cube map's (a direction must land at 2 (s, t) - 1 of GL's face table)"),
        finding(off_centre, "every face's camera is at the cube map's centre", "cameras not at the centre"),
    )
}

/// The orientation probe's faces, read back: on each face, the centroid of the
/// texels of its axis's marker (by hue) must be at the face's centre, and the
/// centroid of the white satellite where GL's face table puts its direction,
/// each within 1.5 texels; no other axis's marker may show there.
pub fn orientation(reference: &Outcome, student: &Outcome) -> Finding {
    let satellites = reference.truth("satellites");
    if satellites.len() != 18 {
        return Finding::new(false, crate::grading::no_truth("satellites"));
    }
    let Some(img) = student.images.get("faces") else {
        return Finding::new(false, "no faces were rendered".into());
    };
    let n = cases::ORIENTATION_SIZE;
    if img.dimensions() != (6 * n, n) {
        return Finding::new(
            false,
            format!("faces of {:?}, expected 6 × {n}²", img.dimensions()),
        );
    }
    let markers = scene::markers(3.0, None);
    // Back to linear, where a lit marker's colour is its colour times a number.
    let linear = |v: u8| {
        let e = v as f32 / 255.0;
        if e <= 0.04045 {
            e / 12.92
        } else {
            ((e + 0.055) / 1.055).powf(2.4)
        }
    };
    let hue = |c: [u8; 4]| glam::Vec3::new(linear(c[0]), linear(c[1]), linear(c[2]));
    let mut bad = vec![];
    for f in 0..6 {
        let main = markers[2 * f];
        let mut sums = [(glam::Vec2::ZERO, 0usize); 2];
        let mut strangers = 0;
        for j in 0..n {
            for i in 0..n {
                let c = hue(img.get_pixel(f as u32 * n + i, j).0);
                if c.max_element() < 0.02 {
                    continue;
                }
                let at = glam::Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
                let (lo, hi) = (c.min_element(), c.max_element());
                if lo > 0.8 * hi {
                    sums[1].0 += at;
                    sums[1].1 += 1;
                } else if c.normalize().dot(main.colour.normalize()) > 0.97 {
                    sums[0].0 += at;
                    sums[0].1 += 1;
                } else {
                    strangers += 1;
                }
            }
        }
        let want_main = glam::Vec2::splat(n as f32 / 2.0);
        let sat = &satellites[3 * f..3 * f + 3];
        let (sf, st) = (sat[0] as usize, DVec2::new(sat[1], sat[2]));
        let want_sat = st.as_vec2() * n as f32;
        let name = crate::envmap::directions::FACES[f];
        let centroid = |(sum, k): (glam::Vec2, usize)| (k > 0).then(|| sum / k as f32);
        match (centroid(sums[0]), centroid(sums[1])) {
            (Some(m), Some(s)) if sf == f && (m - want_main).length() <= 1.5 && (s - want_sat).length() <= 1.5 && strangers < 24 => {}
            (Some(m), Some(s)) => bad.push(format!(
                "{name}: its marker at texel ({:.1}, {:.1}) (expected ({:.1}, {:.1})), the satellite at ({:.1}, {:.1}) (expected ({:.1}, {:.1})){}",
                m.x, m.y, want_main.x, want_main.y, s.x, s.y, want_sat.x, want_sat.y,
                if strangers >= 24 { format!(", and {strangers} texels of another marker") } else { String::new() }
            )),
            _ => bad.push(format!("{name}: its marker or its satellite does not show ({} and {} texels)", sums[0].1, sums[1].1)),
        }
    }
    finding(
        bad,
        "each face shows its axis's marker at its centre and the satellite where GL's face table puts it",
        "markers read back from the faces not where they belong (the right face, the right way up)",
    )
}

/// Task 3's tests and points.
pub const PASS_TESTS: [(&str, f64); 7] = [
    ("pass.viewport", 1.0),
    ("pass.attachment", 2.0),
    ("pass.clear", 1.0),
    ("pass.faces", 2.0),
    ("pass.no_self_reflection", 1.0),
    ("pass.state_restored", 1.0),
    ("pass.face_mask", 1.0),
];

struct Call {
    viewport: [i64; 4],
    bound: bool,
    face: i64,
    camera_matches: bool,
}

fn calls(v: &[f32]) -> Vec<Call> {
    v.chunks(7)
        .filter(|c| c.len() == 7)
        .map(|c| Call {
            viewport: [c[0], c[1], c[2], c[3]].map(|x| x as i64),
            bound: c[4] == 1.0,
            face: c[5] as i64,
            camera_matches: c[6] == 1.0,
        })
        .collect()
}

/// Task 3, each piece against what the reference's pass did on the same
/// target from the same state (its record): the viewport of its draws, the
/// faces it drew, the texels it left, the state it gave back.
pub fn pass(c: &Check) -> Vec<(&'static str, Finding)> {
    let (s, r) = (c.student, c.reference);
    let n = cases::PROBE_SIZE as i64;
    let full = calls(s.get("calls_full"));
    let partial = calls(s.get("calls_partial"));
    let (ref_full, ref_partial) = (calls(r.get("calls_full")), calls(r.get("calls_partial")));
    let viewport_of = ref_full.first().map(|k| k.viewport);
    let both = || full.iter().chain(&partial);
    let viewports: Vec<String> = both()
        .filter(|k| Some(k.viewport) != viewport_of)
        .map(|k| format!("{:?}", k.viewport))
        .collect();
    let viewport = if both().count() == 0 {
        Finding::new(
            false,
            "the scene was never drawn (passes.surroundings was not called)".into(),
        )
    } else {
        finding(viewports, format!("every face drawn with the viewport (0, 0, {n}, {n})"), &format!("a face drawn with another viewport than the FBO's (0, 0, {n}, {n}) (the slide's \"Important\": glViewport before drawing into the FBO)"))
    };
    let mut bad = vec![];
    for (label, list, theirs) in [
        ("all faces", &full, &ref_full),
        ("the faces of a partial update", &partial, &ref_partial),
    ] {
        // What the reference's draws had: the target bound, each face's camera.
        let want = |of: fn(&Call) -> bool| !theirs.is_empty() && theirs.iter().all(of);
        let (bound, matches) = (want(|k| k.bound), want(|k| k.camera_matches));
        if let Some(k) = list.iter().find(|k| k.bound != bound || k.face < 0) {
            bad.push(format!(
                "{label}: a face drawn with {} bound",
                if k.bound {
                    "none of the cube's faces attached"
                } else {
                    "another framebuffer than the target's"
                }
            ));
            continue;
        }
        let faces: Vec<i64> = list.iter().map(|k| k.face).collect();
        let mut unique = faces.clone();
        unique.sort();
        unique.dedup();
        if unique.len() != faces.len() {
            bad.push(format!(
                "{label}: faces attached {faces:?}, one of them twice"
            ));
        }
        let mismatched: Vec<&str> = list
            .iter()
            .filter(|k| k.camera_matches != matches)
            .map(|k| crate::envmap::directions::FACES[k.face as usize])
            .collect();
        if !mismatched.is_empty() {
            bad.push(format!("{label}: faces {} drawn with another face's camera (GL_TEXTURE_CUBE_MAP_POSITIVE_X + i takes views[i])", mismatched.join(", ")));
        }
    }
    let attachment = finding(
        bad,
        "each face drawn once, into its own attachment, with its own camera",
        "attachments",
    );
    let magenta = s.get("magenta_full");
    let stale: usize = magenta.iter().map(|m| *m as usize).sum();
    let clear = if magenta.len() == 6 && magenta == r.get("magenta_full") {
        Finding::new(true, "every texel of every face drawn anew".into())
    } else {
        Finding::new(false, format!("{stale} texels of the faces keep what they held before (glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT) after attaching each face)"))
    };
    let faces = image_test_of(
        "faces",
        "pass_faces",
        c.reference,
        s,
        c.out,
        SOLUTION_FLIP_MAX,
    );
    let mirror_calls_of = |o: &Outcome| {
        o.get("mirror_calls_full")
            .iter()
            .chain(o.get("mirror_calls_partial"))
            .sum::<f32>()
    };
    let mirror_calls = mirror_calls_of(s);
    let self_reflection = if mirror_calls == mirror_calls_of(r) {
        Finding::new(
            true,
            "the reflecting object is not drawn into its own cube map".into(),
        )
    } else {
        Finding::new(false, format!("the reflecting object was drawn into its own cube map ({mirror_calls} times): from its centre, its inside hides everything else"))
    };
    let state = [
        ("all faces", s.get("after_full"), r.get("after_full")),
        (
            "a partial update",
            s.get("after_partial"),
            r.get("after_partial"),
        ),
    ]
    .iter()
    .filter(|(_, a, want)| a != want)
    .map(|(l, a, _)| {
        format!(
            "after {l}: draw framebuffer {}, viewport {:?}",
            a.first().copied().unwrap_or(-1.0),
            a.get(1..).unwrap_or_default()
        )
    })
    .collect::<Vec<_>>();
    let restored = finding(
        state,
        format!(
            "framebuffer 0 and the main viewport {:?} back after the pass",
            cases::MAIN_VIEWPORT
        ),
        &format!(
            "not restored (glBindFramebuffer(GL_FRAMEBUFFER, 0), glViewport{:?})",
            cases::MAIN_VIEWPORT
        ),
    );
    let untouched = s.get("magenta_partial");
    let mut bad = vec![];
    let missing: Vec<&str> = (0..6)
        .filter(|f| !full.iter().any(|k| k.face == *f as i64))
        .map(|f| crate::envmap::directions::FACES[f])
        .collect();
    if !missing.is_empty() {
        bad.push(format!(
            "asked for all six faces, {} not drawn",
            missing.join(", ")
        ));
    }
    for f in 0..6 {
        let drawn = partial.iter().any(|k| k.face == f as i64);
        let asked = ref_partial.iter().any(|k| k.face == f as i64);
        let kept = untouched.get(f).copied().unwrap_or(0.0) as i64 == n * n;
        if asked && !drawn {
            bad.push(format!(
                "{} was not drawn",
                crate::envmap::directions::FACES[f]
            ));
        } else if !asked && (drawn || !kept) {
            bad.push(format!(
                "{} was drawn, not asked for",
                crate::envmap::directions::FACES[f]
            ));
        }
    }
    let mask = finding(bad, "only the faces asked for drawn", "a partial update");
    vec![
        ("pass.viewport", viewport),
        ("pass.attachment", attachment),
        ("pass.clear", clear),
        ("pass.faces", faces),
        ("pass.no_self_reflection", self_reflection),
        ("pass.state_restored", restored),
        ("pass.face_mask", mask),
    ]
}

/// Task 4 against the four planes' test in f64; within 1e-5 of a plane either answer.
pub fn face_sees(reference: &Outcome, student: &Outcome) -> Finding {
    let got = student.get("sees");
    let cases = cases::face_sees_cases();
    if let Some(f) = Finding::miscounted("answers", cases.len(), got.len()) {
        return f;
    }
    let exact = reference.truth("sees");
    if exact.len() != 2 * cases.len() || exact.iter().any(|x| *x != 0.0 && *x != 1.0) {
        return Finding::new(false, crate::grading::no_truth("sees"));
    }
    let (mut missed, mut extra) = (0, 0);
    for (w, g) in exact.chunks(2).zip(got) {
        if w[0] == 1.0 {
            continue;
        }
        match (w[1] == 1.0, *g == 1.0) {
            (true, false) => missed += 1,
            (false, true) => extra += 1,
            _ => {}
        }
    }
    if missed + extra == 0 {
        return Finding::new(true, format!("all {} spheres: seen exactly where no plane of the face's frustum leaves them outside", cases.len()));
    }
    Finding::new(false, format!(
            "{missed} spheres a face may see are said unseen (that face would keep a stale picture), {extra} wholly outside a plane of its frustum said seen (a face updated for nothing), of {}",
            cases.len()
        ))
}

/// A scene: the last picture against the reference's; the static scene's cube
/// map, all faces rendered each frame, the same after every frame; the moving scene's faces
/// those whose frustum holds the orbiter before or after its move.
pub fn scene(c: &Check, name: &str) -> (Finding, Option<Finding>) {
    let image = finite_picture(
        c.student,
        image_test(
            &format!("scene_{name}"),
            c.reference,
            c.student,
            c.out,
            SOLUTION_FLIP_MAX,
        ),
    );
    let faces: Vec<[bool; 6]> = c
        .student
        .get("faces")
        .chunks(6)
        .map(|f| std::array::from_fn(|i| f[i] == 1.0))
        .collect();
    let exact = c.reference.truth("faces");
    if exact.is_empty() || !exact.len().is_multiple_of(6) {
        return (
            image,
            Some(Finding::new(false, crate::grading::no_truth("faces"))),
        );
    }
    let want: Vec<[bool; 6]> = exact
        .chunks(6)
        .map(|f| std::array::from_fn(|i| f[i] == 1.0))
        .collect();
    let counts = |v: &[[bool; 6]]| {
        v.iter()
            .map(|f| f.iter().filter(|b| **b).count())
            .collect::<Vec<_>>()
    };
    let second = if name == "static" {
        let same = match (
            c.student.images.get("faces_first"),
            c.student.images.get("faces_last"),
        ) {
            (Some(a), Some(b)) => a == b,
            _ => false,
        };
        match (faces == want, same) {
            (true, true) => Finding::new(true, "all six faces rendered each frame, the same texel for texel every time".to_string()),
            (false, _) => Finding::new(false, format!("faces rendered per frame {:?}, expected {:?}", counts(&faces), counts(&want))),
            (true, false) => Finding::new(false, "the static scene's cube map is not the same after the third frame as after the first: a frame's rendering depends on the last one's (a face not cleared, or the map read while it is drawn)".to_string()),
        }
    } else if faces == want {
        Finding::new(true, format!("faces rendered per frame {:?}: those that see the orbiter before or after its move", counts(&want)))
    } else {
        Finding::new(false, format!("faces rendered per frame {:?}, expected {:?}: those whose frustum holds the orbiter before or after it moved", counts(&faces), counts(&want)))
    };
    (image, Some(second))
}
