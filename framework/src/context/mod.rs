//! GL contexts. [`Context`] derefs to `glow::Context`, so raw GL is always at hand:
//! `ctx.stencil_func(glow::EQUAL, 1, 255)` is the slide's `glStencilFunc`.

mod headless;

pub use headless::HeadlessContext;

use glow::HasContext;
use std::ops::Deref;
use std::sync::Arc;

/// A current GL context and what it is running on.
#[derive(Clone)]
pub struct Context {
    gl: Arc<glow::Context>,
    /// `GL_RENDERER`, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub renderer: String,
    /// `GL_VERSION`, e.g. `4.5 (Core Profile) Mesa 22.3.6`.
    pub version: String,
}

impl Context {
    /// Wraps a loaded glow context; reads `GL_RENDERER` and `GL_VERSION` once.
    pub fn from_glow(gl: Arc<glow::Context>) -> Self {
        // SAFETY: the caller hands a context that is current on this thread.
        let (renderer, version) = unsafe {
            (
                gl.get_parameter_string(glow::RENDERER),
                gl.get_parameter_string(glow::VERSION),
            )
        };
        Self {
            gl,
            renderer,
            version,
        }
    }

    /// The shared glow context (egui_glow wants an `Arc`).
    pub fn glow(&self) -> &Arc<glow::Context> {
        &self.gl
    }
}

impl Deref for Context {
    type Target = glow::Context;
    fn deref(&self) -> &glow::Context {
        &self.gl
    }
}
