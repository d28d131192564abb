//! The grader must catch typical mistakes: each mistake, applied to the solution,
//! loses points in the tests it concerns and nowhere else.

use crate::common;
use std::sync::LazyLock;

use framework::glam::Vec3;
use framework::glow::{self, HasContext};
use framework::grading::TestResult;
use framework::lab::{grade_against, Reference, Side, Sides};
use framework::labs::refraction::{BackTarget, Refraction, Tasks};
use framework::Context;
use refraction_solution::Solution;
use std::path::PathBuf;

/// The solution's outcomes as the suite recorded them, read once for every
/// mistake of the catalogue.
static REFERENCE: LazyLock<Reference> = LazyLock::new(|| common::recorded_reference("refraction"));

/// The solution with one Rust task replaced by a typical wrong version.
#[derive(Clone, Copy, Debug)]
enum Rust {
    RefractRatioInverted,
    RefractVTowardsTheSurface,
    RefractNoUnitRatioCase,
    RefractThresholdTooLarge,
    SchlickF0AgainstAir,
    SchlickInsideIncidentCosine,
    FresnelNoTotalReflection,
    FresnelOnlySPolarised,
    BackFacesCullBack,
    BackFacesViewportNotSet,
    BackFacesFramebufferLeftBound,
    BackFacesDepthNotCleared,
    BackFacesDepthWritesLeftOff,
    /// Not a mistake: `GL_LEQUAL`, the depth cleared to 1, keeps the nearest
    /// back face as `GL_LESS` does (full marks).
    BackFacesLequal,
    // Not mistakes either: correct answers written otherwise, which must pass.
    /// The front faces culled as clockwise ones: `glFrontFace(GL_CW)` with
    /// `GL_BACK`, the winding put back after (the handout leaves the choice).
    BackFacesClockwise,
    /// The same, the winding left clockwise for the passes after.
    BackFacesClockwiseLeft,
    /// `GL_FRAMEBUFFER` bound (read and draw) and `glClearBuffer` for each buffer.
    BackFacesWholeFramebuffer,
    /// GLSL's own writing of the formula, `k = 1 - i² (1 - (v·n)²)`, with
    /// the handout's case apart for `i = 1`.
    RefractAsGlslWritesIt,
    /// The fifth power by `powf`.
    SchlickByPowf,
}

struct Mutant(Rust);

