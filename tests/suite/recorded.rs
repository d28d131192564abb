//! Grading from recordings (`labs record`, `labs grade --recorded`), as a copy
//! of the labs without their solutions grades: every check reads its answers
//! from the reference's outcome (the solution's record and what
//! [`framework::lab::Ran::expects`] computes), never from code of its own, so
//! that the copy can leave that code out.

use crate::common;

use framework::grading::Outcome;

/// Tests whose checks read no answer at all, and why.
const NO_ANSWER: [(&str, &str); 5] = [
    (
        "planar_mirror.clip.wall_not_reflected.",
        "counts the scaffold's colour for what lies behind the mirror's plane in the student's \
         picture; the recording only says whether the reflection shows",
    ),
    (
        "environment_mapping.sphere_map.antipode",
        "every point of the rim is the map of (0, 0, -1): the check asks the student's (s, t) \
         to lie on it, a property and not one answer",
    ),
    (
        "environment_mapping.upload.float_format",
        "accepts any float internal format, the family the handout asks for, not the \
         reference's one",
    ),
    (
        "dynamic_reflections.fbo.status_messages",
        "a message that names its status and says what it means, in any words: a property \
         of the student's text, not one answer",
    ),
    (
        "refraction.refract.snell",
        "Snell's law on the student's own t and the case's inputs: a property every correct \
         answer has, not one answer",
    ),
];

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
    let listed = |name: &str| NO_ANSWER.iter().any(|(p, _)| name.starts_with(p));
    let (mut ignored, mut excused) = (Vec::new(), Vec::new());
    for lab in labs::LABS {
        let name = lab.info().name;
        for probe in framework::lab::probes(*lab) {
            let dir = common::scratch(&format!("recorded/{name}/{}", probe.name));
            // The suite's recording of the public cases: the solution's outcome as
            // `labs grade --recorded` reads it back.
            let at = common::recorded().join(name).join(&probe.name);
            let outcome =
                Outcome::load(&at).unwrap_or_else(|f| panic!("{}: {}", at.display(), f.message()));
            let out = dir.join("pictures");
            let honest = probe.grade(Ok(&outcome), Ok(&outcome), &out);
            assert!(
                honest.iter().all(|t| t.passed()),
                "{name}.{}: the solution fails against its own outcome: {honest:?}",
                probe.name
            );
            let graded = probe.grade(Ok(&tampered(&outcome)), Ok(&outcome), &out);
            for t in graded.iter().filter(|t| t.passed()) {
                match listed(&t.name) {
                    true => excused.push(t.name.clone()),
                    false => ignored.push(t.name.clone()),
                }
            }
        }
    }
    assert!(
        ignored.is_empty(),
        "{} tests pass the solution against a recording of other answers, so their checks \
         do not read the answers from it: {ignored:?}",
        ignored.len()
    );
    // A listed prefix must still excuse a test: once its check reads an
    // answer, it leaves the list.
    let stale: Vec<&str> = NO_ANSWER
        .iter()
        .map(|(p, _)| *p)
        .filter(|p| !excused.iter().any(|t| t.starts_with(p)))
        .collect();
    assert!(
        stale.is_empty(),
        "listed but read their answers from the recording: {stale:?}"
    );
}
