//! The lab's truths against closed forms, the solution against them, and the
//! scenes' stress cases.

use crate::common;

use dynamic_reflections_solution::Solution;
use framework::envmap::sky::Drawn;
use framework::envmap::window::Code;
use framework::glam::{DVec2, DVec3, Vec3};
use framework::labs::dynamic_reflections::{dynamic, run, scene, truth, Tasks};
use framework::labs::environment_mapping as em;

/// The solution's cameras put every direction of a face where GL's face table
/// says, through the exact projection (points, so the centre enters too).
#[test]
fn dynamic_reflections_cameras_follow_the_face_table() {
    let centre = Vec3::new(0.3, -0.2, 0.5);
    let p = truth::face_projection(0.1, 50.0);
    for face in 0..6 {
        let v = Solution.face_view(centre, face);
        for k in 0..49 {
            let st = DVec2::new(0.05 + 0.15 * (k % 7) as f64, 0.05 + 0.15 * (k / 7) as f64);
            let d = framework::envmap::directions::cube_direction(face, st);
            let point = centre.as_dvec3() + d * 3.0;
            let clip = p * v * point.as_vec3().extend(1.0);
            let ndc = DVec2::new((clip.x / clip.w) as f64, (clip.y / clip.w) as f64);
            let want = truth::face_ndc(face, centre.as_dvec3(), point).unwrap();
            assert!(
                (ndc - want).length() < 1e-4,
                "face {face} at {st:?}: {ndc:?}, table {want:?}"
            );
        }
    }
}

/// The frustum test: a sphere wholly inside a face's frustum is seen by that
/// face only (away from the edges); one at the centre by all six.
#[test]
fn dynamic_reflections_face_sees_agrees_with_the_planes() {
    for face in 0..6 {
        let axis =
            framework::envmap::directions::cube_direction(face, DVec2::splat(0.5)).normalize();
        let seen: Vec<bool> = (0..6)
            .map(|f| truth::face_sees(f, DVec3::ZERO, axis * 5.0, 0.5))
            .collect();
        assert_eq!(
            seen.iter().filter(|s| **s).count(),
            1,
            "face {face}: {seen:?}"
        );
        assert!(seen[face]);
        for (f, want) in seen.iter().enumerate() {
            let got = Solution.face_sees(f, Vec3::ZERO, (axis * 5.0).as_vec3(), 0.5);
            assert_eq!(got, *want, "face {f} of the sphere on face {face}'s axis");
        }
    }
    assert!((0..6).all(|f| truth::face_sees(f, DVec3::ZERO, DVec3::ZERO, 0.1)));
}

/// The ray-traced truth converges on the cube map's picture as the markers go
/// far (the slide's hypothesis holds), and not when they are close; no NaN.
/// The mirror's radius reaches the picture and the truth alike: far away, a
/// mirror of radius 0.5 or 2 agrees as well as the unit one.
#[test]
fn dynamic_reflections_cube_map_error_falls_with_distance() {
    let (_lock, gl) = common::gl();
    let mut errors = vec![];
    let cases = [(1.5f32, 1.0f32), (12.0, 1.0), (12.0, 0.5), (12.0, 2.0)];
    for (distance, radius) in cases {
        let frames = scene::Frames {
            distance,
            times: vec![None],
            size: 256,
            mirror_radius: radius,
            ..scene::frames("static").unwrap()
        };
        let size = (192, 192);
        let run = run::run_frames(
            &gl,
            &Solution,
            &environment_mapping_solution::Solution,
            &frames,
            size,
            false,
        )
        .unwrap();
        assert_eq!(run.nan_pixels, 0);
        let exact = truth::mirror_picture(
            &scene::markers(distance, None),
            radius as f64,
            &frames.camera,
            size,
        );
        let (mut sum, mut n) = (0.0, 0);
        for (k, e) in exact.iter().enumerate() {
            if let Some(e) = e {
                let (x, y) = (k as u32 % size.0, size.1 - 1 - k as u32 / size.0);
                let (a, b) = (
                    framework::envmap::sky::display(*e),
                    run.image.get_pixel(x, y).0,
                );
                sum += (0..3)
                    .map(|c| (a[c] as f64 - b[c] as f64).abs())
                    .sum::<f64>()
                    / 3.0;
                n += 1;
            }
        }
        errors.push(sum / n as f64);
    }
    assert!(
        errors[1] < 2.0 && errors[0] > 2.0 * errors[1],
        "mean errors near and far: {errors:?} ({cases:?})"
    );
    assert!(
        errors[2] < 2.0 && errors[3] < 2.0,
        "mean errors far away, mirrors of radius 0.5 and 2: {errors:?} ({cases:?})"
    );
}

