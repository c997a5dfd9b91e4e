//! Long work in chunks: a progress callback between chunks, which can stop
//! the work (Ctrl-C in the binding).

use crate::{Result, StragenError};

/// Iterations between two progress reports (and Ctrl-C checks).
pub const CHUNK: usize = 1000;

/// Iterations between two checks that a learner's values are still finite
/// ([`check_finite_every`]), for a map of up to [`FINITE_CHECK_NODES`]
/// nodes; a larger map is checked that many times less often.
pub const FINITE_CHECK: usize = CHUNK;

/// The map size per [`FINITE_CHECK`] iterations between two checks: a
/// check reads every node (O(N)), so its cost a signal stays below a few
/// values whatever the map's size (checked every 1000 signals, it was a
/// tenth of a 5e4-node GNG's step). The last iteration is always checked,
/// so no map is handed back holding a non-finite value; a divergence may
/// only be reported some iterations later than it began.
pub const FINITE_CHECK_NODES: usize = 1000;

/// `Err(Diverged)` when `net` holds a non-finite value; run by the learners
/// every [`FINITE_CHECK`] iterations times `1 + N / FINITE_CHECK_NODES`
/// for a map of N nodes, and after the last (`done` counts from the start
/// of training).
#[inline(always)]
pub fn check_finite_every(
    net: &crate::graph::Network,
    done: usize,
    last: bool,
    model: &str,
    hint: &str,
) -> Result<()> {
    // The cheap test inlined, the rest apart: it runs every iteration, and
    // a call to it was 1.4 % of GNG's 40 000-signal fit.
    if !last && !done.is_multiple_of(FINITE_CHECK) {
        return Ok(());
    }
    match non_finite_at(net, done, last) {
        None => Ok(()),
        Some(detail) => Err(StragenError::Diverged {
            model: model.into(),
            iteration: done,
            detail,
            hint: hint.into(),
        }),
    }
}

/// What [`check_finite_every`] finds past its cheap test: the network's
/// first non-finite value, on the iterations it checks.
#[inline(never)]
fn non_finite_at(net: &crate::graph::Network, done: usize, last: bool) -> Option<String> {
    let every = FINITE_CHECK * (1 + net.n_nodes() / FINITE_CHECK_NODES);
    if !last && !done.is_multiple_of(every) {
        return None;
    }
    net.non_finite()
}

/// Progress callback: called with (iterations done, iterations in all) every
/// [`CHUNK`] iterations; returning `false` interrupts the work.
pub type Progress<'a> = &'a mut dyn FnMut(usize, usize) -> bool;

/// Runs `total` iterations of `step` (given `0..total`) in chunks, reporting
/// `offset + done` of `grand_total` between chunks; `Err(Interrupted)` when
/// the callback says stop, and the first error a step returns.
pub fn run_chunked(
    total: usize,
    offset: usize,
    grand_total: usize,
    progress: Progress<'_>,
    mut step: impl FnMut(usize) -> Result<()>,
) -> Result<()> {
    let mut t = 0;
    while t < total {
        let end = (t + CHUNK).min(total);
        for i in t..end {
            step(i)?;
        }
        t = end;
        if !progress(offset + t, grand_total) {
            return Err(StragenError::Interrupted);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_larger_map_is_checked_less_often_and_always_at_the_end() {
        for (nodes, every) in [(2usize, FINITE_CHECK), (2500, 3 * FINITE_CHECK)] {
            let mut net = crate::graph::Network::new(1, vec![0]);
            for i in 0..nodes {
                net.add_node(&[i as f64], None);
            }
            net.add_node(&[f64::NAN], None);
            let caught = |done, last| check_finite_every(&net, done, last, "GNG", "").is_err();
            let checked: Vec<usize> = (1..=4 * every).filter(|&d| caught(d, false)).collect();
            assert_eq!(
                checked,
                [every, 2 * every, 3 * every, 4 * every],
                "{nodes} nodes"
            );
            assert!(
                caught(every + 1, true),
                "the last iteration is always checked"
            );
        }
    }

    #[test]
    fn reports_between_chunks_and_stops_when_asked() {
        let mut seen = Vec::new();
        let mut steps = 0;
        run_chunked(
            2500,
            10,
            3000,
            &mut |d, t| {
                seen.push((d, t));
                true
            },
            |_| {
                steps += 1;
                Ok(())
            },
        )
        .unwrap();
        assert_eq!(steps, 2500);
        assert_eq!(seen, vec![(1010, 3000), (2010, 3000), (2510, 3000)]);
        let mut steps = 0;
        let err = run_chunked(5000, 0, 5000, &mut |d, _| d < 2000, |_| {
            steps += 1;
            Ok(())
        });
        assert_eq!(err, Err(StragenError::Interrupted));
        assert_eq!(steps, 2000);
        let failing = run_chunked(5000, 0, 5000, &mut |_, _| true, |i| match i {
            1234 => Err(StragenError::EmptyData("stop".into())),
            _ => Ok(()),
        });
        assert_eq!(failing, Err(StragenError::EmptyData("stop".into())));
    }
}
