//! The lab's ground truths against closed forms, the solution against them, and
//! the stress cases: no NaN anywhere, clear errors for bad input.

use crate::common;

use environment_mapping_solution::Solution;
use framework::envmap::environment::{self as env, Environment};
use framework::envmap::sky::Drawn;
use framework::envmap::window::Code;
use framework::envmap::{directions, sky, Mode};
use framework::glam::{DVec2, DVec3, Vec2, Vec3};
use framework::labs::environment_mapping::render::{self, Prepared};
use framework::labs::environment_mapping::{cases, inverse, truth, Tasks};
use framework::rng::Rng;

fn unit_directions(n: usize, seed: u64) -> Vec<DVec3> {
    let mut rng = Rng::new(seed);
    (0..n).map(|_| rng.unit().as_dvec3().normalize()).collect()
}

/// Each parameterisation read backwards gives the direction back (f64: 1e-12).
#[test]
fn environment_mapping_truth_round_trips() {
    let mut worst = [0f64; 4];
    for r in unit_directions(2000, 31) {
        let (face, st) = directions::cube_face(r);
        worst[0] = worst[0].max((directions::cube_direction(face, st).normalize() - r).length());
        if let Some(st) = truth::sphere_map(r) {
            let back = truth::sphere_map_direction(st).expect("on the disc");
            worst[1] = worst[1].max((back - r).length());
        }
        let (face, st) = truth::dual_paraboloid(r);
        worst[2] = worst[2]
            .max((inverse::dual_paraboloid_direction(face, st).expect("on the disc") - r).length());
        worst[3] =
            worst[3].max((inverse::lat_long_direction(directions::lat_long(r)) - r).length());
    }
    // The sphere map loses digits near (0, 0, -1), where m -> 0: 1e-7 there.
    let bound = [1e-12, 1e-7, 1e-12, 1e-12];
    for (i, name) in ["cube", "sphere map", "dual paraboloid", "lat-long"]
        .iter()
        .enumerate()
    {
        assert!(
            worst[i] <= bound[i],
            "{name}: a round trip is {} off",
            worst[i]
        );
    }
}

/// The sphere map is equal-area: the mirror ball's radius is sin(θr / 2), as in
/// Lambert's azimuthal projection, so dω/dA = 4 on the disc of radius one. Its
/// texels stretch by 1 / cos² θn towards the rim: the slide's "fortes
/// déformations" are of shape, not of area.
#[test]
fn environment_mapping_sphere_map_stretches_at_the_rim() {
    for rho in [0.1, 0.5, 0.9, 0.99, 0.999] {
        let st = DVec2::new(0.5 + rho / 2.0, 0.5);
        let want = 1.0 / (1.0 - rho * rho);
        let got = truth::sphere_map_anisotropy(st).expect("on the disc");
        assert!(
            (got / want - 1.0).abs() < 1e-3,
            "anisotropy at radius {rho}: {got}, closed form {want}"
        );
        // Solid angle of a small square of side h in disc coordinates ([-1, 1]²).
        let h = 1e-7;
        let p = st * 2.0 - 1.0;
        let at = |q: DVec2| truth::sphere_map_direction((q + 1.0) * 0.5).unwrap();
        let (a, b, c) = (
            at(p),
            at(p + DVec2::new(h, 0.0)),
            at(p + DVec2::new(0.0, h)),
        );
        let omega = (b - a).cross(c - a).length();
        assert!(
            (omega / (h * h) / 4.0 - 1.0).abs() < 1e-2,
            "dω/dA at radius {rho}: {}",
            omega / (h * h)
        );
    }
}

/// The solution's Rust tasks agree with the truth, the tie rule included (the
/// GPU's, which `cube.gpu_ties` checks on the grading machine).
#[test]
fn environment_mapping_solution_matches_the_truth() {
    let (_, ties) = cases::texel_cases();
    for r in ties.iter().chain(&cases::cube_cases()) {
        let (face, st) = Solution.cube_face(*r);
        let (want, wst) = directions::cube_face(r.as_dvec3());
        assert_eq!(face, want, "{r:?}");
        assert!((st.as_dvec2() - wst).length() < 1e-6, "{r:?}");
    }
    for r in unit_directions(500, 32) {
        let st = Solution.sphere_map(r.as_vec3()).as_dvec2();
        assert!(
            (st - truth::sphere_map(r).unwrap()).length() < 2e-5,
            "{r:?}"
        );
    }
    for st in cases::inverse_grid() {
        let got = Solution.sphere_map_direction(st);
        match truth::sphere_map_direction(st.as_dvec2()) {
            Some(w) => assert!((got.unwrap().as_dvec3() - w).length() < 1e-5, "{st:?}"),
            None => assert!(got.is_none(), "{st:?}"),
        }
    }
    for r in cases::antipode_cases() {
        let st = Solution.sphere_map(r);
        assert!(
            st.is_finite() && ((st - 0.5).length() - 0.5).abs() < 1e-3,
            "{r:?}: {st:?}"
        );
    }
}

