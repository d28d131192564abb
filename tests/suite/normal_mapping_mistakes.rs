//! The grader must catch typical mistakes: each mistake, applied to the solution,
//! loses points in the tests it concerns and nowhere else.

use crate::common;
use std::sync::LazyLock;

use framework::glam::{Vec2, Vec3};
use framework::grading::TestResult;
use framework::lab::{grade_against, Reference, Side, Sides};
use framework::labs::normal_mapping::{NormalMapping, Tasks};
use normal_mapping_solution::Solution;
use std::path::PathBuf;

/// The solution's outcomes as the suite recorded them, read once for every
/// mistake of the catalogue.
static REFERENCE: LazyLock<Reference> =
    LazyLock::new(|| common::recorded_reference("normal_mapping"));

/// The solution with one Rust task replaced by a typical wrong version.
#[derive(Clone, Copy, Debug)]
enum Rust {
    HandednessAlwaysPlus,
    GramSchmidtSkipped,
    SlideErratumNorm,
    DeterminantNotInverted,
    EncodeTruncatesWithoutRemap,
    EncodeTruncates,
    AccumulateNormalisesFaces,
    BitangentSignIgnored,
    // Not mistakes: correct answers written otherwise, which must pass.
    TangentByInverse,
    FramesSummedBackwards,
    BitangentByCross,
    HandednessByDeterminant,
    EncodeFromMinusOneToOne,
}

struct Mutant(Rust);

impl Tasks for Mutant {
    fn triangle_tangent(&self, p: [Vec3; 3], uv: [Vec2; 3]) -> Option<(Vec3, Vec3)> {
        let r = Solution.triangle_tangent(p, uv);
        match self.0 {
            // Forgot the 1 / det factor's sign and size: multiplies instead of divides.
            Rust::DeterminantNotInverted => {
                let (st1, st2) = (uv[1] - uv[0], uv[2] - uv[0]);
                let det = st1.x * st2.y - st2.x * st1.y;
                r.map(|(t, b)| (t * det * det, b * det * det))
            }
            // (T B) = (q1 q2) (st1 st2)^-1, by glam's inverse.
            Rust::TangentByInverse => {
                let (q1, q2) = (p[1] - p[0], p[2] - p[0]);
                let st = framework::glam::Mat2::from_cols(uv[1] - uv[0], uv[2] - uv[0]);
                if st.determinant() == 0.0 {
                    return None;
                }
                let inv = st.inverse();
                let t = q1 * inv.x_axis.x + q2 * inv.x_axis.y;
                let b = q1 * inv.y_axis.x + q2 * inv.y_axis.y;
                (t.is_finite() && b.is_finite()).then_some((t, b))
            }
            _ => r,
        }
    }
    fn accumulate_vertex_frames(
        &self,
        n: usize,
        tris: &[[u32; 3]],
        f: &[Option<(Vec3, Vec3)>],
    ) -> Vec<(Vec3, Vec3)> {
        match self.0 {
            // Each face's frame normalised before the sum: the faces' areas no
            // longer weigh their frames.
            Rust::AccumulateNormalisesFaces => {
                let unit: Vec<_> = f
                    .iter()
                    .map(|x| x.map(|(t, b)| (t.normalize_or_zero(), b.normalize_or_zero())))
                    .collect();
                Solution.accumulate_vertex_frames(n, tris, &unit)
            }
            // The faces summed from the last: another rounding of the same sums.
            Rust::FramesSummedBackwards => {
                let mut sums = vec![(Vec3::ZERO, Vec3::ZERO); n];
                for (tri, frame) in tris.iter().zip(f).rev() {
                    for &v in tri.iter().filter(|_| frame.is_some()) {
                        let (t, b) = frame.unwrap();
                        sums[v as usize].0 += t;
                        sums[v as usize].1 += b;
                    }
                }
                sums
            }
            _ => Solution.accumulate_vertex_frames(n, tris, f),
        }
    }
    fn gram_schmidt(&self, n: Vec3, t: Vec3, b: Vec3) -> (Vec3, Vec3) {
        match self.0 {
            Rust::GramSchmidtSkipped => (t.normalize(), b.normalize()),
            Rust::SlideErratumNorm => {
                let t1 = t - n.dot(t) * n;
                let b1 = b - n.dot(b) * n - t1.dot(b) * t1 / t1.length();
                (t1.normalize(), b1.normalize())
            }
            // B' is ±N x T' once T' is orthogonal to N: the sign B's.
            Rust::BitangentByCross => {
                let t1 = (t - n.dot(t) * n).normalize();
                let c = n.cross(t1);
                (t1, if c.dot(b) < 0.0 { -c } else { c }.normalize())
            }
            _ => Solution.gram_schmidt(n, t, b),
        }
    }
    fn handedness(&self, t: Vec3, b: Vec3, n: Vec3) -> f32 {
        match self.0 {
            Rust::HandednessAlwaysPlus => 1.0,
            Rust::HandednessByDeterminant => {
                let det = framework::glam::Mat3::from_cols(t, b, n).determinant();
                if det < 0.0 {
                    -1.0
                } else {
                    1.0
                }
            }
            _ => Solution.handedness(t, b, n),
        }
    }
    fn bitangent(&self, n: Vec3, t: Vec3, m: f32) -> Vec3 {
        match self.0 {
            Rust::BitangentSignIgnored => n.cross(t),
            _ => Solution.bitangent(n, t, m),
        }
    }
    fn encode_normal(&self, n: Vec3) -> [u8; 3] {
        match self.0 {
            Rust::EncodeTruncatesWithoutRemap => (n.clamp(Vec3::ZERO, Vec3::ONE) * 255.0)
                .to_array()
                .map(|c| c as u8),
            // The remap done, then `as u8`, which truncates: half the channels a level low.
            Rust::EncodeTruncates => ((n * 0.5 + 0.5) * 255.0).to_array().map(|c| c as u8),
            Rust::EncodeFromMinusOneToOne => ((n + 1.0) * 127.5)
                .round()
                .clamp(Vec3::ZERO, Vec3::splat(255.0))
                .to_array()
                .map(|c| c as u8),
            _ => Solution.encode_normal(n),
        }
    }
}

