//! The history's records taken on a second core while the training goes on
//! (docs/design.md, "History records aside"): the signal models' (GNG, GWR
//! and the chapter 3 models) part of what `draw_ahead.rs` does for STRAGEN.
//!
//! A record reads the network as it stands at its iteration, and the
//! training reads nothing a record writes. So the training hands a copy of
//! the network to a second thread, which takes the records in the order
//! handed, through the same caches: the same numbers as one by one. A map
//! too large to copy cheaply is recorded on the training thread, once the
//! records handed before it are done; from then on the run records there.
//!
//! The run's last record is what the run waits for. When the second
//! thread has taken every record handed to it, the training takes the
//! recorder back and records the last one itself, with no copy, while that
//! thread wakes to end: handed over, the last record waited for the
//! sleeping thread to wake (some 60 microseconds on a virtual machine) and
//! then to end.

use crate::error::Result;
use crate::graph::Network;
use crate::metrics::Record;
use crate::second_core::RECORD_COPY_MAX_NODES;
use std::sync::mpsc::{sync_channel, SyncSender};
use std::sync::Mutex;
use std::thread::ScopedJoinHandle;

/// Copies handed over and not yet recorded, at most: a run recording
/// faster than the second thread keeps up waits instead of piling copies.
const QUEUE: usize = 4;

/// What the recording thread holds while it records, and leaves where the
/// training can take it back: the recorder, its records, and how many of
/// the copies handed over it has recorded.
pub(crate) struct Desk<F> {
    record: Option<F>,
    out: Vec<Record>,
    done: usize,
}

/// Where the records of a run are taken.
pub(crate) enum Records<'scope, F: Send> {
    /// On the training thread, by `record`; `leaving`, the second thread
    /// the recorder was taken back from, joined at the end.
    Here {
        record: F,
        out: Vec<Record>,
        leaving: Option<ScopedJoinHandle<'scope, ()>>,
    },
    /// On a second thread, from copies sent down the channel; `sent`
    /// copies so far.
    Aside {
        to: SyncSender<(usize, Network)>,
        taking: ScopedJoinHandle<'scope, ()>,
        desk: &'scope Mutex<Desk<F>>,
        sent: usize,
    },
    /// A moment's placeholder while one becomes the other.
    Moving,
}

impl<'scope, F: FnMut(&Network) -> (f64, f64) + Send> Records<'scope, F> {
    /// Records `net` at iteration `at`.
    pub(crate) fn take(&mut self, at: usize, net: &Network) {
        if let Records::Aside { to, sent, .. } = self {
            if net.n_nodes() <= RECORD_COPY_MAX_NODES {
                // A send fails only once the recording thread has ended,
                // by a panic, which `take_back` raises as it joins it.
                let _ = to.send((at, net.clone()));
                *sent += 1;
                return;
            }
            self.record_here_from_now(true);
        }
        self.record_here(at, net);
    }

    /// Records `net` at iteration `at`, the run's last record: on this
    /// thread if the second one has recorded every copy handed to it.
    pub(crate) fn take_last(&mut self, at: usize, net: &Network) {
        if let Records::Aside { desk, sent, .. } = self {
            // A poisoned desk (a panic while recording) is left to
            // `take_back`, which raises the panic.
            let idle = desk.lock().is_ok_and(|d| d.done == *sent);
            if !idle {
                return self.take(at, net);
            }
            // Nothing is queued, so the thread never looks at the desk
            // again: it ends once it wakes to the closed channel, joined
            // at the end.
            self.record_here_from_now(false);
        }
        self.record_here(at, net);
    }

    fn record_here(&mut self, at: usize, net: &Network) {
        if let Records::Here { record, out, .. } = self {
            out.push(Record::of(at, net, record(net)));
        }
    }

