//! Values the grader makes once a process and reuses across probes (ground
//! truths: a ray-traced picture, a quadrature), by key.

use std::sync::{Arc, Mutex};

/// A per-process memo, for a `static`: `MEMO.get(key, make)`.
pub struct Memo<K, V>(Mutex<Vec<(K, Arc<V>)>>);

impl<K: PartialEq, V> Memo<K, V> {
    pub const fn new() -> Self {
        Self(Mutex::new(Vec::new()))
    }

    /// The value for `key`, made by `make` the first time it is asked for
    /// (`None`: nothing made, nothing kept). Holds the lock while making, so
    /// that two probes on two threads make it once.
    pub fn get(&self, key: K, make: impl FnOnce() -> Option<V>) -> Option<Arc<V>> {
        let mut all = self.0.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, v)) = all.iter().find(|(k, _)| *k == key) {
            return Some(v.clone());
        }
        let v = Arc::new(make()?);
        all.push((key, v.clone()));
        Some(v)
    }
}

impl<K: PartialEq, V> Default for Memo<K, V> {
    fn default() -> Self {
        Self::new()
    }
}
