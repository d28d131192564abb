//! The lab's truth against closed forms, and its stress cases: every density
//! integrates to 1, the quadrature reproduces what a constant and a linear
//! environment must give, the prefiltered truth is cached and rebuilt when its
//! input changes, and bad input (NaN, infinite, negative texels, a sun 10⁵
//! times the mean, roughness 0 and 1, exponents 1 to 10⁴) gives no NaN.

use crate::common;

use framework::envmap::directions::cube_faces_of;
use framework::glam::{DVec2, DVec3, Vec3};
use framework::lab::{glsl_dir, Side};
use framework::labs::environment_mapping::Tasks as _;
use framework::labs::glossy_reflections::{env, render, truth};
use truth::{Lobe, Source};

/// Every direction of a fine cube (128² faces) with its exact solid angle.
fn sphere() -> Source {
    Source::new(128, &cube_faces_of(128, |_| Vec3::ONE))
}

#[test]
fn texel_solid_angles_cover_the_sphere() {
    let s = sphere();
    let total: f64 = s.texels.iter().map(|t| t.1).sum();
    // The closed form of each texel's area: the sum is 4π to rounding.
    assert!((total - 4.0 * std::f64::consts::PI).abs() < 1e-9, "{total}");
}

#[test]
fn every_density_integrates_to_one() {
    let s = sphere();
    let n = DVec3::new(0.3, 0.5, 0.81).normalize();
    for (lobe, roughness) in [
        (Lobe::Ggx, 0.3),
        (Lobe::Ggx, 0.6),
        (Lobe::Ggx, 1.0),
        (Lobe::Phong, 0.5),
        (Lobe::Phong, 1.0),
    ] {
        for v in [n, DVec3::new(0.9, 0.1, 0.3).normalize()] {
            if v.dot(n) <= 0.0 {
                continue;
            }
            let integral: f64 = s
                .texels
                .iter()
                .map(|(d, area, _)| {
                    let pdf = match lobe {
                        Lobe::Phong => truth::phong_pdf(
                            (2.0 * n.dot(v) * n - v).dot(*d),
                            truth::exponent(roughness),
                        ),
                        Lobe::Ggx => {
                            let h = (v + *d).normalize();
                            truth::ggx_pdf(n.dot(h).max(0.0), v.dot(h), truth::alpha(roughness))
                        }
                    };
                    pdf * area
                })
                .sum();
            // GGX's l density loses the half vectors with v·h < 0 (none at v = n; a fifth at α = 1, v·n = 0.59);
            // a quadrature of 128² faces resolves lobes of α ≥ 0.09 to 1 %.
            let lost_ok = if v == n { 0.01 } else { 0.25 };
            assert!(
                integral <= 1.01 && integral >= 1.0 - lost_ok,
                "{lobe:?} ρ = {roughness}, v·n = {}: ∫ pdf = {integral}",
                v.dot(n)
            );
        }
    }
}

#[test]
fn quadrature_keeps_constants_and_is_linear_for_a_linear_environment() {
    let constant = Source::new(32, &cube_faces_of(32, |_| Vec3::new(2.0, 3.0, 4.0)));
    let r = DVec3::new(0.2, 0.9, -0.4).normalize();
    for lobe in Lobe::ALL {
        let c = constant.integrate(r, r, 0.7, lobe);
        assert!(
            (c - DVec3::new(2.0, 3.0, 4.0)).abs().max_element() < 1e-9,
            "{lobe:?}: {c:?}"
        );
    }
    // A lobe symmetric about r (Phong with n = v = r) keeps the direction of a
    // linear environment L(d) = a·d: ∫ (a·d) w / ∫ w = (a·r) × (mean cos to r).
    let linear = Source::new(
        64,
        &cube_faces_of(64, |d| Vec3::splat(d.dot(Vec3::new(0.3, -0.2, 0.9)) + 2.0)),
    );
    let got = linear.integrate(r, r, 0.8, Lobe::Phong).x - 2.0;
    let mean_cos = {
        let s = sphere();
        let (mut a, mut b) = (0.0, 0.0);
        for (d, area, _) in &s.texels {
            let w = truth::weight(*d, Lobe::Phong, 0.8, r, r) * area;
            a += w * d.dot(r);
            b += w;
        }
        a / b
    };
    let want = DVec3::new(0.3, -0.2, 0.9).dot(r) * mean_cos;
    assert!((got - want).abs() < 2e-3, "got {got}, want {want}");
}

