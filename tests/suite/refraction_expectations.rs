//! The lab's ground truth against closed forms, the solution against it, and
//! the stress cases: every index from 1/2.42 to 2.42, no NaN, no zero vector
//! looked up, and the skips changing nothing but the time.

use crate::common;

use environment_mapping_solution::Solution as Environment;
use framework::envmap::window::Code;
use framework::glam::{DVec3, Vec3};
use framework::labs::refraction::render::{self, Mode, Prepared, Scene, Shape, Variant};
use framework::labs::refraction::{cases, truth};
use framework::rng::Rng;
use refraction_solution::Solution;

fn glsl() -> std::path::PathBuf {
    framework::lab::glsl_dir("refraction", framework::lab::Side::Solution)
}

/// Bec's vector is Snell's law: `sin θ₂ = (n₁/n₂) sin θ₁`, `t` unit, in the
/// plane of `v` and `n`, past the surface (f64: 1e-12), and `None` exactly past
/// the critical angle `asin(n₂/n₁)`.
#[test]
fn refraction_bec_is_snell() {
    let mut rng = Rng::new(51);
    for k in 0..5000 {
        let n = rng.unit().as_dvec3().normalize();
        let v = {
            let u = rng.unit().as_dvec3().normalize();
            if u.dot(n) < 0.0 {
                -u
            } else {
                u
            }
        };
        let i = [1.0 / 1.5, 1.5, 2.42, 1.0 / 2.42, 1.0][k % 5];
        let sin1 = v.cross(n).length();
        match truth::bec(v, n, i) {
            Some(t) => {
                assert!(
                    (t.cross(n).length() - i * sin1).abs() < 1e-12,
                    "sin θ₂ ≠ i sin θ₁"
                );
                assert!((t.length() - 1.0).abs() < 1e-12 && t.dot(n) <= 1e-12);
                assert!(
                    t.dot(v.cross(n)).abs() < 1e-12,
                    "t leaves the plane of v and n"
                );
            }
            None => assert!(
                i * sin1 > 1.0 - 1e-12,
                "no ray below the critical angle (i sin θ₁ = {})",
                i * sin1
            ),
        }
    }
}

/// Fresnel's reflectance: `F₀ = ((n₁ - n₂)/(n₁ + n₂))²` at normal incidence
/// for Schlick's and the exact one alike, 1 at grazing incidence, and
/// reciprocal (the same from either side of the interface, at angles related
/// by Snell's law: Stokes' relations); Schlick's worst error from air stays
/// at a few percent, and is far larger between close indices.
#[test]
fn refraction_fresnel_closed_forms() {
    for (n1, n2) in [(1.0f64, 1.5f64), (1.0, 2.42), (1.33, 1.5)] {
        let f0 = ((n1 - n2) / (n1 + n2)).powi(2);
        assert!((truth::fresnel(1.0, n1, n2) - f0).abs() < 1e-15);
        assert!((truth::schlick(1.0, n1, n2) - f0).abs() < 1e-15);
        assert!((truth::fresnel(0.0, n1, n2) - 1.0).abs() < 1e-12);
        let mut worst: f64 = 0.0;
        // From just off grazing: at cos θ₁ = 0, cos θ₂ is the critical angle's, ill-conditioned.
        for k in 1..=1000 {
            let c = k as f64 / 1000.0;
            let ct = truth::cos_transmitted(c, n1, n2).expect("entering a denser medium");
            let back = truth::fresnel(ct, n2, n1);
            // 1e-9: near grazing, cos θ₂ back is the root of 1 - sin² cancelling.
            assert!(
                (truth::fresnel(c, n1, n2) - back).abs() < 1e-9,
                "not reciprocal at cos θ = {c}"
            );
            assert!((truth::schlick(c, n1, n2) - truth::schlick(ct, n2, n1)).abs() < 1e-9);
            worst = worst.max((truth::schlick(c, n1, n2) - truth::fresnel(c, n1, n2)).abs());
        }
        // Measured here (f64, 1000 angles): 0.036 for glass, 0.076 for diamond
        // from air; between close indices (water to glass) 0.174: Schlick's
        // (1 - c)⁵ rises long before the exact reflectance does.
        if n1 == 1.0 {
            let bound = if n2 > 2.0 { 0.08 } else { 0.04 };
            assert!(worst < bound, "Schlick's error {worst} for {n1} → {n2}");
        } else {
            assert!(
                worst > 0.1,
                "Schlick's error between close indices is only {worst}"
            );
        }
    }
}

