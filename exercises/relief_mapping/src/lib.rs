//! Lab `relief_mapping`: your tasks are all GLSL, in `shaders/tasks.glsl`. Read
//! `docs/labs/relief_mapping.md` first. `labs grade relief_mapping` tells you how
//! you are doing, `labs run relief_mapping` shows each variant (and the reference,
//! and their difference).

use framework::labs::relief_mapping::Tasks;

pub struct Exercise;

impl Tasks for Exercise {}