#[test]
fn estimator_converges_to_the_quadrature() {
    // The truth's own estimator on the source, its nearest texels: 4096 samples within 1 %.
    let (faces, bad) = env::faces("city", 32).unwrap();
    assert_eq!(bad, env::Bad::default());
    let s = Source::new(32, &faces);
    for lobe in Lobe::ALL {
        for r in [DVec3::Y, DVec3::new(0.6, 0.2, -0.77).normalize()] {
            let want = s.integrate(r, r, 0.8, lobe);
            let got = truth::estimate(r, r, 0.8, lobe, 4096, 0.0, |l, _| s.nearest(l));
            assert!(
                truth::relative_error(got, want, 0.0) < 0.01,
                "{lobe:?} at {r:?}: {got:?} against {want:?}"
            );
        }
    }
}

#[test]
fn radical_inverse_and_fis_closed_forms() {
    assert_eq!(truth::radical_inverse(1), 0.5);
    assert_eq!(truth::radical_inverse(2), 0.25);
    assert_eq!(truth::radical_inverse(3), 0.75);
    assert_eq!(truth::hammersley(3, 4), DVec2::new(0.75, 0.75));
    // A sample owning sixteen mean texels: ½ log₂ 16 - 1 = level 1; one
    // texel: ½ log₂ 1 - 1, below 0, so level 0.
    let size = 64.0;
    let omega_p = truth::texel_solid_angle(size);
    let pdf = 1.0 / (16.0 * 16.0 * omega_p);
    assert!((truth::fis_lod(pdf, 16, size) - 1.0).abs() < 1e-12);
    assert_eq!(truth::fis_lod(1.0 / (16.0 * omega_p), 16, size), 0.0);
}

#[test]
fn bad_texels_are_counted_and_zeroed() {
    let mut faces = cube_faces_of(4, |_| Vec3::ONE);
    faces[0][0] = f32::NAN;
    faces[1][5] = f32::INFINITY;
    faces[2][7] = -3.0;
    let bad = env::sanitize(&mut faces);
    assert_eq!(
        bad,
        env::Bad {
            not_finite: 2,
            negative: 1
        }
    );
    assert!(faces.iter().flatten().all(|x| x.is_finite() && *x >= 0.0));
    assert!(bad
        .note()
        .unwrap()
        .contains("2 NaN or infinite and 1 negative"));
}

#[test]
fn prefiltered_truth_is_cached_and_rebuilt_when_its_input_changes() {
    let mut faces = cube_faces_of(8, env::sun_sky);
    let s = Source::new(8, &faces);
    let first = truth::prefiltered(&s, 4, Lobe::Ggx);
    let again = truth::prefiltered(&s, 4, Lobe::Ggx);
    assert_eq!(first, again);
    faces[3][10] += 1.0;
    let changed = truth::prefiltered(&Source::new(8, &faces), 4, Lobe::Ggx);
    assert_ne!(
        first, changed,
        "one texel changed, the truth must be recomputed"
    );
    assert_eq!(first[0].len(), 6 * 64 * 3);
    assert_eq!(first[3].len(), 6 * 3);
}

