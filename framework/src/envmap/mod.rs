//! What the four environment labs share (environment_mapping, dynamic_reflections,
//! refraction and glossy_reflections): the environments, the directions of a cube
//! map's and a panorama's texels, and the sky behind the objects. A lab takes
//! these from here and another lab's tasks only from that lab's solution.

pub mod environment;
pub mod sky;
pub mod window;
answers!(directions);

pub use environment::Environment;
pub use sky::Mode;

/// The cube map of `faces` (`size` texels a side) uploaded by `upload`, the
/// environment_mapping solution's task, as a texture that deletes itself.
pub fn upload(
    gl: &crate::Context,
    upload: &dyn crate::labs::environment_mapping::Tasks,
    size: u32,
    faces: &[Vec<f32>; 6],
) -> Result<crate::core::owned::Texture, crate::grading::Failure> {
    let cube = crate::grading::catch(|| upload.upload_cube_map(gl, size, faces))?;
    Ok(crate::core::owned::Texture::adopt(gl, cube))
}

/// The environment_mapping solution's GLSL folder: its `tasks.glsl` draws the
/// background and the reflections of the labs built on that lab's solution.
pub fn solution_glsl() -> std::path::PathBuf {
    crate::lab::glsl_dir(
        crate::labs::environment_mapping::INFO.name,
        crate::lab::Side::Solution,
    )
}
