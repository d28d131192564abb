//! Lab `dynamic_reflections`, reference solution. The same file as
//! `exercises/dynamic_reflections/src/lib.rs`, completed.

use framework::glam::{Mat4, Vec3};
use framework::glow::{self, HasContext};
use framework::labs::dynamic_reflections::{Cameras, CubeTarget, FacePasses, Tasks};
use framework::Context;

pub struct Solution;

impl Tasks for Solution {
    fn framebuffer_error(&self, status: u32) -> Option<String> {
        let (name, meaning) = match status {
            glow::FRAMEBUFFER_COMPLETE => return None,
            glow::FRAMEBUFFER_UNDEFINED => (
                "GL_FRAMEBUFFER_UNDEFINED",
                "the default framebuffer does not exist",
            ),
            glow::FRAMEBUFFER_INCOMPLETE_ATTACHMENT => (
                "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT",
                "an attachment is incomplete (a texture level never allocated, a size of zero)",
            ),
            glow::FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT => (
                "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT",
                "no image is attached at all",
            ),
            glow::FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER => (
                "GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER",
                "a draw buffer names an attachment point with no image",
            ),
            glow::FRAMEBUFFER_INCOMPLETE_READ_BUFFER => (
                "GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER",
                "the read buffer names an attachment point with no image",
            ),
            glow::FRAMEBUFFER_UNSUPPORTED => (
                "GL_FRAMEBUFFER_UNSUPPORTED",
                "the driver does not support this combination of formats",
            ),
            glow::FRAMEBUFFER_INCOMPLETE_MULTISAMPLE => (
                "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE",
                "the attachments' sample counts differ",
            ),
            glow::FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS => (
                "GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS",
                "layered and non-layered attachments are mixed",
            ),
            0 => {
                return Some(
                    "glCheckFramebufferStatus failed (it returned 0): a GL error was raised".into(),
                )
            }
            s => return Some(format!("unknown framebuffer status 0x{s:04X}")),
        };
        Some(format!("{name}: {meaning}"))
    }

    fn create_cube_target(&self, gl: &Context, size: u32) -> CubeTarget {
        let n = size as i32;
        // SAFETY: objects made and bound on the current context, as on the
        // slide "FBO – création".
        unsafe {
            let fbo = gl.create_framebuffer().expect("glGenFramebuffers");
            gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(fbo));
            let cube = gl.create_texture().expect("glGenTextures");
            gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(cube));
            for i in 0..6 {
                gl.tex_image_2d(
                    glow::TEXTURE_CUBE_MAP_POSITIVE_X + i,
                    0,
                    glow::RGBA16F as i32,
                    n,
                    n,
                    0,
                    glow::RGBA,
                    glow::FLOAT,
                    glow::PixelUnpackData::Slice(None),
                );
            }
            let c = glow::TEXTURE_CUBE_MAP;
            // Linear, no mipmaps: making them again each frame would cost more
            // than the faces; a mipmapped filter without them leaves the cube incomplete.
            gl.tex_parameter_i32(c, glow::TEXTURE_MIN_FILTER, glow::LINEAR as i32);
            gl.tex_parameter_i32(c, glow::TEXTURE_MAG_FILTER, glow::LINEAR as i32);
            let clamp = glow::CLAMP_TO_EDGE as i32;
            gl.tex_parameter_i32(c, glow::TEXTURE_WRAP_S, clamp);
            gl.tex_parameter_i32(c, glow::TEXTURE_WRAP_T, clamp);
            gl.tex_parameter_i32(c, glow::TEXTURE_WRAP_R, clamp);
            gl.framebuffer_texture_2d(
                glow::DRAW_FRAMEBUFFER,
                glow::COLOR_ATTACHMENT0,
                glow::TEXTURE_CUBE_MAP_POSITIVE_X,
                Some(cube),
                0,
            );
            let depth = gl.create_renderbuffer().expect("glGenRenderbuffers");
            gl.bind_renderbuffer(glow::RENDERBUFFER, Some(depth));
            gl.renderbuffer_storage(glow::RENDERBUFFER, glow::DEPTH_COMPONENT24, n, n);
            gl.framebuffer_renderbuffer(
                glow::DRAW_FRAMEBUFFER,
                glow::DEPTH_ATTACHMENT,
                glow::RENDERBUFFER,
                Some(depth),
            );
            gl.bind_renderbuffer(glow::RENDERBUFFER, None);
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            CubeTarget {
                fbo,
                cube,
                depth,
                size,
            }
        }
    }

    fn face_view(&self, centre: Vec3, face: usize) -> Mat4 {
        // The up vectors of GL's face table: the screen's x is sc, its y is tc.
        let (forward, up) = match face {
            0 => (Vec3::X, -Vec3::Y),
            1 => (-Vec3::X, -Vec3::Y),
            2 => (Vec3::Y, Vec3::Z),
            3 => (-Vec3::Y, -Vec3::Z),
            4 => (Vec3::Z, -Vec3::Y),
            _ => (-Vec3::Z, -Vec3::Y),
        };
        Mat4::look_at_rh(centre, centre + forward, up)
    }

    fn face_projection(&self, near: f32, far: f32) -> Mat4 {
        Mat4::perspective_rh_gl(std::f32::consts::FRAC_PI_2, 1.0, near, far)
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
        // SAFETY: the target's objects, on the current context.
        unsafe {
            gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(target.fbo));
            for (i, view) in cameras.views.iter().enumerate().filter(|(i, _)| faces[*i]) {
                gl.framebuffer_texture_2d(
                    glow::DRAW_FRAMEBUFFER,
                    glow::COLOR_ATTACHMENT0,
                    glow::TEXTURE_CUBE_MAP_POSITIVE_X + i as u32,
                    Some(target.cube),
                    0,
                );
                // The slide's "Important": the FBO's size, not the window's.
                gl.viewport(0, 0, n, n);
                gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
                // Everything but the reflecting object itself.
                passes.surroundings(*view, cameras.projection);
            }
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            let [x, y, w, h] = main_viewport;
            gl.viewport(x, y, w, h);
        }
    }

    fn face_sees(&self, face: usize, centre: Vec3, object: Vec3, radius: f32) -> bool {
        let unit = [Vec3::X, Vec3::Y, Vec3::Z];
        let k = face / 2;
        let a = unit[k] * if face.is_multiple_of(2) { 1.0 } else { -1.0 };
        let (b, c) = (unit[(k + 1) % 3], unit[(k + 2) % 3]);
        let d = object - centre;
        [a + b, a - b, a + c, a - c]
            .iter()
            .all(|n| n.normalize().dot(d) >= -radius)
    }
}
