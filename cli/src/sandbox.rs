//! Where student code runs, and as whom. As root (Gradescope, a CI runner, a
//! lab server), workers run as an unprivileged user (`nobody` unless told
//! otherwise) in a fresh folder outside the project, and the project (its
//! solutions, its build folders, the trusted binary) and the submissions are
//! closed to that user before any student code runs. As any other user (a
//! student's laptop), workers run as that user: the report says what that leaves open.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The unprivileged user student code runs as.
#[derive(Debug, Clone)]
pub struct User {
    pub name: String,
    pub uid: u32,
    pub gid: u32,
}

pub struct Sandbox {
    user: Option<User>,
    /// The student workers' folders, and the runtime root they see.
    pub base: PathBuf,
    /// `base` is a folder of its own, deleted at the end.
    temp: bool,
}

impl Sandbox {
    /// As root: closes `guard` to others and finds `user`; else runs workers as this user under `work`.
    pub fn new(work: &Path, guard: &[PathBuf], user: &str, nonce: u64) -> Result<Self, String> {
        if !is_root() {
            return Ok(Self {
                user: None,
                base: work.join(format!("student-{nonce:016x}")),
                temp: false,
            });
        }
        let user = lookup(user)?;
        for p in guard {
            close_to_others(p)?;
        }
        let base = std::env::temp_dir().join(format!("labs-grade-{nonce:016x}"));
        let io = |e: std::io::Error| format!("{}: {e}", base.display());
        std::fs::create_dir_all(&base).map_err(io)?;
        set_mode(&base, 0o711).map_err(io)?;
        Ok(Self {
            user: Some(user),
            base,
            temp: true,
        })
    }

    /// The folder a worker sees as the project (`LABS_ROOT`): the assets only.
    pub fn runtime(&self) -> PathBuf {
        self.base.join("runtime")
    }

    /// Mesa's shader cache (`MESA_SHADER_CACHE_DIR`) of this grading's
    /// student workers. Each worker runs one probe with a home folder of its
    /// own, so without it each compiled every shader of its lab again
    /// (llvmpipe's compiles are half a grading's CPU time). It is this
    /// submission's alone: a cache shared with the reference or with the next
    /// student could be written to change what they draw.
    pub fn shader_cache(&self) -> PathBuf {
        self.base.join("shader-cache")
    }

    /// Makes the runtime root: the assets, and the student binary where it must be copied out of reach.
    pub fn prepare(&self, exe: &Path) -> Result<PathBuf, String> {
        let rt = self.runtime();
        let io = |e: std::io::Error| format!("preparing {}: {e}", rt.display());
        self.hand_over(&self.shader_cache()).map_err(io)?;
        crate::submission::sync(
            &framework::assets::root().join("assets"),
            &rt.join("assets"),
        )
        .map_err(io)?;
        if self.user.is_none() {
            return Ok(exe.to_path_buf());
        }
        open_tree(&rt).map_err(io)?;
        // Execute-only: the user runs it and cannot read it.
        let bin = rt.join("bin");
        std::fs::create_dir_all(&bin).map_err(io)?;
        set_mode(&bin, 0o711).map_err(io)?;
        let copy = bin.join("labs-worker");
        std::fs::copy(exe, &copy).map_err(io)?;
        set_mode(&copy, 0o711).map_err(io)?;
        Ok(copy)
    }

    /// Makes `dir` (and its parents below `base`) ready for a worker: its own, closed to others.
    pub fn hand_over(&self, dir: &Path) -> std::io::Result<()> {
        std::fs::create_dir_all(dir)?;
        let Some(u) = &self.user else { return Ok(()) };
        let mut p = dir.parent();
        while let Some(d) = p.filter(|d| d.starts_with(&self.base) && *d != self.base) {
            set_mode(d, 0o711)?;
            p = d.parent();
        }
        chown(dir, u)?;
        for entry in std::fs::read_dir(dir)? {
            chown(&entry?.path(), u)?;
        }
        set_mode(dir, 0o700)
    }

