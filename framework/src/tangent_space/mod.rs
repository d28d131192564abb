//! Tangent space, as normal_mapping teaches it and the labs that draw a normal
//! map on a mesh use it: the tangent frames built by that lab's tasks, and the
//! mesh pass that reads a tangent-space or object-space map.

pub mod frames;
pub mod mesh;
