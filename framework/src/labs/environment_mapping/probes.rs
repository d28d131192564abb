//! Probes: what a side's code produces on fixed inputs. They run in the grading
//! worker process (student code never runs in the grader); [`super::grade`]
//! compares the records.

use super::cases::{
    antipode_cases, cube_cases, directions, dual_paraboloid_cases, inverse_grid, lat_long_cases,
    reflect_cases, texel_cases, upload_faces, view_cases, view_to_world, GPU_SIZE, IMAGE_SIZE,
    UPLOAD_SIZE, UPLOAD_STATE,
};
#[cfg(feature = "truth")]
use super::expect;
use super::render::{self};
use super::{grade, EnvironmentMapping, Tasks};
use crate::envmap::sky::Drawn;
use crate::envmap::window::SceneWindow;
use crate::grading::table::{table_probe, texels3};
use crate::grading::{catch, Failure, Record};
use crate::lab::{test, Check, Probe, Run, Side, Verdict};
use crate::Context;
use glam::{DVec2, Vec3};
use glow::HasContext;

/// Every probe of the lab, in grading order.
pub fn all<'a>(lab: &'a EnvironmentMapping<'a>) -> Vec<Probe<'a>> {
    let tasks = &lab.tasks;
    let mut v = vec![
        Probe::cpu("reflect", &["reflect"])
            .test("reflect.formula", 1.0)
            .computes_each("r", tasks, reflect_cases, |side, (u, n)| side.reflect(u, n))
            .expects("r", truth!(|| expect::reflect(1.0)))
            .expects("plus", truth!(|| expect::reflect(-1.0)))
            .check(|c| grade::reflect(c.reference, c.student)),
        Probe::gl("world_reflection", &["world_reflection"])
            .test("reflect.world_space", 2.0)
            .values("r", |r| world_reflection_probe(r.gl()?, r.glsl))
            .expects("r", truth!(|| expect::world_reflection(true, false, true)))
            .expects(
                "view_space",
                truth!(|| { expect::world_reflection(false, false, true) }),
            )
            .expects(
                "towards_eye",
                truth!(|| expect::world_reflection(true, true, true)),
            )
            .expects(
                "raw_normal",
                truth!(|| { expect::world_reflection(true, false, false) }),
            )
            .check(|c| grade::world_reflection(c.reference, c.student)),
        Probe::cpu("sphere_map", &["sphere_map"])
            .test("sphere_map.formula", 1.0)
            .computes_each("st", tasks, directions, |side, d| side.sphere_map(d))
            .expects("st", truth!(expect::sphere_map))
            .check(|c| grade::sphere_map(c.reference, c.student)),
        Probe::cpu("sphere_map_antipode", &["sphere_map"])
            .test("sphere_map.antipode", 1.0)
            .computes_each("st", tasks, antipode_cases, |side, d| side.sphere_map(d))
            .check(|c| grade::antipode(c.student.get("st"))),
        Probe::gl("sphere_map_glsl", &["sphere_map_st"])
            .test("sphere_map.glsl", 1.0)
            .values("st", |r| sphere_map_probe(r.gl()?, r.glsl))
            .expects("st", truth!(expect::sphere_map))
            .check(|c| grade::sphere_map_glsl(c.reference, c.student)),
        Probe::cpu("sphere_map_direction", &["sphere_map_direction"])
            .test("sphere_map.inverse", 2.0)
            .computes_each("r", tasks, inverse_grid, |side, st| {
                match side.sphere_map_direction(st) {
                    Some(d) => [d.x, d.y, d.z, 1.0],
                    None => [0.0; 4],
                }
            })
            .expects("r", truth!(expect::sphere_map_direction))
            .check(|c| grade::sphere_map_inverse(c.reference, c.student))
            .same_length(&["r"]),
        Probe::cpu("dual_paraboloid", &["dual_paraboloid"])
            .test("dual_paraboloid.formula", 1.0)
            .computes_each("st", tasks, dual_paraboloid_cases, |side, d| {
                let (face, st) = side.dual_paraboloid(d);
                [face as f32, st.x, st.y]
            })
            .expects("st", truth!(expect::dual_paraboloid))
            .check(|c| grade::dual_paraboloid(c.reference, c.student)),
        Probe::cpu("lat_long", &["lat_long"])
            .test("lat_long.formula", 1.0)
            .computes_each("st", tasks, lat_long_cases, |side, d| side.lat_long(d))
            .expects("st", truth!(expect::lat_long))
            .check(|c| grade::lat_long(c.reference, c.student))
            .same_length(&["st"]),
        Probe::cpu("cube_face", &["cube_face"])
            .test("cube.face_table", 2.0)
            .computes_each("face_st", tasks, cube_cases, |side, d| {
                let (face, st) = side.cube_face(d);
                [face as f32, st.x, st.y]
            })
            .expects("face_st", truth!(expect::cube_face))
            .check(|c| grade::cube_face(c.reference, c.student))
            .same_length(&["face_st"]),
        Probe::gl("cube_gpu", &["cube_face"])
            .test("cube.gpu_texel", 2.0)
            .test("cube.gpu_ties", 1.0)
            .run(|r| {
                let (centres, ties) = texel_cases();
                let all: Vec<Vec3> = centres.iter().chain(&ties).copied().collect();
                let mut rec = r.record();
                rec.put("gpu", gpu_cube_lookup(r.gl()?, &all)?);
                let side = r.code(tasks);
                let student = catch(|| {
                    all.iter()
                        .flat_map(|d| {
                            let (face, st) = side.cube_face(*d);
                            [face as f32, st.x, st.y]
                        })
                        .collect::<Vec<f32>>()
                })?;
                rec.put("student", student);
                Ok(rec)
            })
            .expects("table_texels", truth!(expect::table_texels))
            .verdicts(|c| {
                let (texel, ties) = grade::cube_gpu(c.reference, c.student);
                vec![
                    Verdict::of("cube.gpu_texel", texel),
                    Verdict::of("cube.gpu_ties", ties),
                ]
            }),
        Probe::gl("upload", &["upload_cube_map"])
            .tests(grade::UPLOAD_TESTS)
            .run(move |r| upload_probe(r, &r.code(tasks)))
            .verdicts(|c| {
                let state = truth!(check | c: &crate::lab::Check | {
                    super::upload_check::upload(c.reference, c.student)
                });
                [grade::upload_faces(c.reference, c.student), state(c)].concat()
            })
            .by_digest(&["state"], grade::upload_pieces),
    ];
    for s in render::GRADED {
        let scene = render::scene(s).expect("graded scenes exist");
        // Per fragment, against the exact surface (per vertex is the reference's).
        let with_truth = !scene.per_vertex;
        let truth = with_truth.then(|| test(&format!("scene.truth.{s}"), 1.0));
        let run = move |r: &Run| scene_probe(r, &r.code(tasks), s);
        let check = move |c: &Check| grade::scene(c, s, with_truth);
        v.push(Probe::scene(s, scene.mapping.tasks(), truth, run, check));
    }
    v
}

