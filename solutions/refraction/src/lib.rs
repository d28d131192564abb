//! Lab `refraction`, reference solution. The same file as
//! `exercises/refraction/src/lib.rs`, completed.

use framework::glam::Vec3;
use framework::glow::{self, HasContext};
use framework::labs::refraction::{BackTarget, Tasks};
use framework::Context;

pub struct Solution;

/// `cos θ₂` by Snell's law, `None` past the critical angle.
fn cos_transmitted(cos_theta: f32, n1: f32, n2: f32) -> Option<f32> {
    let s2 = (n1 / n2).powi(2) * (1.0 - cos_theta * cos_theta);
    (s2 <= 1.0).then(|| (1.0 - s2).sqrt())
}

impl Tasks for Solution {
    fn refract(&self, v: Vec3, n: Vec3, i: f32) -> Option<Vec3> {
        if i == 1.0 {
            // No bend; in f32, 1 + (w - 1)(w + 1) cancels at grazing incidence.
            return Some(-v);
        }
        let w = i * v.dot(n);
        let radicand = 1.0 + (w - i) * (w + i);
        if radicand < 0.0 {
            return None;
        }
        Some((w - radicand.sqrt()) * n - i * v)
    }

    fn schlick(&self, cos_theta: f32, n1: f32, n2: f32) -> f32 {
        let f0 = ((n1 - n2) / (n1 + n2)).powi(2);
        // Leaving the denser medium, the angle on the air's side is the transmitted one.
        let c = if n1 <= n2 {
            cos_theta
        } else {
            match cos_transmitted(cos_theta, n1, n2) {
                Some(c) => c,
                None => return 1.0,
            }
        };
        f0 + (1.0 - f0) * (1.0 - c).powi(5)
    }

    fn fresnel(&self, cos_theta: f32, n1: f32, n2: f32) -> f32 {
        let Some(ct) = cos_transmitted(cos_theta, n1, n2) else {
            return 1.0;
        };
        let ci = cos_theta;
        let rs = ((n1 * ci - n2 * ct) / (n1 * ci + n2 * ct)).powi(2);
        let rp = ((n1 * ct - n2 * ci) / (n1 * ct + n2 * ci)).powi(2);
        (rs + rp) / 2.0
    }

    fn draw_back_faces(
        &self,
        gl: &Context,
        target: &BackTarget,
        main_viewport: [i32; 4],
        draw: &mut dyn FnMut(),
    ) {
        // SAFETY: the target's objects belong to this context.
        unsafe {
            gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(target.fbo));
            gl.viewport(0, 0, target.width as i32, target.height as i32);
            gl.clear_color(0.0, 0.0, 0.0, 0.0);
            gl.clear_depth_f32(1.0);
            gl.depth_mask(true);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
            gl.enable(glow::DEPTH_TEST);
            gl.depth_func(glow::LESS);
            gl.enable(glow::CULL_FACE);
            gl.cull_face(glow::FRONT);
        }
        draw();
        // SAFETY: plain state on the current context.
        unsafe {
            gl.cull_face(glow::BACK);
            gl.disable(glow::CULL_FACE);
            gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, None);
            let [x, y, w, h] = main_viewport;
            gl.viewport(x, y, w, h);
        }
    }
}
