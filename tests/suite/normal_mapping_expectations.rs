//! The solution's pictures and frames against expectations that do not come from
//! the solution: identities of the shading, MikkTSpace, and invariants under stress.

use crate::common;

use framework::compare;
use framework::geometry::{self, MeshData};
use framework::glam::{Vec2, Vec3, Vec4};
use framework::labs::normal_mapping::render::{self, Material};
use framework::rng::Rng;
use framework::tangent_space::frames as tangents;
use normal_mapping_solution::Solution;

/// The solution's GLSL tasks.
fn glsl() -> std::path::PathBuf {
    framework::lab::glsl_dir("normal_mapping", framework::lab::Side::Solution)
}

fn render_with(gl: &framework::Context, scene: &str, material: Material) -> image::RgbaImage {
    let s = render::scene(scene, Some(material)).unwrap();
    render::render(gl, &Solution, &glsl(), &s, (256, 256), true)
        .map_err(|f| f.message())
        .unwrap()
        .0
}

/// A flat map decodes to exactly (0, 0, 1), so (T' B' N)(0, 0, 1) = N: the picture
/// is the vertex-normal picture. Only the rounding of the final normalisations may
/// differ (llvmpipe's rsqrt is not exact), which moves an 8-bit output by one level at most.
#[test]
fn normal_mapping_flat_map_renders_like_no_map() {
    let (_lock, gl) = common::gl();
    for scene in render::SCENES {
        let plain = render_with(&gl, scene, Material::Plain);
        let flat = render_with(&gl, scene, Material::FlatFloat);
        let diff = compare::max_abs_diff(&plain, &flat);
        let (stats, _) = compare::flip(&plain, &flat);
        assert!(
            diff <= 1,
            "{scene}: flat map differs from no map by {diff} levels ({} pixels differ)",
            stats.differing_pixels
        );
    }
}

/// The sphere's own normals stored in object space must shade like its vertex
/// normals. They differ by the interpolation of vertex normals across 64×32
/// facets (up to ~1.4° mid-facet) against bilinear texels of 512×256, which
/// moves the specular highlight slightly: FLIP mean under 0.01.
#[test]
fn normal_mapping_object_space_map_of_own_normals_matches_vertex_normals() {
    let (_lock, gl) = common::gl();
    let plain = render_with(&gl, "uv_seam", Material::Plain);
    let object = render_with(&gl, "uv_seam", Material::SphereObjectSpace);
    let (stats, _) = compare::flip(&plain, &object);
    assert!(
        stats.mean < 0.01 && stats.p99 < 0.1,
        "object-space map vs vertex normals: {stats:?}"
    );
    // And the brick map is not mistaken for either: the test can fail.
    let bricks = render_with(&gl, "uv_seam", Material::Bricks);
    assert!(compare::flip(&plain, &bricks).0.mean > 0.03);
}

/// Skip what the scene does not need: without a normal map the program has no
/// tangent attribute and no TBN code, and the mesh uploads no tangents.
#[test]
fn normal_mapping_plain_material_has_no_tangent_attribute() {
    use framework::HasContext;
    let (_lock, gl) = common::gl();
    let plain = framework::tangent_space::mesh::mesh_program(&gl, &glsl(), 0).unwrap();
    let mapped = framework::tangent_space::mesh::mesh_program(&gl, &glsl(), 1).unwrap();
    unsafe {
        assert_eq!(
            gl.get_attrib_location(plain.raw, "a_tangent"),
            None,
            "plain program declares a_tangent"
        );
        assert_eq!(gl.get_attrib_location(mapped.raw, "a_tangent"), Some(3));
        assert!(gl.get_uniform_location(plain.raw, "u_normal_map").is_none());
    }
}

