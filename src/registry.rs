//! Which crates implement which lab: the one place the CLI names the exercise and
//! solution crates. A lab added to the course adds its arms here.

use framework::grading::{Failure, Outcome, Record, TestResult};
use framework::labs::normal_map_generation as nmg;
use framework::labs::normal_mapping as nm;
use framework::labs::planar_mirror as pm;
use framework::labs::relief_mapping as rm;
use framework::Context;
use std::path::Path;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Exercise,
    Solution,
}

impl Side {
    pub fn name(self) -> &'static str {
        match self {
            Side::Exercise => "exercise",
            Side::Solution => "solution",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "exercise" => Some(Side::Exercise),
            "solution" => Some(Side::Solution),
            _ => None,
        }
    }
}

pub fn normal_mapping(side: Side) -> &'static dyn nm::Tasks {
    match side {
        Side::Exercise => &normal_mapping_exercise::Exercise,
        Side::Solution => &normal_mapping_solution::Solution,
    }
}

pub fn normal_map_generation(side: Side) -> &'static dyn nmg::Tasks {
    match side {
        Side::Exercise => &normal_map_generation_exercise::Exercise,
        Side::Solution => &normal_map_generation_solution::Solution,
    }
}

pub fn planar_mirror(side: Side) -> &'static dyn pm::Tasks {
    match side {
        Side::Exercise => &planar_mirror_exercise::Exercise,
        Side::Solution => &planar_mirror_solution::Solution,
    }
}

pub fn relief_mapping(side: Side) -> &'static dyn rm::Tasks {
    match side {
        Side::Exercise => &relief_mapping_exercise::Exercise,
        Side::Solution => &relief_mapping_solution::Solution,
    }
}

/// The lab's info, or a message listing the labs.
pub fn lab(name: &str) -> Result<&'static framework::labs::LabInfo, String> {
    match framework::labs::find(name) {
        Some(l) if l.implemented => Ok(l),
        Some(l) => Err(format!(
            "lab `{}` is not implemented yet (see `labs list`)",
            l.name
        )),
        None => Err(format!(
            "no lab `{name}`; the labs are: {}",
            framework::labs::ALL
                .iter()
                .map(|l| l.name)
                .collect::<Vec<_>>()
                .join(", ")
        )),
    }
}

pub fn implemented() -> impl Iterator<Item = &'static framework::labs::LabInfo> {
    framework::labs::ALL.iter().filter(|l| l.implemented)
}

pub fn scenes(lab: &str) -> &'static [&'static str] {
    match lab {
        "normal_mapping" => &nm::render::SCENES,
        "normal_map_generation" => &nmg::render::SCENES,
        "planar_mirror" => &pm::RENDER_SCENES,
        "relief_mapping" => &rm::RENDER_SCENES,
        _ => &[],
    }
}

/// Renders one scene leniently (a skeleton's unfinished tasks become notes).
pub fn render(
    lab: &str,
    side: Side,
    scene: &str,
    gl: &Context,
    size: (u32, u32),
) -> Result<(image::RgbaImage, Vec<String>), String> {
    match lab {
        "normal_mapping" => {
            let s = nm::render::scene(scene, None).ok_or_else(|| {
                format!(
                    "lab {lab} has no scene `{scene}`; its scenes: {}",
                    scenes(lab).join(", ")
                )
            })?;
            let (img, prepared) = nm::render::render(gl, normal_mapping(side), &s, size, false)
                .map_err(|f| f.message())?;
            let mut notes = prepared.notes;
            notes.extend(
                prepared
                    .todos
                    .iter()
                    .map(|t| format!("not implemented yet: {t}")),
            );
            Ok((img, notes))
        }
        "normal_map_generation" if !scenes(lab).contains(&scene) => Err(format!(
            "lab {lab} has no scene `{scene}`; its scenes: {}",
            scenes(lab).join(", ")
        )),
        // Tangent frames are the normal_mapping lab's, from its solution.
        "normal_map_generation" => nmg::render::scene(
            gl,
            normal_map_generation(side),
            normal_mapping(Side::Solution),
            scene,
            size,
        ),
        "planar_mirror" => pm::render(gl, planar_mirror(side), scene, size),
        "relief_mapping" => rm::render(gl, relief_mapping(side), scene, size),
        _ => Err(format!("lab {lab} cannot render")),
    }
}

pub fn probes(lab: &str) -> Vec<String> {
    match lab {
        "normal_mapping" => nm::probes::names(),
        "normal_map_generation" => nmg::probes::names(),
        "planar_mirror" => pm::probes::names(),
        "relief_mapping" => rm::probes::names(),
        _ => vec![],
    }
}

