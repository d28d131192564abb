//! Baked maps put to use: the low-poly drawn with its baked tangent-space map by
//! the normal_mapping lab's program (and the solution's shading), beside the
//! high-poly drawn with its own normals, which the bake should reproduce.

use super::bake::Baked;
use super::height;
use crate::camera::OrbitCamera;
use crate::core::{render_rgba8, ColorSpace, GpuMesh, Texture2d};
use crate::geometry::MeshData;
use crate::grading::Failure;
use crate::lab::{Rendered, Side};
use crate::labs::normal_mapping as nm;
use crate::Context;
use glam::{Mat3, Mat4, Vec2, Vec3};
use glow::HasContext;

pub const IMAGE_SIZE: (u32, u32) = (256, 256);

pub fn camera() -> OrbitCamera {
    OrbitCamera::new(Vec3::ZERO, 2.9, 0.6, 0.35)
}

/// World-space direction towards the light: from the upper left, so that every
/// bump has a lit and a shaded side.
pub fn light() -> Vec3 {
    Vec3::new(-0.6, 0.7, 0.4).normalize()
}

/// `mesh` (with tangents when `map` is given) at `(w, h)`, top-down sRGB.
/// `map`: a tangent-space normal map, rows bottom-up; trilinear and mip-mapped,
/// as a game would sample it, so that an undilated margin shows; repeating (a UV
/// sphere's seam wraps).
pub fn render_mesh(
    gl: &Context,
    mesh: &MeshData,
    map: Option<&image::RgbaImage>,
    size: (u32, u32),
) -> Result<image::RgbaImage, Failure> {
    render_mesh_wrapped(gl, mesh, map, size, true)
}

