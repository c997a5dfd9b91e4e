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

use crate::error::Result;
use crate::graph::Network;
use crate::metrics::Record;
use crate::second_core::RECORD_COPY_MAX_NODES;
use std::sync::mpsc::{sync_channel, SyncSender};
use std::thread::ScopedJoinHandle;

/// Copies handed over and not yet recorded, at most: a run recording
/// faster than the second thread keeps up waits instead of piling copies.
const QUEUE: usize = 4;

/// What the recording thread gives back: the recorder and its records.
type Done<F> = (F, Vec<Record>);

/// Where the records of a run are taken.
pub(crate) enum Records<'scope, F: Send> {
    /// On the training thread, by `record`.
    Here { record: F, out: Vec<Record> },
    /// On a second thread, from copies sent down the channel.
    Aside {
        to: SyncSender<(usize, Network)>,
        taking: ScopedJoinHandle<'scope, Done<F>>,
    },
    /// A moment's placeholder while one becomes the other.
    Moving,
}

impl<'scope, F: FnMut(&Network) -> (f64, f64) + Send> Records<'scope, F> {
    /// Records `net` at iteration `at`.
    pub(crate) fn take(&mut self, at: usize, net: &Network) {
        if let Records::Aside { to, .. } = self {
            if net.n_nodes() <= RECORD_COPY_MAX_NODES {
                // A send fails only once the recording thread has ended,
                // by a panic, which `take_back` raises as it joins it.
                let _ = to.send((at, net.clone()));
                return;
            }
            let (record, out) = self.take_back();
            *self = Records::Here { record, out };
        }
        if let Records::Here { record, out } = self {
            out.push(Record::of(at, net, record(net)));
        }
    }

    /// The recorder and the records so far; the second thread, if any, is
    /// ended and joined.
    fn take_back(&mut self) -> Done<F> {
        match std::mem::replace(self, Records::Moving) {
            Records::Here { record, out } => (record, out),
            Records::Aside { to, taking } => {
                drop(to);
                taking
                    .join()
                    .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
            }
            Records::Moving => unreachable!("records are never left moving"),
        }
    }
}

/// Runs `train`, which hands its records to [`Records::take`]; returns what
/// `train` returns and every record, in order. `record` takes one record;
/// on a run of `t` iterations that may use a second thread
/// (`second_core::allowed`) it runs there.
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
        };
        let r = train(&mut records)?;
        return Ok((r, records.take_back().1));
    }
    std::thread::scope(|s| {
        let (to, from) = sync_channel::<(usize, Network)>(QUEUE);
        let mut record = record;
        let taking = s.spawn(move || {
            let mut out = Vec::new();
            for (at, net) in from {
                out.push(Record::of(at, &net, record(&net)));
            }
            (record, out)
        });
        let mut records = Records::Aside { to, taking };
        // On an error the records are dropped with the run, but the
        // recording thread is still joined (its queue is short).
        let r = train(&mut records);
        let out = records.take_back().1;
        Ok((r?, out))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::StragenError;
    use crate::second_core::force;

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
