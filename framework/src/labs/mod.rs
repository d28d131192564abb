//! The labs: one per slide topic. Each lab's scaffold (scenes, passes, UI,
//! grading) lives here once, as one implementation of [`crate::lab::Lab`]; the
//! student's part is the lab's `Tasks` trait, implemented by `exercises/<lab>` and
//! `solutions/<lab>`.

pub mod normal_map_generation;
pub mod normal_mapping;
pub mod planar_mirror;
pub mod relief_mapping;

use crate::lab::Info;

/// The labs of the course not implemented yet, in the order of the slides.
pub const PLANNED: [Info; 4] = [
    Info {
        name: "environment_mapping",
        title: "Sphere and cube environment maps",
        slides: "Environment Mapping … Cube mapping en pratique",
    },
    Info {
        name: "dynamic_reflections",
        title: "Dynamic reflections through framebuffer objects",
        slides: "Réflexions dynamiques … FBO",
    },
    Info {
        name: "refraction",
        title: "Refraction through one and two interfaces",
        slides: "Réfraction, Réfractions multiples",
    },
    Info {
        name: "glossy_reflections",
        title: "Glossy reflections from prefiltered environment maps",
        slides: "Réflexions / réfractions glossy",
    },
];

/// Runs `f`, turning a panic into a [`crate::grading::Failure`]: `todo!()` becomes
/// "not implemented", any other panic keeps its message and location. Safe to
/// call from many threads: the panic hook is installed once and records per thread.
pub fn catch<T>(f: impl FnOnce() -> T) -> Result<T, crate::grading::Failure> {
    use std::cell::{Cell, RefCell};
    thread_local! {
        static CATCHING: Cell<bool> = const { Cell::new(false) };
        static LAST: RefCell<String> = const { RefCell::new(String::new()) };
    }
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !CATCHING.get() {
                return default(info);
            }
            let msg = info
                .payload()
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| info.payload().downcast_ref::<String>().cloned())
                .unwrap_or_default();
            let at = info
                .location()
                .map(|l| format!(" (at {}:{})", l.file(), l.line()))
                .unwrap_or_default();
            LAST.set(format!("{msg}{at}"));
        }));
    });
    let was = CATCHING.replace(true);
    let out = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    CATCHING.set(was);
    out.map_err(|_| {
        let msg = LAST.take();
        match msg.strip_prefix("not yet implemented") {
            Some(rest) => {
                crate::grading::Failure::NotImplemented(rest.trim_start_matches(": ").to_string())
            }
            None => crate::grading::Failure::Panic(msg),
        }
    })
}

/// The cores to use for work over whole maps.
pub fn threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Runs `f` on each item on `threads` threads, items taken in turn from a shared
/// queue; each call is [`catch`]ed, and the first failure is returned.
pub fn parallel<I>(
    items: I,
    threads: usize,
    f: impl Fn(I::Item) + Sync,
) -> Result<(), crate::grading::Failure>
where
    I: Iterator + Send,
    I::Item: Send,
{
    let queue = std::sync::Mutex::new(items);
    let failures: Vec<_> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..threads.max(1))
            .map(|_| {
                s.spawn(|| loop {
                    let next = queue.lock().unwrap_or_else(|e| e.into_inner()).next();
                    let item = next?;
                    if let Err(e) = catch(|| f(item)) {
                        return Some(e);
                    }
                })
            })
            .collect();
        workers
            .into_iter()
            .filter_map(|t| t.join().ok().flatten())
            .collect()
    });
    failures.into_iter().next().map_or(Ok(()), Err)
}
