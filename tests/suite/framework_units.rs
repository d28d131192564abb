//! The framework's unit tests, which it does not build a test target of its
//! own for (a second compile of the whole crate, 40 s of CI's 2-core build):
//! here they compile once, against the library the suite links anyway.

/// What the tests had in scope from their module's own imports.
mod prelude {
    pub use framework::geometry::MeshData;
    pub use framework::glam::{DVec2, DVec3, Mat4, Vec2, Vec3, Vec4};
    pub use framework::glow;
    pub use framework::grading::{Finding, Outcome, Record};
    pub use image::RgbaImage;
    pub use std::collections::BTreeMap;
    pub use std::path::PathBuf;
    pub use std::time::Duration;
}

/// From `src/compare.rs`.
mod compare {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::compare::*;

    #[test]
    fn identical_images_have_zero_flip_and_a_changed_one_does_not() {
        let a = RgbaImage::from_fn(32, 32, |x, y| {
            image::Rgba([(x * 8) as u8, (y * 8) as u8, 128, 255])
        });
        let (s, _) = flip(&a, &a);
        assert_eq!((s.mean, s.max, s.differing_pixels), (0.0, 0.0, 0));
        assert!(psnr(&a, &a).is_infinite());
        let mut b = a.clone();
        for x in 0..32 {
            b.put_pixel(x, 5, image::Rgba([255, 0, 0, 255]));
        }
        let (s, heat) = flip(&a, &b);
        assert_eq!(s.differing_pixels, 32);
        assert!(s.mean > 0.0 && s.max > 0.3, "{s:?}");
        assert_eq!(heat.dimensions(), (32, 32));
        assert_eq!(max_abs_diff(&a, &b), 255, "red 0 at x = 0 became 255");
    }

    #[test]
    fn equal_pictures_skip_flip_for_what_flip_gives_them() {
        // Alpha differs and FLIP reads RGB only: still the shortcut's case.
        let a = RgbaImage::from_fn(48, 40, |x, y| {
            image::Rgba([(x * 5) as u8, (y * 6) as u8, ((x ^ y) * 3) as u8, 255])
        });
        let mut b = a.clone();
        b.get_pixel_mut(3, 4)[3] = 0;
        let (fast, fast_heat) = flip_values(&a, &b);
        let (full, full_heat) = flip_values_computed(&a, &b);
        assert_eq!(fast.len(), full.len());
        let off = fast
            .iter()
            .zip(&full)
            .filter(|(x, y)| x.to_bits() != y.to_bits())
            .count();
        assert_eq!(
            off,
            0,
            "{off} of {} FLIP values differ from FLIP's own",
            full.len()
        );
        assert_eq!(fast_heat, full_heat, "the heat maps differ");
    }

    #[test]
    fn the_grid_takes_every_stride_th_pixel_row_by_row() {
        let g: Vec<(u32, u32)> = grid((5, 3), 2).collect();
        assert_eq!(g, [(0, 0), (2, 0), (4, 0), (0, 2), (2, 2), (4, 2)]);
    }
}

/// From `src/core/contain.rs`.
mod core_contain {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::core::contain::*;

    fn contained(before: &str, region: &str) -> Result<String, String> {
        contain(
            before,
            region,
            &[PathBuf::from("a.frag"), PathBuf::from("tasks.glsl")],
        )
    }

    #[test]
    fn a_task_files_macros_are_undefined_after_it() {
        let region = "#line 1 1\n#define refract(I, N, eta) bec(I)\n  #  define  K 2\nfloat f() { return K; }\n";
        assert_eq!(
            contained("#define A 1\n", region).unwrap(),
            "#undef K\n#undef refract\n"
        );
        // Its own macro undefined and defined again, still undefined after.
        assert_eq!(
            contained("", "#define X\n#undef X\n#define X 2\n").unwrap(),
            "#undef X\n"
        );
        assert_eq!(contained("", "float f() { return 1.0; }\n").unwrap(), "");
    }

    #[test]
    fn a_task_file_may_not_touch_the_scaffolds_macros_or_conditionals() {
        let before = "#version 450 core\n#define CUBE_MAP\n#line 1 0\n#ifdef CUBE_MAP\n";
        let e = contained(before, "#line 1 1\nfloat f();\n#undef CUBE_MAP\n").unwrap_err();
        assert!(
            e.starts_with("tasks.glsl:2: #undef CUBE_MAP removes a macro"),
            "{e}"
        );
        let e = contained(before, "#line 1 1\n#define CUBE_MAP\n").unwrap_err();
        assert!(
            e.contains("tasks.glsl:1: #define CUBE_MAP redefines"),
            "{e}"
        );
        let e = contained(before, "#line 1 1\n\n\n#endif\n").unwrap_err();
        assert!(
            e.starts_with("tasks.glsl:3: #endif of a conditional"),
            "{e}"
        );
        let e = contained(before, "#line 1 1\n#else\n").unwrap_err();
        assert!(
            e.contains("#else of a conditional the file did not open"),
            "{e}"
        );
        let e = contained(before, "#line 1 1\n#if 0\n").unwrap_err();
        assert!(e.contains("1 conditional(s)"), "{e}");
        // Its own conditionals, balanced, are its own.
        assert!(contained(before, "#ifdef CUBE_MAP\n#else\n#endif\n").is_ok());
    }

    #[test]
    fn directives_are_read_as_the_preprocessor_reads_them() {
        // Hidden in comments: no directives. Spelt over a continuation or after
        // a closed comment: directives.
        let text = "// #undef A\n/* #undef B\n */ #undef C\n#unde\\\nf D\n/* x */ # undef E\n";
        let words: Vec<(String, String, usize)> = directives(text)
            .into_iter()
            .map(|d| (d.name, d.word, d.at.1))
            .collect();
        assert_eq!(
            words,
            [
                ("undef".into(), "C".into(), 3),
                ("undef".into(), "D".into(), 4),
                ("undef".into(), "E".into(), 6),
            ]
        );
    }
}

/// From `src/core/preprocess.rs`.
mod core_preprocess {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::core::preprocess::*;

    #[test]
    fn mesa_and_nvidia_logs_name_the_file() {
        let files = vec![PathBuf::from("/x/a.frag"), PathBuf::from("/x/tasks.glsl")];
        assert_eq!(
            map_log("1:12(5): error: `foo' undeclared", &files),
            "/x/tasks.glsl:12:5: error: `foo' undeclared"
        );
        assert_eq!(
            map_log("0(3) : error C0000: syntax", &files),
            "/x/a.frag:3: error C0000: syntax"
        );
        assert_eq!(map_log("no prefix here", &files), "no prefix here");
    }

