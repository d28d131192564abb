//! The lab's scenes and their passes: one mesh program in three `#define`
//! variants (no map, tangent-space map, object-space map).

use super::{maps, Tasks};
use crate::camera::OrbitCamera;
use crate::core::preprocess::Todo;
use crate::core::{render_rgba8, ColorSpace, GpuMesh, Program, Texture2d};
use crate::geometry::{self, MeshData};
use crate::grading::Failure;
use crate::lab::{Lab, Rendered, Side};
use crate::tangent_space::frames as tangents;
use crate::tangent_space::mesh::{draw_mesh, mesh_program};
use crate::Context;
use glam::{Mat3, Mat4, Vec2, Vec3};
use glow::HasContext;
use std::path::Path;

/// The scenes graded and rendered, by name.
pub const SCENES: [&str; 3] = ["sphere_plane", "mirrored_uv", "uv_seam"];

/// How an object's normal is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Material {
    /// Vertex normals only: no tangents, no map, no TBN code.
    Plain,
    /// The brick map in tangent space (the lab's subject).
    Bricks,
    /// A flat tangent-space map in exact floats: must look like `Plain`.
    FlatFloat,
    /// The sphere's own normals stored in object space: must look like `Plain`.
    SphereObjectSpace,
}

pub struct Object {
    pub mesh: MeshData,
    pub model: Mat4,
    pub uv_scale: Vec2,
    pub material: Material,
}

pub struct Scene {
    pub objects: Vec<Object>,
    pub camera: OrbitCamera,
    /// World-space direction towards the light.
    pub light: Vec3,
}

/// One of [`SCENES`], with every object's material replaced by `material` when given.
pub fn scene(name: &str, material: Option<Material>) -> Option<Scene> {
    let light = Vec3::new(-0.45, 0.8, 0.4).normalize();
    let bricks = material.unwrap_or(Material::Bricks);
    // Bricks repeat twice around the sphere; an object-space map covers it once.
    let uv_scale = if bricks == Material::SphereObjectSpace {
        Vec2::ONE
    } else {
        Vec2::new(2.0, 1.0)
    };
    let sphere = |mesh: MeshData| Object {
        mesh,
        model: Mat4::IDENTITY,
        uv_scale,
        material: bricks,
    };
    let side = |yaw: f32| OrbitCamera::new(Vec3::ZERO, 2.8, yaw, 0.25);
    // Light from above and slightly in front of the +X side, so the seam is lit.
    let side_light = Vec3::new(0.7, 0.65, 0.3).normalize();
    Some(match name {
        "sphere_plane" => Scene {
            objects: vec![
                sphere(geometry::uv_sphere(64, 32)),
                Object {
                    mesh: geometry::plane(6.0, 3.0),
                    model: Mat4::from_translation(Vec3::new(0.0, -1.0, 0.0)),
                    uv_scale: Vec2::ONE,
                    material: bricks,
                },
            ],
            camera: OrbitCamera::new(Vec3::new(0.0, -0.3, 0.0), 4.2, 0.5, 0.4),
            light,
        },
        // Both halves meet at +X: the camera looks straight at the mirror line.
        "mirrored_uv" => Scene {
            objects: vec![sphere(geometry::mirrored_sphere(64, 32))],
            camera: side(std::f32::consts::FRAC_PI_2),
            light: side_light,
        },
        // The UV seam (u = 0 / 1) also lies at +X.
        "uv_seam" => Scene {
            objects: vec![sphere(geometry::uv_sphere(64, 32))],
            camera: side(std::f32::consts::FRAC_PI_2),
            light: side_light,
        },
        _ => return None,
    })
}

impl super::NormalMapping<'_> {
    /// `labs render`'s picture of `name` with `side`'s code.
    pub fn picture(&self, gl: &Context, side: Side, name: &str, size: (u32, u32)) -> Rendered {
        let s = scene(name, None).ok_or_else(|| crate::err!("no scene `{name}`"))?;
        let (img, prepared) = render(gl, self.tasks.of(side), &self.glsl(side), &s, size, false)?;
        let todos = prepared
            .todos
            .iter()
            .map(crate::core::preprocess::Todo::note);
        Ok((img, prepared.notes.into_iter().chain(todos).collect()))
    }
}

struct Draw {
    mesh: GpuMesh,
    model: Mat4,
    uv_scale: Vec2,
    program: usize,
    map: Option<Texture2d>,
}

/// A scene uploaded and ready to draw, with what the side's tasks left undone.
pub struct Prepared {
    draws: Vec<Draw>,
    programs: Vec<Program>,
    /// Why a part of the scene is drawn without its normal map (lenient mode).
    pub notes: Vec<String>,
    /// GLSL tasks still marked `#pragma labs_todo`.
    pub todos: Vec<Todo>,
    pub degenerate_faces: usize,
    pub fallback_vertices: usize,
}

