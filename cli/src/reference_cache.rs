//! The reference's outcomes kept between gradings, under
//! `target/labs-cache/reference/<key>/<lab>/<probe>/`. A solution's record
//! depends only on what the key hashes: the trusted binary, the scaffold's shaders,
//! the solutions' GLSL, the assets, the GL driver (its renderer and version) and
//! the variables that choose it. So a student's next `labs grade` runs half the
//! workers, and a class's reference runs for its first student only. The folder
//! lies under the project, which a grader running as root closes to student code
//! (see `sandbox`).

use framework::grading::cache::Fnv;
use framework::grading::Outcome;
use std::path::{Path, PathBuf};

/// Keys kept at most: one per driver and build in use (GL 4.5 and the 4.1 floor
/// graded side by side keep one each).
const KEPT: usize = 4;

pub struct ReferenceCache {
    dir: PathBuf,
}

impl ReferenceCache {
    /// The cache of the reference run by `exe` on the driver `renderer`, with the
    /// workers' environment `kept` (the variables they inherit).
    pub fn open(exe: &Path, renderer: &str, kept: &[(String, String)]) -> std::io::Result<Self> {
        let base = framework::grading::cache::dir("reference");
        let glsl: Vec<PathBuf> = crate::labs()
            .iter()
            .map(|l| l.glsl(framework::lab::Side::Solution))
            .collect();
        Self::open_in(&base, exe, renderer, kept, &glsl)
    }

    fn open_in(
        base: &Path,
        exe: &Path,
        renderer: &str,
        kept: &[(String, String)],
        glsl: &[PathBuf],
    ) -> std::io::Result<Self> {
        let mut h = Fnv::new();
        bytes(&mut h, &std::fs::read(exe)?);
        h.str(renderer);
        for (name, value) in kept {
            h.str(name);
            h.str(value);
        }
        let root = framework::assets::root();
        let mut inputs = vec![framework::assets::shader_dir(), root.join("assets")];
        inputs.extend(glsl.iter().cloned());
        for dir in inputs {
            tree(&mut h, &root, &dir)?;
        }
        let dir = base.join(format!("{:016x}", h.0));
        // The key's last use, by which `prune` keeps the newest.
        std::fs::create_dir_all(&dir)?;
        std::fs::write(dir.join(USED), "")?;
        prune(base, &dir);
        Ok(Self { dir })
    }

    fn at(&self, lab: &str, probe: &str) -> PathBuf {
        self.dir.join(lab).join(probe)
    }

    /// The outcome kept for `probe` of `lab`, if a complete one is.
    pub fn get(&self, lab: &str, probe: &str) -> Option<Outcome> {
        let dir = self.at(lab, probe);
        dir.join(DONE)
            .is_file()
            .then(|| Outcome::load(&dir).ok())
            .flatten()
    }

    /// Keeps the outcome a reference worker left in `from` (its record and the
    /// images it names), written aside and renamed: a grading beside this one
    /// reads a whole outcome or none. A cache that cannot be written is only slower.
    pub fn put(&self, lab: &str, probe: &str, from: &Path, outcome: &Outcome) {
        let to = self.at(lab, probe);
        let aside = to.with_extension(format!("part-{}", std::process::id()));
        let copied = (|| -> std::io::Result<()> {
            let _ = std::fs::remove_dir_all(&aside);
            std::fs::create_dir_all(&aside)?;
            std::fs::copy(from.join("record.json"), aside.join("record.json"))?;
            for file in outcome.record.images.values() {
                std::fs::copy(from.join(file), aside.join(file))?;
            }
            std::fs::write(aside.join(DONE), "")?;
            let _ = std::fs::remove_dir_all(&to);
            std::fs::rename(&aside, &to)
        })();
        if copied.is_err() {
            let _ = std::fs::remove_dir_all(&aside);
        }
    }
}

/// Written last: the outcome beside it is whole.
const DONE: &str = "complete";
/// Written at each use of a key.
const USED: &str = "used";

