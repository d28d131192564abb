//! The grader must catch typical mistakes: each mistake, applied to the solution,
//! loses points in the tests it concerns and nowhere else.

use crate::common;
use std::sync::LazyLock;

use environment_mapping_solution::Solution;
use framework::glam::{Vec2, Vec3};
use framework::glow::{self, HasContext};
use framework::grading::TestResult;
use framework::lab::{grade_against, Reference, Side, Sides};
use framework::labs::environment_mapping::{EnvironmentMapping, Tasks};
use framework::Context;
use std::path::PathBuf;

/// The solution's outcomes as the suite recorded them, read once for every
/// mistake of the catalogue.
static REFERENCE: LazyLock<Reference> =
    LazyLock::new(|| common::recorded_reference("environment_mapping"));

/// The solution with one Rust task replaced by a typical wrong version.
#[derive(Clone, Copy, Debug)]
enum Rust {
    ReflectSignFlipped,
    SphereMapWithoutPlusOne,
    SphereMapNanAtAntipode,
    InverseStoresTheNormal,
    ParaboloidBackNotMirrored,
    LatLongHalfTurn,
    /// `acos(ry)` of `r` as given: right only for unit directions.
    LatLongAssumesUnit,
    CubeNegZSignOfSc,
    /// Not a mistake: ties broken X before Y before Z, a face the direction
    /// lies on, which GL leaves to the implementation (full marks).
    CubeTiesPreferX,
    CubeTiesFallToPosX,
    CubeFacesXSwapped,
    CubeUploadedAsSrgb8,
    CubeWithoutMipmaps,
    CubeWrapRepeat,
    CubeNotSeamless,
    CubeMaxLevelZero,
    /// Not a mistake either: the faces in `GL_RGB32F`, from the last, the
    /// seamless filtering enabled first and the mipmaps made before the
    /// filters are set (full marks).
    CubeIn32BitFloatsOtherOrder,
}

struct Mutant(Rust);

/// Face `i` of the bound cube map given `face`'s RGB floats in `internal`.
///
/// # Safety
/// A cube map is bound on the current context; `face` holds `size`² texels.
unsafe fn upload_face(gl: &Context, i: usize, size: u32, face: &[f32], internal: u32) {
    let bytes = std::slice::from_raw_parts(face.as_ptr().cast::<u8>(), face.len() * 4);
    gl.tex_image_2d(
        glow::TEXTURE_CUBE_MAP_POSITIVE_X + i as u32,
        0,
        internal as i32,
        size as i32,
        size as i32,
        0,
        glow::RGB,
        glow::FLOAT,
        glow::PixelUnpackData::Slice(Some(bytes)),
    );
}

