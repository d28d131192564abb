//! The answers the lab's checks compare with, computed from the probes' cases
//! on the trusted side alone ([`crate::lab::Ran::expects`]): the code a
//! students' edition leaves out, its public cases' answers recorded instead.

use super::{cases, scene, truth};

/// Task 2b: `perspective(90°, 1, near, far)` at the probe's planes.
pub fn projection() -> Vec<f64> {
    projection_of(cases::CAMERA_PLANES.0, cases::CAMERA_PLANES.1)
}

/// Task 2a: the exact projection of near 1, far 10, then per face the unit
/// direction of each of [`super::cases::view_grid`]'s texels (GL's face table read backwards).
pub fn view_directions() -> Vec<f64> {
    let mut v = projection_of(1.0, 10.0);
    for f in 0..6 {
        for st in super::cases::view_grid() {
            let d = crate::envmap::directions::cube_direction(f, st).normalize();
            v.extend(d.to_array());
        }
    }
    v
}

fn projection_of(near: f32, far: f32) -> Vec<f64> {
    let m = truth::face_projection(near, far).to_cols_array();
    m.iter().map(|x| *x as f64).collect()
}

/// Where GL's face table puts each face's satellite marker: `(face, s, t)`.
pub fn satellites() -> Vec<f64> {
    let markers = scene::markers(3.0, None);
    (0..6)
        .flat_map(|f| {
            let (face, st) =
                crate::envmap::directions::cube_face(markers[2 * f + 1].centre.as_dvec3());
            [face as f64, st.x, st.y]
        })
        .collect()
}

/// Task 4: `[undecided, sees]` of each case: whether the sphere lies within
/// 1e-5 of a plane of the face's frustum (either answer is taken there), and
/// whether no plane leaves it wholly outside.
pub fn face_sees() -> Vec<f64> {
    cases::face_sees_cases()
        .iter()
        .flat_map(|(f, c, o, r)| {
            let (c, o, r) = (c.as_dvec3(), o.as_dvec3(), *r as f64);
            let m = truth::margins(*f, c, o, r);
            let undecided = m.iter().any(|x| x.abs() < 1e-5);
            let sees = truth::face_sees(*f, c, o, r);
            [undecided, sees].map(|b| f64::from(u8::from(b)))
        })
        .collect()
}

/// A scene's faces to render at each frame, six a frame: all of them at the
/// first frame and where the scene does not skip, else those whose frustum
/// holds the orbiter before or after its move.
pub fn scene_faces(name: &str) -> Option<Vec<f64>> {
    let frames = scene::frames(name)?;
    let centre = frames.centre.as_dvec3();
    let mut faces = vec![];
    for k in 0..frames.times.len() {
        for f in 0..6 {
            let render = k == 0
                || !frames.skip
                || match (frames.times[k - 1], frames.times[k]) {
                    (Some(a), Some(b)) if a != b => [a, b].iter().any(|t| {
                        let orbiter = frames.centre + scene::orbiter(*t);
                        truth::face_sees(f, centre, orbiter.as_dvec3(), 0.3)
                    }),
                    _ => false,
                };
            faces.push(f64::from(u8::from(render)));
        }
    }
    Some(faces)
}
