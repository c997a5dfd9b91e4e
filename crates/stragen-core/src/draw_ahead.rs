//! Motor Babbling drawn on a second core, ahead of the training that reads
//! its rows (docs/design.md, "Motor Babbling drawn ahead").
//!
//! A draw depends on the sampler and its generator only, never on the
//! network: the rows of a run are known before the network has seen any of
//! them. So while this thread trains, a second one draws the rows to come
//! and hands them over through a ring, in draw order: the same rows, so the
//! same map, bit for bit, and the sampler and the generator end where the
//! draws one by one leave them. On the two-link arm a draw is about 45 % of
//! a STRAGEN iteration; drawn ahead, it costs the training nothing while the
//! second core keeps up.
//!
//! Rows pass [`BLOCK`] at a time (one shared counter written a block, not a
//! row), in a ring of [`RING`] rows; each side waits by spinning a little,
//! then yielding its core. The training can hand the drawing thread jobs
//! too (STRAGEN's history records, from a copy of the network): they are
//! done in the order handed, on whichever thread has the time.

use crate::error::Result;
use crate::sampling::{MotorBabbling, Rng};
use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard};

/// Rows the drawing thread may be ahead of the training.
const RING: usize = 4096;
/// Rows published at once.
const BLOCK: usize = 64;

/// The `side` of a run that hands no job (pruning, the tests).
pub(crate) fn no_jobs(_: usize, _: &()) {}

/// A counter in a cache line of its own, so that the two threads' counters
/// do not share one.
#[repr(align(128))]
struct Padded(AtomicUsize);

/// What passes between the two threads: the rows, and the jobs the
/// training hands to the drawing thread.
pub(crate) struct Ring<J> {
    slots: Box<[AtomicU32]>,
    /// Rows written (a multiple of [`BLOCK`], or all of them).
    written: Padded,
    /// Rows read (the same).
    read: Padded,
    /// Jobs handed over and not yet done, in the order given, and their
    /// number.
    jobs: Mutex<VecDeque<(usize, J)>>,
    pending: AtomicUsize,
    /// Set by the training when it ends or stops early: the drawing thread
    /// does the jobs left and ends.
    stop: AtomicBool,
    /// Set by the drawing thread as it ends, its rows written or not.
    ended: AtomicBool,
}

impl<J> Ring<J> {
    /// Does every job handed over so far, in order, with `side`.
    fn do_jobs<S: FnMut(usize, &J)>(&self, side: &Mutex<S>) {
        while self.pending.load(Ordering::Acquire) > 0 {
            let job = lock(&self.jobs).pop_front();
            if let Some((at, job)) = job {
                (*lock(side))(at, &job);
            }
            self.pending.fetch_sub(1, Ordering::Release);
        }
    }
}

/// A lock that a panic on the other thread did not leave unusable (the
/// panic itself is raised when that thread is joined).
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Waits a little: spins at first, then gives the core away.
fn pause(spins: &mut u32) {
    if *spins < 64 {
        *spins += 1;
        std::hint::spin_loop();
    } else {
        std::thread::yield_now();
    }
}

/// The rows the training reads, one by one, and where it hands its jobs.
pub(crate) enum Draws<'a, F, J, S> {
    /// Drawn here, at each call; jobs done at once.
    Here {
        mb: &'a mut MotorBabbling,
        rng: &'a mut Rng,
        eta_of: F,
        side: S,
    },
    /// Drawn on the second thread, which does the jobs too.
    Ahead {
        ring: &'a Ring<J>,
        side: &'a Mutex<S>,
        /// Rows taken so far, and rows known to be written.
        taken: usize,
        seen: usize,
    },
}

