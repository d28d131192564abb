//! Probes: what a side's code produces on fixed inputs. They run in the grading
//! worker process (student code never runs in the grader); [`super::grade`]
//! compares the records.

use super::app::Window;
use super::cases::{
    back_projection, exit_cases, exit_pixels, fresnel_cases, march_buffer, march_cases,
    march_projection, mix_cases, one_cases, refract_cases, BACK_CENTRE, BACK_SIZE, IMAGE_SIZE,
    MAIN_VIEWPORT, MARCH_BUFFER,
};
#[cfg(feature = "truth")]
use super::expect;
use super::render::{self};
use super::{grade, Refraction, Tasks};
use crate::core::framebuffer::{bind_window, target_state};
use crate::core::{Framebuffer, GpuMesh, Texture2d};
use crate::envmap::sky::at_pixels;
use crate::envmap::window::SceneWindow;
use crate::grading::table::{task_probe, texels3, Tested, Texels};
use crate::grading::{catch, Failure, Record};
use crate::lab::{test, Probe, Run, Side, Verdict};
use glam::{Mat4, Vec3, Vec4};
use glow::HasContext;

/// The GLSL probe of `task` (its number `which` in `probe.frag`) over three
/// input tables; with `back`, over the march's back-face buffer.
fn glsl_probe(r: &Run, task: &str, which: i32, t: [Texels; 3], n: usize, back: bool) -> Tested {
    let buffer = if back {
        let gl = r.gl()?;
        let tex = Texture2d::from_rgba32f(gl, MARCH_BUFFER, MARCH_BUFFER, &march_buffer())?;
        tex.set_nearest();
        Some(tex)
    } else {
        None
    };
    task_probe(r, "refraction/probe.frag", (task, which), t, n, |p| {
        p.set_mat4("u_projection", march_projection());
        p.set_vec4("u_rect", Vec4::new(0.0, 0.0, 1.0, 1.0));
        if let Some(t) = &buffer {
            t.bind(3);
        }
        p.set_i32("u_back", 3);
    })
}

fn triples(cases: &[(Vec3, Vec3, f32)]) -> [Vec<f32>; 3] {
    [
        texels3(cases.iter().map(|c| c.0)),
        texels3(cases.iter().map(|c| c.1)),
        texels3(cases.iter().map(|c| Vec3::new(c.2, 0.0, 0.0))),
    ]
}

/// [`triples`] of three vectors a case.
fn vectors(cases: &[(Vec3, Vec3, Vec3)]) -> [Vec<f32>; 3] {
    [
        texels3(cases.iter().map(|c| c.0)),
        texels3(cases.iter().map(|c| c.1)),
        texels3(cases.iter().map(|c| c.2)),
    ]
}

