//! Nearest-two search: the grid index against a brute-force scan, and the
//! minimum-distance filter. `cargo bench --bench index`.
//!
//! - `nearest_two_angles`: the two-link cloud's joint angles (both joints
//!   full circles), `n` of its rows indexed, every row queried: the
//!   Euclidean grid, the wrapped grid (periodic angles) and the wrapped
//!   brute-force scan.
//! - `nearest_two_7d`: a Panda-like map's 7 joint angles (uniform in the
//!   arm's joint limits, or clustered in 32 tight blobs), `n` nodes: the
//!   index (the loose k-d tree, `index/tree.rs`) against the scan.
//! - `nearest_two_high`: the switch-over from the scan to the tree, 5 to 8
//!   uniform columns, 32 to 100000 points.
//! - `scan_vs_grid`: where the vector block scan (`index/scan.rs`) hands
//!   over to the grid, 1 to 4 uniform columns, 32 to 2048 points: the grid,
//!   the block scan on AVX2 (when the CPU has it) and on the baseline.
//! - `gng_7d_1e4`: what one GNG learning step costs on a 7-D map of 10000
//!   nodes (trained from 2 nodes on Panda-like joint angles, then capped),
//!   with the index and with the scan (`GngModel::fit_brute_force`).

#[path = "../crates/stragen-core/tests/common/mod.rs"]
mod common;

use criterion::measurement::WallTime;
use criterion::{
    black_box, criterion_group, criterion_main, BenchmarkGroup, BenchmarkId, Criterion,
    SamplingMode,
};
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::time::{Duration, Instant};
use stragen_core::filter::min_dist_filter;
use stragen_core::geometry::{Metric, Topology};
use stragen_core::index::{brute_nearest_two, BlockScan, BoxTree, Grid, Index, Width};
use stragen_core::layout::{Group, Layout};
use stragen_core::models::gng::{GngModel, GngParams};
use stragen_core::models::{Data, Model};

fn points(n: usize, dim: usize, seed: u64) -> Vec<f64> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    (0..n * dim).map(|_| rng.random_range(0.0..1.0)).collect()
}

fn nearest_two(c: &mut Criterion) {
    let dim = 3;
    let mut group = c.benchmark_group("nearest_two_3d");
    for n in [16usize, 32, 64, 128, 1_000, 10_000, 100_000] {
        let pts = points(n, dim, 1);
        let queries = points(1024, dim, 2);
        let mut grid = Index::new(dim);
        let mut brute = Index::brute_force(dim);
        for p in pts.chunks_exact(dim) {
            grid.push(p);
            brute.push(p);
        }
        group.bench_with_input(BenchmarkId::new("index", n), &n, |b, _| {
            let mut k = 0;
            b.iter(|| {
                k = (k + 1) % 1024;
                black_box(grid.nearest_two(&queries[k * dim..k * dim + dim]))
            })
        });
        if n <= 10_000 {
            group.bench_with_input(BenchmarkId::new("brute", n), &n, |b, _| {
                let mut k = 0;
                b.iter(|| {
                    k = (k + 1) % 1024;
                    black_box(brute.nearest_two(&queries[k * dim..k * dim + dim]))
                })
            });
        }
    }
    group.finish();
}

fn nearest_two_angles(c: &mut Criterion) {
    let data = common::two_link(0);
    let angles: Vec<f64> = data
        .raw()
        .chunks_exact(6)
        .flat_map(|r| [r[4], r[5]])
        .collect();
    let rows = angles.len() / 2;
    let circle = Topology::periodic(std::f64::consts::TAU).unwrap();
    let metric = Metric::new(vec![circle, circle]);
    let mut group = c.benchmark_group("nearest_two_angles");
    for n in [100usize, 400, 2_000] {
        // Every (rows / n)-th row: spread over the cloud, as a map's nodes.
        let pts: Vec<f64> = (0..n)
            .flat_map(|i| {
                let r = i * rows / n;
                [angles[2 * r], angles[2 * r + 1]]
            })
            .collect();
        // The Euclidean grid itself: a small Euclidean index scans instead.
        let euclid = Grid::build(&pts, 2);
        group.bench_with_input(BenchmarkId::new("euclidean_grid", n), &n, |b, _| {
            let mut k = 0;
            b.iter(|| {
                k = (k + 1) % rows;
                black_box(euclid.nearest_two(&pts, &angles[2 * k..2 * k + 2]))
            })
        });
        let mut wrapped = Index::with_metric(metric.clone());
        let mut scan = Index::with_metric(metric.clone()).without_grid();
        for p in pts.chunks_exact(2) {
            wrapped.push(p);
            scan.push(p);
        }
        assert!(wrapped.uses_grid() && !scan.uses_grid());
        for (name, index) in [("wrapped_grid", &wrapped), ("wrapped_scan", &scan)] {
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                let mut k = 0;
                b.iter(|| {
                    k = (k + 1) % rows;
                    black_box(index.nearest_two(&angles[2 * k..2 * k + 2]))
                })
            });
        }
    }
    group.finish();
}