/// Stress: the solution's prefilter and sampler on a sun 10⁵ times the sky's
/// mean, a source with NaN, infinite and negative texels (sanitized), at
/// roughness 0 and 1, with both lobes and with FIS: no value NaN or infinite.
#[test]
fn stress_no_nan_anywhere() {
    let (_lock, gl) = common::gl();
    let glsl = glsl_dir("glossy_reflections", Side::Solution);
    let size = 32;
    let mut faces = cube_faces_of(size, |d| {
        let sky = Vec3::splat(0.5);
        if d.normalize().dot(Vec3::Y) > 0.9999 {
            sky * 1e5
        } else {
            sky
        }
    });
    faces[0][3] = f32::NAN;
    faces[4][9] = f32::NEG_INFINITY;
    faces[5][1] = -7.0;
    let bad = env::sanitize(&mut faces);
    assert_eq!(bad.not_finite + bad.negative, 3);
    let source = environment_mapping_solution::Solution.upload_cube_map(&gl, size, &faces);
    let mut nan = 0;
    for lobe in Lobe::ALL {
        for (filtered, samples) in [(false, 16), (true, 16), (true, 1)] {
            let filter = render::Filter {
                lobe,
                samples,
                filtered,
                size,
                levels: 6,
            };
            let cube = render::prefilter(
                &gl,
                &glossy_reflections_solution::Solution,
                &glsl,
                source,
                filter,
            )
            .unwrap();
            nan += render::read_levels(&gl, cube.raw, size, 6)
                .iter()
                .flatten()
                .filter(|x| !x.is_finite())
                .count();
        }
    }
    assert_eq!(nan, 0, "values NaN or infinite in the prefiltered maps");
}

#[test]
fn stress_lobes_at_their_extremes() {
    // Exponents 1 to 10⁴ and α from 10⁻³ to 1: finite, unit directions, densities ≥ 0.
    for s in [1.0, 10.0, 100.0, 1e3, 1e4] {
        for k in 0..64 {
            let (l, pdf) = truth::phong(truth::hammersley(k, 64), s);
            assert!(
                l.is_finite() && (l.length() - 1.0).abs() < 1e-9 && pdf.is_finite() && pdf >= 0.0,
                "s = {s}"
            );
        }
    }
    for a in [1e-3, 0.01, 0.1, 1.0] {
        for k in 0..64 {
            let (l, pdf) = truth::ggx(truth::hammersley(k, 64), a, DVec3::new(0.6, 0.0, 0.8));
            assert!(
                l.is_finite() && (l.length() - 1.0).abs() < 1e-9 && pdf.is_finite() && pdf >= 0.0,
                "α = {a}"
            );
        }
    }
    assert_eq!(truth::exponent(1.0), 0.0);
}

/// The solution's own error against the quadrature, scene by scene, as
/// `scene.truth` reads it (mean relative error: each level of the prefiltered
/// map, or the sampled pixels): the grader bounds a student by the reference,
/// so a mistake the solution shared would pass there and fails here. Level 0
/// is a copy (f32 rounding, 0.02 %); above it the error is the Monte Carlo
/// noise of the task's fixed samples, which grows with the lobe: under 1.4 %
/// on the city, whose radiance varies slowly, but up to 103 % on the sun, a
/// few texels holding most of the energy that 64 samples a texel hit or miss
/// (filtered importance sampling is what lowers it), and 31 % for 16 samples a
/// pixel on the sun. Each bound is about 1.3 times what was measured on llvmpipe
/// (per level, the largest level's; the sampled refraction's pixels 69 %).
#[test]
fn glossy_reflections_solution_scenes_within_absolute_bounds() {
    use framework::labs::glossy_reflections::grade;
    // (scene, (bound on every level's error, bound on the sampled pixels' error))
    let bounds = [
        ("sphere_city", (Some(0.018), None)),
        ("torus_sun", (Some(1.35), None)),
        ("sphere_sampled_sun", (None, Some(0.40))),
        ("sphere_refraction_city", (Some(0.018), None)),
    ];
    common::assert_scenes_within(
        "glossy_reflections",
        &render::GRADED,
        &bounds,
        |o, name, (levels, pixels)| {
            let scene = render::scene(name).unwrap();
            assert_eq!(
                scene.prefilters(),
                levels.is_some(),
                "{name}: what is graded"
            );
            let mut over = vec![];
            if let Some(bound) = levels {
                let (errors, nan) = grade::level_errors(o, o.truth("scene"), &scene)
                    .expect("the levels and their quadrature recorded");
                for (k, e) in errors.iter().enumerate() {
                    if *e > bound || nan > 0 {
                        over.push(format!(
                            "{name} level {k}: {:.2} %, bound {:.1} %",
                            e * 100.0,
                            bound * 100.0
                        ));
                    }
                }
            }
            if let Some(bound) = pixels {
                let (e, count, nan) = grade::pixel_error(o, o.truth("scene"))
                    .expect("the pixels and their quadrature recorded");
                if e > bound || nan > 0 || count < 400 {
                    over.push(format!(
                        "{name}: {:.2} % over {count} pixels, bound {:.0} %",
                        e * 100.0,
                        bound * 100.0
                    ));
                }
            }
            over
        },
    );
}

