//! Probes: what a side's code produces on fixed inputs. They run in the grading
//! worker process (student code never runs in the grader); [`super::grade`]
//! compares the records.

use super::cases::{
    encode, face_sees_cases, CAMERA_CENTRE, CAMERA_PLANES, MAIN_VIEWPORT, ORIENTATION_SIZE,
    PARTIAL, PROBE_SIZE, STATUSES,
};
#[cfg(feature = "truth")]
use super::expect;
use super::stage::{self, Passes, Stage};
use super::{dynamic, run, scene};
use super::{grade, DynamicReflections, Tasks};
use crate::core::framebuffer::{bind_window, target_state, Attached};
use crate::grading::{catch, Failure, Record};
use crate::lab::{test, Probe, Run, Side, Verdict};
use crate::Context;
use glam::{Mat4, Vec3};
use glow::HasContext;

/// The record's values of task 3's probe that its digests stand for in the
/// students' edition.
const PASS_KEYS: [&str; 8] = [
    "calls_full",
    "calls_partial",
    "after_full",
    "after_partial",
    "magenta_full",
    "magenta_partial",
    "mirror_calls_full",
    "mirror_calls_partial",
];

fn mat(m: Mat4) -> [f32; 16] {
    m.to_cols_array()
}

/// Every probe of the lab, in grading order.
pub fn all<'a>(lab: &'a DynamicReflections<'a>) -> Vec<Probe<'a>> {
    let tasks = &lab.tasks;
    let env = lab.environment;
    let named = |name: &'static str| name.to_string();
    let mut v = vec![
        Probe::cpu("status", &["framebuffer_error"])
            .test("fbo.status_messages", 1.0)
            .computes("messages", tasks, |side| {
                encode(&STATUSES.map(|(s, _)| side.framebuffer_error(s)))
            })
            .check(|c| grade::status_messages(c.student)),
        Probe::gl("create", &["create_cube_target"])
            .test("fbo.complete", 1.0)
            .test("fbo.colour_attachment", 1.0)
            .test("fbo.depth_attachment", 1.0)
            .run(move |r| create_probe(r, &r.code(tasks)))
            .verdicts(truth!(check move |c: &crate::lab::Check| {
                super::target_check::create(c.reference, c.student)
                    .into_iter()
                    .map(|(n, f)| Verdict::of(named(n), f))
                    .collect()
            }))
            .by_digest(&["state"], grade::create_pieces),
        Probe::cpu("face_projection", &["face_projection"])
            .test("cameras.projection", 1.0)
            .values("projection", |r| {
                Ok(mat(r
                    .code(tasks)
                    .face_projection(CAMERA_PLANES.0, CAMERA_PLANES.1))
                .to_vec())
            })
            .expects("projection", truth!(expect::projection))
            .check(|c| grade::projection(c.reference, c.student)),
        Probe::cpu("face_view", &["face_view"])
            .test("cameras.orientation", 2.0)
            .test("cameras.centre", 1.0)
            .run(|r| {
                let side = r.code(tasks);
                let views = catch(|| {
                    (0..6)
                        .flat_map(|f| mat(side.face_view(CAMERA_CENTRE, f)))
                        .collect::<Vec<f32>>()
                })?;
                Ok(r.record().with("views", views))
            })
            .expects("directions", truth!(expect::view_directions))
            .verdicts(move |c| {
                let (orientation, centre) = grade::views(c.reference, c.student);
                vec![
                    Verdict::of(named("cameras.orientation"), orientation),
                    Verdict::of(named("cameras.centre"), centre),
                ]
            }),
        Probe::gl("render_faces", &["render_faces"])
            .tests(grade::PASS_TESTS)
            .run(move |r| pass_probe(r, &r.code(tasks), env))
            .verdicts(move |c| {
                let state = truth!(check move |c: &crate::lab::Check| {
                    super::pass_check::pass(c)
                        .into_iter()
                        .map(|(n, f)| Verdict::of(named(n), f))
                        .collect()
                });
                let faces = Verdict::of(named("pass.faces"), grade::pass_faces(c));
                [vec![faces], state(c)].concat()
            })
            .by_digest(&PASS_KEYS, grade::pass_pieces),
        Probe::cpu("face_sees", &["face_sees"])
            .test("skip.face_sees", 2.0)
            .computes_each("sees", tasks, face_sees_cases, |side, (f, c, o, rad)| {
                f32::from(u8::from(side.face_sees(f, c, o, rad)))
            })
            .expects("sees", truth!(expect::face_sees))
            .check(|c| grade::face_sees(c.reference, c.student)),
    ];
    let frame_tasks: &[&'static str] = &[
        "create_cube_target",
        "face_view",
        "face_projection",
        "render_faces",
    ];
    v.push(
        Probe::gl("orientation", frame_tasks)
            .test("scene.orientation", 2.0)
            .run(move |r| orientation_probe(r, &r.code(tasks), env))
            .expects("satellites", truth!(expect::satellites))
            .check(|c| grade::orientation(c.reference, c.student)),
    );
    let moving_tasks: &[&'static str] = &[
        "create_cube_target",
        "face_view",
        "face_projection",
        "render_faces",
        "face_sees",
    ];
    for (name, needs, second) in [
        ("static", frame_tasks, "scene.static_stable"),
        ("moving", moving_tasks, "scene.skip_moving"),
    ] {
        v.push(Probe::scene(
            name,
            needs,
            Some(test(second, 1.0)),
            move |r| scene_probe(r, &r.code(tasks), env, name),
            move |c| grade::scene(c, name),
        ));
    }
    v
}

