//! The lab on the GPU: the maps as textures, the polygon and the curved meshes,
//! the displacement patches, and one program per variant, compiled when first drawn.

use super::maps::{Maps, TILE};
use super::scene::{self, Scene, Shape};
use super::{Settings, Variant};
use crate::core::shader::ShaderSpec;
use crate::core::texture::ColorSpace;
use crate::core::{owned, render_rgba8, Framebuffer, GpuMesh, Program, Texture2d};
use crate::grading::Failure;
use crate::labs::normal_mapping as nm;
use crate::Context;
use glam::{Vec2, Vec3};
use glow::HasContext;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// What a draw writes: the shaded colour, or (into a float target) the texture
/// coordinates or the world-space shading normal it used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Output {
    Color = 0,
    Uv = 1,
    Normal = 2,
}

pub struct GpuLab {
    gl: Context,
    glsl_dir: PathBuf,
    /// By variant, baseline, and (displacement only) whether the patches are a
    /// curved mesh's triangles rather than the polygon's squares.
    programs: HashMap<(Variant, bool, bool), Program>,
    polygon: GpuMesh,
    /// The sphere and the cylinder, or why they are not there: their tangent
    /// frames are the normal_mapping lab's tasks, the student's own in the
    /// students' edition, which may not be done yet.
    curved: Result<[GpuMesh; 2], Failure>,
    patches: (owned::VertexArray, owned::Buffer, i32),
    heights: Texture2d,
    albedo: Texture2d,
    normals: Texture2d,
}

/// The `tasks.glsl` functions a variant runs: a marked one among them means the
/// variant is not implemented yet.
pub fn needs(variant: Variant) -> &'static [&'static str] {
    match variant {
        Variant::NormalMap => &[],
        Variant::Bump => &["bump_normal"],
        Variant::Parallax => &["parallax"],
        Variant::ParallaxLimited => &["parallax_limited"],
        Variant::Steep => &["layer_count", "linear_search"],
        Variant::Occlusion => &["layer_count", "linear_search", "occlusion_interpolate"],
        Variant::Relief => &["layer_count", "linear_search", "binary_refine"],
        Variant::Displacement => &["displace"],
    }
}

/// The heights as an RGBA32F texture (height in every channel), bilinear.
pub fn height_texture(gl: &Context, maps: &Maps) -> Result<Texture2d, Failure> {
    let n = TILE as u32;
    let h: Vec<f32> = maps.heights.iter().flat_map(|&h| [h, h, h, 1.0]).collect();
    let t = Texture2d::from_rgba32f(gl, n, n, &h)?;
    t.set_bilinear();
    Ok(t)
}

fn upload(gl: &Context, maps: &Maps, scale: f32) -> Result<[Texture2d; 3], Failure> {
    let n = TILE as u32;
    let heights = height_texture(gl, maps)?;
    // The albedo's rows are top-down; GL's first row is v = 0.
    let albedo = image::imageops::flip_vertical(&maps.albedo);
    let albedo = Texture2d::from_rgba8(gl, &albedo, ColorSpace::Linear)?;
    let normals = Texture2d::from_rgba32f(gl, n, n, &maps.normal_map(scale))?;
    albedo.set_bilinear();
    normals.set_bilinear();
    Ok([heights, albedo, normals])
}

