//! The grader must catch typical mistakes: each mistake, applied to the solution,
//! loses points in the tests it concerns and nowhere else.

use crate::common;
use std::sync::LazyLock;

use framework::glam::{Vec2, Vec3};
use framework::glow::{self, HasContext};
use framework::grading::TestResult;
use framework::lab::{grade_against, Reference, Side, Sides};
use framework::labs::glossy_reflections::{GlossyReflections, PrefilterTarget, Tasks};
use framework::Context;
use glossy_reflections_solution::Solution;
use std::path::PathBuf;

/// The solution's outcomes as the suite recorded them, read once for every
/// mistake of the catalogue.
static REFERENCE: LazyLock<Reference> =
    LazyLock::new(|| common::recorded_reference("glossy_reflections"));

/// The solution with one Rust task replaced by a typical wrong version.
#[derive(Clone, Copy, Debug)]
enum Rust {
    RadicalInverseBitsInOrder,
    RadicalInverseTruncatedTo24Bits,
    PhongNormalisedAsBlinn,
    PhongAngleFromUx,
    GgxPdfWithoutJacobian,
    GgxAlphaNotSquared,
    LevelRoughnessOffByOne,
    PassesViewportNotSet,
    PassesLevelZeroOnly,
    PassesFramebufferLeftBound,
    PassesOwnFramebuffer,
    // Not mistakes: correct answers written otherwise, which must pass.
    /// The radical inverse summed bit by bit in f32, the largest digit first.
    RadicalInverseByHalves,
    /// GGX's angle as Walter et al. 2007 write it: `θ_h = atan(α √(u / (1 - u)))`.
    GgxByTangent,
    /// Each face's levels in turn (the handout leaves the order), with
    /// `GL_FRAMEBUFFER` bound.
    PassesFacesFirst,
}

struct Mutant(Rust);

