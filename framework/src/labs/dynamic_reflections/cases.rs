//! The probes' inputs: the cases, sizes and states every probe of the lab runs on,
//! which the runs (probes.rs) and the checks (`grade.rs`) both read.

use crate::rng::Rng;
use glam::{DVec2, Vec3};

/// The statuses task 1a is asked about, with the name its message must hold
/// (`None`: any message; the first is the one that is no error).
pub const STATUSES: [(u32, Option<&str>); 11] = [
    (glow::FRAMEBUFFER_COMPLETE, None),
    (
        glow::FRAMEBUFFER_UNDEFINED,
        Some("GL_FRAMEBUFFER_UNDEFINED"),
    ),
    (
        glow::FRAMEBUFFER_INCOMPLETE_ATTACHMENT,
        Some("GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT"),
    ),
    (
        glow::FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT,
        Some("GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT"),
    ),
    (
        glow::FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER,
        Some("GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER"),
    ),
    (
        glow::FRAMEBUFFER_INCOMPLETE_READ_BUFFER,
        Some("GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER"),
    ),
    (
        glow::FRAMEBUFFER_UNSUPPORTED,
        Some("GL_FRAMEBUFFER_UNSUPPORTED"),
    ),
    (
        glow::FRAMEBUFFER_INCOMPLETE_MULTISAMPLE,
        Some("GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE"),
    ),
    (
        glow::FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS,
        Some("GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS"),
    ),
    // glCheckFramebufferStatus's 0 (it failed) and a value GL does not define.
    (0, None),
    (0x1234, None),
];

/// The face side of the create and pass probes.
pub const PROBE_SIZE: u32 = 32;

/// The main viewport the pass probe sets before task 3, smaller than a face.
/// Its origin is not (0, 0), so that a restore that sets only the size shows.
pub const MAIN_VIEWPORT: [i32; 4] = [3, 5, 20, 12];

/// The faces of the pass probe's second call.
pub const PARTIAL: [bool; 6] = [true, false, true, false, false, true];

/// The centre and planes of the cameras probe.
pub const CAMERA_CENTRE: Vec3 = Vec3::new(0.3, -0.2, 0.5);

pub const CAMERA_PLANES: (f32, f32) = (0.1, 50.0);

/// Task 4: random spheres around random centres, many near a plane.
pub fn face_sees_cases() -> Vec<(usize, Vec3, Vec3, f32)> {
    let mut rng = Rng::cases(41);
    (0..1200)
        .map(|i| {
            let centre = rng.vec3(-1.0, 1.0);
            let radius = rng.range(0.05, 1.0);
            let d = rng.unit() * rng.range(0.1, 6.0);
            (i % 6, centre, centre + d, radius)
        })
        .collect()
}

/// The GL state the create probe reads, in this order.
pub const CREATE_STATE: [&str; 18] = [
    "complete",
    "bound_after",
    "formats_agree",
    "colour_type",
    "colour_is_cube",
    "colour_face",
    "colour_level",
    "faces_of_size",
    "internal_format",
    "min_filter",
    "mag_filter",
    "wrap_s",
    "wrap_t",
    "wrap_r",
    "depth_type",
    "depth_is_renderbuffer",
    "depth_size_ok",
    "depth_bits",
];

pub(super) fn encode(messages: &[Option<String>]) -> Vec<f32> {
    messages
        .iter()
        .flat_map(|m| match m {
            None => vec![-1.0],
            Some(s) => std::iter::once(s.chars().count() as f32)
                .chain(s.chars().map(|c| c as u32 as f32))
                .collect(),
        })
        .collect()
}

/// The messages of [`encode`]d statuses.
pub fn decode(v: &[f32]) -> Vec<Option<String>> {
    let mut out = vec![];
    let mut i = 0;
    while i < v.len() {
        if v[i] < 0.0 {
            out.push(None);
            i += 1;
        } else {
            let n = v[i] as usize;
            let s = v
                .get(i + 1..i + 1 + n)
                .unwrap_or_default()
                .iter()
                .filter_map(|c| char::from_u32(*c as u32))
                .collect();
            out.push(Some(s));
            i += 1 + n;
        }
    }
    out
}

/// The face side of the orientation probe.
pub const ORIENTATION_SIZE: u32 = 64;

/// The texel centres of a face that task 2a's check sends through a view:
/// a 5×5 grid of `(s, t)`.
pub fn view_grid() -> Vec<DVec2> {
    (0..5)
        .flat_map(|j| (0..5).map(move |i| DVec2::new(0.1 + 0.2 * i as f64, 0.1 + 0.2 * j as f64)))
        .collect()
}

/// The state read after the pass: draw framebuffer binding, viewport.
pub const AFTER_STATE: [&str; 5] = ["draw_framebuffer", "x", "y", "w", "h"];
