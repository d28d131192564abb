//! `labs edition --out DIR`: the students' edition, a workspace of its own to
//! push as the course's starter repository. It holds the framework without
//! its trusted side (the modules that only the reference runs, see the
//! framework's feature `truth`), the exercises, the shaders, the assets and
//! the handouts, and no solution; what grading needs of the answers is data:
//! the reference's outcomes of the public cases (`recorded/`, which `labs
//! grade` grades against there) and the pictures of each named scene
//! (`recorded/scenes/`, the window's reference).

use std::path::{Path, PathBuf};
use std::process::Command;

/// The file an edition's root holds, by which a later edition recognises it.
pub const MARK: &str = "EDITION.md";

/// What an edition leaves out of the project, by path: the solutions, the
/// project's own tests and CI, the grading image, the instructors' docs.
const LEFT_OUT: [&str; 9] = [
    "solutions/",
    "tests/",
    ".ci/",
    "Dockerfile",
    ".dockerignore",
    "docs/ARCHITECTURE.md",
    "docs/ADDING_A_LAB.md",
    "docs/BENCHMARKS.md",
    "docs/GRADING.md",
];

/// The project's tracked files (`git ls-files`), relative to `root`.
pub fn tracked(root: &Path) -> Result<Vec<PathBuf>, String> {
    let out = Command::new("git")
        .args(["ls-files", "-z"])
        .current_dir(root)
        .output()
        .map_err(|e| format!("cannot run git: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "{}: labs edition reads the project's files from git, and this is not a git checkout: {}",
            root.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    Ok(out
        .stdout
        .split(|&b| b == 0)
        .filter(|p| !p.is_empty())
        .map(|p| PathBuf::from(String::from_utf8_lossy(p).into_owned()))
        .collect())
}

/// The framework's modules of the trusted side, as files under `root`: those
/// a `trusted!(…)` declares and those declared under `#[cfg(feature = "truth")]`.
pub fn trusted_modules(root: &Path, files: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut out = vec![];
    for f in files.iter().filter(|f| f.starts_with("framework/src")) {
        let Some(name) = f.file_name().and_then(|n| n.to_str()) else {
            continue;
        };
        if !name.ends_with(".rs") {
            continue;
        }
        let dir = match name {
            "mod.rs" | "lib.rs" => f.parent().map(Path::to_path_buf),
            _ => Some(f.with_extension("")),
        }
        .unwrap_or_default();
        let text =
            std::fs::read_to_string(root.join(f)).map_err(|e| format!("{}: {e}", f.display()))?;
        let mut gated = false;
        for line in text.lines().map(str::trim) {
            let modules: Vec<&str> = if let Some(list) = line
                .strip_prefix("trusted!(")
                .and_then(|l| l.strip_suffix(");"))
            {
                list.split(',').map(str::trim).collect()
            } else if gated {
                line.strip_prefix("pub ")
                    .unwrap_or(line)
                    .strip_prefix("mod ")
                    .and_then(|l| l.strip_suffix(';'))
                    .into_iter()
                    .collect()
            } else {
                vec![]
            };
            for m in modules {
                let file = dir.join(format!("{m}.rs"));
                let folder = dir.join(m).join("mod.rs");
                match [file, folder].into_iter().find(|p| files.contains(p)) {
                    Some(p) => out.push(p),
                    None => return Err(format!("{}: no file for module `{m}`", f.display())),
                }
            }
            gated = line == "#[cfg(feature = \"truth\")]";
        }
    }
    Ok(out)
}

/// The project's files that go into an edition, with the trusted modules.
pub fn kept(root: &Path) -> Result<(Vec<PathBuf>, Vec<PathBuf>), String> {
    let files = tracked(root)?;
    let trusted = trusted_modules(root, &files)?;
    let kept = files
        .into_iter()
        .filter(|f| {
            let s = f.to_string_lossy();
            !LEFT_OUT.iter().any(|p| s.starts_with(p)) && !trusted.contains(f)
        })
        .collect();
    Ok((kept, trusted))
}

/// The files under `root/dir`, relative to `root` (build outputs left out):
/// where there is no git, as in a grading bundle.
fn walk(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for e in std::fs::read_dir(root.join(dir))? {
        let e = e?;
        let rel = dir.join(e.file_name());
        if e.file_type()?.is_dir() {
            if e.file_name() != "target" {
                walk(root, &rel, out)?;
            }
        } else {
            out.push(rel);
        }
    }
    Ok(())
}

/// Writes the framework as an edition holds it (no trusted module, no
/// trusted item) into `to`, a file only where its bytes differ, and removes
/// what it lacks: a submission's build folder, whose build then compiles what
/// the students' edition compiles.
pub fn sync_framework(root: &Path, to: &Path) -> Result<(), String> {
    let io = |p: &Path, e: std::io::Error| format!("{}: {e}", p.display());
    let mut files = vec![];
    walk(root, Path::new("framework"), &mut files).map_err(|e| io(root, e))?;
    let trusted: Vec<PathBuf> = trusted_modules(root, &files)?
        .into_iter()
        .map(|f| root.join(f))
        .collect();
    let bytes = |p: &Path| -> std::io::Result<Option<Vec<u8>>> {
        if trusted.iter().any(|t| t == p) {
            return Ok(None);
        }
        let bytes = std::fs::read(p)?;
        Ok(Some(match std::str::from_utf8(&bytes) {
            Ok(text) if p.extension().is_some_and(|x| x == "rs") && attribute(text).is_some() => {
                strip_trusted(text).into_bytes()
            }
            _ => bytes,
        }))
    };
    crate::submission::sync_with(&root.join("framework"), to, &bytes).map_err(|e| io(to, e))
}

/// Replaces `from` by `to` in `text`, which must hold it: a manifest or a
/// table changed by hand fails here, not in the edition's build.
fn replace(text: &str, from: &str, to: &str, what: &str) -> Result<String, String> {
    if !text.contains(from) {
        return Err(format!(
            "{what} no longer holds `{from}`: labs edition (cli/src/edition.rs) must follow it"
        ));
    }
    Ok(text.replace(from, to))
}

/// The root manifest without the solutions' crates, the tests' answers and
/// the reference's commands.
fn manifest(text: &str) -> Result<String, String> {
    let what = "Cargo.toml";
    let mut t = replace(
        text,
        r#"members = [".", "cli", "framework", "exercises/*", "solutions/*"]"#,
        r#"members = [".", "cli", "framework", "exercises/*"]"#,
        what,
    )?;
    t = t
        .lines()
        .filter(|l| !l.contains("_solution = { path = \"solutions/"))
        .map(|l| format!("{l}\n"))
        .collect();
    let start = t
        .find("# The project's tests check the grader")
        .ok_or_else(|| format!("{what}: no tests' dependencies to leave out"))?;
    let end = t
        .find("[features]")
        .ok_or_else(|| format!("{what}: no [features]"))?;
    t.replace_range(start..end, "");
    replace(
        &t,
        "[features]\ndefault = [\"reference\"]\n# Commands that run the solutions (every one but the student worker); a\n# submission's build leaves them out.\nreference = [\"labs-cli/reference\"]\n",
        "# The students' edition runs no reference: it grades against `recorded/`.\n",
        what,
    )
}

/// The table with each lab's exercise on both sides, and the edition marked.
fn table(text: &str) -> Result<String, String> {
    let mut t = text.to_string();
    let mut found = false;
    while let Some(i) = t.find("_solution::Solution") {
        let start = t[..i]
            .rfind(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .map_or(0, |k| k + 1);
        let lab = t[start..i].to_string();
        t.replace_range(
            start..i + "_solution::Solution".len(),
            &format!("{lab}_exercise::Exercise"),
        );
        found = true;
    }
    if !found {
        return Err("src/lib.rs names no solution: labs edition must follow it".into());
    }
    let t = replace(
        &t,
        "        edition: false,",
        "        edition: true,",
        "src/lib.rs",
    )?;
    Ok(format!(
        "//! The students' edition: each lab's exercise stands where the project's\n//! table names its solution, and no command runs it as the reference (see\n//! `edition` below): `labs grade` grades against `recorded/`.\n{t}"
    ))
}

/// The attribute of the trusted side's items.
const TRUSTED: &str = "#[cfg(feature = \"truth\")]";

/// `text` without the items and statements the trusted side alone compiles
/// (each [`TRUSTED`] attribute alone on its line, and what it applies to: up
/// to its `;`, or its braces' end), which a build without the feature never reads.
pub fn strip_trusted(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = attribute(rest) {
        // The attribute's line, from its start.
        let line = rest[..at].rfind('\n').map_or(0, |i| i + 1);
        let after = &rest[at + TRUSTED.len()..];
        let end = item_end(after);
        // In a macro's definition (its `$` variables), the item stays: a
        // repetition without them would not compile.
        if after[..end].contains('$') {
            out.push_str(&rest[..at + TRUSTED.len() + end]);
            rest = &after[end..];
            continue;
        }
        out.push_str(&rest[..line]);
        // What follows the item on its line (a newline) is kept.
        rest = after[end..].strip_prefix('\n').unwrap_or(&after[end..]);
    }
    out.push_str(rest);
    out
}

/// Where the first line of `text` that is [`TRUSTED`] alone (indented) has it.
fn attribute(text: &str) -> Option<usize> {
    let mut at = 0;
    for line in text.split_inclusive('\n') {
        if line.trim() == TRUSTED {
            return Some(at + line.find(TRUSTED).expect("on the line"));
        }
        at += line.len();
    }
    None
}

/// Where the item at the start of `text` ends: after its `;` at depth 0, or
/// after the `}` that closes its first `{`. Strings, characters and comments
/// are skipped.
fn item_end(text: &str) -> usize {
    let b = text.as_bytes();
    let (mut i, mut depth) = (0, 0i32);
    while i < b.len() {
        match b[i] {
            b'/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            b'"' => {
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    i += if b[i] == b'\\' { 2 } else { 1 };
                }
            }
            b'\'' if b.get(i + 2) == Some(&b'\'') => i += 2,
            b'{' | b'(' | b'[' => depth += 1,
            b'}' | b')' | b']' => {
                depth -= 1;
                if depth == 0 && b[i] == b'}' {
                    return i + 1;
                }
            }
            b';' if depth == 0 => return i + 1,
            _ => {}
        }
        i += 1;
    }
    b.len()
}

/// Everything in `out` but `.git`, removed: `out` is empty, or an earlier edition.
fn clear(out: &Path, root: &Path) -> Result<(), String> {
    let io = |e: std::io::Error| format!("{}: {e}", out.display());
    let absolute = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    // Outside the project, or in its build and output folders (which git ignores).
    let (o, r) = (absolute(out), absolute(root));
    let scratch = ["target", "out"].iter().any(|d| o.starts_with(r.join(d)));
    if o.starts_with(&r) && !scratch {
        return Err(format!(
            "{}: the edition must be written outside the project (or under its target/ or out/)",
            out.display()
        ));
    }
    if !out.exists() {
        return std::fs::create_dir_all(out).map_err(io);
    }
    let entries: Vec<_> = std::fs::read_dir(out)
        .map_err(io)?
        .collect::<Result<_, _>>()
        .map_err(io)?;
    let ours = out.join(MARK).is_file();
    let others = entries.iter().any(|e| e.file_name() != ".git");
    if others && !ours {
        return Err(format!(
            "{} holds files and no {MARK}: not an earlier edition; choose an empty folder",
            out.display()
        ));
    }
    // An earlier edition's exercises are the students' work in their clones:
    // a later edition leaves them as they are, so that a pull merges.
    let kept = |e: &&std::fs::DirEntry| e.file_name() != ".git" && e.file_name() != "exercises";
    for e in entries.iter().filter(kept) {
        let p = e.path();
        if p.is_dir() {
            std::fs::remove_dir_all(&p).map_err(io)?;
        } else {
            std::fs::remove_file(&p).map_err(io)?;
        }
    }
    Ok(())
}

/// Writes the students' edition into `out`: the project's files it keeps, the
/// manifest and table rewritten, the recording of the public cases (`recorded`,
/// when given, is copied instead of recorded anew), the named scenes'
/// reference pictures, and its README.
pub fn write(out: &Path, recorded: Option<&Path>, pictures: bool) -> Result<(), String> {
    let root = framework::assets::root();
    clear(out, &root)?;
    let (kept, trusted) = kept(&root)?;
    let io = |p: &Path, e: std::io::Error| format!("{}: {e}", p.display());
    // The lab folder under `exercises/` that a file of the project is in.
    let lab_of = |f: &Path| {
        let mut parts = f.components();
        (parts.next()?.as_os_str() == "exercises")
            .then(|| parts.next().map(|lab| PathBuf::from(lab.as_os_str())))
            .flatten()
    };
    // The labs whose exercises an earlier edition handed out: kept as they are.
    let earlier: std::collections::BTreeSet<PathBuf> = kept
        .iter()
        .filter_map(|f| lab_of(f))
        .filter(|lab| out.join("exercises").join(lab).exists())
        .collect();
    let mut changed = 0;
    for f in &kept {
        let to = out.join(f);
        if lab_of(f).is_some_and(|lab| earlier.contains(&lab)) {
            changed += usize::from(std::fs::read(&to).ok() != std::fs::read(root.join(f)).ok());
            continue;
        }
        if let Some(dir) = to.parent() {
            std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
        }
        let from = root.join(f);
        let text = match f.to_str() {
            Some("Cargo.toml") => Some(manifest(&read(&from)?)?),
            Some("src/lib.rs") => Some(table(&read(&from)?)?),
            Some("README.md") => Some(readme()),
            _ if f.extension().is_some_and(|x| x == "rs") => {
                let text = read(&from)?;
                attribute(&text).map(|_| strip_trusted(&text))
            }
            _ => None,
        };
        match text {
            Some(t) => std::fs::write(&to, t).map_err(|e| io(&to, e))?,
            None => std::fs::copy(&from, &to)
                .map(drop)
                .map_err(|e| io(&from, e))?,
        }
    }
    settle_lockfile(out)?;
    let into = out.join("recorded");
    match recorded {
        Some(dir) => crate::submission::sync(dir, &into).map_err(|e| io(dir, e))?,
        None => crate::grade_cli::record_all(&into, &root.join("out/record"))?,
    }
    seal_recording(&into)?;
    if pictures {
        for &lab in crate::labs() {
            let dir = into.join("scenes").join(lab.info().name);
            crate::render(lab, framework::lab::Side::Solution, None, SCENE_SIZE, &dir)?;
        }
    }
    let mark = format!(
        "# Students' edition\n\nWritten by `labs edition` from the project at commit {}, with {} files left out \
         of the framework (its trusted side) and no solution.\n",
        commit(&root),
        trusted.len()
    );
    std::fs::write(out.join(MARK), mark).map_err(|e| io(out, e))?;
    if !earlier.is_empty() {
        println!(
            "kept the exercises of {} labs as the earlier edition handed them out \
             ({changed} of their files differ from this project's skeleton)",
            earlier.len()
        );
    }
    match commit_edition(out, &commit(&root))? {
        Some(head) => println!("{}: committed the edition as {head}", out.display()),
        None => println!(
            "{}: the edition is as the last commit had it",
            out.display()
        ),
    }
    Ok(())
}

/// The project's `Cargo.lock` made the edition's: without the solution crates and
/// the tests' dependencies, which its manifest leaves out, and every version
/// kept. Without it a student's first build rewrites the file, and a later
/// edition's pull then stops on their local change.
fn settle_lockfile(out: &Path) -> Result<(), String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    // Only the workspace's own packages are resolved again, from the lock.
    let mut update = Command::new(cargo);
    update
        .args([
            "update",
            "--workspace",
            "--offline",
            "--quiet",
            "--manifest-path",
        ])
        .arg(out.join("Cargo.toml"));
    output(
        update,
        &format!(
            "cargo update --workspace (to settle {}/Cargo.lock)",
            out.display()
        ),
    )
    .map(drop)
}