impl Tasks for Mutant {
    fn radical_inverse(&self, i: u32) -> f32 {
        match self.0 {
            Rust::RadicalInverseBitsInOrder => (i as f64 / 4_294_967_296.0) as f32,
            // The 24 high bits of the mirror only, as many as an f32 holds near
            // 1: the small values lose every bit (2^-32 becomes 0).
            Rust::RadicalInverseTruncatedTo24Bits => (i.reverse_bits() >> 8) as f32 / 16_777_216.0,
            Rust::RadicalInverseByHalves => {
                let (mut r, mut f) = (0.0f32, 0.5f32);
                for k in 0..32 {
                    r += f * ((i >> k) & 1) as f32;
                    f *= 0.5;
                }
                r
            }
            _ => Solution.radical_inverse(i),
        }
    }
    fn phong_lobe(&self, u: Vec2, exponent: f32) -> (Vec3, f32) {
        let (l, pdf) = Solution.phong_lobe(u, exponent);
        match self.0 {
            // Blinn-Phong's normalisation (s + 2)/(2π), for the lobe of cos^s.
            Rust::PhongNormalisedAsBlinn => (l, pdf * (exponent + 2.0) / (exponent + 1.0)),
            // The other half of [0, 1): cos θ = u.x^(1/(s+1)), a valid sampler, not the handout's.
            Rust::PhongAngleFromUx => Solution.phong_lobe(Vec2::new(1.0 - u.x, u.y), exponent),
            _ => (l, pdf),
        }
    }
    fn ggx_lobe(&self, u: Vec2, alpha: f32, v: Vec3) -> (Vec3, f32) {
        match self.0 {
            // h's density D(h) cos θ_h taken for l's.
            Rust::GgxPdfWithoutJacobian => {
                let (l, pdf) = Solution.ggx_lobe(u, alpha, v);
                let h = (v + l).normalize();
                (l, pdf * 4.0 * v.dot(h).abs())
            }
            Rust::GgxAlphaNotSquared => Solution.ggx_lobe(u, alpha.sqrt(), v),
            Rust::GgxByTangent => {
                let theta = (alpha * (u.x / (1.0 - u.x)).sqrt()).atan();
                let (c, phi) = (theta.cos().max(0.0), 2.0 * std::f32::consts::PI * u.y);
                let s = (1.0 - c * c).max(0.0).sqrt();
                let h = Vec3::new(s * phi.cos(), s * phi.sin(), c);
                let vh = v.dot(h);
                let a2 = alpha * alpha;
                let t = c * c * (a2 - 1.0) + 1.0;
                let d = a2 / (std::f32::consts::PI * t * t);
                (2.0 * vh * h - v, d * c / (4.0 * vh.abs()))
            }
            _ => Solution.ggx_lobe(u, alpha, v),
        }
    }
    fn roughness_of_level(&self, level: u32, levels: u32) -> f32 {
        match self.0 {
            Rust::LevelRoughnessOffByOne => level as f32 / levels as f32,
            _ => Solution.roughness_of_level(level, levels),
        }
    }
    fn prefilter_passes(
        &self,
        gl: &Context,
        target: &PrefilterTarget,
        draw: &mut dyn FnMut(usize, u32),
        main_viewport: [i32; 4],
    ) {
        let level_of = |level: u32| {
            if matches!(self.0, Rust::PassesLevelZeroOnly) {
                0
            } else {
                level as i32
            }
        };
        match self.0 {
            Rust::PassesViewportNotSet
            | Rust::PassesLevelZeroOnly
            | Rust::PassesFramebufferLeftBound => {
                // SAFETY: the target's objects, on the current context.
                unsafe {
                    gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(target.fbo));
                    for level in 0..target.levels {
                        for face in 0..6 {
                            gl.framebuffer_texture_2d(
                                glow::DRAW_FRAMEBUFFER,
                                glow::COLOR_ATTACHMENT0,
                                glow::TEXTURE_CUBE_MAP_POSITIVE_X + face as u32,
                                Some(target.cube),
                                level_of(level),
                            );
                            if !matches!(self.0, Rust::PassesViewportNotSet) {
                                let m = (target.size >> level).max(1) as i32;
                                gl.viewport(0, 0, m, m);
                            }
                            draw(face, level);
                        }
                    }
                    if !matches!(self.0, Rust::PassesFramebufferLeftBound) {
                        gl.bind_framebuffer(glow::FRAMEBUFFER, None);
                        let [x, y, w, h] = main_viewport;
                        gl.viewport(x, y, w, h);
                    }
                }
            }
            Rust::PassesFacesFirst => {
                // SAFETY: the target's objects, on the current context.
                unsafe {
                    gl.bind_framebuffer(glow::FRAMEBUFFER, Some(target.fbo));
                    for face in 0..6 {
                        for level in 0..target.levels {
                            gl.framebuffer_texture_2d(
                                glow::FRAMEBUFFER,
                                glow::COLOR_ATTACHMENT0,
                                glow::TEXTURE_CUBE_MAP_POSITIVE_X + face as u32,
                                Some(target.cube),
                                level as i32,
                            );
                            let m = (target.size >> level).max(1) as i32;
                            gl.viewport(0, 0, m, m);
                            draw(face, level);
                        }
                    }
                    gl.bind_framebuffer(glow::FRAMEBUFFER, None);
                    let [x, y, w, h] = main_viewport;
                    gl.viewport(x, y, w, h);
                }
            }
            // A framebuffer of its own, the target's cube attached to it.
            Rust::PassesOwnFramebuffer => {
                // SAFETY: a framebuffer made and deleted here, on the current context.
                unsafe {
                    let own = gl.create_framebuffer().unwrap();
                    let mine = PrefilterTarget {
                        fbo: own,
                        ..*target
                    };
                    Solution.prefilter_passes(gl, &mine, draw, main_viewport);
                    gl.delete_framebuffer(own);
                }
            }
            _ => Solution.prefilter_passes(gl, target, draw, main_viewport),
        }
    }
}

fn grade(
    gl: &Context,
    exercise: &dyn Tasks,
    glsl: &std::path::Path,
    dir: &std::path::Path,
) -> Vec<TestResult> {
    let lab = GlossyReflections {
        tasks: Sides {
            exercise,
            solution: &Solution,
        },
        environment: &environment_mapping_solution::Solution,
    };
    grade_against(&REFERENCE, &lab, gl, |_| true, glsl, dir)
}

fn check(label: &str, results: &[TestResult], expected: &[&str], hint: &str) {
    common::check_mistake("glossy_reflections", label, results, expected, hint);
}

/// The scenes that build the prefiltered map (the second with FIS).
const PREFILTERED: [&str; 6] = [
    "scene.end_to_end.sphere_city",
    "scene.truth.sphere_city",
    "scene.end_to_end.torus_sun",
    "scene.truth.torus_sun",
    "scene.end_to_end.sphere_refraction_city",
    "scene.truth.sphere_refraction_city",
];
const PICTURES: [&str; 3] = [
    "scene.end_to_end.sphere_city",
    "scene.end_to_end.torus_sun",
    "scene.end_to_end.sphere_refraction_city",
];
const CITY_AND_PICTURES: [&str; 5] = [
    "scene.end_to_end.sphere_city",
    "scene.truth.sphere_city",
    "scene.end_to_end.torus_sun",
    "scene.end_to_end.sphere_refraction_city",
    "scene.truth.sphere_refraction_city",
];
const SAMPLED: [&str; 2] = [
    "scene.end_to_end.sphere_sampled_sun",
    "scene.truth.sphere_sampled_sun",
];

