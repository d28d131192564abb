//! Work over whole maps on every core: a shared queue of items, each call caught
//! as the grader catches a task's panic.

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
                    if let Err(e) = crate::grading::catch(|| f(item)) {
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
