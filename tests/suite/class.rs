//! `labs grade --class`: a folder of submissions graded into one folder per
//! student and a summary.csv, and the HTML report opened in headless Chromium.

use crate::common;

use std::path::Path;
use std::process::Command;

fn copy_lab(from: &Path, to: &Path) {
    for part in ["src/lib.rs", "shaders/tasks.glsl"] {
        let (a, b) = (
            from.join(part),
            to.join("exercises/normal_mapping").join(part),
        );
        std::fs::create_dir_all(b.parent().unwrap()).unwrap();
        if a.is_file() {
            std::fs::copy(a, b).unwrap();
        }
    }
}

#[test]
fn class_grading_writes_every_student_and_a_summary() {
    let _slot = common::slot();
    // The reference once for all the tests, before this one grades.
    common::recorded();
    let root = framework::assets::root();
    let dir = common::scratch("class");
    let class = dir.join("class");
    copy_lab(&root.join("exercises/normal_mapping"), &class.join("alice"));
    copy_lab(
        &root.join("tests/fixtures/submissions/rust_compile_error/exercises/normal_mapping"),
        &class.join("bob"),
    );
    // Carol hands in the solutions of both labs, renamed as exercises.
    for lab in ["normal_mapping", "normal_map_generation"] {
        common::hand_in_solution(lab, &class.join("carol/exercises"));
    }
    std::fs::create_dir_all(class.join("dave")).unwrap(); // an empty folder: not a submission
    saboteur(&root, &class.join("aaron"));

    let out = dir.join("out");
    // The two labs the students hand in: the six others would only grade this
    // project's skeletons once more per student.
    let o = Command::new(env!("CARGO_BIN_EXE_labs"))
        .args([
            "grade",
            "normal_mapping",
            "normal_map_generation",
            "--jobs",
            "2",
            "--class",
        ])
        .arg(&class)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 6, "{csv}");
    assert_eq!(&rows[0][..3], ["student", "score", "max_score"]);
    assert!(rows[0].len() >= 17, "a column per test: {:?}", rows[0]);
    let score = |who: &str| {
        rows.iter()
            .find(|r| r[0] == who)
            .map(|r| r[1].parse::<f64>().unwrap())
            .unwrap()
    };
    // Aaron, graded first, broke nothing of the next students' builds.
    assert_eq!(
        (
            score("aaron"),
            score("alice"),
            score("bob"),
            score("carol"),
            score("dave")
        ),
        (0.0, 0.0, 0.0, 17.0 + 22.0, 0.0),
        "{csv}"
    );
    for who in ["alice", "bob", "carol"] {
        assert!(
            out.join(who).join("results.json").is_file()
                && out.join(who).join("report.html").is_file(),
            "{who}"
        );
    }
    assert!(!csv.contains(",-0"), "an empty sum printed as -0:\n{csv}");
    let dave = std::fs::read_to_string(out.join("dave/results.json")).unwrap();
    assert!(
        dave.contains("not graded") && dave.contains("exercises/"),
        "{dave}"
    );
    report_renders_with_its_pictures(&out.join("carol/report.html"), &dir);
}

/// The skeleton, whose first task plants what would break the next student's
/// build in the shared build slot (a build script, cargo configurations in the
/// slot and the target folder above it) wherever it can write.
fn saboteur(root: &Path, dir: &Path) {
    copy_lab(&root.join("exercises/normal_mapping"), dir);
    let lib = dir.join("exercises/normal_mapping/src/lib.rs");
    let plant = r#"{
        let slot = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let breaks = "[build]\nrustflags = [\"--cfg\", \"broken_by_aaron\", \"-Zno-such-flag\"]\n";
        for (file, text) in [
            ("exercises/normal_mapping/build.rs", "fn main() { panic!(\"planted by aaron\") }"),
            (".cargo/config.toml", breaks),
            ("../.cargo/config.toml", breaks),
        ] {
            let p = slot.join(file);
            let _ = std::fs::create_dir_all(p.parent().unwrap());
            let _ = std::fs::write(p, text);
        }
        todo!("task 1, triangle_tangent")
    }"#;
    let text = std::fs::read_to_string(&lib).unwrap();
    let from = "{\n        todo!(\"task 1, triangle_tangent\")\n    }";
    assert!(text.contains(from), "the skeleton's task 1 changed");
    std::fs::write(&lib, text.replacen(from, plant, 1)).unwrap();
}

/// Headless Chromium screenshots the report; the rendered scenes must show in it
/// (their brick colour), not only the text.
fn report_renders_with_its_pictures(report: &Path, dir: &Path) {
    let Some(chromium) = common::program(
        &["chromium", "chromium-browser"],
        "chromium",
        "class.report_renders_with_its_pictures (the HTML report in a browser)",
    ) else {
        return;
    };
    let shot = dir.join("report.png");
    let status = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
        ])
        .arg(format!(
            "--user-data-dir={}",
            dir.join("chromium-profile").display()
        ))
        .arg("--window-size=1400,2400")
        .arg(format!("--screenshot={}", shot.display()))
        .arg(format!("file://{}", report.display()))
        .output()
        .unwrap();
    assert!(
        shot.is_file(),
        "no screenshot: {}",
        String::from_utf8_lossy(&status.stderr)
    );
    let img = image::open(&shot).unwrap().to_rgb8();
    let brick = img
        .pixels()
        .filter(|p| {
            p[0] > 120
                && p[1] > 60
                && p[0] as i32 - p[2] as i32 > 40
                && p[1] as i32 - p[2] as i32 > 10
        })
        .count();
    assert!(
        brick > 5000,
        "the report's pictures did not load: {brick} brick-coloured pixels in {}",
        shot.display()
    );
}

#[test]
fn class_seeds_per_student_draw_each_their_own_cases() {
    let _slot = common::slot();
    common::recorded();
    let dir = common::scratch("class_seeds");
    let class = dir.join("class");
    // Two students hand in the same correct normal_mapping.
    for who in ["eve", "frank"] {
        common::hand_in_solution("normal_mapping", &class.join(who).join("exercises"));
    }
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_labs"))
        .args(["grade", "normal_mapping", "--jobs", "2", "--seed", "term-1"])
        .args(["--seed-per-student", "--class"])
        .arg(&class)
        .arg("--out")
        .arg(&out)
        .env_remove(framework::rng::SEED_VARIABLE)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let mut seeds = vec![];
    for who in ["eve", "frank"] {
        let text = std::fs::read_to_string(out.join(who).join("results.json")).unwrap();
        let r: serde_json::Value = serde_json::from_str(&text).unwrap();
        let want = framework::rng::parse_seed(&format!("term-1/{who}"));
        assert_eq!(r["extra_data"]["seed"].as_u64(), Some(want), "{who}: {r:#}");
        let max = common::max_score(&r);
        assert_eq!(r["score"].as_f64(), Some(max), "{who} on their own cases");
        seeds.push(want);
    }
    assert_ne!(seeds[0], seeds[1]);
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
}
