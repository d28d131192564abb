//! The sky behind the environment labs' objects and their pictures: the cube
//! map drawn on the far plane, linear float targets read back as sRGB pictures,
//! and where a picture goes (a probe, `labs render`, the window).

use crate::camera::OrbitCamera;
use crate::core::{GpuMesh, Program};
use crate::Context;
use glam::{Mat3, Mat4, Vec3};
use glow::HasContext;

/// Where the picture goes: a probe's (every task must be done, linear output),
/// `labs render`'s (lenient, linear) or the window's (lenient, sRGB output).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Probe,
    Render,
    Window,
}

/// The sky's program: environment_mapping's scaffold shaders of the sky with
/// that lab's solution's `tasks.glsl`, reading a cube map; `display`: its output
/// in sRGB for the window, else linear.
pub fn program(gl: &Context, display: bool) -> Result<Program, crate::grading::Failure> {
    let defines = defines(display);
    let shaders = (
        "environment_mapping/sky.vert",
        "environment_mapping/sky.frag",
    );
    crate::assets::program(gl, shaders, &defines, &super::solution_glsl())
}

/// The defines of a program that reads a cube map: `CUBE_MAP`, and
/// `DISPLAY_OUTPUT` where its output is the window's sRGB (`display`).
pub fn defines(display: bool) -> Vec<String> {
    let mut defines = vec!["CUBE_MAP".to_string()];
    if display {
        defines.push("DISPLAY_OUTPUT".into());
    }
    defines
}

/// The view's rotation part, world to view; its transpose takes view to world.
pub fn rotation(view: Mat4) -> Mat3 {
    Mat3::from_mat4(view)
}

/// A float target's RGBA texels read back (GL's order, bottom row first): the
/// sRGB picture top-down (magenta where not finite), the linear values, and
/// how many are NaN or infinite.
pub fn picture(colour: &[f32], (w, h): (u32, u32)) -> (image::RgbaImage, Vec<Vec3>, usize) {
    let linear: Vec<Vec3> = colour
        .chunks(4)
        .map(|c| Vec3::new(c[0], c[1], c[2]))
        .collect();
    let nan_pixels = linear.iter().filter(|c| !c.is_finite()).count();
    let image = image::RgbaImage::from_fn(w, h, |x, y| {
        let [r, g, b] = display(linear[((h - 1 - y) * w + x) as usize]);
        image::Rgba([r, g, b, 255])
    });
    (image, linear, nan_pixels)
}

/// A float target read back as [`picture`] reads it, with what the object covers.
pub struct Frame {
    /// sRGB, top-down, for pictures and FLIP.
    pub image: image::RgbaImage,
    /// Linear radiance times the exposure, GL's order (bottom row first).
    pub linear: Vec<Vec3>,
    /// Whether the object covers each pixel (alpha over one half; GL's order).
    pub covered: Vec<bool>,
    pub nan_pixels: usize,
}

impl Frame {
    /// The frame of a float target's RGBA values of `size`, GL's order.
    pub fn of(colour: &[f32], size: (u32, u32)) -> Self {
        let (image, linear, nan_pixels) = picture(colour, size);
        Frame {
            image,
            linear,
            covered: colour.chunks(4).map(|c| c[3] > 0.5).collect(),
            nan_pixels,
        }
    }

    /// A scene probe's record of this frame: the picture under `image` and the
    /// count of NaN or infinite pixels under `nan_pixels`, as
    /// [`crate::grading::scene_picture`] reads them.
    pub fn record(
        &self,
        r: &crate::lab::Run,
    ) -> Result<crate::grading::Record, crate::grading::Failure> {
        let mut rec = r.record();
        rec.put_image(r.dir, "image", self.image.clone())?;
        Ok(rec.with("nan_pixels", vec![self.nan_pixels as f32]))
    }
}

