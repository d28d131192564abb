//! planar_mirror against what is known without the solution: the stencil rules of
//! the GL specification (a CPU model), the skip of mirrors that cannot be seen
//! (draw calls counted), and the reflection's invariants on many planes.

use crate::common;

use framework::glam::{Vec2, Vec3};
use framework::glow;
use framework::labs::planar_mirror::playground::{self, Draw, FUNCS, OPS};
use framework::labs::planar_mirror::{grade, passes, reference, scene, Tasks};
use framework::rng::Rng;
use planar_mirror_solution::Solution;

/// The solution's GLSL tasks.
fn glsl() -> std::path::PathBuf {
    framework::lab::glsl_dir("planar_mirror", framework::lab::Side::Solution)
}

const SIZE: (u32, u32) = (64, 48);

fn quad(
    lo: (f32, f32),
    hi: (f32, f32),
    depth: f32,
    func: u32,
    reference: i32,
    ops: (u32, u32, u32),
) -> Draw {
    Draw {
        rect: (Vec2::new(lo.0, lo.1), Vec2::new(hi.0, hi.1)),
        depth,
        func,
        reference,
        mask: 0xFF,
        ops,
    }
}

fn differing(a: &image::GrayImage, b: &image::GrayImage) -> usize {
    a.pixels().zip(b.pixels()).filter(|(x, y)| x != y).count()
}

/// Every function and every operation, on random overlapping quads at random
/// depths: the driver's stencil buffer equals the specification's, pixel for pixel.
#[test]
fn pm_stencil_playground_matches_the_specification() {
    let (_guard, ctx) = common::gl();
    let mut rng = Rng::new(41);
    let (mut funcs, mut ops) = ([0; 8], [0; 8]);
    for round in 0..40 {
        let draws: Vec<Draw> = (0..8)
            .map(|_| {
                let a = rng.vec2(-1.0, 0.6);
                let f = rng.below(8);
                let o = [rng.below(8), rng.below(8), rng.below(8)];
                funcs[f] += 1;
                for k in o {
                    ops[k] += 1;
                }
                // Edges on pixel boundaries: a centre is never within the
                // rasteriser's sub-pixel snapping of an edge.
                let px = Vec2::new(2.0 / SIZE.0 as f32, 2.0 / SIZE.1 as f32);
                let snap = |v: Vec2| (v / px).round() * px;
                Draw {
                    rect: (snap(a), snap(a + rng.vec2(0.2, 1.2))),
                    depth: rng.range(-0.9, 0.9),
                    func: FUNCS[f].0,
                    reference: rng.below(260) as i32,
                    mask: [0xFF, 0x0F, 0xF0, 0x03][rng.below(4)],
                    ops: (OPS[o[0]].0, OPS[o[1]].0, OPS[o[2]].0),
                }
            })
            .collect();
        let gl = playground::render(&ctx, &glsl(), &draws, SIZE).unwrap();
        let cpu = playground::model(&draws, SIZE);
        assert_eq!(differing(&gl, &cpu), 0, "round {round}: {draws:?}");
    }
    assert!(
        funcs.iter().chain(&ops).all(|&n| n > 0),
        "every function and op used: {funcs:?} {ops:?}"
    );
}

