//! Probe inputs that only the trusted side can compute, because making them
//! takes a task's answer (a refracted ray, a reflection). [`given!`] computes
//! them there and keeps them in the record ([`crate::grading::Record::inputs`],
//! [`made`]), which the reference's outcome, its cache and a recording hold; a
//! build without the trusted side (a submission's worker, the students'
//! edition) is [`provide`]d them from the reference's outcome of the same
//! probe and seed, and reads them back ([`read`]).

use serde::{de::DeserializeOwned, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;
use std::sync::Mutex;

/// Inputs made or provided in this process, by key.
pub type Inputs = BTreeMap<String, Value>;

static MADE: Mutex<Inputs> = Mutex::new(BTreeMap::new());
static PROVIDED: Mutex<Inputs> = Mutex::new(BTreeMap::new());

/// `value`, kept under `key` for this process's record.
pub fn recorded<T: Serialize>(key: &str, value: T) -> T {
    let v = serde_json::to_value(&value).expect("a probe's inputs are plain data");
    MADE.lock()
        .unwrap_or_else(|e| e.into_inner())
        .insert(key.into(), v);
    value
}

/// Every input this process made, for its record.
pub fn made() -> Inputs {
    MADE.lock().unwrap_or_else(|e| e.into_inner()).clone()
}

/// Inputs this process may read: the reference's of the probe it runs.
pub fn provide(inputs: &Inputs) {
    let mut p = PROVIDED.lock().unwrap_or_else(|e| e.into_inner());
    p.extend(inputs.iter().map(|(k, v)| (k.clone(), v.clone())));
}

/// The inputs provided under `key`, or why there are none.
pub fn read<T: DeserializeOwned>(key: &str) -> Result<T, String> {
    let p = PROVIDED.lock().unwrap_or_else(|e| e.into_inner());
    let v = p.get(key).ok_or_else(|| {
        format!(
            "the inputs `{key}` take an answer to make: this build has no trusted side, \
             and the reference's outcome provided none (record them again with `labs record`)"
        )
    })?;
    serde_json::from_value(v.clone()).map_err(|e| format!("the recorded inputs `{key}`: {e}"))
}
