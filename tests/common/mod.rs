//! Shared by the integration tests: one GL context at a time per test binary.

#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};

static GL: Mutex<()> = Mutex::new(());

/// Serialises the GL tests of one binary (llvmpipe already uses every core) and
/// gives each its own headless context.
pub fn gl() -> (MutexGuard<'static, ()>, framework::context::HeadlessContext) {
    let guard = GL.lock().unwrap_or_else(|e| e.into_inner());
    let ctx =
        framework::context::HeadlessContext::new().expect("headless EGL context (Mesa llvmpipe)");
    (guard, ctx)
}

/// A fresh scratch folder under the target directory.
pub fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}