impl<F, J, S> Draws<'_, F, J, S>
where
    F: FnMut(usize, &mut [f64]),
    J: Clone,
    S: FnMut(usize, &J),
{
    /// The next row; `None` only when the drawing thread ended without
    /// writing it (it panicked, and the panic is raised when it is joined).
    #[inline]
    pub(crate) fn next(&mut self) -> Option<usize> {
        match self {
            Draws::Here {
                mb, rng, eta_of, ..
            } => Some(mb.next_reading(rng, eta_of)),
            Draws::Ahead {
                ring, taken, seen, ..
            } => {
                let mut spins = 0;
                while *taken == *seen {
                    *seen = ring.written.0.load(Ordering::Acquire);
                    if *taken < *seen {
                        break;
                    }
                    if ring.ended.load(Ordering::Acquire) {
                        // Every row written before the end is visible now.
                        *seen = ring.written.0.load(Ordering::Acquire);
                        if *taken == *seen {
                            return None;
                        }
                        break;
                    }
                    pause(&mut spins);
                }
                let row = ring.slots[*taken % RING].load(Ordering::Relaxed) as usize;
                *taken += 1;
                if taken.is_multiple_of(BLOCK) {
                    ring.read.0.store(*taken, Ordering::Release);
                }
                Some(row)
            }
        }
    }

    /// Has `side(at, job)` done, after every job handed over before: here
    /// at once. Drawing ahead, on the drawing thread from a clone of `job`
    /// when `may_copy` and that thread has time to spare (half a ring of
    /// rows drawn and not yet read), else here once the jobs before it are
    /// done: the two threads share the jobs as their loads allow, in order.
    /// `may_copy` is false for a job too large to clone for what it saves.
    pub(crate) fn hand(&mut self, at: usize, job: &J, may_copy: bool) {
        match self {
            Draws::Here { side, .. } => side(at, job),
            Draws::Ahead {
                ring, side, taken, ..
            } => {
                let ahead = ring.written.0.load(Ordering::Acquire) - *taken;
                if may_copy && ahead >= RING / 2 {
                    lock(&ring.jobs).push_back((at, job.clone()));
                    ring.pending.fetch_add(1, Ordering::Release);
                    return;
                }
                let mut spins = 0;
                while ring.pending.load(Ordering::Acquire) > 0 {
                    if ring.ended.load(Ordering::Acquire) {
                        return;
                    }
                    pause(&mut spins);
                }
                (*lock(side))(at, job);
            }
        }
    }
}

