//! Task 4's full check of the texture's parameters against the reference's,
//! in words that state the answer. The trusted side's: the students' edition
//! grades those tests by digest ([`super::grade::upload_pieces`]).

use super::cases;
use super::grade::{upload_bound, upload_box_average, upload_state, UPLOAD_TESTS};
use crate::core::state::FLOAT_FORMATS;
use crate::grading::{Finding, Outcome};
use crate::lab::Verdict;

/// Task 4 against the state the reference's upload leaves (its record).
pub fn upload(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let at = |name: &str| upload_state(student, name) as u32;
    // Compared as recorded, not as GL enums, so that no rounding hides a difference.
    let as_reference = |name: &str| upload_state(student, name) == upload_state(reference, name);
    let verdict = |i: usize, f: Finding| Verdict::of(UPLOAD_TESTS[i].0, f);
    if let Err(f) = upload_bound(student) {
        return (1..UPLOAD_TESTS.len())
            .map(|i| verdict(i, f.clone()))
            .collect();
    }
    let format = at("internal_format");
    let float_format = if FLOAT_FORMATS.contains(&format) {
        Finding::new(
            true,
            format!("internal format 0x{format:04X}, a float format: the HDR values are kept"),
        )
    } else {
        Finding::new(false, format!("internal format 0x{format:04X} is not a float format (GL_RGB16F): an 8-bit or sRGB format clamps the environment's radiance to [0, 1]"))
    };
    let (min, mag) = (at("min_filter"), at("mag_filter"));
    let filtering = if as_reference("min_filter") && as_reference("mag_filter") {
        Finding::new(true, "GL_LINEAR_MIPMAP_LINEAR and GL_LINEAR".into())
    } else {
        Finding::new(false, format!("filters 0x{min:04X} (min) and 0x{mag:04X} (mag): trilinear filtering is GL_TEXTURE_MIN_FILTER = GL_LINEAR_MIPMAP_LINEAR, GL_TEXTURE_MAG_FILTER = GL_LINEAR"))
    };
    let wraps: Vec<&str> = ["wrap_s", "wrap_t", "wrap_r"]
        .into_iter()
        .filter(|w| !as_reference(w))
        .collect();
    let wrap = if wraps.is_empty() {
        Finding::new(true, "GL_CLAMP_TO_EDGE on S, T and R".into())
    } else {
        Finding::new(
            false,
            format!(
                "{} not GL_CLAMP_TO_EDGE: a face's filter must not wrap to its opposite edge",
                wraps.join(", ")
            ),
        )
    };
    let box_ok = upload_box_average(student);
    // The levels a lookup may read: from 0 to at least the 1×1 level.
    let top = cases::UPLOAD_SIZE.trailing_zeros();
    let (base, max) = (at("base_level"), at("max_level"));
    let made = as_reference("top_level_width") && box_ok;
    let mipmaps = if made && (!as_reference("base_level") || max < top) {
        Finding::new(false, format!("the levels are made, but GL_TEXTURE_BASE_LEVEL {base} and GL_TEXTURE_MAX_LEVEL {max} keep a lookup from reading levels 0 to {top}: leave them at 0 and 1000"))
    } else if made {
        Finding::new(
            true,
            "levels 1 to 4 made (glGenerateMipmap), level 1 the average of level 0".into(),
        )
    } else {
        Finding::new(false, "the mipmap levels are missing or not the average of level 0: glGenerateMipmap(GL_TEXTURE_CUBE_MAP) after the six faces".into())
    };
    let seamless = if as_reference("seamless") {
        Finding::new(true, "GL_TEXTURE_CUBE_MAP_SEAMLESS enabled".into())
    } else {
        Finding::new(false, "GL_TEXTURE_CUBE_MAP_SEAMLESS is not enabled: glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS), or each face's edge shows as a seam".into())
    };
    [float_format, filtering, wrap, mipmaps, seamless]
        .into_iter()
        .enumerate()
        .map(|(i, f)| verdict(i + 1, f))
        .collect()
}
