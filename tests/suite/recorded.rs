//! Grading from recordings (`labs record`, `labs grade --recorded`), as a copy
//! of the labs without their solutions grades: every check reads its answers
//! from the reference's outcome (the solution's record and what
//! [`framework::lab::Ran::expects`] computes), never from code of its own, so
//! that the copy can leave that code out.

use crate::common;

use framework::grading::Outcome;

/// Tests whose checks read no answer at all, and why: by the start of their
/// names, or by their start and end around a `*`.
const NO_ANSWER: [(&str, &str); 7] = [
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
        "relief_mapping.*.stress.scale_zero",
        "at scale 0 the student's picture must be the scaffold's normal mapping drawn on the \
         same machine: a property of the student's two pictures, exact on every CPU",
    ),
    (
        "refraction.back_faces.state",
        "the state task 5a's draw sees is the handout's, whichever answer: the front faces \
         culled (by GL_FRONT or by clockwise front faces), a depth test that keeps the \
         nearest face, depth writes on",
    ),
    (
        "refraction.refract.snell",
        "Snell's law on the student's own t and the case's inputs: a property every correct \
         answer has, not one answer",
    ),
];

/// `each(lab, probe, outcome, scratch)` for every probe of every lab, with the
/// suite's recording of the public cases: the solution's outcome as `labs
/// grade --recorded` reads it back.
fn each_recorded(
    scratch: &str,
    mut each: impl FnMut(&str, &framework::lab::Probe, &Outcome, &std::path::Path),
) {
    for lab in labs::LABS {
        let name = lab.info().name;
        for probe in framework::lab::probes(*lab) {
            let dir = common::scratch(&format!("{scratch}/{name}/{}", probe.name));
            let at = common::recorded().join(name).join(&probe.name);
            let outcome =
                Outcome::load(&at).unwrap_or_else(|f| panic!("{}: {}", at.display(), f.message()));
            each(name, &probe, &outcome, &dir);
        }
    }
}

/// Whether test `name` is the one `pattern` of [`NO_ANSWER`] names.
fn matches(pattern: &str, name: &str) -> bool {
    match pattern.split_once('*') {
        Some((start, end)) => name.starts_with(start) && name.ends_with(end),
        None => name.starts_with(pattern),
    }
}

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
    let listed = |name: &str| NO_ANSWER.iter().any(|(p, _)| matches(p, name));
    let (mut ignored, mut excused) = (Vec::new(), Vec::new());
    each_recorded("recorded", |name, probe, outcome, dir| {
        let out = dir.join("pictures");
        let honest = probe.grade(Ok(outcome), Ok(outcome), &out);
        assert!(
            honest.iter().all(|t| t.passed()),
            "{name}.{}: the solution fails against its own outcome: {honest:?}",
            probe.name
        );
        let graded = probe.grade(Ok(&tampered(outcome)), Ok(outcome), &out);
        for t in graded.iter().filter(|t| t.passed()) {
            match listed(&t.name) {
                true => excused.push(t.name.clone()),
                false => ignored.push(t.name.clone()),
            }
        }
    });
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
        .filter(|p| !excused.iter().any(|t| matches(p, t)))
        .collect();
    assert!(
        stale.is_empty(),
        "listed but read their answers from the recording: {stale:?}"
    );
}

/// How far another CPU's llvmpipe moves a recording, as this test models it:
/// this share of a picture's pixels by up to the edition's slack
/// ([`framework::grading::CROSS_CPU_LEVELS`]) per channel, the pixels where a
/// shade lies near a level's edge; and every computed number (a value that is
/// not a whole number, where rounding can show) by up to [`RELATIVE`]: some 80
/// f32 ulps, the rounding of a hundred mul-adds contracted into FMAs or not.
const MOVED_PIXELS: f32 = 0.04;
const RELATIVE: f32 = 1e-5;