/// Lobe samples near their axis (`u.x` from 0 to 1e-4, every α of the cases,
/// exponents up to 10⁴), where f32's `sqrt(1 - c²)` loses the angle: the
/// solution's directions stay within `direction_tol` of the f64 lobes, and
/// some of them are farther than the plain 1e-4 (so the bound is needed, as a
/// hidden draw found: seed 779's GGX case at `u.x = 3.9e-6`, `α = 0.09`, off
/// by 2.7e-4). A wrong formula stays caught: its errors are tenths there.
#[test]
fn glossy_reflections_lobe_directions_near_the_axis_within_f32s_bound() {
    use framework::labs::glossy_reflections::grade::direction_tol;
    use framework::labs::glossy_reflections::{cases::ALPHAS, Tasks};
    let solution = glossy_reflections_solution::Solution;
    let near = [0.0, 1e-9, 1e-8, 3e-8, 1e-7, 4e-7, 1e-6, 3.9e-6, 1e-5, 1e-4];
    let views = [Vec3::Z, Vec3::new(-0.0469, -0.8655, 0.4988).normalize()];
    let (mut over_bound, mut over_plain, mut cases) = (vec![], 0, 0);
    let mut check = |what: String, got: Vec3, want: DVec3, tol: f64| {
        cases += 1;
        let e = (got.as_dvec3() - want).length();
        over_plain += usize::from(e > 1e-4);
        if e > tol {
            over_bound.push(format!("{what}: off by {e:.2e}, bound {tol:.2e}"));
        }
    };
    for &ux in &near {
        for uy in [0.0f32, 0.3465, 0.8] {
            let u = framework::glam::Vec2::new(ux, uy);
            for &a in &ALPHAS {
                for v in views {
                    let (got, _) = solution.ggx_lobe(u, a, v);
                    let (want, _) = truth::ggx(u.as_dvec2(), a as f64, v.as_dvec3());
                    let h = (v.as_dvec3() + want).normalize();
                    let tol = direction_tol(h.cross(DVec3::Z).length(), 4.0);
                    check(format!("GGX u = {u:?}, α = {a}, v = {v:?}"), got, want, tol);
                }
            }
            for s in [100.0f32, 1000.0, 1.0e4] {
                let (got, _) = solution.phong_lobe(u, s);
                let (want, _) = truth::phong(u.as_dvec2(), s as f64);
                let tol = direction_tol(want.cross(DVec3::Z).length(), 1.0);
                check(format!("Phong u = {u:?}, s = {s}"), got, want, tol);
            }
        }
    }
    assert!(
        over_bound.is_empty(),
        "{} of {cases} samples near the axis beyond f32's bound: {over_bound:?}",
        over_bound.len()
    );
    assert!(
        over_plain > 0,
        "no sample of {cases} near the axis is farther than 1e-4: the sweep misses the regime"
    );
}
