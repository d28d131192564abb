//! The `labs` command as users run it: render, grade the solutions (100%), grade
//! the untouched skeleton (0 on every task, each named), determinism, bad input.

mod common;

use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn labs(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_labs"))
        .args(args)
        .output()
        .expect("run labs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

fn results(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("results.json")).expect("valid JSON")
}

#[test]
fn cli_list_names_all_eight_labs() {
    let (ok, out, _) = labs(&["list"]);
    assert!(ok);
    for lab in [
        "normal_mapping",
        "normal_map_generation",
        "relief_mapping",
        "planar_mirror",
        "environment_mapping",
        "dynamic_reflections",
        "refraction",
        "glossy_reflections",
    ] {
        assert!(out.contains(lab), "`labs list` lacks {lab}:\n{out}");
    }
    assert_eq!(out.matches("not implemented yet").count(), 6, "{out}");
}

/// `labs render LAB ARGS --out DIR`: the solution's scenes at 128×96 when
/// `solution`, else the skeleton's `scene`. Returns success and standard error.
fn render(lab: &str, dir: &Path, solution: bool, scene: &str) -> (bool, String) {
    let dir = dir.to_str().unwrap();
    let args: Vec<&str> = if solution {
        vec![
            "render",
            lab,
            "--solution",
            "--size",
            "128x96",
            "--out",
            dir,
        ]
    } else {
        vec!["render", lab, "--scene", scene, "--out", dir]
    };
    let (ok, _, err) = labs(&args);
    (ok, err)
}

#[test]
fn cli_render_writes_pngs_and_names_the_renderer() {
    let dir = common::scratch("cli_render");
    let (ok, err) = render("normal_mapping", &dir, true, "");
    assert!(ok, "{err}");
    let meta = results(&dir.join("render.json"));
    assert!(!meta["gl_renderer"].as_str().unwrap().is_empty());
    let scenes = meta["scenes"].as_array().unwrap();
    assert_eq!(scenes.len(), 3);
    for s in scenes {
        let img = image::open(dir.join(s["file"].as_str().unwrap())).unwrap();
        assert_eq!((img.width(), img.height()), (128, 96));
    }
    // The skeleton renders too, without a crash, and says what is missing.
    let (ok, err) = render("normal_mapping", &dir, false, "uv_seam");
    assert!(ok && err.contains("triangle_tangent"), "{err}");
}

#[test]
fn cli_render_normal_map_generation_maps_and_bakes() {
    let dir = common::scratch("cli_render_nmg");
    let (ok, err) = render("normal_map_generation", &dir, true, "");
    assert!(ok, "{err}");
    let meta = results(&dir.join("render.json"));
    let scenes = meta["scenes"].as_array().unwrap();
    assert_eq!(scenes.len(), 7);
    let size = |name: &str| {
        let img =
            image::open(dir.join(format!("normal_map_generation.{name}.solution.png"))).unwrap();
        (img.width(), img.height())
    };
    assert_eq!(
        size("brick_normals"),
        (512, 512),
        "the map at the image's size"
    );
    assert_eq!(size("bumpy_sphere_map"), (512, 256));
    assert_eq!(size("bunny"), (128, 96));
    // The bunny's misses are reported, with their count.
    assert!(
        err.contains("texels found no high-poly surface within the cage"),
        "{err}"
    );
    // The skeleton renders without a crash and names the missing task.
    let (ok, err) = render("normal_map_generation", &dir, false, "bumpy_sphere");
    assert!(ok && err.contains("rasterize_uv"), "{err}");
}

#[test]
fn cli_bad_input_is_an_error_not_a_panic() {
    for args in [
        vec!["render", "no_such_lab", "--out", "/tmp/x"],
        vec!["render", "planar_mirror", "--out", "/tmp/x"],
        vec![
            "render",
            "normal_mapping",
            "--size",
            "12xq",
            "--out",
            "/tmp/x",
        ],
        vec![
            "render",
            "normal_mapping",
            "--scene",
            "nope",
            "--out",
            "/tmp/x",
        ],
    ] {
        let (ok, _, err) = labs(&args);
        assert!(!ok, "{args:?} succeeded");
        assert!(!err.contains("panicked"), "{args:?} panicked:\n{err}");
        assert!(err.contains("error"), "{args:?}: {err}");
    }
}

#[test]
fn cli_grade_reference_scores_full_marks_and_is_deterministic() {
    let dir = common::scratch("cli_grade_reference");
    let mut runs = Vec::new();
    for i in 0..3 {
        let out = dir.join(format!("run{i}"));
        let (ok, stdout, err) = labs(&["grade", "--reference", "--out", out.to_str().unwrap()]);
        assert!(ok, "grade --reference failed:\n{stdout}\n{err}");
        let r = results(&out.join("results.json"));
        let tests = r["tests"].as_array().unwrap();
        let max: f64 = tests.iter().map(|t| t["max_score"].as_f64().unwrap()).sum();
        assert!(tests.len() >= 14);
        assert_eq!(r["score"].as_f64().unwrap(), max, "{stdout}");
        assert!(out.join("report.html").is_file());
        runs.push(
            tests
                .iter()
                .map(|t| (t["name"].clone(), t["score"].clone(), t["output"].clone()))
                .collect::<Vec<_>>(),
        );
    }
    assert!(
        runs.windows(2).all(|w| w[0] == w[1]),
        "three gradings of the solutions differ"
    );
}

#[test]
fn cli_grade_skeleton_scores_zero_and_names_each_task() {
    let dir = common::scratch("cli_grade_skeleton");
    let json = dir.join("r.json");
    let (ok, stdout, err) = labs(&[
        "grade",
        "normal_mapping",
        "normal_map_generation",
        "--out",
        dir.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(ok, "{stdout}\n{err}");
    let r = results(&json);
    assert_eq!(r["score"].as_f64().unwrap(), 0.0);
    let tests = r["tests"].as_array().unwrap();
    assert_eq!(tests.len(), 14 + 15);
    for t in tests {
        let out = t["output"].as_str().unwrap();
        assert!(out.starts_with("not implemented"), "{}: {out}", t["name"]);
        assert_eq!(t["visibility"], "visible");
    }
    let text = serde_json::to_string(tests).unwrap();
    for task in [
        "triangle_tangent",
        "accumulate_vertex_frames",
        "gram_schmidt",
        "handedness",
        "bitangent",
        "encode_normal",
        "decode_normal",
        "shading_normal",
        "height_at",
        "gradient",
        "tangent_normal",
        "rasterize_uv",
        "cast",
        "hit_normal",
        "to_tangent_space",
        "dilate",
    ] {
        assert!(text.contains(task), "no message names {task}");
    }
    let wide: Vec<&str> = stdout
        .lines()
        .filter(|l| !l.starts_with("wrote ") && l.chars().count() > 80)
        .collect();
    assert!(
        wide.is_empty(),
        "table lines wider than 80 columns: {wide:?}"
    );
}
