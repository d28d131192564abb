//! The grader must catch typical mistakes: each mistake, written into a copy of
//! the solution's tasks.glsl, fails the tests it concerns and no other test of the
//! probes it touches (every task probe, and the variants that use the task).

use crate::common;

use framework::grading::TestResult;
use framework::lab::{glsl_dir, grade_against, Reference, Side, Sides};
use framework::labs::relief_mapping::ReliefMapping;
use relief_mapping_solution::Solution;
use std::path::Path;
use std::sync::LazyLock;

/// The solution's outcomes as the suite recorded them, read once for every
/// mistake of the catalogue.
static REFERENCE: LazyLock<Reference> =
    LazyLock::new(|| common::recorded_reference("relief_mapping"));

/// The tests of `probes` for the GLSL of `dir`, scratch files in `dir/work`.
fn grade(gl: &framework::Context, probes: &[String], dir: &Path) -> Vec<TestResult> {
    let lab = ReliefMapping {
        tasks: Sides {
            exercise: &Solution,
            solution: &Solution,
        },
        frames: &normal_mapping_solution::Solution,
    };
    grade_against(
        &REFERENCE,
        &lab,
        gl,
        |p| probes.iter().any(|q| q == p),
        dir,
        &dir.join("work"),
    )
}

/// `grade` of `tasks.glsl` written into the scratch folder `name`.
fn grade_glsl(
    gl: &framework::Context,
    name: &str,
    tasks: &str,
    probes: &[String],
) -> Vec<TestResult> {
    let dir = common::scratch(name);
    std::fs::write(dir.join("tasks.glsl"), tasks).unwrap();
    grade(gl, probes, &dir)
}

struct Mistake {
    name: &'static str,
    from: &'static str,
    to: &'static str,
    /// The variant probes the task is used by.
    variants: &'static [&'static str],
    /// Prefixes (after `relief_mapping.`) of the tests that must fail; all the
    /// other tests run must pass.
    fail: &'static [&'static str],
    hint: &'static str,
}

/// What a `displace` that is right only on the polygon fails.
const CURVED_DISPLACEMENT: &[&str] = &[
    "task.displace",
    "displacement.sphere.",
    "displacement.cylinder.",
];

