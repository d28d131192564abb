//! The composite of the two sides: each drawn into its own framebuffer, then
//! the exercise, the reference or their difference drawn into the window's viewport;
//! and a picture drawn flat.

use crate::core::shader::ShaderSpec;
use crate::core::{Framebuffer, Program, Texture2d};
use crate::text::Msg;
use crate::Context;
use glam::Vec2;
use glow::HasContext;

#[derive(Clone, Copy, PartialEq, Eq, Debug, Default)]
pub enum View {
    #[default]
    Exercise,
    Reference,
    Difference,
}

#[derive(Default)]
pub struct CompareView {
    pub view: View,
    targets: Option<(Framebuffer, Framebuffer)>,
    composite: Option<Program>,
    vao: Option<glow::VertexArray>,
}

impl CompareView {
    /// The three views as buttons, and their keys.
    pub fn panel(&mut self, ui: &mut egui::Ui) {
        let v = &mut self.view;
        ui.label(Msg::View.text());
        ui.selectable_value(v, View::Exercise, Msg::ViewExercise.text());
        ui.selectable_value(v, View::Reference, Msg::ViewReference.text());
        ui.selectable_value(v, View::Difference, Msg::ViewDifference.text());
        ui.input(|i| {
            for (key, view) in [
                (egui::Key::E, View::Exercise),
                (egui::Key::R, View::Reference),
                (egui::Key::D, View::Difference),
            ] {
                if i.key_pressed(key) {
                    *v = view;
                }
            }
        });
    }

    /// Draws side 0 (the exercise) and side 1 (the reference) with `draw_side`
    /// into framebuffers of the viewport's size (bound, viewport set, cleared to
    /// black), then the
    /// chosen view into the viewport `(x, y, w, h)` of the default framebuffer.
    pub fn draw(
        &mut self,
        gl: &Context,
        (x, y, w, h): (i32, i32, i32, i32),
        mut draw_side: impl FnMut(usize),
    ) -> Result<(), String> {
        // SAFETY: plain GL calls on the current context: the whole window cleared.
        unsafe {
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            gl.viewport(0, 0, x + w, y + h);
            gl.clear_color(0.1, 0.1, 0.12, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
        let stale = self
            .targets
            .as_ref()
            .is_none_or(|(t, _)| (t.width, t.height) != (w as u32, h as u32));
        if stale {
            let make = || Framebuffer::new(gl, w as u32, h as u32, false).map_err(|e| e.0);
            self.targets = Some((make()?, make()?));
        }
        if self.composite.is_none() {
            let dir = crate::assets::shader_dir();
            let spec = ShaderSpec {
                stages: &[
                    (glow::VERTEX_SHADER, dir.join("common/fullscreen.vert")),
                    (glow::FRAGMENT_SHADER, dir.join("common/composite.frag")),
                ],
                defines: &[],
                search: std::slice::from_ref(&dir),
            };
            self.composite = Some(Program::new(gl, &spec).map_err(|e| e.0)?);
            // SAFETY: a VAO for the attribute-less fullscreen triangle.
            self.vao = unsafe { gl.create_vertex_array().ok() };
        }
        let (Some((ta, tb)), Some(prog)) = (&self.targets, &self.composite) else {
            return Ok(());
        };
        for (i, target) in [ta, tb].into_iter().enumerate() {
            target.bind();
            // SAFETY: clearing the framebuffer just bound.
            unsafe {
                gl.clear_color(0.0, 0.0, 0.0, 1.0);
                gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
            }
            draw_side(i);
        }
        // SAFETY: plain GL calls; the textures belong to the framebuffers just drawn.
        unsafe {
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            gl.viewport(x, y, w, h);
            gl.disable(glow::DEPTH_TEST);
            gl.disable(glow::CULL_FACE);
            prog.bind();
            gl.active_texture(glow::TEXTURE0);
            gl.bind_texture(glow::TEXTURE_2D, Some(ta.color));
            gl.active_texture(glow::TEXTURE1);
            gl.bind_texture(glow::TEXTURE_2D, Some(tb.color));
            prog.set_i32("u_a", 0);
            prog.set_i32("u_b", 1);
            prog.set_i32("u_mode", self.view as i32);
            gl.uniform_2_i32(gl.get_uniform_location(prog.raw, "u_origin").as_ref(), x, y);
            gl.bind_vertex_array(self.vao);
            gl.draw_arrays(glow::TRIANGLES, 0, 3);
            gl.bind_vertex_array(None);
            gl.active_texture(glow::TEXTURE0);
        }
        Ok(())
    }
}

/// A picture (a map, a stencil buffer) drawn flat, fitted into the bound
/// framebuffer of size `(w, h)`; `image` holds its program, compiled on first use.
pub fn draw_flat(
    gl: &Context,
    image: &mut Option<(Program, glow::VertexArray)>,
    notes: &mut Vec<String>,
    tex: Option<&Texture2d>,
    (w, h): (i32, i32),
) {
    draw_flat_at(gl, image, notes, tex, (0, 0, w, h));
}

/// [`draw_flat`] into the viewport `(x, y, w, h)` of the bound framebuffer.
pub fn draw_flat_at(
    gl: &Context,
    image: &mut Option<(Program, glow::VertexArray)>,
    notes: &mut Vec<String>,
    tex: Option<&Texture2d>,
    (x, y, w, h): (i32, i32, i32, i32),
) {
    if image.is_none() {
        let dir = crate::assets::shader_dir();
        let spec = ShaderSpec {
            stages: &[
                (glow::VERTEX_SHADER, dir.join("common/fullscreen.vert")),
                (glow::FRAGMENT_SHADER, dir.join("common/image.frag")),
            ],
            defines: &[],
            search: std::slice::from_ref(&dir),
        };
        // SAFETY: a VAO for the attribute-less fullscreen triangle.
        let vao = unsafe { gl.create_vertex_array() };
        match (Program::new(gl, &spec), vao) {
            (Ok(p), Ok(v)) => *image = Some((p, v)),
            (Err(e), _) => notes.push(e.0),
            (_, Err(e)) => notes.push(e),
        }
    }
    // SAFETY: plain GL calls on the current context.
    unsafe {
        gl.viewport(x, y, w, h);
        gl.clear_color(0.1, 0.1, 0.12, 1.0);
        gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
    }
    let (Some((prog, vao)), Some(tex)) = (&*image, tex) else {
        return;
    };
    prog.bind();
    tex.bind(0);
    prog.set_i32("u_image", 0);
    prog.set_vec2("u_viewport", Vec2::new(w as f32, h as f32));
    prog.set_vec2(
        "u_image_size",
        Vec2::new(tex.width as f32, tex.height as f32),
    );
    // SAFETY: as above.
    unsafe {
        gl.disable(glow::DEPTH_TEST);
        gl.bind_vertex_array(Some(*vao));
        gl.draw_arrays(glow::TRIANGLES, 0, 3);
        gl.bind_vertex_array(None);
    }
}
