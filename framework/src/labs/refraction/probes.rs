//! Probes: what a side's code produces on fixed inputs. They run in the grading
//! worker process (student code never runs in the grader); [`super::grade`]
//! compares the records.

use super::render::{self, Mode, Prepared};
use super::{grade, truth, Refraction, Tasks};
use crate::core::{Framebuffer, GpuMesh, Program, Texture2d};
use crate::grading::table::table_probe_rgba;
use crate::grading::{catch, Failure, Record};
use crate::lab::{Probe, Run, Verdict};
use crate::rng::Rng;
use glam::{DVec3, Mat4, Vec3, Vec4};
use glow::HasContext;

/// Image size of the scene probes.
pub const IMAGE_SIZE: (u32, u32) = (256, 256);
/// The scene probes record every `EXIT_STRIDE`-th pixel's exit direction, both ways.
pub const EXIT_STRIDE: u32 = 2;
/// A table probe's entries (64×64).
const TABLE: usize = 64 * 64;

/// The relative indices of the refraction cases: air to water, glass and
/// diamond, and back, and 1 (no bend).
pub const RATIOS: [f32; 7] = [1.0 / 1.33, 1.0 / 1.5, 1.0 / 2.42, 1.33, 1.5, 2.42, 1.0];

/// Task 1: `(v, n, i)`, `v` and `n` unit with `v·n >= 0`: incidence angles
/// spread over 0 to 90°, grazing ones (`v·n` of 1e-3 to 0), and for `i > 1`
/// the critical angle ± 1e-6 rad.
pub fn refract_cases() -> Vec<(Vec3, Vec3, f32)> {
    let mut rng = Rng::new(41);
    let mut v = vec![];
    let at = |rng: &mut Rng, theta: f32, i: f32| {
        let n = rng.unit();
        let side = n.any_orthonormal_vector();
        let turn = glam::Quat::from_axis_angle(n, rng.range(0.0, std::f32::consts::TAU));
        let tangent = turn * side;
        (n * theta.cos() + tangent * theta.sin(), n, i)
    };
    for k in 0..2800 {
        let i = RATIOS[k % RATIOS.len()];
        let theta = rng.range(0.0, std::f32::consts::FRAC_PI_2);
        v.push(at(&mut rng, theta, i));
    }
    for i in RATIOS {
        for c in [1e-3f32, 1e-5, 0.0] {
            v.push(at(&mut rng, c.acos(), i));
        }
        v.push((Vec3::Z, Vec3::Z, i));
        if i > 1.0 {
            let critical = (1.0 / i as f64).asin();
            for d in [-1e-6, 1e-6, -1e-4, 1e-4] {
                v.push(at(&mut rng, (critical + d) as f32, i));
            }
        }
    }
    v
}

/// The radicand `1 + (w - i)(w + i)` of a case in f64, from its f32 inputs.
pub fn radicand((v, n, i): (Vec3, Vec3, f32)) -> f64 {
    let (v, n, i) = (v.as_dvec3(), n.as_dvec3(), i as f64);
    let w = i * v.dot(n);
    1.0 + (w - i) * (w + i)
}

/// Task 3: `(cos θ, n₁, n₂)`: cosines 0 to 1, entering (`n₁ <= n₂`, water to
/// glass among them) and leaving a denser medium, past the critical angle too.
pub fn fresnel_cases() -> Vec<(f32, f32, f32)> {
    let pairs: [(f32, f32); 8] = [(1.0, 1.5), (1.0, 1.33), (1.0, 2.42), (1.33, 1.5), (1.0, 1.0), (1.5, 1.0), (2.42, 1.0), (1.5, 1.33)];
    let mut v = vec![];
    for (n1, n2) in pairs {
        for k in 0..=40 {
            let c = k as f32 / 40.0;
            // Not within 1e-3 of the critical angle, where cos θ₂ → 0 and
            // f32's square root is ill-conditioned.
            if n1 > n2 {
                let s2 = (n1 as f64 / n2 as f64).powi(2) * (1.0 - (c as f64).powi(2));
                if (s2 - 1.0).abs() < 1e-3 {
                    continue;
                }
            }
            // Grazing with no interface: Fresnel's equations are 0/0 there.
            if n1 == n2 && c == 0.0 {
                continue;
            }
            v.push((c, n1, n2));
        }
    }
    v
}

