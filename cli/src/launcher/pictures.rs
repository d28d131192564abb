//! Each lab's card picture: the reference picture of its first scene. The
//! students' edition holds them recorded (`recorded/scenes/`); the project
//! renders each once with the solution, in a process of its own beside the
//! window, and keeps it under `out/launcher/`.

use framework::lab::{picture_file, Side};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

/// The side of the pictures the project renders for the cards.
const SIZE: &str = "256x256";

/// Where a card's picture comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Source {
    /// Recorded for the students' edition.
    Recorded,
    /// Rendered by an earlier launcher, kept under `out/launcher/`.
    Kept,
    /// Being rendered now.
    Pending,
    /// None recorded, and no solution here to render one with.
    None,
}

impl Source {
    pub fn name(self) -> &'static str {
        match self {
            Source::Recorded => "recorded",
            Source::Kept => "kept",
            Source::Pending => "pending",
            Source::None => "none",
        }
    }
}

/// The folder the launcher keeps its pictures in (below the working
/// directory, as `labs grade` keeps `out/grade/`).
pub fn kept_dir() -> PathBuf {
    PathBuf::from("out/launcher")
}

/// The picture of `scene` of `lab` where one is on disk, and where it is from.
pub fn find(lab: &str, scene: &str) -> Option<(PathBuf, Source)> {
    let recorded = framework::compare_view::recorded::file(lab, scene);
    let kept = kept_dir().join(picture_file(lab, scene, Side::Solution));
    [(recorded, Source::Recorded), (kept, Source::Kept)]
        .into_iter()
        .find(|(p, _)| p.is_file())
}

/// The pictures still to make, rendered one lab at a time (two processes on
/// llvmpipe would share the same cores), each by `labs render --solution`.
pub struct Renders {
    queue: Vec<(String, String)>,
    running: Option<(String, Child)>,
}

impl Renders {
    /// The renders of the labs in `wanted` (lab, scene) that have no picture
    /// yet and a solution here to render it with (none in the students'
    /// edition, which renders no reference).
    pub fn of_missing(wanted: &[(&str, &str)]) -> Renders {
        let root = framework::assets::root();
        let queue = wanted
            .iter()
            .filter(|(lab, scene)| {
                !framework::lab::edition()
                    && find(lab, scene).is_none()
                    && root.join("solutions").join(lab).is_dir()
            })
            .map(|(l, s)| (l.to_string(), s.to_string()))
            .collect();
        Renders {
            queue,
            running: None,
        }
    }

    /// Whether `lab`'s picture is still to come.
    pub fn pending(&self, lab: &str) -> bool {
        self.running.as_ref().is_some_and(|(l, _)| l == lab)
            || self.queue.iter().any(|(l, _)| l == lab)
    }

    pub fn busy(&self) -> bool {
        self.running.is_some() || !self.queue.is_empty()
    }

    /// Starts the next render where none runs; the lab whose render just
    /// ended, if one did.
    pub fn step(&mut self) -> Option<String> {
        let mut ended = None;
        if let Some((lab, child)) = &mut self.running {
            match child.try_wait() {
                Ok(None) => return None,
                _ => ended = Some(std::mem::take(lab)),
            }
            self.running = None;
        }
        if !self.queue.is_empty() {
            let (lab, scene) = self.queue.remove(0);
            match start(&lab, &scene, &kept_dir()) {
                Ok(child) => self.running = Some((lab, child)),
                Err(_) => ended = ended.or(Some(lab)),
            }
        }
        ended
    }
}

fn start(lab: &str, scene: &str, out: &Path) -> std::io::Result<Child> {
    let exe = std::env::current_exe().unwrap_or_else(|_| "labs".into());
    Command::new(exe)
        .args([
            "render",
            lab,
            "--solution",
            "--scene",
            scene,
            "--size",
            SIZE,
        ])
        .arg("--out")
        .arg(out)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
}