fn solution_glsl() -> PathBuf {
    framework::lab::glsl_dir("normal_mapping", Side::Solution)
}

/// Every test of the lab for `exercise`'s Rust tasks with the GLSL of `glsl`.
fn grade(
    gl: &framework::Context,
    exercise: &dyn Tasks,
    glsl: &std::path::Path,
    dir: &std::path::Path,
) -> Vec<TestResult> {
    let lab = NormalMapping {
        tasks: Sides {
            exercise,
            solution: &Solution,
        },
    };
    grade_against(&REFERENCE, &lab, gl, |_| true, glsl, dir)
}

fn failed(results: &[TestResult]) -> Vec<String> {
    results
        .iter()
        .filter(|t| !t.passed())
        .map(|t| t.name.trim_start_matches("normal_mapping.").to_string())
        .collect()
}

/// `expected`: prefixes of the tests that must fail; every other test must pass.
fn check(label: &str, results: &[TestResult], expected: &[&str], hint: &str) {
    let failed = failed(results);
    let unexpected: Vec<&String> = failed
        .iter()
        .filter(|f| !expected.iter().any(|e| f.starts_with(e)))
        .collect();
    let missed: Vec<&&str> = expected
        .iter()
        .filter(|e| !failed.iter().any(|f| f.starts_with(**e)))
        .collect();
    assert!(unexpected.is_empty() && missed.is_empty(), "{label}: failed {failed:?}; expected failures {expected:?}; unexpected {unexpected:?}; not caught {missed:?}");
    let messages: String = results
        .iter()
        .filter(|t| !t.passed())
        .map(|t| t.output.as_str())
        .collect::<Vec<_>>()
        .join("\n");
    assert!(
        messages.contains(hint),
        "{label}: no message mentions `{hint}`:\n{messages}"
    );
}

