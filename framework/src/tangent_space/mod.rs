//! Tangent space, as normal_mapping teaches it and the labs that draw a normal
//! map on a mesh use it: the tangent frames built by that lab's tasks, and the
//! mesh pass that reads a tangent-space or object-space map.

pub mod frames;
pub mod mesh;

/// The normal_mapping solution's GLSL folder (`decode_normal`,
/// `shading_normal`): what the mesh pass includes in the labs built on it.
pub fn solution_glsl() -> std::path::PathBuf {
    crate::lab::glsl_dir(
        crate::labs::normal_mapping::INFO.name,
        crate::lab::Side::Solution,
    )
}