/// The solution's upload with `faces` reordered and one piece of state changed by `after`.
fn upload(gl: &Context, size: u32, faces: &[Vec<f32>; 6], mistake: Rust) -> glow::Texture {
    let mut faces = faces.clone();
    if let Rust::CubeFacesXSwapped = mistake {
        faces.swap(0, 1);
    }
    if let Rust::CubeUploadedAsSrgb8 = mistake {
        // Stored in 8 bits as if they were pictures: radiance clamped to [0, 1].
        // SAFETY: the texture is created and bound on the current context.
        return unsafe {
            let tex = gl.create_texture().unwrap();
            gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(tex));
            for (i, f) in faces.iter().enumerate() {
                let bytes: Vec<u8> = f
                    .iter()
                    .map(|v| (v.clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0).round() as u8)
                    .collect();
                gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 1);
                gl.tex_image_2d(
                    glow::TEXTURE_CUBE_MAP_POSITIVE_X + i as u32,
                    0,
                    glow::SRGB8 as i32,
                    size as i32,
                    size as i32,
                    0,
                    glow::RGB,
                    glow::UNSIGNED_BYTE,
                    glow::PixelUnpackData::Slice(Some(&bytes)),
                );
            }
            let c = glow::TEXTURE_CUBE_MAP;
            gl.tex_parameter_i32(
                c,
                glow::TEXTURE_MIN_FILTER,
                glow::LINEAR_MIPMAP_LINEAR as i32,
            );
            gl.tex_parameter_i32(c, glow::TEXTURE_MAG_FILTER, glow::LINEAR as i32);
            for w in [
                glow::TEXTURE_WRAP_S,
                glow::TEXTURE_WRAP_T,
                glow::TEXTURE_WRAP_R,
            ] {
                gl.tex_parameter_i32(c, w, glow::CLAMP_TO_EDGE as i32);
            }
            gl.generate_mipmap(c);
            gl.enable(glow::TEXTURE_CUBE_MAP_SEAMLESS);
            tex
        };
    }
    if let Rust::CubeIn32BitFloatsOtherOrder = mistake {
        // SAFETY: the texture is created and bound on the current context.
        return unsafe {
            gl.enable(glow::TEXTURE_CUBE_MAP_SEAMLESS);
            let tex = gl.create_texture().unwrap();
            let c = glow::TEXTURE_CUBE_MAP;
            gl.bind_texture(c, Some(tex));
            for i in (0..6).rev() {
                upload_face(gl, i, size, &faces[i], glow::RGB32F);
            }
            gl.generate_mipmap(c);
            for w in [
                glow::TEXTURE_WRAP_R,
                glow::TEXTURE_WRAP_T,
                glow::TEXTURE_WRAP_S,
            ] {
                gl.tex_parameter_i32(c, w, glow::CLAMP_TO_EDGE as i32);
            }
            gl.tex_parameter_i32(c, glow::TEXTURE_MAG_FILTER, glow::LINEAR as i32);
            let trilinear = glow::LINEAR_MIPMAP_LINEAR as i32;
            gl.tex_parameter_i32(c, glow::TEXTURE_MIN_FILTER, trilinear);
            tex
        };
    }
    let tex = Solution.upload_cube_map(gl, size, &faces);
    // SAFETY: state on the texture just made, still bound.
    unsafe {
        let c = glow::TEXTURE_CUBE_MAP;
        match mistake {
            // Bilinear only, and no glGenerateMipmap (its levels stay as made).
            Rust::CubeWithoutMipmaps => {
                gl.delete_texture(tex);
                let tex = gl.create_texture().unwrap();
                gl.bind_texture(c, Some(tex));
                for (i, f) in faces.iter().enumerate() {
                    upload_face(gl, i, size, f, glow::RGB16F);
                }
                gl.tex_parameter_i32(c, glow::TEXTURE_MIN_FILTER, glow::LINEAR as i32);
                gl.tex_parameter_i32(c, glow::TEXTURE_MAG_FILTER, glow::LINEAR as i32);
                for w in [
                    glow::TEXTURE_WRAP_S,
                    glow::TEXTURE_WRAP_T,
                    glow::TEXTURE_WRAP_R,
                ] {
                    gl.tex_parameter_i32(c, w, glow::CLAMP_TO_EDGE as i32);
                }
                gl.enable(glow::TEXTURE_CUBE_MAP_SEAMLESS);
                return tex;
            }
            Rust::CubeWrapRepeat => {
                for w in [
                    glow::TEXTURE_WRAP_S,
                    glow::TEXTURE_WRAP_T,
                    glow::TEXTURE_WRAP_R,
                ] {
                    gl.tex_parameter_i32(c, w, glow::REPEAT as i32);
                }
            }
            Rust::CubeNotSeamless => gl.disable(glow::TEXTURE_CUBE_MAP_SEAMLESS),
            // The levels made, then only level 0 left to read.
            Rust::CubeMaxLevelZero => gl.tex_parameter_i32(c, glow::TEXTURE_MAX_LEVEL, 0),
            _ => {}
        }
    }
    tex
}

