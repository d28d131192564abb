//! Every correct answer accepted, in whatever form the task allows: each entry
//! writes one GLSL task of a solution otherwise (another formula for the same
//! value, a built-in for a hand-written step, another of the answers a task
//! allows) and must pass every test of every probe that names the task. A
//! grader that compares to the bit, or that expects the reference's choice
//! where the handout leaves one, fails here.

use crate::arguments::{failed_tests, probes_of};
use crate::common;
use framework::lab::{probes, Side};

/// One answer written otherwise: `from` in the lab's solution `tasks.glsl`
/// becomes `to`; `task` is the function it is in.
struct Alternative {
    lab: &'static str,
    name: &'static str,
    task: &'static str,
    from: &'static str,
    to: &'static str,
}

const ALTERNATIVES: &[Alternative] = &[
    Alternative {
        lab: "normal_mapping",
        name: "decode_by_fma",
        task: "decode_normal",
        from: "return normalize(rgb * 2.0 - 1.0);",
        to: "return normalize(fma(rgb, vec3(2.0), vec3(-1.0)));",
    },
    Alternative {
        lab: "normal_mapping",
        name: "tangent_to_object_summed",
        task: "shading_normal",
        from: "vec3 n_object = mat3(T, B, N) * decode_normal(texel);",
        to: "vec3 d = decode_normal(texel);\n    vec3 n_object = d.x * T + d.y * B + d.z * N;",
    },
    Alternative {
        lab: "environment_mapping",
        name: "reflection_by_hand",
        task: "world_reflection",
        from: "vec3 r = reflect(normalize(p), normalize(n));",
        to: "vec3 u = normalize(p);\n    vec3 m = normalize(n);\n    vec3 r = u - 2.0 * dot(m, u) * m;",
    },
    Alternative {
        lab: "environment_mapping",
        name: "sphere_map_by_half_vector",
        task: "sphere_map_st",
        from: "    float m = 2.0 * sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0));\n    if (m == 0.0) {\n        return vec2(1.0, 0.5);\n    }\n    return r.xy / m + 0.5;",
        to: "    vec3 h = r + vec3(0.0, 0.0, 1.0);\n    float len = length(h);\n    if (len == 0.0) {\n        return vec2(0.5, 0.0);\n    }\n    return 0.5 * h.xy / len + 0.5;",
    },
    Alternative {
        lab: "planar_mirror",
        name: "distance_by_parts",
        task: "mirror_clip_distance",
        from: "return dot(plane, vec4(p, 1.0));",
        to: "return dot(plane.xyz, p) + plane.w;",
    },
    Alternative {
        lab: "refraction",
        name: "refract_as_glsl_writes_it",
        task: "bec_refract",
        from: "    float w = i * dot(v, n);\n    float radicand = 1.0 + (w - i) * (w + i);\n    if (radicand < 0.0) {\n        return vec3(0.0);\n    }\n    return (w - sqrt(radicand)) * n - i * v;",
        to: "    float c = dot(v, n);\n    float k = 1.0 - i * i * (1.0 - c * c);\n    if (k < 0.0) {\n        return vec3(0.0);\n    }\n    return (i * c - sqrt(k)) * n - i * v;",
    },
    Alternative {
        lab: "refraction",
        name: "total_reflection_by_length",
        task: "transmitted",
        from: "    if (t == vec3(0.0)) {\n        return reflect(-v, n);\n    }",
        to: "    if (dot(t, t) == 0.0) {\n        return 2.0 * dot(n, v) * n - v;\n    }",
    },
    Alternative {
        lab: "refraction",
        name: "fresnel_weights_by_hand",
        task: "fresnel_mix",
        from: "    float f = f0 + (1.0 - f0) * pow(1.0 - clamp(cos_theta, 0.0, 1.0), 5.0);\n    return mix(refracted, reflected, f);",
        to: "    float x = 1.0 - clamp(cos_theta, 0.0, 1.0);\n    float f = f0 + (1.0 - f0) * x * x * x * x * x;\n    return f * reflected + (1.0 - f) * refracted;",
    },
    Alternative {
        lab: "refraction",
        name: "normal_by_faceforward",
        task: "one_interface",
        from: "    n = normalize(n);\n    if (dot(n, v) < 0.0) {\n        n = -n;\n    }",
        to: "    n = faceforward(normalize(n), -v, normalize(n));",
    },
    Alternative {
        lab: "glossy_reflections",
        name: "radical_inverse_by_halves",
        task: "hammersley",
        from: "    return vec2(float(i) / float(n), float(bitfieldReverse(i)) * 2.3283064365386963e-10);",
        to: "    float r = 0.0;\n    float f = 0.5;\n    for (uint k = i; k > 0u; k >>= 1u) {\n        r += f * float(k & 1u);\n        f *= 0.5;\n    }\n    return vec2(float(i) / float(n), r);",
    },
    Alternative {
        lab: "glossy_reflections",
        name: "fis_lod_by_differences",
        task: "fis_lod",
        from: "    return max(0.5 * log2(omega_s / omega_p) - 1.0, 0.0);",
        to: "    return max(0.5 * (log2(omega_s) - log2(omega_p)) - 1.0, 0.0);",
    },
    Alternative {
        lab: "glossy_reflections",
        name: "level_by_mix",
        task: "glossy_lookup",
        from: "return textureLod(prefiltered, r, roughness * float(levels - 1)).rgb;",
        to: "return textureLod(prefiltered, r, mix(0.0, float(levels - 1), roughness)).rgb;",
    },
    Alternative {
        lab: "relief_mapping",
        name: "gradient_halved_after",
        task: "bump_normal",
        from: "    float hu = (height_at(uv + vec2(d.x, 0.0)) - height_at(uv - vec2(d.x, 0.0))) / (2.0 * d.x);\n    float hv = (height_at(uv + vec2(0.0, d.y)) - height_at(uv - vec2(0.0, d.y))) / (2.0 * d.y);",
        to: "    vec2 du = vec2(d.x, 0.0);\n    vec2 dv = vec2(0.0, d.y);\n    float hu = 0.5 * (height_at(uv + du) - height_at(uv - du)) / d.x;\n    float hv = 0.5 * (height_at(uv + dv) - height_at(uv - dv)) / d.y;",
    },
    Alternative {
        lab: "relief_mapping",
        name: "parallax_divided_last",
        task: "parallax",
        from: "return uv - v.xy / v.z * (scale * depth_at(uv));",
        to: "return uv - (scale * depth_at(uv) / v.z) * v.xy;",
    },
    Alternative {
        lab: "relief_mapping",
        name: "layer_count_by_round",
        task: "layer_count",
        from: "return floor(mix(max_layers, min_layers, clamp(n_dot_v, 0.0, 1.0)) + 0.5);",
        to: "float t = clamp(n_dot_v, 0.0, 1.0);\n    return round(max_layers + t * (min_layers - max_layers));",
    },
    Alternative {
        lab: "relief_mapping",
        name: "occlusion_by_mix",
        task: "occlusion_interpolate",
        from: "    return below.xy + w * (above - below.xy);",
        to: "    return mix(below.xy, above, w);",
    },
    Alternative {
        lab: "relief_mapping",
        name: "refine_by_mix",
        task: "binary_refine",
        from: "        vec3 m = 0.5 * (a + b);",
        to: "        vec3 m = mix(a, b, 0.5);",
    },
    Alternative {
        lab: "relief_mapping",
        name: "displace_by_depth",
        task: "displace",
        from: "    return p + n * (scale * (height_at(uv) - 1.0));",
        to: "    return p - scale * depth_at(uv) * n;",
    },
];

#[test]
fn glsl_alternatives_pass_every_test_of_their_task() {
    let (_lock, gl) = common::gl();
    let mut wrong = vec![];
    for a in ALTERNATIVES {
        let lab = labs::LABS
            .iter()
            .find(|l| l.info().name == a.lab)
            .unwrap_or_else(|| panic!("no lab {}", a.lab));
        let scratch = format!("alternative_{}_{}", a.lab, a.name);
        let dir = common::patched_glsl(a.lab, &scratch, &[(a.from, a.to)]);
        let all = probes(*lab);
        let graded = probes_of(&all, a.task);
        assert!(!graded.is_empty(), "{}: no probe grades {}", a.lab, a.task);
        let mut tests = 0;
        for p in graded {
            tests += p.tests.len();
            for t in failed_tests(&gl, *lab, p, (Side::Solution, &dir), &dir) {
                wrong.push(format!("{}.{}: {}: {}", a.lab, a.name, t.name, t.output));
            }
        }
        println!("{}.{}: {tests} tests of {}", a.lab, a.name, a.task);
    }
    assert!(
        wrong.is_empty(),
        "{} tests fail a correct answer written otherwise:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}
