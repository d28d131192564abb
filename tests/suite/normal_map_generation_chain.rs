//! `labs bake`'s chain from a high-poly alone: the simplifier, the atlas, the cage,
//! the mip-level coverage measure and the whole bake of the scan, each against
//! what it must be independently of the code under test.

use framework::geometry::{remesh, MeshData};
use framework::glam::{Mat4, Vec2, Vec3};
use framework::labs::normal_map_generation::{bake, chain, grade, meshes, render, truth};

fn scan_high() -> MeshData {
    meshes::scan_high().unwrap()
}

/// The scan is the bunny, refined twice by Loop's rule (×16 faces), closed (every
/// edge in two triangles), and its relief moves no vertex more than its amplitude
/// (0.0105) from the smooth limit: 58,784 triangles of one watertight surface.
#[test]
fn scan_is_a_closed_refinement_of_the_bunny() {
    let high = scan_high();
    assert_eq!(high.indices.len(), 3674 * 16);
    let mut edges = std::collections::HashMap::new();
    for t in &high.indices {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *edges.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    let open = edges.values().filter(|&&n| n != 2).count();
    assert_eq!(open, 0, "{open} edges not shared by exactly two triangles");
    let d = remesh::diagonal(&high);
    assert!(
        (2.0..2.8).contains(&d),
        "a unit-sized bunny's diagonal: {d}"
    );
}

/// meshoptimizer collapses edges onto existing vertices: every low-poly vertex is a
/// high-poly vertex; it reaches the asked count (the scan is closed and manifold,
/// nothing blocks a collapse), and its reported error grows as it keeps fewer.
#[test]
fn simplify_keeps_high_poly_vertices_reaches_the_count_and_reports_a_growing_error() {
    let high = scan_high();
    let at: std::collections::HashSet<[u32; 3]> = high
        .positions
        .iter()
        .map(|p| p.to_array().map(f32::to_bits))
        .collect();
    let mut last = 0.0;
    for target in [1764, 588, 176] {
        let s = remesh::simplify(&high, target).unwrap();
        let n = s.mesh.indices.len();
        assert!(
            n <= target && n * 10 >= target * 9,
            "{n} triangles for {target}"
        );
        let strays = s
            .mesh
            .positions
            .iter()
            .filter(|p| !at.contains(&p.to_array().map(f32::to_bits)))
            .count();
        assert_eq!(
            strays, 0,
            "{strays} low-poly vertices are not high-poly ones"
        );
        assert!(
            s.error > last && s.error < 0.05 * remesh::diagonal(&high),
            "{target}: error {} after {last}",
            s.error
        );
        last = s.error;
        assert!(s
            .mesh
            .normals
            .iter()
            .all(|n| (n.length() - 1.0).abs() < 1e-4));
    }
}

/// The atlas keeps the surface (the same triangles in order, corners at the same
/// positions with the same normals), lies inside the unit square, gives every
/// triangle UV area, lets no two triangles share a texel (the bake's overlap
/// count), and is the same atlas every run.
#[test]
fn unwrap_keeps_the_surface_and_lays_out_charts_without_overlap() {
    let high = scan_high();
    let low = remesh::simplify(&high, 588).unwrap().mesh;
    let a = remesh::unwrap(&low, 512, 4, None).unwrap();
    assert_eq!(a.indices.len(), low.indices.len());
    for (t, u) in low.indices.iter().zip(&a.indices) {
        for k in 0..3 {
            let (i, j) = (t[k] as usize, u[k] as usize);
            assert_eq!(low.positions[i], a.positions[j]);
            assert_eq!(low.normals[i], a.normals[j]);
        }
    }
    assert!(a.positions.len() > low.positions.len(), "no seam was cut");
    assert!(a
        .uvs
        .iter()
        .all(|uv| (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y)));
    let flat = a.indices.iter().filter(|t| {
        let [p, q, r] = t.map(|i| a.uvs[i as usize] * 512.0);
        (q - p).perp_dot(r - p).abs() < 1e-3
    });
    assert_eq!(flat.count(), 0, "triangles without UV area");
    assert_eq!(remesh::unwrap(&low, 512, 4, None).unwrap().uvs, a.uvs);
    let lab = &labs::NORMAL_MAP_GENERATION;
    let low = framework::labs::normal_map_generation::with_tangents(a, lab.frames);
    let bvh = framework::cpu::Bvh::new(&high);
    let s = square(512, 0.05);
    let b = bake::bake(lab.tasks.solution, &low, &high, &bvh, &s, None).unwrap();
    assert_eq!(b.overlaps, 0, "texels inside two charts");
}

/// The cage's directions on a flat-shaded cube (each corner three vertices with
/// three face normals): each corner's three copies get one direction, the
/// diagonal (±1, ±1, ±1)/√3, so that rays from either side of a hard edge meet.
#[test]
fn cage_directions_average_split_normals_into_one() {
    let cube = framework::geometry::cube();
    let d = chain::cage_directions(&cube);
    for (p, n) in cube.positions.iter().zip(&d) {
        let want = p.signum() / 3f32.sqrt();
        assert!((*n - want).length() < 1e-5, "at {p}: {n}, want {want}");
    }
    // The cube's own normals are the faces': the split that the cage smooths.
    assert!(cube.normals.iter().all(|n| n.abs().max_element() == 1.0));
}

/// `empty_reads` by hand on an 8×8 map with one baked texel, (2, 2), and its
/// filled neighbourhood (rows and columns 1..=3, as one round of dilation leaves
/// it). Level 0: u = 2.5 - 0.5 = 2 exactly, one texel read, filled: 0. Level 1
/// (4×4): u = 2.5/2 - 0.5 = 0.75, texels 0 and 1 each way; their footprints
/// (0..2 and 2..4) are empty but for (1, 1), whose 2..4 × 2..4 is filled: 3.
/// Level 2 (2×2): u = 0.125, texels 0 and 1 each way, all holding row or column 0
/// or 4..8: 4. Level 3 (1×1): u < 0 clamps to the one texel: 1.
#[test]
fn empty_reads_counts_by_hand() {
    let (w, h) = (8, 8);
    let mut filled = vec![false; w * h];
    let mut baked = vec![false; w * h];
    for y in 1..=3 {
        for x in 1..=3 {
            filled[y * w + x] = true;
        }
    }
    baked[2 * w + 2] = true;
    assert_eq!(chain::empty_reads(&filled, &baked, w, h, 4), [0, 3, 4, 1]);
    // All filled: nothing empty at any level.
    assert_eq!(
        chain::empty_reads(&vec![true; w * h], &baked, w, h, 4),
        [0, 0, 0, 0]
    );
}

/// The level of a screen-filling quad with a `map`² texture over its `size`²
/// pixels is log2(map / size): 1024 over 256 is level 2, 256 over 256 level 0.
#[test]
fn render_level_of_a_screen_filling_quad() {
    let quad = MeshData {
        positions: [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .map(|(x, y)| Vec3::new(x, y, 0.0))
            .to_vec(),
        normals: vec![Vec3::Z; 4],
        uvs: [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
            .map(|(u, v)| Vec2::new(u, v))
            .to_vec(),
        indices: vec![[0, 1, 2], [0, 2, 3]],
        tangents: None,
    };
    for (map, want) in [(1024, 2.0), (256, 0.0), (512, 1.0)] {
        let l = chain::render_level(&quad, Mat4::IDENTITY, (256, 256), (map, map));
        assert!((l - want).abs() < 1e-5, "{map}: {l}");
    }
}

/// The whole chain on the scan at 1 % (588 triangles) with the auto cage and the
/// lab's settings: no ray misses, no overlap, and no empty texel read at the mip
/// levels a 256² render takes (trilinear at λ reads levels ⌊λ⌋ and ⌊λ⌋ + 1; λ the
/// largest over the triangles); and the picture of the low-poly under its map
/// against the high-poly's is within the graded bound (`HIGH_POLY_FLIP_MEAN_MAX`)
/// and at most half the error of the low-poly without its map (the map must carry
/// the detail the simplifier removed).
#[test]
fn chain_bakes_the_scan_with_no_miss_and_no_empty_read() {
    let high = scan_high();
    let lab = &labs::NORMAL_MAP_GENERATION;
    let s = chain::ChainSettings {
        threads: 2,
        ..meshes::SCAN_CHAIN
    };
    let c = chain::run(lab.tasks.solution, lab.frames, &high, None, &s, false).unwrap();
    let b = &c.baked;
    assert_eq!((b.misses, b.overlaps), (0, 0), "misses, overlaps");
    assert!(b.texels > 512 * 512 / 2, "{} texels baked", b.texels);
    // Each hit's offset is where the handout's cast rule (the grader's own copy)
    // finds the high-poly along that texel's ray; none beyond the cage.
    let bvh = framework::cpu::Bvh::new(&high);
    let wrong = (0..b.covered.len())
        .filter(|&i| b.hit[i])
        .filter(|&i| {
            let (p, d) = b.rays[i];
            let h = truth::cast(&bvh, p, d, c.cage).unwrap();
            let forward = bvh.intersect(p, d, c.cage).is_some_and(|f| f.t == h.t);
            let signed = if forward { h.t } else { -h.t };
            (b.offsets[i] - signed).abs() > 1e-4
        })
        .count();
    assert_eq!(wrong, 0, "{wrong} hits whose offset is not the cast's");
    assert!(chain::farthest_hit(b) <= c.cage && chain::farthest_hit(b) > 0.0);
    assert_eq!(
        (c.low.indices.len(), c.cage),
        (588, chain::AUTO_CAGE * c.error.unwrap())
    );
    let ctx = framework::context::HeadlessContext::new().unwrap();
    let cam = render::camera();
    let level = chain::render_level(
        &c.low,
        cam.projection(1.0) * cam.view(),
        render::IMAGE_SIZE,
        (512, 512),
    );
    let used = level.floor() as u32 + 2;
    assert!((2..=8).contains(&used), "a 256² render reads level {level}");
    let empty = chain::empty_reads(&chain::filled(b), &b.covered, 512, 512, used);
    assert!(
        empty.iter().all(|&n| n == 0),
        "empty reads by level at the levels 0..{used} a render at λ {level} reads: {empty:?}"
    );
    let map = framework::labs::normal_map_generation::height::to_rgba8(&b.tangent, 512, 512);
    let want = render::render_mesh(&ctx, &high, None, render::IMAGE_SIZE).unwrap();
    let got =
        render::render_mesh_wrapped(&ctx, &c.low, Some(&map), render::IMAGE_SIZE, false).unwrap();
    let plain = render::render_mesh(&ctx, &c.low, None, render::IMAGE_SIZE).unwrap();
    let (n, with_map, _) = grade::covered_flip(&want, &got);
    let (_, without, _) = grade::covered_flip(&want, &plain);
    println!(
        "scan at 588 triangles: FLIP {:.4} with its map, {:.4} without, over {n} pixels; level {level:.2}",
        with_map.mean, without.mean
    );
    assert!(n > 10_000, "{n} pixels covered");
    assert!(
        with_map.mean <= grade::HIGH_POLY_FLIP_MEAN_MAX && with_map.mean * 2.0 <= without.mean,
        "FLIP {} with the map, {} without",
        with_map.mean,
        without.mean
    );
}

/// The auto cage: three times the simplifier's error, but never 0 (a low-poly
/// that kept every triangle has none: its rays would meet nothing), and 1 % of the
/// diagonal for a low-poly of the user's; the other sizes as given.
#[test]
fn auto_cage_follows_the_error_with_a_floor() {
    let high = framework::geometry::cube();
    let d = remesh::diagonal(&high);
    assert!((d - 12f32.sqrt()).abs() < 1e-5);
    let auto = chain::CageSize::Auto;
    for (got, want) in [
        (auto.distance(&high, Some(0.1)), 0.3),
        (auto.distance(&high, Some(0.0)), 0.001 * d),
        (auto.distance(&high, None), 0.01 * d),
        (chain::CageSize::Units(0.2).distance(&high, Some(0.1)), 0.2),
        (
            chain::CageSize::Fraction(0.5).distance(&high, None),
            0.5 * d,
        ),
    ] {
        assert!((got - want).abs() < 1e-6, "{got}, want {want}");
    }
    // The whole high-poly kept: nothing to simplify, and still every ray hits.
    let lab = &labs::NORMAL_MAP_GENERATION;
    let sphere = framework::geometry::uv_sphere(24, 12);
    let s = chain::ChainSettings {
        triangles: sphere.indices.len(),
        size: (64, 64),
        padding: 2,
        cage: auto,
        dilation: 2,
        threads: 2,
    };
    let c = chain::run(lab.tasks.solution, lab.frames, &sphere, None, &s, false).unwrap();
    assert_eq!(c.low.indices.len(), sphere.indices.len());
    assert_eq!(c.baked.misses, 0, "rays lost with a cage of {}", c.cage);
}

/// The crack a hard edge opens without a cage, and that the cage closes: a
/// flat-shaded cube (each face its own normal) baked from a sphere of radius 1.5
/// round it. Rays leaving either side of an edge along the faces' own normals meet
/// the sphere at two points, √2 |a - 1| apart with a = √(1.5² - 1 - z²): 0.17 at
/// the edge's middle, 0.71 at its ends (where the sphere dips inside the cube): the
/// arc between them is baked by no texel. Along the cage's averaged directions they
/// leave the edge together and meet the sphere at one point, give or take the
/// spacing of the texels' origins.
#[test]
fn cage_closes_the_crack_at_a_hard_edge() {
    let lab = &labs::NORMAL_MAP_GENERATION;
    let cube = remesh::unwrap(&framework::geometry::cube(), 256, 2, None).unwrap();
    let cube = framework::labs::normal_map_generation::with_tangents(cube, lab.frames);
    let mut high = framework::geometry::uv_sphere(96, 48);
    high.positions.iter_mut().for_each(|p| *p *= 1.5);
    let bvh = framework::cpu::Bvh::new(&high);
    let s = square(256, 0.8);
    let crack = |b: &bake::Baked| {
        // The hits of rays leaving within 0.02 of an edge; a ray's face is the
        // axis its origin lies at ±1 on (its corners' coordinate, interpolated).
        let face = |p: Vec3| (0..3).find(|&k| (p[k].abs() - 1.0).abs() < 1e-5);
        let edge: Vec<(Vec3, Option<usize>, Vec3)> = (0..b.covered.len())
            .filter(|&i| b.hit[i])
            .map(|i| {
                let (p, d) = b.rays[i];
                (p, face(p), p + d * b.offsets[i])
            })
            .filter(|(p, _, _)| p.abs().cmpgt(Vec3::splat(0.98)).bitmask().count_ones() >= 2)
            .collect();
        assert!(edge.iter().all(|e| e.1.is_some()), "a ray off the cube");
        let mut widest = 0.0f32;
        for (i, a) in edge.iter().enumerate() {
            for b in &edge[i + 1..] {
                if (a.0 - b.0).length() < 0.03 && a.1 != b.1 {
                    widest = widest.max((a.2 - b.2).length());
                }
            }
        }
        (edge.len(), widest)
    };
    let own = bake::bake(lab.tasks.solution, &cube, &high, &bvh, &s, None).unwrap();
    let directions = chain::cage_directions(&cube);
    let caged = bake::bake_in_cage(
        lab.tasks.solution,
        &cube,
        &directions,
        &high,
        &bvh,
        &s,
        None,
    )
    .unwrap();
    let ((n_own, gap_own), (n_caged, gap_caged)) = (crack(&own), crack(&caged));
    println!("edge rays {n_own} / {n_caged}: widest gap {gap_own:.4} along the faces' normals, {gap_caged:.4} in the cage");
    assert_eq!((own.misses, caged.misses), (0, 0));
    assert!(
        n_own > 100 && n_caged > 100,
        "{n_own}, {n_caged} rays at the edges"
    );
    assert!(
        gap_own > 0.12,
        "no crack along the faces' own normals: {gap_own}"
    );
    assert!(gap_caged < 0.05, "the cage leaves a crack of {gap_caged}");
}

/// A square map of `size`² texels baked through a cage of `cage`, undilated,
/// on two threads.
fn square(size: u32, cage: f32) -> bake::BakeSettings {
    bake::BakeSettings {
        width: size,
        height: size,
        cage,
        dilation: 0,
        threads: 2,
    }
}
