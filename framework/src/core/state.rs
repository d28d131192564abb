//! A snapshot of the fixed-function state the labs' passes change: read in one
//! call, compared field by field, applied back. One list of that state, where
//! each check and each restore used to list it by hand.

use crate::Context;
use glow::HasContext;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GlState {
    pub stencil_test: bool,
    pub clip_distance0: bool,
    pub blend: bool,
    pub scissor_test: bool,
    pub depth_test: bool,
    /// `GL_CCW` or `GL_CW`.
    pub front_face: u32,
    pub depth_mask: bool,
    pub color_mask: [bool; 4],
    pub stencil_func: u32,
    pub stencil_ref: i32,
    /// The stencil function's mask, as GL keeps it (all ones by default).
    pub stencil_value_mask: u32,
    /// `glStencilOp`'s `(sfail, dpfail, dppass)`.
    pub stencil_ops: [u32; 3],
}

impl GlState {
    /// What every frame of the labs starts from and what a pass sequence must
    /// leave: no stencil test, clip distance, blending or scissor; depth test and
    /// writes on; counter-clockwise front faces; every colour channel written.
    pub const FRAME: Self = Self {
        stencil_test: false,
        clip_distance0: false,
        blend: false,
        scissor_test: false,
        depth_test: true,
        front_face: glow::CCW,
        depth_mask: true,
        color_mask: [true; 4],
        stencil_func: glow::ALWAYS,
        stencil_ref: 0,
        stencil_value_mask: 0xFF,
        stencil_ops: [glow::KEEP; 3],
    };

    pub fn read(gl: &Context) -> Self {
        // SAFETY: queries on the current context.
        unsafe {
            let mut mask = [0i32; 4];
            gl.get_parameter_i32_slice(glow::COLOR_WRITEMASK, &mut mask);
            Self {
                stencil_test: gl.is_enabled(glow::STENCIL_TEST),
                clip_distance0: gl.is_enabled(glow::CLIP_DISTANCE0),
                blend: gl.is_enabled(glow::BLEND),
                scissor_test: gl.is_enabled(glow::SCISSOR_TEST),
                depth_test: gl.is_enabled(glow::DEPTH_TEST),
                front_face: gl.get_parameter_i32(glow::FRONT_FACE) as u32,
                depth_mask: gl.get_parameter_i32(glow::DEPTH_WRITEMASK) != 0,
                color_mask: mask.map(|m| m != 0),
                stencil_func: gl.get_parameter_i32(glow::STENCIL_FUNC) as u32,
                stencil_ref: gl.get_parameter_i32(glow::STENCIL_REF),
                stencil_value_mask: gl.get_parameter_i32(glow::STENCIL_VALUE_MASK) as u32,
                stencil_ops: [
                    glow::STENCIL_FAIL,
                    glow::STENCIL_PASS_DEPTH_FAIL,
                    glow::STENCIL_PASS_DEPTH_PASS,
                ]
                .map(|q| gl.get_parameter_i32(q) as u32),
            }
        }
    }

    /// The state as a record keeps it: booleans as 0 or 1, enums and the
    /// reference value as they are (f32 holds them exactly), the mask's 8 bits
    /// (the stencil's, all a mask of GL's can act on).
    pub fn to_numbers(&self) -> Vec<f32> {
        let b = |on: bool| on as u8 as f32;
        let mut v = vec![
            b(self.stencil_test),
            b(self.clip_distance0),
            b(self.blend),
            b(self.scissor_test),
            b(self.depth_test),
            self.front_face as f32,
            b(self.depth_mask),
        ];
        v.extend(self.color_mask.map(b));
        v.extend([
            self.stencil_func as f32,
            self.stencil_ref as f32,
            (self.stencil_value_mask & 0xFF) as f32,
        ]);
        v.extend(self.stencil_ops.map(|o| o as f32));
        v
    }

    /// [`GlState::to_numbers`] read back; `None` unless `v` is such a record
    /// (its length, booleans 0 or 1, whole enums).
    pub fn from_numbers(v: &[f32]) -> Option<Self> {
        if v.len() != 17 || v.iter().any(|x| x.fract() != 0.0 || *x < 0.0) {
            return None;
        }
        let b = |i: usize| match v[i] {
            0.0 => Some(false),
            1.0 => Some(true),
            _ => None,
        };
        Some(Self {
            stencil_test: b(0)?,
            clip_distance0: b(1)?,
            blend: b(2)?,
            scissor_test: b(3)?,
            depth_test: b(4)?,
            front_face: v[5] as u32,
            depth_mask: b(6)?,
            color_mask: [b(7)?, b(8)?, b(9)?, b(10)?],
            stencil_func: v[11] as u32,
            stencil_ref: v[12] as i32,
            stencil_value_mask: v[13] as u32,
            stencil_ops: [v[14] as u32, v[15] as u32, v[16] as u32],
        })
    }

    /// Sets every field on `gl`.
    pub fn apply(&self, gl: &Context) {
        let set = |cap, on: bool| {
            // SAFETY: plain state calls on the current context.
            unsafe {
                if on {
                    gl.enable(cap)
                } else {
                    gl.disable(cap)
                }
            }
        };
        set(glow::STENCIL_TEST, self.stencil_test);
        set(glow::CLIP_DISTANCE0, self.clip_distance0);
        set(glow::BLEND, self.blend);
        set(glow::SCISSOR_TEST, self.scissor_test);
        set(glow::DEPTH_TEST, self.depth_test);
        let [r, g, b, a] = self.color_mask;
        // SAFETY: as above.
        unsafe {
            gl.front_face(self.front_face);
            gl.depth_mask(self.depth_mask);
            gl.color_mask(r, g, b, a);
            gl.stencil_func(self.stencil_func, self.stencil_ref, self.stencil_value_mask);
            let [fail, zfail, zpass] = self.stencil_ops;
            gl.stencil_op(fail, zfail, zpass);
        }
    }
}

/// The float internal formats a float colour texture may take: any of them is
/// right where a task asks for one (its handout names `GL_RGBA16F` or
/// `GL_RGB16F`).
pub const FLOAT_FORMATS: [u32; 4] = [glow::RGBA16F, glow::RGB16F, glow::RGBA32F, glow::RGB32F];

/// The name of a GL enum that a stencil, face or comparison state holds, as the
/// slides write it (`GL_ALWAYS`); another value in hexadecimal.
pub fn enum_name(e: u32) -> String {
    let known = [
        (glow::NEVER, "GL_NEVER"),
        (glow::LESS, "GL_LESS"),
        (glow::EQUAL, "GL_EQUAL"),
        (glow::LEQUAL, "GL_LEQUAL"),
        (glow::GREATER, "GL_GREATER"),
        (glow::NOTEQUAL, "GL_NOTEQUAL"),
        (glow::GEQUAL, "GL_GEQUAL"),
        (glow::ALWAYS, "GL_ALWAYS"),
        (glow::KEEP, "GL_KEEP"),
        (glow::ZERO, "GL_ZERO"),
        (glow::REPLACE, "GL_REPLACE"),
        (glow::INCR, "GL_INCR"),
        (glow::DECR, "GL_DECR"),
        (glow::INVERT, "GL_INVERT"),
        (glow::INCR_WRAP, "GL_INCR_WRAP"),
        (glow::DECR_WRAP, "GL_DECR_WRAP"),
        (glow::CW, "GL_CW"),
        (glow::CCW, "GL_CCW"),
    ];
    known
        .iter()
        .find(|(k, _)| *k == e)
        .map_or_else(|| format!("0x{e:04X}"), |(_, n)| n.to_string())
}
