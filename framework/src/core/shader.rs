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

/// Each stage of a program, preprocessed: what the driver compiles.
type Stages = Vec<(u32, PathBuf, preprocess::Source)>;

impl Program {
    /// Preprocesses, compiles and links `spec`. In a window's live mode
    /// ([`live::start`]), a program that compiled before and fails now is built
    /// again from its last sources that compiled, and the error is kept for
    /// the window to show ([`live::take_errors`]).
    pub fn new(gl: &Context, spec: &ShaderSpec) -> Result<Self> {
        let built = spec
            .stages
            .iter()
            .map(|(stage, path)| {
                let src = preprocess::preprocess(path, gl.glsl, spec.defines, spec.search)?;
                Ok((*stage, path.clone(), src))
            })
            .collect::<Result<Stages>>()
            .and_then(|stages| Self::link(gl, &stages).map(|p| (p, stages)));
        match built {
            Ok((program, stages)) => {
                live::compiled(spec, stages);
                Ok(program)
            }
            Err(e) => match live::failed(spec, &e) {
                Some(stages) => Self::link(gl, &stages),
                None => Err(e),
            },
        }
    }

    fn link(gl: &Context, stages: &Stages) -> Result<Self> {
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
            for (stage, path, src) in stages {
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
                for t in &src.todos {
                    if !todos.contains(t) {
                        todos.push(t.clone());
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

/// The windows' live reload: programs are remade whenever a shader file is
/// saved, and a save that does not compile must not blank the view. On the
/// window's thread only; graders and `labs render` never turn it on.
pub mod live {
    use super::{ShaderSpec, Stages};
    use std::cell::RefCell;
    use std::collections::HashMap;

    #[derive(Default)]
    struct Live {
        /// The last sources of each program that compiled, by its spec.
        good: HashMap<String, Stages>,
        /// The errors since the last [`take_errors`].
        errors: Vec<String>,
    }

    thread_local! {
        static LIVE: RefCell<Option<Live>> = const { RefCell::new(None) };
    }

    /// Turns live mode on for this thread.
    pub fn start() {
        LIVE.with(|l| *l.borrow_mut() = Some(Live::default()));
    }

    /// The compile and link errors since the last call, each once.
    pub fn take_errors() -> Vec<String> {
        LIVE.with(|l| {
            l.borrow_mut()
                .as_mut()
                .map(|l| std::mem::take(&mut l.errors))
                .unwrap_or_default()
        })
    }

    fn key(spec: &ShaderSpec) -> String {
        format!("{:?}|{:?}|{:?}", spec.stages, spec.defines, spec.search)
    }

    pub(super) fn compiled(spec: &ShaderSpec, stages: Stages) {
        LIVE.with(|l| {
            if let Some(l) = l.borrow_mut().as_mut() {
                l.good.insert(key(spec), stages);
            }
        });
    }

    /// Keeps `error`, and gives the program's last sources that compiled.
    pub(super) fn failed(spec: &ShaderSpec, error: &crate::Error) -> Option<Stages> {
        LIVE.with(|l| {
            let mut l = l.borrow_mut();
            let l = l.as_mut()?;
            if !l.errors.contains(&error.0) {
                l.errors.push(error.0.clone());
            }
            l.good.get(&key(spec)).cloned()
        })
    }
}