/// Task 1b's target, and the state GL reports of it.
fn create_probe(r: &Run, tasks: &dyn Tasks) -> Result<Record, Failure> {
    let gl = r.gl()?;
    // SAFETY: plain state on the current context.
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
    let t = catch(|| tasks.create_cube_target(gl, PROBE_SIZE))?;
    let owned = t.owned(gl);
    let mut rec = r.record();
    let n = PROBE_SIZE as i32;
    // SAFETY: queries on the student's objects, on the current context; a name
    // of another kind makes GL errors, which are cleared, and wrong values, which fail.
    unsafe {
        // What the task left bound, before the probe binds anything.
        let bound_after = gl.get_parameter_i32(glow::DRAW_FRAMEBUFFER_BINDING);
        while gl.get_error() != glow::NO_ERROR {}
        gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(t.fbo));
        let complete =
            gl.check_framebuffer_status(glow::DRAW_FRAMEBUFFER) == glow::FRAMEBUFFER_COMPLETE;
        let colour = Attached::read(gl, glow::COLOR_ATTACHMENT0);
        let colour_is_cube = colour.is_texture() && colour.name == t.cube.0.get();
        let depth = Attached::read(gl, glow::DEPTH_ATTACHMENT);
        let depth_rb = depth.kind == glow::RENDERBUFFER as i32 && depth.name == t.depth.0.get();
        gl.bind_framebuffer(glow::FRAMEBUFFER, None);
        while gl.get_error() != glow::NO_ERROR {}
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(t.cube));
        let is_cube = gl.get_error() == glow::NO_ERROR;
        let level = |face: u32, p| {
            gl.get_tex_level_parameter_i32(glow::TEXTURE_CUBE_MAP_POSITIVE_X + face, 0, p)
        };
        let faces_of_size = is_cube
            && (0..6)
                .all(|f| level(f, glow::TEXTURE_WIDTH) == n && level(f, glow::TEXTURE_HEIGHT) == n);
        let internal = if is_cube {
            level(0, glow::TEXTURE_INTERNAL_FORMAT)
        } else {
            0
        };
        let formats_agree =
            is_cube && (1..6).all(|f| level(f, glow::TEXTURE_INTERNAL_FORMAT) == internal);
        let param = |p| {
            if is_cube {
                gl.get_tex_parameter_i32(glow::TEXTURE_CUBE_MAP, p)
            } else {
                0
            }
        };
        let (min, mag) = (
            param(glow::TEXTURE_MIN_FILTER),
            param(glow::TEXTURE_MAG_FILTER),
        );
        let wraps = [
            glow::TEXTURE_WRAP_S,
            glow::TEXTURE_WRAP_T,
            glow::TEXTURE_WRAP_R,
        ]
        .map(param);
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, None);
        let (mut depth_size_ok, mut depth_bits) = (false, 0);
        if depth_rb {
            gl.bind_renderbuffer(glow::RENDERBUFFER, Some(t.depth));
            let rb = |p| gl.get_renderbuffer_parameter_i32(glow::RENDERBUFFER, p);
            depth_size_ok = rb(glow::RENDERBUFFER_WIDTH) == n && rb(glow::RENDERBUFFER_HEIGHT) == n;
            depth_bits = rb(glow::RENDERBUFFER_DEPTH_SIZE);
            gl.bind_renderbuffer(glow::RENDERBUFFER, None);
        }
        let b = |x: bool| f32::from(u8::from(x));
        rec.put(
            "state",
            vec![
                b(complete),
                bound_after as f32,
                b(formats_agree),
                colour.kind as f32,
                b(colour_is_cube),
                colour.face as f32,
                colour.level as f32,
                b(faces_of_size),
                internal as f32,
                min as f32,
                mag as f32,
                wraps[0] as f32,
                wraps[1] as f32,
                wraps[2] as f32,
                depth.kind as f32,
                b(depth_rb),
                b(depth_size_ok),
                depth_bits as f32,
            ],
        );
        drop(owned);
        while gl.get_error() != glow::NO_ERROR {}
    }
    Ok(rec)
}