pub fn probe_needs_gl(lab: &str, probe: &str) -> bool {
    match lab {
        "normal_mapping" => nm::probes::needs_gl(probe),
        "normal_map_generation" => nmg::probes::needs_gl(probe),
        "planar_mirror" => pm::probes::needs_gl(probe),
        "relief_mapping" => rm::probes::needs_gl(probe),
        _ => false,
    }
}

/// Runs student (or solution) code: only ever called in a worker process.
pub fn run_probe(
    lab: &str,
    side: Side,
    probe: &str,
    gl: Option<&Context>,
    dir: &Path,
) -> Result<Record, Failure> {
    let expected = framework::assets::root()
        .join(format!("{}s", side.name()))
        .join(lab)
        .join("shaders");
    match lab {
        // The GLSL folder is the scaffold's, not the student's to point elsewhere
        // (at the solution's tasks.glsl, say).
        "normal_mapping" if normal_mapping(side).glsl_dir() != expected => {
            Err(Failure::Error(format!(
                "glsl_dir() must return {} (the line given in the skeleton); it returns {}",
                expected.display(),
                normal_mapping(side).glsl_dir().display()
            )))
        }
        "normal_mapping" => nm::probes::run(
            probe,
            normal_mapping(side),
            normal_mapping(Side::Solution),
            gl,
            dir,
        ),
        "planar_mirror" if planar_mirror(side).glsl_dir() != expected => {
            Err(Failure::Error(format!(
                "glsl_dir() must return {} (the line given in the skeleton); it returns {}",
                expected.display(),
                planar_mirror(side).glsl_dir().display()
            )))
        }
        "planar_mirror" => pm::probes::run(
            probe,
            planar_mirror(side),
            planar_mirror(Side::Solution),
            gl,
            dir,
        ),
        "relief_mapping" if relief_mapping(side).glsl_dir() != expected => {
            Err(Failure::Error(format!(
                "glsl_dir() must return {} (the line given in the skeleton); it returns {}",
                expected.display(),
                relief_mapping(side).glsl_dir().display()
            )))
        }
        "relief_mapping" => rm::probes::run(probe, relief_mapping(side), gl, dir),
        "normal_map_generation" => nmg::probes::run(
            probe,
            normal_map_generation(side),
            normal_mapping(Side::Solution),
            gl,
            dir,
        ),
        _ => Err(Failure::Error(format!("no lab `{lab}`"))),
    }
}

/// The dotted test names and weights a probe grades.
pub fn tests_of(lab: &str, probe: &str) -> Vec<(String, f64)> {
    match lab {
        "normal_mapping" => nm::grade::tests_of(probe),
        "normal_map_generation" => nmg::grade::tests_of(probe),
        "planar_mirror" => pm::grade::tests_of(probe),
        "relief_mapping" => rm::grade::tests_of(probe),
        _ => vec![],
    }
}

/// Compares records: runs no student code.
pub fn grade_probe(
    lab: &str,
    probe: &str,
    reference: Result<&Outcome, &Failure>,
    student: Result<&Outcome, &Failure>,
    out: &Path,
) -> Vec<TestResult> {
    match lab {
        "normal_mapping" => nm::grade::grade(probe, reference, student, out),
        "normal_map_generation" => nmg::grade::grade(probe, reference, student, out),
        "planar_mirror" => pm::grade::grade(probe, reference, student, out),
        "relief_mapping" => rm::grade::grade(probe, reference, student, out),
        _ => vec![],
    }
}

pub fn bench(lab: &str, out: &Path) -> Result<(), String> {
    match lab {
        "normal_mapping" => nm::bench::run(normal_mapping(Side::Solution), out).map_err(|e| e.0),
        "normal_map_generation" => nmg::bench::run(
            normal_map_generation(Side::Solution),
            normal_mapping(Side::Solution),
            out,
        )
        .map_err(|e| e.0),
        "planar_mirror" => pm::bench::run(planar_mirror(Side::Solution), out).map_err(|e| e.0),
        "relief_mapping" => rm::bench::run(relief_mapping(Side::Solution), out).map_err(|e| e.0),
        _ => Err(format!("lab {lab} has no benchmark yet")),
    }
}

pub fn run_window(lab: &str, side: Side) -> Result<(), String> {
    match lab {
        "normal_mapping" => {
            nm::app::run(normal_mapping(side), normal_mapping(Side::Solution)).map_err(|e| e.0)
        }
        "normal_map_generation" => nmg::app::run(
            normal_map_generation(side),
            normal_map_generation(Side::Solution),
            normal_mapping(Side::Solution),
        )
        .map_err(|e| e.0),
        "planar_mirror" => {
            pm::app::run(planar_mirror(side), planar_mirror(Side::Solution)).map_err(|e| e.0)
        }
        "relief_mapping" => {
            rm::app::run(relief_mapping(side), relief_mapping(Side::Solution)).map_err(|e| e.0)
        }
        _ => Err(format!("lab {lab} has no window yet")),
    }
}
