//! What the scaffold shows of a skeleton: every scene of the environment labs
//! draws its object where the solution's is, never the background alone (a
//! refraction that bends nothing would leave a student a scene they could not
//! tell from a broken window).

use crate::common;
use framework::envmap::sky;
use framework::lab::Side;

/// The environment labs, whose objects `sky::background_only` hides.
const LABS: [&str; 4] = [
    "environment_mapping",
    "dynamic_reflections",
    "refraction",
    "glossy_reflections",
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
    for name in LABS {
        let lab = labs::find(name).expect("a lab of the table");
        for scene in lab.info().scenes {
            scenes += 1;
            let picture = |side| {
                lab.render(&gl, side, scene, SIZE)
                    .unwrap_or_else(|e| panic!("{name}.{scene} on {side:?}: {e}"))
                    .0
            };
            let solution = picture(Side::Solution);
            let background = sky::background_only(|| picture(Side::Solution));
            let skeleton = picture(Side::Exercise);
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
            // The object covers a tenth of the picture at least in every scene.
            if object.len() < (SIZE.0 * SIZE.1 / 10) as usize {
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
    assert!(
        failures.is_empty(),
        "{} of {scenes} scenes:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