/// Every scene, on the solution: no NaN or infinite pixel, the grazing rim and
/// the sphere map's singular direction included; and the mirror sphere within
/// 1.5 levels of 255 of the exact picture on average (the residue is the 64×32
/// sphere's flat triangles and interpolated normals, and the map's filtering).
#[test]
fn environment_mapping_scenes_have_no_nan_and_match_the_exact_picture() {
    let (_lock, gl) = common::gl();
    let glsl = framework::lab::glsl_dir("environment_mapping", framework::lab::Side::Solution);
    for name in render::SCENES {
        let scene = render::scene(name).unwrap();
        let prepared =
            Prepared::new(&gl, &Code::new(&Solution, &glsl, Mode::Probe), &scene).unwrap();
        let frame = prepared
            .render(&gl, &scene.camera, cases::IMAGE_SIZE)
            .unwrap();
        assert_eq!(frame.nan_pixels, 0, "{name}: NaN pixels");
        let covered = frame.covered.iter().filter(|c| **c).count();
        assert!(
            covered > 10_000,
            "{name}: the object covers only {covered} pixels"
        );
        if scene.shape == render::Shape::Sphere && scene.mapping == render::Mapping::Cube {
            let env = Environment::named(scene.environment).unwrap();
            let (exact, hit) =
                truth::mirror_sphere(&env, &scene.camera, cases::IMAGE_SIZE, scene.exposure);
            let (mut sum, mut n) = (0.0, 0);
            for k in 0..exact.len() {
                if hit[k].is_some() && frame.covered[k] {
                    let (a, b) = (sky::display(exact[k]), sky::display(frame.linear[k]));
                    sum += (0..3)
                        .map(|c| (a[c] as f64 - b[c] as f64).abs())
                        .sum::<f64>()
                        / 3.0;
                    n += 1;
                }
            }
            assert!(
                sum / n as f64 <= 1.5,
                "{name}: mean error {} levels",
                sum / n as f64
            );
        }
    }
}

/// Looking straight down -Z with the eye's ray reflected back: (0, 0, 1) is the
/// sphere map's centre, (0, 0, -1) its rim; the GLSL and Rust tasks never NaN at
/// grazing incidence (n·u = 0: r = u).
#[test]
fn environment_mapping_grazing_and_singular_directions() {
    assert_eq!(Solution.sphere_map(Vec3::Z), Vec2::splat(0.5));
    let u = Vec3::new(1.0, 0.0, 0.0);
    let r = Solution.reflect(u, Vec3::Y);
    assert_eq!(r, u, "grazing: r = u");
    for (u, n) in cases::reflect_cases() {
        assert!(Solution.reflect(u, n).is_finite());
    }
}

fn write_face(dir: &std::path::Path, name: &str, w: u32, h: u32) {
    image::RgbImage::from_pixel(w, h, image::Rgb([10, 20, 30]))
        .save(dir.join(format!("{name}.png")))
        .unwrap();
}

/// Six face files: each missing, unreadable, non-square or odd-sized face is
/// named in a clear error; six good ones load, each row as it is in the file.
#[test]
fn environment_mapping_face_files_errors_name_the_face() {
    let dir = common::scratch("em_faces");
    let err = |d: &std::path::Path| env::load_faces(d).err().map(|e| e.0).unwrap_or_default();
    assert!(
        err(&dir).contains("no face +X (`px.hdr` or `px.png`)"),
        "{}",
        err(&dir)
    );
    for name in env::FACE_FILES {
        write_face(&dir, name, 8, 8);
    }
    let (size, faces) = env::load_faces(&dir).unwrap();
    assert_eq!(size, 8);
    assert!(faces
        .iter()
        .all(|f| f.len() == 8 * 8 * 3 && (f[0] - 10.0 / 255.0).abs() < 1e-6));
    std::fs::remove_file(dir.join("nz.png")).unwrap();
    assert!(err(&dir).contains("no face -Z"), "{}", err(&dir));
    std::fs::write(dir.join("nz.png"), b"not a picture").unwrap();
    let e = err(&dir);
    assert!(
        e.contains("nz.png") && e.contains("cannot read face -Z"),
        "{e}"
    );
    write_face(&dir, "nz", 8, 4);
    assert!(
        err(&dir).contains("face -Z is 8×4; cube map faces are square"),
        "{}",
        err(&dir)
    );
    write_face(&dir, "nz", 16, 16);
    assert!(
        err(&dir).contains("face -Z is 16×16, face +X is 8×8"),
        "{}",
        err(&dir)
    );
}

