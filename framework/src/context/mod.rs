//! GL contexts. [`Context`] derefs to `glow::Context`, so raw GL is always at hand:
//! `ctx.stencil_func(glow::EQUAL, 1, 255)` is the slide's `glStencilFunc`.

mod headless;
pub mod platform;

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
    /// The GLSL version every shader is compiled with: the context's (410 on
    /// macOS), capped by `LABS_GL_VERSION` (see [`requested_version`]).
    pub glsl: u32,
    /// How the context was made, e.g. `EGL 1.5, device` or `GLX 1.4, window`.
    pub via: String,
}

/// The core-profile context attributes of the requested version, for a window
/// (`raw`) or for none, and that version.
pub(crate) fn core_attributes(
    raw: Option<raw_window_handle::RawWindowHandle>,
) -> crate::Result<(glutin::context::ContextAttributes, (u8, u8))> {
    use glutin::context::{ContextApi, ContextAttributesBuilder, GlProfile, Version};
    let (major, minor) = requested_version()?;
    let attributes = ContextAttributesBuilder::new()
        .with_profile(GlProfile::Core)
        .with_context_api(ContextApi::OpenGl(Some(Version::new(major, minor))))
        .build(raw);
    Ok((attributes, (major, minor)))
}

/// GL loaded through `display`, whose context is current on this thread; `via`
/// says on what (`device`, `window`).
pub(crate) fn load(display: &impl glutin::display::GlDisplay, via: &str) -> Context {
    // SAFETY: the caller's context is current on this thread.
    let gl = unsafe {
        glow::Context::from_loader_function(|name| {
            let name = std::ffi::CString::new(name).expect("GL names have no NUL");
            display.get_proc_address(&name)
        })
    };
    let mut ctx = Context::from_glow(Arc::new(gl));
    ctx.via = format!("{}, {via}", display.version_string());
    ctx
}

/// The floor every lab works on: GL 4.1 core (macOS's ceiling).
pub const FLOOR: (u8, u8) = (4, 1);

/// The GL version the contexts ask for: `LABS_GL_VERSION` (`4.1` … `4.6`), else
/// the floor (drivers give their highest compatible version for it, except
/// where `LABS_GL_VERSION` caps what the labs use).
pub fn requested_version() -> crate::Result<(u8, u8)> {
    match std::env::var("LABS_GL_VERSION") {
        Err(_) => Ok(FLOOR),
        Ok(v) => v
            .split_once('.')
            .and_then(|(a, b)| Some((a.parse().ok()?, b.parse().ok()?)))
            .filter(|&(a, b): &(u8, u8)| (a, b) >= FLOOR && a == 4 && b <= 6)
            .ok_or_else(|| {
                crate::err!("LABS_GL_VERSION={v}: expected a version from 4.1 to 4.6, e.g. 4.1")
            }),
    }
}

/// The GLSL version for a context of version `(major, minor)`: `4.x` compiles
/// `#version 4x0 core`, capped at what `LABS_GL_VERSION` asks for.
fn glsl_for(major: u32, minor: u32) -> u32 {
    let cap = std::env::var_os("LABS_GL_VERSION")
        .and(requested_version().ok())
        .map_or(u32::MAX, |(a, b)| a as u32 * 100 + b as u32 * 10);
    (major * 100 + minor * 10).min(cap)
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
        let v = gl.version();
        Self {
            glsl: glsl_for(v.major, v.minor),
            via: String::new(),
            gl,
            renderer,
            version,
        }
    }

    /// The renderer, the GL version and the GLSL the shaders are compiled with:
    /// what every report names.
    pub fn describe(&self) -> String {
        let via = if self.via.is_empty() {
            String::new()
        } else {
            format!("; {}", self.via)
        };
        format!(
            "{}; GL {}; GLSL {}{via}",
            self.renderer, self.version, self.glsl
        )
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
