//! Probes: what a side's code produces on fixed inputs. They run in the grading
//! worker process (student code never runs in the grader); [`super::grade`]
//! compares the records.

use super::app::Window;
use super::cases::{
    converge_cases, estimator_cases, fis_cases, ggx_cases, hammersley_cases, level_cases,
    lobe_cases, lookup_cases, phong_cases, radical_cases, refraction_cases, truth_pixels,
    IMAGE_SIZE, LOOKUP_LEVELS, PASS_LEVELS, PASS_SIZE, TABLE,
};
#[cfg(feature = "truth")]
use super::expect;
use super::render::{self};
use super::{grade, GlossyReflections, PrefilterTarget, Tasks};
use crate::core::framebuffer::{target_state, Attached};
use crate::core::owned;
use crate::envmap::sky::at_pixels;
use crate::envmap::sky::Drawn;
use crate::envmap::window::SceneWindow;
use crate::grading::table::{task_probe, texels, Tested, Texels};
use crate::grading::{catch, Failure, Record};
use crate::lab::{Probe, Run, Side, Verdict};
use glam::{Vec3, Vec4};
use glow::HasContext;

/// The GLSL probe of `task` (its number `which` in `probe.frag`) over three
/// input tables; task 3 reads a cube map of [`levels_cube`].
fn glsl_probe(r: &Run, task: &str, which: i32, tables: [Texels; 3], count: usize) -> Tested {
    let gl = r.gl()?;
    let cube = if which == 3 {
        Some(levels_cube(gl)?)
    } else {
        None
    };
    let frag = "glossy_reflections/probe.frag";
    task_probe(r, frag, (task, which), tables, count, |p| {
        p.set_i32("u_levels", 3);
        // SAFETY: the probe's own texture, on unit 3 after the inputs'.
        unsafe {
            gl.active_texture(glow::TEXTURE3);
            gl.bind_texture(glow::TEXTURE_CUBE_MAP, cube.as_ref().map(|c| c.raw));
            gl.active_texture(glow::TEXTURE0);
        }
    })
}

/// [`LOOKUP_LEVELS`] levels, trilinear, seamless: red and blue say the level
/// (10 k + 5), green the face (its index), so that the direction read shows.
fn levels_cube(gl: &crate::Context) -> Result<owned::Texture, Failure> {
    let cube =
        super::render::cube_levels(gl, 16, LOOKUP_LEVELS, glow::RGBA32F, |level, face, side| {
            let value = 10.0 * level as f32 + 5.0;
            Some(
                (0..side * side)
                    .flat_map(|_| [value, face as f32, value, 1.0])
                    .collect(),
            )
        })?;
    super::render::trilinear(gl);
    // SAFETY: plain state on the current context.
    unsafe {
        gl.enable(glow::TEXTURE_CUBE_MAP_SEAMLESS);
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, None);
        Ok(cube)
    }
}

fn v4(v: Vec3) -> Vec4 {
    v.extend(0.0)
}

/// The tables of `(n, v, settings)` cases.
fn estimator_tables(cases: &[(Vec3, Vec3, Vec4)]) -> [Vec<f32>; 3] {
    [
        texels(cases.iter().map(|c| v4(c.0))),
        texels(cases.iter().map(|c| v4(c.1))),
        texels(cases.iter().map(|c| c.2)),
    ]
}

/// The check of a probe, the reference's outcome first.
type CheckFn = fn(&crate::grading::Outcome, &crate::grading::Outcome) -> Vec<Verdict>;

