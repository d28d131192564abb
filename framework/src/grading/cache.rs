//! Ground truths kept on disk between processes (each probe runs in its own) and
//! between runs, under a hash of everything they are computed from: a changed
//! input is another file, never a stale answer.

use std::path::{Path, PathBuf};

/// FNV-1a, 64 bits: a hash that is the same in every build.
pub struct Fnv(pub u64);

impl Fnv {
    pub fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }

    /// The eight bytes of `x`, lowest first. A `while` over shifts, not a
    /// `for` over `to_le_bytes()`: the tests' dev profile calls the array
    /// iterator's `next` out of line, and hashing the 78 MB trusted binary
    /// for each `labs grade`'s reference cache key was 4 % of the suite's CPU
    /// time (perf).
    pub fn u64(&mut self, x: u64) {
        let (mut h, mut i) = (self.0, 0);
        while i < 64 {
            h = (h ^ ((x >> i) & 0xff)).wrapping_mul(0x0100_0000_01b3);
            i += 8;
        }
        self.0 = h;
    }

    pub fn f32s(&mut self, xs: impl IntoIterator<Item = f32>) {
        for x in xs {
            self.u64(x.to_bits() as u64);
        }
    }

    pub fn str(&mut self, s: &str) {
        self.u64(s.len() as u64);
        for b in s.bytes() {
            self.u64(b as u64);
        }
    }
}

impl Default for Fnv {
    fn default() -> Self {
        Self::new()
    }
}

/// `target/labs-cache/<lab>` under the workspace root.
pub fn dir(lab: &str) -> PathBuf {
    crate::assets::root()
        .join("target")
        .join("labs-cache")
        .join(lab)
}

/// A number a cache file holds, as its little-endian bytes.
pub trait Kept: Copy {
    const BYTES: usize;
    fn from_le(bytes: &[u8]) -> Self;
    fn put_le(self, out: &mut Vec<u8>);
}

impl Kept for f32 {
    const BYTES: usize = 4;
    fn from_le(b: &[u8]) -> Self {
        f32::from_le_bytes([b[0], b[1], b[2], b[3]])
    }
    fn put_le(self, out: &mut Vec<u8>) {
        out.extend(self.to_le_bytes());
    }
}

impl Kept for f64 {
    const BYTES: usize = 8;
    fn from_le(b: &[u8]) -> Self {
        f64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]])
    }
    fn put_le(self, out: &mut Vec<u8>) {
        out.extend(self.to_le_bytes());
    }
}

/// The numbers kept at `path`, if it holds exactly `len` of them.
pub fn read<T: Kept>(path: &Path, len: usize) -> Option<Vec<T>> {
    let bytes = std::fs::read(path).ok()?;
    (bytes.len() == len * T::BYTES).then(|| bytes.chunks(T::BYTES).map(T::from_le).collect())
}

/// Keeps `values` at `path`, written aside and renamed (parallel processes
/// never read half a file); a cache that cannot be written is only slower.
pub fn write<T: Kept>(path: &Path, values: &[T]) {
    if let Some(parent) = path.parent() {
        let _ = std::fs::create_dir_all(parent);
    }
    let mut bytes = Vec::with_capacity(values.len() * T::BYTES);
    for v in values {
        v.put_le(&mut bytes);
    }
    let _ = crate::assets::write_whole(path, bytes);
}
