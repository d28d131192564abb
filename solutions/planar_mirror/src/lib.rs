//! Lab `planar_mirror`, reference solution. The same file as
//! `exercises/planar_mirror/src/lib.rs`, completed.

use framework::glam::{Mat3, Mat4, Quat, Vec3, Vec4};
use framework::glow::{self, HasContext};
use framework::labs::planar_mirror::playground::StencilState;
use framework::labs::planar_mirror::{Passes, Tasks};
use framework::Context;

pub struct Solution;

impl Tasks for Solution {
    fn reflection_by_frame(&self, n: Vec3, p: Vec3) -> Option<Mat4> {
        // R(n, y): the rotation about n × y by the angle between them. At n = ±y
        // that axis is zero: at +y the angle is 0 (R = I); at -y any horizontal
        // axis takes n to y in a half turn, and each gives the same M.
        let axis = n.cross(Vec3::Y);
        let r = if axis.length_squared() < 1e-12 {
            if n.y > 0.0 {
                Quat::IDENTITY
            } else {
                Quat::from_axis_angle(Vec3::X, std::f32::consts::PI)
            }
        } else {
            // atan2 keeps its precision where acos(n·y) loses it, near ±y.
            Quat::from_axis_angle(axis.normalize(), axis.length().atan2(n.dot(Vec3::Y)))
        };
        let f = Mat4::from_quat(r) * Mat4::from_translation(-p);
        Some(f.inverse() * Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0)) * f)
    }

    fn reflection_direct(&self, n: Vec3, p: Vec3) -> Mat4 {
        let l = Mat3::IDENTITY - 2.0 * Mat3::from_cols(n * n.x, n * n.y, n * n.z);
        Mat4::from_cols(
            l.x_axis.extend(0.0),
            l.y_axis.extend(0.0),
            l.z_axis.extend(0.0),
            (2.0 * p.dot(n) * n).extend(1.0),
        )
    }

    fn reflected_view(&self, view: Mat4, m: Mat4) -> Mat4 {
        // A point is mirrored first, then seen: view · M.
        view * m
    }

    fn clip_plane(&self, n: Vec3, p: Vec3) -> Vec4 {
        n.extend(-n.dot(p))
    }

    fn draw_with_mirror(&self, gl: &Context, passes: &mut dyn Passes) {
        // SAFETY: state calls on the current context, as on the slide "Exemple du miroir".
        unsafe {
            gl.stencil_func(glow::ALWAYS, 1, 255);
            gl.stencil_op(glow::KEEP, glow::KEEP, glow::REPLACE);
            gl.enable(glow::STENCIL_TEST);
            gl.color_mask(false, false, false, false);
            gl.depth_mask(false);
        }
        passes.mirror_polygon(); // in the stencil only
                                 // SAFETY: as above.
        unsafe {
            gl.color_mask(true, true, true, true);
            gl.depth_mask(true);
            gl.stencil_func(glow::EQUAL, 1, 255);
            gl.stencil_op(glow::KEEP, glow::KEEP, glow::KEEP);
            // M has determinant -1: it turns counter-clockwise faces clockwise.
            gl.front_face(glow::CW);
            gl.enable(glow::CLIP_DISTANCE0);
        }
        passes.reflected_scene();
        // SAFETY: as above.
        unsafe {
            gl.disable(glow::CLIP_DISTANCE0);
            gl.front_face(glow::CCW);
            gl.disable(glow::STENCIL_TEST);
            gl.enable(glow::BLEND);
            gl.blend_func(glow::SRC_ALPHA, glow::ONE_MINUS_SRC_ALPHA);
        }
        passes.mirror_surface(); // blended over the reflection, and into the depth buffer
                                 // SAFETY: as above.
        unsafe { gl.disable(glow::BLEND) };
        passes.scene();
    }

    fn coverage_counter(&self) -> StencilState {
        StencilState {
            // Every fragment passes the stencil test...
            func: glow::ALWAYS,
            reference: 0,
            mask: 255,
            // ...and counts, whether its depth test passes or fails; INCR stops at
            // 255 where INCR_WRAP would start again from 0.
            ops: (glow::KEEP, glow::INCR, glow::INCR),
        }
    }
}
