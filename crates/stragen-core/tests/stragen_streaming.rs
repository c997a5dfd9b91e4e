//! Streaming into STRAGEN: `partial_fit` with new states of the same layout
//! adds them to the Motor-Babbling pool (normalised with the first fit's
//! scale) and trains on; a batch given again is not added twice; data of
//! another layout are refused and change nothing.

use stragen_core::layout::{Group, Layout};
use stragen_core::models::stragen::{Stragen, StragenParams};
use stragen_core::models::{Data, Model};
use stragen_core::sampling::{rng, unit};
use stragen_core::StragenError;

fn go(_: usize, _: usize) -> bool {
    true
}

/// Weight bits, win counts, edges, origins and history: everything a run decides.
type Decided = (
    Vec<u64>,
    Vec<u64>,
    Vec<(usize, usize)>,
    Vec<Option<usize>>,
    String,
);

fn decided(m: &Stragen) -> Decided {
    let net = m.network().unwrap();
    let n = net.n_nodes();
    (
        m.nodes_raw().iter().map(|x| x.to_bits()).collect(),
        (0..n).map(|i| net.wins(i)).collect(),
        net.edge_pairs(),
        (0..n).map(|i| net.origin(i)).collect(),
        format!("{:?}", m.history()),
    )
}

/// `n` states of an arm's effector `(x, y)` uniform in the unit square moved
/// `dx` to the right, and a joint angle column.
fn square(n: usize, seed: u64, dx: f64) -> Data {
    let mut r = rng(seed);
    let raw = (0..n)
        .flat_map(|_| {
            let (x, y) = (unit(&mut r) + dx, unit(&mut r));
            [x, y, y.atan2(x)]
        })
        .collect();
    Data::new(raw, layout(3)).unwrap()
}

fn layout(dim: usize) -> Layout {
    let group = |name: &str, cols: Vec<usize>| Group {
        name: name.into(),
        cols,
    };
    Layout::new(
        dim,
        vec![
            group("effector", vec![0, 1]),
            group("angles", (2..dim).collect()),
        ],
    )
    .unwrap()
}

fn model(online: bool) -> Stragen {
    Stragen::new(StragenParams {
        online,
        p: 0.05,
        sigma_f: Some(8.0),
        // Uniform: every call below ends on a record, so split runs record
        // what one call does.
        history_every: 500,
        history_spacing: "uniform".into(),
        history_samples: 200,
        seed: 7,
        ..Default::default()
    })
    .unwrap()
}

fn fitted(data: &Data, t: usize) -> Stragen {
    let mut m = model(true);
    m.fit(data, t, &mut go).unwrap();
    m
}

/// Nodes whose effector is right of `x`.
fn right_of(m: &Stragen, x: f64) -> usize {
    m.nodes_raw().chunks(3).filter(|w| w[0] > x).count()
}

#[test]
fn streamed_states_grow_the_map_where_they_are() {
    let (here, there) = (square(2000, 1, 0.0), square(2000, 2, 3.0));
    let mut m = fitted(&here, 6000);
    let before = m.network().unwrap().n_nodes();
    assert_eq!(right_of(&m, 2.0), 0, "nothing there before streaming");
    m.partial_fit(&there, 12_000, &mut go).unwrap();
    let net = m.network().unwrap();
    net.check_invariants().unwrap();
    let far = right_of(&m, 2.9);
    assert!(far >= 50, "{far} nodes on the new states ({before} before)");
    assert!(
        net.n_nodes() - far >= before / 2,
        "the first states keep their nodes"
    );
    // Nodes inserted there come from the new states, numbered after the first.
    for i in (0..net.n_nodes()).filter(|&i| net.weights(i)[0] > 2.9) {
        if let Some(row) = net.origin(i) {
            assert!((2000..4000).contains(&row), "node {i} from row {row}");
        }
    }
    // The history measures the first states all along, one record per call end.
    let h = m.history();
    assert_eq!(h.iteration.last(), Some(&18_000));
    assert!(h.validation_error.iter().all(|e| e.is_finite()));
}

