//! Planning over map-like graphs: energy diffusion, Dijkstra, A* and BFS per
//! query, batch throughput against the thread count, and building the CSR
//! graph (with the landmark table the first Dijkstra or A* query builds).
//! `cargo bench --bench plan`.
//!
//! The maps are random geometric graphs: points uniform in the unit square
//! (or cube), each joined to its 4 nearest, which gives an average degree of
//! about 4.9, like a trained network. Queries are random pairs of the largest
//! component; edge costs are Euclidean lengths (A*'s heuristic is valid).
//!
//! `plan_thesis_map` plans on the map `benches/bench_plan_python.py` plans on
//! from Python (STRAGEN, seed 0, 40000 iterations on the two-link cloud)
//! through the map's planner, as `net.plan` does: the core's own time for
//! the Python figure to be compared with.
//!
//! On a shared machine wall time counts the time other processes hold the
//! core: `PLAN_BENCH_CLOCK=cpu cargo bench --bench plan` times the per-query
//! groups in the thread's CPU time instead (Linux; batches stay wall time).

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::time::Duration;
use stragen_core::models::stragen::{Stragen, StragenParams};
use stragen_core::models::Model;
use stragen_core::plan::{plan_batch, CsrGraph, MapPlanner, Method, Planner, Target};

#[path = "../crates/stragen-core/tests/common/mod.rs"]
mod common;

const K: usize = 4;

/// CPU time of the calling thread.
#[cfg(target_os = "linux")]
fn thread_cpu_time() -> Duration {
    #[repr(C)]
    struct Timespec {
        tv_sec: i64,
        tv_nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
    }
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut ts = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32)
}

/// Times `iters` runs of `f`: CPU time with `PLAN_BENCH_CLOCK=cpu`, else wall.
fn timed(iters: u64, mut f: impl FnMut()) -> Duration {
    #[cfg(target_os = "linux")]
    if std::env::var("PLAN_BENCH_CLOCK").is_ok_and(|v| v == "cpu") {
        let t0 = thread_cpu_time();
        for _ in 0..iters {
            f();
        }
        return thread_cpu_time() - t0;
    }
    let t0 = std::time::Instant::now();
    for _ in 0..iters {
        f();
    }
    t0.elapsed()
}

/// `n` points in the unit cube of `dim` dimensions and the edges joining each
/// to its `k` nearest (each edge once), found with a uniform grid.
fn knn_graph(n: usize, dim: usize, k: usize, seed: u64) -> (Vec<f64>, Vec<(usize, usize)>) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let pts: Vec<f64> = (0..n * dim).map(|_| rng.random::<f64>()).collect();
    let side = ((n as f64 / 2.0).powf(1.0 / dim as f64).floor() as usize).max(1);
    let cell_of = |p: &[f64]| -> Vec<usize> {
        p.iter()
            .map(|&x| ((x * side as f64) as usize).min(side - 1))
            .collect()
    };
    let flat = |c: &[usize]| c.iter().fold(0, |acc, &x| acc * side + x);
    let mut cells: Vec<Vec<usize>> = vec![Vec::new(); side.pow(dim as u32)];
    for i in 0..n {
        cells[flat(&cell_of(&pts[i * dim..(i + 1) * dim]))].push(i);
    }
    let cell = 1.0 / side as f64;
    let mut edges = std::collections::BTreeSet::new();
    let mut best: Vec<(f64, usize)> = Vec::new();
    for i in 0..n {
        let p = &pts[i * dim..(i + 1) * dim];
        let home = cell_of(p);
        best.clear();
        let mut r = 0usize;
        loop {
            // Cells at Chebyshev ring distance exactly r from home.
            let lo: Vec<isize> = home.iter().map(|&h| h as isize - r as isize).collect();
            let mut idx = vec![0usize; dim];
            'cells: loop {
                let c: Vec<isize> = (0..dim).map(|d| lo[d] + idx[d] as isize).collect();
                let on_ring = c
                    .iter()
                    .zip(&home)
                    .any(|(&x, &h)| (x - h as isize).unsigned_abs() == r);
                if on_ring && c.iter().all(|&x| x >= 0 && (x as usize) < side) {
                    let cu: Vec<usize> = c.iter().map(|&x| x as usize).collect();
                    for &j in &cells[flat(&cu)] {
                        if j != i {
                            let q = &pts[j * dim..(j + 1) * dim];
                            let d: f64 = p.iter().zip(q).map(|(a, b)| (a - b) * (a - b)).sum();
                            best.push((d, j));
                        }
                    }
                }
                for x in idx.iter_mut() {
                    *x += 1;
                    if *x <= 2 * r {
                        continue 'cells;
                    }
                    *x = 0;
                }
                break;
            }
            best.sort_by(|a, b| a.partial_cmp(b).unwrap());
            best.truncate(k);
            let bound = r as f64 * cell;
            if (best.len() == k && best[k - 1].0 <= bound * bound) || r > side {
                break;
            }
            r += 1;
        }
        for &(_, j) in &best {
            edges.insert((i.min(j), i.max(j)));
        }
    }
    (pts, edges.into_iter().collect())
}