/// What `command` prints, where it succeeds; else what it says went wrong,
/// after `what`.
fn output(mut command: Command, what: &str) -> Result<String, String> {
    let o = command.output().map_err(|e| format!("{what}: {e}"))?;
    if o.status.success() {
        Ok(String::from_utf8_lossy(&o.stdout).trim().to_string())
    } else {
        Err(format!(
            "{what}: {}",
            String::from_utf8_lossy(&o.stderr).trim()
        ))
    }
}

/// Commits the edition written in `out` on top of the earlier ones (a git
/// repository made the first time): what the course pushes, and what students
/// pull. Returns the new commit, `None` where nothing changed.
fn commit_edition(out: &Path, from: &str) -> Result<Option<String>, String> {
    let git = |args: &[&str]| {
        let mut git = Command::new("git");
        git.args(args).current_dir(out);
        output(git, &format!("git {} in {}", args.join(" "), out.display()))
    };
    if !out.join(".git").exists() {
        git(&["init", "-q", "-b", "main"])?;
    }
    git(&["add", "-A"])?;
    if git(&["status", "--porcelain"])?.is_empty() {
        return Ok(None);
    }
    // Someone's name where the machine has none (a CI runner, a fresh account).
    let mut args = vec![];
    if git(&["config", "user.email"]).is_err() {
        args.extend([
            "-c",
            "user.name=labs edition",
            "-c",
            "user.email=labs-edition@localhost",
        ]);
    }
    let message = format!("Students' edition from the project at {from}");
    args.extend(["commit", "-q", "-m", &message]);
    git(&args)?;
    git(&["rev-parse", "--short", "HEAD"]).map(Some)
}