#[test]
fn batches_streamed_together_equal_their_concatenation() {
    let here = square(1500, 3, 0.0);
    let (b, c) = (square(400, 4, 2.0), square(600, 5, -2.0));
    let bc = Data::new([b.raw(), c.raw()].concat(), layout(3)).unwrap();
    let mut parts = fitted(&here, 2500);
    let mut whole = parts.clone();
    parts.partial_fit(&b, 0, &mut go).unwrap();
    parts.partial_fit(&c, 5000, &mut go).unwrap();
    whole.partial_fit(&bc, 5000, &mut go).unwrap();
    assert_eq!(decided(&parts), decided(&whole));
    assert!(
        right_of(&whole, 1.5) > 0 && right_of(&whole, -0.5) < whole.network().unwrap().n_nodes()
    );
}

#[test]
fn a_batch_given_again_is_not_added_twice() {
    let (here, there) = (square(1500, 6, 0.0), square(1500, 7, 2.0));
    let mut once = fitted(&here, 3000);
    once.partial_fit(&there, 6000, &mut go).unwrap();
    // Streamed, then trained in parts on either batch: one run over the
    // same pool, the run of one call.
    let mut again = fitted(&here, 3000);
    again.partial_fit(&there, 2000, &mut go).unwrap();
    again.partial_fit(&there, 1500, &mut go).unwrap();
    again.partial_fit(&here, 2500, &mut go).unwrap();
    assert_eq!(decided(&once), decided(&again));
}

#[test]
fn streaming_is_deterministic_at_any_thread_count() {
    let (here, there) = (square(1500, 8, 0.0), square(1500, 9, 3.0));
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut m = fitted(&here, 3000);
            m.partial_fit(&there, 6000, &mut go).unwrap();
            decided(&m)
        })
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(1));
}

#[test]
fn the_index_finds_the_winners_a_scan_finds_over_the_grown_pool() {
    // The network's grid is built on the first states; far nodes must still
    // be found exactly (the naive twin scans every node).
    let (here, there) = (square(2000, 10, 0.0), square(2000, 11, 5.0));
    let mut indexed = fitted(&here, 4000);
    let mut scanned = model(true);
    scanned.fit_brute_force(&here, 4000).unwrap();
    assert_eq!(decided(&indexed), decided(&scanned));
    indexed.partial_fit(&there, 10_000, &mut go).unwrap();
    scanned.partial_fit(&there, 10_000, &mut go).unwrap();
    assert_eq!(decided(&indexed), decided(&scanned));
    assert!(right_of(&indexed, 4.9) > 0);
}

#[test]
fn bad_batches_are_refused_and_change_nothing() {
    let here = square(1000, 12, 0.0);
    let m = fitted(&here, 2000);
    // Another layout: refused naming both layouts, the model as it was.
    let wide = Data::new(vec![0.5; 4 * 10], layout(4)).unwrap();
    let mut refused = m.clone();
    let err = refused.partial_fit(&wide, 500, &mut go).unwrap_err();
    assert!(
        matches!(&err, StragenError::Layout(msg) if msg.contains("same layout") && msg.contains("4 columns")),
        "{err:?}"
    );
    assert_eq!(decided(&refused), decided(&m));
    // ...and training goes on as if it had not been called.
    let mut untouched = m.clone();
    refused.partial_fit(&here, 1000, &mut go).unwrap();
    untouched.partial_fit(&here, 1000, &mut go).unwrap();
    assert_eq!(decided(&refused), decided(&untouched));
    // NaN rows and fewer than two rows never become data.
    assert!(Data::new(vec![0.1, f64::NAN, 0.2, 0.3, 0.4, 0.5], layout(3)).is_err());
    assert!(matches!(
        Data::new(vec![0.1, 0.2, 0.3], layout(3)),
        Err(StragenError::EmptyData(_))
    ));
    // An off-line STRAGEN streams as well: its run trains on unpruned, and
    // the map it shows, pruned again, covers the new states.
    let mut offline = model(false);
    offline.fit(&here, 2000, &mut go).unwrap();
    assert_eq!(right_of(&offline, 1.9), 0);
    offline
        .partial_fit(&square(1000, 13, 2.0), 4000, &mut go)
        .unwrap();
    assert!(right_of(&offline, 1.9) > 0);
    assert!(!offline.extras()["prune"].is_null());
}