    /// The recorder and every record so far, the second thread, if any,
    /// ended: joined now if `join_now`, else handed back to be joined
    /// later (it must have nothing left to record).
    fn take_back(&mut self, join_now: bool) -> Taken<'scope, F> {
        let (record, out, leaving) = match std::mem::replace(self, Records::Moving) {
            Records::Here {
                record,
                out,
                leaving,
            } => (record, out, leaving),
            Records::Aside {
                to, taking, desk, ..
            } => {
                drop(to);
                let leaving = if join_now {
                    // Before the desk is read: it may still be recording.
                    join(taking);
                    None
                } else {
                    Some(taking)
                };
                let (record, out) = desk_contents(desk);
                (record, out, leaving)
            }
            Records::Moving => unreachable!("records are never left moving"),
        };
        let leaving = match leaving {
            Some(thread) if join_now => {
                join(thread);
                None
            }
            other => other,
        };
        (record, out, leaving)
    }

    /// The run recording on this thread from now on ([`Records::take_back`]).
    fn record_here_from_now(&mut self, join_now: bool) {
        let (record, out, leaving) = self.take_back(join_now);
        *self = Records::Here {
            record,
            out,
            leaving,
        };
    }

    /// Every record, in order; the second thread, if any, joined.
    fn into_records(mut self) -> Vec<Record> {
        self.take_back(true).1
    }
}

/// What [`Records::take_back`] gives back: the recorder, the records, and
/// the recording thread if it is still to be joined.
type Taken<'scope, F> = (F, Vec<Record>, Option<ScopedJoinHandle<'scope, ()>>);

/// Joins the recording thread, raising its panic if it had one.
fn join(thread: ScopedJoinHandle<'_, ()>) {
    thread
        .join()
        .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
}

/// The recorder and the records on the desk, once the recording thread
/// is done with it (ended, or idle with nothing queued).
fn desk_contents<F>(desk: &Mutex<Desk<F>>) -> (F, Vec<Record>) {
    // Poisoned only by a panic while recording, raised by the join before.
    let mut d = desk.lock().unwrap_or_else(|p| p.into_inner());
    let record = d.record.take().expect("the recorder is on the desk");
    (record, std::mem::take(&mut d.out))
}