/// Every probe of the lab, in grading order.
pub fn all<'a>(lab: &'a Refraction<'a>) -> Vec<Probe<'a>> {
    let tasks = &lab.tasks;
    let environment = lab.environment;
    let mut v = vec![
        Probe::cpu("refract", &["refract"])
            .tests(grade::REFRACT_TESTS)
            .run(|r| {
                let side = r.code(tasks);
                let got = catch(|| {
                    refract_cases()
                        .into_iter()
                        .flat_map(|(v, n, i)| match side.refract(v, n, i) {
                            Some(t) => [t.x, t.y, t.z, 1.0],
                            None => [0.0; 4],
                        })
                        .collect::<Vec<f32>>()
                })?;
                Ok(r.record().with("t", got))
            })
            .expects("k2", truth!(expect::radicands))
            .expects("t", truth!(|| expect::bec(false)))
            .expects("inverted", truth!(|| expect::bec(true)))
            .expects("same_medium", truth!(expect::same_medium))
            .verdicts(|c| grade::refract(c.reference, c.student))
            .same_length(&["t"]),
        Probe::gl("bec_refract", &["bec_refract"])
            .test("refract.glsl_formula", 1.0)
            .test("refract.glsl_builtin", 1.0)
            .run(|r| {
                let cases = refract_cases();
                let tables = triples(&cases);
                let mut rec = r.record();
                rec.put(
                    "t",
                    glsl_probe(r, "bec_refract", 0, tables.clone(), cases.len(), false)?,
                );
                rec.put(
                    "builtin",
                    glsl_probe(r, "bec_refract", 1, tables, cases.len(), false)?,
                );
                Ok(rec)
            })
            .expects("k2", truth!(expect::radicands))
            .expects("t", truth!(|| expect::bec(false)))
            .expects("same_medium", truth!(expect::same_medium))
            .verdicts(|c| grade::bec_glsl(c.reference, c.student)),
        Probe::gl("transmitted", &["transmitted"])
            .test("transmitted.refraction", 1.0)
            .test("transmitted.total_internal", 2.0)
            .run(|r| {
                let cases = refract_cases();
                let tables = triples(&cases);
                Ok(r.record().with(
                    "t",
                    glsl_probe(r, "transmitted", 2, tables, cases.len(), false)?,
                ))
            })
            .expects("k2", truth!(expect::radicands))
            .expects("t", truth!(|| expect::bec(false)))
            .expects("mirror", truth!(expect::mirror))
            .verdicts(|c| grade::transmitted(c.reference, c.student)),
        fresnel_probe(
            tasks,
            "schlick",
            [
                test("fresnel.schlick", 1.0),
                test("fresnel.schlick_inside", 1.0),
            ],
        ),
        fresnel_probe(
            tasks,
            "fresnel",
            [
                test("fresnel.exact", 1.0),
                test("fresnel.exact_inside", 1.0),
            ],
        ),
        Probe::gl("fresnel_mix", &["fresnel_mix"])
            .test("fresnel.mix", 1.0)
            .values("c", |r| {
                let cases = mix_cases();
                glsl_probe(r, "fresnel_mix", 3, vectors(&cases), cases.len(), false)
            })
            .expects("c", truth!(expect::mix))
            .check(|c| grade::fresnel_mix(c.reference, c.student))
            .same_length(&["c"]),
        Probe::gl("one_interface", &["one_interface"])
            .test("one_interface.direction", 2.0)
            .test("one_interface.facing", 1.0)
            .run(|r| {
                let cases = one_cases();
                let tables = triples(&cases);
                Ok(r.record().with(
                    "t",
                    glsl_probe(r, "one_interface", 4, tables, cases.len(), false)?,
                ))
            })
            .expects("t", truth!(|| expect::one_interface(None)))
            .expects("ior", truth!(|| expect::one_interface(Some("ior"))))
            .expects("towards", truth!(|| expect::one_interface(Some("towards"))))
            .expects(
                "towards_flipped",
                truth!(|| { expect::one_interface(Some("towards_flipped")) }),
            )
            .verdicts(|c| grade::one_interface(c.reference, c.student)),
        Probe::gl("back_faces", &["draw_back_faces"])
            .tests(grade::BACK_TESTS)
            .run(move |r| back_probe(r, &r.code(tasks)))
            .expects("back", truth!(expect::back_faces))
            .verdicts(|c| {
                let state = truth!(check | c: &crate::lab::Check | {
                    super::back_check::back_state(c.reference, c.student)
                });
                [grade::back_contents(c.reference, c.student), state(c)].concat()
            })
            .by_digest(&["during", "after"], grade::back_pieces),
        Probe::gl("march", &["march"])
            .test("march.linear", 2.0)
            .test("march.refined", 2.0)
            .run(|r| {
                let cases = march_cases();
                Ok(r.record().with(
                    "ab",
                    glsl_probe(r, "march", 5, vectors(&cases), cases.len(), true)?,
                ))
            })
            .expects("ab", truth!(expect::march))
            .verdicts(|c| grade::march(c.reference, c.student)),
        Probe::gl("exit_direction", &["exit_direction"])
            .test("exit.refraction", 2.0)
            .test("exit.total_internal", 1.0)
            .run(|r| {
                let cases = exit_cases();
                let tables = triples(&cases);
                Ok(r.record().with(
                    "t",
                    glsl_probe(r, "exit_direction", 6, tables, cases.len(), false)?,
                ))
            })
            .expects("exits", truth!(expect::exits))
            .verdicts(|c| grade::exit_direction(c.reference, c.student)),
    ];
    for s in render::GRADED {
        let scene = render::scene(s).expect("graded scenes exist");
        let exits = Some(test(&format!("scene.truth.{s}"), 1.0));
        v.push(Probe::scene(
            s,
            scene.variant.tasks(),
            exits,
            move |r| scene_probe(r, Window(environment), &r.code(tasks), s),
            move |c| grade::scene(c, s),
        ));
    }
    v
}

/// Task 3a or 3b (`task`) on [`fresnel_cases`]: entering, then leaving a denser medium.
fn fresnel_probe<'a>(
    tasks: &'a crate::lab::Sides<'a, dyn Tasks + 'a>,
    task: &'static str,
    tests: [(String, f64); 2],
) -> Probe<'a> {
    let names = tests.clone().map(|t| t.0);
    Probe::cpu(task, &[task])
        .tests(tests.to_vec())
        .run(move |r| {
            let side = r.code(tasks);
            let got = catch(|| {
                fresnel_cases()
                    .into_iter()
                    .map(|(c, n1, n2)| match task {
                        "schlick" => side.schlick(c, n1, n2),
                        _ => side.fresnel(c, n1, n2),
                    })
                    .collect::<Vec<f32>>()
            })?;
            Ok(r.record().with("f", got))
        })
        .expects("f", truth!(move || expect::fresnel(task == "schlick")))
        .expects("past_critical", truth!(expect::past_critical))
        .verdicts(move |c| {
            let [entering, leaving] = grade::fresnel(c.reference, c.student, task == "schlick");
            vec![
                Verdict::of(&names[0], entering),
                Verdict::of(&names[1], leaving),
            ]
        })
        .same_length(&["f"])
}