const MISTAKES: [Mistake; 20] = [
    // The control: the solution itself passes every task's test. Its variants
    // are not run again here: the solution passes them in the grading of the
    // solutions (tests/suite/cli.rs), and each variant is run below by a
    // mistake whose other tests must all pass.
    Mistake {
        name: "none",
        from: "return b.xy;",
        to: "return b.xy;",
        variants: &[],
        fail: &[],
        hint: "",
    },
    Mistake {
        name: "bump_forgets_scale",
        from: "normalize(vec3(-scale * hu, -scale * hv, 1.0))",
        to: "normalize(vec3(-hu, -hv, 1.0))",
        variants: &["bump"],
        fail: &[
            "task.bump_normal",
            "bump.bricks.image",
            "bump.bricks_grazing.image",
            "bump.bumps.image",
            "bump.steps.image",
            "bump.sphere.image",
            "bump.cylinder.image",
            "bump.stress.scale_zero",
        ],
        hint: "pixels differ from normal mapping",
    },
    Mistake {
        name: "parallax_wrong_sign",
        from: "return uv - v.xy / v.z * (scale * depth_at(uv));",
        to: "return uv + v.xy / v.z * (scale * depth_at(uv));",
        variants: &["parallax"],
        fail: &[
            "task.parallax",
            "parallax.bricks.",
            "parallax.bricks_grazing.",
            "parallax.bumps.",
            "parallax.steps.",
            "parallax.sphere.",
            "parallax.cylinder.",
            "parallax.zeros.accuracy",
        ],
        hint: "mean error",
    },
    Mistake {
        name: "layer_count_unclamped",
        from: "mix(max_layers, min_layers, clamp(n_dot_v, 0.0, 1.0))",
        to: "mix(max_layers, min_layers, n_dot_v)",
        variants: &[],
        fail: &["task.layer_count"],
        hint: "layer counts are not",
    },
    Mistake {
        name: "search_skips_the_top_layer",
        from: "int i = 0;\n    for (; i < n; ++i) {",
        to: "int i = 1;\n    for (; i < n; ++i) {",
        variants: &["steep"],
        // Not task.occlusion_interpolate nor task.binary_refine: each is graded
        // on the solution's search.
        fail: &["task.linear_search", "steep."],
        hint: "cases differ",
    },
    Mistake {
        name: "occlusion_weight_swapped",
        from: "float w = after / (after - before);",
        to: "float w = before / (before - after);",
        variants: &["occlusion"],
        fail: &[
            "task.occlusion_interpolate",
            "occlusion.bricks.",
            "occlusion.bricks_grazing.",
            "occlusion.bumps.",
            "occlusion.steps.",
            "occlusion.sphere.",
            "occlusion.cylinder.",
            "occlusion.zeros.accuracy",
            // On the plane itself the swapped weight picks the layer above it.
            "occlusion.ones.accuracy",
        ],
        hint: "texture coordinates against the ray-traced surface",
    },
    Mistake {
        name: "displace_from_the_top",
        from: "return p + n * (scale * (height_at(uv) - 1.0));",
        to: "return p + n * (scale * height_at(uv));",
        variants: &["displacement"],
        fail: &[
            "task.displace",
            "displacement.bricks.",
            "displacement.bricks_grazing.",
            "displacement.bumps.",
            "displacement.steps.",
            "displacement.sphere.",
            "displacement.cylinder.",
            "displacement.zeros.accuracy",
            "displacement.ones.accuracy",
        ],
        hint: "drawn where the surface is not",
    },
    Mistake {
        name: "parallax_ignores_scale",
        from: "return uv - v.xy / v.z * (scale * depth_at(uv));",
        to: "return uv - v.xy / v.z * depth_at(uv);",
        variants: &["parallax"],
        fail: &[
            "task.parallax",
            "parallax.bricks.",
            "parallax.bricks_grazing.",
            "parallax.bumps.",
            "parallax.steps.",
            "parallax.sphere.",
            "parallax.cylinder.",
            "parallax.zeros.accuracy",
            "parallax.stress.scale_zero",
        ],
        hint: "pixels differ from normal mapping",
    },
    Mistake {
        name: "parallax_reads_height",
        from: "return uv - v.xy / v.z * (scale * depth_at(uv));",
        to: "return uv - v.xy / v.z * (scale * height_at(uv));",
        variants: &["parallax"],
        fail: &[
            "task.parallax",
            "parallax.bricks.",
            "parallax.bricks_grazing.",
            "parallax.bumps.",
            "parallax.steps.",
            "parallax.sphere.",
            "parallax.cylinder.",
            "parallax.zeros.accuracy",
            "parallax.ones.accuracy",
        ],
        hint: "mean error",
    },
    Mistake {
        name: "limited_divides_by_z",
        from: "return uv - v.xy * (scale * depth_at(uv));",
        to: "return uv - v.xy / v.z * (scale * depth_at(uv));",
        variants: &["parallax_limited"],
        fail: &[
            "task.parallax_limited",
            "parallax_limited.bricks.",
            "parallax_limited.bricks_grazing.",
            "parallax_limited.bumps.image",
            "parallax_limited.steps.",
            "parallax_limited.sphere.image",
            "parallax_limited.cylinder.image",
        ],
        hint: "mean error",
    },
    Mistake {
        name: "search_steps_without_scale",
        from: "vec2 delta = v.xy / v.z * (scale * step);\n    int n = int(layers);",
        to: "vec2 delta = v.xy / v.z * step;\n    int n = int(layers);",
        variants: &["steep", "occlusion", "relief"],
        fail: &[
            "task.linear_search",
            "steep.bricks.",
            "steep.bricks_grazing.",
            "steep.bumps.",
            "steep.steps.",
            "steep.sphere.",
            "steep.cylinder.",
            "steep.zeros.accuracy",
            "steep.stress.scale_zero",
            "occlusion.bricks.",
            "occlusion.bricks_grazing.",
            "occlusion.bumps.",
            "occlusion.steps.",
            "occlusion.sphere.",
            "occlusion.cylinder.",
            "occlusion.zeros.accuracy",
            "occlusion.stress.scale_zero",
            "relief.bricks.",
            "relief.bricks_grazing.",
            "relief.bumps.",
            "relief.steps.",
            "relief.sphere.",
            "relief.cylinder.",
            "relief.zeros.accuracy",
            "relief.stress.scale_zero",
        ],
        hint: "pixels differ from normal mapping",
    },
    Mistake {
        name: "refine_returns_the_upper_end",
        from: "    return b.xy;\n}",
        to: "    return a.xy;\n}",
        variants: &["relief"],
        fail: &[
            "task.binary_refine",
            "relief.bricks.image",
            "relief.bricks_grazing.image",
            "relief.bumps.image",
            "relief.steps.image",
        ],
        hint: "cases differ",
    },
    Mistake {
        name: "displace_ignores_scale",
        from: "return p + n * (scale * (height_at(uv) - 1.0));",
        to: "return p + n * (height_at(uv) - 1.0);",
        variants: &["displacement"],
        fail: &[
            "task.displace",
            "displacement.bricks.",
            "displacement.bricks_grazing.",
            "displacement.bumps.",
            "displacement.steps.",
            "displacement.sphere.",
            "displacement.cylinder.",
            "displacement.zeros.accuracy",
            "displacement.stress.scale_zero",
        ],
        hint: "pixels differ from normal mapping",
    },
    Mistake {
        name: "limited_ignores_scale",
        from: "return uv - v.xy * (scale * depth_at(uv));",
        to: "return uv - v.xy * depth_at(uv);",
        variants: &["parallax_limited"],
        fail: &[
            "task.parallax_limited",
            "parallax_limited.bricks.",
            "parallax_limited.bricks_grazing.",
            "parallax_limited.bumps.",
            "parallax_limited.steps.",
            "parallax_limited.sphere.",
            "parallax_limited.cylinder.",
            "parallax_limited.zeros.accuracy",
            "parallax_limited.stress.scale_zero",
        ],
        hint: "pixels differ from normal mapping",
    },
    Mistake {
        name: "limited_reads_height",
        from: "return uv - v.xy * (scale * depth_at(uv));",
        to: "return uv - v.xy * (scale * height_at(uv));",
        variants: &["parallax_limited"],
        fail: &[
            "task.parallax_limited",
            "parallax_limited.bricks.",
            "parallax_limited.bricks_grazing.",
            "parallax_limited.bumps.",
            "parallax_limited.steps.",
            "parallax_limited.sphere.",
            "parallax_limited.cylinder.",
            "parallax_limited.zeros.accuracy",
            "parallax_limited.ones.accuracy",
        ],
        hint: "mean error",
    },
    Mistake {
        name: "refine_searches_the_layer_after",
        from: "vec3 a = vec3(below.xy + delta, below.z - step);",
        to: "vec3 a = vec3(below.xy - delta, below.z + step);",
        variants: &["relief"],
        fail: &[
            "task.binary_refine",
            "relief.bricks.",
            "relief.bricks_grazing.",
            "relief.bumps.",
            "relief.steps.",
            "relief.sphere.",
            "relief.cylinder.",
            "relief.zeros.accuracy",
            "relief.ones.accuracy",
        ],
        hint: "mean error",
    },
    // Three mistakes only a curved surface shows: on the polygon the normal is +z,
    // the point is (u, v, 0), and each of these draws the solution's pixels.
    Mistake {
        name: "displace_along_z",
        from: "return p + n * (scale * (height_at(uv) - 1.0));",
        to: "return p + vec3(0.0, 0.0, 1.0) * (scale * (height_at(uv) - 1.0));",
        variants: &["displacement"],
        fail: CURVED_DISPLACEMENT,
        hint: "cases differ",
    },
    Mistake {
        name: "displace_from_the_uv",
        from: "return p + n * (scale * (height_at(uv) - 1.0));",
        to: "return vec3(uv, 0.0) + n * (scale * (height_at(uv) - 1.0));",
        variants: &["displacement"],
        fail: CURVED_DISPLACEMENT,
        hint: "drawn where the surface is not",
    },
    Mistake {
        name: "displace_sets_the_depth",
        from: "return p + n * (scale * (height_at(uv) - 1.0));",
        to: "return vec3(p.xy, scale * (height_at(uv) - 1.0));",
        variants: &["displacement"],
        fail: CURVED_DISPLACEMENT,
        hint: "cases differ",
    },
    // Not a mistake: the same search with the ray's point and depth summed step
    // by step. Rounding moves a few ties to the other layer; the search tests
    // allow them (each within a layer), and the variants' pictures do not mind.
    Mistake {
        name: "search_sums_the_steps",
        from: "    int i = 0;\n    for (; i < n; ++i) {\n        if (float(i) * step >= depth_at(uv - float(i) * delta)) {\n            break; // early exit: the layers under the surface are never read\n        }\n    }\n    return vec3(uv - float(i) * delta, float(i) * step);",
        to: "    vec2 p = uv;\n    float d = 0.0;\n    for (int i = 0; i < n; ++i) {\n        if (d >= depth_at(p)) {\n            break;\n        }\n        p -= delta;\n        d += step;\n    }\n    return vec3(p, d);",
        variants: &["steep", "occlusion", "relief"],
        fail: &[],
        hint: "",
    },
];

