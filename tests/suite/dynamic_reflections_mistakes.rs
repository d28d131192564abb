//! The grader must catch typical mistakes: each mistake, applied to the solution,
//! loses points in the tests it concerns and nowhere else.

use crate::common;
use std::sync::LazyLock;

use dynamic_reflections_solution::Solution;
use framework::glam::{Mat4, Vec3};
use framework::glow::{self, HasContext};
use framework::grading::TestResult;
use framework::lab::{grade_against, Reference, Side, Sides};
use framework::labs::dynamic_reflections::{
    Cameras, CubeTarget, DynamicReflections, FacePasses, Tasks,
};
use framework::Context;

/// The solution's outcomes as the suite recorded them, read once for every
/// mistake of the catalogue.
static REFERENCE: LazyLock<Reference> =
    LazyLock::new(|| common::recorded_reference("dynamic_reflections"));

/// The solution with one task replaced by a typical wrong version.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Mistake {
    StatusWithoutNames,
    FacesNotAllocated,
    CamerasAtTheOrigin,
    FaceSeesNegativeFacesFlipped,
    /// The frusta taken from the origin, wherever the cube map's centre is.
    FaceSeesFromTheOrigin,
    NoDepthAttachment,
    MipmappedFilterWithoutMipmaps,
    WrongUpOnNegativeY,
    FieldOfView60,
    ViewportNotSet,
    FacesAttachedInWrongOrder,
    NotCleared,
    MirrorDrawnIntoItsOwnMap,
    FramebufferLeftBound,
    EveryFaceEveryTime,
    FaceSeesIgnoresRadius,
    TargetLeftBound,
    StatusOneMessageForAll,
    StatusNameOnly,
    /// Not a mistake: each status named, with two words of French on what it
    /// means (full marks).
    StatusTerseInFrench,
    FacesAfterTheFirstInRgba8,
    ViewportRestoredAtOrigin,
    ColourNotCleared,
    // Not mistakes: correct answers written otherwise, which must pass.
    /// The faces in `GL_RGBA32F`, the depth in `GL_DEPTH_COMPONENT32F`.
    TargetIn32BitFloats,
    /// The pass with `GL_FRAMEBUFFER` bound, the viewport set once before the
    /// faces, each cleared by `glClearBuffer`.
    FacesByClearBuffer,
    /// The cameras by `look_to` and the projection's matrix written out.
    CamerasByHand,
}

struct Mutant(Mistake);

