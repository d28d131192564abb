//! `labs bench glossy_reflections`.
use super::Tasks;
use crate::labs::environment_mapping as em;
use std::path::Path;

pub fn run(
    _tasks: &dyn Tasks,
    _environment: &dyn em::Tasks,
    _glsl: &Path,
    _out: &Path,
) -> crate::Result<()> {
    Ok(())
}
