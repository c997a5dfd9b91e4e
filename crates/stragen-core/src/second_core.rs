//! Whether a training run may put work on a second thread: STRAGEN's Motor
//! Babbling drawn ahead (`draw_ahead.rs`) and the history's records taken
//! aside (`records_aside.rs`) both ask here. Either gives the same results
//! as the work done one by one (docs/design.md, "Determinism").

/// Runs shorter than this keep their work on the training thread: a
/// thread's start (tens of microseconds) would cost more than it takes over.
const FROM_ITERATIONS: usize = 4096;

/// The largest map whose history records are taken from a copy on a second
/// thread: the copy of a larger one would cost the training more than the
/// record it takes off it.
pub(crate) const RECORD_COPY_MAX_NODES: usize = 16_384;

#[cfg(test)]
thread_local! {
    /// Tests: `Some(on)` decides whether runs of this thread use a second
    /// one, whatever their length and the number of threads.
    static FORCE: std::cell::Cell<Option<bool>> = const { std::cell::Cell::new(None) };
}

/// Tests: runs of this thread use a second thread (`Some(true)`), keep
/// their work on it (`Some(false)`), or do as they would (`None`).
#[cfg(test)]
pub(crate) fn force(on: Option<bool>) {
    FORCE.set(on);
}

/// Whether a run of `t` iterations uses a second thread: when it is long
/// enough to pay for the thread, and the thread count allows two.
pub(crate) fn allowed(t: usize) -> bool {
    #[cfg(test)]
    if let Some(on) = FORCE.get() {
        return on;
    }
    t >= FROM_ITERATIONS && threads() >= 2
}

/// The threads the library's parallel work uses, as rayon counts them
/// (`RAYON_NUM_THREADS` when set, which a Dask worker sets to 1, else the
/// CPUs this process may use), read without starting rayon's pool: a
/// training starts no pool.
fn threads() -> usize {
    std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
        .filter(|&n| n > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}