impl Tasks for Mutant {
    fn framebuffer_error(&self, status: u32) -> Option<String> {
        match self.0 {
            Mistake::StatusWithoutNames => {
                (status != glow::FRAMEBUFFER_COMPLETE).then(|| "framebuffer incomplete".into())
            }
            // One message that names every status, whatever the status.
            Mistake::StatusOneMessageForAll => (status != glow::FRAMEBUFFER_COMPLETE).then(|| {
                "incomplete: GL_FRAMEBUFFER_UNDEFINED, GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT, GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT, GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER, GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER, GL_FRAMEBUFFER_UNSUPPORTED, GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE or GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS".into()
            }),
            // The status's name alone, nothing of what it means.
            Mistake::StatusNameOnly => Solution
                .framebuffer_error(status)
                .map(|m| m.split_whitespace().find(|w| w.starts_with("GL_")).unwrap_or(&m).trim_end_matches(':').to_string()),
            Mistake::StatusTerseInFrench => {
                let meaning = match status {
                    glow::FRAMEBUFFER_COMPLETE => return None,
                    glow::FRAMEBUFFER_UNDEFINED => "fenêtre absente",
                    glow::FRAMEBUFFER_INCOMPLETE_ATTACHMENT => "attache incomplète",
                    glow::FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT => "aucune attache",
                    glow::FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER => "écriture invalide",
                    glow::FRAMEBUFFER_INCOMPLETE_READ_BUFFER => "lecture invalide",
                    glow::FRAMEBUFFER_UNSUPPORTED => "formats refusés",
                    glow::FRAMEBUFFER_INCOMPLETE_MULTISAMPLE => "échantillons différents",
                    glow::FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS => "couches mélangées",
                    _ => return Solution.framebuffer_error(status),
                };
                let full = Solution.framebuffer_error(status)?;
                let name = full.split_whitespace().find(|w| w.starts_with("GL_"))?;
                Some(format!("{} : {meaning}", name.trim_end_matches(':')))
            }
            _ => Solution.framebuffer_error(status),
        }
    }
    fn create_cube_target(&self, gl: &Context, size: u32) -> CubeTarget {
        if self.0 == Mistake::FacesNotAllocated {
            // The cube made and attached, its faces never given a glTexImage2D.
            // SAFETY: objects made on the current context.
            return unsafe {
                let fbo = gl.create_framebuffer().unwrap();
                gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(fbo));
                let cube = gl.create_texture().unwrap();
                gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(cube));
                gl.framebuffer_texture_2d(
                    glow::DRAW_FRAMEBUFFER,
                    glow::COLOR_ATTACHMENT0,
                    glow::TEXTURE_CUBE_MAP_POSITIVE_X,
                    Some(cube),
                    0,
                );
                let depth = gl.create_renderbuffer().unwrap();
                gl.bind_renderbuffer(glow::RENDERBUFFER, Some(depth));
                gl.renderbuffer_storage(
                    glow::RENDERBUFFER,
                    glow::DEPTH_COMPONENT24,
                    size as i32,
                    size as i32,
                );
                gl.framebuffer_renderbuffer(
                    glow::DRAW_FRAMEBUFFER,
                    glow::DEPTH_ATTACHMENT,
                    glow::RENDERBUFFER,
                    Some(depth),
                );
                gl.bind_framebuffer(glow::FRAMEBUFFER, None);
                CubeTarget {
                    fbo,
                    cube,
                    depth,
                    size,
                }
            };
        }
        let t = Solution.create_cube_target(gl, size);
        // SAFETY: the solution's objects, on the current context.
        unsafe {
            match self.0 {
                Mistake::NoDepthAttachment => {
                    gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(t.fbo));
                    gl.framebuffer_renderbuffer(
                        glow::DRAW_FRAMEBUFFER,
                        glow::DEPTH_ATTACHMENT,
                        glow::RENDERBUFFER,
                        None,
                    );
                    gl.bind_framebuffer(glow::FRAMEBUFFER, None);
                }
                Mistake::TargetLeftBound => gl.bind_framebuffer(glow::FRAMEBUFFER, Some(t.fbo)),
                Mistake::FacesAfterTheFirstInRgba8 => {
                    reallocate(gl, &t, 1..6, (glow::RGBA8, glow::UNSIGNED_BYTE))
                }
                Mistake::TargetIn32BitFloats => {
                    reallocate(gl, &t, 0..6, (glow::RGBA32F, glow::FLOAT));
                    gl.bind_renderbuffer(glow::RENDERBUFFER, Some(t.depth));
                    let n = size as i32;
                    gl.renderbuffer_storage(glow::RENDERBUFFER, glow::DEPTH_COMPONENT32F, n, n);
                    gl.bind_renderbuffer(glow::RENDERBUFFER, None);
                }
                Mistake::MipmappedFilterWithoutMipmaps => {
                    gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(t.cube));
                    gl.tex_parameter_i32(
                        glow::TEXTURE_CUBE_MAP,
                        glow::TEXTURE_MIN_FILTER,
                        glow::LINEAR_MIPMAP_LINEAR as i32,
                    );
                }
                _ => {}
            }
        }
        t
    }
    fn face_view(&self, centre: Vec3, face: usize) -> Mat4 {
        match (self.0, face) {
            (Mistake::WrongUpOnNegativeY, 3) => Mat4::look_at_rh(centre, centre - Vec3::Y, Vec3::Z),
            (Mistake::CamerasAtTheOrigin, _) => Solution.face_view(Vec3::ZERO, face),
            (Mistake::CamerasByHand, _) => {
                let (forward, up) = [
                    (Vec3::X, -Vec3::Y),
                    (-Vec3::X, -Vec3::Y),
                    (Vec3::Y, Vec3::Z),
                    (-Vec3::Y, -Vec3::Z),
                    (Vec3::Z, -Vec3::Y),
                    (-Vec3::Z, -Vec3::Y),
                ][face];
                Mat4::look_to_rh(centre, forward, up)
            }
            _ => Solution.face_view(centre, face),
        }
    }
    fn face_projection(&self, near: f32, far: f32) -> Mat4 {
        match self.0 {
            Mistake::FieldOfView60 => Mat4::perspective_rh_gl(60f32.to_radians(), 1.0, near, far),
            // cot(45°) = 1 on both axes, GL's depth range.
            Mistake::CamerasByHand => Mat4::from_cols_array(&[
                1.0,
                0.0,
                0.0,
                0.0,
                0.0,
                1.0,
                0.0,
                0.0,
                0.0,
                0.0,
                (far + near) / (near - far),
                -1.0,
                0.0,
                0.0,
                2.0 * far * near / (near - far),
                0.0,
            ]),
            _ => Solution.face_projection(near, far),
        }
    }
    fn render_faces(
        &self,
        gl: &Context,
        target: &CubeTarget,
        faces: [bool; 6],
        cameras: &Cameras,
        main_viewport: [i32; 4],
        passes: &mut dyn FacePasses,
    ) {
        let n = target.size as i32;
        if self.0 == Mistake::FacesByClearBuffer {
            // SAFETY: the target's objects, on the current context.
            unsafe {
                gl.bind_framebuffer(glow::FRAMEBUFFER, Some(target.fbo));
                gl.viewport(0, 0, n, n);
                for i in (0..6).filter(|i| faces[*i]) {
                    gl.framebuffer_texture_2d(
                        glow::FRAMEBUFFER,
                        glow::COLOR_ATTACHMENT0,
                        glow::TEXTURE_CUBE_MAP_POSITIVE_X + i as u32,
                        Some(target.cube),
                        0,
                    );
                    gl.clear_buffer_f32_slice(glow::COLOR, 0, &[0.0, 0.0, 0.0, 1.0]);
                    gl.clear_buffer_f32_slice(glow::DEPTH, 0, &[1.0]);
                    passes.surroundings(cameras.views[i], cameras.projection);
                }
                gl.bind_framebuffer(glow::FRAMEBUFFER, None);
                let [x, y, w, h] = main_viewport;
                gl.viewport(x, y, w, h);
            }
            return;
        }
        let faces = if self.0 == Mistake::EveryFaceEveryTime {
            [true; 6]
        } else {
            faces
        };
        // SAFETY: the target's objects, on the current context.
        unsafe {
            gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(target.fbo));
            for i in (0..6).filter(|i| faces[*i]) {
                let attached = if self.0 == Mistake::FacesAttachedInWrongOrder {
                    i ^ 1
                } else {
                    i
                };
                gl.framebuffer_texture_2d(
                    glow::DRAW_FRAMEBUFFER,
                    glow::COLOR_ATTACHMENT0,
                    glow::TEXTURE_CUBE_MAP_POSITIVE_X + attached as u32,
                    Some(target.cube),
                    0,
                );
                if self.0 != Mistake::ViewportNotSet {
                    gl.viewport(0, 0, n, n);
                }
                match self.0 {
                    Mistake::NotCleared => {}
                    Mistake::ColourNotCleared => gl.clear(glow::DEPTH_BUFFER_BIT),
                    _ => gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT),
                }
                passes.surroundings(cameras.views[i], cameras.projection);
                if self.0 == Mistake::MirrorDrawnIntoItsOwnMap {
                    passes.mirror(cameras.views[i], cameras.projection);
                }
            }
            if self.0 != Mistake::FramebufferLeftBound {
                gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            }
            let [x, y, w, h] = main_viewport;
            if self.0 == Mistake::ViewportRestoredAtOrigin {
                gl.viewport(0, 0, w, h);
            } else {
                gl.viewport(x, y, w, h);
            }
        }
    }
    fn face_sees(&self, face: usize, centre: Vec3, object: Vec3, radius: f32) -> bool {
        match self.0 {
            Mistake::FaceSeesIgnoresRadius => Solution.face_sees(face, centre, object, 0.0),
            // The negative faces' axes taken positive: -X's frustum is +X's.
            Mistake::FaceSeesNegativeFacesFlipped => {
                Solution.face_sees(face & !1, centre, object, radius)
            }
            Mistake::FaceSeesFromTheOrigin => Solution.face_sees(face, Vec3::ZERO, object, radius),
            _ => Solution.face_sees(face, centre, object, radius),
        }
    }
}

