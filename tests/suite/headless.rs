//! Headless rendering: the EGL context, the read-back orientation, and shader
//! errors that point to the student's file and line.

use crate::common;

use framework::core::Framebuffer;
use framework::grading::Failure;
use framework::lab::{run_probe, Side, Sides};
use framework::labs::normal_mapping::{probes, NormalMapping};
use framework::{glow, HasContext};
use normal_mapping_solution::Solution;

#[test]
fn headless_context_is_gl45_core() {
    let (_lock, gl) = common::gl();
    assert!(!gl.renderer.is_empty());
    let (major, minor) = unsafe {
        (
            gl.get_parameter_i32(glow::MAJOR_VERSION),
            gl.get_parameter_i32(glow::MINOR_VERSION),
        )
    };
    assert!(
        (major, minor) >= (4, 5),
        "GL {major}.{minor} ({})",
        gl.version
    );
}

/// GL rows are bottom-up: after the flip, what was drawn in the top half of the
/// viewport is in the first rows of the image.
#[test]
fn headless_readback_is_top_down() {
    let (_lock, gl) = common::gl();
    let fb = Framebuffer::new(&gl, 8, 6, false).unwrap();
    fb.bind();
    unsafe {
        gl.clear_color(0.0, 0.0, 1.0, 1.0);
        gl.clear(glow::COLOR_BUFFER_BIT);
        gl.enable(glow::SCISSOR_TEST);
        gl.scissor(0, 3, 8, 3); // the top half, in GL's bottom-up coordinates
        gl.clear_color(1.0, 0.0, 0.0, 1.0);
        gl.clear(glow::COLOR_BUFFER_BIT);
        gl.disable(glow::SCISSOR_TEST);
    }
    let img = fb.read_rgba8();
    assert_eq!(img.get_pixel(0, 0).0, [255, 0, 0, 255], "top row");
    assert_eq!(img.get_pixel(7, 5).0, [0, 0, 255, 255], "bottom row");
}

#[test]
fn headless_glsl_error_names_the_students_file_and_line() {
    let (_lock, gl) = common::gl();
    let dir =
        framework::assets::root().join("tests/fixtures/normal_mapping/faults/glsl_syntax_error");
    let lab = NormalMapping {
        tasks: Sides {
            exercise: &Solution,
            solution: &Solution,
        },
    };
    let out = common::scratch("glsl_error");
    let all = probes::all(&lab);
    // Each probe compiles the functions of its own tasks from the fixture and
    // the others from the solution: the first error is in the function it grades.
    for (name, line) in [
        ("decode", 5),
        ("shading_normal", 9),
        ("fragment.uv_seam", 5),
    ] {
        let probe = all.iter().find(|p| p.name == name).unwrap();
        match run_probe(&lab, probe, Side::Exercise, &dir, Some(&gl), &out) {
            Err(Failure::Shader(msg)) => {
                let want = format!(
                    "tests/fixtures/normal_mapping/faults/glsl_syntax_error/tasks.glsl:{line}:"
                );
                assert!(
                    msg.contains(&want),
                    "{name}: the error does not point at {want}:\n{msg}"
                );
            }
            other => panic!("{name}: expected a shader error, got {other:?}"),
        }
    }
}

/// The windows' live mode: a program that compiled and fails to compile
/// after a save is made again from its last sources that compiled, the error
/// kept for the window; one that never compiled fails; outside live mode (the
/// grader's) a failure is always an error.
#[test]
fn headless_live_mode_keeps_the_last_program_that_compiled() {
    use framework::core::shader::{live, Program, ShaderSpec};
    let (_lock, gl) = common::gl();
    let dir = common::scratch("live_mode");
    let (vert, frag) = (dir.join("a.vert"), dir.join("a.frag"));
    std::fs::write(&vert, "void main() { gl_Position = vec4(0.0); }\n").unwrap();
    let good = "out vec4 c;\nvoid main() { c = vec4(1.0); }\n";
    let bad = "out vec4 c;\nvoid main() { c = vec4(1.0) }\n";
    let stages = [
        (glow::VERTEX_SHADER, vert.clone()),
        (glow::FRAGMENT_SHADER, frag.clone()),
    ];
    let spec = ShaderSpec {
        stages: &stages,
        defines: &[],
        search: &[],
    };
    let build = |text: &str| {
        std::fs::write(&frag, text).unwrap();
        Program::new(&gl, &spec)
    };
    assert!(build(bad).is_err(), "a syntax error outside live mode");
    live::start();
    assert!(build(bad).is_err(), "no version of it compiled yet");
    assert_eq!(live::take_errors().len(), 1);
    assert!(build(good).is_ok());
    assert!(live::take_errors().is_empty());
    assert!(build(bad).is_ok(), "the last version that compiled");
    let errors = live::take_errors();
    assert!(
        errors.len() == 1 && errors[0].contains("a.frag:2:"),
        "{errors:?}"
    );
    assert!(live::take_errors().is_empty(), "taken once");
}

