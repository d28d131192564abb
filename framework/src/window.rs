//! The windowed context (in progress).
pub fn launcher(_labs: Vec<&'static str>) -> crate::Result<()> {
    Err(crate::err!("not yet"))
}
