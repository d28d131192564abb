//! 2D textures. The colour space is always chosen by the caller: albedo is sRGB,
//! a normal map is data and must be linear (an sRGB decode would bend every normal).

use super::mesh::as_bytes;
use crate::{err, Context, Result};
use glow::HasContext;
use std::path::Path;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColorSpace {
    Linear,
    Srgb,
}

pub struct Texture2d {
    pub raw: glow::Texture,
    pub width: u32,
    pub height: u32,
    gl: Context,
}

impl Texture2d {
    /// An RGBA8 texture with mipmaps, repeat wrapping and trilinear filtering.
    pub fn from_rgba8(gl: &Context, img: &image::RgbaImage, space: ColorSpace) -> Result<Self> {
        let internal = match space {
            ColorSpace::Linear => glow::RGBA8,
            ColorSpace::Srgb => glow::SRGB8_ALPHA8,
        };
        Self::upload(
            gl,
            img.width(),
            img.height(),
            internal,
            glow::UNSIGNED_BYTE,
            img.as_raw(),
        )
    }

    /// An RGBA32F texture: exact values, for tests that must not quantise.
    pub fn from_rgba32f(gl: &Context, width: u32, height: u32, data: &[f32]) -> Result<Self> {
        if data.len() != (width * height * 4) as usize {
            return Err(err!(
                "RGBA32F texture {width}x{height} needs {} floats, got {}",
                width * height * 4,
                data.len()
            ));
        }
        Self::upload(
            gl,
            width,
            height,
            glow::RGBA32F,
            glow::FLOAT,
            as_bytes(data),
        )
    }

    /// Loads a PNG or JPEG; the file name is in every error.
    pub fn load(gl: &Context, path: &Path, space: ColorSpace) -> Result<Self> {
        let img = image::open(path)
            .map_err(|e| err!("{}: cannot load image: {e}", crate::assets::display(path)))?;
        Self::from_rgba8(gl, &img.to_rgba8(), space)
    }

    fn upload(
        gl: &Context,
        width: u32,
        height: u32,
        internal: u32,
        ty: u32,
        bytes: &[u8],
    ) -> Result<Self> {
        // SAFETY: the texture is created and bound on the current context.
        unsafe {
            let raw = gl
                .create_texture()
                .map_err(|e| err!("glGenTextures: {e}"))?;
            gl.bind_texture(glow::TEXTURE_2D, Some(raw));
            gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 1);
            gl.tex_image_2d(
                glow::TEXTURE_2D,
                0,
                internal as i32,
                width as i32,
                height as i32,
                0,
                glow::RGBA,
                ty,
                glow::PixelUnpackData::Slice(Some(bytes)),
            );
            gl.generate_mipmap(glow::TEXTURE_2D);
            gl.tex_parameter_i32(
                glow::TEXTURE_2D,
                glow::TEXTURE_MIN_FILTER,
                glow::LINEAR_MIPMAP_LINEAR as i32,
            );
            gl.tex_parameter_i32(
                glow::TEXTURE_2D,
                glow::TEXTURE_MAG_FILTER,
                glow::LINEAR as i32,
            );
            gl.tex_parameter_i32(glow::TEXTURE_2D, glow::TEXTURE_WRAP_S, glow::REPEAT as i32);
            gl.tex_parameter_i32(glow::TEXTURE_2D, glow::TEXTURE_WRAP_T, glow::REPEAT as i32);
            Ok(Self {
                raw,
                width,
                height,
                gl: gl.clone(),
            })
        }
    }

    /// Nearest filtering, no mipmaps: texel-exact reads for probes.
    pub fn set_nearest(&self) {
        self.set_filter(glow::NEAREST);
    }

    /// Bilinear between texel centres, no mipmaps: the filter a CPU reference
    /// reproduces exactly.
    pub fn set_bilinear(&self) {
        self.set_filter(glow::LINEAR);
    }

    /// `GL_CLAMP_TO_EDGE` both ways: an atlas, whose far edge is no neighbour.
    pub fn set_clamp_to_edge(&self) {
        self.set_both(
            [glow::TEXTURE_WRAP_S, glow::TEXTURE_WRAP_T],
            glow::CLAMP_TO_EDGE,
        );
    }

    fn set_filter(&self, filter: u32) {
        self.set_both([glow::TEXTURE_MIN_FILTER, glow::TEXTURE_MAG_FILTER], filter);
    }

    /// Two parameters (the two filters, the two wraps) set to one value.
    fn set_both(&self, names: [u32; 2], value: u32) {
        // SAFETY: the texture belongs to this context.
        unsafe {
            self.gl.bind_texture(glow::TEXTURE_2D, Some(self.raw));
            for p in names {
                self.gl.tex_parameter_i32(glow::TEXTURE_2D, p, value as i32);
            }
        }
    }

    /// `glActiveTexture(GL_TEXTURE0 + unit); glBindTexture(GL_TEXTURE_2D, ...)`.
    pub fn bind(&self, unit: u32) {
        // SAFETY: the texture belongs to this context.
        unsafe {
            self.gl.active_texture(glow::TEXTURE0 + unit);
            self.gl.bind_texture(glow::TEXTURE_2D, Some(self.raw));
        }
    }
}

impl Drop for Texture2d {
    fn drop(&mut self) {
        // SAFETY: the texture belongs to this context.
        unsafe { self.gl.delete_texture(self.raw) }
    }
}
