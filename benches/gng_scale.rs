//! GNG's cost a signal as the map grows, in Rust: the data and parameters
//! of `benches/bench_gng_scale.py` (1 000 000 random-angle two-link
//! effector positions, theta1 in [0, 360), theta2 in [0, 330] degrees,
//! lambda 200, eps_b 0.1, eps_n 0.007, alpha 0.5, beta 0.995, max_age 50,
//! the history off, stopped at N nodes: (N - 2) * 200 signals). The angles
//! come from this crate's generator, not numpy's, so the maps differ from
//! the script's; their cost does not. The data is copied onto huge pages
//! as the binding copies a caller's array (`pages::copied`).
//!
//! `cargo bench --bench gng_scale -- [NODES...]` (default 1000 10000
//! 50000): one fit per size, in ns a signal. Run two builds in turn to
//! compare them; nothing is asserted.

use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::time::Instant;
use stragen_core::layout::{Group, Layout};
use stragen_core::models::gng::{GngModel, GngParams};
use stragen_core::models::{Data, Model};

fn effector_positions(n: usize) -> Vec<f64> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(0);
    let mut raw = Vec::with_capacity(2 * n);
    for _ in 0..n {
        let t1 = rng.random_range(0.0..360.0f64).to_radians();
        let t2 = rng.random_range(0.0..=330.0f64).to_radians();
        raw.push(2.0 * t1.cos() + 1.5 * (t1 + t2).cos());
        raw.push(2.0 * t1.sin() + 1.5 * (t1 + t2).sin());
    }
    stragen_core::pages::copied(&raw)
}

/// A digest of the map's weights and edges, bit for bit: two
/// builds that print the same digest learned the same map.
fn map_digest(net: &stragen_core::graph::Network) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut mix = |v: u64| h = (h ^ v).wrapping_mul(0x0000_0100_0000_01b3).rotate_left(29);
    net.all_weights().iter().for_each(|w| mix(w.to_bits()));
    for e in net.edges() {
        mix(u64::from(e.a) << 32 | u64::from(e.b));
        mix(u64::from(e.age));
    }
    h
}

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sizes = if sizes.is_empty() {
        vec![1_000, 10_000, 50_000]
    } else {
        sizes
    };
    let layout = Layout::new(
        2,
        vec![Group {
            name: "effector".into(),
            cols: vec![0, 1],
        }],
    )
    .unwrap();
    let data = Data::new(effector_positions(1_000_000), layout).unwrap();
    let params = GngParams {
        lam: 200,
        eps_b: 0.1,
        eps_n: 0.007,
        alpha: 0.5,
        beta: 0.995,
        max_age: 50,
        history_every: 0,
        ..Default::default()
    };
    for nodes in sizes.into_iter().filter(|&n| n > 2) {
        let signals = (nodes - 2) * 200;
        let mut model = GngModel::new(params.clone()).unwrap();
        let start = Instant::now();
        model.fit(&data, signals, &mut |_, _| true).unwrap();
        let per = start.elapsed().as_secs_f64() / signals as f64 * 1e9;
        let net = model.network().unwrap();
        println!(
            "{} nodes, {} edges: {per:.0} ns a signal (map {:016x})",
            net.n_nodes(),
            net.n_edges(),
            map_digest(net)
        );
    }
}