/// The faces `faces` of `t`'s cube made again, empty, in `internal` (RGBA
/// data of type `ty`).
///
/// # Safety
/// `t` is made on the current context.
unsafe fn reallocate(
    gl: &Context,
    t: &CubeTarget,
    faces: std::ops::Range<u32>,
    (internal, ty): (u32, u32),
) {
    let n = t.size as i32;
    gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(t.cube));
    for f in faces {
        gl.tex_image_2d(
            glow::TEXTURE_CUBE_MAP_POSITIVE_X + f,
            0,
            internal as i32,
            n,
            n,
            0,
            glow::RGBA,
            ty,
            glow::PixelUnpackData::Slice(None),
        );
    }
    gl.bind_texture(glow::TEXTURE_CUBE_MAP, None);
}

fn grade(gl: &Context, exercise: &dyn Tasks, dir: &std::path::Path) -> Vec<TestResult> {
    let lab = DynamicReflections {
        tasks: Sides {
            exercise,
            solution: &Solution,
        },
        environment: &environment_mapping_solution::Solution,
    };
    let glsl = framework::lab::glsl_dir("dynamic_reflections", Side::Solution);
    grade_against(&REFERENCE, &lab, gl, |_| true, &glsl, dir)
}

fn check(label: &str, results: &[TestResult], expected: &[&str], hint: &str) {
    common::check_mistake("dynamic_reflections", label, results, expected, hint);
}