    /// Runs `cmd` as the unprivileged user, where there is one.
    pub fn confine(&self, cmd: &mut Command) {
        #[cfg(unix)]
        if let Some(u) = &self.user {
            use std::os::unix::process::CommandExt;
            // std drops the supplementary groups too when root sets a uid.
            cmd.uid(u.uid).gid(u.gid);
        }
        #[cfg(not(unix))]
        let _ = cmd;
    }

    /// A line for the report: as whom student code ran, and what that leaves open.
    pub fn describe(&self) -> String {
        match &self.user {
            Some(u) => format!(
                "Student code ran as {} (uid {}), shut out of the project, the\nsolutions and the submissions.",
                u.name, u.uid
            ),
            None => "Student code ran as the grader's own user (not root): it could read\nthe solutions on this machine. Official grades run as root (docs/GRADING.md).".into(),
        }
    }
}

impl Drop for Sandbox {
    fn drop(&mut self) {
        if self.temp {
            let _ = std::fs::remove_dir_all(&self.base);
        }
    }
}

#[cfg(unix)]
fn is_root() -> bool {
    // SAFETY: geteuid has no preconditions.
    unsafe { libc::geteuid() == 0 }
}

#[cfg(not(unix))]
fn is_root() -> bool {
    false
}

#[cfg(unix)]
fn lookup(name: &str) -> Result<User, String> {
    let c = std::ffi::CString::new(name).map_err(|_| format!("`{name}` is not a user name"))?;
    // SAFETY: getpwnam reads a NUL-terminated name and returns a static record or null;
    // the grader calls it from one thread, before any worker starts.
    let pw = unsafe { libc::getpwnam(c.as_ptr()) };
    if pw.is_null() {
        return Err(format!(
            "no user `{name}` to run student code as: create one (useradd --system {name}) or name another with --worker-user"
        ));
    }
    // SAFETY: pw is non-null and points at getpwnam's record.
    let (uid, gid) = unsafe { ((*pw).pw_uid, (*pw).pw_gid) };
    if uid == 0 {
        return Err(format!(
            "user `{name}` is root: student code must run unprivileged"
        ));
    }
    Ok(User {
        name: name.into(),
        uid,
        gid,
    })
}

#[cfg(not(unix))]
fn lookup(name: &str) -> Result<User, String> {
    Err(format!(
        "cannot run student code as `{name}` on this system"
    ))
}

#[cfg(unix)]
fn set_mode(p: &Path, mode: u32) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(p, std::fs::Permissions::from_mode(mode))
}

#[cfg(not(unix))]
fn set_mode(_p: &Path, _mode: u32) -> std::io::Result<()> {
    Ok(())
}

/// Takes every permission of "others" away from `p` (a folder's subtree is then closed too).
fn close_to_others(p: &Path) -> Result<(), String> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let Ok(meta) = std::fs::metadata(p) else {
            return Ok(());
        };
        let mode = meta.permissions().mode() & 0o7777;
        if mode & 0o007 != 0 {
            set_mode(p, mode & !0o007).map_err(|e| format!("closing {}: {e}", p.display()))?;
        }
    }
    #[cfg(not(unix))]
    let _ = p;
    Ok(())
}

/// Folders 0755, files 0644, below `dir`: readable by the worker, writable by root only.
fn open_tree(dir: &Path) -> std::io::Result<()> {
    set_mode(dir, 0o755)?;
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            open_tree(&path)?;
        } else {
            set_mode(&path, 0o644)?;
        }
    }
    Ok(())
}

#[cfg(unix)]
fn chown(p: &Path, u: &User) -> std::io::Result<()> {
    std::os::unix::fs::chown(p, Some(u.uid), Some(u.gid))
}

#[cfg(not(unix))]
fn chown(_p: &Path, _u: &User) -> std::io::Result<()> {
    Ok(())
}
