//! The thin framework of the rendering labs.
//!
//! Layered like three-d: [`context`] (GL contexts, headless or windowed, whose
//! [`Context`] derefs to `glow::Context`), [`core`] (shaders, meshes, textures,
//! framebuffers: the boilerplate, never the calls a slide teaches), [`geometry`]
//! (CPU meshes), [`compare`] (image metrics), [`lab`] (the shape every lab has: the
//! [`lab::Lab`] trait, its probes and the generic runners) and [`labs`] (the scaffold
//! of each lab, written once, with the student's tasks as a trait).

pub mod assets;
pub mod camera;
pub mod compare;
pub mod compare_view;
pub mod context;
pub mod core;
pub mod cpu;
pub mod geometry;
pub mod grading;
pub mod lab;
pub mod labs;
pub mod plot;
pub mod progress;
pub mod rng;
pub mod timing;
pub mod window;

pub use context::Context;
pub use glam;
pub use glow;
pub use glow::HasContext;

/// Errors a user can act on: a message with the file (and line) it is about.
#[derive(Debug)]
pub struct Error(pub String);

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Error {}

pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Builds an [`Error`] with `format!` syntax.
#[macro_export]
macro_rules! err {
    ($($arg:tt)*) => { $crate::Error(format!($($arg)*)) };
}