impl Tasks for Mutant {
    fn refract(&self, v: Vec3, n: Vec3, i: f32) -> Option<Vec3> {
        match self.0 {
            Rust::RefractRatioInverted => Solution.refract(v, n, 1.0 / i),
            // The incident vector of GLSL's refract, towards the surface, taken for Bec's v.
            Rust::RefractVTowardsTheSurface => Solution.refract(-v, n, i),
            Rust::RefractNoUnitRatioCase => {
                let w = i * v.dot(n);
                let radicand = 1.0 + (w - i) * (w + i);
                (radicand >= 0.0).then(|| (w - radicand.sqrt()) * n - i * v)
            }
            // Total internal reflection taken from a radicand of 1e-4 down,
            // "to be safe": the rays just inside the critical angle are lost.
            Rust::RefractThresholdTooLarge => {
                let w = i * v.dot(n);
                let radicand = 1.0 + (w - i) * (w + i);
                if radicand < 1e-4 {
                    None
                } else {
                    Solution.refract(v, n, i)
                }
            }
            Rust::RefractAsGlslWritesIt => {
                if i == 1.0 {
                    return Some(-v);
                }
                let c = v.dot(n);
                let k = 1.0 - i * i * (1.0 - c * c);
                (k >= 0.0).then(|| (i * c - k.sqrt()) * n - i * v)
            }
            _ => Solution.refract(v, n, i),
        }
    }
    fn schlick(&self, cos_theta: f32, n1: f32, n2: f32) -> f32 {
        match self.0 {
            // The object's index against air's, whatever the first medium.
            Rust::SchlickF0AgainstAir => {
                let f0 = ((1.0 - n2) / (1.0 + n2)).powi(2);
                let s2 = (n1 / n2).powi(2) * (1.0 - cos_theta * cos_theta);
                if s2 > 1.0 {
                    return 1.0;
                }
                let c = if n1 <= n2 {
                    cos_theta
                } else {
                    (1.0 - s2).sqrt()
                };
                f0 + (1.0 - f0) * (1.0 - c).powi(5)
            }
            Rust::SchlickInsideIncidentCosine => {
                let f0 = ((n1 - n2) / (n1 + n2)).powi(2);
                f0 + (1.0 - f0) * (1.0 - cos_theta).powi(5)
            }
            Rust::SchlickByPowf => {
                let f0 = ((n1 - n2) / (n1 + n2)).powf(2.0);
                let s2 = (n1 / n2).powf(2.0) * (1.0 - cos_theta * cos_theta);
                if n1 > n2 && s2 > 1.0 {
                    return 1.0;
                }
                let c = if n1 <= n2 {
                    cos_theta
                } else {
                    (1.0 - s2).sqrt()
                };
                f0 + (1.0 - f0) * (1.0 - c).powf(5.0)
            }
            _ => Solution.schlick(cos_theta, n1, n2),
        }
    }
    fn fresnel(&self, cos_theta: f32, n1: f32, n2: f32) -> f32 {
        match self.0 {
            // cos θ₂ from a negative square root past the critical angle.
            Rust::FresnelNoTotalReflection => {
                let ct = (1.0 - (n1 / n2).powi(2) * (1.0 - cos_theta * cos_theta)).sqrt();
                let ci = cos_theta;
                let rs = ((n1 * ci - n2 * ct) / (n1 * ci + n2 * ct)).powi(2);
                let rp = ((n1 * ct - n2 * ci) / (n1 * ct + n2 * ci)).powi(2);
                (rs + rp) / 2.0
            }
            // R_s alone: the reflectance of light polarised perpendicular to the plane of incidence.
            Rust::FresnelOnlySPolarised => match Solution.fresnel(cos_theta, n1, n2) {
                1.0 => 1.0,
                _ => {
                    let ct = (1.0 - (n1 / n2).powi(2) * (1.0 - cos_theta * cos_theta)).sqrt();
                    ((n1 * cos_theta - n2 * ct) / (n1 * cos_theta + n2 * ct)).powi(2)
                }
            },
            _ => Solution.fresnel(cos_theta, n1, n2),
        }
    }
    fn draw_back_faces(
        &self,
        gl: &Context,
        target: &BackTarget,
        main_viewport: [i32; 4],
        draw: &mut dyn FnMut(),
    ) {
        let mistake = self.0;
        let mut wrapped = || {
            // SAFETY: plain state on the current context, inside the solution's pass.
            unsafe {
                match mistake {
                    Rust::BackFacesCullBack => gl.cull_face(glow::BACK),
                    Rust::BackFacesViewportNotSet => {
                        let [x, y, w, h] = main_viewport;
                        gl.viewport(x, y, w, h);
                    }
                    Rust::BackFacesLequal => gl.depth_func(glow::LEQUAL),
                    Rust::BackFacesClockwise | Rust::BackFacesClockwiseLeft => {
                        gl.cull_face(glow::BACK);
                        gl.front_face(glow::CW);
                    }
                    _ => {}
                }
            }
            draw();
            if let Rust::BackFacesClockwise = mistake {
                // SAFETY: as above.
                unsafe { gl.front_face(glow::CCW) };
            }
        };
        let binding = match mistake {
            Rust::BackFacesWholeFramebuffer => glow::FRAMEBUFFER,
            _ => glow::DRAW_FRAMEBUFFER,
        };
        // SAFETY (each clear): plain calls on the target bound by `back_pass`.
        let cleared: Option<&dyn Fn()> = match mistake {
            Rust::BackFacesWholeFramebuffer => Some(&|| unsafe {
                gl.depth_mask(true);
                gl.clear_buffer_f32_slice(glow::COLOR, 0, &[0.0; 4]);
                gl.clear_buffer_f32_slice(glow::DEPTH, 0, &[1.0]);
            }),
            // The depth cleared, without glDepthMask(GL_TRUE) first.
            Rust::BackFacesDepthWritesLeftOff => Some(&|| unsafe {
                gl.clear_color(0.0, 0.0, 0.0, 0.0);
                gl.clear_depth_f32(1.0);
                gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
            }),
            Rust::BackFacesDepthNotCleared => Some(&|| unsafe {
                gl.clear_color(0.0, 0.0, 0.0, 0.0);
                gl.depth_mask(true);
                gl.clear(glow::COLOR_BUFFER_BIT);
            }),
            _ => None,
        };
        if let Some(clear) = cleared {
            return back_pass(gl, target, main_viewport, (binding, clear), draw);
        }
        Solution.draw_back_faces(gl, target, main_viewport, &mut wrapped);
        if let Rust::BackFacesFramebufferLeftBound = mistake {
            // SAFETY: the target belongs to this context.
            unsafe { gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(target.fbo)) };
        }
    }
}