/// The ray tracer's sphere against the closed form: a ray entering a sphere at
/// incidence θ₁ leaves it turned by `2 (θ₁ - θ₂)` towards the centre, in the
/// plane of the ray and the centre; and the 64×32 mesh's truth within 0.5° of
/// the exact sphere's (its facets' normals are interpolated).
#[test]
fn refraction_truth_sphere_closed_form() {
    let exact = truth::Body::Sphere {
        centre: DVec3::ZERO,
        radius: 1.0,
    };
    let mesh = truth::Body::mesh(Shape::Sphere.mesh().unwrap());
    let mut rng = Rng::new(52);
    let (mut worst_mesh, mut sum_mesh, mut count) = (0f64, 0.0, 0);
    for _ in 0..2000 {
        let eye = DVec3::new(0.0, 0.0, 4.0);
        let target = DVec3::new(
            rng.range(-0.95, 0.95) as f64,
            rng.range(-0.95, 0.95) as f64,
            0.0,
        );
        if target.length() > 0.95 {
            continue;
        }
        let d = (target - eye).normalize();
        let ior = 1.5;
        let entry = exact.hit(eye, d).expect("aimed inside the silhouette");
        let n = entry.normal;
        let theta1 = (-d).dot(n).acos();
        let theta2 = (theta1.sin() / ior).asin();
        let turn = 2.0 * (theta1 - theta2);
        // Turned towards the centre: about the axis d × (centre - eye), by the right-hand rule.
        let axis = d.cross(-eye).normalize_or_zero();
        let want = if axis == DVec3::ZERO {
            d
        } else {
            framework::glam::DQuat::from_axis_angle(axis, turn) * d
        };
        let cam = |body: &truth::Body| {
            let at = eye + d * body.hit(eye, d).unwrap().t;
            let t1 = truth::bec(-d, body.hit(eye, d).unwrap().normal, 1.0 / ior)
                .unwrap()
                .normalize();
            let out = body.hit(at, t1).unwrap();
            truth::bec(-t1, -out.normal, ior).unwrap().normalize()
        };
        let got = cam(&exact);
        assert!(
            (got - want).length() < 1e-9,
            "exact sphere: {got:?} against the closed form {want:?}"
        );
        let e = cam(&mesh).angle_between(want).to_degrees();
        worst_mesh = worst_mesh.max(e);
        sum_mesh += e;
        count += 1;
    }
    let mean = sum_mesh / count as f64;
    assert!(mean < 0.5, "the mesh's exit directions are {mean:.3}° from the exact sphere's on average (worst {worst_mesh:.3}°)");
}

/// The truth's failure classes where the geometry says they are: the sphere is
/// convex (no hidden exit, no internal reflection in the exact sphere: the exit
/// angle equals the entry's); the bunny's ears and head overlap (hidden exits),
/// and it and the torus reflect inside.
#[test]
fn refraction_truth_classes() {
    let pixels = || cases::exit_pixels();
    let count = |name: &str, class: truth::Class| {
        let scene = render::scene(name).unwrap();
        let body = match scene.shape {
            Shape::Sphere => truth::Body::Sphere {
                centre: DVec3::ZERO,
                radius: 1.0,
            },
            s => truth::Body::mesh(s.mesh().unwrap()),
        };
        let t = truth::traces(
            &body,
            &scene.camera,
            cases::IMAGE_SIZE,
            scene.ior as f64,
            pixels(),
        );
        (
            t.iter().flatten().filter(|t| t.class == class).count(),
            t.iter().flatten().count(),
        )
    };
    let (clean, all) = count("sphere_two", truth::Class::Clean);
    assert_eq!(
        clean,
        all,
        "the exact sphere: {} of {all} pixels not clean",
        all - clean
    );
    let (hidden, all) = count("bunny_two", truth::Class::Hidden);
    assert!(
        hidden > 0,
        "the bunny: none of {all} pixels has a hidden exit"
    );
    for name in ["torus_two", "bunny_two"] {
        let (internal, all) = count(name, truth::Class::Internal);
        assert!(internal > 0, "{name}: none of {all} pixels reflects inside");
    }
}