/// Task 3c: `(reflected, refracted, (cos θ, n₁, n₂))`, HDR colours to 10, `n₁ <= n₂`,
/// cosines over [0, 1] and a few just outside it.
pub fn mix_cases() -> Vec<(Vec3, Vec3, Vec3)> {
    let mut rng = Rng::new(43);
    let pairs = [(1.0f32, 1.5f32), (1.0, 1.33), (1.33, 1.5), (1.0, 2.42), (1.0, 1.0)];
    (0..TABLE)
        .map(|k| {
            let (n1, n2) = pairs[k % pairs.len()];
            let c = match k % 97 {
                0 => 0.0,
                1 => -0.2,
                2 => 1.1,
                _ => rng.f32(),
            };
            (rng.vec3(0.0, 10.0), rng.vec3(0.0, 10.0), Vec3::new(c, n1, n2))
        })
        .collect()
}

/// Task 4: `(p, n, ior)`: view-space points in front of the eye, normals of
/// lengths 0.5 to 2, a tenth of them facing away from the eye (interpolated
/// normals at a silhouette do), indices 1 to 2.42.
pub fn one_cases() -> Vec<(Vec3, Vec3, f32)> {
    let mut rng = Rng::new(44);
    let iors = [1.5f32, 1.33, 2.42, 1.0, 1.1];
    (0..TABLE)
        .map(|k| {
            let p = Vec3::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0), rng.range(-8.0, -0.5));
            let v = -p.normalize();
            let mut n = rng.unit();
            let away = k % 10 == 0;
            if (n.dot(v) < 0.0) != away {
                n = -n;
            }
            (p, n * rng.range(0.5, 2.0), iors[k % iors.len()])
        })
        .collect()
}

/// Task 5c: `(t, nb, ior)`: `t` unit, inside, going out through a back face of
/// outward normal `nb` (lengths 0.5 to 2); a tenth of the normals stored the
/// wrong way round.
pub fn exit_cases() -> Vec<(Vec3, Vec3, f32)> {
    let mut rng = Rng::new(45);
    let iors = [1.5f32, 1.33, 2.42];
    (0..TABLE)
        .map(|k| {
            let t = rng.unit();
            let mut nb = rng.unit();
            if (nb.dot(t) < 0.0) != (k % 10 == 0) {
                nb = -nb;
            }
            (t, nb * rng.range(0.5, 2.0), iors[k % iors.len()])
        })
        .collect()
}

/// The march probe's back-face buffer: the exact far side of a sphere of
/// radius 1 at view-space `(0, 0, -4)`, seen through [`march_projection`].
pub const MARCH_BUFFER: u32 = 128;
pub const MARCH_CENTRE: Vec3 = Vec3::new(0.0, 0.0, -4.0);

pub fn march_projection() -> Mat4 {
    Mat4::perspective_rh_gl(45f32.to_radians(), 1.0, 0.05, 100.0)
}

/// The view-space ray through the centre of pixel `(x, y)` of the march buffer.
fn pixel_ray(x: f32, y: f32) -> DVec3 {
    let inverse = march_projection().inverse();
    let ndc = glam::Vec2::new(x / MARCH_BUFFER as f32 * 2.0 - 1.0, y / MARCH_BUFFER as f32 * 2.0 - 1.0);
    let far = inverse * ndc.extend(1.0).extend(1.0);
    (far.truncate() / far.w).as_dvec3().normalize()
}

/// The buffer's texels: the far hit's outward normal and distance `-z`, zero where the ray misses.
pub fn march_buffer() -> Vec<f32> {
    let sphere = truth::Body::Sphere { centre: MARCH_CENTRE.as_dvec3(), radius: 1.0 };
    let mut out = vec![];
    for y in 0..MARCH_BUFFER {
        for x in 0..MARCH_BUFFER {
            let d = pixel_ray(x as f32 + 0.5, y as f32 + 0.5);
            let texel = sphere.hit(DVec3::ZERO, d).and_then(|front| {
                let back = sphere.hit(d * front.t, d)?;
                let p = d * (front.t + back.t);
                Some(back.normal.as_vec3().extend(-p.z as f32))
            });
            out.extend(texel.unwrap_or(Vec4::ZERO).to_array());
        }
    }
    out
}