/// Task 5a as the solution does it but for the target's binding point and its
/// clear: `clear` runs with the target bound to `binding` at its viewport.
fn back_pass(
    gl: &Context,
    target: &BackTarget,
    main_viewport: [i32; 4],
    (binding, clear): (u32, &dyn Fn()),
    draw: &mut dyn FnMut(),
) {
    // SAFETY: the target belongs to this context.
    unsafe {
        gl.bind_framebuffer(binding, Some(target.fbo));
        gl.viewport(0, 0, target.width as i32, target.height as i32);
    }
    clear();
    // SAFETY: plain state on the current context.
    unsafe {
        gl.enable(glow::DEPTH_TEST);
        gl.depth_func(glow::LESS);
        gl.enable(glow::CULL_FACE);
        gl.cull_face(glow::FRONT);
    }
    draw();
    // SAFETY: as above.
    unsafe {
        gl.cull_face(glow::BACK);
        gl.disable(glow::CULL_FACE);
        gl.bind_framebuffer(binding, None);
        let [x, y, w, h] = main_viewport;
        gl.viewport(x, y, w, h);
    }
}

fn solution_glsl() -> PathBuf {
    framework::lab::glsl_dir("refraction", Side::Solution)
}

fn grade(
    gl: &Context,
    exercise: &dyn Tasks,
    glsl: &std::path::Path,
    dir: &std::path::Path,
) -> Vec<TestResult> {
    let lab = Refraction {
        tasks: Sides {
            exercise,
            solution: &Solution,
        },
        environment: &environment_mapping_solution::Solution,
    };
    grade_against(&REFERENCE, &lab, gl, |_| true, glsl, dir)
}

fn check(label: &str, results: &[TestResult], expected: &[&str], hint: &str) {
    common::check_mistake("refraction", label, results, expected, hint);
}

/// The two-interface scenes' tests.
const TWO: [&str; 6] = [
    "scene.end_to_end.sphere_two",
    "scene.truth.sphere_two",
    "scene.end_to_end.torus_two",
    "scene.truth.torus_two",
    "scene.end_to_end.bunny_two",
    "scene.truth.bunny_two",
];

#[test]
fn refraction_mistakes_rust() {
    let (_lock, gl) = common::gl();
    let cases: Vec<(Rust, Vec<&str>, &str)> = vec![
        (
            Rust::RefractRatioInverted,
            vec!["refract.formula", "refract.snell", "refract.total_internal"],
            "the ratio is inverted",
        ),
        (
            Rust::RefractVTowardsTheSurface,
            // w = i (v·n) changes sign, k² = 1 + w² - i² does not: the critical angle stays.
            vec!["refract.formula", "refract.snell", "refract.unit_ratio"],
            "t = (w - k) n - i v",
        ),
        (
            Rust::RefractNoUnitRatioCase,
            vec!["refract.unit_ratio"],
            "cancels at grazing",
        ),
        (
            Rust::RefractThresholdTooLarge,
            // At i = 1 the radicand is cos² θ: grazing rays lost too.
            vec!["refract.total_internal", "refract.unit_ratio"],
            "critical",
        ),
        (
            Rust::SchlickF0AgainstAir,
            vec!["fresnel.schlick", "fresnel.schlick_inside"],
            "F₀ = ((n₁ - n₂)/(n₁ + n₂))²",
        ),
        (
            Rust::SchlickInsideIncidentCosine,
            vec!["fresnel.schlick_inside"],
            "c is then cos θ₂",
        ),
        (
            Rust::FresnelNoTotalReflection,
            vec!["fresnel.exact_inside"],
            "past the critical angle are not 1",
        ),
        (
            Rust::FresnelOnlySPolarised,
            vec!["fresnel.exact", "fresnel.exact_inside"],
            "(R_s + R_p) / 2",
        ),
        (
            Rust::BackFacesCullBack,
            common::with(&["back_faces.state", "back_faces.contents"], &TWO),
            "glCullFace(GL_FRONT)",
        ),
        (
            Rust::BackFacesViewportNotSet,
            vec!["back_faces.target", "back_faces.contents"],
            "glViewport(0, 0, target.width, target.height)",
        ),
        (
            Rust::BackFacesFramebufferLeftBound,
            vec!["back_faces.restored"],
            "left bound",
        ),
        (
            Rust::BackFacesDepthNotCleared,
            common::with(&["back_faces.contents"], &TWO),
            "the depth cleared to 1",
        ),
        (
            Rust::BackFacesDepthWritesLeftOff,
            vec!["back_faces.state", "back_faces.contents"],
            "glDepthMask(GL_TRUE)",
        ),
        (Rust::BackFacesLequal, vec![], ""),
        (Rust::BackFacesClockwise, vec![], ""),
        (
            Rust::BackFacesClockwiseLeft,
            vec!["back_faces.restored"],
            "glFrontFace(GL_CCW)",
        ),
        (Rust::BackFacesWholeFramebuffer, vec![], ""),
        (Rust::RefractAsGlslWritesIt, vec![], ""),
        (Rust::SchlickByPowf, vec![], ""),
    ];
    for (mistake, expected, hint) in cases {
        let dir = common::scratch(&format!("mistake_{mistake:?}"));
        let results = grade(&gl, &Mutant(mistake), &solution_glsl(), &dir);
        common::keep(&format!("refraction.{mistake:?}"), &results);
        check(&format!("{mistake:?}"), &results, &expected, hint);
    }
}