/// The scaffold's skip: with it on, a scene where nothing moves renders its six
/// faces once and then none; a camera that turns changes no face.
#[test]
fn dynamic_reflections_nothing_moved_nothing_rendered() {
    let (_lock, gl) = common::gl();
    let mut d =
        dynamic::Dynamic::new(&gl, &Solution, &environment_mapping_solution::Solution, 32).unwrap();
    d.skip = true;
    let markers = scene::markers(3.0, Some(1.0));
    let counts: Vec<usize> = (0..3)
        .map(|_| {
            d.update(&markers, [0, 0, 64, 64])
                .unwrap()
                .faces
                .iter()
                .filter(|f| **f)
                .count()
        })
        .collect();
    assert_eq!(counts, [6, 0, 0]);
    let moved = scene::markers(3.0, Some(1.2));
    let n = d
        .update(&moved, [0, 0, 64, 64])
        .unwrap()
        .faces
        .iter()
        .filter(|f| **f)
        .count();
    assert!((1..6).contains(&n), "one object moved: {n} faces");
}

/// The mirror off screen: nothing rendered while the orbiter moves; back in
/// view, the faces that changed meanwhile.
#[test]
fn dynamic_reflections_no_update_off_screen() {
    let (_lock, gl) = common::gl();
    let mut d =
        dynamic::Dynamic::new(&gl, &Solution, &environment_mapping_solution::Solution, 32).unwrap();
    let camera = scene::frames("moving").unwrap().camera;
    // From the same eye, turned half a turn: the mirror behind.
    let mut away = camera;
    away.yaw += std::f32::consts::PI;
    let offset = away.eye() - away.target;
    away.target = camera.eye() - offset;
    assert!(!dynamic::sphere_in_view(
        away.projection(1.0) * away.view(),
        Vec3::ZERO,
        1.0
    ));
    assert!(dynamic::sphere_in_view(
        camera.projection(1.0) * camera.view(),
        Vec3::ZERO,
        1.0
    ));
    let vp = [0, 0, 64, 64];
    let count = |u: dynamic::Update| u.faces.iter().filter(|f| **f).count();
    assert_eq!(
        count(
            d.update_seen(&scene::markers(3.0, Some(1.0)), vp, &camera, 1.0)
                .unwrap()
        ),
        6
    );
    assert_eq!(
        count(
            d.update_seen(&scene::markers(3.0, Some(1.3)), vp, &away, 1.0)
                .unwrap()
        ),
        0
    );
    let back = count(
        d.update_seen(&scene::markers(3.0, Some(1.3)), vp, &camera, 1.0)
            .unwrap(),
    );
    assert!((1..6).contains(&back), "back in view: {back} faces");
}