/// A number in [-1, 1] from `key` and `i`: the same on every run (FNV-1a).
fn jitter(key: &str, i: usize) -> f32 {
    let h = framework::grading::digests::fnv1a(key.bytes().chain((i as u64).to_le_bytes()));
    (h >> 11) as f32 / (1u64 << 53) as f32 * 2.0 - 1.0
}

fn moved(v: f32, key: &str, i: usize) -> f32 {
    if v.is_finite() && v.fract() != 0.0 {
        v * (1.0 + RELATIVE * jitter(key, i))
    } else {
        v
    }
}

/// `outcome` as llvmpipe on another CPU might have recorded it for the
/// students' edition (portable, [`MOVED_PIXELS`], [`RELATIVE`]): the GPU's numbers and pictures
/// moved, the trusted side's exact answers (its truths, its ray-traced
/// coordinates) kept.
fn another_cpu(outcome: &Outcome) -> Outcome {
    let mut o = outcome.clone();
    o.record.portable = true;
    for (key, values) in &mut o.record.values {
        for (i, v) in values.iter_mut().enumerate() {
            *v = moved(*v, key, i);
        }
    }
    for (key, img) in &mut o.images {
        if key.ends_with(".truth_uv") {
            continue;
        }
        if key.ends_with(".uv") {
            // A picture of exact floats (relief_mapping's coordinates).
            let floats: Vec<f32> = framework::grading::numbers::image_floats(img)
                .iter()
                .enumerate()
                .map(|(i, v)| moved(*v, key, i))
                .collect();
            *img = framework::grading::numbers::floats_image(&floats, img.width());
            continue;
        }
        for (i, p) in img.pixels_mut().enumerate() {
            if jitter(&format!("{key} pixel"), i) > MOVED_PIXELS * 2.0 - 1.0 {
                continue;
            }
            for (c, ch) in p.0[..3].iter_mut().enumerate() {
                let levels = f32::from(framework::grading::CROSS_CPU_LEVELS) + 0.5;
                let step = (jitter(key, 3 * i + c) * levels).trunc() as i32;
                *ch = (i32::from(*ch) + step).clamp(0, 255) as u8;
            }
        }
    }
    o
}

/// The public tests hold across CPUs: the solution's outcome (as the student's
/// machine makes it) graded against the recording as another CPU's llvmpipe
/// might have made it passes every test. The numbers the grader compares
/// with the GPU's are the trusted side's exact answers within a tolerance,
/// or the reference's own outcome within one wider than [`RELATIVE`]; pictures
/// are compared by FLIP after the edition's slack. Without that slack the
/// same recording fails picture tests: the model moves what FLIP sees.
#[test]
fn recorded_checks_pass_the_solution_against_another_cpus_recording() {
    let (mut failed, mut strict) = (vec![], vec![]);
    let mut tests = 0;
    let fails = |graded: &[framework::grading::TestResult]| {
        graded
            .iter()
            .filter(|t| !t.passed())
            .map(|t| format!("{}: {}", t.name, t.output))
            .collect::<Vec<_>>()
    };
    each_recorded("cpu", |_, probe, outcome, dir| {
        let mut elsewhere = another_cpu(outcome);
        let graded = probe.grade(Ok(&elsewhere), Ok(outcome), dir);
        tests += graded.len();
        failed.extend(fails(&graded));
        if graded.iter().any(|t| t.pictures.is_some()) {
            elsewhere.record.portable = false;
            strict.extend(fails(&probe.grade(Ok(&elsewhere), Ok(outcome), dir)));
        }
    });
    assert!(tests > 250, "{tests} tests graded");
    assert!(
        failed.is_empty(),
        "{} of {tests} tests fail the solution against another CPU's recording \
         (±{} levels at {MOVED_PIXELS} of the pixels, {RELATIVE} relative): {failed:#?}",
        failed.len(),
        framework::grading::CROSS_CPU_LEVELS
    );
    assert!(
        strict.len() > 20,
        "without the slack only {} tests fail: {strict:#?}",
        strict.len()
    );
}