/// A record's key and its values from one side's tasks.
type Values = (&'static str, fn(&dyn Tasks) -> Vec<f32>);

/// A Rust probe of one record `key`, from each case's `f32`s, checked against
/// the answers `expect` records under the same key.
fn rust_probe<'a>(
    name: &'static str,
    tests: &[(&str, f64)],
    tasks: &'a crate::lab::Sides<'a, dyn Tasks + 'a>,
    (key, values): Values,
    expect: fn() -> Vec<f64>,
    check: CheckFn,
) -> Probe<'a> {
    Probe::cpu(name, &[name])
        .tests(tests)
        .run(move |r| {
            let side = r.code(tasks);
            let got = catch(|| values(&side))?;
            Ok(r.record().with(key, got))
        })
        .expects(key, expect)
        .verdicts(move |c| check(c.reference, c.student))
}

/// Every probe of the lab, in grading order.
pub fn all<'a>(lab: &'a GlossyReflections<'a>) -> Vec<Probe<'a>> {
    let tasks = &lab.tasks;
    let environment = lab.environment;
    let mut v = vec![
        rust_probe(
            "radical_inverse",
            &grade::RADICAL_TESTS,
            tasks,
            ("x", |t| {
                radical_cases()
                    .into_iter()
                    .map(|i| t.radical_inverse(i))
                    .collect()
            }),
            truth!(expect::radical_inverse),
            grade::radical_inverse,
        ),
        rust_probe(
            "phong_lobe",
            &grade::PHONG_TESTS,
            tasks,
            ("l", |t| {
                phong_cases()
                    .into_iter()
                    .flat_map(|(u, s)| {
                        let (l, pdf) = t.phong_lobe(u, s);
                        [l.x, l.y, l.z, pdf]
                    })
                    .collect()
            }),
            truth!(expect::phong),
            grade::phong,
        ),
        rust_probe(
            "ggx_lobe",
            &grade::GGX_TESTS,
            tasks,
            ("l", |t| {
                ggx_cases()
                    .into_iter()
                    .flat_map(|(u, a, view)| {
                        let (l, pdf) = t.ggx_lobe(u, a, view);
                        [l.x, l.y, l.z, pdf]
                    })
                    .collect()
            }),
            truth!(expect::ggx),
            grade::ggx,
        ),
        rust_probe(
            "roughness_of_level",
            &grade::LEVEL_TESTS,
            tasks,
            ("roughness", |t| {
                level_cases()
                    .into_iter()
                    .map(|(k, n)| t.roughness_of_level(k, n))
                    .collect()
            }),
            truth!(expect::roughness_of_level),
            grade::roughness_of_level,
        ),
        Probe::gl("prefilter_passes", &["prefilter_passes"])
            .tests(grade::PASS_TESTS)
            .run(move |r| passes_probe(r, &r.code(tasks)))
            .verdicts(truth!(check |c: &crate::lab::Check| {
                super::passes_check::passes(c.reference, c.student)
            }))
            .by_digest(&["draws", "after", "texels"], grade::passes_pieces),
        Probe::gl("hammersley", &["hammersley"])
            .tests(grade::HAMMERSLEY_TESTS)
            .run(|r| {
                let cases = hammersley_cases();
                let a = texels(
                    cases
                        .iter()
                        .map(|(i, n)| Vec4::new(*i as f32, *n as f32, 0.0, 0.0)),
                );
                let mut rec = r.record();
                rec.put(
                    "u",
                    glsl_probe(
                        r,
                        "hammersley",
                        0,
                        [a, vec![0.0; TABLE * 4], vec![0.0; TABLE * 4]],
                        cases.len(),
                    )?,
                );
                Ok(rec)
            })
            .expects("u", truth!(expect::hammersley))
            .verdicts(|c| grade::hammersley(c.reference, c.student)),
        Probe::gl("lobe_sample", &["lobe_sample"])
            .tests(grade::LOBE_TESTS)
            .run(|r| {
                let cases = lobe_cases();
                let tables = [
                    texels(cases.iter().map(|c| c.0)),
                    texels(cases.iter().map(|c| v4(c.1))),
                    texels(cases.iter().map(|c| v4(c.2))),
                ];
                Ok(r.record()
                    .with("l", glsl_probe(r, "lobe_sample", 1, tables, cases.len())?))
            })
            .expects("l", truth!(expect::lobe_sample))
            .verdicts(|c| grade::lobe_sample(c.reference, c.student)),
        Probe::gl("sample_lobe", &["sample_lobe"])
            .tests(grade::ESTIMATOR_TESTS)
            .run(|r| {
                let mut rec = r.record();
                let cases = estimator_cases(false);
                rec.put(
                    "c",
                    glsl_probe(r, "sample_lobe", 2, estimator_tables(&cases), cases.len())?,
                );
                let cases = converge_cases();
                rec.put(
                    "converged",
                    glsl_probe(r, "sample_lobe", 2, estimator_tables(&cases), cases.len())?,
                );
                Ok(rec)
            })
            .expects("c", truth!(|| expect::estimates(false)))
            .expects("converged", truth!(expect::converged))
            .verdicts(|c| grade::estimator(c.reference, c.student)),
        Probe::gl("glossy_lookup", &["glossy_lookup"])
            .tests(grade::LOOKUP_TESTS)
            .run(|r| {
                let cases = lookup_cases();
                let tables = [
                    texels(cases.iter().map(|c| v4(c.0))),
                    texels(cases.iter().map(|c| c.1.extend(0.0).extend(0.0))),
                    vec![0.0; TABLE * 4],
                ];
                Ok(r.record()
                    .with("c", glsl_probe(r, "glossy_lookup", 3, tables, cases.len())?))
            })
            .expects("c", truth!(expect::lookup))
            .verdicts(|c| grade::lookup(c.reference, c.student)),
        Probe::gl("fis_lod", &["fis_lod"])
            .tests(grade::FIS_TESTS)
            .run(|r| {
                let cases = fis_cases();
                let tables = [
                    texels(cases.iter().map(|c| v4(*c))),
                    vec![0.0; TABLE * 4],
                    vec![0.0; TABLE * 4],
                ];
                Ok(r.record()
                    .with("lod", glsl_probe(r, "fis_lod", 4, tables, cases.len())?))
            })
            .expects("lod", truth!(expect::fis_lod))
            .verdicts(|c| grade::fis_lod(c.reference, c.student)),
        Probe::gl("fis_estimator", &["sample_lobe", "fis_lod"])
            .tests(grade::FIS_ESTIMATOR_TESTS)
            .run(|r| {
                let cases = estimator_cases(true);
                Ok(r.record().with(
                    "c",
                    glsl_probe(r, "sample_lobe", 2, estimator_tables(&cases), cases.len())?,
                ))
            })
            .expects("c", truth!(|| expect::estimates(true)))
            .verdicts(|c| grade::fis_estimator(c.reference, c.student)),
        Probe::gl("glossy_refraction", &["glossy_refraction"])
            .tests(grade::REFRACTION_TESTS)
            .run(|r| {
                let cases = refraction_cases();
                let tables = [
                    texels(cases.iter().map(|c| v4(c.0))),
                    texels(cases.iter().map(|c| v4(c.1))),
                    texels(cases.iter().map(|c| c.2.extend(0.0).extend(0.0))),
                ];
                Ok(r.record().with(
                    "t",
                    glsl_probe(r, "glossy_refraction", 5, tables, cases.len())?,
                ))
            })
            .expects("t", truth!(expect::refraction))
            .verdicts(|c| grade::refraction(c.reference, c.student)),
    ];
    for s in render::GRADED {
        let needs = render::scene(s).expect("graded scenes exist").tasks();
        // Against the prefiltered truth: twice the picture's points.
        let truth = Some((format!("scene.truth.{s}"), 2.0));
        let run = move |r: &Run| scene_probe(r, Window(environment), &r.code(tasks), s);
        v.push(Probe::scene(s, &needs, truth, run, move |c| {
            grade::scene(c, s)
        }));
    }
    v
}

