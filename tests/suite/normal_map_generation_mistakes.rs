//! The grader of `normal_map_generation` must catch typical mistakes: each one,
//! applied to the solution, fails the tests it concerns and no other; and the
//! given task 1d (the trait's default loop) equals the solution's fast one.

use crate::common;
use std::sync::LazyLock;

use framework::cpu::{Bvh, Hit};
use framework::geometry::MeshData;
use framework::glam::{Vec2, Vec3, Vec4};
use framework::lab::{grade_against, Lab, Reference, Side, Sides};
use framework::labs::normal_map_generation::{
    height, Border, Convention, HeightField, HeightParams, Kernel, NormalMapGeneration, Tasks,
};
use normal_map_generation_solution::Solution;
use std::collections::BTreeSet;

/// The solution's outcomes as the suite recorded them, read once for every
/// mistake of the catalogue.
static REFERENCE: LazyLock<Reference> =
    LazyLock::new(|| common::recorded_reference("normal_map_generation"));

#[derive(Clone, Copy, Debug, PartialEq)]
enum Mistake {
    /// None: the solution's tasks with the trait's given `normal_rows`.
    None,
    ClampWraps,
    SobelNotDividedBy8,
    DirectXNotFlipped,
    CastForwardOnly,
    FaceNormalNotInterpolated,
    TangentIgnoresHandedness,
    DilateReadsThisRound,
    RasterStrictEdges,
    CentralNotHalved,
    // Not mistakes: correct answers written otherwise, which must pass.
    /// Wrapping by `%` made non-negative.
    WrapByRemainder,
    /// Sobel's columns summed first, each weighted 1, 2, 1.
    SobelByColumns,
    /// The normal divided by its length by hand.
    NormalByInverseLength,
}

struct Mutant(Mistake);

impl Tasks for Mutant {
    fn height_at(&self, h: &HeightField, x: i64, y: i64, border: Border) -> f32 {
        match self.0 {
            Mistake::ClampWraps => Solution.height_at(h, x, y, Border::Wrap),
            Mistake::WrapByRemainder if border == Border::Wrap => {
                let (w, n) = (h.width as i64, h.height as i64);
                h.get((((x % w) + w) % w) as usize, (((y % n) + n) % n) as usize)
            }
            _ => Solution.height_at(h, x, y, border),
        }
    }
    fn gradient(&self, at: &dyn Fn(i64, i64) -> f32, k: Kernel) -> Vec2 {
        let g = Solution.gradient(at, k);
        match (self.0, k) {
            (Mistake::SobelNotDividedBy8, Kernel::Sobel) => g * 8.0,
            // h(x+1) - h(x-1) taken for the derivative: twice the slope.
            (Mistake::CentralNotHalved, Kernel::Central) => g * 2.0,
            (Mistake::SobelByColumns, Kernel::Sobel) => {
                let column = |x| at(x, -1) + 2.0 * at(x, 0) + at(x, 1);
                let row = |y| at(-1, y) + 2.0 * at(0, y) + at(1, y);
                Vec2::new(column(1) - column(-1), row(1) - row(-1)) / 8.0
            }
            _ => g,
        }
    }
    fn tangent_normal(&self, g: Vec2, s: f32, c: Convention) -> Vec3 {
        match self.0 {
            Mistake::DirectXNotFlipped => Solution.tangent_normal(g, s, Convention::OpenGl),
            Mistake::NormalByInverseLength => {
                let y = if c == Convention::DirectX { 1.0 } else { -1.0 };
                let n = Vec3::new(-s * g.x, y * s * g.y, 1.0);
                n * (1.0 / n.length())
            }
            _ => Solution.tangent_normal(g, s, c),
        }
    }
    fn rasterize_uv(&self, uv: [Vec2; 3], w: u32, h: u32) -> Vec<(u32, u32, Vec3)> {
        let mut v = Solution.rasterize_uv(uv, w, h);
        if self.0 == Mistake::RasterStrictEdges {
            v.retain(|t| t.2.min_element() > 0.0);
        }
        v
    }
    fn cast(&self, high: &Bvh, p: Vec3, n: Vec3, cage: f32) -> Option<Hit> {
        match self.0 {
            Mistake::CastForwardOnly => high.intersect(p, n, cage),
            _ => Solution.cast(high, p, n, cage),
        }
    }
    fn hit_normal(&self, high: &MeshData, hit: &Hit) -> Vec3 {
        match self.0 {
            Mistake::FaceNormalNotInterpolated => {
                let [a, b, c] = high
                    .triangle(hit.triangle as usize)
                    .map(|i| high.positions[i]);
                (b - a).cross(c - a).normalize()
            }
            _ => Solution.hit_normal(high, hit),
        }
    }
    fn to_tangent_space(&self, o: Vec3, n: Vec3, t: Vec4) -> Vec3 {
        match self.0 {
            Mistake::TangentIgnoresHandedness => {
                Solution.to_tangent_space(o, n, t.truncate().extend(1.0))
            }
            _ => Solution.to_tangent_space(o, n, t),
        }
    }
    fn dilate(&self, map: &mut [Vec3], covered: &mut [bool], width: usize, passes: u32) {
        if self.0 != Mistake::DilateReadsThisRound {
            return Solution.dilate(map, covered, width, passes);
        }
        // In place: a texel filled this round feeds its neighbours in the same round.
        let height = map.len() / width;
        for _ in 0..passes {
            for y in 0..height {
                for x in 0..width {
                    if covered[y * width + x] {
                        continue;
                    }
                    let mut sum = Vec3::ZERO;
                    for ny in y.saturating_sub(1)..(y + 2).min(height) {
                        for nx in x.saturating_sub(1)..(x + 2).min(width) {
                            if covered[ny * width + nx] {
                                sum += map[ny * width + nx];
                            }
                        }
                    }
                    if sum != Vec3::ZERO {
                        map[y * width + x] = sum.normalize();
                        covered[y * width + x] = true;
                    }
                }
            }
        }
    }
}

