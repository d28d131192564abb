//! A progress bar on standard error, drawn only when it is a terminal (CI logs and
//! the grader's pipes stay clean). Safe to advance from many threads.

use std::io::{IsTerminal, Write};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

pub struct Progress {
    what: String,
    total: AtomicUsize,
    done: AtomicUsize,
    /// The last percentage drawn, so that a million small steps draw a hundred times.
    drawn: Mutex<Option<usize>>,
    tty: bool,
    start: Instant,
}

impl Progress {
    pub fn new(what: &str, total: usize) -> Self {
        Self {
            what: what.to_string(),
            total: AtomicUsize::new(total.max(1)),
            done: AtomicUsize::new(0),
            drawn: Mutex::new(None),
            tty: std::io::stderr().is_terminal(),
            start: Instant::now(),
        }
    }

    /// Counts `n` more steps done; `label` says what the last one was.
    pub fn advance(&self, n: usize, label: &str) {
        let done = self.done.fetch_add(n, Ordering::Relaxed) + n;
        if !self.tty {
            return;
        }
        let total = self.total.load(Ordering::Relaxed);
        let percent = (done * 100 / total).min(100);
        let mut drawn = self.drawn.lock().unwrap_or_else(|e| e.into_inner());
        if *drawn == Some(percent) && done < total {
            return;
        }
        *drawn = Some(percent);
        let bar = "#".repeat(percent / 5);
        eprint!(
            "\r  {:<9} [{bar:<20}] {percent:>3}% {:>6.1} s {label:<28}",
            self.what,
            self.start.elapsed().as_secs_f64()
        );
        let _ = std::io::stderr().flush();
    }

    /// The steps counted so far.
    pub fn done(&self) -> usize {
        self.done.load(Ordering::Relaxed)
    }

    /// The number of steps, once it is known (a bake knows it after rasterising).
    pub fn set_total(&self, total: usize) {
        self.total.store(total.max(1), Ordering::Relaxed);
    }

    pub fn finish(&self) {
        if self.tty {
            eprintln!();
        }
    }
}