#[test]
fn glossy_reflections_mistakes_rust() {
    let (_lock, gl) = common::gl();
    let solution_glsl = framework::lab::glsl_dir("glossy_reflections", Side::Solution);
    let cases: Vec<(Rust, Vec<&str>, &str)> = vec![
        (
            Rust::RadicalInverseBitsInOrder,
            vec!["lobes.radical_inverse"],
            "the bits in their own order",
        ),
        (
            Rust::RadicalInverseTruncatedTo24Bits,
            vec!["lobes.radical_inverse"],
            "got 0.000e0",
        ),
        (
            Rust::PhongNormalisedAsBlinn,
            vec!["lobes.phong_pdf"],
            "(s+1)/(2π) cos^s θ",
        ),
        (
            Rust::GgxPdfWithoutJacobian,
            vec!["lobes.ggx_pdf"],
            "the Jacobian 1 / (4 |v·h|)",
        ),
        (
            Rust::GgxAlphaNotSquared,
            vec!["lobes.ggx_direction", "lobes.ggx_pdf"],
            "cos² θ_h = (1 - u.x)/(1 + (α² - 1) u.x)",
        ),
        // The sun's fireflies at 64 samples hide a level's roughness from the torus's truth (its picture shows it).
        (
            Rust::LevelRoughnessOffByOne,
            common::with(&["prefilter.roughness_of_level"], &CITY_AND_PICTURES),
            "level / (levels - 1)",
        ),
        // A viewport left larger than the level only clips: the pictures stay right, the state is wrong.
        (
            Rust::PassesViewportNotSet,
            vec!["prefilter.passes.viewport"],
            "not [0, 0, 32, 32]",
        ),
        (
            Rust::PassesLevelZeroOnly,
            common::with(&["prefilter.passes.attachments"], &PREFILTERED),
            "glFramebufferTexture2D's last argument",
        ),
        (
            Rust::PassesFramebufferLeftBound,
            vec!["prefilter.passes.restore"],
            "expected framebuffer 0",
        ),
        (
            Rust::PassesOwnFramebuffer,
            vec!["prefilter.passes.attachments"],
            "the target's framebuffer is not bound",
        ),
        (
            Rust::PhongAngleFromUx,
            vec!["lobes.phong_direction", "lobes.phong_pdf"],
            "cos θ = (1 - u.x)^(1/(s+1))",
        ),
        (Rust::RadicalInverseByHalves, vec![], ""),
        (Rust::GgxByTangent, vec![], ""),
        (Rust::PassesFacesFirst, vec![], ""),
    ];
    for (mistake, expected, hint) in cases {
        let dir = common::scratch(&format!("mistake_{mistake:?}"));
        let results = grade(&gl, &Mutant(mistake), &solution_glsl, &dir);
        common::keep(&format!("glossy_reflections.{mistake:?}"), &results);
        check(&format!("{mistake:?}"), &results, &expected, hint);
    }
}

fn glsl_mistake(name: &str) -> PathBuf {
    let patch: &[(&str, &str)] = match name {
        "hammersley_bits_in_order" => &[("float(bitfieldReverse(i))", "float(i)")],
        "samples_not_weighted" => &[(
            "sum += radiance(s.xyz, lod) * c;\n        total += c;",
            "sum += radiance(s.xyz, lod);\n        total += 1.0;",
        )],
        "lookup_level_off_by_one" => {
            &[("roughness * float(levels - 1)", "roughness * float(levels)")]
        }
        "srgb_decoded_on_hdr" => &[(
            "return textureLod(prefiltered, r, roughness * float(levels - 1)).rgb;",
            "return pow(textureLod(prefiltered, r, roughness * float(levels - 1)).rgb, vec3(2.2));",
        )],
        "fis_texel_of_one_face" => &[(
            "float omega_p = 4.0 * 3.14159265 / (6.0 * size * size);",
            "float omega_p = 4.0 * 3.14159265 / (size * size);",
        )],
        "ggx_pdf_without_jacobian" => &[("d * c / (4.0 * abs(vh))", "d * c")],
        "refraction_ratio_inverted" => &[("refract(-v, n, 1.0 / ior)", "refract(-v, n, ior)")],
        "phong_about_the_normal" => &[(
            "return vec4(lobe_frame(r) * vec3(sn * cos(phi), sn * sin(phi), c), pdf);",
            "return vec4(lobe_frame(n) * vec3(sn * cos(phi), sn * sin(phi), c), pdf);",
        )],
        // Phong's lobe taken for a mirror already at roughness 0: count samples
        // a hair's breadth from r where the task asks for one look-up.
        "mirror_for_ggx_only" => &[(
            "    if (roughness == 0.0) {",
            "    if (roughness == 0.0 && lobe == GGX) {",
        )],
        "mirror_reflected_the_wrong_way" => &[(
            "        return radiance(2.0 * dot(n, v) * n - v, 0.0);",
            "        return radiance(reflect(v, n), 0.0);",
        )],
        // The look-up in the direction of the view, not of the reflection.
        "lookup_wrong_direction" => &[(
            "textureLod(prefiltered, r, roughness * float(levels - 1))",
            "textureLod(prefiltered, -r, roughness * float(levels - 1))",
        )],
        "refraction_same_roughness" => {
            &[("roughness * sqrt(abs(1.0 - 1.0 / ior) / 2.0)", "roughness")]
        }
        _ => panic!("no mistake {name}"),
    };
    common::patched_glsl("glossy_reflections", name, patch)
}