impl Prepared {
    /// `strict`: a task that panics or a shader that does not compile is an error
    /// (grading); otherwise the object is drawn without its map and a note says why
    /// (the window and `labs render`, so a skeleton runs without crashing).
    pub fn new(
        gl: &Context,
        tasks: &dyn Tasks,
        glsl: &Path,
        scene: &Scene,
        strict: bool,
    ) -> Result<Self, Failure> {
        let mut p = Prepared {
            draws: vec![],
            programs: vec![],
            notes: vec![],
            todos: vec![],
            degenerate_faces: 0,
            fallback_vertices: 0,
        };
        let mut slots: [Option<usize>; 3] = [None; 3];
        let mut failed: [bool; 3] = [false; 3];
        for object in &scene.objects {
            let mut mesh = object.mesh.clone();
            let mut variant = match object.material {
                Material::Plain => 0,
                Material::Bricks | Material::FlatFloat => 1,
                Material::SphereObjectSpace => 2,
            };
            let mut map = None;
            if variant == 1 {
                let built = crate::grading::catch(|| {
                    let frames = tangents::build(tasks, &mesh);
                    let img =
                        (object.material == Material::Bricks).then(|| maps::brick_map(tasks, 256));
                    (frames, img)
                });
                match built {
                    Ok((frames, img)) => {
                        p.degenerate_faces += frames.degenerate_faces;
                        p.fallback_vertices += frames.fallback_vertices;
                        mesh.tangents = Some(frames.tangents);
                        map = Some(match img {
                            Some(img) => Texture2d::from_rgba8(gl, &img, ColorSpace::Linear),
                            None => Texture2d::from_rgba32f(gl, 4, 4, &maps::flat_map_f32(4)),
                        }?);
                    }
                    Err(f) if strict => return Err(f),
                    Err(f) => {
                        p.notes
                            .push(format!("drawn without its normal map: {}", f.message()));
                        variant = 0;
                    }
                }
            } else if variant == 2 {
                map = Some(Texture2d::from_rgba32f(
                    gl,
                    512,
                    256,
                    &maps::sphere_object_space_map_f32(512, 256),
                )?);
            }
            if variant != 0 && slots[variant].is_none() && !failed[variant] {
                match mesh_program(gl, glsl, variant) {
                    Ok(prog) => {
                        p.todos.extend(prog.todos.iter().cloned());
                        p.programs.push(prog);
                        slots[variant] = Some(p.programs.len() - 1);
                    }
                    Err(f) if strict => return Err(f),
                    Err(f) => {
                        p.notes.push(f.message());
                        failed[variant] = true;
                    }
                }
            }
            if failed[variant] {
                variant = 0;
                mesh.tangents = None;
                map = None;
            }
            if slots[variant].is_none() {
                p.programs.push(mesh_program(gl, glsl, variant)?);
                slots[variant] = Some(p.programs.len() - 1);
            }
            let mesh = GpuMesh::new(gl, &mesh)?;
            p.draws.push(Draw {
                mesh,
                model: object.model,
                uv_scale: object.uv_scale,
                program: slots[variant].expect("set above"),
                map,
            });
        }
        Ok(p)
    }

    /// Draws into the bound framebuffer (its viewport already set).
    pub fn draw(&self, gl: &Context, camera: &OrbitCamera, light: Vec3, aspect: f32) {
        let view = camera.view();
        let light_view = (Mat3::from_mat4(view) * light).normalize();
        // SAFETY: plain state calls on the current context.
        unsafe {
            gl.enable(glow::DEPTH_TEST);
            gl.enable(glow::CULL_FACE);
            gl.clear_color(0.05, 0.06, 0.08, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
        for d in &self.draws {
            draw_mesh(
                &self.programs[d.program],
                &d.mesh,
                d.model,
                d.map.as_ref(),
                d.uv_scale,
                camera,
                light_view,
                aspect,
            );
        }
    }
}

/// Renders `scene` headlessly at `size`; the image is top-down, sRGB-encoded.
pub fn render(
    gl: &Context,
    tasks: &dyn Tasks,
    glsl: &Path,
    scene: &Scene,
    size: (u32, u32),
    strict: bool,
) -> Result<(image::RgbaImage, Prepared), Failure> {
    let prepared = Prepared::new(gl, tasks, glsl, scene, strict)?;
    let aspect = size.0 as f32 / size.1 as f32;
    let img = render_rgba8(gl, size, || {
        prepared.draw(gl, &scene.camera, scene.light, aspect);
        Ok::<_, Failure>(())
    })?;
    Ok((img, prepared))
}
