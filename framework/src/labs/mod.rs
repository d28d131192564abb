//! The labs: one per slide topic. Each lab's scaffold (scenes, passes, UI,
//! grading) lives here once, as one implementation of [`crate::lab::Lab`]; the
//! student's part is the lab's `Tasks` trait, implemented by `exercises/<lab>` and
//! `solutions/<lab>`.

pub mod dynamic_reflections;
pub mod environment_mapping;
pub mod glossy_reflections;
pub mod normal_map_generation;
pub mod normal_mapping;
pub mod planar_mirror;
pub mod refraction;
pub mod relief_mapping;

use crate::lab::Info;

/// The labs of the course not implemented yet, in the order of the slides.
pub const PLANNED: [Info; 0] = [];
