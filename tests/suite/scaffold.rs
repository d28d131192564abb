//! What the scaffold shows of a skeleton: every named scene of every lab draws
//! its object where the solution's is, never the background alone (a
//! refraction that bends nothing, a mirror whose passes are not written, would
//! leave a student a scene they could not tell from a broken window).

use crate::common;
use framework::lab::background::background_only;
use framework::lab::Side;

/// The scenes that show no object over a background, and why the test passes
/// over them: it checks that these, and only these, are the same with the
/// objects left out.
const NO_OBJECT: [(&str, &str); 10] = [
    (
        "normal_map_generation.brick_normals",
        "a normal map, computed on the CPU",
    ),
    (
        "normal_map_generation.bumpy_sphere_map",
        "a baked normal map",
    ),
    ("normal_map_generation.bunny_map", "a baked normal map"),
    ("normal_map_generation.scan_map", "a baked normal map"),
    (
        "normal_map_generation.scan_misses",
        "the bake's misses, a map",
    ),
    (
        "relief_mapping.ground_truth",
        "the CPU's ray tracing, the same on both sides",
    ),
    ("planar_mirror.off_screen", "the mirror is out of view"),
    ("planar_mirror.behind", "the mirror is behind the camera"),
    (
        "planar_mirror.facing_mirrors",
        "the framework's recursion, the same on both sides",
    ),
    (
        "planar_mirror.facing_mirrors_stencil",
        "the recursion's stencil, the same on both sides",
    ),
];

/// Side of the pictures: enough pixels to count, few enough for llvmpipe.
const SIZE: (u32, u32) = (64, 64);

/// Two 8-bit pictures differ at a pixel by more than this in some channel:
/// a fifth of the range, far above llvmpipe's rounding and the cube map's
/// filtering, which is all that differs between a background and an object
/// that shows exactly the background behind it.
const DIFFERS: i32 = 12;

fn differs(a: &image::Rgba<u8>, b: &image::Rgba<u8>) -> bool {
    (0..3).any(|c| (a[c] as i32 - b[c] as i32).abs() > DIFFERS)
}

#[test]
fn scaffold_skeleton_scenes_show_their_objects() {
    let (_lock, gl) = common::gl();
    let mut failures = vec![];
    let mut scenes = 0;
    let mut data = vec![];
    for lab in labs::LABS {
        let name = lab.info().name;
        for scene in lab.info().scenes {
            scenes += 1;
            let picture = |side| {
                lab.render(&gl, side, scene, SIZE)
                    .unwrap_or_else(|e| panic!("{name}.{scene} on {side:?}: {e}"))
                    .0
            };
            let solution = picture(Side::Solution);
            let background = background_only(|| picture(Side::Solution));
            let skeleton = picture(Side::Exercise);
            let sizes = [&solution, &background, &skeleton].map(|p| p.dimensions());
            if sizes.iter().any(|d| *d != sizes[0]) {
                failures.push(format!(
                    "{name}.{scene}: the pictures' sizes differ, {sizes:?}"
                ));
                continue;
            }
            // Where the solution's object is: where it changes the picture.
            let object: Vec<(u32, u32)> = solution
                .enumerate_pixels()
                .filter(|(x, y, p)| differs(p, background.get_pixel(*x, *y)))
                .map(|(x, y, _)| (x, y))
                .collect();
            let shown = object
                .iter()
                .filter(|&&(x, y)| differs(skeleton.get_pixel(x, y), background.get_pixel(x, y)))
                .count();
            if object.is_empty() {
                data.push(format!("{name}.{scene}"));
            } else if object.len() < (SIZE.0 * SIZE.1 / 20) as usize {
                // Every object covers a twentieth of its picture at least.
                failures.push(format!(
                    "{name}.{scene}: the solution's object changes only {} of {} pixels",
                    object.len(),
                    SIZE.0 * SIZE.1
                ));
            } else if shown * 2 < object.len() {
                failures.push(format!(
                    "{name}.{scene}: the skeleton's picture is the background on {} of the {} \
                     pixels of the solution's object",
                    object.len() - shown,
                    object.len()
                ));
            }
        }
    }
    let listed: Vec<String> = NO_OBJECT.iter().map(|(s, _)| s.to_string()).collect();
    if data != listed {
        failures.push(format!(
            "the scenes the same without their objects are {data:?}, not those listed \
             here, {listed:?}"
        ));
    }
    assert!(
        failures.is_empty(),
        "{} of {scenes} scenes:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