/// Runs `train` over the `t` rows `mb` draws next with `rng` (`eta_of` as
/// [`MotorBabbling::next_reading`] reads coordinates in place): `train`
/// takes them from its [`Draws`] in draw order, at most `t` of them, and
/// hands it jobs for `side`, done in the order handed. Drawing ahead, the
/// drawing thread does the jobs between blocks of draws and, once the
/// draws are done, until `train` returns; every job is done when this
/// returns.
///
/// When `train` returns early (an error: an interruption, a diverged
/// network), the draws stop soon after and `mb` and `rng` are left a few
/// thousand draws past the rows read; a run that fails is dropped (the
/// model keeps its state from before the call), so nothing reads them.
pub(crate) fn with_draws<F, J, S, R>(
    mb: &mut MotorBabbling,
    rng: &mut Rng,
    t: usize,
    mut eta_of: F,
    side: S,
    train: impl FnOnce(&mut Draws<'_, F, J, S>) -> Result<R>,
) -> Result<R>
where
    F: FnMut(usize, &mut [f64]) + Send,
    J: Clone + Send,
    S: FnMut(usize, &J) + Send,
{
    if !crate::second_core::allowed(t) {
        return train(&mut Draws::Here {
            mb,
            rng,
            eta_of,
            side,
        });
    }
    let ring = Ring {
        slots: (0..RING).map(|_| AtomicU32::new(0)).collect(),
        written: Padded(AtomicUsize::new(0)),
        read: Padded(AtomicUsize::new(0)),
        jobs: Mutex::new(VecDeque::new()),
        pending: AtomicUsize::new(0),
        stop: AtomicBool::new(false),
        ended: AtomicBool::new(false),
    };
    let side = Mutex::new(side);
    std::thread::scope(|s| {
        let drawing = s.spawn(|| {
            /// Marks the drawing's end however it ends (a panic included),
            /// so that the training never waits for rows that will not come.
            struct Ended<'r>(&'r AtomicBool);
            impl Drop for Ended<'_> {
                fn drop(&mut self) {
                    self.0.store(true, Ordering::Release);
                }
            }
            let _ended = Ended(&ring.ended);
            let mut read = 0;
            for i in 0..t {
                let mut spins = 0;
                while i - read >= RING && !ring.stop.load(Ordering::Relaxed) {
                    ring.do_jobs(&side);
                    read = ring.read.0.load(Ordering::Acquire);
                    pause(&mut spins);
                }
                if ring.stop.load(Ordering::Relaxed) {
                    // The training stopped early: no more rows.
                    break;
                }
                // Pool rows are u32 (`MotorBabbling::add_rows`).
                let row = mb.next_reading(rng, &mut eta_of) as u32;
                ring.slots[i % RING].store(row, Ordering::Relaxed);
                if (i + 1).is_multiple_of(BLOCK) || i + 1 == t {
                    ring.written.0.store(i + 1, Ordering::Release);
                    ring.do_jobs(&side);
                }
            }
            // The draws are done (or stopped); the jobs go on until the
            // training ends.
            let mut spins = 0;
            loop {
                let stopped = ring.stop.load(Ordering::Acquire);
                ring.do_jobs(&side);
                if stopped {
                    return;
                }
                pause(&mut spins);
            }
        });
        let out = train(&mut Draws::Ahead {
            ring: &ring,
            side: &side,
            taken: 0,
            seen: 0,
        });
        ring.stop.store(true, Ordering::Release);
        if let Err(panic) = drawing.join() {
            std::panic::resume_unwind(panic);
        }
        out
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::StragenError;
    use crate::sampling::{rng, unit};
    use crate::second_core::force;

    fn coords(n: usize, k: usize, seed: u64) -> Vec<f64> {
        let mut r = rng(seed);
        (0..n * k).map(|_| unit(&mut r)).collect()
    }

    /// The rows a sampler draws one by one, and the sampler and generator
    /// after them.
    fn one_by_one(mb: &MotorBabbling, r: &Rng, t: usize) -> (Vec<usize>, MotorBabbling, Rng) {
        let (mut mb, mut r) = (mb.clone(), r.clone());
        let rows = (0..t).map(|_| mb.next(&mut r)).collect();
        (rows, mb, r)
    }

    /// Ahead or not, `with_draws` hands over the rows the sampler draws one
    /// by one, in order, across the ring's wrap and partial blocks, and
    /// leaves the sampler and the generator where those draws leave them:
    /// the draws after it agree too.
    #[test]
    fn drawn_ahead_the_rows_are_the_rows_drawn_one_by_one() {
        for (n, k, q) in [(500, 2, 100), (300, 3, 7), (200, 1, 5), (60, 5, 3)] {
            let start = MotorBabbling::new(coords(n, k, 1), k, q);
            let r0 = rng(2);
            for t in [
                1,
                BLOCK - 1,
                BLOCK,
                BLOCK + 1,
                RING,
                RING + 1,
                3 * RING + 17,
            ] {
                let (want, mut after, mut r_after) = one_by_one(&start, &r0, t);
                let next: Vec<usize> = (0..50).map(|_| after.next(&mut r_after)).collect();
                for on in [true, false] {
                    force(Some(on));
                    let (mut mb, mut r) = (start.clone(), r0.clone());
                    let got = with_draws(
                        &mut mb,
                        &mut r,
                        t,
                        |_, _| {},
                        no_jobs,
                        |d| Ok((0..t).map(|_| d.next().unwrap()).collect::<Vec<_>>()),
                    )
                    .unwrap();
                    assert_eq!(got, want, "n {n} k {k} q {q} t {t} ahead {on}");
                    let then: Vec<usize> = (0..50).map(|_| mb.next(&mut r)).collect();
                    assert_eq!(then, next, "after: n {n} k {k} t {t} ahead {on}");
                }
            }
        }
        force(None);
    }

    /// A sampler that reads its coordinates in place reads them on the
    /// drawing thread: the same rows.
    #[test]
    fn an_in_place_sampler_draws_the_same_rows_ahead() {
        let (n, k, q, t) = (400, 2, 100, 2 * RING + 5);
        let eta = coords(n, k, 5);
        let read = |row: usize, out: &mut [f64]| out.copy_from_slice(&eta[row * k..row * k + k]);
        let mut held = MotorBabbling::new(eta.clone(), k, q);
        let mut r = rng(6);
        let want: Vec<usize> = (0..t).map(|_| held.next(&mut r)).collect();
        force(Some(true));
        let (mut mb, mut r) = (MotorBabbling::in_place(n, k, q), rng(6));
        let got = with_draws(&mut mb, &mut r, t, read, no_jobs, |d| {
            Ok((0..t).map(|_| d.next().unwrap()).collect::<Vec<_>>())
        })
        .unwrap();
        force(None);
        assert_eq!(got, want);
    }

    /// A training that stops early gets its error back at once, and the
    /// drawing thread stops instead of drawing the rest of a long run (it
    /// would wait for room in the ring for ever: the test would not end).
    #[test]
    fn a_training_that_stops_early_stops_the_drawing() {
        force(Some(true));
        let mut mb = MotorBabbling::new(coords(300, 2, 7), 2, 100);
        let mut r = rng(8);
        let out: Result<()> = with_draws(
            &mut mb,
            &mut r,
            usize::MAX,
            |_, _| {},
            no_jobs,
            |d| {
                for _ in 0..100 {
                    d.next().unwrap();
                }
                // Long enough for the drawing to fill the ring (about a
                // millisecond) and wait for room: the stop reaches it there.
                std::thread::sleep(std::time::Duration::from_millis(50));
                Err(StragenError::Interrupted)
            },
        );
        force(None);
        assert_eq!(out, Err(StragenError::Interrupted));
    }

    /// A panic on the drawing thread reaches the caller as the panic it is,
    /// and the training, left without rows, is not left waiting.
    #[test]
    fn a_panic_while_drawing_is_raised_to_the_caller() {
        let (n, k) = (300, 2);
        let eta = coords(n, k, 9);
        let calls = std::sync::atomic::AtomicUsize::new(0);
        let read = |row: usize, out: &mut [f64]| {
            assert!(
                calls.fetch_add(1, Ordering::Relaxed) < 5000,
                "drawing failed"
            );
            out.copy_from_slice(&eta[row * k..row * k + k]);
        };
        force(Some(true));
        let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let (mut mb, mut r) = (MotorBabbling::in_place(n, k, 100), rng(1));
            with_draws(&mut mb, &mut r, 10_000, read, no_jobs, |d| {
                let mut taken = 0;
                while d.next().is_some() {
                    taken += 1;
                }
                Ok(taken)
            })
        }));
        force(None);
        let panic = caught.unwrap_err();
        assert_eq!(panic.downcast_ref::<&str>(), Some(&"drawing failed"));
    }

    /// Jobs are done in the order handed, cloned to the drawing thread or
    /// done on the training's (after the ones before them), and the last
    /// ones, handed as the last rows are read, are done before the call
    /// returns.
    #[test]
    fn every_job_is_done_in_the_order_handed() {
        let t = 3 * RING + 17;
        let handed: Vec<(usize, Vec<usize>)> = (0..t)
            .filter(|i| i % 97 == 0 || *i + 3 >= t)
            .map(|i| (i, vec![i; 1 + i % 3]))
            .collect();
        for on in [true, false] {
            force(Some(on));
            let mut done = Vec::new();
            let side = |at: usize, job: &Vec<usize>| done.push((at, job.clone()));
            let mut mb = MotorBabbling::new(coords(300, 2, 3), 2, 100);
            let mut r = rng(4);
            with_draws(
                &mut mb,
                &mut r,
                t,
                |_, _| {},
                side,
                |d| {
                    for i in 0..t {
                        d.next().unwrap();
                        if let Some((at, job)) = handed.iter().find(|(at, _)| *at == i) {
                            d.hand(*at, job, at % 2 == 0);
                        }
                    }
                    Ok(())
                },
            )
            .unwrap();
            assert_eq!(done, handed, "ahead {on}");
        }
        force(None);
    }
}