/// The recording under `into` made the edition's: the reference of each probe
/// graded by digest replaced by its digests ([`framework::grading::digests`]), so
/// that the GL state a task must leave is not read off the edition, and every
/// record marked portable ([`framework::grading::Record::portable`]), since
/// students grade against it on their own CPUs.
fn seal_recording(into: &Path) -> Result<(), String> {
    for &lab in crate::labs() {
        // A picture a probe before it holds byte for byte (relief_mapping's
        // variants record the same ray-traced coordinates) is kept there only.
        let mut held: std::collections::HashMap<Vec<u8>, (String, String)> = Default::default();
        for probe in framework::lab::probes(lab) {
            let dir = into.join(lab.info().name).join(&probe.name);
            let Ok(outcome) = framework::grading::Outcome::load(&dir) else {
                continue;
            };
            // Only the record changes: the pictures it names stay beside it.
            let mut record = probe.digested(&outcome).unwrap_or(outcome).record;
            record.portable = true;
            let io = |e: std::io::Error| format!("{}: {e}", dir.display());
            for (key, file) in &record.images {
                let bytes = std::fs::read(dir.join(file)).map_err(io)?;
                match held.get(&bytes) {
                    Some((other, same)) if same == file => {
                        record.beside.insert(key.clone(), other.clone());
                        std::fs::remove_file(dir.join(file)).map_err(io)?;
                    }
                    _ => {
                        held.entry(bytes)
                            .or_insert((probe.name.clone(), file.clone()));
                    }
                }
            }
            record.save_packed(&dir).map_err(io)?;
        }
    }
    Ok(())
}

