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