/// Task 5b: `(p, t, (len, steps, refinements))`: points of the sphere's front
/// face and their refracted rays (index 1.5), marched with 4 to 64 steps and 0
/// to 8 bisections; the last entries with a march too short to leave.
pub fn march_cases() -> Vec<(Vec3, Vec3, Vec3)> {
    let mut rng = Rng::new(46);
    let sphere = truth::Body::Sphere { centre: MARCH_CENTRE.as_dvec3(), radius: 1.0 };
    let plans = [(4.0, 0.0), (8.0, 0.0), (16.0, 0.0), (4.0, 3.0), (8.0, 6.0), (16.0, 8.0), (64.0, 0.0), (64.0, 4.0)];
    let mut v = vec![];
    while v.len() < TABLE {
        let (x, y) = (rng.range(30.0, 98.0), rng.range(30.0, 98.0));
        let d = pixel_ray(x, y);
        let Some(front) = sphere.hit(DVec3::ZERO, d) else { continue };
        let p = d * front.t;
        let Some(t) = truth::bec(-d, front.normal, 1.0 / 1.5) else { continue };
        let k = v.len();
        let (steps, refinements) = plans[k % plans.len()];
        let len = if k >= TABLE - 64 { 0.01 } else { 2.0 };
        v.push((p.as_vec3(), t.normalize().as_vec3(), Vec3::new(len, steps, refinements)));
    }
    v
}

/// The GL state the back-face probe reads during and after task 5a, in this order.
pub const BACK_STATE: [&str; 10] = [
    "framebuffer",
    "viewport_x",
    "viewport_y",
    "viewport_w",
    "viewport_h",
    "cull_face",
    "cull_mode",
    "depth_test",
    "depth_func",
    "draws",
];

/// The back-face probe's target (not square, so that a viewport of the wrong
/// size shows) and the main viewport it must give back.
pub const BACK_SIZE: (u32, u32) = (64, 48);
pub const MAIN_VIEWPORT: [i32; 4] = [3, 5, 40, 30];
/// The sphere the back-face probe draws: view-space centre, radius 1.
pub const BACK_CENTRE: Vec3 = Vec3::new(0.2, -0.1, -4.0);

pub fn back_projection() -> Mat4 {
    Mat4::perspective_rh_gl(45f32.to_radians(), BACK_SIZE.0 as f32 / BACK_SIZE.1 as f32, 0.05, 100.0)
}

fn table_of(v: impl IntoIterator<Item = Vec3>) -> Vec<f32> {
    let mut t: Vec<f32> = v.into_iter().flat_map(|x| x.extend(0.0).to_array()).collect();
    t.resize(TABLE * 4, 0.0);
    t
}

/// The GLSL probe of `task` (its number in `probe.frag`) over three input tables.
fn glsl_probe(r: &Run, task: &str, which: i32, tables: [Vec<f32>; 3], count: usize, back: bool) -> Result<Vec<f32>, Failure> {
    let gl = r.gl()?;
    let buffer = if back {
        let tex = Texture2d::from_rgba32f(gl, MARCH_BUFFER, MARCH_BUFFER, &march_buffer())?;
        tex.set_nearest();
        Some(tex)
    } else {
        None
    };
    let needs: &[&str] = &[task];
    let [a, b, c] = tables;
    let out = table_probe_rgba(
        gl,
        r.glsl,
        "refraction/probe.frag",
        task,
        Some(needs),
        &[("u_a", a), ("u_b", b), ("u_c", c)],
        |p: &Program| {
            p.set_i32("u_task", which);
            p.set_mat4("u_projection", march_projection());
            p.set_vec4("u_rect", Vec4::new(0.0, 0.0, 1.0, 1.0));
            if let Some(t) = &buffer {
                t.bind(3);
            }
            p.set_i32("u_back", 3);
        },
    )?;
    Ok(out.into_iter().take(count * 4).collect())
}

fn triples(cases: &[(Vec3, Vec3, f32)]) -> [Vec<f32>; 3] {
    [
        table_of(cases.iter().map(|c| c.0)),
        table_of(cases.iter().map(|c| c.1)),
        table_of(cases.iter().map(|c| Vec3::new(c.2, 0.0, 0.0))),
    ]
}

/// [`triples`] of three vectors a case.
fn vectors(cases: &[(Vec3, Vec3, Vec3)]) -> [Vec<f32>; 3] {
    [
        table_of(cases.iter().map(|c| c.0)),
        table_of(cases.iter().map(|c| c.1)),
        table_of(cases.iter().map(|c| c.2)),
    ]
}

