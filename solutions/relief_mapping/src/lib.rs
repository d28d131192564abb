//! Lab `relief_mapping`, reference solution: the tasks are the GLSL of
//! `shaders/tasks.glsl`.

use framework::labs::relief_mapping::Tasks;

pub struct Solution;

impl Tasks for Solution {}
