//! Compiling and linking programs from `shaders/`, errors in the original file and line.

use super::preprocess::{self, Todo};
use crate::{err, Context, Result};
use glow::HasContext;
use std::path::PathBuf;

/// A linked program and the `labs_todo` markers found in its sources.
pub struct Program {
    pub raw: glow::Program,
    pub todos: Vec<Todo>,
    gl: Context,
}

/// What to compile: a stage, the file, and the `#define`s and include folders.
pub struct ShaderSpec<'a> {
    pub stages: &'a [(u32, PathBuf)],
    pub defines: &'a [String],
    pub search: &'a [PathBuf],
}

impl Program {
    pub fn new(gl: &Context, spec: &ShaderSpec) -> Result<Self> {
        let mut shaders = Vec::new();
        let mut todos = Vec::new();
        // SAFETY: every GL call below runs on the current context `gl`.
        unsafe {
            let program = gl
                .create_program()
                .map_err(|e| err!("glCreateProgram: {e}"))?;
            let cleanup = |shaders: &[glow::Shader]| {
                for &s in shaders {
                    gl.delete_shader(s);
                }
                gl.delete_program(program);
            };
            for (stage, path) in spec.stages {
                let src = preprocess::preprocess(path, gl.glsl, spec.defines, spec.search)
                    .inspect_err(|_| cleanup(&shaders))?;
                let shader = gl
                    .create_shader(*stage)
                    .map_err(|e| err!("glCreateShader: {e}"))?;
                gl.shader_source(shader, &src.text);
                gl.compile_shader(shader);
                shaders.push(shader);
                if !gl.get_shader_compile_status(shader) {
                    let log = preprocess::map_log(&gl.get_shader_info_log(shader), &src.files);
                    cleanup(&shaders);
                    return Err(err!(
                        "GLSL compile error in {}:\n{log}",
                        crate::assets::display(path)
                    ));
                }
                gl.attach_shader(program, shader);
                for t in src.todos {
                    if !todos.contains(&t) {
                        todos.push(t);
                    }
                }
            }
            gl.link_program(program);
            if !gl.get_program_link_status(program) {
                let log = gl.get_program_info_log(program);
                cleanup(&shaders);
                return Err(err!("GLSL link error: {log}"));
            }
            for s in shaders {
                gl.detach_shader(program, s);
                gl.delete_shader(s);
            }
            Ok(Self {
                raw: program,
                todos,
                gl: gl.clone(),
            })
        }
    }

    pub fn bind(&self) {
        // SAFETY: the program belongs to this context.
        unsafe { self.gl.use_program(Some(self.raw)) }
    }

    fn location(&self, name: &str) -> Option<glow::UniformLocation> {
        // SAFETY: the program belongs to this context.
        unsafe { self.gl.get_uniform_location(self.raw, name) }
    }

    pub fn set_mat4(&self, name: &str, m: glam::Mat4) {
        // SAFETY: the program is bound by the caller; a missing uniform is a no-op.
        unsafe {
            self.gl.uniform_matrix_4_f32_slice(
                self.location(name).as_ref(),
                false,
                &m.to_cols_array(),
            )
        }
    }

    pub fn set_mat3(&self, name: &str, m: glam::Mat3) {
        // SAFETY: as above.
        unsafe {
            self.gl.uniform_matrix_3_f32_slice(
                self.location(name).as_ref(),
                false,
                &m.to_cols_array(),
            )
        }
    }

    pub fn set_vec3(&self, name: &str, v: glam::Vec3) {
        // SAFETY: as above.
        unsafe {
            self.gl
                .uniform_3_f32(self.location(name).as_ref(), v.x, v.y, v.z)
        }
    }

    pub fn set_vec2(&self, name: &str, v: glam::Vec2) {
        // SAFETY: as above.
        unsafe {
            self.gl
                .uniform_2_f32(self.location(name).as_ref(), v.x, v.y)
        }
    }

    pub fn set_vec4(&self, name: &str, v: glam::Vec4) {
        // SAFETY: as above.
        unsafe {
            self.gl
                .uniform_4_f32(self.location(name).as_ref(), v.x, v.y, v.z, v.w)
        }
    }

    pub fn set_f32(&self, name: &str, v: f32) {
        // SAFETY: as above.
        unsafe { self.gl.uniform_1_f32(self.location(name).as_ref(), v) }
    }

    pub fn set_i32(&self, name: &str, v: i32) {
        // SAFETY: as above.
        unsafe { self.gl.uniform_1_i32(self.location(name).as_ref(), v) }
    }
}

impl Drop for Program {
    fn drop(&mut self) {
        // SAFETY: the program belongs to this context.
        unsafe { self.gl.delete_program(self.raw) }
    }
}
