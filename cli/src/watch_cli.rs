//! `labs watch LAB`: the lab's window, rebuilt and reopened where it was (its
//! scene, camera and view) whenever a Rust source of the side is saved. A
//! build that fails prints cargo's first error, with the file and line, and
//! leaves the open window as it was; closing the window ends the watch.

use framework::watch::Watch;
use framework::{err, Result};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant, SystemTime};

pub fn watch(lab: &str, solution: bool) -> Result<()> {
    let root = framework::assets::root();
    let side = if solution { "solutions" } else { "exercises" };
    let src = root.join(side).join(lab).join("src");
    if !src.is_dir() {
        return Err(err!("{}: no such folder", src.display()));
    }
    let cache = root.join("target/labs-cache/watch");
    std::fs::create_dir_all(&cache).map_err(|e| err!("{}: {e}", cache.display()))?;
    let settings = cache.join(format!("{lab}.json"));
    let ready = cache.join(format!("{lab}.ready.json"));
    // Read before any rebuild replaces the file (Linux then names the running
    // one "… (deleted)").
    let exe = std::env::current_exe().map_err(|e| err!("this program's path: {e}"))?;
    let mut sources = Watch::new(vec![src.clone()], &["rs"]);
    let mut window: Option<Child> = None;
    let mut saved: Option<SystemTime> = None;
    println!(
        "watching {}: save a file there to rebuild and reopen the window",
        framework::assets::display(&src)
    );
    loop {
        let build_start = Instant::now();
        match build(&root, &exe) {
            Ok(()) => {
                if let Some(mut old) = window.take() {
                    let _ = old.kill();
                    let _ = old.wait();
                }
                let _ = std::fs::remove_file(&ready);
                let mut cmd = Command::new(&exe);
                cmd.args(["run", lab, "--resume"])
                    .arg(&settings)
                    .arg("--ready")
                    .arg(&ready)
                    .args(solution.then_some("--solution"));
                window = Some(
                    cmd.spawn()
                        .map_err(|e| err!("cannot start labs run: {e}"))?,
                );
                if let Some(t) = saved.take() {
                    let build_s = build_start.elapsed().as_secs_f64();
                    match first_frame(&ready, window.as_mut().expect("just spawned")) {
                        Some(()) => println!(
                            "rebuilt in {build_s:.1} s; the window reopened {:.1} s after the save",
                            t.elapsed().map_or(0.0, |d| d.as_secs_f64())
                        ),
                        None => println!("rebuilt in {build_s:.1} s; the window did not open"),
                    }
                }
            }
            Err(message) => {
                eprintln!("{lab} does not compile; the window stays as it was:\n{message}");
            }
        }
        loop {
            std::thread::sleep(framework::watch::INTERVAL);
            if let Some(w) = window.as_mut() {
                if w.try_wait().ok().flatten().is_some() {
                    return Ok(());
                }
            }
            if let Some(t) = sources.changed() {
                saved = Some(t);
                break;
            }
        }
    }
}

/// Builds this program again with cargo (the profile it was built with), or
/// with the shell command in `LABS_WATCH_BUILD` (the tests' stand-in for cargo).
/// On failure, cargo's first error.
fn build(root: &Path, exe: &Path) -> std::result::Result<(), String> {
    let mut cmd = match std::env::var("LABS_WATCH_BUILD") {
        Ok(script) => {
            let mut c = Command::new("sh");
            c.args(["-c", &script]);
            c
        }
        Err(_) => {
            let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
            let debug = exe.parent().is_some_and(|d| d.ends_with("debug"));
            let mut c = Command::new(cargo);
            c.args(["build", "--bin", "labs", "--message-format", "short"]);
            if !debug {
                c.arg("--release");
            }
            c
        }
    };
    let out = cmd
        .current_dir(root)
        .stdin(Stdio::null())
        .output()
        .map_err(|e| format!("cannot run the build: {e}"))?;
    if out.status.success() {
        return Ok(());
    }
    let stderr = String::from_utf8_lossy(&out.stderr);
    // Cargo may say "could not compile" twice (the library and its tests).
    let mut lines: Vec<String> = crate::submission::first_error(&stderr, root)
        .lines()
        .map(String::from)
        .collect();
    lines.dedup();
    Err(lines.join("\n"))
}

/// Waits for the window's first frame (`--ready`), up to a minute.
fn first_frame(ready: &Path, window: &mut Child) -> Option<()> {
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(60) {
        if ready.exists() {
            return Some(());
        }
        if window.try_wait().ok().flatten().is_some() {
            return None;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    None
}