#[test]
fn pm_incr_saturates_where_incr_wrap_wraps() {
    let (_guard, ctx) = common::gl();
    let full = ((-1.0, -1.0), (1.0, 1.0));
    let many = |op: u32, n: usize, start: i32| {
        let mut d = vec![quad(
            full.0,
            full.1,
            0.0,
            glow::ALWAYS,
            start,
            (glow::KEEP, glow::REPLACE, glow::REPLACE),
        )];
        // Behind the first quad: the depth test fails, so dpfail (the op) applies.
        d.extend((0..n).map(|_| {
            quad(
                full.0,
                full.1,
                0.5,
                glow::ALWAYS,
                0,
                (glow::KEEP, op, glow::KEEP),
            )
        }));
        let s = playground::render(&ctx, &glsl(), &d, SIZE).unwrap();
        assert_eq!(differing(&s, &playground::model(&d, SIZE)), 0);
        s.get_pixel(10, 10)[0]
    };
    assert_eq!(many(glow::INCR, 300, 0), 255, "INCR saturates at 255");
    assert_eq!(many(glow::INCR_WRAP, 300, 0), 44, "INCR_WRAP: 300 mod 256");
    assert_eq!(many(glow::DECR, 3, 1), 0, "DECR saturates at 0");
    assert_eq!(
        many(glow::DECR_WRAP, 3, 1),
        254,
        "DECR_WRAP: 1 - 3 wraps to 254"
    );
    assert_eq!(many(glow::INVERT, 1, 0x0F), 0xF0);
}

/// The stencil test comes before the depth test: a fragment that fails it never
/// reaches the depth test (its depth is not written), and the op taken tells which
/// test failed.
#[test]
fn pm_stencil_test_comes_before_the_depth_test() {
    let (_guard, ctx) = common::gl();
    let (lo, hi) = ((-1.0, -1.0), (1.0, 1.0));
    let d = [
        // Fails the stencil test: sfail (INCR) applies, and depth stays at the far plane.
        quad(
            lo,
            hi,
            -0.5,
            glow::NEVER,
            0,
            (glow::INCR, glow::ZERO, glow::ZERO),
        ),
        // Behind where the first would have written: passes depth, dppass REPLACE 7.
        quad(
            lo,
            hi,
            0.5,
            glow::ALWAYS,
            7,
            (glow::KEEP, glow::KEEP, glow::REPLACE),
        ),
        // Behind the second: dpfail INCR.
        quad(
            lo,
            hi,
            0.7,
            glow::EQUAL,
            7,
            (glow::ZERO, glow::INCR, glow::ZERO),
        ),
    ];
    let s = playground::render(&ctx, &glsl(), &d, SIZE).unwrap();
    assert_eq!(differing(&s, &playground::model(&d, SIZE)), 0);
    assert_eq!(
        s.get_pixel(5, 5)[0],
        8,
        "sfail → 1, then REPLACE 7 (depth was not written), then dpfail INCR → 8"
    );
}

/// No reflected pass (no draw at all of it) when the mirror cannot be seen; when
/// it can, the pass is scissored to a rectangle that holds the mirror's coverage.
#[test]
fn pm_mirrors_that_cannot_be_seen_cost_nothing() {
    let (_guard, ctx) = common::gl();
    let size = (256, 192);
    for name in scene::SCENES {
        let s = scene::scene(name).unwrap();
        let gpu = passes::GpuScene::new(&ctx, &glsl(), &s).unwrap();
        let f =
            passes::frame(&ctx, &Solution, &gpu, &s, size, passes::Mode::Normal, false).unwrap();
        let c = f.counts;
        let objects = s.objects.len();
        match name {
            "off_screen" | "behind" => {
                assert_eq!(
                    (c.mirror_polygon, c.reflected, c.surface),
                    (0, 0, 0),
                    "{name}: {c:?}"
                );
                assert_eq!(c.scene, objects, "{name}");
                assert!(f.rect.is_none());
            }
            _ => {
                assert_eq!(
                    (c.mirror_polygon, c.reflected, c.surface, c.scene),
                    (1, objects, 1, objects),
                    "{name}"
                );
                let (x, y, w, h) = f.rect.unwrap();
                let cover = reference::coverage(&ctx, &glsl(), &s, size).unwrap();
                let mut outside = 0;
                for (i, &m) in cover.iter().enumerate() {
                    let (px, py) = (
                        (i as u32 % size.0) as i32,
                        (size.1 - 1 - i as u32 / size.0) as i32,
                    );
                    outside += (m && !(px >= x && px < x + w && py >= y && py < y + h)) as usize;
                }
                assert_eq!(
                    outside, 0,
                    "{name}: mirror pixels outside the scissor {:?}",
                    f.rect
                );
                let share = (w * h) as f32 / (size.0 * size.1) as f32;
                eprintln!(
                    "{name}: scissor {:?}, {:.0}% of the frame",
                    f.rect,
                    share * 100.0
                );
                if name == "front" {
                    assert!(share < 0.5, "the scissor must cut work: {share}");
                }
            }
        }
    }
}

