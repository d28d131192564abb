//! Lab `environment_mapping`, reference solution. The same file as
//! `exercises/environment_mapping/src/lib.rs`, completed.

use framework::glam::{Vec2, Vec3};
use framework::glow::{self, HasContext};
use framework::labs::environment_mapping::Tasks;
use framework::Context;

pub struct Solution;

impl Tasks for Solution {
    fn reflect(&self, u: Vec3, n: Vec3) -> Vec3 {
        u - 2.0 * n * n.dot(u)
    }

    fn sphere_map(&self, r: Vec3) -> Vec2 {
        let m = 2.0 * (r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0)).sqrt();
        if m == 0.0 {
            // r = (0, 0, -1): the whole rim; its +s end.
            return Vec2::new(1.0, 0.5);
        }
        Vec2::new(r.x / m + 0.5, r.y / m + 0.5)
    }

    fn sphere_map_direction(&self, st: Vec2) -> Option<Vec3> {
        // The mirror ball's normal at the disc point p, and the eye's ray
        // (0, 0, -1) reflected on it.
        let p = st * 2.0 - 1.0;
        let z2 = 1.0 - p.length_squared();
        if z2 < 0.0 {
            return None;
        }
        let n = p.extend(z2.sqrt());
        let u = Vec3::NEG_Z;
        Some((u - 2.0 * n * n.dot(u)).normalize())
    }

    fn dual_paraboloid(&self, r: Vec3) -> (usize, Vec2) {
        let face = usize::from(r.z < 0.0);
        (face, (Vec2::new(r.x, r.y) / (1.0 + r.z.abs()) + 1.0) * 0.5)
    }

    fn lat_long(&self, r: Vec3) -> Vec2 {
        let r = r.normalize();
        Vec2::new(
            0.5 + r.x.atan2(-r.z) / std::f32::consts::TAU,
            r.y.clamp(-1.0, 1.0).acos() / std::f32::consts::PI,
        )
    }

    fn cube_face(&self, r: Vec3) -> (usize, Vec2) {
        let a = r.abs();
        // The largest |component|; ties as the GPU breaks them (see the handout).
        let axis = if a.z >= a.x && a.z >= a.y {
            2
        } else if a.y >= a.x {
            1
        } else {
            0
        };
        let negative = r[axis] < 0.0;
        let ma = a[axis];
        // GL's table: (sc, tc) per face.
        let (sc, tc) = match (axis, negative) {
            (0, false) => (-r.z, -r.y),
            (0, true) => (r.z, -r.y),
            (1, false) => (r.x, r.z),
            (1, true) => (r.x, -r.z),
            (2, false) => (r.x, -r.y),
            _ => (-r.x, -r.y),
        };
        (
            2 * axis + usize::from(negative),
            Vec2::new((sc / ma + 1.0) / 2.0, (tc / ma + 1.0) / 2.0),
        )
    }

    fn upload_cube_map(&self, gl: &Context, size: u32, faces: &[Vec<f32>; 6]) -> glow::Texture {
        // SAFETY: the texture is created and bound on the current context; each
        // face holds size² RGB floats (the scaffold checks it).
        unsafe {
            let tex = gl.create_texture().expect("glGenTextures");
            gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(tex));
            for (i, face) in faces.iter().enumerate() {
                let bytes = std::slice::from_raw_parts(face.as_ptr().cast::<u8>(), face.len() * 4);
                gl.tex_image_2d(
                    glow::TEXTURE_CUBE_MAP_POSITIVE_X + i as u32,
                    0,
                    glow::RGB16F as i32,
                    size as i32,
                    size as i32,
                    0,
                    glow::RGB,
                    glow::FLOAT,
                    glow::PixelUnpackData::Slice(Some(bytes)),
                );
            }
            let cube = glow::TEXTURE_CUBE_MAP;
            gl.tex_parameter_i32(
                cube,
                glow::TEXTURE_MIN_FILTER,
                glow::LINEAR_MIPMAP_LINEAR as i32,
            );
            gl.tex_parameter_i32(cube, glow::TEXTURE_MAG_FILTER, glow::LINEAR as i32);
            for wrap in [
                glow::TEXTURE_WRAP_S,
                glow::TEXTURE_WRAP_T,
                glow::TEXTURE_WRAP_R,
            ] {
                gl.tex_parameter_i32(cube, wrap, glow::CLAMP_TO_EDGE as i32);
            }
            // Once, at load: never per frame.
            gl.generate_mipmap(cube);
            // Filtering across the faces' edges (GL 3.2): without it a seam shows
            // at every edge, worst in the small mip levels.
            gl.enable(glow::TEXTURE_CUBE_MAP_SEAMLESS);
            tex
        }
    }
}