fn build(c: &mut Criterion) {
    let dim = 3;
    let pts = points(100_000, dim, 3);
    c.bench_function("index_build_1e5_3d", |b| {
        b.iter(|| {
            let mut idx = Index::new(dim);
            for p in pts.chunks_exact(dim) {
                idx.push(p);
            }
            black_box(idx.len())
        })
    });
    let cloud: Vec<f64> = pts.iter().map(|v| v * 10.0).collect();
    c.bench_function("min_dist_filter_1e5_3d_0.15", |b| {
        b.iter(|| black_box(min_dist_filter(&cloud, dim, 0.15).unwrap().len()))
    });
}

/// The Panda's joint limits (rad), joints 1 to 7.
const PANDA: [(f64, f64); 7] = [
    (-2.8973, 2.8973),
    (-1.7628, 1.7628),
    (-2.8973, 2.8973),
    (-3.0718, -0.0698),
    (-2.8973, 2.8973),
    (-0.0175, 3.7525),
    (-2.8973, 2.8973),
];

/// `n` joint configurations uniform in the Panda's limits.
fn panda_uniform(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    (0..n)
        .flat_map(|_| PANDA.map(|(lo, hi)| rng.random_range(lo..hi)))
        .collect()
}

/// `n` joint configurations in 32 blobs (offsets of about 0.1 rad around
/// centres uniform in the limits): a map of a few tasks.
fn panda_clustered(n: usize, seed: u64) -> Vec<f64> {
    let centres = panda_uniform(32, 99);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    (0..n)
        .flat_map(|_| {
            let c = rng.random_range(0..32);
            let mut p = [0.0; 7];
            for (a, v) in p.iter_mut().enumerate() {
                let off: f64 = (0..3).map(|_| rng.random_range(-0.1..0.1)).sum();
                *v = centres[c * 7 + a] + off;
            }
            p
        })
        .collect()
}

/// Times `search` on the query rows of `queries` (`dim` columns), one
/// after the other, round and round.
fn over_queries<R>(
    b: &mut criterion::Bencher<'_>,
    queries: &[f64],
    dim: usize,
    mut search: impl FnMut(&[f64]) -> R,
) {
    let count = queries.len() / dim;
    let mut k = 0;
    b.iter(|| {
        k = (k + 1) % count;
        black_box(search(&queries[k * dim..k * dim + dim]))
    })
}

fn nearest_two_7d(c: &mut Criterion) {
    let dim = 7;
    let mut group = c.benchmark_group("nearest_two_7d");
    group
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    type Gen = fn(usize, u64) -> Vec<f64>;
    for (data, gen) in [
        ("uniform", panda_uniform as Gen),
        ("clustered", panda_clustered as Gen),
    ] {
        for n in [1_000usize, 10_000, 100_000] {
            let pts = gen(n, 1);
            let queries = gen(4096, 2);
            let mut tree = Index::new(dim);
            let mut brute = Index::brute_force(dim);
            for p in pts.chunks_exact(dim) {
                tree.push(p);
                brute.push(p);
            }
            assert!(tree.uses_tree() && !brute.uses_tree());
            for (name, index) in [("tree", &tree), ("brute", &brute)] {
                group.bench_with_input(
                    BenchmarkId::new(format!("{name}_{data}"), n),
                    &n,
                    |b, _| over_queries(b, &queries, dim, |q| index.nearest_two(q)),
                );
            }
        }
    }
    group.finish();
}

