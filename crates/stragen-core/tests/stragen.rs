//! STRAGEN end to end on a two-link-arm cloud: invariants, pruning,
//! reproducibility, and the index against its brute-force twin.

mod common;

use common::two_link;
use stragen_core::graph::Network;
use stragen_core::models::stragen::prune::prune_offline;
use stragen_core::models::stragen::{Stragen, StragenParams};
use stragen_core::models::{Data, Model};
use stragen_core::sampling::{rng, unit, MotorBabbling};

fn fit(params: StragenParams, data: &Data, t_max: usize) -> Stragen {
    let mut m = Stragen::new(params).unwrap();
    m.fit(data, t_max, &mut |_, _| true).unwrap();
    m
}

#[test]
fn online_map_has_no_isolated_node_and_valid_edges() {
    let data = two_link(1);
    let m = fit(StragenParams::default(), &data, 20_000);
    let net = m.network().unwrap();
    net.check_invariants().unwrap();
    assert!((0..net.n_nodes()).all(|i| net.degree(i) > 0));
    assert!(net.n_nodes() > 100);
}

#[test]
fn inserted_nodes_hold_their_sample_until_they_adapt() {
    let data = two_link(2);
    // Early in training many nodes have not adapted yet.
    let m = fit(StragenParams::default(), &data, 1_500);
    let state = m.trained().unwrap();
    let norm = state.scale.forward(data.raw());
    let net = &state.network;
    let mut exact = 0;
    for i in 0..net.n_nodes() {
        if net.moves(i) == 0 {
            let row = net.origin(i).expect("STRAGEN nodes come from samples");
            assert_eq!(net.weights(i), &norm[row * 6..row * 6 + 6]);
            exact += 1;
        }
    }
    assert!(exact > 0, "some nodes never adapted");
}

#[test]
fn index_and_brute_force_give_the_same_network() {
    let data = two_link(3);
    for online in [true, false] {
        let params = StragenParams {
            online,
            ..Default::default()
        };
        let fast = fit(params.clone(), &data, 15_000);
        let mut slow = Stragen::new(params).unwrap();
        slow.fit_brute_force(&data, 15_000).unwrap();
        let (a, b) = (fast.network().unwrap(), slow.network().unwrap());
        assert!(a.uses_grid() && !b.uses_grid());
        assert_eq!(a.all_weights(), b.all_weights());
        assert_eq!(a.edge_pairs(), b.edge_pairs());
        assert_eq!(fast.history(), slow.history());
    }
}

#[test]
fn same_seed_same_network_other_seed_other_network() {
    let data = two_link(4);
    let a = fit(StragenParams::default(), &data, 10_000);
    let b = fit(StragenParams::default(), &data, 10_000);
    let c = fit(
        StragenParams {
            seed: 1,
            ..Default::default()
        },
        &data,
        10_000,
    );
    assert_eq!(a.nodes_raw(), b.nodes_raw());
    assert_eq!(
        a.network().unwrap().edge_pairs(),
        b.network().unwrap().edge_pairs()
    );
    assert_ne!(a.nodes_raw(), c.nodes_raw());
}

/// Off-line pruning: after the never-won nodes go, deleting unused edges
/// never splits a component (the only components that vanish are the
/// isolated nodes removed at the end).
#[test]
fn offline_pruning_never_splits_a_component() {
    let data = two_link(5);
    let m = fit(
        StragenParams {
            online: false,
            ..Default::default()
        },
        &data,
        20_000,
    );
    let pruned = m.network().unwrap();
    pruned.check_invariants().unwrap();
    assert_eq!(
        pruned.components().1,
        1,
        "the pruned two-link map is connected"
    );
    assert!((0..pruned.n_nodes()).all(|i| pruned.degree(i) > 0));
    assert!(m.prune_report().unwrap().unused_edges > 0);

    // And the phase on its own, on a random geometric graph with a random
    // subset of winners: components(after) == components(won subgraph) - isolated.
    let mut r = rng(8);
    let mut net = Network::new(2, vec![0, 1]);
    let pts: Vec<f64> = (0..600).map(|_| unit(&mut r)).collect();
    for p in pts.chunks_exact(2) {
        net.add_node(p, None);
    }
    for i in 0..300 {
        for j in 0..i {
            let d = net.eta_dist(i, j);
            if d < 0.09 {
                net.connect(i, j);
            }
        }
    }
    let data_pts: Vec<f64> = (0..400).map(|_| unit(&mut r)).collect();
    let mut mb = MotorBabbling::new(data_pts.clone(), 2, 5);
    let mut before = net.clone();
    let eta_of = |row: usize, q: &mut [f64]| q.copy_from_slice(&data_pts[row * 2..row * 2 + 2]);
    let report = prune_offline(
        &mut net,
        &mut mb,
        eta_of,
        &mut r,
        150,
        0,
        150,
        &mut |_, _| true,
    )
    .unwrap();
    assert!(report.never_won > 0 && report.unused_edges > 0);
    // Recompute the won set the phase saw by replaying the same draws.
    let mut r2 = rng(8);
    for _ in 0..600 {
        unit(&mut r2);
    }
    for _ in 0..400 {
        unit(&mut r2);
    }
    let mut mb2 = MotorBabbling::new(data_pts.clone(), 2, 5);
    let mut won = vec![false; before.n_nodes()];
    for _ in 0..150 {
        let row = mb2.next(&mut r2);
        won[before
            .nearest_two(&data_pts[row * 2..row * 2 + 2])
            .unwrap()
            .first] = true;
    }
    before.retain_nodes(&won);
    let (_, comps_won) = before.components();
    let (_, comps_after) = net.components();
    assert_eq!(comps_after, comps_won - report.isolated);
    net.check_invariants().unwrap();
}
