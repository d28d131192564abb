//! Window (in progress).
use super::Tasks;
pub fn run(_side: &dyn Tasks, _solution: &dyn Tasks) -> crate::Result<()> {
    Err(crate::err!("not yet"))
}
