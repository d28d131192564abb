//! `labs bench normal_map_generation`.