impl Tasks for Mutant {
    fn reflect(&self, u: Vec3, n: Vec3) -> Vec3 {
        match self.0 {
            Rust::ReflectSignFlipped => u + 2.0 * n * n.dot(u),
            _ => Solution.reflect(u, n),
        }
    }
    fn sphere_map(&self, r: Vec3) -> Vec2 {
        match self.0 {
            Rust::SphereMapWithoutPlusOne => {
                let m = 2.0 * r.length();
                Vec2::new(r.x / m + 0.5, r.y / m + 0.5)
            }
            Rust::SphereMapNanAtAntipode => {
                let m = 2.0 * (r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0)).sqrt();
                Vec2::new(r.x / m + 0.5, r.y / m + 0.5)
            }
            _ => Solution.sphere_map(r),
        }
    }
    fn sphere_map_direction(&self, st: Vec2) -> Option<Vec3> {
        match self.0 {
            // The mirror ball's normal stored, not the direction it reflects.
            Rust::InverseStoresTheNormal => {
                let p = st * 2.0 - 1.0;
                let z2 = 1.0 - p.length_squared();
                (z2 >= 0.0).then(|| p.extend(z2.sqrt()))
            }
            _ => Solution.sphere_map_direction(st),
        }
    }
    fn dual_paraboloid(&self, r: Vec3) -> (usize, Vec2) {
        match self.0 {
            Rust::ParaboloidBackNotMirrored => {
                let face = usize::from(r.z < 0.0);
                (face, (Vec2::new(r.x, r.y) / (1.0 + r.z) + 1.0) * 0.5)
            }
            _ => Solution.dual_paraboloid(r),
        }
    }
    fn lat_long(&self, r: Vec3) -> Vec2 {
        match self.0 {
            Rust::LatLongHalfTurn => {
                let r = r.normalize();
                Vec2::new(
                    0.5 + r.x.atan2(r.z) / std::f32::consts::TAU,
                    r.y.clamp(-1.0, 1.0).acos() / std::f32::consts::PI,
                )
            }
            Rust::LatLongAssumesUnit => Vec2::new(
                0.5 + r.x.atan2(-r.z) / std::f32::consts::TAU,
                r.y.clamp(-1.0, 1.0).acos() / std::f32::consts::PI,
            ),
            _ => Solution.lat_long(r),
        }
    }
    fn cube_face(&self, r: Vec3) -> (usize, Vec2) {
        let (face, st) = Solution.cube_face(r);
        match self.0 {
            Rust::CubeNegZSignOfSc if face == 5 => (face, Vec2::new(1.0 - st.x, st.y)),
            // Strict comparisons on all three axes: a tie falls through to +X.
            Rust::CubeTiesFallToPosX => {
                let a = r.abs();
                let strict = (a.x > a.y && a.x > a.z)
                    || (a.y > a.x && a.y > a.z)
                    || (a.z > a.x && a.z > a.y);
                if strict {
                    (face, st)
                } else {
                    (
                        0,
                        Vec2::new((-r.z / a.x + 1.0) / 2.0, (-r.y / a.x + 1.0) / 2.0),
                    )
                }
            }
            Rust::CubeTiesPreferX => {
                let a = r.abs();
                if a.x >= a.y && a.x >= a.z {
                    let neg = r.x < 0.0;
                    let (sc, tc) = if neg { (r.z, -r.y) } else { (-r.z, -r.y) };
                    (
                        usize::from(neg),
                        Vec2::new((sc / a.x + 1.0) / 2.0, (tc / a.x + 1.0) / 2.0),
                    )
                } else {
                    (face, st)
                }
            }
            _ => (face, st),
        }
    }
    fn upload_cube_map(&self, gl: &Context, size: u32, faces: &[Vec<f32>; 6]) -> glow::Texture {
        upload(gl, size, faces, self.0)
    }
}

fn solution_glsl() -> PathBuf {
    framework::lab::glsl_dir("environment_mapping", Side::Solution)
}

