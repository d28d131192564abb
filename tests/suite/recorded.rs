//! Grading from recordings (`labs record`, `labs grade --recorded`), as a copy
//! of the labs without their solutions grades: each check of a lab whose
//! answers are recorded reads them from the reference's outcome, never from
//! code of its own, so that the copy can leave that code out.

use crate::common;

use framework::grading::Outcome;
use framework::lab::Side;

/// The labs whose checks take every answer from the reference's outcome (the
/// solution's record and what [`framework::lab::Ran::expects`] computes): the
/// labs a copy without solutions can grade. The others still compute answers
/// in their checks.
const RECORDED: [&str; 2] = ["normal_mapping", "normal_map_generation"];

/// `outcome` with every number moved and every picture inverted: the
/// recording of another answer.
fn tampered(outcome: &Outcome) -> Outcome {
    let mut o = outcome.clone();
    for v in o.record.values.values_mut().flatten() {
        *v = *v * 1.5 + 0.37;
    }
    for v in o.record.truth.values_mut().flatten() {
        *v = *v * 1.5 + 0.37;
    }
    for img in o.images.values_mut() {
        for p in img.pixels_mut() {
            for c in &mut p.0[..3] {
                *c = 255 - *c;
            }
        }
    }
    o
}

#[test]
fn recorded_checks_fail_the_solution_against_a_tampered_recording() {
    let (_turn, gl) = common::gl();
    let mut ignored = Vec::new();
    for name in RECORDED {
        let lab = labs::find(name).unwrap();
        let glsl = lab.glsl(Side::Solution);
        for probe in framework::lab::probes(lab) {
            let dir = common::scratch(&format!("recorded/{name}/{}", probe.name));
            let outcome =
                framework::lab::run_probe(lab, &probe, Side::Solution, &glsl, Some(&gl), &dir)
                    .and_then(|r| Outcome::from_record(r, &dir))
                    .unwrap_or_else(|f| panic!("{name}.{}: {}", probe.name, f.message()));
            let out = dir.join("pictures");
            let honest = probe.grade(Ok(&outcome), Ok(&outcome), &out);
            assert!(
                honest.iter().all(|t| t.passed()),
                "{name}.{}: the solution fails against its own outcome: {honest:?}",
                probe.name
            );
            let other = tampered(&outcome);
            let graded = probe.grade(Ok(&other), Ok(&outcome), &out);
            ignored.extend(graded.iter().filter(|t| t.passed()).map(|t| t.name.clone()));
        }
    }
    assert!(
        ignored.is_empty(),
        "{} tests pass the solution against a recording of other answers, so their checks \
         do not read the answers from it: {ignored:?}",
        ignored.len()
    );
}