#[test]
fn normal_mapping_mistakes_rust() {
    let (_lock, gl) = common::gl();
    let cases: [(Rust, &[&str], &str); 13] = [
        (
            Rust::HandednessAlwaysPlus,
            &["tangent.handedness", "scene.end_to_end.mirrored_uv"],
            "handedness m",
        ),
        (
            Rust::GramSchmidtSkipped,
            &["tangent.gram_schmidt"],
            "not orthonormal",
        ),
        (
            Rust::SlideErratumNorm,
            &["tangent.gram_schmidt"],
            "instead of ‖T'‖²",
        ),
        (
            Rust::DeterminantNotInverted,
            &["tangent.per_face"],
            "cases differ",
        ),
        (
            Rust::EncodeTruncatesWithoutRemap,
            &["storage.encode", "scene.end_to_end"],
            "channels differ from round",
        ),
        (
            Rust::EncodeTruncates,
            &["storage.encode", "scene.end_to_end"],
            "round to the nearest level instead",
        ),
        (
            Rust::AccumulateNormalisesFaces,
            &["tangent.per_vertex"],
            "summed (T, B) per vertex",
        ),
        (
            Rust::BitangentSignIgnored,
            &["tangent.bitangent"],
            "B' = m (N x T')",
        ),
        (Rust::TangentByInverse, &[], ""),
        (Rust::FramesSummedBackwards, &[], ""),
        (Rust::BitangentByCross, &[], ""),
        (Rust::HandednessByDeterminant, &[], ""),
        (Rust::EncodeFromMinusOneToOne, &[], ""),
    ];
    for (mistake, expected, hint) in cases {
        let dir = common::scratch(&format!("mistake_{mistake:?}"));
        let results = grade(&gl, &Mutant(mistake), &solution_glsl(), &dir);
        common::keep(&format!("normal_mapping.{mistake:?}"), &results);
        check(&format!("{mistake:?}"), &results, expected, hint);
    }
}

/// The GLSL mistakes, as patches to the solution's `tasks.glsl`.
fn glsl_mistake(name: &str) -> PathBuf {
    let decode = "return normalize(rgb * 2.0 - 1.0);";
    let patch: &[(&str, &str)] = match name {
        // The texel used without the [0,1] -> [-1,1] remap (slide step 6).
        "decode_without_remap" => &[(decode, "return normalize(rgb);")],
        // The remapped texel not renormalised after 8-bit quantisation.
        "decode_without_normalize" => &[(decode, "return rgb * 2.0 - 1.0;")],
        // The tangent-space normal used as if it were in view space (step 7 skipped).
        "tangent_space_as_view_space" => &[(
            "return normalize(normal_matrix * n_object);",
            "return decode_normal(texel);",
        )],
        // B' = N x T' without the handedness m stored in tangent.w.
        "bitangent_sign_ignored" => &[("vec3 B = t.w * cross(N, T);", "vec3 B = cross(N, T);")],
        // N and T' used as interpolated, without renormalising (step 3).
        "no_renormalisation" => &[
            ("vec3 N = normalize(n);", "vec3 N = n;"),
            ("vec3 T = normalize(t.xyz);", "vec3 T = t.xyz;"),
        ],
        _ => panic!("no mistake {name}"),
    };
    common::patched_glsl("normal_mapping", name, patch)
}

#[test]
fn normal_mapping_mistakes_glsl() {
    let (_lock, gl) = common::gl();
    let cases: [(&str, &[&str], &str); 5] = [
        (
            "decode_without_remap",
            // Not shading.normal: task 6's own test runs the solution's decode.
            &["storage.decode", "shading.fragment", "scene.end_to_end"],
            "NaN",
        ),
        (
            "decode_without_normalize",
            &["storage.decode"],
            "renormalise after the remap",
        ),
        (
            "tangent_space_as_view_space",
            &["shading.normal", "shading.fragment", "scene.end_to_end"],
            "transform it to object, then view space",
        ),
        (
            "bitangent_sign_ignored",
            &[
                "shading.normal",
                "shading.fragment.mirrored_uv",
                "scene.end_to_end.mirrored_uv",
            ],
            "ignores the handedness",
        ),
        (
            "no_renormalisation",
            &["shading.normal"],
            "renormalise them first",
        ),
    ];
    for (name, expected, hint) in cases {
        let dir = common::scratch(&format!("mistake_{name}"));
        let results = grade(&gl, &Solution, &glsl_mistake(name), &dir);
        common::keep(&format!("normal_mapping.{name}"), &results);
        check(name, &results, expected, hint);
    }
}

/// Grading is deterministic: the solution and a buggy submission, graded ten
/// times each, get the same scores and messages every time.
#[test]
fn normal_mapping_grading_is_deterministic() {
    let (_lock, gl) = common::gl();
    let buggy = Mutant(Rust::HandednessAlwaysPlus);
    for (label, side, glsl) in [
        ("solution", &Solution as &dyn Tasks, solution_glsl()),
        ("buggy", &buggy, glsl_mistake("no_renormalisation")),
    ] {
        let first = common::assert_deterministic(label, 10, |dir| grade(&gl, side, &glsl, dir));
        let score: f64 = first.iter().map(|t| t.1).sum();
        assert!(
            label == "solution" || score < 17.0,
            "the buggy submission scored full marks"
        );
    }
}
