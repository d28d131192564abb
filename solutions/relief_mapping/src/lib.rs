//! Lab `relief_mapping`, reference solution: the tasks are the GLSL of
//! `shaders/tasks.glsl`.

use framework::labs::relief_mapping::Tasks;
use std::path::PathBuf;

pub struct Solution;

impl Tasks for Solution {
    fn glsl_dir(&self) -> PathBuf {
        PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders"))
    }
}