pub const MAIN_VIEWPORT: [i32; 4] = [3, 5, 40, 30];

/// Task 3b from a hostile state (another framebuffer bound, a viewport of
/// another size): the state at each draw, each draw's texels (the draw clears
/// its attachment to `(face + 1, level + 1, 7)`), the state after.
fn passes_probe(r: &Run, tasks: &dyn Tasks) -> Result<Record, Failure> {
    let gl = r.gl()?;
    let owners = (
        super::render::cube_levels(gl, PASS_SIZE, PASS_LEVELS, glow::RGBA32F, |_, _, side| {
            Some(vec![0.0; (side * side * 4) as usize])
        })?,
        owned::Framebuffer::new(gl)?,
        owned::Framebuffer::new(gl)?,
    );
    let (cube, fbo, decoy) = (owners.0.raw, owners.1.raw, owners.2.raw);
    // SAFETY: plain state on the current context.
    unsafe {
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, None);
        gl.bind_framebuffer(glow::FRAMEBUFFER, Some(decoy));
        gl.viewport(1, 2, 7, 9);
    }
    let target = PrefilterTarget {
        fbo,
        cube,
        size: PASS_SIZE,
        levels: PASS_LEVELS,
    };
    let mut states: Vec<f32> = vec![];
    let mut draw = |face: usize, level: u32| {
        // SAFETY: queries and a clear on the current context.
        unsafe {
            let [bound, x, y, w, h] = target_state(gl);
            let at = Attached::read(gl, glow::COLOR_ATTACHMENT0);
            states.extend([
                face as f32,
                level as f32,
                bound,
                at.kind as f32,
                f32::from(u8::from(at.is_texture() && at.name == cube.0.get())),
                at.face as f32,
                at.level as f32,
                x,
                y,
                w,
                h,
            ]);
            while gl.get_error() != glow::NO_ERROR {}
            gl.clear_color(face as f32 + 1.0, level as f32 + 1.0, 7.0, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT);
            gl.clear_color(0.0, 0.0, 0.0, 0.0);
        }
    };
    let done = catch(|| tasks.prefilter_passes(gl, &target, &mut draw, MAIN_VIEWPORT));
    let after = target_state(gl).to_vec();
    let texels = render::read_levels(gl, cube, PASS_SIZE, PASS_LEVELS);
    // SAFETY: plain state on the current context.
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
    drop(owners);
    done?;
    let mut rec = r.record();
    rec.put("draws", states);
    rec.put("after", after);
    rec.put("target_fbo", vec![fbo.0.get() as f32]);
    rec.put("texels", texels.concat());
    Ok(rec)
}

/// Scene `name` rendered strictly with `tasks`' code and the running side's
/// GLSL: the picture, the prefiltered map's levels where it has one, and the
/// linear values of [`truth_pixels`].
fn scene_probe(r: &Run, window: Window, tasks: &dyn Tasks, name: &str) -> Result<Record, Failure> {
    let (scene, prepared) = window.probe_scene(r, tasks, render::scene, name)?;
    let gl = r.gl()?;
    let frame = prepared.render(gl, &scene.camera, IMAGE_SIZE)?;
    let mut rec = frame.record(r)?;
    if let Some(cube) = &prepared.prefiltered {
        rec.put(
            "levels",
            render::read_levels(gl, cube.raw, scene.source_size, scene.levels).concat(),
        );
    }
    // The check reads the quadrature from the reference's record only.
    #[cfg(feature = "truth")]
    if r.side == Side::Solution {
        let exact = expect::scene(name)
            .ok_or_else(|| Failure::Error(format!("no quadrature of scene `{name}`")))?;
        rec.truth.insert("scene".into(), exact);
    }
    let linear = |i: usize| frame.linear[i].to_array();
    Ok(rec.with("pixels", at_pixels(truth_pixels(), IMAGE_SIZE.0, linear)))
}
