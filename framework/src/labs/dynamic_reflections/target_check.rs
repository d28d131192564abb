//! Task 1b's full check: the target's state against the reference's, in
//! words that state the answer. The trusted side's: the students' edition
//! grades the probe by digest ([`super::grade::create_pieces`]).

use super::cases;
use super::grade::{finding, raw};
use crate::core::state::FLOAT_FORMATS;
use crate::grading::{Finding, Outcome};

fn at(state: &[f32], name: &str) -> i64 {
    crate::grading::state_of(&cases::CREATE_STATE, state, name)
}

/// Task 1b, from the state GL reports of the target, against the reference's.
pub fn create(reference: &Outcome, student: &Outcome) -> Vec<(&'static str, Finding)> {
    let (s, r) = (student.get("state"), reference.get("state"));
    let a = |n| at(s, n);
    let gl = |v: u32| v as i64;
    // Each piece as the reference's target has it.
    let same = |names: &[&str]| names.iter().all(|n| raw(s, n) == raw(r, n));
    let complete = match (same(&["complete"]), a("bound_after")) {
        (true, _) if !same(&["bound_after"]) => Finding::new(false, format!("the framebuffer is complete but framebuffer {}, not 0, is left bound: glBindFramebuffer(GL_FRAMEBUFFER, 0) once it is made", a("bound_after"))),
        (true, _) => Finding::new(true, "glCheckFramebufferStatus: GL_FRAMEBUFFER_COMPLETE".into()),
        (false, _) => Finding::new(false, "the framebuffer is not complete (glCheckFramebufferStatus)".into()),
    };
    let mut bad = vec![];
    if !same(&["colour_type", "colour_is_cube"]) {
        bad.push(
            "GL_COLOR_ATTACHMENT0 is not the returned cube texture (glFramebufferTexture2D)"
                .to_string(),
        );
    } else {
        if !same(&["colour_face"]) {
            bad.push(format!(
                "the face attached is 0x{:04X}, not GL_TEXTURE_CUBE_MAP_POSITIVE_X",
                a("colour_face")
            ));
        }
        if !same(&["colour_level"]) {
            bad.push(format!("level {} is attached, not 0", a("colour_level")));
        }
    }
    if !same(&["faces_of_size"]) {
        bad.push(format!(
            "the texture is not a cube map of six {0}×{0} faces",
            cases::PROBE_SIZE
        ));
    } else if !same(&["formats_agree"]) {
        bad.push(
            "the six faces are not all in the same format (a glTexImage2D for each, GL_RGBA16F)"
                .into(),
        );
    }
    let floats = FLOAT_FORMATS.map(gl);
    if !floats.contains(&a("internal_format")) {
        bad.push(format!(
            "internal format 0x{:04X} is not a float format (GL_RGBA16F)",
            a("internal_format")
        ));
    }
    if !same(&["min_filter", "mag_filter"]) {
        bad.push("filters are not GL_LINEAR (a mipmapped filter without mipmaps leaves the cube incomplete: black)".into());
    }
    if !same(&["wrap_s", "wrap_t", "wrap_r"]) {
        bad.push("S, T and R are not all GL_CLAMP_TO_EDGE".into());
    }
    let colour = finding(
        bad,
        "the cube's face +X, level 0, RGBA16F, linear, clamped, on GL_COLOR_ATTACHMENT0",
        "the colour attachment",
    );
    let mut bad = vec![];
    if !same(&["depth_type", "depth_is_renderbuffer"]) {
        bad.push("no depth render buffer on GL_DEPTH_ATTACHMENT (glFramebufferRenderbuffer): without it nothing is depth-tested in the faces".to_string());
    } else {
        if !same(&["depth_size_ok"]) {
            bad.push(format!(
                "the render buffer is not {0}×{0}",
                cases::PROBE_SIZE
            ));
        }
        if a("depth_bits") <= 0 {
            bad.push("the render buffer has no depth bits (GL_DEPTH_COMPONENT24)".into());
        }
    }
    let depth = finding(
        bad,
        "a depth render buffer of the faces' size on GL_DEPTH_ATTACHMENT",
        "the depth attachment",
    );
    vec![
        ("fbo.complete", complete),
        ("fbo.colour_attachment", colour),
        ("fbo.depth_attachment", depth),
    ]
}
