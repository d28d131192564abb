//! GL helpers that remove boilerplate (loading, VAOs, compilation), never the GL
//! calls a slide teaches.

// Public for its unit tests (tests/suite/framework_units.rs).
#[doc(hidden)]
pub mod contain;
pub mod framebuffer;
pub mod mesh;
pub mod owned;
pub mod preprocess;
pub mod sealed;
pub mod shader;
pub mod state;
pub mod texture;

pub use framebuffer::{render_rgba32f, render_rgba8, Framebuffer};
pub use mesh::GpuMesh;
pub use shader::Program;
pub use state::GlState;
pub use texture::{ColorSpace, Texture2d};
