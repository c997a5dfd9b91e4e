//! STRAGEN training speed. `cargo bench --bench stragen`.
//!
//! - `two_link_40k`: the thesis run (two-link cloud, 40000 iterations, Q = 100,
//!   history off), whole `fit`.
//! - `motor_babbling_40k_q100` and `_3d`: Motor Babbling alone, 40000 draws
//!   of 100 candidates over the two-link effector (2-D) and over 2731
//!   uniform points in 3-D.
//! - `step_vs_size`: the cost of one training step (Motor Babbling off: Q = 1,
//!   so the draw is uniform) on a map of n nodes over a 3-D eta group, with the
//!   grid index and with the brute-force scan.
//! - `history`: the default `fit` (log-spaced history records from iteration
//!   500 on, 1000 validation samples each), the thesis's schedule (a record
//!   every 500 iterations) and the same fit with the history off, for STRAGEN
//!   and for GNG on the effector (two-link cloud, 40000 iterations).

#[path = "../crates/stragen-core/tests/common/mod.rs"]
mod common;

use common::two_link;
use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use std::time::Duration;
use stragen_core::index::Index;
use stragen_core::models::gng::{GngModel, GngParams};
use stragen_core::models::stragen::{Stragen, StragenParams};
use stragen_core::models::Model;
use stragen_core::sampling::{below, rng, unit, MotorBabbling};

fn two_link_40k(c: &mut Criterion) {
    let data = two_link(0);
    let mut group = c.benchmark_group("stragen");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(5));
    for online in [true, false] {
        let name = if online {
            "two_link_40k_online"
        } else {
            "two_link_40k_offline"
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut m = Stragen::new(StragenParams {
                    online,
                    history_every: 0,
                    ..Default::default()
                })
                .unwrap();
                m.fit(&data, 40_000, &mut |_, _| true).unwrap();
                black_box(m.network().unwrap().n_nodes())
            })
        });
    }
    // Motor Babbling alone: 40000 draws with Q = 100 over the effector columns.
    let eta: Vec<f64> = data
        .raw()
        .chunks_exact(6)
        .flat_map(|r| [r[2], r[3]])
        .collect();
    group.bench_function("motor_babbling_40k_q100", |b| b.iter(|| babble(&eta, 2)));
    // The same over three columns (a PUMA's effector): 2731 uniform points.
    let eta3: Vec<f64> = {
        let mut r = rng(5);
        (0..2731 * 3).map(|_| unit(&mut r)).collect()
    };
    group.bench_function("motor_babbling_40k_q100_3d", |b| {
        b.iter(|| babble(&eta3, 3))
    });
    group.finish();
}

/// 40000 Motor Babbling draws of 100 candidates over `eta` (`k` columns).
fn babble(eta: &[f64], k: usize) -> usize {
    let mut mb = MotorBabbling::new(eta.to_vec(), k, 100);
    let mut r = rng(1);
    let mut s = 0;
    for _ in 0..40_000 {
        s ^= mb.next(&mut r);
    }
    black_box(s)
}

/// One STRAGEN-like step on a map of `n` nodes: a uniform draw, the nearest
/// two, the winner moved. Compares the grid with the brute-force scan.
fn step_vs_size(c: &mut Criterion) {
    let dim = 3;
    let mut group = c.benchmark_group("step_vs_size_3d");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(3));
    let samples: Vec<f64> = {
        let mut r = rng(2);
        (0..200_000 * dim).map(|_| unit(&mut r)).collect()
    };
    for n in [100usize, 1_000, 10_000, 100_000] {
        for brute in [false, true] {
            if brute && n > 10_000 {
                continue;
            }
            let mut r = rng(3);
            let mut index = if brute {
                Index::brute_force(dim)
            } else {
                Index::new(dim)
            };
            for _ in 0..n {
                let p = [unit(&mut r), unit(&mut r), unit(&mut r)];
                index.push(&p);
            }
            let name = if brute { "brute" } else { "index" };
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| {
                    let row = below(&mut r, 200_000);
                    let x = &samples[row * dim..row * dim + dim];
                    let nt = index.nearest_two(x).unwrap();
                    let w = index.point(nt.first);
                    let moved = [
                        w[0] + 0.01 * (x[0] - w[0]),
                        w[1] + 0.01 * (x[1] - w[1]),
                        w[2] + 0.01 * (x[2] - w[2]),
                    ];
                    index.set(nt.first, &moved);
                    black_box(nt.second)
                })
            });
        }
    }
    group.finish();
}

/// What the history costs: default `fit`, the thesis's uniform schedule and
/// `history_every = 0`.
fn history(c: &mut Criterion) {
    let data = two_link(0);
    let mut group = c.benchmark_group("history");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(5));
    for (tag, every, spacing) in [
        ("default", 500, "log"),
        ("uniform", 500, "uniform"),
        ("off", 0, "log"),
    ] {
        group.bench_function(format!("stragen_40k_{tag}"), |b| {
            b.iter(|| {
                let mut m = Stragen::new(StragenParams {
                    history_every: every,
                    history_spacing: spacing.into(),
                    ..Default::default()
                })
                .unwrap();
                m.fit(&data, 40_000, &mut |_, _| true).unwrap();
                black_box(m.network().unwrap().n_nodes())
            })
        });
        group.bench_function(format!("gng_effector_40k_{tag}"), |b| {
            b.iter(|| {
                let mut m = GngModel::new(GngParams {
                    features: vec!["effector".into()],
                    history_every: every,
                    history_spacing: spacing.into(),
                    ..Default::default()
                })
                .unwrap();
                m.fit(&data, 40_000, &mut |_, _| true).unwrap();
                black_box(m.network().unwrap().n_nodes())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, two_link_40k, step_vs_size, history);
criterion_main!(benches);