#[test]
fn relief_mapping_mistakes_glsl() {
    let (_lock, gl) = common::gl();
    let solution =
        std::fs::read_to_string(glsl_dir("relief_mapping", Side::Solution).join("tasks.glsl"))
            .unwrap();
    let tasks: Vec<String> = framework::labs::relief_mapping::cases::TASKS
        .iter()
        .map(|t| format!("task.{t}"))
        .collect();
    // Every variant is run by a mistake whose other tests must pass (the
    // control runs none).
    let lab = labs::find("relief_mapping").expect("the lab");
    let unrun: Vec<String> = framework::lab::probes(lab)
        .iter()
        .filter_map(|p| p.name.strip_prefix("variant."))
        .filter(|v| !MISTAKES.iter().any(|m| m.variants.contains(v)))
        .map(str::to_string)
        .collect();
    assert!(unrun.is_empty(), "variants no mistake runs: {unrun:?}");
    let mut wrong = vec![];
    for m in MISTAKES {
        assert!(
            solution.contains(m.from),
            "{}: the solution no longer contains {:?}",
            m.name,
            m.from
        );
        let mut probes = tasks.clone();
        probes.extend(m.variants.iter().map(|v| format!("variant.{v}")));
        let name = format!("relief_mistake_{}", m.name);
        let results = grade_glsl(&gl, &name, &solution.replace(m.from, m.to), &probes);
        common::keep(&format!("relief_mapping.{}", m.name), &results);
        let failed: Vec<String> = results
            .iter()
            .filter(|t| !t.passed())
            .map(|t| t.name.trim_start_matches("relief_mapping.").to_string())
            .collect();
        let unexpected: Vec<&String> = failed
            .iter()
            .filter(|f| !m.fail.iter().any(|e| f.starts_with(e)))
            .collect();
        let missed: Vec<&&str> = m
            .fail
            .iter()
            .filter(|e| !failed.iter().any(|f| f.starts_with(**e)))
            .collect();
        if !(unexpected.is_empty() && missed.is_empty()) {
            wrong.push(format!(
                "{}: failed {failed:?}; unexpected {unexpected:?}; not caught {missed:?}",
                m.name
            ));
            continue;
        }
        let messages: String = results
            .iter()
            .filter(|t| !t.passed())
            .map(|t| t.output.as_str())
            .collect::<Vec<_>>()
            .join("\n");
        if !messages.contains(m.hint) {
            wrong.push(format!(
                "{}: no message mentions `{}`:\n{messages}",
                m.name, m.hint
            ));
        }
    }
    assert!(
        wrong.is_empty(),
        "{} of {} mistakes:\n{}",
        wrong.len(),
        MISTAKES.len(),
        wrong.join("\n")
    );
}