/// The mirror hidden behind a marker: nothing rendered while the orbiter
/// moves; seen again (another camera), the faces that changed meanwhile.
#[test]
fn dynamic_reflections_no_update_when_covered() {
    let (_lock, gl) = common::gl();
    let mut d =
        dynamic::Dynamic::new(&gl, &Solution, &environment_mapping_solution::Solution, 32).unwrap();
    let camera = scene::frames("moving").unwrap().camera;
    let eye = camera.eye();
    // Radius 0.5 at a fifth of the way: its cone (asin(0.5/0.92), 33°) holds
    // the mirror's (asin(1/4.6), 12.6°).
    let cover = scene::Marker {
        centre: eye * 0.8,
        radius: 0.5,
        colour: Vec3::ONE,
    };
    assert!(dynamic::sphere_hides(eye, &cover, Vec3::ZERO, 1.0));
    for (what, m) in [
        (
            "too small",
            scene::Marker {
                radius: 0.1,
                ..cover
            },
        ),
        (
            "off the line of sight",
            scene::Marker {
                centre: eye * 0.8 + eye.any_orthonormal_vector() * 0.8,
                ..cover
            },
        ),
        (
            "behind the mirror",
            scene::Marker {
                centre: -eye,
                radius: 3.0,
                ..cover
            },
        ),
        (
            "around the eye",
            scene::Marker {
                centre: eye,
                radius: 0.6,
                ..cover
            },
        ),
    ] {
        assert!(!dynamic::sphere_hides(eye, &m, Vec3::ZERO, 1.0), "{what}");
    }
    let with_cover = |t: f32| {
        let mut m = scene::markers(3.0, Some(t));
        m.push(cover);
        m
    };
    let vp = [0, 0, 64, 64];
    let count = |u: dynamic::Update| u.faces.iter().filter(|f| **f).count();
    assert_eq!(
        count(d.update_seen(&with_cover(1.0), vp, &camera, 1.0).unwrap()),
        6
    );
    assert_eq!(
        count(d.update_seen(&with_cover(1.3), vp, &camera, 1.0).unwrap()),
        0,
        "covered: no face rendered"
    );
    let mut aside = camera;
    aside.yaw += 1.0;
    assert!(!cover_hides(&aside, &cover));
    let back = count(d.update_seen(&with_cover(1.3), vp, &aside, 1.0).unwrap());
    assert!(
        (1..6).contains(&back),
        "seen again: the orbiter's faces, {back}"
    );
}

fn cover_hides(camera: &framework::camera::OrbitCamera, cover: &scene::Marker) -> bool {
    dynamic::sphere_hides(camera.eye(), cover, Vec3::ZERO, 1.0)
}

/// The face side from the mirror's size on screen: a power of two near
/// `πD/8` for a disc of `D` pixels, halved when the camera backs away twice
/// as far, within 16 to 1024.
#[test]
fn dynamic_reflections_face_size_follows_the_mirror_on_screen() {
    let mut camera = scene::frames("static").unwrap().camera;
    let mut sizes = vec![];
    for distance in [2.5f32, 5.0, 10.0, 20.0, 400.0] {
        camera.distance = distance;
        let n = dynamic::face_size_for(&camera, 512, Vec3::ZERO, 1.0);
        let disc = 512.0 / (distance * (camera.fov_y / 2.0).tan());
        let ideal = std::f32::consts::PI * disc / 8.0;
        assert!(n.is_power_of_two() && (16..=1024).contains(&n), "{n}");
        assert!(
            n == 16 || (n as f32 >= ideal && (n as f32) < 2.0 * ideal),
            "distance {distance}: {n} for πD/8 = {ideal}"
        );
        sizes.push(n);
    }
    assert_eq!(sizes[0], 2 * sizes[1]);
    assert_eq!(sizes[1], 2 * sizes[2]);
    assert_eq!(*sizes.last().unwrap(), 16);
    camera.distance = 1.0;
    assert_eq!(dynamic::face_size_for(&camera, 4096, Vec3::ZERO, 1.0), 1024);
}