/// A GL object in `core::owned` is deleted when dropped, once, and not at all
/// once given up with `into_raw`.
#[test]
fn headless_owned_objects_delete_themselves() {
    use framework::core::owned;
    let (_lock, gl) = common::gl();
    // SAFETY: plain queries and binds on the current context.
    let texture_lives = |t: glow::Texture| unsafe { gl.is_texture(t) };
    let bound = |t: &owned::Texture| unsafe { gl.bind_texture(glow::TEXTURE_2D, Some(t.raw)) };
    let kept = owned::Texture::new(&gl).unwrap();
    let dropped = owned::Texture::new(&gl).unwrap();
    bound(&kept);
    bound(&dropped);
    let (kept, dropped_raw) = (kept.into_raw(), dropped.raw);
    assert!(texture_lives(dropped_raw), "a bound texture is a texture");
    drop(dropped);
    assert!(!texture_lives(dropped_raw), "the dropped texture lives on");
    assert!(
        texture_lives(kept),
        "into_raw deleted the texture it gave up"
    );
    let fbo = owned::Framebuffer::new(&gl).unwrap();
    let raw = fbo.raw;
    // SAFETY: plain binds and queries on the current context.
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, Some(raw)) };
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
    assert!(unsafe { gl.is_framebuffer(raw) });
    drop(fbo);
    assert!(
        !unsafe { gl.is_framebuffer(raw) },
        "the dropped framebuffer lives on"
    );
    // SAFETY: the texture given up is this test's to delete.
    unsafe { gl.delete_texture(kept) };
}

/// A task file's macros stay in it, in every lab: each scaffold shader that
/// includes `tasks.glsl` compiles with the solution's file followed by macros
/// that would break every line after it (`vec3`, `vec4` as `float`), which the
/// preprocessor undefines after the file; and a file that undefines a macro of
/// the scaffold's is refused with its file and line.
#[test]
fn a_task_files_macros_cannot_rewrite_the_scaffold() {
    let (_lock, gl) = common::gl();
    let root = framework::assets::root();
    let shaders = framework::assets::shader_dir();
    let dir = common::scratch("glsl_door");
    let mut compiled = 0;
    for lab in std::fs::read_dir(&shaders).unwrap().flatten() {
        let lab_name = lab.file_name().to_string_lossy().to_string();
        let solution = root.join(format!("solutions/{lab_name}/shaders/tasks.glsl"));
        let Ok(tasks) = std::fs::read_to_string(&solution) else {
            continue;
        };
        let hostile = dir.join(&lab_name);
        std::fs::create_dir_all(&hostile).unwrap();
        let text = format!("{tasks}\n#define vec4 float\n#define vec3 float\n");
        std::fs::write(hostile.join("tasks.glsl"), text).unwrap();
        for shader in std::fs::read_dir(lab.path()).unwrap().flatten() {
            let path = shader.path();
            let source = std::fs::read_to_string(&path).unwrap_or_default();
            if !source.contains("#include \"tasks.glsl\"") {
                continue;
            }
            let stage = match path.extension().and_then(|e| e.to_str()) {
                Some("vert") => glow::VERTEX_SHADER,
                Some("frag") => glow::FRAGMENT_SHADER,
                Some("tese") => glow::TESS_EVALUATION_SHADER,
                other => panic!("{}: a stage of kind {other:?}", path.display()),
            };
            let search = [hostile.clone(), shaders.clone()];
            // environment_mapping's scaffold draws one of its maps: the cube map.
            let defines = ["CUBE_MAP".to_string()];
            let src = framework::core::preprocess::preprocess(&path, gl.glsl, &defines, &search)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            // SAFETY: a shader object on the current context, deleted here.
            let (ok, log) = unsafe {
                let s = gl.create_shader(stage).unwrap();
                gl.shader_source(s, &src.text);
                gl.compile_shader(s);
                let r = (gl.get_shader_compile_status(s), gl.get_shader_info_log(s));
                gl.delete_shader(s);
                r
            };
            assert!(
                ok,
                "{}: the task file's macros leaked into the scaffold:\n{log}",
                path.display()
            );
            compiled += 1;
        }
    }
    assert_eq!(
        compiled, 20,
        "every scaffold shader that includes tasks.glsl"
    );
    // Undefining the scaffold's own macro is refused, with where it was written.
    std::fs::write(
        dir.join("tasks.glsl"),
        "float f() { return 1.0; }\n#undef CUBE_MAP\n",
    )
    .unwrap();
    let e = framework::core::preprocess::preprocess(
        &shaders.join("environment_mapping/object.frag"),
        gl.glsl,
        &["CUBE_MAP".into()],
        &[dir.clone(), shaders.clone()],
    )
    .unwrap_err();
    assert!(
        e.0.contains("tasks.glsl:2: #undef CUBE_MAP removes a macro of the scaffold's"),
        "{e}"
    );
}