/// The values of an image `width` wide (GL's order) at `pixels`, in their
/// order, flattened: what a probe records of a frame at the pixels it grades.
pub fn at_pixels<const N: usize>(
    pixels: impl Iterator<Item = (u32, u32)>,
    width: u32,
    value: impl Fn(usize) -> [f32; N],
) -> Vec<f32> {
    pixels
        .flat_map(|(x, y)| value((y * width + x) as usize))
        .collect()
}

/// The scene `draw` draws into a float target of `size`, read back.
pub fn frame(gl: &Context, size: (u32, u32), draw: impl FnOnce()) -> crate::Result<Frame> {
    let colour = crate::core::render_rgba32f(gl, size, draw)?;
    Ok(Frame::of(&colour, size))
}

/// An environment lab's scene, prepared: it draws itself from a camera.
pub trait Drawn {
    /// Draws the scene from `camera` into `viewport` (x, y, w, h) of the bound target.
    fn draw_view(&self, camera: &OrbitCamera, viewport: [i32; 4]);

    /// The scene from `camera` into a float target of `size`, read back.
    fn render(&self, gl: &Context, camera: &OrbitCamera, size: (u32, u32)) -> crate::Result<Frame> {
        frame(gl, size, || {
            self.draw_view(camera, [0, 0, size.0 as i32, size.1 as i32])
        })
    }
}

/// Draws `mesh` over what the target holds: depth test `GL_LESS` with depth
/// writes, back faces (counter-clockwise front faces) culled, culling disabled
/// again after.
pub fn draw_object(gl: &Context, mesh: &GpuMesh) {
    if crate::lab::background::hides_objects() {
        return;
    }
    // SAFETY: plain state on the current context.
    unsafe {
        gl.enable(glow::DEPTH_TEST);
        gl.depth_func(glow::LESS);
        gl.depth_mask(true);
        gl.enable(glow::CULL_FACE);
        gl.front_face(glow::CCW);
        gl.cull_face(glow::BACK);
    }
    mesh.draw();
    // SAFETY: as above.
    unsafe { gl.disable(glow::CULL_FACE) };
}

/// Linear radiance (exposure applied) to an 8-bit sRGB pixel: clamped, the
/// sRGB transfer function (IEC 61966-2-1), rounded. NaN shows as magenta.
pub fn display(c: Vec3) -> [u8; 3] {
    if !c.is_finite() {
        return [255, 0, 255];
    }
    c.to_array().map(|v| {
        let v = v.clamp(0.0, 1.0);
        let e = if v <= 0.003_130_8 {
            v * 12.92
        } else {
            1.055 * v.powf(1.0 / 2.4) - 0.055
        };
        (e * 255.0).round() as u8
    })
}

/// The background of a cube map bound on unit 0, on the far plane where
/// nothing covers it (`GL_LEQUAL`, depth writes off), drawn by `sky` (the
/// scaffold's `sky.vert`/`sky.frag` with `CUBE_MAP`) with an attribute-less `vao`.
pub fn draw_sky(
    gl: &Context,
    sky: &Program,
    vao: glow::VertexArray,
    view: Mat4,
    projection: Mat4,
    exposure: f32,
) {
    sky.bind();
    sky.set_f32("u_exposure", exposure);
    sky.set_mat3("u_world_to_view", rotation(view));
    sky.set_mat4(
        "u_sky_inverse",
        (projection * Mat4::from_mat3(rotation(view))).inverse(),
    );
    sky.set_i32("u_cube", 0);
    // SAFETY: plain state; the VAO belongs to this context.
    unsafe {
        gl.enable(glow::DEPTH_TEST);
        gl.depth_func(glow::LEQUAL);
        gl.depth_mask(false);
        gl.bind_vertex_array(Some(vao));
        gl.draw_arrays(glow::TRIANGLES, 0, 3);
        gl.bind_vertex_array(None);
        gl.depth_mask(true);
        gl.depth_func(glow::LESS);
    }
}
