//! The thin framework of the rendering labs.
//!
//! Layered like three-d: [`context`] (GL contexts, headless or windowed, whose
//! [`Context`] derefs to `glow::Context`), [`core`] (shaders, meshes, textures,
//! framebuffers: the boilerplate, never the calls a slide teaches), [`geometry`]
//! (CPU meshes), [`compare`] (image metrics), [`lab`] (the shape every lab has: the
//! [`lab::Lab`] trait, its probes and the generic runners) and [`labs`] (the scaffold
//! of each lab, written once, with the student's tasks as a trait).

/// Modules that hold the tasks' answers (ground truths, independent checks,
/// the tests' inputs): public with the feature `answers`, which only the
/// project's tests enable, and private to this crate otherwise, so that an
/// exercise crate built for grading cannot call them.
// Only the labs' modules use it, which the unit-test build leaves out.
macro_rules! answers {
    ($($m:ident),* $(,)?) => {$(
        #[cfg(feature = "answers")]
        pub mod $m;
        #[cfg(not(feature = "answers"))]
        #[allow(dead_code, unused_imports)]
        pub(crate) mod $m;
    )*};
}

/// Modules of the trusted side alone (see the feature `truth`), public to the
/// project's tests as [`answers!`]'s are.
macro_rules! trusted {
    ($($m:ident),* $(,)?) => {$(
        #[cfg(all(feature = "truth", feature = "answers"))]
        pub mod $m;
        #[cfg(all(feature = "truth", not(feature = "answers")))]
        #[allow(dead_code, unused_imports)]
        pub(crate) mod $m;
    )*};
}

/// A function of the trusted side (`f`, of no argument: what `Ran::expects`
/// takes), in a build without it one that is never called: a student's worker
/// computes no answer. `truth!(check f)` is the full check of a probe graded by
/// digest ([`lab::Probe::by_digest`]), whose messages state the answer; a build
/// without the trusted side grades that probe from its digests alone, and its
/// check there judges nothing.
#[cfg(feature = "truth")]
macro_rules! truth {
    (check $f:expr) => {
        $f
    };
    ($f:expr) => {
        $f
    };
}
#[cfg(not(feature = "truth"))]
macro_rules! truth {
    (check $f:expr) => {
        // No verdict: "the grader gave this test no verdict".
        |_: &$crate::lab::Check| -> Vec<$crate::lab::Verdict> { vec![] }
    };
    ($f:expr) => {
        || unreachable!("a build without the trusted side computed an answer")
    };
}

/// A probe's inputs that take a task's answer to make (see
/// [`grading::inputs`]): `make` on the trusted side, recorded by `labs record`;
/// read back from the recording in a build without it.
#[cfg(feature = "truth")]
macro_rules! given {
    ($key:expr, $make:expr) => {
        $crate::grading::inputs::recorded($key, $make)
    };
}
#[cfg(not(feature = "truth"))]
macro_rules! given {
    ($key:expr, $make:expr) => {
        match $crate::grading::inputs::read($key) {
            Ok(v) => v,
            Err(e) => panic!("{e}"),
        }
    };
}

pub mod assets;
pub mod camera;
pub mod compare;
pub mod compare_view;
pub mod context;
pub mod core;
pub mod cpu;
pub mod envmap;
pub mod geometry;
pub mod grade_view;
pub mod grading;
pub mod lab;
pub mod labs;
pub mod plot;
pub mod progress;
pub mod rng;
pub mod table;
pub mod tangent_space;
pub mod text;
pub mod timing;
pub mod watch;
pub mod window;
pub mod work;

pub use context::Context;
pub use egui;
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

/// The command line prints errors as text.
impl From<Error> for String {
    fn from(e: Error) -> Self {
        e.0
    }
}

/// A framework error met while a probe runs: the probe fails with it.
impl From<Error> for grading::Failure {
    fn from(e: Error) -> Self {
        grading::Failure::Error(e.0)
    }
}

/// A task's failure met on the command line (`labs normal-map`, `labs bake`): its message.
impl From<grading::Failure> for String {
    fn from(f: grading::Failure) -> Self {
        f.message()
    }
}

/// A probe's failure met outside grading (a benchmark, a picture): its message.
impl From<grading::Failure> for Error {
    fn from(f: grading::Failure) -> Self {
        Error(f.message())
    }
}

/// Builds an [`Error`] with `format!` syntax.
#[macro_export]
macro_rules! err {
    ($($arg:tt)*) => { $crate::Error(format!($($arg)*)) };
}