fn angle_deg(a: Vec3, b: Vec3) -> f32 {
    a.normalize()
        .dot(b.normalize())
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

/// The lecture's frames against MikkTSpace on the shipped meshes: same handedness
/// everywhere, and tangents within a few degrees (MikkTSpace weights faces by
/// angle, the lecture sums raw face tangents, so they differ a little on uneven meshes).
#[test]
fn normal_mapping_tangents_agree_with_mikktspace() {
    for (name, mesh) in [
        ("uv_sphere", geometry::uv_sphere(64, 32)),
        ("mirrored_sphere", geometry::mirrored_sphere(64, 32)),
        ("torus", geometry::torus(1.0, 0.35, 64, 24)),
        ("plane", geometry::plane(2.0, 3.0)),
        ("cube", geometry::cube()),
    ] {
        let ours = tangents::build(&Solution, &mesh);
        let mikk = tangents::mikktspace(&mesh);
        let mut angles = Vec::new();
        let mut sign_mismatch = 0;
        for (a, b) in ours.tangents.iter().zip(&mikk) {
            let Some(b) = b else { continue };
            angles.push(angle_deg(a.truncate(), b.truncate()));
            sign_mismatch += (a.w != b.w) as usize;
        }
        angles.sort_by(f32::total_cmp);
        let p99 = angles[(angles.len() - 1) * 99 / 100];
        assert_eq!(
            sign_mismatch, 0,
            "{name}: {sign_mismatch} vertices of other handedness than MikkTSpace"
        );
        assert!(
            p99 < 2.0,
            "{name}: 99th percentile angle to MikkTSpace {p99:.3}°"
        );
        assert_eq!(ours.fallback_vertices, 0, "{name}");
    }
}

/// A random mesh with the inputs the handout warns about: zero-area UVs, slivers,
/// coordinates at 1e-6 and 1e6, a NaN vertex, UVs that repeat.
fn nasty_mesh(rng: &mut Rng) -> MeshData {
    let scale = [1e-6, 1.0, 1e6][rng.below(3)];
    let n = 4 + rng.below(20);
    let mut m = MeshData::default();
    for _ in 0..n {
        m.positions
            .push(rng.vec3(-1.0, 1.0) * scale + Vec3::splat(scale * 3.0));
        m.normals.push(rng.unit());
        m.uvs.push(match rng.below(4) {
            0 => Vec2::splat(0.5),
            _ => rng.vec2(0.0, 1.0),
        });
    }
    for _ in 0..n * 2 {
        let a = rng.below(n) as u32;
        let b = rng.below(n) as u32;
        // A sliver: the third corner almost on the first edge.
        m.indices.push([
            a,
            b,
            if rng.below(5) == 0 {
                a
            } else {
                rng.below(n) as u32
            },
        ]);
    }
    match rng.below(6) {
        0 => m.positions[0] = Vec3::NAN,
        1 => m.normals[0] = Vec3::ZERO,
        2 => m.uvs[1] = Vec2::new(f32::NAN, 0.0),
        _ => {}
    }
    m
}

/// Whatever the input, the stored frames are finite, unit, orthogonal to a
/// usable normal, with w = ±1; what needed repairing is counted.
#[test]
fn normal_mapping_stress_degenerate_meshes_give_unit_orthogonal_frames() {
    let mut rng = Rng::new(99);
    let (mut meshes, mut fallbacks, mut degenerate) = (0, 0, 0);
    for _ in 0..3000 {
        let mesh = nasty_mesh(&mut rng);
        let frames = tangents::build(&Solution, &mesh);
        meshes += 1;
        fallbacks += frames.fallback_vertices;
        degenerate += frames.degenerate_faces;
        for (v, t) in frames.tangents.iter().enumerate() {
            let n = mesh.normals[v].normalize_or_zero();
            assert!(t.is_finite(), "mesh {meshes}, vertex {v}: {t:?}");
            assert!(
                (t.truncate().length() - 1.0).abs() < 1e-4,
                "mesh {meshes}, vertex {v}: |T'| = {}",
                t.truncate().length()
            );
            assert!(t.w == 1.0 || t.w == -1.0, "w = {}", t.w);
            if n != Vec3::ZERO {
                assert!(
                    t.truncate().dot(n).abs() < 1e-3,
                    "mesh {meshes}, vertex {v}: T'·N = {}",
                    t.truncate().dot(n)
                );
            }
        }
    }
    // The generator does make degenerate cases: the repairs above really happened.
    assert!(
        fallbacks > 100 && degenerate > 1000,
        "{fallbacks} fallback vertices, {degenerate} degenerate faces"
    );
    let _ = Vec4::ZERO;
}
