//! Headless rendering: the EGL context, the read-back orientation, and shader
//! errors that point to the student's file and line.

mod common;

use framework::core::Framebuffer;
use framework::grading::Failure;
use framework::lab::{Run, Side, Sides};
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
    let lab = NormalMapping(Sides {
        exercise: &Solution,
        solution: &Solution,
    });
    let solution_glsl = framework::lab::glsl_dir("normal_mapping", Side::Solution);
    let out = common::scratch("glsl_error");
    let run = Run {
        side: Side::Exercise,
        glsl: &dir,
        solution_glsl: &solution_glsl,
        gl: Some(&gl),
        dir: &out,
    };
    let all = probes::all(&lab);
    for name in ["decode", "shading_normal", "fragment.uv_seam"] {
        let probe = all.iter().find(|p| p.name == name).unwrap();
        match probe.run(&run) {
            Err(Failure::Shader(msg)) => {
                let want = "tests/fixtures/normal_mapping/faults/glsl_syntax_error/tasks.glsl:5";
                assert!(
                    msg.contains(want),
                    "{name}: the error does not point at {want}:\n{msg}"
                );
            }
            other => panic!("{name}: expected a shader error, got {other:?}"),
        }
    }
}
