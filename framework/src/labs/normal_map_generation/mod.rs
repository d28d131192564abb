//! Lab `normal_map_generation`: normal maps from a height image and from a detailed
//! mesh (slides "Calcul d'une carte de normales").
//!
//! The student implements [`Tasks`]; the scaffold below loads height images, runs
//! the tasks over whole maps on every core, rasterises and ray-casts the bake
//! (through the framework's [`crate::cpu::Bvh`]), and grades.

pub mod app;
pub mod bake;
#[cfg(feature = "truth")]
mod bench_chain;
pub mod chain;
pub mod height;
pub mod meshes;
pub mod render;
pub mod scan;
answers!(cases, grade, probes);
trusted!(bench, expect, fused, truth);
pub use probes::with_tangents;

use crate::cpu::{Bvh, Hit};
use crate::geometry::MeshData;
use crate::labs::normal_mapping as nm;
use glam::{Vec2, Vec3, Vec4};
use std::ops::Range;

/// Heights in `[0, 1]`, one per texel, rows from `v = 0` upwards as GL stores a
/// texture (an image file is top-down: [`height::load`] flips it).
#[derive(Debug, Clone, PartialEq)]
pub struct HeightField {
    pub width: usize,
    pub height: usize,
    pub data: Vec<f32>,
}

impl HeightField {
    /// The texel at `(x, y)`, both inside the field.
    pub fn get(&self, x: usize, y: usize) -> f32 {
        self.data[y * self.width + x]
    }
}

/// How the gradient is estimated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kernel {
    /// `(h(x+1) - h(x-1)) / 2`.
    Central,
    /// The 3×3 Sobel kernel divided by 8, so that it estimates the same derivative.
    Sobel,
}

/// What a texel outside the field reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Border {
    /// The field tiles (a repeating texture): `x mod width`.
    Wrap,
    /// The nearest texel inside.
    Clamp,
}

/// Which way the green channel points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Convention {
    /// +Y is +v, up the texture (OpenGL, Blender, Unity).
    OpenGl,
    /// +Y is -v, down the texture (DirectX, Unreal, 3ds Max).
    DirectX,
}

// An argument mutant's settings (see `crate::lab::mixed::Fixed`): the
// defaults, which a task that ignored its setting would hold.
crate::fixed_arguments! {
    Kernel => Kernel::Sobel,
    Border => Border::Wrap,
    Convention => Convention::OpenGl,
}

/// The settings of task 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeightParams {
    pub kernel: Kernel,
    pub border: Border,
    /// The height of `h = 1` in texels: the surface is `z = strength · h(x, y)`.
    pub strength: f32,
    pub convention: Convention,
}

impl Default for HeightParams {
    fn default() -> Self {
        Self {
            kernel: Kernel::Sobel,
            border: Border::Wrap,
            strength: 8.0,
            convention: Convention::OpenGl,
        }
    }
}

crate::tasks! {
/// The student's tasks, numbered as in `docs/labs/normal_map_generation.md`.
pub trait Tasks: Sync {
    /// Task 1a. The height at texel `(x, y)`, which may lie outside the field:
    /// wrapped or clamped by `border`.
    fn height_at(&self, h: &HeightField, x: i64, y: i64, border: Border) -> f32;

    /// Task 1b. The gradient `(∂h/∂x, ∂h/∂y)` at a texel, in height per texel,
    /// by `kernel`, from `at(dx, dy)`: the height of the texel `dx` columns and
    /// `dy` rows away (the scaffold reads it through `height_at`, border and all).
    fn gradient(&self, at: &dyn Fn(i64, i64) -> f32, kernel: Kernel) -> Vec2;

    /// Task 1c. The unit tangent-space normal of `z = strength · h` with gradient
    /// `g` of `h`, its `y` following `convention`.
    fn tangent_normal(&self, g: Vec2, strength: f32, convention: Convention) -> Vec3;

    /// Task 1d (given; override it to go faster). The normals of rows `rows` into
    /// `out` (`rows.len() × width`, row after row). The scaffold calls it on bands
    /// of rows from several threads.
    fn normal_rows(&self, h: &HeightField, p: &HeightParams, rows: Range<usize>, out: &mut [Vec3]) = normal_rows;

    /// Task 2a. The texels of a `width × height` map whose centres
    /// `((x + ½) / width, (y + ½) / height)` lie inside the UV triangle `uv`
    /// (edges included), each with its barycentric weights of the three corners.
    /// Either winding; none for a triangle without area.
    fn rasterize_uv(&self, uv: [Vec2; 3], width: u32, height: u32) -> Vec<(u32, u32, Vec3)>;

    /// Task 2b. The high-poly surface seen from the low-poly point `p` along its
    /// unit normal `n`, both ways within `cage`: the nearer of the hits of the rays
    /// `p + t n` and `p - t n`, `t` in `[0, cage]`; on a tie, the one along `+n`.
    fn cast(&self, high: &Bvh, p: Vec3, n: Vec3, cage: f32) -> Option<Hit>;

    /// Task 2c. The high-poly's unit normal at `hit`: its vertex normals
    /// interpolated by the hit's barycentric weights, normalised.
    fn hit_normal(&self, high: &MeshData, hit: &Hit) -> Vec3;

    /// Task 2d. Object-space `n_obj` in the low-poly's tangent frame at the texel:
    /// `normal` and `tangent.xyz` as interpolated (not unit, not orthogonal),
    /// `tangent.w` the handedness `m`.
    fn to_tangent_space(&self, n_obj: Vec3, normal: Vec3, tangent: Vec4) -> Vec3;

    /// Task 3. `passes` rounds of dilation of a `width`-wide map: each round, every
    /// texel not `covered` with a covered texel among its 8 neighbours (inside the
    /// map) takes their mean, normalised, and becomes covered. A round reads only
    /// what the previous rounds left.
    fn dilate(&self, map: &mut [Vec3], covered: &mut [bool], width: usize, passes: u32);
}
}

/// Task 1d as given: [`Tasks::gradient`] and [`Tasks::tangent_normal`] at every
/// texel of `rows`, the heights read through [`Tasks::height_at`].
pub fn normal_rows<T: Tasks + ?Sized>(
    t: &T,
    h: &HeightField,
    p: &HeightParams,
    rows: Range<usize>,
    out: &mut [Vec3],
) {
    let w = h.width;
    for (i, y) in rows.enumerate() {
        for x in 0..w {
            out[i * w + x] = normal_at(t, h, p, x, y);
        }
    }
}

/// The normal of texel `(x, y)` by `t`'s tasks 1a to 1c.
pub fn normal_at<T: Tasks + ?Sized>(
    t: &T,
    h: &HeightField,
    p: &HeightParams,
    x: usize,
    y: usize,
) -> Vec3 {
    let (x, y) = (x as i64, y as i64);
    let g = t.gradient(&|dx, dy| t.height_at(h, x + dx, y + dy, p.border), p.kernel);
    t.tangent_normal(g, p.strength, p.convention)
}

crate::lab! {
    /// The lab, on both sides' tasks, with the normal_mapping lab's tangent frames
    /// (its solution's, handed in) for the low-poly meshes.
    pub struct NormalMapGeneration { frames: nm::Tasks }
    info: "normal_map_generation", "Normal maps from a height image and from a mesh", "Calcul d'une carte de normales", render::SCENES;
    probes: probes::all; render: Self::picture; bench: bench::run; window: app::run;
}