/// Renders `scene` with the solution: the frame, exits included.
fn render(scene: &Scene) -> render::Frame {
    let (_lock, gl) = common::gl();
    let p = Prepared::new(
        &gl,
        &Code::new(&Solution, &glsl(), Mode::Probe),
        &Environment,
        scene,
    )
    .unwrap();
    p.render(&gl, &scene.camera, (128, 128), true).unwrap()
}

/// Every index from 1/2.42 (entering air from diamond: total internal
/// reflection at the entry) to 2.42, every method and mesh: no NaN pixel, no
/// covered pixel with a zero or NaN exit direction.
#[test]
fn refraction_stress_indices() {
    for name in [
        "sphere_two",
        "torus_two",
        "bunny_two",
        "sphere_wyman",
        "bunny_one",
    ] {
        for ior in [1.0 / 2.42, 0.75, 1.0, 1.0 + 1e-6, 1.33, 2.42] {
            let scene = Scene {
                ior,
                ..render::scene(name).unwrap()
            };
            let frame = render(&scene);
            assert_eq!(frame.picture.nan_pixels, 0, "{name}, ior {ior}: NaN pixels");
            let bad = frame
                .exits
                .iter()
                .filter(|e| e.w > 0.0 && (!e.is_finite() || e.truncate() == Vec3::ZERO))
                .count();
            assert_eq!(
                bad, 0,
                "{name}, ior {ior}: {bad} covered pixels with a zero or NaN exit direction"
            );
        }
    }
}

/// `i = 1` bends nothing: with the index 1 every covered pixel's exit direction
/// is its eye ray, through one interface or two. The shader's exit is then
/// `normalize(p)` exactly (task 1b returns `-v`); what is left is the
/// rasteriser's interpolated `p` against the pixel's ray on the CPU: measured
/// 0.001° on average, 0.03° at worst on the silhouette's edge-on triangles.
/// (The picture still differs by Schlick's `(1 - c)⁵`, which is not 0 where
/// `n₁ = n₂`, unlike Fresnel's.)
#[test]
fn refraction_index_one_is_a_straight_lookup() {
    for name in ["sphere_one", "sphere_two", "torus_two"] {
        let scene = Scene {
            ior: 1.0,
            ..render::scene(name).unwrap()
        };
        let frame = render(&scene);
        let (w, h) = (128u32, 128u32);
        let inverse = (scene.camera.projection(1.0) * scene.camera.view()).inverse();
        let eye = scene.camera.eye();
        let (mut worst, mut sum, mut count): (f32, f32, usize) = (0.0, 0.0, 0);
        for y in 0..h {
            for x in 0..w {
                let e = frame.exits[(y * w + x) as usize];
                if e.w == 0.0 {
                    continue;
                }
                let ndc = framework::glam::Vec2::new(
                    (x as f32 + 0.5) / w as f32 * 2.0 - 1.0,
                    (y as f32 + 0.5) / h as f32 * 2.0 - 1.0,
                );
                let far = inverse * ndc.extend(1.0).extend(1.0);
                let ray = (far.truncate() / far.w - eye).normalize();
                let a = e.truncate().normalize().angle_between(ray).to_degrees();
                worst = worst.max(a);
                sum += a;
                count += 1;
            }
        }
        let mean = sum / count as f32;
        assert!(mean < 0.005 && worst < 0.05, "{name}: exit directions {mean}° off the eye ray on average, {worst}° at worst, with index 1");
    }
}