impl Mistake {
    /// The task the mistake is made in (`None`: the control, every task).
    fn task(self) -> Option<&'static str> {
        Some(match self {
            Mistake::None => return None,
            Mistake::ClampWraps => "height_at",
            Mistake::SobelNotDividedBy8 | Mistake::CentralNotHalved => "gradient",
            Mistake::DirectXNotFlipped => "tangent_normal",
            Mistake::CastForwardOnly => "cast",
            Mistake::FaceNormalNotInterpolated => "hit_normal",
            Mistake::TangentIgnoresHandedness => "to_tangent_space",
            Mistake::DilateReadsThisRound => "dilate",
            Mistake::RasterStrictEdges => "rasterize_uv",
            Mistake::WrapByRemainder => "height_at",
            Mistake::SobelByColumns => "gradient",
            Mistake::NormalByInverseLength => "tangent_normal",
        })
    }
}

/// The tests of the lab for mistake `m` (the lab has no GLSL task): those of
/// every probe that runs the mistake's task. A probe that does not declare it
/// runs the solution's (partial_credit.rs checks that no test depends on a
/// task its probe does not declare), so it cannot see the mistake.
fn grade(
    gl: &framework::Context,
    m: Mistake,
    work: &std::path::Path,
) -> Vec<framework::grading::TestResult> {
    let exercise = &Mutant(m);
    let lab = NormalMapGeneration {
        tasks: Sides {
            exercise,
            solution: &Solution,
        },
        frames: &normal_mapping_solution::Solution,
    };
    let runs: Vec<String> = framework::lab::probes(&lab)
        .into_iter()
        .filter(|p| match m.task() {
            Some(t) => p.tasks.contains(&t),
            None => true,
        })
        .map(|p| p.name)
        .collect();
    let glsl = lab.glsl(Side::Exercise);
    grade_against(
        &REFERENCE,
        &lab,
        gl,
        |p| runs.iter().any(|r| r == p),
        &glsl,
        work,
    )
}