    #[test]
    fn includes_number_files_and_record_todos() {
        let dir = std::env::temp_dir().join(format!("labs-pp-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("inc")).unwrap();
        std::fs::write(
            dir.join("main.frag"),
            "#version 330\n#include \"t.glsl\"\nvoid main(){}\n",
        )
        .unwrap();
        std::fs::write(
            dir.join("inc/t.glsl"),
            "float f(){\n#pragma labs_todo(f)\nreturn 0.0;}\n",
        )
        .unwrap();
        let src = preprocess(
            &dir.join("main.frag"),
            410,
            &["A 1".into()],
            &[dir.join("inc")],
        )
        .unwrap();
        assert!(src
            .text
            .starts_with("#version 410 core\n#define A 1\n#line 1 0\n\n#line 1 1\n"));
        assert!(src.text.contains("#line 3 0\nvoid main(){}"));
        assert_eq!(
            src.todos,
            vec![Todo {
                task: "f".into(),
                file: dir.join("inc/t.glsl"),
                line: 2
            }]
        );
        let missing = std::fs::write(dir.join("bad.frag"), "#include \"nope.glsl\"\n");
        assert!(missing.is_ok());
        let e = preprocess(&dir.join("bad.frag"), 450, &[], &[]).unwrap_err();
        assert!(
            e.0.contains("bad.frag:1: #include \"nope.glsl\" not found"),
            "{e}"
        );
    }
}

/// From `src/core/state.rs`.
mod core_state {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::core::state::*;

    #[test]
    fn a_state_comes_back_from_its_numbers_and_no_other_record_does() {
        let mut s = GlState::FRAME;
        s.color_mask = [true, false, true, false];
        s.stencil_ops = [glow::KEEP, glow::ZERO, glow::REPLACE];
        assert_eq!(GlState::from_numbers(&s.to_numbers()), Some(s));
        let mut moved = s.to_numbers();
        moved[0] = 0.37;
        assert_eq!(GlState::from_numbers(&moved), None);
        assert_eq!(GlState::from_numbers(&moved[1..]), None);
    }
}

/// From `src/cpu/bvh.rs`.
mod cpu_bvh {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::cpu::bvh::*;
    use framework::rng::Rng;

    #[test]
    fn bvh_hits_what_brute_force_hits() {
        let mut rng = Rng::new(11);
        // A torus (holes, concavities) and a sphere far off the origin.
        let mut mesh = framework::geometry::torus(1.0, 0.35, 48, 24);
        let sphere = framework::geometry::uv_sphere(24, 12).transformed(
            framework::glam::Mat4::from_translation(Vec3::new(3.0, 0.5, -1.0)),
        );
        let base = mesh.positions.len() as u32;
        mesh.positions.extend(&sphere.positions);
        mesh.normals.extend(&sphere.normals);
        mesh.uvs.extend(&sphere.uvs);
        mesh.indices
            .extend(sphere.indices.iter().map(|t| t.map(|i| i + base)));
        let bvh = Bvh::new(&mesh);
        assert!(bvh.depth() < 40, "depth {}", bvh.depth());
        let (mut hits, mut mismatched) = (0, 0);
        for i in 0..4000 {
            let o = rng.vec3(-4.0, 4.0);
            let d = if i % 2 == 0 {
                rng.unit()
            } else {
                (rng.vec3(-1.0, 1.0) - o).normalize() * rng.range(0.1, 10.0)
            };
            let t_max = if i % 3 == 0 {
                rng.range(0.0, 3.0)
            } else {
                f32::INFINITY
            };
            let (a, b) = (bvh.intersect(o, d, t_max), bvh.intersect_brute(o, d, t_max));
            hits += b.is_some() as usize;
            let same = match (a, b) {
                (Some(a), Some(b)) => (a.t - b.t).abs() <= 1e-5 * b.t.max(1.0),
                (None, None) => true,
                _ => false,
            };
            mismatched += !same as usize;
        }
        assert!(hits > 1000, "only {hits} of 4000 rays hit: a weak test");
        assert_eq!(
            mismatched, 0,
            "{mismatched} of 4000 rays differ from brute force"
        );
    }

    #[test]
    fn axis_aligned_rays_and_empty_meshes() {
        let bvh = Bvh::new(&framework::geometry::plane(2.0, 1.0));
        // Along -Y onto the plane y = 0: a zero direction component in x and z.
        let hit = bvh
            .intersect(Vec3::new(0.3, 1.0, 0.2), -Vec3::Y, 10.0)
            .unwrap();
        assert!((hit.t - 1.0).abs() < 1e-6);
        let w = hit.weights();
        assert!((w.element_sum() - 1.0).abs() < 1e-6 && w.min_element() >= 0.0);
        // In the plane itself: no hit, no NaN.
        assert!(bvh
            .intersect(Vec3::new(-5.0, 0.0, 0.0), Vec3::X, 10.0)
            .is_none());
        assert!(bvh
            .intersect(Vec3::new(0.3, 1.0, 0.2), -Vec3::Y, 0.5)
            .is_none());
        let empty = Bvh::new(&MeshData::default());
        assert!(empty.intersect(Vec3::ZERO, Vec3::X, 1.0).is_none());
    }
}

/// From `src/cpu/heightfield.rs`.
mod cpu_heightfield {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::cpu::heightfield::*;
    use framework::rng::Rng;

    fn random_surface(seed: u64, w: usize, h: usize, scale: f64) -> HeightSurface {
        let mut rng = Rng::new(seed);
        HeightSurface {
            width: w,
            height: h,
            heights: (0..w * h).map(|_| rng.f32() as f64).collect(),
            scale,
        }
    }

    /// The first sign change of `ray z - surface z`, by tiny steps then bisection.
    fn brute(s: &HeightSurface, o: DVec3, d: DVec3, t_max: f64) -> Option<f64> {
        let f = |t: f64| o.z + t * d.z - s.z((o + t * d).truncate());
        if f(0.0) <= 0.0 {
            return Some(0.0);
        }
        let n = 200_000;
        let mut prev = 0.0;
        for k in 1..=n {
            let t = t_max * k as f64 / n as f64;
            if f(t) <= 0.0 {
                let (mut lo, mut hi) = (prev, t);
                for _ in 0..80 {
                    let mid = 0.5 * (lo + hi);
                    if f(mid) <= 0.0 {
                        hi = mid
                    } else {
                        lo = mid
                    }
                }
                return Some(hi);
            }
            prev = t;
        }
        None
    }

    #[test]
    fn exact_intersection_agrees_with_fine_marching() {
        let s = random_surface(51, 8, 6, 0.08);
        let mut rng = Rng::new(52);
        let (mut hits, mut bad) = (0, vec![]);
        for k in 0..200 {
            let o = DVec3::new(rng.f32() as f64, rng.f32() as f64, 0.0);
            // Down into the surface, from steep to grazing (1° above the plane).
            let elevation = (1.0 + 88.0 * rng.f32() as f64).to_radians();
            let az = rng.range(0.0, std::f32::consts::TAU) as f64;
            let d = DVec3::new(
                elevation.cos() * az.cos(),
                elevation.cos() * az.sin(),
                -elevation.sin(),
            );
            let t_max = s.scale / elevation.sin();
            let exact = s.intersect(o, d).map(|h| h.t);
            let marched = brute(&s, o, d, t_max * 1.0001);
            hits += exact.is_some() as usize;
            let same = match (exact, marched) {
                // Bisection brackets the crossing to the last bit: the two agree to
                // rounding, far below the marching step (t_max / 200,000).
                (Some(a), Some(b)) => (a - b).abs() <= 1e-9 * t_max.max(1.0),
                (None, None) => true,
                _ => false,
            };
            if !same {
                bad.push(format!("ray {k}: exact {exact:?}, marched {marched:?}"));
            }
        }
        assert!(
            hits > 190,
            "{hits} of 200 rays hit: every ray into the slab must"
        );
        assert!(
            bad.is_empty(),
            "{} of 200 rays differ: {}",
            bad.len(),
            bad.join("; ")
        );
    }

    #[test]
    fn flat_fields_and_vertical_rays_are_exact() {
        for (level, z) in [(1.0, 0.0), (0.0, -0.1), (0.25, -0.075)] {
            let s = HeightSurface {
                width: 4,
                height: 4,
                heights: vec![level; 16],
                scale: 0.1,
            };
            let d = DVec3::new(0.6, 0.2, -0.3).normalize();
            let hit = s.intersect(DVec3::new(0.3, 0.7, 0.05), d).unwrap();
            assert!(
                (hit.z - z).abs() < 1e-12 && (hit.normal - DVec3::Z).length() < 1e-12,
                "{hit:?}"
            );
        }
        let s = random_surface(53, 5, 7, 0.2);
        let mut rng = Rng::new(54);
        for _ in 0..100 {
            let uv = DVec2::new(rng.range(-2.0, 3.0) as f64, rng.range(-2.0, 3.0) as f64);
            let hit = s.intersect(uv.extend(0.3), -DVec3::Z).unwrap();
            assert!((hit.z - s.z(uv)).abs() < 1e-12 && (hit.uv - uv).length() < 1e-12);
        }
        // Parallel to the plane, above it: no hit; under the surface at t = 0: a hit at 0.
        assert!(s.intersect(DVec3::new(0.2, 0.2, 0.01), DVec3::X).is_none());
        assert_eq!(
            s.intersect(DVec3::new(0.2, 0.2, -0.21), DVec3::X)
                .unwrap()
                .t,
            0.0
        );
    }
}

/// From `src/geometry/clip.rs`.
mod geometry_clip {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::geometry::*;

    #[test]
    fn a_cut_keeps_the_area_on_its_side() {
        let area = |m: &MeshData| {
            m.indices
                .iter()
                .map(|t| {
                    let [a, b, c] = t.map(|i| m.positions[i as usize]);
                    (b - a).cross(c - a).length() * 0.5
                })
                .sum::<f32>()
        };
        // The 2×2 plane y = 0 cut at z = 0.3: keeps z >= 0.3, 2 × 0.7 of it.
        let plane = framework::geometry::plane(2.0, 1.0);
        let cut = clip_by_plane(&plane, Vec4::new(0.0, 0.0, 1.0, -0.3));
        assert!((area(&cut) - 1.4).abs() < 1e-5, "{}", area(&cut));
        assert!(cut.positions.iter().all(|p| p.z >= 0.3 - 1e-6));
        assert!(cut.validate("cut").is_ok());
        // All on one side: all kept, or nothing.
        assert_eq!(
            clip_by_plane(&plane, Vec4::new(0.0, 1.0, 0.0, 1.0))
                .indices
                .len(),
            2
        );
        assert!(clip_by_plane(&plane, Vec4::new(0.0, 1.0, 0.0, -1.0))
            .indices
            .is_empty());
    }
}

/// From `src/geometry/obj.rs`.
mod geometry_obj {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::geometry::*;

    #[test]
    fn missing_uvs_are_named() {
        let path = std::env::temp_dir().join(format!("labs-nouv-{}.obj", std::process::id()));
        std::fs::write(&path, "o tri\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
        let e = load_obj(&path, true).unwrap_err();
        assert!(e.0.contains("`tri` has no texture coordinates"), "{e}");
        let m = load_obj(&path, false).unwrap();
        assert_eq!(m.indices.len(), 1);
        assert!((m.normals[0] - Vec3::Z).length() < 1e-6);
    }
}

/// From `src/geometry/procedural.rs`.
mod geometry_procedural {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::geometry::*;

    /// Faces must wind counter-clockwise seen from outside: the face normal agrees
    /// with the vertex normals, or back-face culling and `glFrontFace` lessons break.
    #[test]
    fn procedural_meshes_wind_outwards_and_use_every_vertex() {
        for (name, m) in [
            ("uv_sphere", uv_sphere(16, 8)),
            ("mirrored_sphere", mirrored_sphere(16, 8)),
            ("plane", plane(2.0, 1.0)),
            ("cube", cube()),
            ("torus", torus(1.0, 0.3, 16, 8)),
            ("cylinder", cylinder(0.5, 2.0, 16, 4)),
        ] {
            m.validate(name).unwrap();
            let bad = (0..m.indices.len())
                .filter(|&f| {
                    let [a, b, c] = m.triangle(f);
                    let face =
                        (m.positions[b] - m.positions[a]).cross(m.positions[c] - m.positions[a]);
                    face.dot(m.normals[a] + m.normals[b] + m.normals[c]) <= 0.0
                })
                .count();
            assert_eq!(
                bad,
                0,
                "{name}: {bad} of {} faces wind inwards",
                m.indices.len()
            );
            let mut used = vec![false; m.vertex_count()];
            m.indices
                .iter()
                .flatten()
                .for_each(|&i| used[i as usize] = true);
            assert!(used.iter().all(|&u| u), "{name}: unused vertices");
        }
    }
}

/// From `src/geometry/remesh.rs`.
mod geometry_remesh {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::geometry::remesh::*;

    /// The regular tetrahedron's Loop limit stays inside it and keeps its centre;
    /// one step quadruples the faces and adds one vertex an edge.
    #[test]
    fn loop_subdivision_counts_and_symmetry() {
        let p = [
            Vec3::new(1.0, 1.0, 1.0),
            Vec3::new(1.0, -1.0, -1.0),
            Vec3::new(-1.0, 1.0, -1.0),
            Vec3::new(-1.0, -1.0, 1.0),
        ];
        let t = [0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2];
        let (q, u) = loop_subdivide(&p, &t);
        assert_eq!((q.len(), u.len()), (4 + 6, 16 * 3));
        let centre = q.iter().sum::<Vec3>() / q.len() as f32;
        assert!(centre.length() < 1e-6, "{centre}");
        // Old vertices: valence 3, β = 3/16: (1 - 9/16) v + 3/16 (sum of 3 others = -v).
        assert!(
            (q[0] - p[0] * (7.0 / 16.0 - 3.0 / 16.0)).length() < 1e-6,
            "{}",
            q[0]
        );
        // Edge points: 3/8 (a + b) + 1/8 (c + d) = 1/4 (a + b) since a + b + c + d = 0.
        assert!(q[4..].iter().all(|e| (e.length() - 0.5).abs() < 1e-6));
    }
}

/// From `src/grading/cache.rs`.
mod grading_cache {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::grading::cache::*;

    #[test]
    fn floats_come_back_as_written_and_a_short_file_is_no_answer() {
        let dir = std::env::temp_dir().join(format!("labs-cache-test-{}", std::process::id()));
        let path = dir.join("a.f32");
        write(&path, &[1.5f32, -0.0, f32::MAX]);
        assert_eq!(read::<f32>(&path, 3), Some(vec![1.5, -0.0, f32::MAX]));
        assert_eq!(read::<f32>(&path, 4), None);
        let wide = dir.join("a.f64");
        let exact = [0.1f64, -1e-300, f64::MIN_POSITIVE];
        write(&wide, &exact);
        assert_eq!(read::<f64>(&wide, 3).as_deref(), Some(&exact[..]));
        let (mut a, mut b) = (Fnv::new(), Fnv::new());
        a.str("ab");
        b.str("a");
        b.str("b");
        assert_ne!(
            a.0, b.0,
            "the length is hashed: \"ab\" is not \"a\" + \"b\""
        );
        let _ = std::fs::remove_dir_all(dir);
    }
}

/// From `src/grading/memo.rs`.
mod grading_memo {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::grading::memo::Memo;

    #[test]
    fn a_value_is_made_once_per_key_and_a_failure_is_not_kept() {
        static MEMO: Memo<&str, usize> = Memo::new();
        let made = std::cell::Cell::new(0);
        let make = |v: Option<usize>| {
            made.set(made.get() + 1);
            v
        };
        assert_eq!(MEMO.get("a", || make(Some(1))).as_deref(), Some(&1));
        assert_eq!(MEMO.get("a", || make(Some(2))).as_deref(), Some(&1));
        assert_eq!(MEMO.get("b", || make(None)), None);
        assert_eq!(MEMO.get("b", || make(Some(3))).as_deref(), Some(&3));
        assert_eq!(made.get(), 3);
    }
}

/// From `src/grading/mod.rs`.
mod grading {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::grading::*;

    #[test]
    fn records_keep_nan_through_json() {
        let mut r = Record::default();
        r.put("v", vec![1.0, f32::NAN, f32::INFINITY]);
        let back: Record = serde_json::from_str(&serde_json::to_string(&r).unwrap()).unwrap();
        let v = back.get("v");
        assert_eq!(v[0], 1.0);
        assert!(v[1].is_nan() && v[2].is_nan(), "{v:?}");
    }

    #[test]
    fn compare_vectors_counts_and_names_the_first_mismatch() {
        let (ok, msg) = compare_vectors(
            &[0.0, 0.0, 1.0, 1.0],
            &[0.0, 0.5, 1.0, f32::NAN],
            2,
            1e-3,
            "x",
        );
        assert!(!ok);
        assert!(
            msg.starts_with("x: 2 of 2 cases differ; first, case 0"),
            "{msg}"
        );
        assert!(compare_vectors(&[1.0, 2.0], &[1.0, 2.0], 2, 0.0, "x").0);
    }

    #[test]
    fn a_picture_with_a_nan_pixel_fails_whatever_its_flip() {
        let with = |nan: Option<f32>| {
            let mut record = Record::default();
            if let Some(n) = nan {
                record.put("nan_pixels", vec![n]);
            }
            Outcome {
                record,
                images: BTreeMap::new(),
            }
        };
        let passed = || Finding::new(true, "FLIP mean 0.01".to_string());
        assert!(finite_picture(&with(Some(0.0)), passed()).passed);
        let Finding {
            passed: ok,
            message,
            ..
        } = finite_picture(&with(Some(3.0)), passed());
        assert!(
            !ok && message.starts_with("3 pixels are NaN or infinite"),
            "{message}"
        );
        assert!(message.ends_with("FLIP mean 0.01"), "{message}");
        // A record without the count is not taken for a clean picture.
        assert!(!finite_picture(&with(None), passed()).passed);
    }
}

/// From `src/grading/digests.rs`.
mod grading_digests {
    use framework::grading::digests::*;

    #[test]
    fn fnv1a_gives_the_published_test_vectors() {
        // draft-eastlake-fnv's FNV-1a 64 of "", "a" and "foobar".
        assert_eq!(fnv1a(*b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(*b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a(*b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn the_cache_keys_hash_is_fnv1a_over_little_endian_bytes() {
        // The seeds and cache keys of `grading::cache::Fnv` fold a number's
        // bytes lowest first: the seeded cases depend on it.
        let words = [0u64, 1, 0x0123_4567_89ab_cdef, u64::MAX];
        let mut h = framework::grading::cache::Fnv::new();
        for w in words {
            h.u64(w);
        }
        assert_eq!(h.0, fnv1a(words.iter().flat_map(|w| w.to_le_bytes())));
    }

    fn pieces(values: &[f32]) -> Vec<(String, Pieces)> {
        let whats = ["the stencil function", "the depth mask", "the front faces"];
        let p = whats
            .iter()
            .zip(values)
            .map(|(w, v)| (w.to_string(), *v))
            .collect();
        vec![("state.pass".to_string(), p)]
    }

    #[test]
    fn a_test_by_digest_passes_on_the_same_pieces_and_names_each_other_one() {
        let digests = of(pieces(&[519.0, 0.0, 2304.0]));
        let text = serde_json::to_string(&digests).unwrap();
        assert!(!text.contains("519") && !text.contains("2304"), "{text}");
        let same = findings(&digests, pieces(&[519.0, 0.0, 2304.0]));
        assert!(same[0].1.passed, "{:?}", same[0].1.message);
        let other = findings(&digests, pieces(&[514.0, 0.0, f32::NAN]));
        let m = &other[0].1.message;
        assert!(!other[0].1.passed);
        assert!(m.starts_with("2 of 3 pieces"), "{m}");
        assert!(
            m.contains("the stencil function") && m.contains("the front faces"),
            "{m}"
        );
        assert!(!m.contains("the depth mask") && !m.contains("519"), "{m}");
        // The same value in another piece has another digest.
        assert_ne!(digest("t", "a", 1.0), digest("t", "b", 1.0));
        assert_ne!(digest("t", "a", 1.0), digest("u", "a", 1.0));
        let short = findings(&digests, pieces(&[519.0, 0.0]));
        assert!(!short[0].1.passed && short[0].1.message.contains("digests of 3 pieces"));
    }
}

/// From `src/grading/numbers.rs`.
mod grading_numbers {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::grading::numbers::*;

    #[test]
    fn a_pair_of_vectors_gives_the_first_then_the_second() {
        let got = flat([(Vec3::new(1.0, 2.0, 3.0), Vec2::new(4.0, 5.0))]);
        assert_eq!(got, [1.0, 2.0, 3.0, 4.0, 5.0]);
    }

    #[test]
    fn floats_come_back_from_their_picture_to_the_bit() {
        let v = [1.5, -0.0, f32::NAN, f32::MIN_POSITIVE, 1e30, -7.25];
        let back = image_floats(&floats_image(&v, 4));
        assert_eq!(back.len(), 8);
        assert!(v.iter().zip(&back).all(|(a, b)| a.to_bits() == b.to_bits()));
    }

    #[test]
    fn a_matrix_gives_its_columns() {
        let m = Mat4::from_cols_array(&std::array::from_fn(|i| i as f32));
        assert_eq!(flat([m]), (0..16).map(|i| i as f32).collect::<Vec<_>>());
    }
}

/// From `src/lab/handout.rs`.
mod lab_handout {
    #[allow(unused_imports)]
    use super::prelude::*;

    #[test]
    fn components_whose_tests_are_all_there_are_written_once() {
        let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        let all = s(&["image.a", "image.b", "state.x", "state.y", "clip.z"]);
        assert_eq!(
            framework::lab::handout::compress(&s(&["state.x", "state.y", "image.a"]), &all),
            "`state.*`, `image.a`"
        );
        assert_eq!(
            framework::lab::handout::compress(&s(&["clip.z"]), &all),
            "`clip.z`"
        );
        let deep = s(&["a.b.x", "a.b.y", "a.c"]);
        assert_eq!(
            framework::lab::handout::compress(&s(&["a.b.y", "a.b.x"]), &deep),
            "`a.b.*`"
        );
    }
}

/// From `src/lab/mixed.rs`.
mod lab_mixed {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::lab::mixed::Mixed;

    framework::tasks! {
        /// Two tasks and a given method that calls both.
        pub trait Toy: Sync {
            fn a(&self, x: i32) -> i32;
            fn b(&self) -> i32;
            fn both(&self, x: i32) -> i32 = both;
        }
    }

    fn both<T: Toy + ?Sized>(t: &T, x: i32) -> i32 {
        t.a(x) * 10 + t.b()
    }

    struct Student;
    impl Toy for Student {
        fn a(&self, x: i32) -> i32 {
            x + 1
        }
        fn b(&self) -> i32 {
            2
        }
        fn both(&self, _: i32) -> i32 {
            -1
        }
    }
    struct Solution;
    impl Toy for Solution {
        fn a(&self, x: i32) -> i32 {
            x + 5
        }
        fn b(&self) -> i32 {
            7
        }
    }

    #[test]
    fn each_task_comes_from_the_side_that_owns_it() {
        let m = |own: &'static [&'static str]| Mixed::<dyn Toy> {
            side: &Student,
            solution: &Solution,
            own,
        };
        assert_eq!((m(&["a"]).a(1), m(&["a"]).b()), (2, 7));
        assert_eq!((m(&["b"]).a(1), m(&["b"]).b()), (6, 2));
        // Not owned, the given method runs its default on the mixture.
        assert_eq!(m(&["a"]).both(1), 27);
        assert_eq!(m(&[]).both(1), 67);
        // Owned, it is the side's own (here an override).
        assert_eq!(m(&["both"]).both(1), -1);
        assert_eq!(framework::lab::mixed::names(RUST_TASKS), ["a", "b"]);
    }

    /// A lab declared with its probes alone: the other hooks keep their
    /// defaults, and the framework names its tests after it.
    mod tenth {
        use framework::grading::Finding;
        use framework::lab::{Declared, Lab, Probe, Side, Sides};

        framework::tasks! {
            pub trait Tasks: Sync {
                fn answer(&self) -> i32;
            }
        }

        framework::lab! {
            pub struct Tenth;
            info: "tenth", "A lab with nothing but probes", "Aucune", [];
            probes: probes;
        }

        fn probes<'a>(lab: &'a Tenth<'a>) -> Vec<Probe<'a>> {
            vec![Probe::cpu("answer", &["answer"])
                .test("answer.value", 1.0)
                .values("answer", |r| Ok(vec![r.code(&lab.tasks).answer() as f32]))
                .check(|c| Finding::new(c.student.get("answer") == [42.0], "right".into()))]
        }

        struct Solution;
        impl Tasks for Solution {
            fn answer(&self) -> i32 {
                42
            }
        }

        #[test]
        fn a_lab_gets_the_hooks_it_leaves_out_and_its_tests_are_named_after_it() {
            let lab = Tenth {
                tasks: Sides {
                    exercise: &Solution,
                    solution: &Solution,
                },
            };
            assert_eq!(lab.info().name, "tenth");
            assert_eq!(lab.rust_tasks(), [("answer", false)]);
            let names: Vec<String> = framework::lab::probes(&lab)
                .iter()
                .flat_map(|p| p.tests.iter().map(|t| t.name.clone()))
                .collect();
            assert_eq!(names, ["tenth.answer.value"]);
            let probes = framework::lab::probes(&lab);
            let out = std::env::temp_dir();
            let run = framework::lab::Run {
                side: Side::Exercise,
                own: &probes[0].tasks,
                glsl: &out,
                gl: None,
                dir: &out,
            };
            let record = probes[0].run(&run).unwrap();
            let record = framework::grading::Outcome::from_record(record, &out).unwrap();
            let graded = probes[0].grade(Ok(&record), Ok(&record), &out);
            assert!(
                graded[0].passed() && graded[0].output == "right",
                "{graded:?}"
            );
            // The defaults of the hooks it left out say what the lab lacks.
            let gl = framework::context::HeadlessContext::new().expect("headless GL");
            let said = |r: framework::Result<()>| r.map_err(|e| e.0).unwrap_err();
            let bench = said(lab.bench(&gl, &out));
            assert!(bench.contains("`tenth` has no benchmark"), "{bench}");
            let render = said(lab.render(&gl, Side::Solution, "front", (8, 8)).map(drop));
            assert!(render.contains("`tenth` draws no scenes"), "{render}");
            // No scenes, no window of its own: said before any window opens.
            let window = said(lab.window(Side::Exercise));
            assert!(window.contains("`tenth` has no window"), "{window}");
        }
    }
}

/// From `src/lab/mod.rs`.
mod lab {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::lab::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn a_todo_in_another_labs_exercise_names_that_lab() {
        let at = |path: &str| format!("task 1 (at {path}:18)");
        let nm = at("exercises/normal_mapping/src/lib.rs");
        assert_eq!(sibling("relief_mapping", &nm), Some("normal_mapping"));
        assert_eq!(sibling("normal_mapping", &nm), None);
        let abs = at("/slot/exercises/normal_mapping/src/lib.rs");
        assert_eq!(sibling("relief_mapping", &abs), Some("normal_mapping"));
        assert_eq!(sibling("relief_mapping", "task 1"), None);
        assert_eq!(sibling("relief_mapping", &at("framework/src/x.rs")), None);
    }

    fn outcome(values: Vec<f32>) -> Outcome {
        let mut record = Record::default();
        record.put("v", values);
        Outcome {
            record,
            images: Default::default(),
        }
    }

    #[test]
    fn a_record_of_another_length_fails_every_test_before_the_check_runs() {
        let checked = AtomicUsize::new(0);
        let probe = Probe::cpu("p", &["t"])
            .test("lab.a", 1.0)
            .test("lab.b", 2.0)
            .run(|_| Ok(Record::default()))
            .verdicts(|c| {
                checked.fetch_add(1, Ordering::Relaxed);
                let ok = c.student.get("v") == c.reference.get("v");
                ["lab.a", "lab.b"]
                    .map(|t| Verdict::of(t, Finding::new(ok, "checked".into())))
                    .to_vec()
            })
            .same_length(&["v"]);
        let out = std::env::temp_dir();
        let reference = outcome(vec![1.0, 2.0, 3.0]);
        let short = probe.grade(Ok(&reference), Ok(&outcome(vec![1.0, 2.0])), &out);
        assert_eq!(checked.load(Ordering::Relaxed), 0, "the check ran");
        assert_eq!(short.len(), 2);
        for t in &short {
            assert!(
                !t.passed() && t.output == "expected 3 values, got 2",
                "{t:?}"
            );
        }
        let same = probe.grade(Ok(&reference), Ok(&outcome(vec![1.0, 2.0, 3.0])), &out);
        assert_eq!(checked.load(Ordering::Relaxed), 1);
        assert!(
            same.iter().all(|t| t.passed() && t.output == "checked"),
            "{same:?}"
        );
    }
}

/// From `src/lab/splice.rs`.
mod lab_splice {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::lab::splice::*;

    const STUDENT: &str = "// header\nvec3 a(vec3 x) {\n#pragma labs_todo(a)\n    return x;\n}\n\n/* b */ float b(float y)\n{\n    if (y > 0.0) { return y; }\n    return -y;\n}\nfloat helper(float z);\n";
    const SOLUTION: &str = "vec3 a(vec3 x) {\n    return 2.0 * x;\n}\nfloat b(float y) { return abs(y); }\nfloat c() { return 1.0; }\n";

    fn files(tag: &str) -> (PathBuf, PathBuf) {
        let dir = std::env::temp_dir().join(format!("labs-splice-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (s, t) = (dir.join("student.glsl"), dir.join("solution.glsl"));
        std::fs::write(&s, STUDENT).unwrap();
        std::fs::write(&t, SOLUTION).unwrap();
        (s, t)
    }

    #[test]
    fn functions_are_found_by_depth_not_by_layout() {
        let lines: Vec<&str> = STUDENT.lines().collect();
        let f = functions(&lines);
        let spans: Vec<_> = f
            .iter()
            .map(|f| (f.name.as_str(), f.start, f.end))
            .collect();
        assert_eq!(spans, [("a", 1, 5), ("b", 6, 11)]);
    }

    #[test]
    fn other_tasks_come_from_the_solution_and_lines_keep_their_origin() {
        let (s, t) = files("own");
        let text = splice(&s, &t, &["a"]).unwrap();
        let code: Vec<&str> = text.lines().filter(|l| !l.starts_with(ORIGIN)).collect();
        assert_eq!(
            code,
            [
                "// header",
                "vec3 a(vec3 x) {",
                "#pragma labs_todo(a)",
                "    return x;",
                "}",
                "",
                "float b(float y) { return abs(y); }",
                "float helper(float z);",
                "float c() { return 1.0; }",
            ]
        );
        let origins: Vec<_> = text
            .lines()
            .filter_map(|l| l.strip_prefix(ORIGIN).and_then(parse_origin))
            .map(|(f, n)| (f == s, n))
            .collect();
        assert_eq!(origins, [(true, 1), (false, 4), (true, 12), (false, 5)]);
        // Splicing the splice again keeps the first origins.
        let dir = s.parent().unwrap().join("again");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("tasks.glsl"), &text).unwrap();
        let twice = splice(&dir.join("tasks.glsl"), &t, &["a", "b", "c"]).unwrap();
        assert_eq!(twice, text);
        assert_eq!(todo_names(&text), ["a"]);
    }
}

/// From `src/plot.rs`.
mod plot {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::plot::*;

    #[test]
    fn a_plot_draws_its_series_in_their_colours() {
        let plot = Plot {
            title: "t".into(),
            x_label: "ms".into(),
            y_label: "deg".into(),
            log_x: true,
            log_y: false,
            series: vec![Series {
                name: "a".into(),
                color: PALETTE[1],
                points: vec![(1.0, 0.0), (10.0, 2.0), (100.0, 1.0)],
                line: true,
            }],
        };
        let img = plot.render(400, 300).unwrap();
        let red = img.pixels().filter(|p| p.0 == PALETTE[1]).count();
        assert!(red > 100, "{red} pixels of the series colour");
        // On a log y axis, values four decades apart are all inside the plot:
        // the lowest point's marker lies near the bottom of the frame, not under it.
        let plot = Plot {
            log_y: true,
            series: vec![Series {
                points: vec![(1.0, 0.01), (10.0, 100.0)],
                line: false,
                ..plot.series.into_iter().next().unwrap()
            }],
            ..plot
        };
        let img = plot.render(400, 300).unwrap();
        let rows: Vec<u32> = img
            .enumerate_pixels()
            .filter(|p| p.2 .0 == PALETTE[1])
            .map(|p| p.1)
            .collect();
        let (top, bottom) = (rows.iter().min().unwrap(), rows.iter().max().unwrap());
        assert!(
            *top < 60 && *bottom > 200 && *bottom < 300 - 40,
            "{top}..{bottom}"
        );
    }

    #[test]
    fn a_plot_is_written_as_png_and_svg_with_its_text() {
        let dir = std::env::temp_dir().join(format!("labs_plot_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let plot = Plot {
            title: "frame time".into(),
            x_label: "ms".into(),
            y_label: "texels".into(),
            log_x: true,
            log_y: true,
            series: vec![Series {
                name: "occlusion".into(),
                color: PALETTE[2],
                points: vec![(3.5e-4, 2.0), (0.02, 0.05)],
                line: true,
            }],
        };
        plot.write(&dir.join("p.png"), (500, 300)).unwrap();
        let png = image::open(dir.join("p.png")).unwrap().to_rgb8();
        assert_eq!(png.dimensions(), (500, 300));
        let svg = std::fs::read_to_string(dir.join("p.svg")).unwrap();
        for text in ["frame time", "texels", "occlusion", "#2CA02C"] {
            assert!(
                svg.to_uppercase().contains(&text.to_uppercase()),
                "the SVG lacks {text}"
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// From `src/table.rs`.
mod table {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::table::*;

    #[test]
    fn table_csv_and_console_share_their_columns() {
        let mut t = Table::new("llvmpipe (LLVM 15, 256 bits)", &["scene", "ms"]);
        t.row(vec!["front".into(), "6.80".into()]);
        t.row(vec!["grazing, far".into(), "12.10".into()]);
        assert_eq!(
            t.csv(),
            "renderer,llvmpipe (LLVM 15; 256 bits)\nscene,ms\nfront,6.80\ngrazing; far,12.10\n"
        );
        assert_eq!(
            t.aligned(),
            "scene            ms\nfront          6.80\ngrazing, far  12.10\n"
        );
    }

    #[test]
    #[should_panic(expected = "a row of 1 cells")]
    fn table_refuses_a_row_of_the_wrong_length() {
        Table::new("r", &["a", "b"]).row(vec!["x".into()]);
    }

    #[test]
    fn the_console_may_show_some_columns_of_the_csv() {
        let mut t = Table::cpu(&["a", "b", "c"]);
        t.row(vec!["x".into(), "1".into(), "22".into()]);
        assert_eq!(t.aligned_only(&["c", "a"]), " c  a\n22  x\n");
    }

    #[test]
    fn a_cpu_table_has_no_renderer_line() {
        let mut t = Table::cpu(&["mesh", "seconds"]);
        t.row(vec!["torus".into(), "0.5".into()]);
        assert_eq!(t.csv(), "mesh,seconds\ntorus,0.5\n");
    }

    #[test]
    fn the_pareto_front_keeps_each_point_better_than_every_cheaper_one() {
        let points = vec![
            (3.0, 0.5, "c"),
            (1.0, 0.9, "a"),
            (2.0, 0.95, "b"),
            (4.0, 0.1, "d"),
            (1.0, 0.7, "a2"),
        ];
        let front: Vec<&str> = pareto_front(points).into_iter().map(|p| p.2).collect();
        // "a" costs as little as "a2" but is worse; "b" is dearer and worse than "a2".
        assert_eq!(front, ["a2", "c", "d"]);
    }
}

/// From `src/text.rs`.
mod text {
    use framework::text::{Lang, Msg, GLOSSARY};

    #[test]
    fn text_locales_choose_english_only_where_they_name_it() {
        for (locale, lang) in [
            ("en_GB.UTF-8", Lang::En),
            ("en", Lang::En),
            ("EN_us", Lang::En),
            ("fr_FR.UTF-8", Lang::Fr),
            ("de_DE.UTF-8", Lang::Fr),
            ("C", Lang::Fr),
            ("", Lang::Fr),
        ] {
            assert_eq!(Lang::of_locale(locale), lang, "{locale:?}");
        }
    }

    /// Every label a lab's window writes (a combo box's, the options of the
    /// tables it offers, every `tr("…")`) has its French in the glossary.
    #[test]
    fn text_every_label_of_the_labs_windows_has_its_french() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(root.join("framework/src/labs"))
            .unwrap()
            .flatten()
            .map(|e| e.path().join("app.rs"))
            .filter(|p| p.is_file())
            .collect();
        files.push(root.join("framework/src/envmap/environment.rs"));
        let quoted = |text: &str, after: &str| -> Vec<String> {
            text.match_indices(after)
                .filter_map(|(at, _)| {
                    let rest = &text[at + after.len()..];
                    Some(rest[..rest.find('"')?].to_string())
                })
                .collect()
        };
        let mut missing = vec![];
        let mut labels = 0;
        for f in &files {
            let text = std::fs::read_to_string(f).unwrap();
            let mut all = quoted(&text, "tr(\"");
            all.extend(quoted(&text, "combo(ui, \""));
            // The options of the tables a combo box offers: `(value, "name")`
            // rows of a `const` array of pairs.
            for table in text.split("\nconst ").skip(1) {
                let body = &table[..table.find("];").unwrap_or(table.len())];
                if body.contains("&str); ") {
                    all.extend(quoted(body, ", \"").into_iter().filter(|o| {
                        !o.chars().all(|c| c.is_ascii_digit())
                            && o.contains(|c: char| c == ' ' || !c.is_ascii_lowercase())
                            || ["sphere", "torus"].contains(&o.as_str())
                    }));
                }
            }
            for label in all {
                labels += 1;
                if !GLOSSARY.iter().any(|(en, _)| *en == label) {
                    missing.push(format!("{}: {label:?}", f.display()));
                }
            }
        }
        assert!(
            labels > 50,
            "only {labels} labels found: the scan lost its patterns"
        );
        assert!(
            missing.is_empty(),
            "{} of {labels} labels have no French:\n{}",
            missing.len(),
            missing.join("\n")
        );
    }

    #[test]
    fn text_messages_differ_by_language_and_carry_their_numbers() {
        let m = Msg::GradeAgain { changed: 3 };
        let (fr, en) = (m.in_lang(Lang::Fr), m.in_lang(Lang::En));
        assert_ne!(fr, en);
        assert!(fr.contains('3') && en.contains('3'), "{fr} / {en}");
        let one = Msg::GradeAgain { changed: 1 }.in_lang(Lang::Fr);
        assert!(one.contains("un fichier a changé"), "{one}");
        let task = Msg::NextTask {
            number: "2b",
            task: "march",
        };
        for lang in Lang::ALL {
            let t = task.in_lang(lang);
            assert!(t.contains("2b") && t.contains("march"), "{t}");
        }
    }
}

/// From `src/watch.rs`.
mod watch {
    #[allow(unused_imports)]
    use super::prelude::*;

    use framework::watch::*;

    #[test]
    fn a_save_an_addition_and_a_removal_are_seen_once() {
        let dir = std::env::temp_dir().join(format!("labs-watch-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("inc")).unwrap();
        std::fs::write(dir.join("inc/tasks.glsl"), "float f();\n").unwrap();
        let mut w = Watch::new(vec![dir.clone()], &["glsl", "frag"]);
        let wait = |w: &mut Watch| {
            std::thread::sleep(INTERVAL + Duration::from_millis(20));
            w.changed()
        };
        assert!(wait(&mut w).is_none(), "nothing changed");
        std::fs::write(dir.join("inc/tasks.glsl"), "float f(); // saved\n").unwrap();
        assert!(wait(&mut w).is_some(), "a save");
        assert!(wait(&mut w).is_none(), "the same save twice");
        std::fs::write(dir.join("notes.txt"), "not a shader").unwrap();
        assert!(wait(&mut w).is_none(), "another kind of file");
        std::fs::write(dir.join("inc/more.frag"), "void main(){}\n").unwrap();
        assert!(wait(&mut w).is_some(), "a new shader");
        std::fs::remove_file(dir.join("inc/more.frag")).unwrap();
        assert!(wait(&mut w).is_some(), "a removed shader");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

mod nmg_height {
    use framework::labs::normal_map_generation::height::channel;

    /// The vectorisable channel (max, min, truncation through i32) gives the
    /// clamped saturating cast's byte for every 4099th f32 bit pattern: NaNs,
    /// infinities, subnormals and both signs among them.
    #[test]
    fn channel_is_the_clamped_cast_for_every_sampled_float() {
        let mut checked = 0u32;
        let mut bits = 0u32;
        let specials = [
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            -1.0,
            1.0,
            0.0,
            -0.0,
        ];
        for v in specials.into_iter().chain(std::iter::from_fn(|| {
            bits = bits.checked_add(4099)?;
            Some(f32::from_bits(bits))
        })) {
            let want = (v * 127.5 + 128.0).clamp(0.0, 255.0) as u8;
            assert_eq!(channel(v), want, "{v:e} ({:#010x})", v.to_bits());
            checked += 1;
        }
        assert_eq!(checked, 7 + u32::MAX / 4099);
    }
}

/// From `src/grading/mod.rs`: a recording's pictures kept in another probe's folder.
mod grading_beside {
    #[allow(unused_imports)]
    use super::prelude::*;

    #[test]
    fn a_recording_reads_a_shared_picture_and_a_workers_record_may_not_name_one() {
        let lab = crate::common::scratch("grading_beside");
        let picture = RgbaImage::from_fn(4, 2, |x, y| image::Rgba([x as u8, y as u8, 7, 255]));
        let mut first = Record::default();
        first.images.insert("truth".into(), "truth.png".into());
        let held = Outcome {
            record: first,
            images: BTreeMap::from([("truth".to_string(), picture.clone())]),
        };
        held.save_packed(&lab.join("a")).unwrap();
        let mut second = Record::default();
        second.images.insert("truth".into(), "truth.png".into());
        second.beside.insert("truth".into(), "a".into());
        for d in ["b", "c"] {
            std::fs::create_dir_all(lab.join(d)).unwrap();
        }
        second.save_packed(&lab.join("b")).unwrap();

        let back = Outcome::load_recorded(&lab.join("b")).unwrap();
        assert_eq!(back.images["truth"], picture);
        // A worker's record naming another folder's picture is refused.
        let refused = Outcome::load(&lab.join("b")).unwrap_err().message();
        assert!(refused.contains("only a recording may"), "{refused}");
        // And a recording names a sibling probe only, never a path.
        second.beside.insert("truth".into(), "../a".into());
        second.save_packed(&lab.join("c")).unwrap();
        let refused = Outcome::load_recorded(&lab.join("c"))
            .unwrap_err()
            .message();
        assert!(refused.contains("not a plain file name"), "{refused}");
        // Saved again, an outcome holds its pictures itself.
        back.save_packed(&lab.join("d")).unwrap();
        assert!(Record::load(&lab.join("d")).unwrap().beside.is_empty());
        assert_eq!(
            Outcome::load(&lab.join("d")).unwrap().images["truth"],
            picture
        );
    }
}