fn grade(
    gl: &Context,
    exercise: &dyn Tasks,
    glsl: &std::path::Path,
    dir: &std::path::Path,
) -> Vec<TestResult> {
    let lab = EnvironmentMapping {
        tasks: Sides {
            exercise,
            solution: &Solution,
        },
    };
    grade_against(&REFERENCE, &lab, gl, |_| true, glsl, dir)
}

fn check(label: &str, results: &[TestResult], expected: &[&str], hint: &str) {
    common::check_mistake("environment_mapping", label, results, expected, hint);
}

#[test]
fn environment_mapping_mistakes_rust() {
    let (_lock, gl) = common::gl();
    let cube_scenes: &[&str] = &[
        "scene.end_to_end.sphere_cube",
        "scene.truth.sphere_cube",
        "scene.end_to_end.torus_cube",
        "scene.truth.torus_cube",
        "scene.end_to_end.torus_cube_vertex",
    ];
    let with = |first: &[&'static str], more: &[&'static str]| -> Vec<&'static str> {
        first.iter().chain(more).copied().collect()
    };
    let cases: Vec<(Rust, Vec<&str>, &str)> = vec![
        (
            Rust::ReflectSignFlipped,
            vec!["reflect.formula"],
            "the sign of the correction",
        ),
        (
            Rust::SphereMapWithoutPlusOne,
            vec!["sphere_map.formula", "sphere_map.antipode"],
            "m = 2 sqrt(rx² + ry² + (rz + 1)²)",
        ),
        (
            Rust::SphereMapNanAtAntipode,
            vec!["sphere_map.antipode"],
            "point of the rim",
        ),
        (
            Rust::InverseStoresTheNormal,
            vec![
                "sphere_map.inverse",
                "scene.end_to_end.sphere_sphere_map",
                "scene.truth.sphere_sphere_map",
            ],
            "not the unit r",
        ),
        (
            Rust::ParaboloidBackNotMirrored,
            vec!["dual_paraboloid.formula"],
            "(r.xy / (1 + |rz|) + 1) / 2",
        ),
        (
            Rust::LatLongHalfTurn,
            vec!["lat_long.formula"],
            "atan2(rx, -rz)",
        ),
        (
            Rust::LatLongAssumesUnit,
            vec!["lat_long.formula"],
            "not of unit length",
        ),
        (
            Rust::CubeNegZSignOfSc,
            vec!["cube.face_table", "cube.gpu_texel"],
            "their signs), by face: -Z",
        ),
        (Rust::CubeTiesPreferX, vec![], ""),
        (Rust::CubeIn32BitFloatsOtherOrder, vec![], ""),
        (
            Rust::CubeMaxLevelZero,
            vec![
                "upload.mipmaps",
                "scene.end_to_end.sphere_cube",
                "scene.end_to_end.torus_cube",
                "scene.end_to_end.torus_cube_vertex",
            ],
            "GL_TEXTURE_MAX_LEVEL 0",
        ),
        (
            Rust::CubeTiesFallToPosX,
            vec!["cube.gpu_ties"],
            "a face they do not lie on",
        ),
        (
            Rust::CubeFacesXSwapped,
            with(&["upload.face_order"], cube_scenes),
            "+X holds face -X",
        ),
        (
            Rust::CubeUploadedAsSrgb8,
            vec![
                "upload.face_order",
                "upload.float_format",
                "upload.mipmaps",
                "scene.end_to_end.sphere_cube",
                "scene.end_to_end.torus_cube",
                "scene.truth.torus_cube",
                "scene.end_to_end.torus_cube_vertex",
            ],
            "not a float format",
        ),
        (
            Rust::CubeWithoutMipmaps,
            vec![
                "upload.filtering",
                "upload.mipmaps",
                "scene.end_to_end.sphere_cube",
                "scene.end_to_end.torus_cube",
                "scene.end_to_end.torus_cube_vertex",
            ],
            "glGenerateMipmap",
        ),
        (
            Rust::CubeWrapRepeat,
            vec!["upload.wrap"],
            "GL_CLAMP_TO_EDGE",
        ),
        (
            Rust::CubeNotSeamless,
            vec!["upload.seamless"],
            "GL_TEXTURE_CUBE_MAP_SEAMLESS",
        ),
    ];
    for (mistake, expected, hint) in cases {
        let dir = common::scratch(&format!("mistake_{mistake:?}"));
        let results = grade(&gl, &Mutant(mistake), &solution_glsl(), &dir);
        common::keep(&format!("environment_mapping.{mistake:?}"), &results);
        check(&format!("{mistake:?}"), &results, &expected, hint);
    }
}