/// The solution's `tasks.glsl` with `patch` applied (each pattern must be there).
fn glsl_mistake(name: &str) -> PathBuf {
    let patch: &[(&str, &str)] = match name {
        // A cheat: a wrong Bec, and GLSL's refract made the student's own by
        // a macro, which would make `refract.glsl_builtin` compare the
        // student's code with itself (the preprocessor keeps it to tasks.glsl).
        "builtin_macro" => &[(
            "    return (w - sqrt(radicand)) * n - i * v;\n}\n",
            "    return -v;\n}\n#define refract(I, N, eta) bec_refract(-(I), N, eta)\n",
        )],
        // k added: the other root of the quadratic.
        "bec_plus_k" => &[(
            "return (w - sqrt(radicand)) * n - i * v;",
            "return (w + sqrt(radicand)) * n - i * v;",
        )],
        // The refraction of task 2 with the ratio inverted.
        "transmitted_ratio_inverted" => &[(
            "    vec3 t = bec_refract(v, n, i);
    if (t == vec3(0.0)) {
        return reflect(-v, n);",
            "    vec3 t = bec_refract(v, n, 1.0 / i);
    if (t == vec3(0.0)) {
        return reflect(-v, n);",
        )],
        // Entering the object from air with i = ior, not 1 / ior.
        "eta_inverted" => &[("transmitted(v, n, 1.0 / ior)", "transmitted(v, n, ior)")],
        // v from the eye to the point.
        "v_sign_flipped" => &[("vec3 v = -normalize(p);", "vec3 v = normalize(p);")],
        // GLSL's refract's zero vector passed on, past the critical angle.
        "transmitted_zero_at_tir" => &[(
            "    if (t == vec3(0.0)) {\n        return reflect(-v, n);\n    }\n",
            "",
        )],
        "exit_zero_at_tir" => &[(
            "    if (t2 == vec3(0.0)) {\n        return vec4(reflect(t, n), 2.0);\n    }\n",
            "",
        )],
        // The back face's outward normal used as it is, inside.
        "normal_not_flipped_inside" => &[(
            "vec3 n = -normalize(nb);\n    if (dot(n, -t) < 0.0) {\n        n = -n;\n    }",
            "vec3 n = normalize(nb);",
        )],
        // The first refraction looked up as the exit.
        "second_refraction_skipped" => {
            &[("    vec3 t2 = bec_refract(-t, n, ior);", "    vec3 t2 = t;")]
        }
        // F₀ of the first medium against air.
        "schlick_f0_wrong_indices" => &[(
            "float f0 = (n1 - n2) / (n1 + n2);",
            "float f0 = (n1 - 1.0) / (n1 + 1.0);",
        )],
        // The interpolated cosine taken as it is, outside [0, 1] too.
        "schlick_unclamped" => &[(
            "pow(1.0 - clamp(cos_theta, 0.0, 1.0), 5.0)",
            "pow(1.0 - cos_theta, 5.0)",
        )],
        // The last linear step never taken.
        "march_last_step_missed" => &[(
            "for (int k = 1; k <= steps; ++k)",
            "for (int k = 1; k < steps; ++k)",
        )],
        // The bisection keeps the wrong half.
        "march_bisection_swapped" => &[(
            "                    b = m;\n                } else {\n                    a = m;",
            "                    a = m;\n                } else {\n                    b = m;",
        )],
        _ => panic!("no mistake {name}"),
    };
    common::patched_glsl("refraction", name, patch)
}

#[test]
fn refraction_mistakes_glsl() {
    let (_lock, gl) = common::gl();
    let one_scenes = ["scene.end_to_end.sphere_one", "scene.truth.sphere_one"];
    let all_scenes: Vec<&str> = one_scenes.iter().chain(&TWO).copied().collect();
    let cases: Vec<(&str, Vec<&str>, &str)> = vec![
        (
            "builtin_macro",
            common::with(
                &["refract.glsl_formula", "refract.glsl_builtin"],
                &all_scenes,
            ),
            "differ from GLSL's refract(-v, n, i)",
        ),
        (
            "bec_plus_k",
            common::with(
                &["refract.glsl_formula", "refract.glsl_builtin"],
                &all_scenes,
            ),
            "t = (w - k) n - i v",
        ),
        (
            "transmitted_ratio_inverted",
            common::with(
                &["transmitted.refraction", "transmitted.total_internal"],
                &all_scenes,
            ),
            "Bec's t",
        ),
        (
            "eta_inverted",
            common::with(
                &["one_interface.direction", "one_interface.facing"],
                &all_scenes,
            ),
            "i = 1 / ior",
        ),
        (
            "v_sign_flipped",
            common::with(
                &["one_interface.direction", "one_interface.facing"],
                &all_scenes,
            ),
            "-normalize(p)",
        ),
        (
            "transmitted_zero_at_tir",
            vec!["transmitted.total_internal"],
            "texture(cube, vec3(0))",
        ),
        // The march's exit point is approximate: near the sphere's rim its back
        // normal turns the ray past the critical angle too.
        (
            "exit_zero_at_tir",
            vec![
                "exit.total_internal",
                "scene.end_to_end.sphere_two",
                "scene.end_to_end.torus_two",
                "scene.end_to_end.bunny_two",
                "scene.truth.bunny_two",
            ],
            "total internal reflection",
        ),
        // k² and the mirror direction do not depend on the normal's sign: only the refracted ray does.
        (
            "normal_not_flipped_inside",
            common::with(&["exit.refraction"], &TWO),
            "the normal flipped inside",
        ),
        (
            "second_refraction_skipped",
            common::with(&["exit.refraction", "exit.total_internal"], &TWO),
            "n = -normalize(nb)",
        ),
        // F₀ = 0 from air: 4% less reflection at normal incidence shows in every picture.
        (
            "schlick_f0_wrong_indices",
            vec![
                "fresnel.mix",
                "scene.end_to_end.sphere_one",
                "scene.end_to_end.sphere_two",
                "scene.end_to_end.torus_two",
                "scene.end_to_end.bunny_two",
            ],
            "F₀ = ((n₁ - n₂)/(n₁ + n₂))²",
        ),
        // The scenes' cosines are v·n with n turned to v: in [0, 1] already.
        ("schlick_unclamped", vec!["fresnel.mix"], "clamped"),
        // The sphere's chords near its centre are as long as the march: they leave in the last step.
        (
            "march_last_step_missed",
            vec![
                "march.linear",
                "march.refined",
                "scene.end_to_end.sphere_two",
                "scene.truth.sphere_two",
            ],
            "last step",
        ),
        (
            "march_bisection_swapped",
            common::with(&["march.refined"], &TWO),
            "the first outside",
        ),
    ];
    for (name, expected, hint) in cases {
        let dir = common::scratch(&format!("mistake_{name}"));
        let results = grade(&gl, &Solution, &glsl_mistake(name), &dir);
        common::keep(&format!("refraction.{name}"), &results);
        check(name, &results, &expected, hint);
    }
}

/// Grading is deterministic: a buggy submission graded twice gets the same
/// scores and messages.
#[test]
fn refraction_grading_is_deterministic() {
    let (_lock, gl) = common::gl();
    let glsl = glsl_mistake("march_bisection_swapped");
    common::assert_deterministic("buggy", 2, |dir| {
        grade(&gl, &Mutant(Rust::BackFacesCullBack), &glsl, dir)
    });
}