fn bytes(h: &mut Fnv, data: &[u8]) {
    h.u64(data.len() as u64);
    let mut words = data.chunks_exact(8);
    for w in &mut words {
        h.u64(u64::from_le_bytes(w.try_into().unwrap_or_default()));
    }
    for &b in words.remainder() {
        h.u64(b as u64);
    }
}

/// Every file under `dir`, in name order: its path from `root`, then its bytes.
fn tree(h: &mut Fnv, root: &Path, dir: &Path) -> std::io::Result<()> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(()); // a lab without GLSL tasks has no shaders/ folder
    };
    let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.sort();
    for p in paths {
        if p.is_dir() {
            tree(h, root, &p)?;
        } else {
            h.str(&p.strip_prefix(root).unwrap_or(&p).to_string_lossy());
            bytes(h, &std::fs::read(&p)?);
        }
    }
    Ok(())
}

/// Removes the oldest keys but the [`KEPT`] newest, `keep` among them.
fn prune(base: &Path, keep: &Path) {
    let Ok(entries) = std::fs::read_dir(base) else {
        return;
    };
    let mut keys: Vec<(std::time::SystemTime, PathBuf)> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p != keep)
        .map(|p| {
            let used = std::fs::metadata(p.join(USED)).and_then(|m| m.modified());
            (used.unwrap_or(std::time::UNIX_EPOCH), p)
        })
        .collect();
    keys.sort();
    let over = (keys.len() + 1).saturating_sub(KEPT);
    for (_, old) in keys.into_iter().take(over) {
        let _ = std::fs::remove_dir_all(old);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use framework::grading::Record;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("labs-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn an_outcome_is_kept_under_every_input_and_read_back_whole() {
        let base = scratch("reference-cache");
        let exe = base.join("exe");
        std::fs::write(&exe, b"one build").unwrap();
        let gl = "llvmpipe; GL 4.5";
        let env = vec![("LABS_GL_VERSION".to_string(), "4.1".to_string())];
        let open = |renderer: &str, env: &[(String, String)]| {
            // Apart in time, so that each use is later than the one before.
            std::thread::sleep(std::time::Duration::from_millis(20));
            ReferenceCache::open_in(&base.join("cache"), &exe, renderer, env, &[]).unwrap()
        };
        let cache = open(gl, &[]);
        assert_eq!(
            open(gl, &[]).dir,
            cache.dir,
            "the same inputs, the same key"
        );
        let oldest = open("another driver", &[]);
        assert_ne!(oldest.dir, cache.dir);
        assert_ne!(open(gl, &env).dir, cache.dir);
        std::fs::write(&exe, b"another build").unwrap();
        assert_ne!(open(gl, &[]).dir, cache.dir);
        std::fs::write(&exe, b"one build").unwrap();

        // A worker's folder: its record and the image it names.
        let from = base.join("worker");
        std::fs::create_dir_all(&from).unwrap();
        let mut record = Record::default();
        record.put("v", vec![1.0, 2.5]);
        let picture = image::RgbaImage::from_pixel(3, 2, image::Rgba([9, 8, 7, 255]));
        record.put_image(&from, "image", picture.clone()).unwrap();
        record.save(&from).unwrap();
        let outcome = Outcome::load(&from).unwrap();
        assert!(cache.get("lab", "probe").is_none());
        cache.put("lab", "probe", &from, &outcome);
        let back = cache.get("lab", "probe").expect("kept");
        assert_eq!(back.get("v"), [1.0, 2.5]);
        assert_eq!(back.images["image"], picture);
        // Without its last file, a kept outcome is none.
        std::fs::remove_file(cache.at("lab", "probe").join(DONE)).unwrap();
        assert!(cache.get("lab", "probe").is_none());
        // A fifth key: the least recently used goes.
        let cache = open(gl, &[]);
        let fifth = open("a fifth driver", &[]);
        let keys = std::fs::read_dir(base.join("cache")).unwrap().count();
        assert_eq!(keys, KEPT);
        assert!(fifth.dir.is_dir() && cache.dir.is_dir() && !oldest.dir.exists());
        let _ = std::fs::remove_dir_all(&base);
    }
}