/// Runs `train`, which hands its records to [`Records::take`] (the last to
/// [`Records::take_last`]); returns what `train` returns and every record,
/// in order. `record` takes one record; on a run of `t` iterations that
/// may use a second thread (`second_core::allowed`) it runs there.
pub(crate) fn with_records<F, R>(
    t: usize,
    record: F,
    train: impl FnOnce(&mut Records<'_, F>) -> Result<R>,
) -> Result<(R, Vec<Record>)>
where
    F: FnMut(&Network) -> (f64, f64) + Send,
{
    if !crate::second_core::allowed(t) {
        let mut records = Records::Here {
            record,
            out: Vec::new(),
            leaving: None,
        };
        let r = train(&mut records)?;
        return Ok((r, records.into_records()));
    }
    let desk = Mutex::new(Desk {
        record: Some(record),
        out: Vec::new(),
        done: 0,
    });
    std::thread::scope(|s| {
        let (to, from) = sync_channel::<(usize, Network)>(QUEUE);
        let desk = &desk;
        let taking = s.spawn(move || {
            for (at, net) in from {
                let mut d = desk.lock().unwrap_or_else(|p| p.into_inner());
                let Desk { record, out, done } = &mut *d;
                if let Some(record) = record {
                    out.push(Record::of(at, &net, record(&net)));
                }
                *done += 1;
            }
        });
        let mut records = Records::Aside {
            to,
            taking,
            desk,
            sent: 0,
        };
        // On an error the records are dropped with the run, but the
        // recording thread is still joined (its queue is short).
        let r = train(&mut records);
        let out = records.into_records();
        Ok((r?, out))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::StragenError;
    use crate::second_core::force;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;

    /// A network of `n` nodes on a line.
    fn line(n: usize) -> Network {
        let mut net = Network::new(1, vec![0]);
        for i in 0..n {
            net.add_node(&[i as f64], None);
        }
        net
    }

    /// A recorder whose numbers depend on every record before: the order
    /// is part of what it checks.
    fn chained() -> impl FnMut(&Network) -> (f64, f64) + Send {
        let mut seen = 0.0;
        move |net: &Network| {
            seen = seen * 0.5 + net.n_nodes() as f64;
            (seen, net.weights(net.n_nodes() - 1)[0])
        }
    }

    fn run(aside: bool, sizes: &[usize]) -> Vec<Record> {
        force(Some(aside));
        let (_, out) = with_records(0, chained(), |records| {
            for (at, &n) in sizes.iter().enumerate() {
                records.take(at, &line(n));
            }
            Ok(())
        })
        .unwrap();
        force(None);
        out
    }

    /// Aside and here give the same records in the same order, across the
    /// switch to the training thread for a map too large to copy.
    #[test]
    fn records_aside_are_the_records_one_by_one() {
        let big = RECORD_COPY_MAX_NODES + 1;
        for sizes in [
            vec![3, 5, 8, 13, 21, 34, 55, 89],
            vec![3, 5, big, 8, big, 13],
        ] {
            let here = run(false, &sizes);
            assert_eq!(here.len(), sizes.len());
            let bits = |r: &[Record]| {
                r.iter()
                    .map(|r| {
                        let (x, y) = (r.error.to_bits(), r.winner_error.to_bits());
                        (r.iteration, r.nodes, r.edges, x, y)
                    })
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&run(true, &sizes)), bits(&here), "{sizes:?}");
        }
    }

    /// A recorder that also notes the thread of each record, and waits for
    /// `go` before its first one.
    fn noting(
        go: Arc<AtomicBool>,
        threads: Arc<Mutex<Vec<std::thread::ThreadId>>>,
    ) -> impl FnMut(&Network) -> (f64, f64) + Send {
        let mut inner = chained();
        move |net: &Network| {
            while !go.load(Ordering::Acquire) {
                std::thread::yield_now();
            }
            threads.lock().unwrap().push(std::thread::current().id());
            inner(net)
        }
    }

    /// Waits until the second thread has recorded every copy handed to it.
    fn wait_idle<F: Send>(records: &Records<'_, F>) {
        if let Records::Aside { desk, sent, .. } = records {
            while desk.lock().unwrap().done != *sent {
                std::thread::yield_now();
            }
        }
    }

    /// The last record: on the training thread once the second is idle,
    /// handed over behind a busy one; the same records either way.
    #[test]
    fn the_last_record_is_taken_here_when_the_second_thread_is_idle() {
        let sizes = [3, 5, 8, 13];
        let here = run(false, &sizes);
        for idle in [true, false] {
            let go = Arc::new(AtomicBool::new(idle));
            let threads = Arc::new(Mutex::new(Vec::new()));
            force(Some(true));
            let (_, out) = with_records(0, noting(go.clone(), threads.clone()), |records| {
                for (at, &n) in sizes[..3].iter().enumerate() {
                    records.take(at, &line(n));
                }
                if idle {
                    wait_idle(records);
                }
                records.take_last(3, &line(sizes[3]));
                // A busy thread is held in its first record until now.
                go.store(true, Ordering::Release);
                Ok(())
            })
            .unwrap();
            force(None);
            let key = |r: &[Record]| {
                r.iter()
                    .map(|r| {
                        (
                            r.iteration,
                            r.nodes,
                            r.error.to_bits(),
                            r.winner_error.to_bits(),
                        )
                    })
                    .collect::<Vec<_>>()
            };
            assert_eq!(key(&out), key(&here), "idle {idle}");
            let threads = threads.lock().unwrap();
            let me = std::thread::current().id();
            assert!(threads[..3].iter().all(|&t| t != me), "idle {idle}");
            assert_eq!(threads[3] == me, idle, "idle {idle}");
        }
    }

    /// A training that fails returns its error, the second thread joined.
    #[test]
    fn a_failed_training_ends_the_recording() {
        force(Some(true));
        let r = with_records(0, chained(), |records| {
            records.take(0, &line(2));
            Err::<(), _>(StragenError::Interrupted)
        });
        force(None);
        assert!(matches!(r, Err(StragenError::Interrupted)));
    }

    /// A panic while recording reaches the caller.
    #[test]
    #[should_panic(expected = "recorder broke")]
    fn a_panic_while_recording_is_raised() {
        force(Some(true));
        let _ = with_records(
            0,
            |_: &Network| -> (f64, f64) { panic!("recorder broke") },
            |records| {
                for at in 0..20 {
                    records.take(at, &line(2));
                }
                Ok(())
            },
        );
    }
}