fn failed_tests(m: Mistake) -> BTreeSet<String> {
    let (_guard, ctx) = common::gl();
    let work = common::scratch(&format!("nmg_mistake_{m:?}"));
    let results = grade(&ctx, m, &work);
    common::keep(&format!("normal_map_generation_mistakes.{m:?}"), &results);
    if m == Mistake::None {
        assert_eq!(results.len(), 15, "every test graded");
    }
    results
        .iter()
        .filter(|t| !t.passed())
        .map(|t| {
            let name = t
                .name
                .trim_start_matches("normal_map_generation.")
                .to_string();
            eprintln!("{m:?}: {name}: {}", t.output);
            name
        })
        .collect()
}

fn set(names: &[&str]) -> BTreeSet<String> {
    names.iter().map(|s| s.to_string()).collect()
}

#[test]
fn nmg_mistakes_each_fail_exactly_their_tests() {
    let cases: [(Mistake, &[&str]); 10] = [
        (Mistake::None, &[]),
        (Mistake::ClampWraps, &["height.border"]),
        (
            Mistake::SobelNotDividedBy8,
            &[
                "height.gradient.sobel",
                "height.normal_map.waves",
                "height.normal_map.brick",
            ],
        ),
        (
            Mistake::DirectXNotFlipped,
            &["height.tangent_normal", "height.normal_map.waves"],
        ),
        (
            Mistake::CastForwardOnly,
            &[
                "bake.cast",
                "bake.end_to_end.bumpy_sphere",
                "bake.end_to_end.bunny",
                "bake.render.against_solution",
                "bake.render.against_high_poly",
            ],
        ),
        (
            Mistake::FaceNormalNotInterpolated,
            &[
                "bake.hit_normal",
                "bake.end_to_end.bumpy_sphere",
                "bake.end_to_end.bunny",
                "bake.render.against_solution",
            ],
        ),
        // The UV sphere and the bunny's blob are right-handed everywhere: only the
        // direct test sees the handedness ignored.
        (
            Mistake::TangentIgnoresHandedness,
            &["bake.to_tangent_space"],
        ),
        // The bakes are compared on the texels a triangle covers: the margin is
        // the dilation test's alone.
        (Mistake::DilateReadsThisRound, &["bake.dilate"]),
        (
            Mistake::CentralNotHalved,
            &["height.gradient.central", "height.normal_map.waves"],
        ),
        // Texels on an edge left out are holes in the map: the bakes see them.
        (
            Mistake::RasterStrictEdges,
            &[
                "bake.rasterize_uv",
                "bake.end_to_end.bumpy_sphere",
                "bake.end_to_end.bunny",
                "bake.render.against_solution",
            ],
        ),
    ];
    let cases = cases.into_iter().chain([
        (Mistake::WrapByRemainder, &[][..]),
        (Mistake::SobelByColumns, &[]),
        (Mistake::NormalByInverseLength, &[]),
    ]);
    let mut wrong = vec![];
    for (m, want) in cases {
        let got = failed_tests(m);
        if got != set(want) {
            wrong.push(format!("{m:?}: failed {got:?}, expected {want:?}"));
        }
    }
    assert!(
        wrong.is_empty(),
        "{} of 13 mistakes and correct answers:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}

#[test]
fn nmg_sobel_hint_names_the_factor() {
    let (_guard, ctx) = common::gl();
    let work = common::scratch("nmg_sobel_hint");
    let r = grade(&ctx, Mistake::SobelNotDividedBy8, &work);
    let t = r
        .iter()
        .find(|t| t.name.ends_with("gradient.sobel"))
        .unwrap();
    assert!(
        t.output.contains("divide the Sobel sum by 8"),
        "{}",
        t.output
    );
    assert!(
        r.iter()
            .filter(|t| t.name.ends_with("tangent_normal"))
            .all(|t| t.passed()),
        "{r:?}"
    );
}

/// The given loop (the trait's `normal_rows`) and the solution's row-optimised
/// one compute the same formulas in the same order: equal to the bit.
#[test]
fn nmg_fast_normal_rows_equal_the_given_loop() {
    let f = height::load(&framework::assets::asset("textures/brick.png"))
        .unwrap()
        .field;
    let mut cases = 0;
    for kernel in [Kernel::Central, Kernel::Sobel] {
        for border in [Border::Wrap, Border::Clamp] {
            for convention in [Convention::OpenGl, Convention::DirectX] {
                let p = HeightParams {
                    kernel,
                    border,
                    strength: 5.0,
                    convention,
                };
                let fast = height::normal_map(&Solution, &f, &p, 2).unwrap();
                let given = height::normal_map(&Mutant(Mistake::None), &f, &p, 2).unwrap();
                let differ = fast.iter().zip(&given).filter(|(a, b)| a != b).count();
                assert_eq!(differ, 0, "{p:?}: {differ} of {} texels differ", fast.len());
                cases += 1;
            }
        }
    }
    assert_eq!(cases, 8);
}

/// A field of `w`×`h` cut from `f` (its corner), every size the fused path
/// treats apart: one texel, fewer than three columns, a row, a tail after
/// whole vector blocks.
fn cut(f: &HeightField, w: usize, h: usize) -> HeightField {
    HeightField {
        width: w,
        height: h,
        data: (0..w * h).map(|i| f.get(i % w, i / w)).collect(),
    }
}

/// `labs normal-map`'s fused path gives the given loop's bytes (task 1d as
/// the trait writes it, on the solution's tasks 1a-1c) to the bit, and keeps
/// the fused map; a side whose tasks give another byte at a checked texel
/// gets its own loop's map, and that texel named.
#[test]
fn nmg_fused_map_is_the_tasks_own_to_the_bit() {
    use framework::labs::normal_map_generation::fused;
    let brick = height::load(&framework::assets::asset("textures/brick.png"))
        .unwrap()
        .field;
    let (mut cases, mut texels) = (0, 0);
    for (w, h) in [
        (1, 1),
        (2, 3),
        (3, 2),
        (1, 7),
        (19, 1),
        (37, 23),
        (512, 512),
    ] {
        let f = cut(&brick, w, h);
        for kernel in [Kernel::Central, Kernel::Sobel] {
            for border in [Border::Wrap, Border::Clamp] {
                for convention in [Convention::OpenGl, Convention::DirectX] {
                    for strength in [0.0, 5.0, 300.0] {
                        let p = HeightParams {
                            kernel,
                            border,
                            strength,
                            convention,
                        };
                        let given = Mutant(Mistake::None);
                        let own = height::normal_map_rgba8(&given, &f, &p, 2).unwrap();
                        let fused = fused::fused_rgba8(&f, &p, 2);
                        let differ = own.pixels().zip(fused.pixels()).filter(|(a, b)| a != b);
                        assert_eq!(differ.count(), 0, "{w}×{h}, {p:?}");
                        let made = fused::normal_map_rgba8(&given, &f, &p, 2).unwrap();
                        assert_eq!(made.differed_at, None, "{w}×{h}, {p:?}");
                        assert!(made.image == fused);
                        cases += 1;
                        texels += w * h;
                    }
                }
            }
        }
    }
    assert_eq!(
        (cases, texels),
        (7 * 24, 24 * (1 + 6 + 6 + 7 + 19 + 851 + 262144))
    );
    // Sobel not divided by 8 differs at the first texel checked: the side's
    // own (wrong) map, not the handout's.
    let p = HeightParams::default();
    let wrong = Mutant(Mistake::SobelNotDividedBy8);
    let made = fused::normal_map_rgba8(&wrong, &brick, &p, 2).unwrap();
    assert_eq!(made.differed_at, Some((0, 0)));
    assert!(made.image == height::normal_map_rgba8(&wrong, &brick, &p, 2).unwrap());
    assert!(made.image != fused::fused_rgba8(&brick, &p, 2));
}
