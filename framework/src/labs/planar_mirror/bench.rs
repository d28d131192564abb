//! `labs bench planar_mirror`.
