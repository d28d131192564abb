//! The unit tests of the framework's lab modules (`labs`, `envmap`,
//! `tangent_space`); the other modules' are in `framework_units.rs`. The
//! framework has no test target of its own (see its Cargo.toml): here they
//! compile once, against the library the suite links anyway.

/// From `labs/normal_mapping/maps.rs`.
mod normal_mapping_maps {
    use framework::glam::Vec2;
    use framework::labs::normal_mapping::maps::*;

    #[test]
    fn bricks_have_grooves_and_flat_tops() {
        assert_eq!(
            brick_height(Vec2::new(0.0, 0.0)),
            0.0,
            "a joint corner is mortar"
        );
        assert_eq!(
            brick_height(Vec2::new(0.125, 0.0625)),
            1.0,
            "a brick's centre is its top"
        );
        let n = normals_from_height(256, 3.0, brick_height);
        let tilted = n.iter().filter(|v| v.z < 0.99).count();
        assert!(
            tilted > 256 && tilted < 256 * 256 / 2,
            "{tilted} tilted texels"
        );
        assert!(n.iter().all(|v| (v.length() - 1.0).abs() < 1e-5));
    }
}

/// From `labs/normal_map_generation/truth.rs`.
mod normal_map_generation_truth {
    use framework::glam::Vec2;
    use framework::labs::normal_map_generation::truth as this;

    #[test]
    fn raster_covers_centres_on_edges_in_either_winding_and_nothing_without_area() {
        // Legs through texel centres of an 8×8 map: x = 1.5 and y = 1.5 texels.
        let (a, b, c) = (
            Vec2::new(1.5 / 8.0, 1.5 / 8.0),
            Vec2::new(5.5 / 8.0, 1.5 / 8.0),
            Vec2::new(1.5 / 8.0, 5.5 / 8.0),
        );
        let covered = |uv| {
            let mut v: Vec<(u32, u32)> = this::raster(uv, 8, 8)
                .into_iter()
                .filter(|(_, d)| *d >= 0.0)
                .map(|(t, _)| t)
                .collect();
            v.sort();
            v
        };
        let one = covered([a, b, c]);
        // The centres (x + ½, y + ½) with x, y >= 1 and x + y <= 6: 15 texels.
        assert_eq!(one.len(), 15, "{one:?}");
        assert!(one.contains(&(1, 1)) && one.contains(&(5, 1)) && one.contains(&(1, 5)));
        assert_eq!(covered([a, c, b]), one);
        assert!(this::raster([a, b, (a + b) * 0.5], 8, 8).is_empty());
    }
}

/// From `labs/relief_mapping/bench.rs`.
mod relief_mapping_bench {
    use framework::labs::relief_mapping::bench::*;
    use framework::labs::relief_mapping::{truth, Settings, Variant};

    fn point(series: &'static str, variant: Variant, n: f32, ms: f64, error: f64) -> Point {
        Point {
            series,
            variant,
            settings: Settings {
                min_layers: n / 4.0,
                max_layers: n,
                baseline: series.ends_with("no_early_exit"),
                ..Settings::default()
            },
            wall_ms: ms,
            query_ms: 0.0,
            uv: truth::UvError {
                mean: error,
                ..Default::default()
            },
            silhouette: truth::UvError::default(),
            normal_deg: (0.0, 0.0),
            flip_mean: 0.0,
        }
    }

    #[test]
    fn the_summary_interpolates_at_equal_error_and_names_the_front() {
        let o = Variant::Occlusion;
        let points = vec![
            point("occlusion", o, 8.0, 6.0, 0.3),
            point("occlusion", o, 16.0, 8.0, 0.1),
            point("occlusion_fixed_layers", o, 8.0, 8.0, 0.4),
            point("occlusion_fixed_layers", o, 16.0, 16.0, 0.04),
            point("occlusion_no_early_exit", o, 8.0, 9.0, 0.3),
            point("relief", Variant::Relief, 8.0, 12.0, 0.2),
        ];
        // The fixed curve's time at 0.1 texel, interpolated log-log between its points.
        let t = time_at_error(&points, "occlusion_fixed_layers", 0.1).unwrap();
        let want = (8f64.ln()
            + (0.1f64.ln() - 0.4f64.ln()) / (0.04f64.ln() - 0.4f64.ln()) * 2f64.ln())
        .exp();
        assert!((t - want).abs() < 1e-9, "{t} against {want}");
        assert!(time_at_error(&points, "occlusion_fixed_layers", 0.5).is_none());
        let lines = summary(&points).join("\n");
        assert!(lines.contains("occlusion 8 (6.00 ms"), "{lines}");
        assert!(
            !lines.contains("relief 8 (12"),
            "relief is dominated: {lines}"
        );
        assert!(
            lines
                .contains("early exit, 8 layers: 6.00 ms against 9.00 ms without (33 % less time)"),
            "{lines}"
        );
        assert!(
            lines.contains("relief mapping under half a texel (mean): 8 layers"),
            "{lines}"
        );
    }
}

/// From `labs/relief_mapping/truth.rs`.
mod relief_mapping_truth {
    use framework::glam::DVec2;
    use framework::glam::Vec2;
    use framework::labs::relief_mapping::maps::TILE;
    use framework::labs::relief_mapping::scene;
    use framework::labs::relief_mapping::truth::*;

    #[test]
    fn the_error_map_colours_exact_far_nan_and_missing_pixels_apart() {
        let at = DVec2::new(0.25, 0.5);
        let truth = Truth {
            size: (5, 1),
            uv: vec![Some(at), Some(at), Some(at), Some(at), None],
            normal: vec![None; 5],
            image: image::RgbaImage::new(5, 1),
        };
        let texel = 1.0 / TILE as f32;
        let a = at.as_vec2();
        let got = [
            Some(a),
            Some(a + Vec2::new(texel, 0.0)),
            Some(Vec2::NAN),
            None,
            None,
        ];
        let img = uv_error_image(&truth, &got);
        let px = |x| img.get_pixel(x, 0).0;
        assert_eq!(px(0), [0, 0, 0, 255], "exact: black");
        // 1 texel of 2: half way, the end of the red ramp and half the yellow one.
        assert_eq!(px(1), [255, 128, 0, 255], "one texel");
        assert_eq!(px(2), [255, 0, 255, 255], "NaN: magenta");
        assert_eq!(px(3), [0, 255, 255, 255], "drawn by one side only: cyan");
        assert_eq!(px(4), scene::BACKGROUND, "drawn by neither");
    }
}

/// From `tangent_space/frames.rs`.
mod tangent_space_frames {
    use framework::glam::Vec3;
    use framework::tangent_space::frames::*;

    #[test]
    fn any_tangent_is_unit_and_orthogonal_everywhere() {
        let mut worst = 0f32;
        for i in 0..2000 {
            let z = -1.0 + 2.0 * (i as f32 + 0.5) / 2000.0;
            let phi = i as f32 * 2.399_963;
            let r = (1.0 - z * z).sqrt();
            let n = Vec3::new(r * phi.cos(), r * phi.sin(), z).normalize();
            let t = any_tangent(n);
            worst = worst.max((t.length() - 1.0).abs()).max(t.dot(n).abs());
        }
        for n in [Vec3::Z, -Vec3::Z, Vec3::X, -Vec3::Y] {
            let t = any_tangent(n);
            worst = worst.max((t.length() - 1.0).abs()).max(t.dot(n).abs());
        }
        assert!(worst < 1e-5, "worst deviation {worst}");
    }
}