fn world_reflection_probe(gl: &Context, glsl: &std::path::Path) -> Result<Vec<f32>, Failure> {
    let cases = view_cases();
    table_probe(
        gl,
        glsl,
        "environment_mapping/reflection_probe.frag",
        "world_reflection",
        &[
            ("u_p", texels3(cases.iter().map(|c| c.0))),
            ("u_n", texels3(cases.iter().map(|c| c.1))),
        ],
        |p| p.set_mat3("u_view_to_world", view_to_world()),
    )
}

/// [`directions`] then [`antipode_cases`], one per texel.
pub fn sphere_map_glsl_cases() -> Vec<Vec3> {
    directions().into_iter().chain(antipode_cases()).collect()
}

fn sphere_map_probe(gl: &Context, glsl: &std::path::Path) -> Result<Vec<f32>, Failure> {
    let cases = sphere_map_glsl_cases();
    let out = table_probe(
        gl,
        glsl,
        "environment_mapping/sphere_map_probe.frag",
        "sphere_map_st",
        &[("u_r", texels3(cases.iter().copied()))],
        |_| {},
    )?;
    Ok(out
        .chunks(3)
        .take(cases.len())
        .flat_map(|c| [c[0], c[1]])
        .collect())
}

/// The GPU's `texture(samplerCube, r)` along each of `dirs`, from a cube of
/// `GPU_SIZE` whose texel `(i, j)` of face `f` holds `(f, i, j)`, nearest filtering.
fn gpu_cube_lookup(gl: &Context, dirs: &[Vec3]) -> Result<Vec<f32>, Failure> {
    let n = GPU_SIZE;
    // Deleted when the lookup returns.
    let owned = crate::core::owned::Texture::new(gl)?;
    let tex = owned.raw;
    // SAFETY: the texture just made, filled and bound on the current context.
    unsafe {
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(tex));
        for face in 0..6u32 {
            let data: Vec<f32> = (0..n * n)
                .flat_map(|k| [face as f32, (k % n) as f32, (k / n) as f32, 1.0])
                .collect();
            gl.tex_image_2d(
                glow::TEXTURE_CUBE_MAP_POSITIVE_X + face,
                0,
                glow::RGBA32F as i32,
                n as i32,
                n as i32,
                0,
                glow::RGBA,
                glow::FLOAT,
                glow::PixelUnpackData::Slice(Some(crate::core::mesh::as_bytes(&data))),
            );
        }
        for (p, v) in [
            (glow::TEXTURE_MIN_FILTER, glow::NEAREST),
            (glow::TEXTURE_MAG_FILTER, glow::NEAREST),
            (glow::TEXTURE_WRAP_S, glow::CLAMP_TO_EDGE),
            (glow::TEXTURE_WRAP_T, glow::CLAMP_TO_EDGE),
            (glow::TEXTURE_WRAP_R, glow::CLAMP_TO_EDGE),
        ] {
            gl.tex_parameter_i32(glow::TEXTURE_CUBE_MAP, p, v as i32);
        }
    }
    let out = table_probe(
        gl,
        &crate::assets::shader_dir(),
        "environment_mapping/cube_probe.frag",
        "the GPU's cube lookup",
        &[("u_r", texels3(dirs.iter().copied()))],
        |p| {
            // SAFETY: the cube made above, on the unit after the input table's.
            unsafe {
                gl.active_texture(glow::TEXTURE1);
                gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(tex));
                gl.active_texture(glow::TEXTURE0);
            }
            p.set_i32("u_cube", 1);
        },
    );
    Ok(out?.into_iter().take(dirs.len() * 3).collect())
}

