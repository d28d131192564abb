//! What the four environment labs share (environment_mapping, dynamic_reflections,
//! refraction and glossy_reflections): the environments, the directions of a cube
//! map's and a panorama's texels, and the sky behind the objects. A lab takes
//! these from here and another lab's tasks only from that lab's solution.

pub mod environment;
pub mod sky;
answers!(directions);

pub use environment::Environment;
pub use sky::Mode;
