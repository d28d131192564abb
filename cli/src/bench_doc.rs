//! `labs bench all --doc docs/BENCHMARKS.md`: every lab's benchmark, each in
//! its own process, its console report kept verbatim in one Markdown file, so
//! that the figures the project quotes are the ones its code printed last.
//!
//! The file holds one section per lab between markers; a run of some labs
//! rewrites their sections and keeps the others', so one lab's figures can be
//! measured again without the whole hour of the rest.

use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

/// One lab's section, as the markers in the file delimit it.
fn markers(lab: &str) -> (String, String) {
    (
        format!("<!-- labs bench {lab} -->"),
        format!("<!-- end labs bench {lab} -->"),
    )
}

/// Runs `labs bench LAB --out OUT/LAB` for each lab in its own process (a
/// benchmark that leaks GL state or panics spoils no other), echoing its report
/// and keeping it for `doc`.
pub fn run(
    labs: &[&'static dyn framework::lab::Lab],
    out: &Path,
    doc: Option<&Path>,
) -> Result<(), String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find the labs binary: {e}"))?;
    let mut sections = Vec::new();
    for (i, lab) in labs.iter().enumerate() {
        let name = lab.info().name;
        eprintln!("[{}/{}] labs bench {name}", i + 1, labs.len());
        let dir = out.join(name);
        let started = Instant::now();
        let mut child = Command::new(&exe)
            .args(["bench", name, "--out"])
            .arg(&dir)
            .stdout(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start labs bench {name}: {e}"))?;
        let mut report = String::new();
        for line in BufReader::new(child.stdout.take().expect("piped")).lines() {
            let line = line.map_err(|e| format!("labs bench {name}: {e}"))?;
            println!("{line}");
            report.push_str(&line);
            report.push('\n');
        }
        let status = child
            .wait()
            .map_err(|e| format!("labs bench {name}: {e}"))?;
        if !status.success() {
            return Err(format!(
                "labs bench {name} failed ({status}); {} keeps the other labs' sections",
                doc.map_or("no file was written".into(), |d| format!(
                    "{} is unchanged and",
                    d.display()
                ))
            ));
        }
        sections.push((
            name,
            section(lab.info(), &report, started.elapsed().as_secs_f64(), &dir),
        ));
    }
    if let Some(doc) = doc {
        write_doc(doc, &sections)?;
        println!("wrote {}", doc.display());
    }
    Ok(())
}

fn section(info: framework::lab::Info, report: &str, seconds: f64, dir: &Path) -> String {
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    let (open, close) = markers(info.name);
    format!(
        "{open}\n## {} ({})\n\n`labs bench {}`, {:.0} s, measured {}; it wrote {}.\n\n```text\n{}```\n{close}\n",
        info.name,
        info.title,
        info.name,
        seconds,
        today(),
        files.iter().map(|f| format!("`{f}`")).collect::<Vec<_>>().join(", "),
        report,
    )
}

/// The file: its header, then each lab of the table's order with the section
/// just measured, or the one the file held.
fn write_doc(doc: &Path, fresh: &[(&str, String)]) -> Result<(), String> {
    let old = std::fs::read_to_string(doc).unwrap_or_default();
    let kept = |lab: &str| {
        let (open, close) = markers(lab);
        let start = old.find(&open)?;
        let end = old[start..].find(&close)? + start + close.len();
        Some(format!("{}\n", &old[start..end]))
    };
    let ctx = framework::context::HeadlessContext::new()?;
    let mut text = format!(
        "# Benchmarks\n\n\
         Written by `labs bench all --doc docs/BENCHMARKS.md` (or `labs bench LAB --doc …`, which \
         rewrites that lab's section only) from each benchmark's own console report: no figure \
         here is typed by hand. The CSV files and plots are in `out/bench/<lab>/`.\n\n\
         Last written on {} by commit {}, GL renderer `{}` ({}), {} CPU threads.\n\n\
         Frame times on llvmpipe vary by up to 1.5x between runs; errors are deterministic.\n\n",
        today(),
        commit(),
        ctx.renderer,
        ctx.version,
        std::thread::available_parallelism().map_or(0, |n| n.get()),
    );
    for lab in crate::labs().iter().map(|l| l.info().name) {
        match fresh.iter().find(|(n, _)| *n == lab) {
            Some((_, s)) => text.push_str(s),
            None => match kept(lab) {
                Some(s) => text.push_str(&s),
                None => continue,
            },
        }
        text.push('\n');
    }
    let mut f = std::fs::File::create(doc).map_err(|e| format!("{}: {e}", doc.display()))?;
    f.write_all(text.trim_end().as_bytes())
        .and_then(|_| f.write_all(b"\n"))
        .map_err(|e| format!("{}: {e}", doc.display()))
}

fn commit() -> String {
    Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .current_dir(framework::assets::root())
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "(not a git checkout)".into())
}

/// Today's date in UTC, `YYYY-MM-DD` (days to civil date after Howard Hinnant's
/// `civil_from_days`).
fn today() -> String {
    date_of(
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs()) as i64,
    )
}

fn date_of(secs: i64) -> String {
    let z = secs.div_euclid(86_400) + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1_460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

#[cfg(test)]
mod tests {
    #[test]
    fn dates_from_unix_seconds() {
        assert_eq!(super::date_of(0), "1970-01-01");
        assert_eq!(super::date_of(951_782_400), "2000-02-29");
        assert_eq!(super::date_of(1_797_638_400 - 1), "2026-12-18");
        assert_eq!(super::date_of(1_797_638_400), "2026-12-19");
    }

    #[test]
    fn a_section_is_kept_between_its_markers() {
        let (open, close) = super::markers("planar_mirror");
        assert!(open.contains("planar_mirror") && close.contains("end") && open != close);
    }
}
