//! The lab's checks: against the exact answers that [`super::expect`] recorded
//! with the reference's outcome (GL's face table, the frustum test in f64), and
//! against the reference's record itself for the GL state the scaffold read and
//! for pictures. No check computes an answer of its own.

use super::{cases, scene};
use crate::core::state::FLOAT_FORMATS;
use crate::envmap::directions::FACES;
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

/// Task 3's tests on the pass's state, in order, each with its finding or
/// pieces: all but the faces' picture.
pub(super) fn state_tests<T>(of: [T; 6]) -> Vec<(&'static str, T)> {
    [
        "pass.viewport",
        "pass.attachment",
        "pass.clear",
        "pass.no_self_reflection",
        "pass.state_restored",
        "pass.face_mask",
    ]
    .into_iter()
    .zip(of)
    .collect()
}

pub(super) struct Call {
    pub viewport: [i64; 4],
    pub bound: bool,
    pub face: i64,
    pub camera_matches: bool,
}

pub(super) fn calls(v: &[f32]) -> Vec<Call> {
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

/// Task 3's faces after the pass on all six, against the reference's picture.
pub fn pass_faces(c: &Check) -> Finding {
    image_test_of(
        "faces",
        "pass_faces",
        c.reference,
        c.student,
        c.out,
        SOLUTION_FLIP_MAX,
    )
}

/// Task 3's pieces, for its digests ([`crate::grading::digests`]): what the
/// full check (the trusted side's `pass_check`) compares with the
/// reference's pass, read from one side's record. The viewport as whether
/// every draw has the target's (the slide's rule); each update's draws as
/// whether they all had the target bound with a face attached, a face twice,
/// their own face's camera; the faces' texels left as they were; the state
/// after each update; which faces each update drew, as [`cases::PARTIAL`]
/// asks.
pub fn pass_pieces(o: &Outcome) -> Vec<(&'static str, Pieces)> {
    let b = digests::flag;
    let n = cases::PROBE_SIZE as i64;
    let updates = [("full", "all faces"), ("partial", "a partial update")];
    let of = |key: &str| calls(o.get(&format!("calls_{key}")));
    let (full, partial) = (of("full"), of("partial"));
    let both = || full.iter().chain(&partial);
    let viewport = vec![
        (
            "whether the scene is drawn".to_string(),
            b(both().count() > 0),
        ),
        (
            "whether every face is drawn with the target's viewport".to_string(),
            b(both().all(|k| k.viewport == [0, 0, n, n])),
        ),
    ];
    let mut attachment = vec![];
    for ((_, label), list) in updates.iter().zip([&full, &partial]) {
        let mut faces: Vec<i64> = list.iter().map(|k| k.face).collect();
        faces.sort_unstable();
        faces.dedup();
        attachment.extend([
            (
                format!("in {label}, whether every draw has the target bound with a face attached"),
                b(list.iter().all(|k| k.bound && k.face >= 0)),
            ),
            (
                format!("in {label}, whether a face is attached twice"),
                b(faces.len() != list.len()),
            ),
            (
                format!("in {label}, whether every face is drawn with its own camera"),
                b(list.iter().all(|k| k.camera_matches)),
            ),
        ]);
    }
    let at = |v: &[f32], i: usize| v.get(i).copied().unwrap_or(f32::NAN);
    let magenta = o.get("magenta_full");
    let mut clear = vec![(
        "how many faces are read after the pass".to_string(),
        magenta.len() as f32,
    )];
    for (f, name) in FACES.iter().enumerate() {
        clear.push((
            format!("how many texels of face {name} keep what they held"),
            at(magenta, f),
        ));
    }
    let mirror: f32 = ["mirror_calls_full", "mirror_calls_partial"]
        .iter()
        .flat_map(|k| o.get(k))
        .sum();
    let self_reflection = vec![(
        "how many times the reflecting object is drawn into its own cube map".to_string(),
        mirror,
    )];
    let mut restored = vec![];
    for (key, label) in updates {
        let after = o.get(&format!("after_{key}"));
        restored.push((
            format!("how many values of the state are read after {label}"),
            after.len() as f32,
        ));
        for (i, name) in super::cases::AFTER_STATE.iter().enumerate() {
            restored.push((
                format!("the {} after {label}", name.replace('_', " ")),
                at(after, i),
            ));
        }
    }
    let kept = o.get("magenta_partial");
    let mut mask = vec![];
    for (f, name) in FACES.iter().enumerate() {
        let drawn = |list: &[Call]| b(list.iter().any(|k| k.face == f as i64));
        mask.push((
            format!("whether face {name} is drawn when all six are asked for"),
            drawn(&full),
        ));
        if cases::PARTIAL[f] {
            mask.push((
                format!("whether face {name} is drawn when a partial update asks for it"),
                drawn(&partial),
            ));
        } else {
            mask.push((
                format!(
                    "whether face {name} is drawn by a partial update that does not ask for it"
                ),
                drawn(&partial),
            ));
            mask.push((
                format!("whether face {name} keeps its texels in a partial update that does not ask for it"),
                b(at(kept, f) as i64 == n * n),
            ));
        }
    }
    state_tests([viewport, attachment, clear, self_reflection, restored, mask])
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
