//! The GL 4.1 core floor (macOS's ceiling). Mesa can be held to 4.1 and GLSL
//! 4.10 (`MESA_GL_VERSION_OVERRIDE`, `MESA_GLSL_VERSION_OVERRIDE`): a shader that
//! asks for more, or a 4.2+ call, then fails. Every lab's skeleton is graded
//! there, and what each probe of the solutions records there is compared with
//! what it records on 4.5.

use crate::common;

use std::path::Path;
use std::process::Command;

/// The environment of a 4.1 core run on Mesa.
const GL41: [(&str, &str); 3] = [
    ("LABS_GL_VERSION", "4.1"),
    ("MESA_GL_VERSION_OVERRIDE", "4.1"),
    ("MESA_GLSL_VERSION_OVERRIDE", "410"),
];

fn labs(args: &[&str], env: &[(&str, &str)]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_labs"))
        .args(args)
        .envs(env.iter().copied())
        .output()
        .expect("run labs");
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    (out.status.success(), text)
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("json file")).expect("valid JSON")
}

/// The skeletons, whose workers splice the student's GLSL into the scaffold
/// and compile it on 4.1, graded there against the 4.5 recording: as on 4.5.
/// (The solutions' grading on 4.1 is 4.5's: `gl41_pictures_match_gl45`.)
#[test]
fn gl41_grades_the_skeletons_as_on_45() {
    let dir = common::scratch("gl41_grade");
    let skeleton = dir.join("skeleton.json");
    let mut args = common::grade_every_lab(&dir, &skeleton);
    args.extend(["--recorded", common::recorded().to_str().unwrap()]);
    let (ok, text) = labs(&args, &GL41);
    assert!(ok, "grading the skeletons on GL 4.1:\n{text}");
    assert!(
        text.contains("GL 4.1"),
        "the grade does not name the GL 4.1 context:\n{text}"
    );
    common::assert_golden("skeleton", &common::rows_of_json(&json(&skeleton)));
}

/// Every probe's reference outcome, recorded on 4.1, is the 4.5 one: the same
/// numbers to the bit and the same pictures to the pixel (the same driver and
/// the same shaders but for their #version: the same arithmetic). The
/// solutions graded on 4.1 run these very jobs, so their grading there is
/// `common::graded_reference`'s, full marks.
#[test]
fn gl41_pictures_match_gl45() {
    let dir = common::scratch("gl41_pictures");
    let into = dir.join("recorded");
    let work = dir.join("work");
    let (ok, text) = labs(
        &[
            "record",
            "--into",
            into.to_str().unwrap(),
            "--out",
            work.to_str().unwrap(),
        ],
        &GL41,
    );
    assert!(ok, "labs record on GL 4.1:\n{text}");
    let (mut differ, mut compared, mut pictures) = (vec![], 0, 0);
    for lab in labs::LABS {
        let name = lab.info().name;
        for probe in framework::lab::probes(*lab) {
            let [on45, on41] = [common::recorded(), &into].map(|d| {
                let at = d.join(name).join(&probe.name);
                let mut o = framework::grading::Outcome::load(&at)
                    .unwrap_or_else(|e| panic!("{}: {}", at.display(), e.message()));
                o.record.renderer = None;
                o
            });
            pictures += on41.images.len();
            compared += 1;
            if let Some(d) = on41.differs_from(&on45) {
                differ.push(format!("{name}.{}: {d}", probe.name));
            }
        }
    }
    assert!(pictures > 0, "no picture was compared");
    assert!(
        differ.is_empty(),
        "{} of {compared} probes record otherwise on GL 4.1 than on 4.5: {differ:#?}",
        differ.len()
    );
    // The renderer each was recorded on, as `labs record` names it.
    let on = |d: &Path| json(&d.join("recorded.json"))["renderer"].to_string();
    assert!(
        on(&into).contains("GL 4.1") && !on(common::recorded()).contains("GL 4.1"),
        "{} / {}",
        on(&into),
        on(common::recorded())
    );
}

/// The cap bites: on the capped context, GLSL 4.50 does not compile while 4.10
/// does, so the grade above ran on what a 4.1 driver accepts.
#[test]
fn gl41_context_rejects_glsl_450() {
    use framework::glow::{self, HasContext};
    // The cap is the process's environment, read when a context is made: the
    // test runs itself again in a child process that starts with it.
    const CHILD: &str = "LABS_TESTS_GL41_CHILD";
    if std::env::var_os(CHILD).is_none() {
        let name = "gl_floor::gl41_context_rejects_glsl_450";
        let out = Command::new(std::env::current_exe().unwrap())
            .args([name, "--exact", "--test-threads", "1"])
            .envs(GL41)
            .env(CHILD, "1")
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success() && text.contains("1 passed"),
            "{text}{}",
            String::from_utf8_lossy(&out.stderr)
        );
        return;
    }
    let gl = framework::context::HeadlessContext::new().expect("a 4.1 context");
    assert!(gl.version.starts_with("4.1"), "{}", gl.version);
    assert_eq!(gl.glsl, 410);
    let compiles = |version: &str| unsafe {
        let s = gl.create_shader(glow::FRAGMENT_SHADER).unwrap();
        gl.shader_source(
            s,
            &format!("#version {version} core\nout vec4 c;\nvoid main() {{ c = vec4(1.0); }}\n"),
        );
        gl.compile_shader(s);
        let ok = gl.get_shader_compile_status(s);
        gl.delete_shader(s);
        ok
    };
    assert!(
        compiles("410"),
        "GLSL 4.10 does not compile on the 4.1 context"
    );
    assert!(
        !compiles("450"),
        "GLSL 4.50 compiles on the 4.1 context: Mesa's cap does not hold"
    );
}