/// Every probe of the lab, in grading order.
pub fn all<'a>(lab: &'a Refraction<'a>) -> Vec<Probe<'a>> {
    let tasks = &lab.tasks;
    let environment = lab.environment;
    let test = |name: &str, points: f64| (name.to_string(), points);
    let named = |names: &[(&str, f64)]| names.iter().map(|(n, p)| test(n, *p)).collect::<Vec<_>>();
    let mut v = vec![
        Probe::new(
            "refract",
            false,
            &["refract"],
            named(&grade::REFRACT_TESTS),
            |r| {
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
                let mut rec = r.record();
                rec.put("t", got);
                Ok(rec)
            },
            |c| grade::refract(c.student),
        )
        .same_length(&["t"]),
        Probe::new(
            "bec_refract",
            true,
            &["bec_refract"],
            vec![test("refract.glsl_formula", 1.0), test("refract.glsl_builtin", 1.0)],
            |r| {
                let cases = refract_cases();
                let tables = triples(&cases);
                let mut rec = r.record();
                rec.put("t", glsl_probe(r, "bec_refract", 0, tables.clone(), cases.len(), false)?);
                rec.put("builtin", glsl_probe(r, "bec_refract", 1, tables, cases.len(), false)?);
                Ok(rec)
            },
            |c| grade::bec_glsl(c.student),
        ),
        Probe::new(
            "transmitted",
            true,
            &["transmitted"],
            vec![test("transmitted.refraction", 1.0), test("transmitted.total_internal", 2.0)],
            |r| {
                let cases = refract_cases();
                let tables = triples(&cases);
                let mut rec = r.record();
                rec.put("t", glsl_probe(r, "transmitted", 2, tables, cases.len(), false)?);
                Ok(rec)
            },
            |c| grade::transmitted(c.student),
        ),
        fresnel_probe(tasks, "schlick", [test("fresnel.schlick", 1.0), test("fresnel.schlick_inside", 1.0)]),
        fresnel_probe(tasks, "fresnel", [test("fresnel.exact", 1.0), test("fresnel.exact_inside", 1.0)]),
        Probe::values(
            "fresnel_mix",
            true,
            &["fresnel_mix"],
            test("fresnel.mix", 1.0),
            "c",
            |r| {
                let cases = mix_cases();
                glsl_probe(
                    r,
                    "fresnel_mix",
                    3,
                    vectors(&cases),
                    cases.len(),
                    false,
                )
            },
            |c| grade::fresnel_mix(c.student),
        )
        .same_length(&["c"]),
        Probe::new(
            "one_interface",
            true,
            &["one_interface"],
            vec![test("one_interface.direction", 2.0), test("one_interface.facing", 1.0)],
            |r| {
                let cases = one_cases();
                let tables = triples(&cases);
                let mut rec = r.record();
                rec.put("t", glsl_probe(r, "one_interface", 4, tables, cases.len(), false)?);
                Ok(rec)
            },
            |c| grade::one_interface(c.student),
        ),
        Probe::new(
            "back_faces",
            true,
            &["draw_back_faces"],
            named(&grade::BACK_TESTS),
            move |r| back_probe(r, &r.code(tasks)),
            |c| grade::back_faces(c.student),
        ),
        Probe::new(
            "march",
            true,
            &["march"],
            vec![test("march.linear", 2.0), test("march.refined", 2.0)],
            |r| {
                let cases = march_cases();
                let mut rec = r.record();
                rec.put(
                    "ab",
                    glsl_probe(
                        r,
                        "march",
                        5,
                        vectors(&cases),
                    cases.len(),
                        true,
                    )?,
                );
                Ok(rec)
            },
            |c| grade::march(c.student),
        ),
        Probe::new(
            "exit_direction",
            true,
            &["exit_direction"],
            vec![test("exit.refraction", 2.0), test("exit.total_internal", 1.0)],
            |r| {
                let cases = exit_cases();
                let tables = triples(&cases);
                let mut rec = r.record();
                rec.put("t", glsl_probe(r, "exit_direction", 6, tables, cases.len(), false)?);
                Ok(rec)
            },
            |c| grade::exit_direction(c.student),
        ),
    ];
    for s in render::GRADED {
        let scene = render::scene(s).expect("graded scenes exist");
        v.push(Probe::new(
            format!("scene.{s}"),
            true,
            scene.variant.tasks(),
            vec![test(&format!("scene.end_to_end.{s}"), 1.0), test(&format!("scene.truth.{s}"), 1.0)],
            move |r| scene_probe(r, &r.code(tasks), environment, s),
            move |c| {
                let (image, directions) = grade::scene(c, s);
                vec![
                    Verdict::of(format!("scene.end_to_end.{s}"), image),
                    Verdict::of(format!("scene.truth.{s}"), directions),
                ]
            },
        ));
    }
    v
}

