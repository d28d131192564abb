//! Tests graded by digest: tests whose answer is GL state (what the calls of a
//! stencil or framebuffer task leave), graded in the students' edition
//! without the answer in its recording.
//!
//! A probe graded by digest names, for each of its tests, the pieces of one side's
//! outcome that the test compares with the reference's (its [`Pieces`]: what
//! each is, and its value, already folded where the task allows several
//! answers, as `0xFF` and `~0` for an 8-bit stencil mask). The test passes
//! exactly when every piece equals the reference's: the probe's full check,
//! which says in words what is wrong, agrees with that on the solution and on
//! every catalogued mistake ([`crate::lab::grade_against`] asserts it). The
//! edition's recording keeps a digest of each of the reference's pieces, not
//! its value, so the expected state is not read off the recording; a wrong
//! piece is named ("the stencil function when the mirror's polygon is drawn")
//! without its value, which only the course's grader's message gives.
//!
//! A digest hides a value from reading, not from search: the values are GL
//! enums and small numbers, and anyone who hashes every candidate finds them.
//! The public tests at home are a guide; the hidden grading on the server is
//! the grade (see `docs/GRADING.md`).

use crate::grading::Finding;
use std::collections::BTreeMap;

/// One test's pieces: what each is, in words, and its value on one side.
pub type Pieces = Vec<(String, f32)>;

/// A piece's value for a yes-or-no question about the state: 1 or 0.
pub fn flag(yes: bool) -> f32 {
    f32::from(u8::from(yes))
}

/// The pieces `names`, each described by `what` (given the name with its
/// underscores read as spaces) and of value `value(name)`.
pub fn named(names: &[&str], what: impl Fn(&str) -> String, value: impl Fn(&str) -> f32) -> Pieces {
    names
        .iter()
        .map(|n| (what(&n.replace('_', " ")), value(n)))
        .collect()
}

/// A recording's tests graded by digest: for each test (named within its lab), what
/// each piece is and its digest.
pub type Digests = BTreeMap<String, Vec<(String, String)>>;

/// The digest of piece `what` of `test`, of value `value`: FNV-1a (64 bits)
/// over the test, the piece and the value's bits, so that the same value at
/// two pieces has two digests. A stable function of its input on every
/// platform and Rust release, as a recording read elsewhere needs.
pub fn digest(test: &str, what: &str, value: f32) -> String {
    // Every NaN is one value: a state that was not read.
    let bits = if value.is_nan() {
        u32::MAX
    } else {
        value.to_bits()
    };
    let parts = [
        test.as_bytes(),
        b"\0",
        what.as_bytes(),
        b"\0",
        &bits.to_le_bytes(),
    ];
    format!("{:016x}", fnv1a(parts.into_iter().flatten().copied()))
}

/// FNV-1a, 64 bits (Fowler, Noll and Vo; its offset basis and prime as the
/// IETF draft `draft-eastlake-fnv` gives them).
pub fn fnv1a(bytes: impl IntoIterator<Item = u8>) -> u64 {
    bytes.into_iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The digests of the reference's `tests`.
pub fn of(tests: Vec<(String, Pieces)>) -> Digests {
    tests
        .into_iter()
        .map(|(test, pieces)| {
            let digests = pieces
                .iter()
                .map(|(what, v)| (what.clone(), digest(&test, what, *v)))
                .collect();
            (test, digests)
        })
        .collect()
}

/// Each test of `student` against the reference's `digests`: passed where every
/// piece has the reference's digest; otherwise the pieces that differ, named.
pub fn findings(digests: &Digests, student: Vec<(String, Pieces)>) -> Vec<(String, Finding)> {
    student
        .into_iter()
        .map(|(test, pieces)| {
            let found = match digests.get(&test) {
                None => Finding::new(
                    false,
                    format!("the recording has no digests for {test}: record it again"),
                ),
                Some(want) if want.len() != pieces.len() => Finding::new(
                    false,
                    format!(
                        "the recording holds digests of {} pieces of {test} and the check reads {}: \
                         record it again with this version",
                        want.len(),
                        pieces.len()
                    ),
                ),
                Some(want) => {
                    let differ: Vec<&str> = pieces
                        .iter()
                        .zip(want)
                        .filter(|((what, v), (_, d))| digest(&test, what, *v) != *d)
                        .map(|((what, _), _)| what.as_str())
                        .collect();
                    match differ.is_empty() {
                        true => Finding::new(
                            true,
                            format!(
                                "all {} pieces of the GL state this test reads are the reference's",
                                pieces.len()
                            ),
                        ),
                        false => Finding::new(
                            false,
                            format!(
                                "{} of {} pieces of the GL state differ from the reference's \
                                 (the course's grader says how): {}",
                                differ.len(),
                                pieces.len(),
                                differ.join("; ")
                            ),
                        ),
                    }
                }
            };
            (test, found)
        })
        .collect()
}