/// Every face of `dynamic`'s target to magenta and its depth to 0 (so that a
/// face not cleared keeps it); then framebuffer 0, the main viewport.
fn prefill(gl: &Context, target: &super::CubeTarget) {
    // SAFETY: the target's objects, on the current context.
    unsafe {
        gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(target.fbo));
        gl.viewport(0, 0, target.size as i32, target.size as i32);
        gl.clear_color(1.0, 0.0, 1.0, 1.0);
        gl.clear_depth_f32(0.0);
        for f in 0..6 {
            gl.framebuffer_texture_2d(
                glow::DRAW_FRAMEBUFFER,
                glow::COLOR_ATTACHMENT0,
                glow::TEXTURE_CUBE_MAP_POSITIVE_X + f,
                Some(target.cube),
                0,
            );
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
        gl.clear_color(0.0, 0.0, 0.0, 1.0);
        gl.clear_depth_f32(1.0);
    }
    bind_window(gl, MAIN_VIEWPORT);
}

/// Which faces still hold the magenta of [`prefill`], by count of texels.
fn magenta(px: &[f32], size: u32) -> [usize; 6] {
    let n = (size * size * 4) as usize;
    std::array::from_fn(|f| {
        px[f * n..(f + 1) * n]
            .chunks(4)
            .filter(|c| c[0] == 1.0 && c[1] == 0.0 && c[2] == 1.0)
            .count()
    })
}

fn calls_record(calls: &[stage::Call], views: &[Mat4; 6]) -> Vec<f32> {
    calls
        .iter()
        .flat_map(|c| {
            let matches = usize::try_from(c.face)
                .ok()
                .and_then(|f| views.get(f))
                .is_some_and(|v| v.abs_diff_eq(c.view, 1e-6));
            let [x, y, w, h] = c.viewport.map(|v| v as f32);
            [
                x,
                y,
                w,
                h,
                f32::from(u8::from(c.target_bound)),
                c.face as f32,
                f32::from(u8::from(matches)),
            ]
        })
        .collect()
}