/// Task 3a or 3b (`task`) on [`fresnel_cases`]: entering, then leaving a denser medium.
fn fresnel_probe<'a>(tasks: &'a crate::lab::Sides<'a, dyn Tasks + 'a>, task: &'static str, tests: [(String, f64); 2]) -> Probe<'a> {
    let names = tests.clone().map(|t| t.0);
    Probe::new(
        task,
        false,
        &[task],
        tests.to_vec(),
        move |r| {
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
            let mut rec = r.record();
            rec.put("f", got);
            Ok(rec)
        },
        move |c| {
            let [entering, leaving] = grade::fresnel(c.student, task == "schlick");
            vec![Verdict::of(&names[0], entering), Verdict::of(&names[1], leaving)]
        },
    )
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
    let dir = crate::assets::shader_dir();
    let program = Program::new(
        gl,
        &crate::core::shader::ShaderSpec {
            stages: &[
                (glow::VERTEX_SHADER, dir.join("refraction/object.vert")),
                (glow::FRAGMENT_SHADER, dir.join("refraction/back.frag")),
            ],
            defines: &[],
            search: std::slice::from_ref(&dir),
        },
    )
    .map_err(|e| Failure::Shader(e.0))?;
    let sphere = GpuMesh::new(gl, &crate::geometry::uv_sphere(64, 32))?;
    let state = || -> Vec<f32> {
        // SAFETY: queries on the current context.
        unsafe {
            let mut vp = [0; 4];
            gl.get_parameter_i32_slice(glow::VIEWPORT, &mut vp);
            vec![
                gl.get_parameter_i32(glow::DRAW_FRAMEBUFFER_BINDING) as f32,
                vp[0] as f32,
                vp[1] as f32,
                vp[2] as f32,
                vp[3] as f32,
                f32::from(u8::from(gl.is_enabled(glow::CULL_FACE))),
                gl.get_parameter_i32(glow::CULL_FACE_MODE) as f32,
                f32::from(u8::from(gl.is_enabled(glow::DEPTH_TEST))),
                gl.get_parameter_i32(glow::DEPTH_FUNC) as f32,
            ]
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
        gl.bind_framebuffer(glow::FRAMEBUFFER, None);
        let [x, y, vw, vh] = MAIN_VIEWPORT;
        gl.viewport(x, y, vw, vh);
        gl.disable(glow::DEPTH_TEST);
        gl.depth_func(glow::GREATER);
        gl.enable(glow::CULL_FACE);
        gl.cull_face(glow::BACK);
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
        gl.depth_func(glow::LESS);
    }
    rec.put("texels", px);
    Ok(rec)
}

/// The pixels of the exit record: every [`EXIT_STRIDE`]-th, both ways, GL's order.
pub fn exit_pixels() -> impl Iterator<Item = (u32, u32)> {
    crate::compare::grid(IMAGE_SIZE, EXIT_STRIDE)
}

/// Scene `name` rendered strictly with `tasks`' code and the running side's
/// GLSL: the picture, and the exit directions of [`exit_pixels`].
fn scene_probe(r: &Run, tasks: &dyn Tasks, environment: &dyn crate::labs::environment_mapping::Tasks, name: &str) -> Result<Record, Failure> {
    let scene = render::scene(name).ok_or_else(|| Failure::Error(format!("no scene `{name}`")))?;
    let gl = r.gl()?;
    let prepared = Prepared::new(gl, tasks, environment, r.glsl, &scene, Mode::Probe)?;
    let frame = prepared.render(gl, &scene.camera, IMAGE_SIZE, true)?;
    let mut rec = r.record();
    rec.put_image(r.dir, "image", frame.image)?;
    rec.put("nan_pixels", vec![frame.nan_pixels as f32]);
    let w = IMAGE_SIZE.0;
    rec.put(
        "exits",
        exit_pixels()
            .flat_map(|(x, y)| frame.exits[(y * w + x) as usize].to_array())
            .collect(),
    );
    Ok(rec)
}
