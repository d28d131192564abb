//! The grading worker: runs one probe of one side in its own process, so that a
//! panic, an abort, an endless loop or a runaway allocation in student code ends
//! this process only. It writes `record.json` or `failure.json` into its folder.
//!
//! The student side's GLSL comes on standard input ([`Handoff`]), read and
//! sealed before any lab code runs: the files on disk are never its source.

use framework::core::sealed::{self, Handoff};
use framework::grading::Failure;
use framework::lab::{Lab, Side};
use std::path::{Path, PathBuf};

pub fn main(lab: &dyn Lab, probe: &str, side: Side, dir: &Path) -> Result<(), String> {
    // Fixed now, from the grader's environment: student code may change its own.
    let _ = framework::assets::root();
    let glsl = match side {
        Side::Solution => lab.glsl(side),
        Side::Exercise => receive()?,
    };
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let probes = framework::lab::probes(lab);
    let Some(p) = probes.iter().find(|p| p.name == probe) else {
        let name = lab.info().name;
        return write_failure(
            dir,
            &Failure::Error(format!("lab {name} has no probe `{probe}`")),
        );
    };
    let ctx = if p.gl {
        match framework::context::HeadlessContext::new() {
            Ok(c) => Some(c),
            Err(e) => return write_failure(dir, &e.into()),
        }
    } else {
        None
    };
    let gl = ctx.as_deref();
    match framework::lab::run_mixed(p, side, &glsl, gl, dir) {
        Ok(mut record) => {
            record.seeded = framework::rng::drew_cases();
            if side == Side::Solution {
                record.inputs = framework::grading::inputs::made();
            }
            record
                .save(dir)
                .map_err(|e| format!("cannot write the record: {e}"))
        }
        Err(f) => write_failure(dir, &f),
    }
}

/// Reads the grader's [`Handoff`] from standard input and seals it.
fn receive() -> Result<PathBuf, String> {
    let handoff: Handoff = serde_json::from_reader(std::io::stdin().lock())
        .map_err(|e| format!("the grader's GLSL on standard input: {e}"))?;
    sealed::seal(handoff.files)?;
    framework::grading::inputs::provide(&handoff.inputs);
    Ok(handoff.glsl)
}

fn write_failure(dir: &Path, f: &Failure) -> Result<(), String> {
    let text = serde_json::to_string(f).map_err(|e| e.to_string())?;
    std::fs::write(dir.join("failure.json"), text)
        .map_err(|e| format!("cannot write the failure: {e}"))
}