/// A GLSL syntax error fails the probes that compile the file, with the student's
/// file and line in the message, and crashes nothing.
#[test]
fn relief_mapping_glsl_error_names_the_file_and_line() {
    let (_lock, gl) = common::gl();
    let solution =
        std::fs::read_to_string(glsl_dir("relief_mapping", Side::Solution).join("tasks.glsl"))
            .unwrap();
    let from = "return uv - v.xy * (scale * depth_at(uv));";
    assert!(solution.contains(from));
    let line = solution.lines().position(|l| l.contains(from)).unwrap() + 1;
    let probes = [
        "task.parallax_limited".to_string(),
        "variant.parallax_limited".to_string(),
    ];
    let broken = solution.replace(from, "return uv - v.xy * (scale * depth_at(uv))");
    let results = grade_glsl(&gl, "relief_syntax_error", &broken, &probes);
    assert!(
        results.len() > 5 && results.iter().all(|t| !t.passed()),
        "{results:?}"
    );
    let want = format!("tasks.glsl:{}", line + 1);
    let near = format!("tasks.glsl:{line}");
    for t in &results {
        assert!(
            t.output.contains("shader error")
                && (t.output.contains(&want) || t.output.contains(&near)),
            "{}: {}",
            t.name,
            t.output
        );
    }
}

