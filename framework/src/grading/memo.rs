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

#[cfg(test)]
mod tests {
    use super::Memo;

    #[test]
    fn a_value_is_made_once_per_key_and_a_failure_is_not_kept() {
        static MEMO: Memo<&str, usize> = Memo::new();
        let made = std::cell::Cell::new(0);
        let make = |v: Option<usize>| {
            made.set(made.get() + 1);
            v
        };
        assert_eq!(MEMO.get("a", || make(Some(1))).as_deref(), Some(&1));
        assert_eq!(MEMO.get("a", || make(Some(2))).as_deref(), Some(&1));
        assert_eq!(MEMO.get("b", || make(None)), None);
        assert_eq!(MEMO.get("b", || make(Some(3))).as_deref(), Some(&3));
        assert_eq!(made.get(), 3);
    }
}