/// A group of short query benches (0.3 s warm-up, 1 s measured).
fn quick_group<'a>(c: &'a mut Criterion, name: &str) -> BenchmarkGroup<'a, WallTime> {
    let mut group = c.benchmark_group(name);
    group
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    group
}

fn nearest_two_high(c: &mut Criterion) {
    let mut group = quick_group(c, "nearest_two_high");
    for dim in 5..=8 {
        for n in [32usize, 64, 128, 256, 1_000, 10_000, 100_000] {
            let pts = points(n, dim, 1);
            let queries = points(1024, dim, 2);
            let tree = BoxTree::build(&pts, dim);
            group.bench_with_input(BenchmarkId::new(format!("tree_{dim}d"), n), &n, |b, _| {
                over_queries(b, &queries, dim, |q| tree.nearest_two(q))
            });
            group.bench_with_input(BenchmarkId::new(format!("brute_{dim}d"), n), &n, |b, _| {
                over_queries(b, &queries, dim, |q| brute_nearest_two(&pts, dim, q))
            });
        }
    }
    group.finish();
}

fn scan_vs_grid(c: &mut Criterion) {
    let mut group = quick_group(c, "scan_vs_grid");
    for dim in 1..=4 {
        for n in [32usize, 64, 128, 256, 512, 1024, 2048] {
            let pts = points(n, dim, 1);
            let queries = points(1024, dim, 2);
            let grid = Grid::build(&pts, dim);
            let scan = BlockScan::build(&pts, dim);
            group.bench_with_input(BenchmarkId::new(format!("grid_{dim}d"), n), &n, |b, _| {
                over_queries(b, &queries, dim, |q| grid.nearest_two(&pts, q))
            });
            for (name, width) in [("avx2", Width::Avx2), ("baseline", Width::Baseline)] {
                let id = BenchmarkId::new(format!("scan_{name}_{dim}d"), n);
                group.bench_with_input(id, &n, |b, _| {
                    over_queries(b, &queries, dim, |q| scan.nearest_two_with(q, width))
                });
            }
        }
    }
    group.finish();
}

/// Learning steps timed per call of `partial_fit` (the copy it makes of
/// the run, measured by a call of one step, is taken off).
const GNG_STEPS: usize = 10_000;

fn gng_7d_1e4(c: &mut Criterion) {
    let layout = Layout::new(
        7,
        vec![Group {
            name: "angles".into(),
            cols: (0..7).collect(),
        }],
    )
    .unwrap();
    let data = Data::new(panda_uniform(50_000, 3), layout).unwrap();
    let params = GngParams {
        max_nodes: Some(10_000),
        history_every: 0,
        ..Default::default()
    };
    let mut group = c.benchmark_group("gng_7d_1e4");
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .measurement_time(Duration::from_secs(5));
    for brute in [false, true] {
        let name = if brute { "brute" } else { "tree" };
        // Trained on the first call only: a bench filtered out costs nothing.
        let mut model: Option<GngModel> = None;
        group.bench_function(format!("{name}_per_step"), |b| {
            let model = model.get_or_insert_with(|| {
                // 2 nodes, one more every lam = 200 signals: 10000 nodes.
                let t_grow = 200 * 10_000;
                let mut m = GngModel::new(params.clone()).unwrap();
                if brute {
                    m.fit_brute_force(&data, t_grow).unwrap();
                } else {
                    m.fit(&data, t_grow, &mut |_, _| true).unwrap();
                }
                let net = m.network().unwrap();
                assert_eq!(net.n_nodes(), 10_000);
                assert_eq!(net.uses_tree(), !brute);
                eprintln!(
                    "gng_7d_1e4: {} nodes, {} edges",
                    net.n_nodes(),
                    net.n_edges()
                );
                m
            });
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let t0 = Instant::now();
                    model
                        .partial_fit(&data, GNG_STEPS, &mut |_, _| true)
                        .unwrap();
                    let t1 = Instant::now();
                    model.partial_fit(&data, 1, &mut |_, _| true).unwrap();
                    total += (t1 - t0).saturating_sub(t1.elapsed());
                }
                total / GNG_STEPS as u32
            })
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    nearest_two,
    nearest_two_angles,
    build,
    nearest_two_7d,
    nearest_two_high,
    scan_vs_grid,
    gng_7d_1e4
);
criterion_main!(benches);