/// The skips change the time, not the picture: the back pass scissored or
/// not, skipped off screen or not, give the same pixels; and the back pass is
/// left out where the object is off screen and for one interface.
#[test]
fn refraction_skips_change_nothing_but_the_time() {
    let base = render::scene("sphere_two").unwrap();
    let reference = render(&base);
    for scene in [
        Scene {
            scissor: false,
            ..base.clone()
        },
        Scene {
            skip: false,
            ..base.clone()
        },
    ] {
        let frame = render(&scene);
        assert!(
            frame.picture.image == reference.picture.image,
            "scissor {} skip {}: the picture changed",
            scene.scissor,
            scene.skip
        );
    }
    let (_lock, gl) = common::gl();
    let p = Prepared::new(
        &gl,
        &Code::new(&Solution, &glsl(), Mode::Probe),
        &Environment,
        &base,
    )
    .unwrap();
    let on = Prepared::screen_rect(base.camera.projection(1.0) * base.camera.view());
    assert!(p.needs_back_pass(on));
    let away = render::looking_away(&base.camera);
    let off = Prepared::screen_rect(away.projection(1.0) * away.view());
    assert!(
        !p.needs_back_pass(off),
        "the back pass runs for an object off screen: {off:?}"
    );
    let code = Code::<dyn framework::labs::refraction::Tasks>::new(&Solution, &glsl(), Mode::Probe);
    let one = Prepared::new(
        &gl,
        &code,
        &Environment,
        &Scene {
            variant: Variant::One,
            ..base
        },
    )
    .unwrap();
    assert!(!one.needs_back_pass(on), "one interface needs no back pass");
}

/// More march steps bring the two interfaces closer to the truth on the
/// sphere: 128 steps and 6 bisections beat 4 steps and none, which beats one
/// interface looked up as the exit.
#[test]
fn refraction_march_converges() {
    let base = render::scene("sphere_two").unwrap();
    let body = truth::Body::mesh(Shape::Sphere.mesh().unwrap());
    let all = (0..128u32).flat_map(|y| (0..128u32).map(move |x| (x, y)));
    let traces = truth::traces(&body, &base.camera, (128, 128), 1.5, all);
    let error = |scene: Scene| {
        let frame = render(&scene);
        let (mut sum, mut n) = (0.0, 0);
        for (e, t) in frame.exits.iter().zip(&traces) {
            if let (Some(t), true) = (t, e.w > 0.0) {
                if t.class == truth::Class::Clean {
                    sum += e
                        .truncate()
                        .as_dvec3()
                        .normalize()
                        .angle_between(t.exit)
                        .to_degrees();
                    n += 1;
                }
            }
        }
        sum / n as f64
    };
    let fine = error(Scene {
        steps: 128,
        refinements: 6,
        ..base.clone()
    });
    let coarse = error(Scene {
        steps: 4,
        refinements: 0,
        ..base.clone()
    });
    let one = error(Scene {
        variant: Variant::One,
        ..base
    });
    assert!(
        fine < coarse && coarse < one,
        "mean exit errors: 128 steps {fine:.3}°, 4 steps {coarse:.3}°, one interface {one:.3}°"
    );
}

/// The solution's own exit directions against the ray-traced truth, scene by
/// scene, as `scene.truth` reads them (mean degrees over the pixels the method
/// can follow): the grader bounds a student by the reference, so a mistake the
/// solution shared would pass there and fails here. One interface is exact up
/// to f32 rounding (measured 0.0001°); two interfaces find the exit by a march
/// through a depth buffer of back faces, whose step and bisections leave tenths
/// of a degree on smooth shapes (sphere_two 0.31°, torus_two 0.42°) and more
/// where the bunny's thin parts fall between steps (4.01°). Each bound is about
/// 1.3 times the measured error on llvmpipe, and one interface's 0.01°.
#[test]
fn refraction_solution_scenes_within_absolute_bounds() {
    let bounds = [
        ("sphere_one", 0.01),
        ("sphere_two", 0.4),
        ("torus_two", 0.55),
        ("bunny_two", 5.2),
    ];
    common::assert_scenes_within("refraction", &render::GRADED, &bounds, |o, name, bound| {
        let traces = o.truth("traces");
        let (e, count, unusable) = framework::labs::refraction::grade::exit_error(o, traces, name)
            .expect("exit directions and their ray-traced paths recorded");
        (e > bound || unusable > 0 || count < 1000)
            .then(|| {
                format!("{name}: {e:.3}° over {count} pixels ({unusable} unusable), bound {bound}°")
            })
            .into_iter()
            .collect()
    });
}