/// The map and `count` random query pairs in its largest component.
fn setup(n: usize, dim: usize, seed: u64, count: usize) -> (CsrGraph, Vec<(usize, usize)>) {
    let (pts, edges) = knn_graph(n, dim, K, seed);
    let cols: Vec<usize> = (0..dim).collect();
    let g = CsrGraph::euclidean(&edges, &pts, dim, &cols).unwrap();
    let mut size = vec![0usize; g.n_components()];
    for v in 0..n {
        size[g.component(v).unwrap()] += 1;
    }
    let big = (0..size.len()).max_by_key(|&c| size[c]).unwrap();
    let members: Vec<usize> = (0..n).filter(|&v| g.component(v) == Some(big)).collect();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed + 1000);
    let pairs = (0..count)
        .map(|_| {
            (
                members[rng.random_range(0..members.len())],
                members[rng.random_range(0..members.len())],
            )
        })
        .collect();
    eprintln!(
        "map {n} nodes {dim}-d: {} edges, mean degree {:.2}, largest component {} nodes",
        g.n_edges(),
        2.0 * g.n_edges() as f64 / n as f64,
        members.len()
    );
    (g, pairs)
}

const METHODS: [Method; 4] = [
    Method::Diffusion,
    Method::Dijkstra,
    Method::AStar,
    Method::Bfs,
];

fn per_query(c: &mut Criterion) {
    for (dim, sizes) in [
        (2usize, &[400usize, 1_000, 10_000, 100_000][..]),
        (3, &[10_000][..]),
    ] {
        let mut group = c.benchmark_group(format!("plan_query_{dim}d"));
        group
            .sample_size(20)
            .warm_up_time(Duration::from_millis(500))
            .measurement_time(Duration::from_secs(2));
        for &n in sizes {
            let (g, pairs) = setup(n, dim, n as u64, 256);
            let mut planner = Planner::with_capacity(n);
            for method in METHODS {
                group.bench_with_input(BenchmarkId::new(method.name(), n), &n, |b, _| {
                    let mut i = 0;
                    b.iter_custom(|iters| {
                        timed(iters, || {
                            i = (i + 1) % pairs.len();
                            let (s, t) = pairs[i];
                            black_box(planner.plan(&g, method, s, t, &[]).unwrap().nodes.len());
                        })
                    })
                });
            }
        }
        group.finish();
    }
}

/// Per query on the thesis map, node ids in, through [`MapPlanner`] (the
/// effector criterion, its default).
fn thesis_map(c: &mut Criterion) {
    let mut model = Stragen::new(StragenParams {
        history_every: 0,
        ..Default::default()
    })
    .unwrap();
    model
        .fit(&common::two_link(0), 40_000, &mut |_, _| true)
        .unwrap();
    let planner = MapPlanner::new(&model).unwrap();
    let n = model.network().unwrap().n_nodes();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(0);
    let pairs: Vec<(Target, Target)> = (0..2000)
        .map(|_| {
            (
                Target::Node(rng.random_range(0..n)),
                Target::Node(rng.random_range(0..n)),
            )
        })
        .collect();
    eprintln!("thesis map: {n} nodes");
    let mut group = c.benchmark_group("plan_thesis_map");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for method in [Method::Diffusion, Method::Dijkstra, Method::AStar] {
        group.bench_function(method.name(), |b| {
            let mut i = 0;
            b.iter_custom(|iters| {
                timed(iters, || {
                    i = (i + 1) % pairs.len();
                    let (s, t) = &pairs[i];
                    let path = planner.plan(s, t, &[], method, "effector", &mut |_, _| true);
                    black_box(path.unwrap().nodes.len());
                })
            })
        });
    }
    group.finish();
}

fn batch(c: &mut Criterion) {
    let n = 10_000;
    let (g, pairs) = setup(n, 2, 7, 512);
    let mut group = c.benchmark_group("plan_batch_2d_1e4");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3))
        .throughput(Throughput::Elements(pairs.len() as u64));
    for method in [Method::Diffusion, Method::Dijkstra, Method::AStar] {
        for threads in [1usize, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            group.bench_with_input(
                BenchmarkId::new(format!("{}_threads", method.name()), threads),
                &threads,
                |b, _| b.iter(|| pool.install(|| black_box(plan_batch(&g, method, &pairs).len()))),
            );
        }
    }
    group.finish();
}

fn build(c: &mut Criterion) {
    let mut group = c.benchmark_group("csr_build_2d");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for n in [10_000usize, 100_000] {
        let (pts, edges) = knn_graph(n, 2, K, n as u64);
        group.bench_with_input(BenchmarkId::new("euclidean", n), &n, |b, _| {
            b.iter(|| {
                black_box(
                    CsrGraph::euclidean(&edges, &pts, 2, &[0, 1])
                        .unwrap()
                        .n_edges(),
                )
            })
        });
        // The first Dijkstra query of a graph also builds its landmark table.
        let mut planner = Planner::with_capacity(n);
        group.bench_with_input(
            BenchmarkId::new("euclidean_and_first_query", n),
            &n,
            |b, _| {
                b.iter(|| {
                    let g = CsrGraph::euclidean(&edges, &pts, 2, &[0, 1]).unwrap();
                    black_box(
                        planner
                            .plan(&g, Method::Dijkstra, 0, 0, &[])
                            .unwrap()
                            .length,
                    )
                })
            },
        );
    }
    group.finish();
}

criterion_group!(benches, per_query, thesis_map, batch, build);
criterion_main!(benches);
