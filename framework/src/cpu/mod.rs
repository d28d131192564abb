//! CPU ground truth shared by the labs: what the real-time techniques approximate,
//! computed slowly and exactly on the CPU.

pub mod bvh;
pub mod heightfield;

pub use bvh::{Bvh, Hit};
pub use heightfield::{HeightSurface, SurfaceHit};