#[test]
fn glossy_reflections_mistakes_glsl() {
    let (_lock, gl) = common::gl();
    let all_scenes: Vec<&str> = PREFILTERED.iter().chain(&SAMPLED).copied().collect();
    let cases: Vec<(&str, Vec<&str>, &str)> = vec![
        // The sun's fireflies per pixel hide the samples' order from the sampled sphere's truth (its picture shows it).
        (
            "hammersley_bits_in_order",
            common::with(
                &["sampling.hammersley", "scene.end_to_end.sphere_sampled_sun"],
                &PREFILTERED,
            ),
            "its 32 bits reversed",
        ),
        (
            "samples_not_weighted",
            common::with(
                &["sampling.estimator", "sampling.converges", "fis.estimator"],
                &all_scenes,
            ),
            "Σ radiance(l, 0) (n·l) / Σ (n·l)",
        ),
        (
            "lookup_level_off_by_one",
            common::with(&["lookup.level"], &PICTURES),
            "the last level is levels - 1",
        ),
        (
            "srgb_decoded_on_hdr",
            common::with(&["lookup.level"], &PICTURES),
            "linear HDR",
        ),
        (
            "lookup_wrong_direction",
            common::with(&["lookup.level"], &PICTURES),
            "in direction r",
        ),
        // Levels a whole face too blurry: the torus's truth and its picture show it.
        (
            "fis_texel_of_one_face",
            vec![
                "fis.lod",
                "fis.estimator",
                "scene.truth.torus_sun",
                "scene.end_to_end.torus_sun",
            ],
            "Ω_p = 4π/(6 size²)",
        ),
        // The density only sets FIS's levels: the torus's truth and picture show it.
        (
            "ggx_pdf_without_jacobian",
            vec![
                "sampling.lobe_ggx",
                "scene.truth.torus_sun",
                "scene.end_to_end.torus_sun",
            ],
            "D(h) (n·h) / (4 |v·h|)",
        ),
        // Inverted, the critical angle moves: which cases are reflected, and at which roughness, too.
        (
            "refraction_ratio_inverted",
            vec![
                "refraction.direction",
                "refraction.roughness",
                "scene.end_to_end.sphere_refraction_city",
            ],
            "refract(-v, n, 1/ior)",
        ),
        (
            "phong_about_the_normal",
            vec!["sampling.lobe_phong"],
            "about r = 2 (n·v) n - v",
        ),
        // Level 0 is the copy at roughness 0; the pictures read levels 1 to 3 only.
        (
            "mirror_for_ggx_only",
            vec!["sampling.mirror"],
            "radiance(2 (n·v) n - v, 0)",
        ),
        (
            "mirror_reflected_the_wrong_way",
            vec![
                "sampling.mirror",
                "scene.truth.sphere_city",
                "scene.truth.torus_sun",
                "scene.truth.sphere_refraction_city",
            ],
            "radiance(2 (n·v) n - v, 0)",
        ),
        (
            "refraction_same_roughness",
            vec![
                "refraction.roughness",
                "scene.end_to_end.sphere_refraction_city",
            ],
            "sqrt(|1 - 1/ior| / 2)",
        ),
    ];
    for (name, expected, hint) in cases {
        let dir = common::scratch(&format!("mistake_glsl_{name}"));
        let results = grade(&gl, &Solution, &glsl_mistake(name), &dir);
        common::keep(&format!("glossy_reflections.{name}"), &results);
        check(name, &results, &expected, hint);
    }
}
