//! `labs run planar_mirror`.
