//! Benchmark (in progress).
pub fn run(_out: &std::path::Path) -> crate::Result<()> {
    Err(crate::err!("not yet"))
}