#[test]
fn dynamic_reflections_mistakes() {
    let (_lock, gl) = common::gl();
    let cases: Vec<(Mistake, &[&str], &str)> = vec![
        (
            Mistake::FacesNotAllocated,
            &["fbo.complete", "fbo.colour_attachment", "scene."],
            "not complete",
        ),
        (
            Mistake::CamerasAtTheOrigin,
            &["cameras.centre", "scene.end_to_end.moving"],
            "not at the eye",
        ),
        (
            Mistake::FaceSeesFromTheOrigin,
            &["skip.face_sees"],
            "said unseen",
        ),
        (
            Mistake::FaceSeesNegativeFacesFlipped,
            &[
                "skip.face_sees",
                "scene.skip_moving",
                "scene.end_to_end.moving",
            ],
            "said unseen",
        ),
        (
            Mistake::StatusWithoutNames,
            &["fbo.status_messages"],
            "does not name GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT",
        ),
        (
            Mistake::NoDepthAttachment,
            &["fbo.depth_attachment", "scene.end_to_end."],
            "no depth render buffer",
        ),
        (
            Mistake::MipmappedFilterWithoutMipmaps,
            &["fbo.colour_attachment", "scene.end_to_end."],
            "filters are not GL_LINEAR",
        ),
        (
            Mistake::WrongUpOnNegativeY,
            &[
                "scene.orientation",
                "cameras.orientation",
                "scene.end_to_end.",
            ],
            "-Y is turned half a turn",
        ),
        (
            Mistake::FieldOfView60,
            &[
                "scene.orientation",
                "cameras.projection",
                "scene.end_to_end.",
            ],
            "90° field of view",
        ),
        (
            Mistake::ViewportNotSet,
            &[
                "scene.orientation",
                "pass.viewport",
                "pass.faces",
                "scene.end_to_end.",
            ],
            "Important",
        ),
        (
            Mistake::FacesAttachedInWrongOrder,
            &[
                "scene.orientation",
                "pass.attachment",
                "pass.faces",
                "pass.face_mask",
                "scene.end_to_end.",
            ],
            "another face's camera",
        ),
        (
            Mistake::NotCleared,
            &[
                "scene.orientation",
                "pass.clear",
                "pass.faces",
                "scene.end_to_end.",
            ],
            "keep what they held",
        ),
        (
            Mistake::MirrorDrawnIntoItsOwnMap,
            &[
                "scene.orientation",
                "pass.no_self_reflection",
                "pass.clear",
                "pass.faces",
                "scene.end_to_end.",
            ],
            "its own cube map",
        ),
        (
            Mistake::FramebufferLeftBound,
            &["pass.state_restored"],
            "draw framebuffer",
        ),
        (
            Mistake::EveryFaceEveryTime,
            &["pass.face_mask"],
            "was drawn, not asked for",
        ),
        (
            Mistake::FaceSeesIgnoresRadius,
            &["skip.face_sees"],
            "said unseen",
        ),
        (Mistake::TargetLeftBound, &["fbo.complete"], "is left bound"),
        (
            Mistake::StatusOneMessageForAll,
            &["fbo.status_messages"],
            "names another status",
        ),
        (Mistake::StatusTerseInFrench, &[], ""),
        (
            Mistake::StatusNameOnly,
            &["fbo.status_messages"],
            "does not say what it means",
        ),
        (
            Mistake::FacesAfterTheFirstInRgba8,
            &[
                "fbo.colour_attachment",
                "scene.end_to_end.static",
                "scene.end_to_end.moving",
            ],
            "not all in the same format",
        ),
        (
            Mistake::ColourNotCleared,
            &["pass.clear", "pass.faces"],
            "keep what they held before",
        ),
        (
            Mistake::ViewportRestoredAtOrigin,
            &["pass.state_restored"],
            "not restored",
        ),
        (Mistake::TargetIn32BitFloats, &[], ""),
        (Mistake::FacesByClearBuffer, &[], ""),
        (Mistake::CamerasByHand, &[], ""),
    ];
    let mut wrong = vec![];
    for (mistake, expected, hint) in cases {
        let dir = common::scratch(&format!("mistake_{mistake:?}"));
        let results = grade(&gl, &Mutant(mistake), &dir);
        common::keep(&format!("dynamic_reflections.{mistake:?}"), &results);
        // Every mistake checked before the test fails: one report for all.
        if let Err(e) =
            std::panic::catch_unwind(|| check(&format!("{mistake:?}"), &results, expected, hint))
        {
            wrong.push(e.downcast_ref::<String>().cloned().unwrap_or_default());
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