/// The size of the recorded scene pictures: `labs render`'s and the tour's.
pub const SCENE_SIZE: (u32, u32) = (512, 512);

fn read(p: &Path) -> Result<String, String> {
    std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))
}

fn commit(root: &Path) -> String {
    Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .current_dir(root)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map_or("(unknown)".into(), |o| {
            String::from_utf8_lossy(&o.stdout).trim().to_string()
        })
}

/// The edition's README: French first, as the handouts.
fn readme() -> String {
    "# Travaux pratiques de rendu temps réel\n\n\
     ```sh\n\
     cargo run --release              # le lanceur (ou, sans écran, chaque TP rendu et noté dans out/)\n\
     cargo run --release -- grade     # les tests publics de vos exercices\n\
     ```\n\n\
     Chaque TP a son énoncé dans `docs/labs/` et ses tâches dans `exercises/<tp>/` \
     (le Rust dans `src/lib.rs`, le GLSL dans `shaders/tasks.glsl`). `labs run <tp>` \
     ouvre sa fenêtre : E montre votre code, R et D l'image de référence enregistrée \
     (`recorded/scenes/`) et la différence. `labs grade` note vos exercices sur les cas \
     publics, contre les résultats de référence enregistrés dans `recorded/` : la \
     solution n'est pas dans ce dépôt. Le serveur note aussi des cas cachés, tirés \
     pour chaque rendu.\n\n\
     # Real-time rendering labs\n\n\
     ```sh\n\
     cargo run --release              # the launcher (without a display: every lab rendered and graded into out/)\n\
     cargo run --release -- grade     # the public tests of your exercises\n\
     ```\n\n\
     Each lab has its handout in `docs/labs/` and its tasks in `exercises/<lab>/` \
     (Rust in `src/lib.rs`, GLSL in `shaders/tasks.glsl`). `labs run <lab>` opens its \
     window: E shows your code, R and D the recorded reference picture \
     (`recorded/scenes/`) and the difference. `labs grade` grades your exercises on \
     the public cases against the reference's outcomes recorded in `recorded/`: the \
     solution is not in this repository. The server also grades hidden cases, drawn \
     for each submission.\n"
        .into()
}