/// Task 4 on fixed faces, from a state where seamless filtering is off; then
/// the texture's state and its levels 0 and 1 read back.
fn upload_probe(r: &Run, tasks: &dyn super::Tasks) -> Result<Record, Failure> {
    let gl = r.gl()?;
    let faces = upload_faces();
    // SAFETY: plain state on the current context.
    unsafe {
        gl.disable(glow::TEXTURE_CUBE_MAP_SEAMLESS);
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, None);
        while gl.get_error() != glow::NO_ERROR {}
    }
    let tex = catch(|| tasks.upload_cube_map(gl, UPLOAD_SIZE, &faces))?;
    let owned = crate::core::owned::Texture::adopt(gl, tex);
    let mut rec = r.record();
    let cube = glow::TEXTURE_CUBE_MAP;
    // SAFETY: reads on the current context; a texture that is not a cube map
    // fails to bind with GL_INVALID_OPERATION, which is recorded, not used.
    unsafe {
        let seamless = gl.is_enabled(glow::TEXTURE_CUBE_MAP_SEAMLESS);
        while gl.get_error() != glow::NO_ERROR {}
        gl.bind_texture(cube, Some(tex));
        let bound = gl.is_texture(tex) && gl.get_error() == glow::NO_ERROR;
        if !bound {
            rec.put("state", vec![0.0; UPLOAD_STATE.len()]);
            return Ok(rec);
        }
        let param = |p| gl.get_tex_parameter_i32(cube, p) as f32;
        let face0 = glow::TEXTURE_CUBE_MAP_POSITIVE_X;
        let top = UPLOAD_SIZE.trailing_zeros() as i32;
        rec.put(
            "state",
            vec![
                param(glow::TEXTURE_MIN_FILTER),
                param(glow::TEXTURE_MAG_FILTER),
                param(glow::TEXTURE_WRAP_S),
                param(glow::TEXTURE_WRAP_T),
                param(glow::TEXTURE_WRAP_R),
                f32::from(u8::from(seamless)),
                gl.get_tex_level_parameter_i32(face0, 0, glow::TEXTURE_INTERNAL_FORMAT) as f32,
                gl.get_tex_level_parameter_i32(face0, top, glow::TEXTURE_WIDTH) as f32,
                1.0,
                param(glow::TEXTURE_BASE_LEVEL),
                param(glow::TEXTURE_MAX_LEVEL),
            ],
        );
        gl.pixel_store_i32(glow::PACK_ALIGNMENT, 4);
        for (key, level) in [("level0", 0), ("level1", 1)] {
            let side = (UPLOAD_SIZE >> level) as usize;
            let mut all = vec![];
            for face in 0..6 {
                // NaN where a level was never made: nothing is written there.
                let mut px = vec![f32::NAN; side * side * 3];
                let bytes =
                    std::slice::from_raw_parts_mut(px.as_mut_ptr().cast::<u8>(), px.len() * 4);
                gl.get_tex_image(
                    face0 + face,
                    level,
                    glow::RGB,
                    glow::FLOAT,
                    glow::PixelPackData::Slice(Some(bytes)),
                );
                all.extend(px);
            }
            rec.put(key, all);
        }
        gl.bind_texture(cube, None);
        drop(owned);
        while gl.get_error() != glow::NO_ERROR {}
    }
    Ok(rec)
}

/// Scene `name` rendered strictly with `tasks`' code and the running side's GLSL.
fn scene_probe(r: &Run, tasks: &dyn super::Tasks, name: &str) -> Result<Record, Failure> {
    let (scene, prepared) = super::app::Window.probe_scene(r, tasks, render::scene, name)?;
    let frame = prepared.render(r.gl()?, &scene.camera, IMAGE_SIZE)?;
    // Written to on the trusted side alone.
    #[cfg_attr(not(feature = "truth"), allow(unused_mut))]
    let mut rec = frame.record(r)?;
    // The check reads the exact picture from the reference's record only (the
    // per-vertex scenes' too, which the expectations bound).
    #[cfg(feature = "truth")]
    if r.side == Side::Solution {
        let exact = expect::exact_image(name)
            .ok_or_else(|| Failure::Error(format!("no exact picture of scene `{name}`")))?;
        rec.put_image(r.dir, "exact", exact)?;
    }
    Ok(rec)
}

/// `st` of a texel centre of a 64² grid, as f64 (the checks' precision).
pub fn grid_point(k: usize) -> DVec2 {
    inverse_grid()[k].as_dvec2()
}
