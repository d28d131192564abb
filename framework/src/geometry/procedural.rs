//! Procedural meshes with texture coordinates (and the seams they imply).

use super::MeshData;
use glam::{vec2, vec3, Vec2, Vec3};
use std::f32::consts::{PI, TAU};

/// A grid over `(u, v) in [0,1]²`, `f` giving position and normal; the seam at
/// `u = 0 / 1` is a vertex split (two vertices, two UVs), as real meshes have.
fn grid(
    nu: u32,
    nv: u32,
    f: impl Fn(f32, f32) -> (Vec3, Vec3),
    uv: impl Fn(f32, f32) -> Vec2,
) -> MeshData {
    let mut m = MeshData::default();
    for j in 0..=nv {
        for i in 0..=nu {
            let (u, v) = (i as f32 / nu as f32, j as f32 / nv as f32);
            let (p, n) = f(u, v);
            m.positions.push(p);
            m.normals.push(n);
            m.uvs.push(uv(u, v));
        }
    }
    let row = nu + 1;
    for j in 0..nv {
        for i in 0..nu {
            let a = j * row + i;
            let (b, c, d) = (a + 1, a + row, a + row + 1);
            m.indices.push([a, b, d]);
            m.indices.push([a, d, c]);
        }
    }
    m
}

/// The unit UV sphere: `u` around +Y from +X (the seam), `v` from the south pole to the north.
pub fn uv_sphere(slices: u32, stacks: u32) -> MeshData {
    radial_sphere(slices, stacks, |d| (d, d))
}

/// The UV sphere's grid with each unit direction `d` mapped to `surface(d)`:
/// `(position, normal)`. A star-shaped surface, such as a bumpy sphere.
pub fn radial_sphere(slices: u32, stacks: u32, surface: impl Fn(Vec3) -> (Vec3, Vec3)) -> MeshData {
    let mut m = grid(slices, stacks, |u, v| surface(sphere_point(u, v).0), vec2);
    drop_pole_slivers(&mut m);
    m
}

fn sphere_point(u: f32, v: f32) -> (Vec3, Vec3) {
    let (phi, theta) = (u * TAU, (v - 0.5) * PI);
    // Counter-clockwise seen from outside: u runs with -phi around +Y.
    let n = vec3(
        theta.cos() * phi.cos(),
        theta.sin(),
        -theta.cos() * phi.sin(),
    );
    (n, n)
}

/// Removes the zero-area triangles the grid makes at the poles, and the vertices
/// no triangle uses any more.
fn drop_pole_slivers(m: &mut MeshData) {
    let p = m.positions.clone();
    m.indices.retain(|t| {
        let [a, b, c] = t.map(|i| p[i as usize]);
        (b - a).cross(c - a).length_squared() > 1e-12
    });
    let mut remap = vec![u32::MAX; p.len()];
    let mut kept = 0;
    for t in &mut m.indices {
        for i in t.iter_mut() {
            if remap[*i as usize] == u32::MAX {
                remap[*i as usize] = kept;
                kept += 1;
            }
            *i = remap[*i as usize];
        }
    }
    let mut out = MeshData {
        indices: std::mem::take(&mut m.indices),
        ..Default::default()
    };
    let mut order: Vec<(u32, usize)> = remap
        .iter()
        .enumerate()
        .filter(|(_, &r)| r != u32::MAX)
        .map(|(old, &r)| (r, old))
        .collect();
    order.sort_unstable();
    for (_, old) in order {
        out.positions.push(m.positions[old]);
        out.normals.push(m.normals[old]);
        out.uvs.push(m.uvs[old]);
    }
    *m = out;
}

/// A sphere whose two halves (`x < 0`, `x > 0`) share one UV island, the second
/// mirrored (`u -> 1 - u`), as in Khronos' NormalTangentMirrorTest: the mirrored
/// half needs handedness `m = -1`.
pub fn mirrored_sphere(slices: u32, stacks: u32) -> MeshData {
    let half = |u0: f32, mirror: bool| {
        grid(
            slices / 2,
            stacks,
            move |u, v| sphere_point(u0 + u * 0.5, v),
            move |u, v| vec2(if mirror { 1.0 - u } else { u }, v),
        )
    };
    let mut m = half(0.0, false);
    let second = half(0.5, true);
    let base = m.positions.len() as u32;
    m.positions.extend(second.positions);
    m.normals.extend(second.normals);
    m.uvs.extend(second.uvs);
    m.indices
        .extend(second.indices.iter().map(|t| t.map(|i| i + base)));
    drop_pole_slivers(&mut m);
    m
}

/// A square in the XZ plane, side `size`, facing +Y, UVs tiled `repeat` times.
pub fn plane(size: f32, repeat: f32) -> MeshData {
    grid(
        1,
        1,
        |u, v| (vec3((u - 0.5) * size, 0.0, (0.5 - v) * size), Vec3::Y),
        move |u, v| vec2(u, v) * repeat,
    )
}

/// The cube `[-1,1]³`, each face its own UV island `[0,1]²` (24 vertices): every
/// edge is a UV seam, and no frame may be averaged across one.
pub fn cube() -> MeshData {
    let mut m = MeshData::default();
    // (normal, u axis, v axis): u × v = normal, so faces wind outwards.
    let faces = [
        (Vec3::X, -Vec3::Z, Vec3::Y),
        (-Vec3::X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::X, -Vec3::Z),
        (-Vec3::Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (-Vec3::Z, -Vec3::X, Vec3::Y),
    ];
    for (n, u, v) in faces {
        let base = m.positions.len() as u32;
        for (a, b) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            m.positions
                .push(n + u * (2.0 * a - 1.0) + v * (2.0 * b - 1.0));
            m.normals.push(n);
            m.uvs.push(vec2(a, b));
        }
        m.indices.push([base, base + 1, base + 2]);
        m.indices.push([base, base + 2, base + 3]);
    }
    m
}

/// A torus around +Y: radii `major` and `minor`.
pub fn torus(major: f32, minor: f32, nu: u32, nv: u32) -> MeshData {
    grid(
        nu,
        nv,
        move |u, v| {
            let (a, b) = (u * TAU, v * TAU);
            let c = vec3(a.cos(), 0.0, -a.sin());
            let n = c * (-b.cos()) + Vec3::Y * (-b.sin());
            (c * major + n * minor, n)
        },
        |u, v| vec2(u * 4.0, v),
    )
}

/// An open tube around +Y: `radius`, from `y = -length / 2` to `length / 2`,
/// `u` around from +X (the seam, a vertex split), `v` up.
pub fn cylinder(radius: f32, length: f32, nu: u32, nv: u32) -> MeshData {
    grid(
        nu,
        nv,
        move |u, v| {
            let a = u * TAU;
            let n = vec3(a.cos(), 0.0, -a.sin());
            (n * radius + Vec3::Y * ((v - 0.5) * length), n)
        },
        vec2,
    )
}