/// Strict on every argument: each task with one of its parameters replaced by a
/// constant (assigned at the top of the function, so that the rest never sees
/// the value given) fails that task's test. A task that ignores an argument the
/// scenes happen to hold constant (the normal and the point of `displace` on the
/// polygon) is caught by the table's inputs, not only by a picture.
#[test]
fn relief_mapping_every_argument_of_every_task_matters() {
    let (_lock, gl) = common::gl();
    let solution =
        std::fs::read_to_string(glsl_dir("relief_mapping", Side::Solution).join("tasks.glsl"))
            .unwrap();
    let constant = |ty: &str| match ty {
        "float" => "0.05",
        "int" => "3",
        "vec2" => "vec2(0.25, 0.75)",
        "vec3" => "vec3(0.0, 0.0, 1.0)",
        other => panic!("no constant for a parameter of type {other}"),
    };
    let mut survived = vec![];
    let mut tried = 0;
    for task in framework::labs::relief_mapping::cases::TASKS {
        let head = solution
            .lines()
            .find(|l| l.contains(&format!(" {task}(")) && l.trim_end().ends_with('{'))
            .unwrap_or_else(|| panic!("no definition of {task}"));
        let params = &head[head.find('(').unwrap() + 1..head.rfind(')').unwrap()];
        for param in params.split(',') {
            let (ty, name) = param.trim().split_once(' ').unwrap();
            let mutant =
                solution.replacen(head, &format!("{head}\n    {name} = {};", constant(ty)), 1);
            let scratch = format!("relief_argument_{task}_{name}");
            let results = grade_glsl(&gl, &scratch, &mutant, &[format!("task.{task}")]);
            tried += 1;
            if results.iter().all(|t| t.passed()) {
                survived.push(format!("{task} with `{name}` fixed at {}", constant(ty)));
            }
        }
    }
    crate::arguments::assert_all_failed("relief_mapping", (tried, 25), &survived);
}

/// The curved scenes' tangent frames are the normal_mapping lab's tasks 1 to 4:
/// the solution's here, the student's own in the students' edition. Where those
/// are not done yet (the skeleton's `todo!()`), the sphere's and the cylinder's
/// tests fail and say that they wait for normal_mapping; every other test of the
/// variant is graded as before, and passes with the solution's GLSL.
#[test]
fn relief_mapping_curved_scenes_alone_wait_for_normal_mapping() {
    let (_lock, gl) = common::gl();
    let lab = ReliefMapping {
        tasks: Sides {
            exercise: &Solution,
            solution: &Solution,
        },
        frames: &normal_mapping_exercise::Exercise,
    };
    let dir = common::scratch("relief_frames_not_done");
    let probes = ["variant.parallax", "variant.displacement"];
    let results = grade_against(
        &REFERENCE,
        &lab,
        &gl,
        |p| probes.contains(&p),
        &glsl_dir("relief_mapping", Side::Solution),
        &dir.join("work"),
    );
    let curved = |t: &TestResult| t.name.contains(".sphere.") || t.name.contains(".cylinder.");
    let (waiting, others): (Vec<_>, Vec<_>) = results.iter().partition(|t| curved(t));
    // Each variant: the two curved scenes, their picture and their accuracy.
    assert_eq!(waiting.len(), 8, "{results:#?}");
    assert!(others.len() > 10, "{results:#?}");
    let wrong: Vec<String> = waiting
        .iter()
        .filter(|t| t.passed() || !t.output.contains("normal_mapping"))
        .chain(others.iter().filter(|t| !t.passed()))
        .map(|t| format!("{}: {}", t.name, t.output))
        .collect();
    assert!(
        wrong.is_empty(),
        "{} of {} tests graded otherwise:\n{}",
        wrong.len(),
        results.len(),
        wrong.join("\n")
    );
}
