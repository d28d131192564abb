//! The integration tests that grade, render and build, in one binary: one
//! build and link instead of one per file, and libtest shares their tests out
//! over the cores (GL ones at one turn per core, see `common::gl`; those that
//! build a submission in the one build slot, one at a time, see
//! `common::slot`). The test that seals the process's shaders for good
//! (`sealed`) and those that read only files (`handouts`, `totals`,
//! `mutation_coverage`) keep binaries of their own.

#[path = "../common/mod.rs"]
mod common;

mod alternatives;
mod arguments;
mod class;
mod cli;
mod desktop;
mod dynamic_reflections_expectations;
mod dynamic_reflections_mistakes;
mod edition;
mod environment_mapping_expectations;
mod environment_mapping_mistakes;
mod framework_labs;
mod framework_units;
mod gl_floor;
mod glossy_reflections_expectations;
mod glossy_reflections_mistakes;
mod gradescope;
mod headless;
mod integrity;
mod layers;
mod normal_map_generation_chain;
mod normal_map_generation_expectations;
mod normal_map_generation_mistakes;
mod normal_mapping_expectations;
mod normal_mapping_mistakes;
mod partial_credit;
mod planar_mirror_expectations;
mod planar_mirror_mistakes;
mod prairielearn;
mod recorded;
mod refraction_expectations;
mod refraction_mistakes;
mod relief_mapping_curved;
mod relief_mapping_expectations;
mod relief_mapping_mistakes;
mod scaffold;
mod submissions;
