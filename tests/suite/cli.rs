//! The `labs` command as users run it: render, grade the solutions (100%), grade
//! the untouched skeleton (0 on every task, each named), determinism, bad input.

use crate::common;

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
fn cli_list_names_every_lab_of_the_table() {
    let (ok, out, _) = labs(&["list"]);
    assert!(ok);
    // How many labs there are is `tests/totals.rs`' to pin, with their tests.
    for (lab, _) in labs::all() {
        assert!(
            out.contains(lab.name),
            "`labs list` lacks {}:\n{out}",
            lab.name
        );
    }
    let planned = labs::all().filter(|(_, implemented)| !implemented).count();
    assert_eq!(out.matches("not implemented yet").count(), planned, "{out}");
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

/// Every picture `render.json` in `dir` lists shows something drawn: a black or
/// single-colour PNG of the right size would pass a size check alone. A cleared
/// framebuffer is one colour; the stencil pictures have a level a colour (5 or
/// more), the shaded scenes hundreds; none is 95 % one colour.
fn assert_drawn(dir: &Path) {
    let meta = results(&dir.join("render.json"));
    for s in meta["scenes"].as_array().unwrap() {
        let file = s["file"].as_str().unwrap();
        let img = image::open(dir.join(file)).unwrap().to_rgb8();
        let mut count = std::collections::HashMap::new();
        for p in img.pixels() {
            *count.entry(p.0).or_insert(0usize) += 1;
        }
        let most = count.values().max().copied().unwrap_or(0);
        let n = img.pixels().len();
        assert!(
            count.len() >= 3 && most * 100 < n * 95,
            "{file}: {} colours, the commonest on {most} of {n} pixels: nothing drawn",
            count.len()
        );
    }
}

#[test]
fn cli_render_writes_pngs_and_names_the_renderer() {
    let dir = common::scratch("cli_render");
    let (ok, err) = render("normal_mapping", &dir, true, "");
    assert!(ok, "{err}");
    let meta = results(&dir.join("render.json"));
    assert!(!meta["gl_renderer"].as_str().unwrap().is_empty());
    assert_drawn(&dir);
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
    assert_drawn(&dir);
    let meta = results(&dir.join("render.json"));
    let scenes = meta["scenes"].as_array().unwrap();
    assert_eq!(scenes.len(), 11);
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
    // The scan's atlas is square; its misses picture has no red (no ray missed).
    assert_eq!(size("scan_map"), (512, 512));
    let mask = image::open(dir.join("normal_map_generation.scan_misses.solution.png"))
        .unwrap()
        .to_rgb8();
    assert_eq!(mask.dimensions(), (512, 512));
    let red = mask.pixels().filter(|p| p.0 == [255, 0, 0]).count();
    assert_eq!(red, 0, "{red} texels missed on the scan");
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
fn cli_render_planar_mirror_scenes_and_the_skeleton() {
    let dir = common::scratch("cli_render_pm");
    let (ok, err) = render("planar_mirror", &dir, true, "");
    assert!(ok, "{err}");
    assert_drawn(&dir);
    let meta = results(&dir.join("render.json"));
    assert_eq!(meta["scenes"].as_array().unwrap().len(), 7);
    // The skeleton draws the mirror's placeholder, and says why.
    let (ok, err) = render("planar_mirror", &dir, false, "front");
    assert!(
        ok && err
            .contains("the mirror drawn grey and striped, without its passes: not implemented"),
        "{err}"
    );
}

#[test]
fn cli_bad_input_is_an_error_not_a_panic() {
    // A lab of the course not implemented yet, while there is one.
    let planned = framework::labs::PLANNED
        .first()
        .map_or("no_such_lab_either", |i| i.name);
    for args in [
        vec!["render", "no_such_lab", "--out", "/tmp/x"],
        vec!["render", planned, "--out", "/tmp/x"],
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
    // `labs list | head -1`: the reader gone before the list is written.
    #[cfg(unix)]
    {
        use std::os::fd::FromRawFd;
        let mut fds = [0; 2];
        // SAFETY: pipe fills the two descriptors; the read end is closed at
        // once and the write end owned by the File.
        let closed = unsafe {
            assert_eq!(libc::pipe(fds.as_mut_ptr()), 0);
            libc::close(fds[0]);
            std::fs::File::from_raw_fd(fds[1])
        };
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_labs"))
            .arg("list")
            .stdout(closed)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            o.status.success() && !err.contains("panicked"),
            "labs list into a closed pipe: {}\n{err}",
            o.status
        );
    }
}

#[test]
fn cli_grade_reference_scores_full_marks_and_is_deterministic() {
    let dir = common::scratch("cli_grade_reference");
    // The solutions graded against the reference's outcomes, run once for all
    // the tests (from a cold cache in CI). The gradings on a hidden window and
    // on GL 4.1, both against the recording, must give these very messages.
    let r = common::graded_reference();
    common::assert_golden("reference", &common::rows_of_json(r));
    let tests = r["tests"].as_array().unwrap();
    assert!(tests.len() >= 14);
    assert_eq!(r["score"].as_f64().unwrap(), common::max_score(r));
    // `labs record` keeps what the cache holds: every probe, none run again.
    let recorded = dir.join("recorded");
    let work = dir.join("record-work");
    let (ok, stdout, err) = labs(&[
        "record",
        "--into",
        recorded.to_str().unwrap(),
        "--out",
        work.to_str().unwrap(),
    ]);
    assert!(ok, "labs record failed:\n{stdout}\n{err}");
    let probes: usize = labs::LABS
        .iter()
        .map(|l| framework::lab::probes(*l).len())
        .sum();
    assert!(
        stdout.contains(&format!("{probes} probes"))
            && stdout.contains(&format!("({probes} of them from earlier")),
        "every probe recorded, from the cache: {stdout}"
    );
    // The server's hidden tests: the same probes on cases drawn from a seed of
    // their own, which the solutions pass in full as they pass the public ones,
    // the seed written where a regrade can read it. A probe that drew no case
    // from the seed is the public one's outcome (kept above), never run again.
    let out = dir.join("seeded");
    let (ok, stdout, err) = labs(&[
        "grade",
        "--reference",
        "--seed",
        "4242",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "grade --reference --seed failed:\n{stdout}\n{err}");
    assert!(stdout.contains("cases drawn from seed 4242"), "{stdout}");
    let unseeded: Vec<String> = labs::LABS
        .iter()
        .flat_map(|l| {
            let name = l.info().name;
            framework::lab::probes(*l).into_iter().filter_map(move |p| {
                let at = common::recorded().join(name).join(&p.name);
                let record = framework::grading::Record::load(&at).expect("recorded");
                (!record.seeded).then(|| format!("{name}.{}", p.name))
            })
        })
        .collect();
    assert!(
        (1..probes).contains(&unseeded.len()),
        "{} of {probes} probes draw no case from the seed: {unseeded:?}",
        unseeded.len()
    );
    assert!(
        stdout.contains(&format!(
            "{} of them draw no case from the seed",
            unseeded.len()
        )),
        "the {} probes that draw no case come from the public ones: {stdout}",
        unseeded.len()
    );
    let r = results(&out.join("results.json"));
    assert_eq!(r["extra_data"]["seed"].as_u64(), Some(4242));
    let names: Vec<_> = r["tests"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["name"].clone())
        .collect();
    assert_eq!(
        names,
        tests.iter().map(|t| t["name"].clone()).collect::<Vec<_>>()
    );
    assert_eq!(
        r["score"].as_f64().unwrap(),
        common::max_score(&r),
        "{stdout}"
    );
}

#[test]
fn cli_grade_skeleton_scores_zero_and_names_each_task() {
    // The reference once for all the tests, before this one grades.
    common::recorded();
    let dir = common::scratch("cli_grade_skeleton");
    let json = dir.join("r.json");
    let args = common::grade_every_lab(&dir, &json);
    let (ok, stdout, err) = labs(&args);
    assert!(ok, "{stdout}\n{err}");
    let r = results(&json);
    common::assert_golden("skeleton", &common::rows_of_json(&r));
    assert_eq!(r["score"].as_f64().unwrap(), 0.0);
    let tests = r["tests"].as_array().unwrap();
    let declared: usize = labs::LABS
        .iter()
        .flat_map(|l| framework::lab::probes(*l))
        .map(|p| p.tests.len())
        .sum();
    assert_eq!(tests.len(), declared);
    for t in tests {
        let out = t["output"].as_str().unwrap();
        // A task's own test says it is not implemented; an end-to-end test first
        // says which tasks it needs.
        let own = out.starts_with("not implemented: ");
        let e2e = out.starts_with("this test needs ") && out.contains("; not implemented: ");
        assert!(own || e2e, "{}: {out}", t["name"]);
        assert_eq!(t["visibility"], "visible");
    }
    // Each task's own tests name it.
    for lab in labs::LABS {
        let own: Vec<_> = framework::lab::probes(*lab)
            .into_iter()
            .filter(|p| p.tasks.len() == 1)
            .collect();
        for p in own {
            for test in &p.tests {
                let t = tests
                    .iter()
                    .find(|t| t["name"] == test.name.as_str())
                    .unwrap();
                let out = t["output"].as_str().unwrap();
                assert!(
                    out.contains(p.tasks[0]),
                    "{}: does not name {}: {out}",
                    test.name,
                    p.tasks[0]
                );
            }
        }
    }
    let wide: Vec<&str> = stdout
        .lines()
        .filter(|l| !l.starts_with("wrote ") && l.chars().count() > 80)
        .collect();
    assert!(
        wide.is_empty(),
        "table lines wider than 80 columns: {wide:?}"
    );
    // No message is cut: each is in the table in full, wrapped at spaces.
    let words = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ");
    let table = words(&stdout);
    let cut: Vec<&str> = tests
        .iter()
        .map(|t| t["output"].as_str().unwrap())
        .filter(|o| !table.contains(&words(o)))
        .collect();
    assert!(
        cut.is_empty(),
        "{} messages cut in the table, first: {:?}",
        cut.len(),
        cut.first()
    );
    // Each lab's points, in its block and on the totals line.
    for lab in labs::LABS {
        let name = lab.info().name;
        let points: f64 = framework::lab::probes(*lab)
            .iter()
            .flat_map(|p| &p.tests)
            .map(|t| t.points)
            .sum();
        assert!(
            stdout.contains(&format!("  {name}: 0 / {points} points")),
            "no points line for {name}"
        );
    }
}

fn write_obj(mesh: &framework::geometry::MeshData, path: &Path, uvs: bool) {
    framework::geometry::save_obj(mesh, path, uvs).unwrap();
}

#[test]
fn cli_normal_map_and_bake_work_on_user_files() {
    use framework::labs::normal_map_generation::meshes::BumpySphere;
    let dir = common::scratch("cli_tools");
    let d = |f: &str| dir.join(f).to_str().unwrap().to_string();
    // A colour height image: converted, with a warning that counts.
    let rgb = image::RgbImage::from_fn(40, 30, |x, y| {
        image::Rgb([(x * 6) as u8, (y * 8) as u8, 90])
    });
    rgb.save(dir.join("colour.png")).unwrap();
    let (ok, out, err) = labs(&[
        "normal-map",
        &d("colour.png"),
        "--out",
        &d("n/colour_n.png"),
        "--solution",
        "--directx",
    ]);
    assert!(ok, "{err}");
    assert!(
        out.contains("colour_n.png") && err.contains("of 1200 pixels are not grey"),
        "{err}"
    );
    let img = image::open(dir.join("n/colour_n.png")).unwrap();
    assert_eq!((img.width(), img.height()), (40, 30));
    for args in [
        vec!["normal-map", "/nonexistent.png", "--out", "/tmp/x.png"],
        vec!["normal-map", "Cargo.toml", "--out", "/tmp/x.png"],
        vec![
            "normal-map",
            &d("colour.png"),
            "--out",
            "/tmp/x.png",
            "--kernel",
            "prewitt",
        ],
        vec![
            "normal-map",
            &d("colour.png"),
            "--out",
            "/tmp/x.png",
            "--strength",
            "-1",
        ],
    ] {
        let (ok, _, err) = labs(&args);
        assert!(
            !ok && err.contains("error") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
    // The bake, from files.
    write_obj(
        &framework::geometry::uv_sphere(32, 16),
        &dir.join("low.obj"),
        true,
    );
    write_obj(
        &BumpySphere::default().mesh(128, 64),
        &dir.join("high.obj"),
        false,
    );
    let own_low = |out: &str| {
        vec![
            "bake".to_string(),
            d("high.obj"),
            "--low".into(),
            d("low.obj"),
            "--out".into(),
            d(out),
        ]
    };
    let run = |args: Vec<String>, more: &[&str]| {
        let mut a: Vec<&str> = args.iter().map(String::as_str).collect();
        a.extend_from_slice(more);
        labs(&a)
    };
    let (ok, _, err) = run(own_low("baked"), &["--size", "64x32", "--solution"]);
    assert!(ok && !err.contains("warning"), "{err}");
    for f in ["tangent.png", "object.png", "misses.png"] {
        let img = image::open(dir.join("baked").join(f)).unwrap();
        assert_eq!((img.width(), img.height()), (64, 32), "{f}");
    }
    assert!(
        !dir.join("baked").join("low.obj").exists(),
        "your own low-poly is not rewritten"
    );
    // A cage too short: the misses are counted. The high-poly as low-poly: no UVs.
    let (ok, _, err) = run(
        own_low("baked2"),
        &["--size", "64x32", "--cage", "0.001", "--solution"],
    );
    assert!(
        ok && err.contains("texels found no high-poly surface within the cage"),
        "{err}"
    );
    let (ok, _, err) = labs(&[
        "bake",
        &d("high.obj"),
        "--low",
        &d("high.obj"),
        "--out",
        &d("baked3"),
        "--solution",
    ]);
    assert!(
        !ok && err.contains("high.obj") && err.contains("no texture coordinates"),
        "{err}"
    );
    // The skeleton: not implemented, named, no panic trace.
    let (ok, _, err) = run(own_low("baked4"), &["--size", "16x8"]);
    assert!(
        !ok && err.contains("not implemented: task 2a") && !err.contains("panicked"),
        "{err}"
    );
    // The whole chain from the high-poly alone (16,128 triangles to 2 %): the
    // low-poly it made, with UVs, beside the maps; no miss with the auto cage.
    let (ok, out, err) = labs(&[
        "bake",
        &d("high.obj"),
        "--out",
        &d("chain"),
        "--size",
        "128x128",
        "--triangles",
        "2%",
        "--solution",
    ]);
    assert!(ok && !err.contains("warning"), "{err}");
    let low = framework::geometry::load_obj(&dir.join("chain").join("low.obj"), true).unwrap();
    assert_eq!(low.indices.len(), 323, "2 % of 16,128 triangles, rounded");
    let report = std::fs::read_to_string(dir.join("chain").join("report.txt")).unwrap();
    for want in [
        "simplifier's error",
        "the farthest hit",
        " 0 rays missed",
        "levels 0 to 7: [0, 0, 0, 0, 0",
        "simplify ",
        "unwrap ",
        "bake ",
        "dilate ",
    ] {
        assert!(
            report.contains(want) && out.contains(want),
            "no `{want}` in:\n{report}"
        );
    }
    // The lab's own scan by name: the whole chain at its defaults, no miss.
    let (ok, out, err) = labs(&[
        "bake",
        "scan",
        "--out",
        &d("scan"),
        "--size",
        "256x256",
        "--solution",
    ]);
    assert!(
        ok && out.contains("high-poly 58784 triangles; low-poly 588 triangles")
            && out.contains(" 0 rays missed"),
        "{out}\n{err}"
    );
    // Wrong settings: named, no panic trace, nothing half written.
    for (more, says) in [
        (&["--triangles", "0"][..], "is not a triangle count"),
        (&["--triangles", "150%"], "is not a triangle count"),
        (&["--cage=-1"], "is not a cage distance"),
        (&["--cage", "wide"], "is not a cage distance"),
        (&["--size", "64x32"], "the atlas made here is square"),
    ] {
        let args = vec![
            "bake".to_string(),
            d("high.obj"),
            "--out".into(),
            d("bad"),
            "--solution".into(),
        ];
        let (ok, _, err) = run(args, more);
        assert!(
            !ok && err.contains(says) && !err.contains("panicked"),
            "{more:?}: {err}"
        );
    }
    assert!(!dir.join("bad").exists(), "a refused bake wrote files");
}

/// Official grades refuse another driver than llvmpipe (here softpipe, Mesa's
/// other software rasteriser, held to 4.5 so that a context opens), and say why.
#[test]
fn cli_official_grades_refuse_a_driver_other_than_llvmpipe() {
    let dir = common::scratch("cli_official");
    let out = Command::new(env!("CARGO_BIN_EXE_labs"))
        .args([
            "grade",
            "planar_mirror",
            "--official",
            "--out",
            dir.to_str().unwrap(),
        ])
        .env("GALLIUM_DRIVER", "softpipe")
        .env("MESA_GL_VERSION_OVERRIDE", "4.5")
        .output()
        .expect("run labs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "graded on softpipe:\n{err}");
    assert!(
        err.contains("softpipe") && err.contains("--any-driver"),
        "{err}"
    );
    assert!(
        !dir.join("results.json").exists(),
        "wrote results on another driver"
    );
}