/// Task 5a from a hostile state (garbage clear values, `GL_GREATER`, culling
/// of back faces on, a target prefilled with ones and a depth of 0): the state
/// its `draw` sees, the target's texels, the state after.
fn back_probe(r: &Run, tasks: &dyn Tasks) -> Result<Record, Failure> {
    let gl = r.gl()?;
    let (w, h) = BACK_SIZE;
    let fb = Framebuffer::new(gl, w, h, true)?;
    let target = render::as_target(&fb);
    // The back faces' pass of the scaffold: no task of the student's in it.
    let shaders = ("refraction/object.vert", "refraction/back.frag");
    let program = crate::assets::program(gl, shaders, &[], &crate::assets::shader_dir())?;
    let sphere = GpuMesh::new(gl, &crate::geometry::uv_sphere(64, 32))?;
    let state = || -> Vec<f32> {
        // SAFETY: queries on the current context.
        unsafe {
            let mut v = target_state(gl).to_vec();
            v.extend([
                f32::from(u8::from(gl.is_enabled(glow::CULL_FACE))),
                gl.get_parameter_i32(glow::CULL_FACE_MODE) as f32,
                gl.get_parameter_i32(glow::FRONT_FACE) as f32,
                f32::from(u8::from(gl.is_enabled(glow::DEPTH_TEST))),
                gl.get_parameter_i32(glow::DEPTH_FUNC) as f32,
                f32::from(u8::from(gl.get_parameter_bool(glow::DEPTH_WRITEMASK))),
            ]);
            v
        }
    };
    // SAFETY: plain state on the current context and the probe's own target.
    unsafe {
        fb.bind();
        gl.clear_color(1.0, 1.0, 1.0, 1.0);
        gl.clear_depth_f32(0.0);
        gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        gl.clear_color(0.3, 0.6, 0.9, 0.5);
        gl.clear_depth_f32(0.25);
        bind_window(gl, MAIN_VIEWPORT);
        gl.disable(glow::DEPTH_TEST);
        gl.depth_func(glow::GREATER);
        gl.depth_mask(false);
        gl.enable(glow::CULL_FACE);
        gl.cull_face(glow::BACK);
        // GL's winding, which the scaffold's passes take (an earlier run may
        // have left another).
        gl.front_face(glow::CCW);
    }
    let mut during: Vec<f32> = vec![];
    let mut draws = 0;
    let mut draw = || {
        if draws == 0 {
            during = state();
        }
        draws += 1;
        program.bind();
        program.set_mat4("u_model_view", Mat4::from_translation(BACK_CENTRE));
        program.set_mat4("u_projection", back_projection());
        sphere.draw();
    };
    catch(|| tasks.draw_back_faces(gl, &target, MAIN_VIEWPORT, &mut draw))?;
    let mut after = state();
    let fbo = target.fbo.0.get() as f32;
    let mut rec = r.record();
    during.push(draws as f32);
    after.push(draws as f32);
    rec.put("during", during);
    rec.put("after", after);
    rec.put("target_fbo", vec![fbo]);
    // SAFETY: reads of the probe's own target.
    unsafe { gl.bind_framebuffer(glow::READ_FRAMEBUFFER, Some(fb.fbo)) };
    let px = fb.read_rgba32f();
    // The hostile clear values and state given back, whatever the task left.
    // SAFETY: plain state on the current context.
    unsafe {
        gl.bind_framebuffer(glow::FRAMEBUFFER, None);
        gl.clear_color(0.0, 0.0, 0.0, 0.0);
        gl.clear_depth_f32(1.0);
        gl.depth_mask(true);
        gl.disable(glow::CULL_FACE);
        gl.cull_face(glow::BACK);
        gl.front_face(glow::CCW);
        gl.depth_func(glow::LESS);
    }
    rec.put("texels", px);
    Ok(rec)
}

/// Scene `name` rendered strictly with `tasks`' code and the running side's
/// GLSL: the picture, and the exit directions of [`exit_pixels`].
fn scene_probe(r: &Run, window: Window, tasks: &dyn Tasks, name: &str) -> Result<Record, Failure> {
    let (scene, prepared) = window.probe_scene(r, tasks, render::scene, name)?;
    let gl = r.gl()?;
    let frame = prepared.render(gl, &scene.camera, IMAGE_SIZE, true)?;
    // Written to on the trusted side alone.
    #[cfg_attr(not(feature = "truth"), allow(unused_mut))]
    let mut rec = frame.picture.record(r)?;
    // The check reads the ray-traced paths from the reference's record only.
    #[cfg(feature = "truth")]
    if r.side == Side::Solution {
        let traces = expect::traces(name)
            .ok_or_else(|| Failure::Error(format!("no ray-traced paths of scene `{name}`")))?;
        rec.truth.insert("traces".into(), traces);
    }
    let exits = at_pixels(exit_pixels(), IMAGE_SIZE.0, |i| frame.exits[i].to_array());
    Ok(rec.with("exits", exits))
}