impl GpuLab {
    /// `frames`: the tangent frames' tasks of the curved meshes (see [`Shape::mesh`]).
    pub fn new(
        gl: &Context,
        glsl_dir: &Path,
        maps: &Maps,
        scale: f32,
        frames: &dyn nm::Tasks,
    ) -> Result<Self, Failure> {
        let [heights, albedo, normals] = upload(gl, maps, scale)?;
        let polygon = GpuMesh::new(gl, &scene::polygon())?;
        // The plane scenes draw whether or not the frames' tasks are done.
        let curved = match crate::grading::catch(|| Shape::CURVED.map(|s| s.mesh(frames))) {
            Ok([sphere, cylinder]) => {
                Ok([GpuMesh::new(gl, &sphere)?, GpuMesh::new(gl, &cylinder)?])
            }
            Err(f) => Err(Failure::Error(format!(
                "the sphere and the cylinder take their tangent frames from the normal_mapping \
                 lab's tasks 1 to 4: {}",
                f.message()
            ))),
        };
        let corners = scene::patch_corners();
        let (vao, vbo) = (owned::VertexArray::new(gl)?, owned::Buffer::new(gl)?);
        // SAFETY: the objects just created, bound on the current context.
        let patches = unsafe {
            gl.bind_vertex_array(Some(vao.raw));
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(vbo.raw));
            gl.buffer_data_u8_slice(
                glow::ARRAY_BUFFER,
                crate::core::mesh::as_bytes(&corners),
                glow::STATIC_DRAW,
            );
            gl.enable_vertex_attrib_array(0);
            gl.vertex_attrib_pointer_f32(0, 3, glow::FLOAT, false, 0, 0);
            gl.bind_vertex_array(None);
            (vao, vbo, (corners.len() / 3) as i32)
        };
        Ok(Self {
            gl: gl.clone(),
            glsl_dir: glsl_dir.to_path_buf(),
            programs: HashMap::new(),
            polygon,
            curved,
            patches,
            heights,
            albedo,
            normals,
        })
    }

    /// Why `shape` cannot be drawn, where it cannot: a curved one whose
    /// tangent frames failed.
    pub fn cannot_draw(&self, shape: Shape) -> Option<&Failure> {
        self.curved.as_ref().err().filter(|_| shape.curved())
    }

    /// New maps, or the same at another height scale (the normal map depends on it).
    pub fn set_maps(&mut self, maps: &Maps, scale: f32) -> Result<(), Failure> {
        [self.heights, self.albedo, self.normals] = upload(&self.gl, maps, scale)?;
        Ok(())
    }

    /// The variant's program (or its benchmark baseline, see [`Settings::baseline`]),
    /// compiled on first use; displacement's for the curved meshes' triangle
    /// patches when `curved`.
    pub fn program(
        &mut self,
        variant: Variant,
        baseline: bool,
        curved: bool,
    ) -> Result<&Program, Failure> {
        let key = (
            variant,
            baseline,
            curved && variant == Variant::Displacement,
        );
        if !self.programs.contains_key(&key) {
            let dir = crate::assets::shader_dir();
            let mut stages = vec![];
            if variant == Variant::Displacement {
                let stem = if key.2 { "displace_mesh" } else { "displace" };
                for (stage, ext) in [
                    (glow::VERTEX_SHADER, "vert"),
                    (glow::TESS_CONTROL_SHADER, "tesc"),
                    (glow::TESS_EVALUATION_SHADER, "tese"),
                ] {
                    stages.push((stage, dir.join(format!("relief_mapping/{stem}.{ext}"))));
                }
            } else {
                stages.push((glow::VERTEX_SHADER, dir.join("relief_mapping/surface.vert")));
            }
            stages.push((
                glow::FRAGMENT_SHADER,
                dir.join("relief_mapping/surface.frag"),
            ));
            let mut defines = vec![variant.define().to_string()];
            if baseline {
                defines.push(
                    if variant == Variant::Displacement {
                        "NO_PATCH_CULLING"
                    } else {
                        "ALL_LAYERS"
                    }
                    .into(),
                );
            }
            let spec = ShaderSpec {
                stages: &stages,
                defines: &defines,
                search: &[self.glsl_dir.clone(), dir.clone()],
            };
            let p = Program::new(&self.gl, &spec).map_err(|e| Failure::Shader(e.0))?;
            self.programs.insert(key, p);
        }
        Ok(&self.programs[&key])
    }

    /// The tasks the variant needs that are still marked, listed; empty when ready.
    pub fn missing(&mut self, variant: Variant) -> Result<String, Failure> {
        let p = self.program(variant, false, false)?;
        Ok(crate::core::preprocess::list_todos_of(
            &p.todos,
            Some(needs(variant)),
        ))
    }

    /// Draws `variant` into the bound framebuffer of `size`, cleared first.
    pub fn draw(
        &mut self,
        variant: Variant,
        s: &Scene,
        settings: &Settings,
        size: (u32, u32),
        output: Output,
    ) -> Result<(), Failure> {
        let gl = self.gl.clone();
        let vp = s.view_projection(size);
        let eye = s.camera.eye();
        let prog = self.program(variant, settings.baseline, s.shape.curved())?;
        prog.bind();
        prog.set_mat4("u_view_projection", vp);
        prog.set_vec3("u_eye", eye);
        prog.set_vec3("u_light", scene::light());
        prog.set_f32("u_scale", settings.scale);
        prog.set_f32("u_min_layers", settings.min_layers.max(1.0));
        prog.set_f32("u_max_layers", settings.max_layers.max(1.0));
        prog.set_i32("u_refinements", settings.refinements);
        prog.set_f32("u_level", settings.tess_level);
        prog.set_i32("u_output", output as i32);
        prog.set_i32("u_heights", 0);
        prog.set_i32("u_albedo", 1);
        prog.set_i32("u_normal_map", 2);
        self.heights.bind(0);
        self.albedo.bind(1);
        self.normals.bind(2);
        let bg = scene::BACKGROUND.map(|c| c as f32 / 255.0);
        // SAFETY: plain state and draw calls on the current context.
        unsafe {
            if output != Output::Color {
                gl.clear_color(0.0, 0.0, 0.0, 0.0);
            } else {
                gl.clear_color(bg[0], bg[1], bg[2], 1.0);
            }
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
            gl.enable(glow::DEPTH_TEST);
            gl.disable(glow::CULL_FACE);
            let mesh = match s.shape {
                _ if crate::lab::background::hides_objects() => {
                    gl.disable(glow::DEPTH_TEST);
                    return Ok(());
                }
                Shape::Plane => &self.polygon,
                Shape::Sphere => &self.curved.as_ref().map_err(Clone::clone)?[0],
                Shape::Cylinder => &self.curved.as_ref().map_err(Clone::clone)?[1],
            };
            if variant == Variant::Displacement && s.shape.curved() {
                gl.patch_parameter_i32(glow::PATCH_VERTICES, 3);
                // As below, each draw under 32,768 triangles (level² a patch).
                let triangles = settings.tess_level.max(1.0).powi(2);
                let per_draw = ((32768.0 / triangles) as i32).clamp(1, mesh.index_count / 3);
                for first in (0..mesh.index_count).step_by(3 * per_draw as usize) {
                    let end = (first + 3 * per_draw).min(mesh.index_count);
                    mesh.draw_indices(glow::PATCHES, first..end);
                }
            } else if variant == Variant::Displacement {
                gl.patch_parameter_i32(glow::PATCH_VERTICES, 4);
                gl.bind_vertex_array(Some(self.patches.0.raw));
                // llvmpipe drops whole groups of patches from large tessellated
                // draws (docs/ARCHITECTURE.md): each draw stays under 32,768 triangles.
                let triangles = 2.0 * settings.tess_level.max(1.0).powi(2);
                let per_draw = ((32768.0 / triangles) as i32).clamp(1, self.patches.2 / 4);
                for first in (0..self.patches.2).step_by(4 * per_draw as usize) {
                    gl.draw_arrays(
                        glow::PATCHES,
                        first,
                        (4 * per_draw).min(self.patches.2 - first),
                    );
                }
                gl.bind_vertex_array(None);
            } else {
                mesh.draw();
            }
            gl.disable(glow::DEPTH_TEST);
        }
        Ok(())
    }

    /// The picture of `variant`, rows top-down.
    pub fn render(
        &mut self,
        variant: Variant,
        s: &Scene,
        settings: &Settings,
        size: (u32, u32),
    ) -> Result<image::RgbaImage, Failure> {
        let gl = self.gl.clone();
        render_rgba8(&gl, size, || {
            self.draw(variant, s, settings, size, Output::Color)
        })
    }

    /// The texture coordinates `variant` shades each pixel with (`None` where it
    /// draws nothing), rows top-down.
    pub fn render_uv(
        &mut self,
        variant: Variant,
        s: &Scene,
        settings: &Settings,
        size: (u32, u32),
    ) -> Result<Vec<Option<Vec2>>, Failure> {
        let px = self.render_floats(variant, s, settings, size, Output::Uv)?;
        Ok(px
            .into_iter()
            .map(|p| p.map(|p| Vec2::new(p[0], p[1])))
            .collect())
    }

    /// The unit shading normal of each pixel, in world (= tangent) space.
    pub fn render_normals(
        &mut self,
        variant: Variant,
        s: &Scene,
        settings: &Settings,
        size: (u32, u32),
    ) -> Result<Vec<Option<Vec3>>, Failure> {
        let px = self.render_floats(variant, s, settings, size, Output::Normal)?;
        Ok(px
            .into_iter()
            .map(|p| p.map(|p| Vec3::new(p[0], p[1], p[2])))
            .collect())
    }

    /// A float target's pixels, rows top-down; `None` where nothing was drawn
    /// (alpha stays 0 from the clear).
    fn render_floats(
        &mut self,
        variant: Variant,
        s: &Scene,
        settings: &Settings,
        size: (u32, u32),
        output: Output,
    ) -> Result<Vec<Option<[f32; 4]>>, Failure> {
        let fb = Framebuffer::new(&self.gl, size.0, size.1, true)?;
        fb.bind();
        self.draw(variant, s, settings, size, output)?;
        let px = fb.read_rgba32f();
        unbind(&self.gl);
        let (w, h) = (size.0 as usize, size.1 as usize);
        Ok((0..h)
            .rev()
            .flat_map(|y| (0..w).map(move |x| (y * w + x) * 4))
            .map(|i| (px[i + 3] > 0.5).then(|| [px[i], px[i + 1], px[i + 2], px[i + 3]]))
            .collect())
    }
}

fn unbind(gl: &Context) {
    // SAFETY: back to the default framebuffer.
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) }
}
