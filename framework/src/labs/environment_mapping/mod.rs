//! Lab `environment_mapping`: the reflected vector, the sphere map and two other
//! parameterisations of the sphere of directions, and the cube map (slides
//! "Environment Mapping" to "Cube mapping en pratique").
//!
//! The student implements [`Tasks`]; everything else (environments, maps, passes,
//! grading) is the scaffold below.

pub mod app;
pub mod env;
pub mod inverse;
pub mod render;
answers!(cases, grade, probes);
trusted!(bench, expect, truth, upload_check);

use crate::Context;
use glam::{Vec2, Vec3};

crate::tasks! {
/// The student's tasks, numbered as in `docs/labs/environment_mapping.md`.
pub trait Tasks: Sync {
    /// Task 1a. The slide's reflected vector: `u` goes from the eye to the point,
    /// `n` is unit; `r` has the length of `u`.
    fn reflect(&self, u: Vec3, n: Vec3) -> Vec3;

    /// Task 2a. GL_SPHERE_MAP's `(s, t)` of a unit view-space direction `r`. At
    /// `r = (0, 0, -1)` (`m = 0`) every point of the disc's rim is right: return
    /// one, never NaN.
    fn sphere_map(&self, r: Vec3) -> Vec2;

    /// Task 2c. The inverse: the unit view-space direction stored at `(s, t)` of
    /// a sphere map, `None` off the disc.
    fn sphere_map_direction(&self, st: Vec2) -> Option<Vec3>;

    /// Task 2d. The dual paraboloid: the map (0 front, `rz >= 0`; 1 back) and
    /// `(s, t)` of a unit direction.
    fn dual_paraboloid(&self, r: Vec3) -> (usize, Vec2);

    /// Task 2e. The latitude-longitude map's `(s, t)` of a direction `r` of any
    /// length but zero (a look-up's direction, as GLSL's `texture` takes one).
    fn lat_long(&self, r: Vec3) -> Vec2;

    /// Task 3. The cube map's face (GL's order: +X, -X, +Y, -Y, +Z, -Z) and
    /// `(s, t)` of a direction of any length, by the slide's rule.
    fn cube_face(&self, r: Vec3) -> (usize, Vec2);

    /// Task 4. A cube map texture of six `size`² RGB float faces (GL's face
    /// order, row `j` at `t = (j + ½) / size`): uploaded, filtered trilinearly
    /// with mipmaps, clamped to the edge; and the context's
    /// `GL_TEXTURE_CUBE_MAP_SEAMLESS` on (a state of the context, not the texture's).
    fn upload_cube_map(&self, gl: &Context, size: u32, faces: &[Vec<f32>; 6]) -> glow::Texture;
}
}

crate::lab! {
    /// The lab, on both sides' tasks. Its GLSL tasks (1b `world_reflection`, 2b
    /// `sphere_map_st`) are each side's `shaders/tasks.glsl`.
    pub struct EnvironmentMapping;
    info: "environment_mapping", "Sphere and cube environment maps", "Environment Mapping … Cube mapping en pratique", render::SCENES;
    probes: probes::all; bench: bench::run;
    scenes: |_| app::Window, render::scene, render::SCENES[0];
}