/// Task 3 twice on the solution's target and cameras: all six faces, then the
/// faces of [`PARTIAL`], each from magenta faces, a zero depth and a small main
/// viewport; what the scaffold's passes saw, the faces, the state after.
fn pass_probe(
    r: &Run,
    tasks: &dyn Tasks,
    env: &dyn crate::labs::environment_mapping::Tasks,
) -> Result<Record, Failure> {
    let gl = r.gl()?;
    let mut stage = Stage::new(gl, env)?;
    // Markers on the clear colour: the sky would cover every texel a face's
    // colour clear leaves, and hide a clear of the depth alone.
    stage.sky = false;
    let target = catch(|| tasks.create_cube_target(gl, PROBE_SIZE))?;
    let _owned = target.owned(gl);
    let views: [Mat4; 6] = catch(|| std::array::from_fn(|f| tasks.face_view(Vec3::ZERO, f)))?;
    let projection = catch(|| tasks.face_projection(stage::FACE_PLANES.0, stage::FACE_PLANES.1))?;
    let markers = scene::markers(2.0, Some(0.5));
    let mut rec = r.record();
    for (key, faces) in [("full", [true; 6]), ("partial", PARTIAL)] {
        prefill(gl, &target);
        let mut passes = Passes {
            stage: &stage,
            markers: &markers,
            target,
            calls: vec![],
            mirror_calls: 0,
        };
        let cameras = super::Cameras { views, projection };
        catch(|| tasks.render_faces(gl, &target, faces, &cameras, MAIN_VIEWPORT, &mut passes))?;
        let after = target_state(gl);
        let px = run::read_faces(gl, target.cube, PROBE_SIZE);
        rec.put(&format!("calls_{key}"), calls_record(&passes.calls, &views));
        rec.put(
            &format!("mirror_calls_{key}"),
            vec![passes.mirror_calls as f32],
        );
        rec.put(&format!("after_{key}"), after.to_vec());
        rec.put(
            &format!("magenta_{key}"),
            magenta(&px, PROBE_SIZE).map(|m| m as f32).to_vec(),
        );
        if key == "full" {
            // SAFETY: as above.
            unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
            let img = image::RgbaImage::from_fn(6 * PROBE_SIZE, PROBE_SIZE, |x, y| {
                let (f, i, j) = (
                    (x / PROBE_SIZE) as usize,
                    (x % PROBE_SIZE) as usize,
                    y as usize,
                );
                let k = ((f * PROBE_SIZE as usize + j) * PROBE_SIZE as usize + i) * 4;
                let [r, g, b] = crate::envmap::sky::display(Vec3::new(px[k], px[k + 1], px[k + 2]));
                image::Rgba([r, g, b, 255])
            });
            rec.put_image(r.dir, "faces", img)?;
        }
    }
    // SAFETY: plain state on the current context.
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
    Ok(rec)
}

/// A scene's frames with the running side's code: the last picture, the faces
/// rendered at each frame, the cube's faces after the first and the last.
fn scene_probe(
    r: &Run,
    tasks: &dyn Tasks,
    env: &dyn crate::labs::environment_mapping::Tasks,
    name: &str,
) -> Result<Record, Failure> {
    let frames = scene::frames(name).ok_or_else(|| Failure::Error(format!("no scene `{name}`")))?;
    let run = run::run_frames(r.gl()?, tasks, env, &frames, IMAGE_SIZE, false)?;
    let mut rec = r.record();
    rec.put_image(r.dir, "image", run.image)?;
    rec.put("nan_pixels", vec![run.nan_pixels as f32]);
    rec.put(
        "faces",
        run.faces
            .iter()
            .flat_map(|f| f.map(|b| f32::from(u8::from(b))))
            .collect(),
    );
    if let (Some(a), Some(b)) = (run.faces_first, run.faces_last) {
        rec.put_image(r.dir, "faces_first", a)?;
        rec.put_image(r.dir, "faces_last", b)?;
    }
    // The check reads the faces to render from the reference's record only.
    #[cfg(feature = "truth")]
    if r.side == Side::Solution {
        let faces = expect::scene_faces(name)
            .ok_or_else(|| Failure::Error(format!("no scene `{name}`")))?;
        rec.truth.insert("faces".into(), faces);
    }
    Ok(rec)
}

/// The cube map of the static markers, all faces, no distant environment (markers
/// on black), with the running side's target, cameras and pass: its six faces.
fn orientation_probe(
    r: &Run,
    tasks: &dyn Tasks,
    env: &dyn crate::labs::environment_mapping::Tasks,
) -> Result<Record, Failure> {
    let gl = r.gl()?;
    let mut d = dynamic::Dynamic::new(gl, tasks, env, ORIENTATION_SIZE)?;
    d.stage.sky = false;
    let main = [0, 0, 64, 48];
    // The main view's viewport current, as after a frame, whatever ran before.
    // SAFETY: a plain GL call on the current context.
    unsafe { gl.viewport(main[0], main[1], main[2], main[3]) };
    d.update(&scene::markers(3.0, None), main)?;
    let mut rec = r.record();
    rec.put_image(r.dir, "faces", d.faces_image())?;
    Ok(rec)
}

/// Image size of the scene probes.
pub const IMAGE_SIZE: (u32, u32) = (256, 256);