/// The time-sliced update: a full update first, then at most one face a frame,
/// in turn when every face changes; a lag while the orbiter moves (the picture
/// differs from the full update's), and the same cube map, texel for texel,
/// at most six frames after it stops.
#[test]
fn dynamic_reflections_time_slice_lags_then_catches_up() {
    let (_lock, gl) = common::gl();
    let env = environment_mapping_solution::Solution;
    let new = |slice: bool| {
        let mut d = dynamic::Dynamic::new(&gl, &Solution, &env, 32).unwrap();
        d.slice = slice;
        d
    };
    let (mut full, mut sliced) = (new(false), new(true));
    let viewport = [0, 0, 64, 64];
    let count = |u: dynamic::Update| u.faces.iter().filter(|f| **f).count();
    let (mut lagged, mut last) = (0, None);
    for k in 0..14 {
        // Moving for six frames (0 to 5), then still.
        let markers = scene::markers(3.0, Some(0.4 + 0.3 * k.min(5) as f32));
        full.update(&markers, viewport).unwrap();
        let n = count(sliced.update(&markers, viewport).unwrap());
        assert!(
            if k == 0 { n == 6 } else { n <= 1 },
            "frame {k}: {n} faces rendered"
        );
        let (a, b) = (
            run::read_faces(&gl, full.target.cube, 32),
            run::read_faces(&gl, sliced.target.cube, 32),
        );
        let differ = a.iter().zip(&b).filter(|(x, y)| x != y).count();
        if differ > 0 {
            lagged += 1;
            last = Some(k);
        }
    }
    assert!(
        lagged > 0,
        "the time slice never lagged behind the full update"
    );
    let last = last.unwrap();
    // The faces that changed at frame 5, six at most, are rendered at frames 5 to 10.
    assert!(
        last <= 10,
        "still behind the full update at frame {last}, the orbiter still from frame 5"
    );
    // Every face changing: the six in turn, each once in six frames.
    sliced.skip = false;
    let markers = scene::markers(3.0, Some(2.0));
    let mut seen = [0; 6];
    for _ in 0..6 {
        let u = sliced.update(&markers, viewport).unwrap();
        for (s, f) in seen.iter_mut().zip(u.faces) {
            *s += usize::from(f);
        }
    }
    assert_eq!(seen, [1; 6], "each face once in six frames");
}

/// The mirror's picture is the environment_mapping lab's: its sphere scene
/// drawn with the dynamic cube map in place of its own, from the same camera,
/// equals the dynamic_reflections mirror pixel for pixel (the same program,
/// mesh and texture rasterise the same fragments).
#[test]
fn dynamic_reflections_mirror_is_environment_mapping_with_that_map() {
    use framework::labs::environment_mapping::render as em_render;
    let (_lock, gl) = common::gl();
    let env = environment_mapping_solution::Solution;
    let mut d = dynamic::Dynamic::new(&gl, &Solution, &env, 64).unwrap();
    let frames = scene::frames("static").unwrap();
    let size = (96, 96);
    d.update(&scene::markers(3.0, Some(0.4)), [0, 0, 96, 96])
        .unwrap();
    // The mirror alone, as dynamic_reflections draws it.
    let fb = framework::core::Framebuffer::new(&gl, size.0, size.1, true).unwrap();
    fb.bind();
    // SAFETY: plain GL calls on the current context.
    unsafe {
        use framework::glow::HasContext;
        gl.clear_color(0.0, 0.0, 0.0, 0.0);
        gl.clear(framework::glow::COLOR_BUFFER_BIT | framework::glow::DEPTH_BUFFER_BIT);
    }
    let camera = frames.camera;
    d.stage
        .draw_mirror(d.target.cube, camera.view(), camera.projection(1.0));
    let ours = fb.read_rgba32f();
    let glsl = framework::lab::glsl_dir(em::INFO.name, framework::lab::Side::Solution);
    let code = Code::new(
        &env as &dyn em::Tasks,
        &glsl,
        framework::envmap::Mode::Probe,
    );
    let mut prepared =
        em_render::Prepared::new(&gl, &code, &em_render::scene("sphere_cube").unwrap()).unwrap();
    let own = prepared.swap_cube(Some(d.target.cube));
    let theirs = prepared.render(&gl, &camera, size);
    let given_back = prepared.swap_cube(own);
    assert_eq!(given_back, Some(d.target.cube));
    let theirs = theirs.unwrap();
    let (mut covered, mut differ) = (0, 0);
    for (k, c) in theirs.covered.iter().enumerate() {
        let mine = &ours[4 * k..4 * k + 4];
        assert_eq!(*c, mine[3] > 0.5, "pixel {k}: covered by one picture only");
        if *c {
            covered += 1;
            let want = theirs.linear[k];
            differ += usize::from(mine[..3] != want.to_array());
        }
    }
    assert!(covered > 96 * 96 / 8, "the mirror covers {covered} pixels");
    assert_eq!(differ, 0, "{differ} of {covered} mirror pixels differ");
}
