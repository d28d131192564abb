//! Lab `glossy_reflections`, reference solution. The same file as
//! `exercises/glossy_reflections/src/lib.rs`, completed.

use framework::glam::{Vec2, Vec3};
use framework::glow::{self, HasContext};
use framework::labs::glossy_reflections::{PrefilterTarget, Tasks};
use framework::Context;
use std::f32::consts::PI;

pub struct Solution;

fn spherical(cos_theta: f32, phi: f32) -> Vec3 {
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta)
}

impl Tasks for Solution {
    fn radical_inverse(&self, i: u32) -> f32 {
        // Bit k of i becomes bit 31 - k: the fraction's first digit is i's last.
        (i.reverse_bits() as f64 / 4_294_967_296.0) as f32
    }

    fn phong_lobe(&self, u: Vec2, exponent: f32) -> (Vec3, f32) {
        let c = (1.0 - u.x).powf(1.0 / (exponent + 1.0));
        let pdf = (exponent + 1.0) / (2.0 * PI) * c.powf(exponent);
        (spherical(c, 2.0 * PI * u.y), pdf)
    }

    fn ggx_lobe(&self, u: Vec2, alpha: f32, v: Vec3) -> (Vec3, f32) {
        let a2 = alpha * alpha;
        let c = ((1.0 - u.x) / (1.0 + (a2 - 1.0) * u.x)).max(0.0).sqrt();
        let h = spherical(c, 2.0 * PI * u.y);
        let vh = v.dot(h);
        let t = c * c * (a2 - 1.0) + 1.0;
        let d = a2 / (PI * t * t);
        // The Jacobian of l = reflect(-v, h): dω_h / dω_l = 1 / (4 |v·h|).
        (2.0 * vh * h - v, d * c / (4.0 * vh.abs()))
    }

    fn roughness_of_level(&self, level: u32, levels: u32) -> f32 {
        if levels <= 1 {
            return 0.0;
        }
        level as f32 / (levels - 1) as f32
    }

    fn prefilter_passes(
        &self,
        gl: &Context,
        target: &PrefilterTarget,
        draw: &mut dyn FnMut(usize, u32),
        main_viewport: [i32; 4],
    ) {
        // SAFETY: the target's objects, on the current context.
        unsafe {
            gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(target.fbo));
            for level in 0..target.levels {
                let size = (target.size >> level).max(1) as i32;
                for face in 0..6 {
                    // The slide's last argument: the MIP level written.
                    gl.framebuffer_texture_2d(
                        glow::DRAW_FRAMEBUFFER,
                        glow::COLOR_ATTACHMENT0,
                        glow::TEXTURE_CUBE_MAP_POSITIVE_X + face as u32,
                        Some(target.cube),
                        level as i32,
                    );
                    gl.viewport(0, 0, size, size);
                    draw(face, level);
                }
            }
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            let [x, y, w, h] = main_viewport;
            gl.viewport(x, y, w, h);
        }
    }
}
