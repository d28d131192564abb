//! Files watched for a change, polled: the shaders a window reloads (every
//! `.glsl`, `.vert` and `.frag` under the scaffold's `shaders/` and the
//! exercises' and solutions' `shaders/` folders: a lab may build on another
//! lab's solution), and the Rust sources `labs watch` rebuilds. A poll stats
//! some hundred files, well under a millisecond; a file watcher would spare
//! that and add a dependency and its platform back-ends.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime};

/// How often [`Watch::changed`] looks at the files.
pub const INTERVAL: Duration = Duration::from_millis(100);

pub struct Watch {
    dirs: Vec<PathBuf>,
    extensions: &'static [&'static str],
    seen: Stamp,
    polled: Instant,
}

/// The files as last seen: a hash of each one's path, length and modification
/// time, and the newest of those times.
#[derive(PartialEq)]
struct Stamp {
    hash: u64,
    newest: Option<SystemTime>,
}

impl Watch {
    /// The shader folders of the workspace at `root`.
    pub fn shaders(root: &Path) -> Self {
        let mut dirs = vec![root.join("shaders")];
        for side in ["exercises", "solutions"] {
            let Ok(labs) = std::fs::read_dir(root.join(side)) else {
                continue;
            };
            let mut labs: Vec<PathBuf> = labs
                .flatten()
                .map(|e| e.path().join("shaders"))
                .filter(|d| d.is_dir())
                .collect();
            labs.sort();
            dirs.extend(labs);
        }
        Self::new(dirs, &["glsl", "vert", "frag"])
    }

    /// The files under `dirs` whose names end in one of `extensions`.
    pub fn new(dirs: Vec<PathBuf>, extensions: &'static [&'static str]) -> Self {
        let seen = stamp(&dirs, extensions);
        Self {
            dirs,
            extensions,
            seen,
            polled: Instant::now(),
        }
    }

    /// When a file was changed, added or removed since the last look: the
    /// newest modification time among the files (the save's time, for the
    /// reload's latency). Looks at most every [`INTERVAL`].
    pub fn changed(&mut self) -> Option<SystemTime> {
        if self.polled.elapsed() < INTERVAL {
            return None;
        }
        self.polled = Instant::now();
        let now = stamp(&self.dirs, self.extensions);
        if now == self.seen {
            return None;
        }
        self.seen = now;
        Some(self.seen.newest.unwrap_or_else(SystemTime::now))
    }
}

fn stamp(dirs: &[PathBuf], extensions: &[&str]) -> Stamp {
    use std::hash::{Hash, Hasher};
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    let mut newest = None;
    let mut stack: Vec<PathBuf> = dirs.to_vec();
    let mut files = vec![];
    while let Some(dir) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for e in entries.flatten() {
            let path = e.path();
            let Ok(meta) = e.metadata() else { continue };
            if meta.is_dir() {
                stack.push(path);
            } else if path
                .extension()
                .is_some_and(|x| extensions.iter().any(|s| x == *s))
            {
                let modified = meta.modified().ok();
                newest = newest.max(modified);
                files.push((path, meta.len(), modified));
            }
        }
    }
    files.sort();
    files.hash(&mut hasher);
    Stamp {
        hash: hasher.finish(),
        newest,
    }
}
