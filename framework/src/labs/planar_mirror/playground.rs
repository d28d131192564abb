//! The stencil playground: overlapping quads drawn with any `glStencilFunc` and
//! `glStencilOp`, at chosen depths, and the stencil buffer read back; beside it a
//! CPU model of the same rules (the OpenGL 4.5 core specification, §17.3.3 and
//! §17.3.5), so that what the driver does is checked, not assumed.

use crate::core::{Framebuffer, GpuMesh};
use crate::geometry::MeshData;
use crate::grading::Failure;
use crate::Context;
use glam::{Mat4, Vec2, Vec3, Vec4};
use glow::HasContext;

pub const FUNCS: [(u32, &str); 8] = [
    (glow::NEVER, "NEVER"),
    (glow::LESS, "LESS"),
    (glow::LEQUAL, "LEQUAL"),
    (glow::GREATER, "GREATER"),
    (glow::GEQUAL, "GEQUAL"),
    (glow::EQUAL, "EQUAL"),
    (glow::NOTEQUAL, "NOTEQUAL"),
    (glow::ALWAYS, "ALWAYS"),
];

pub const OPS: [(u32, &str); 8] = [
    (glow::KEEP, "KEEP"),
    (glow::ZERO, "ZERO"),
    (glow::REPLACE, "REPLACE"),
    (glow::INCR, "INCR"),
    (glow::DECR, "DECR"),
    (glow::INVERT, "INVERT"),
    (glow::INCR_WRAP, "INCR_WRAP"),
    (glow::DECR_WRAP, "DECR_WRAP"),
];

/// One quad drawn with its stencil state. `rect` in normalised device coordinates
/// `[-1, 1]²`, `depth` in `[-1, 1]` (the depth test is `GL_LESS` against what
/// earlier quads wrote; the buffer starts at the far plane). The model samples
/// pixel centres exactly; the rasteriser snaps vertices to its sub-pixel grid, so
/// the two agree when edges lie on pixel boundaries.
#[derive(Debug, Clone, Copy)]
pub struct Draw {
    pub rect: (Vec2, Vec2),
    pub depth: f32,
    pub func: u32,
    pub reference: i32,
    pub mask: u32,
    /// `(sfail, dpfail, dppass)`.
    pub ops: (u32, u32, u32),
}

/// `glStencilFunc(func, reference, mask)` and `glStencilOp(ops.0, ops.1, ops.2)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StencilState {
    pub func: u32,
    pub reference: i32,
    pub mask: u32,
    /// `(sfail, dpfail, dppass)`.
    pub ops: (u32, u32, u32),
}

impl StencilState {
    /// A quad drawn with this state.
    pub fn draw(&self, rect: (Vec2, Vec2), depth: f32) -> Draw {
        Draw {
            rect,
            depth,
            func: self.func,
            reference: self.reference,
            mask: self.mask,
            ops: self.ops,
        }
    }
}

/// The stencil test of the specification: `(ref & mask) func (stencil & mask)`.
pub fn passes(func: u32, reference: i32, mask: u32, stencil: u8) -> bool {
    let r = (reference.clamp(0, 255) as u32) & mask;
    let s = stencil as u32 & mask;
    match func {
        glow::NEVER => false,
        glow::LESS => r < s,
        glow::LEQUAL => r <= s,
        glow::GREATER => r > s,
        glow::GEQUAL => r >= s,
        glow::EQUAL => r == s,
        glow::NOTEQUAL => r != s,
        _ => true,
    }
}

/// The stencil operation of the specification on an 8-bit buffer.
pub fn apply(op: u32, reference: i32, stencil: u8) -> u8 {
    match op {
        glow::ZERO => 0,
        glow::REPLACE => reference.clamp(0, 255) as u8,
        glow::INCR => stencil.saturating_add(1),
        glow::DECR => stencil.saturating_sub(1),
        glow::INVERT => !stencil,
        glow::INCR_WRAP => stencil.wrapping_add(1),
        glow::DECR_WRAP => stencil.wrapping_sub(1),
        _ => stencil,
    }
}

/// The stencil buffer after `draws`, by the CPU model, `size` pixels, top-down.
pub fn model(draws: &[Draw], size: (u32, u32)) -> image::GrayImage {
    let (w, h) = size;
    let mut stencil = vec![0u8; (w * h) as usize];
    let mut depth = vec![1.0f32; (w * h) as usize];
    for d in draws {
        for y in 0..h {
            for x in 0..w {
                // Pixel centres in NDC; GL's rows are bottom-up.
                let p = Vec2::new(
                    (x as f32 + 0.5) / w as f32 * 2.0 - 1.0,
                    (y as f32 + 0.5) / h as f32 * 2.0 - 1.0,
                );
                if p.cmplt(d.rect.0).any() || p.cmpge(d.rect.1).any() {
                    continue;
                }
                let i = ((h - 1 - y) * w + x) as usize;
                let z = d.depth * 0.5 + 0.5;
                let op = if !passes(d.func, d.reference, d.mask, stencil[i]) {
                    d.ops.0
                } else if z >= depth[i] {
                    d.ops.1
                } else {
                    depth[i] = z;
                    d.ops.2
                };
                stencil[i] = apply(op, d.reference, stencil[i]);
            }
        }
    }
    image::GrayImage::from_raw(w, h, stencil).expect("sized")
}