/// Both forms on 20,000 random planes: the direct form within the grader's
/// tolerance everywhere; the frame form within its tolerance, which grows as
/// 1 / |n × y| towards n = -Y; exactly there, the half turn's matrix is the
/// direct form's.
#[test]
fn pm_reflection_forms_agree_on_random_planes() {
    let mut rng = Rng::new(42);
    let (mut worst_direct, mut worst_frame) = (0f32, 0f32);
    for i in 0..20_000 {
        let n = if i % 10 == 0 {
            (-Vec3::Y + rng.vec3(-1e-2, 1e-2)).normalize()
        } else {
            rng.unit()
        };
        let p = rng.vec3(-1.0, 1.0);
        let d = Solution.reflection_direct(n, p);
        let truth = scene::householder(n, p);
        let err = |m: framework::glam::Mat4| {
            (m - truth)
                .to_cols_array()
                .iter()
                .fold(0f32, |a, v| a.max(v.abs()))
        };
        let mm = (d * d - framework::glam::Mat4::IDENTITY)
            .to_cols_array()
            .iter()
            .fold(0f32, |a, v| a.max(v.abs()));
        worst_direct = worst_direct.max(err(d).max(mm) / grade::MATRIX_TOL);
        if let Some(f) = Solution.reflection_by_frame(n, p) {
            worst_frame = worst_frame.max(err(f) / grade::frame_tolerance(n));
        }
    }
    eprintln!("worst error over its tolerance: direct {worst_direct:.3}, frame {worst_frame:.3}");
    assert!(worst_direct < 1.0 && worst_frame < 1.0);
    let p = Vec3::new(0.3, -0.7, 0.2);
    let at = Solution
        .reflection_by_frame(-Vec3::Y, p)
        .expect("a matrix at n = -Y");
    assert!(at.abs_diff_eq(scene::householder(-Vec3::Y, p), grade::MATRIX_TOL));
}

/// Two facing mirrors: with N bounces the stencil holds each pixel's depth of
/// recursion, 0 to N, each level nested in the one before (fewer pixels, none
/// empty); and bounce N changes no pixel outside level N.
#[test]
fn pm_recursive_mirrors_count_their_depth_in_the_stencil() {
    use framework::labs::planar_mirror::recursive;
    let (_guard, ctx) = common::gl();
    let f = recursive::facing();
    let size = (256, 192);
    let mut previous: Option<image::RgbaImage> = None;
    for n in 0..=4u32 {
        let (img, stencil) = recursive::render(&ctx, &glsl(), &f, n, size).unwrap();
        let at_least = |k: u8| stencil.pixels().filter(|p| p[0] >= k).count();
        assert_eq!(
            stencil.pixels().map(|p| p[0]).max(),
            Some(n as u8),
            "{n} bounces"
        );
        let counts: Vec<usize> = (0..=n as u8).map(at_least).collect();
        eprintln!("{n} bounces: pixels at level >= k: {counts:?}");
        assert!(
            counts.windows(2).all(|w| w[1] > 0 && w[1] < w[0]),
            "{n}: {counts:?}"
        );
        if let Some(prev) = previous {
            let changed_outside = img
                .pixels()
                .zip(prev.pixels())
                .zip(stencil.pixels())
                .filter(|((a, b), s)| a != b && s[0] < n as u8)
                .count();
            assert_eq!(
                changed_outside, 0,
                "bounce {n} changed pixels outside level {n}"
            );
        }
        previous = Some(img);
    }
}