/// The solution's `tasks.glsl` with `patch` applied (each pattern must be there).
fn glsl_mistake(name: &str) -> PathBuf {
    let patch: &[(&str, &str)] = match name {
        // The reflected vector looked up as it is, in view space.
        "view_space_lookup" => &[("return view_to_world * r;", "return r;")],
        // u from the point to the eye.
        "u_towards_the_eye" => &[(
            "reflect(normalize(p), normalize(n))",
            "reflect(normalize(-p), normalize(n))",
        )],
        // The interpolated normal used as it is.
        "normal_not_renormalised" => &[(
            "reflect(normalize(p), normalize(n))",
            "reflect(normalize(p), n)",
        )],
        // No guard for m = 0.
        "sphere_map_nan_at_antipode" => &[(
            "if (m == 0.0) {\n        return vec2(1.0, 0.5);\n    }\n",
            "",
        )],
        // m without the + 1 on rz.
        "sphere_map_without_plus_one" => &[("(r.z + 1.0) * (r.z + 1.0)", "r.z * r.z")],
        _ => panic!("no mistake {name}"),
    };
    common::patched_glsl("environment_mapping", name, patch)
}

#[test]
fn environment_mapping_mistakes_glsl() {
    let (_lock, gl) = common::gl();
    let cases: [(&str, &[&str], &str); 5] = [
        (
            "view_space_lookup",
            &["reflect.world_space", "scene."],
            "left in view space",
        ),
        (
            "u_towards_the_eye",
            &["reflect.world_space", "scene."],
            "from the eye to the point",
        ),
        (
            "normal_not_renormalised",
            &[
                "reflect.world_space",
                "scene.end_to_end.sphere_cube",
                "scene.end_to_end.torus_cube",
                "scene.end_to_end.sphere_sphere_map",
            ],
            "normalise it first",
        ),
        ("sphere_map_nan_at_antipode", &["sphere_map.glsl"], "rim"),
        (
            "sphere_map_without_plus_one",
            &[
                "sphere_map.glsl",
                "scene.end_to_end.sphere_sphere_map",
                "scene.truth.sphere_sphere_map",
            ],
            "(rz + 1)²",
        ),
    ];
    for (name, expected, hint) in cases {
        let dir = common::scratch(&format!("mistake_{name}"));
        let results = grade(&gl, &Solution, &glsl_mistake(name), &dir);
        common::keep(&format!("environment_mapping.{name}"), &results);
        check(name, &results, expected, hint);
    }
}

/// Grading is deterministic: the solution and a buggy submission, graded five
/// times each, get the same scores and messages every time.
#[test]
fn environment_mapping_grading_is_deterministic() {
    let (_lock, gl) = common::gl();
    let buggy = Mutant(Rust::CubeFacesXSwapped);
    for (label, side, glsl) in [
        ("solution", &Solution as &dyn Tasks, solution_glsl()),
        ("buggy", &buggy, glsl_mistake("normal_not_renormalised")),
    ] {
        let first = common::assert_deterministic(label, 5, |dir| grade(&gl, side, &glsl, dir));
        let (score, max): (f64, f64) = (first.iter().map(|t| t.1).sum(), 29.0);
        assert!(
            (label == "solution") == (score == max),
            "{label} scored {score} of {max}"
        );
    }
}
