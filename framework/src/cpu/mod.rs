//! CPU ground truth shared by the labs: what the real-time techniques approximate,
//! computed slowly and exactly on the CPU.

pub mod bvh;

pub use bvh::{Bvh, Hit};