/// The same draws on the GL, read back; `glsl`: the solution's GLSL folder.
pub fn render(
    gl: &Context,
    glsl: &std::path::Path,
    draws: &[Draw],
    size: (u32, u32),
) -> Result<image::GrayImage, Failure> {
    let prog = super::passes::program(gl, glsl)?;
    let quad = MeshData {
        positions: vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ],
        normals: vec![Vec3::Z; 4],
        uvs: vec![Vec2::ZERO; 4],
        indices: vec![[0, 1, 2], [0, 2, 3]],
        tangents: None,
    };
    let mesh = GpuMesh::new(gl, &quad)?;
    let fb = Framebuffer::new(gl, size.0, size.1, false)?;
    fb.bind();
    prog.bind();
    prog.set_mat4("u_projection", Mat4::IDENTITY);
    prog.set_vec4("u_clip_plane", Vec4::W);
    prog.set_i32("u_flat", 1);
    prog.set_f32("u_alpha", 1.0);
    prog.set_vec3("u_albedo", Vec3::ONE);
    // SAFETY: plain state calls on the current context.
    unsafe {
        gl.disable(glow::CULL_FACE);
        gl.enable(glow::DEPTH_TEST);
        gl.depth_func(glow::LESS);
        gl.enable(glow::STENCIL_TEST);
        gl.stencil_mask(0xFF);
        gl.clear_stencil(0);
        gl.clear_depth_f32(1.0);
        gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT | glow::STENCIL_BUFFER_BIT);
    }
    for d in draws {
        let (lo, hi) = d.rect;
        // The unit quad onto the rectangle, at the draw's depth.
        let m =
            Mat4::from_translation(lo.extend(d.depth)) * Mat4::from_scale((hi - lo).extend(1.0));
        prog.set_mat4("u_view", m);
        // SAFETY: as above.
        unsafe {
            gl.stencil_func(d.func, d.reference, d.mask);
            gl.stencil_op(d.ops.0, d.ops.1, d.ops.2);
        }
        mesh.draw();
    }
    // SAFETY: as above.
    unsafe {
        gl.disable(glow::STENCIL_TEST);
        gl.enable(glow::CULL_FACE);
    }
    let out = fb.read_stencil();
    // SAFETY: unbinding on the current context.
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
    Ok(out)
}

/// A stencil image for people: 0 black, 255 white, levels in between spread out
/// (`× 32` wraps) so that small counts are told apart.
pub fn visible(stencil: &image::GrayImage) -> image::RgbaImage {
    image::RgbaImage::from_fn(stencil.width(), stencil.height(), |x, y| {
        let v = stencil.get_pixel(x, y)[0];
        let c = if v == 255 {
            255
        } else {
            (v as u32 * 32).min(254) as u8
        };
        image::Rgba([c, c, (c / 2).saturating_add(v.min(1) * 60), 255])
    })
}

/// The size of the counter probe's buffer.
pub const COUNTER_SIZE: (u32, u32) = (64, 48);

/// The quads of the counter probe (task 4): overlapping, at depths in every order
/// (some behind what is already drawn), edges on pixel boundaries; then 300 copies
/// of the whole screen, which a counter must survive.
pub fn counter_quads() -> (Vec<(Vec2, Vec2, f32)>, usize) {
    let mut rng = crate::rng::Rng::new(43);
    let px = Vec2::new(2.0 / COUNTER_SIZE.0 as f32, 2.0 / COUNTER_SIZE.1 as f32);
    let snap = |v: Vec2| (v / px).round() * px;
    let quads = (0..12)
        .map(|_| {
            let a = rng.vec2(-1.0, 0.5);
            (snap(a), snap(a + rng.vec2(0.3, 1.0)), rng.range(-0.9, 0.9))
        })
        .collect();
    (quads, 300)
}

/// How many of `quads` cover each pixel (top-down rows), by pixel centres.
pub fn coverage_counts(quads: &[(Vec2, Vec2, f32)], size: (u32, u32)) -> Vec<u32> {
    let (w, h) = size;
    let mut out = vec![0u32; (w * h) as usize];
    for y in 0..h {
        for x in 0..w {
            let p = Vec2::new(
                (x as f32 + 0.5) / w as f32 * 2.0 - 1.0,
                (y as f32 + 0.5) / h as f32 * 2.0 - 1.0,
            );
            out[((h - 1 - y) * w + x) as usize] = quads
                .iter()
                .filter(|(lo, hi, _)| p.cmpge(*lo).all() && p.cmplt(*hi).all())
                .count() as u32;
        }
    }
    out
}