/// [`render_mesh`] with the map clamped to its edge unless `repeat`: an atlas.
pub fn render_mesh_wrapped(
    gl: &Context,
    mesh: &MeshData,
    map: Option<&image::RgbaImage>,
    (w, h): (u32, u32),
    repeat: bool,
) -> Result<image::RgbaImage, Failure> {
    let variant = if map.is_some() { 1 } else { 0 };
    let prog = crate::tangent_space::mesh::mesh_program(
        gl,
        &crate::tangent_space::solution_glsl(),
        variant,
    )?;
    let gpu = GpuMesh::new(gl, mesh)?;
    let texture = map
        .map(|m| Texture2d::from_rgba8(gl, m, ColorSpace::Linear))
        .transpose()?;
    if let Some(t) = texture.as_ref().filter(|_| !repeat) {
        t.set_clamp_to_edge();
    }
    let cam = camera();
    render_rgba8(gl, (w, h), || {
        // SAFETY: plain state calls on the current context.
        unsafe {
            gl.enable(glow::DEPTH_TEST);
            gl.enable(glow::CULL_FACE);
            gl.clear_color(0.0, 0.0, 0.0, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
        let light_view = (Mat3::from_mat4(cam.view()) * light()).normalize();
        crate::tangent_space::mesh::draw_mesh(
            &prog,
            &gpu,
            Mat4::IDENTITY,
            texture.as_ref(),
            Vec2::ONE,
            &cam,
            light_view,
            w as f32 / h as f32,
        );
        Ok(())
    })
}

/// The low-poly `low` (with tangents) under its baked tangent-space map, 8-bit encoded.
pub fn baked(gl: &Context, low: &MeshData, baked: &Baked) -> Result<image::RgbaImage, Failure> {
    let map = height::to_rgba8(&baked.tangent, baked.width, baked.height);
    render_mesh(gl, low, Some(&map), IMAGE_SIZE)
}

/// How the pictures bake `p`: 512 texels wide, dilated 4 rounds (64 for the atlas,
/// whose 256² picture reads down to mip level 5: see [`super::meshes::SCAN_CHAIN`]).
pub fn bake_settings(p: &super::meshes::Pair) -> super::bake::BakeSettings {
    let (width, height) = p.map(512);
    super::bake::BakeSettings {
        width,
        height,
        cage: p.cage,
        dilation: if p.atlas {
            super::meshes::SCAN_CHAIN.dilation
        } else {
            4
        },
        threads: crate::work::threads(),
    }
}

/// What `labs render normal_map_generation` draws, by name: `PAIR_map` the baked
/// tangent-space map, `PAIR` the low-poly under it, `PAIR_high` what it
/// reproduces, `PAIR_misses` where the rays met nothing within the cage (red).
pub const SCENES: [&str; 11] = [
    "brick_normals",
    "bumpy_sphere_map",
    "bumpy_sphere",
    "bumpy_sphere_high",
    "bunny_map",
    "bunny",
    "bunny_high",
    "scan_map",
    "scan",
    "scan_high",
    "scan_misses",
];

/// One of [`SCENES`] with `tasks`, leniently: a task not done yet (or failing)
/// gives the picture without it and a note saying why, so that a skeleton renders.
pub fn scene(
    gl: &Context,
    tasks: &dyn super::Tasks,
    frames: &dyn nm::Tasks,
    name: &str,
    size: (u32, u32),
) -> crate::Result<(image::RgbaImage, Vec<String>)> {
    let mut notes = vec![];
    if name == "brick_normals" {
        let loaded = height::load(&crate::assets::asset("textures/brick.png"))?;
        notes.extend(loaded.warnings);
        let f = &loaded.field;
        let normals = height::normal_map(
            tasks,
            f,
            &super::HeightParams::default(),
            crate::work::threads(),
        )
        .unwrap_or_else(|e| {
            notes.push(format!("flat map: {}", e.message()));
            vec![Vec3::Z; f.width * f.height]
        });
        let img = height::to_rgba8(&normals, f.width, f.height);
        return Ok((image::imageops::flip_vertical(&img), notes));
    }
    let (pair, what) = name
        .rsplit_once('_')
        .filter(|(_, w)| ["map", "high", "misses"].contains(w))
        .unwrap_or((name, ""));
    let p = super::meshes::pair(pair)?;
    if what == "high" {
        return render_mesh(gl, &p.high, None, size)
            .map(|i| (i, notes))
            .map_err(crate::Error::from);
    }
    // normal_mapping's tasks: the student's own in the students' edition, where
    // they may not be done yet.
    let low = crate::grading::catch(|| super::probes::with_tangents(p.low.clone(), frames));
    let settings = bake_settings(&p);
    let bvh = crate::cpu::Bvh::new(&p.high);
    let baked = match &low {
        Err(f) => {
            notes.push(format!(
                "not baked: the map's tangent space is normal_mapping's tangent frames: {}",
                f.message()
            ));
            None
        }
        Ok(low) => match super::bake::bake(tasks, low, &p.high, &bvh, &settings, None) {
            Ok(b) => {
                notes.extend(b.warnings());
                Some(b)
            }
            Err(f) => {
                notes.push(format!("not baked: {}", f.message()));
                None
            }
        },
    };
    let map = baked
        .as_ref()
        .map(|b| height::to_rgba8(&b.tangent, b.width, b.height));
    let blank = |colour| image::RgbaImage::from_pixel(512, settings.height, image::Rgba(colour));
    if what == "map" {
        let img = map.unwrap_or_else(|| blank([128, 128, 255, 255]));
        return Ok((image::imageops::flip_vertical(&img), notes));
    }
    if what == "misses" {
        let img = baked.as_ref().map_or_else(
            || blank([0, 0, 0, 255]),
            |b| super::chain::misses_image(b, p.cage),
        );
        return Ok((img, notes));
    }
    let img = match (&map, &low) {
        (Some(m), Ok(low)) => render_mesh_wrapped(gl, low, Some(m), size, !p.atlas),
        _ => render_mesh(gl, &p.low, None, size),
    };
    Ok((img?, notes))
}

impl super::NormalMapGeneration<'_> {
    /// `labs render`'s picture of `name` with `side`'s code.
    pub fn picture(&self, gl: &Context, side: Side, name: &str, size: (u32, u32)) -> Rendered {
        scene(gl, self.tasks.of(side), self.frames, name, size)
    }
}