/// The panorama and the environments by name: bad names and shapes are named.
#[test]
fn environment_mapping_environments() {
    let city = Environment::named("city").expect("the committed panorama");
    let Environment::Panorama(p) = &city else {
        panic!("city is a panorama")
    };
    assert_eq!((p.width, p.height), (512, 256));
    let c = city.radiance(Vec3::Y);
    assert!(c.is_finite() && c.min_element() >= 0.0);
    let e = Environment::named("nope").err().unwrap().0;
    assert!(
        e.contains("no environment `nope`") && e.contains("analytic, city"),
        "{e}"
    );
    let dir = common::scratch("em_panorama");
    image::RgbImage::new(10, 10)
        .save(dir.join("square.png"))
        .unwrap();
    let e = env::Panorama::load(&dir.join("square.png"))
        .err()
        .unwrap()
        .0;
    assert!(
        e.contains("twice as wide as high; this one is 10×10"),
        "{e}"
    );
    // The closed form: finite and positive everywhere, the sun above 30.
    for d in unit_directions(1000, 33) {
        let c = env::analytic(d.as_vec3());
        assert!(c.is_finite() && c.min_element() > 0.0, "{d:?}");
    }
    assert!(env::analytic(Vec3::new(0.48, 0.6, -0.64)).min_element() > 30.0);
}

/// The solution's own error against the exact reflection, scene by scene, as
/// `scene.truth` reads it (8-bit levels inside the silhouette): the grader bounds
/// a student's error by the reference's, so a mistake the solution shared with a
/// student would pass there and fails here. What is left of the error is the
/// mesh (flat triangles and interpolated normals: the 64×32 sphere, and the
/// torus, whose two curvatures its quads follow less closely) and the map's
/// bilinear filtering; each bound is about 1.3 times the error measured on
/// llvmpipe (sphere_cube 0.91, torus_cube 6.06, torus_cube_vertex 6.18,
/// sphere_sphere_map 0.69), room for another rasteriser's rounding and none
/// for a wrong lookup, which costs tens of levels.
#[test]
fn environment_mapping_solution_scenes_within_absolute_bounds() {
    let bounds = [
        ("sphere_cube", 1.2),
        ("torus_cube", 8.0),
        ("torus_cube_vertex", 8.0),
        ("sphere_sphere_map", 0.9),
    ];
    common::assert_scenes_within(
        "environment_mapping",
        &render::GRADED,
        &bounds,
        |o, name, bound| {
            let exact = o
                .images
                .get("exact")
                .expect("the reference records the exact scene");
            let e = framework::labs::environment_mapping::grade::truth_error(o, exact)
                .expect("a picture of the exact scene's size");
            (e > bound)
                .then(|| format!("{name}: {e:.2} levels, bound {bound}"))
                .into_iter()
                .collect()
        },
    );
}

/// The GLSL tasks never NaN either, on the probes' own cases: the sphere map's
/// antipode (`m = 0`) and its f32 underflow, and reflections at grazing
/// incidence (`n·u = 0`) and with normals 0.6 to 1.4 long.
#[test]
fn environment_mapping_glsl_tasks_never_nan() {
    for (probe, key) in [("sphere_map_glsl", "st"), ("world_reflection", "r")] {
        let o = common::solution_outcome("environment_mapping", probe);
        let values = o.get(key);
        assert!(!values.is_empty(), "{probe}: no values recorded");
        let bad = values.iter().filter(|v| !v.is_finite()).count();
        assert_eq!(
            bad,
            0,
            "{probe}: {bad} of {} values NaN or infinite",
            values.len()
        );
    }
    let glsl_cases = framework::labs::environment_mapping::probes::sphere_map_glsl_cases();
    assert!(
        glsl_cases.ends_with(&cases::antipode_cases()),
        "the antipode's cases are the GLSL probe's"
    );
}
