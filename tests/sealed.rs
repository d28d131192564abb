//! A grading worker's shaders, sealed: once sealed, the process reads its GLSL
//! from what it was handed only. Files rewritten on disk afterwards (what a
//! submission copying the solution's GLSL at run time does) change nothing, a
//! file it was not handed cannot be included, and it cannot seal again. One test
//! function: sealing is once per process.

mod common;

use framework::core::preprocess::preprocess;
use framework::core::sealed::{self, Files};

#[test]
fn sealed_shaders_ignore_the_disk() {
    let dir = common::scratch("sealed");
    let (main, tasks) = (dir.join("main.frag"), dir.join("tasks.glsl"));
    std::fs::write(&main, "#include \"tasks.glsl\"\nvoid main() {}\n").unwrap();
    std::fs::write(&tasks, "float f() { return 0.0; } // handed\n").unwrap();
    let handed: Files = sealed::read_dirs(std::slice::from_ref(&dir)).unwrap();
    sealed::seal(handed).unwrap();

    std::fs::write(
        &tasks,
        "float f() { return 1.0; } // the solution, copied later\n",
    )
    .unwrap();
    std::fs::write(dir.join("other.glsl"), "float g() { return 2.0; }\n").unwrap();
    let src = preprocess(&main, 410, &[], &[]).unwrap();
    assert!(
        src.text.contains("// handed") && !src.text.contains("copied later"),
        "{}",
        src.text
    );

    std::fs::write(&main, "#include \"other.glsl\"\nvoid main() {}\n").unwrap();
    let src = preprocess(&main, 410, &[], &[]).unwrap();
    assert!(
        src.text.contains("// handed") && !src.text.contains("g()"),
        "{}",
        src.text
    );
    let unsealed = preprocess(&dir.join("other.glsl"), 410, &[], &[]);
    assert!(
        unsealed
            .as_ref()
            .is_err_and(|e| e.to_string().contains("not among the shaders")),
        "a file it was not handed was read: {:?}",
        unsealed.map(|s| s.text)
    );
    assert!(sealed::seal(Files::new()).is_err(), "sealed twice");
}
