//! Robot kinematics and collision: batched forward kinematics, and the
//! closed-form collision checks against parry3d-f64 on the same capsules.
//! `cargo bench --bench robot`.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use nalgebra::{Point3, Vector3};
use parry3d_f64::math::Isometry;
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Capsule, Cuboid};
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use stragen_core::robot::{
    clearance, collides, Chain, Convention, DhRow, LinkGeometry, Pose, Scene, Shape,
};

fn puma() -> Chain {
    use std::f64::consts::FRAC_PI_2 as H;
    let rows = vec![
        DhRow::revolute(0.0, H, 0.6604, 0.0),
        DhRow::revolute(0.4318, 0.0, 0.0, 0.0),
        DhRow::revolute(0.0203, -H, 0.15005, 0.0),
        DhRow::revolute(0.0, H, 0.4318, 0.0),
        DhRow::revolute(0.0, -H, 0.0, 0.0),
        DhRow::revolute(0.0, 0.0, 0.0, 0.0),
    ];
    Chain::new(rows, Convention::Standard, None, None, None).unwrap()
}

fn two_link() -> Chain {
    let rows = vec![
        DhRow::revolute(2.0, 0.0, 0.0, 0.0),
        DhRow::revolute(1.5, 0.0, 0.0, 0.0),
    ];
    Chain::new(rows, Convention::Standard, None, None, None).unwrap()
}

fn configs(n: usize, dof: usize, seed: u64) -> Vec<f64> {
    let mut r = Xoshiro256PlusPlus::seed_from_u64(seed);
    (0..n * dof)
        .map(|_| r.random_range(-std::f64::consts::PI..std::f64::consts::PI))
        .collect()
}

fn fk(c: &mut Criterion) {
    let mut group = c.benchmark_group("fk_frames");
    for (name, chain) in [("two_link", two_link()), ("puma560", puma())] {
        for n in [1usize, 1_000, 100_000] {
            let q = configs(n, chain.dof(), 1);
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| black_box(chain.frames(&q).unwrap()))
            });
        }
    }
    group.finish();
    // The effector pose alone, what `fk` returns: 1e6 poses, 128 MB out.
    let mut group = c.benchmark_group("fk_effector");
    group.sample_size(10);
    let chain = puma();
    for n in [1_000usize, 1_000_000] {
        let q = configs(n, chain.dof(), 1);
        group.bench_with_input(BenchmarkId::new("puma560", n), &n, |b, _| {
            b.iter(|| black_box(chain.fk(&q).unwrap()))
        });
    }
    group.finish();
}

fn scenes() -> [(&'static str, Chain, Scene); 2] {
    [
        (
            "two_link_disc",
            two_link(),
            Scene::new(
                vec![Shape::Disc {
                    center: [2.0, 1.5],
                    radius: 0.5,
                }],
                0.0,
            )
            .unwrap(),
        ),
        (
            "puma560_box_sphere",
            puma(),
            Scene::new(
                vec![
                    Shape::Sphere {
                        center: [0.4, 0.3, 0.6],
                        radius: 0.2,
                    },
                    Shape::Box {
                        lo: [-0.6, -0.2, 0.2],
                        hi: [-0.3, 0.3, 0.9],
                    },
                ],
                0.0,
            )
            .unwrap(),
        ),
    ]
}

/// The same queries through parry3d: capsules from the skeleton against
/// balls and cuboids (2-D shapes as spheres at z = 0).
fn parry_clearance(geom: &LinkGeometry, scene: &Scene, q: &[f64]) -> Vec<f64> {
    let dof = geom.chain().dof();
    let mut poses = vec![Pose::identity(); dof + 1];
    let mut pts = vec![[0.0; 3]; dof + 1];
    let id = Isometry::identity();
    let shapes: Vec<(Isometry<f64>, Box<dyn parry3d_f64::shape::Shape>)> = scene
        .shapes()
        .iter()
        .map(|s| -> (Isometry<f64>, Box<dyn parry3d_f64::shape::Shape>) {
            match s.clone() {
                Shape::Sphere { center: c, radius } => (
                    Isometry::translation(c[0], c[1], c[2]),
                    Box::new(Ball::new(radius)),
                ),
                Shape::Disc { center: c, radius } => (
                    Isometry::translation(c[0], c[1], 0.0),
                    Box::new(Ball::new(radius)),
                ),
                Shape::Box { lo, hi } => (
                    Isometry::translation(
                        (lo[0] + hi[0]) / 2.,
                        (lo[1] + hi[1]) / 2.,
                        (lo[2] + hi[2]) / 2.,
                    ),
                    Box::new(Cuboid::new(
                        Vector3::new(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2.,
                    )),
                ),
                Shape::Rectangle { .. } | Shape::Solid(_) => unreachable!("not benchmarked"),
            }
        })
        .collect();
    q.chunks_exact(dof)
        .map(|row| {
            geom.points(row, &mut poses, &mut pts);
            let mut best = f64::INFINITY;
            for l in 0..dof {
                let cap = Capsule::new(
                    Point3::from(pts[l]),
                    Point3::from(pts[l + 1]),
                    geom.radii()[l],
                );
                for (pose, shape) in &shapes {
                    best = best.min(query::distance(&id, &cap, pose, shape.as_ref()).unwrap());
                }
            }
            best
        })
        .collect()
}

fn collision(c: &mut Criterion) {
    let mut group = c.benchmark_group("collision_1000");
    for (name, chain, scene) in scenes() {
        let q = configs(1_000, chain.dof(), 2);
        let geom = LinkGeometry::new(chain, Some(vec![0.05; q.len() / 1_000])).unwrap();
        group.bench_function(BenchmarkId::new("collides", name), |b| {
            b.iter(|| black_box(collides(&geom, &scene, &q).unwrap()))
        });
        group.bench_function(BenchmarkId::new("clearance", name), |b| {
            b.iter(|| black_box(clearance(&geom, &scene, &q, true).unwrap()))
        });
        // One thread each, so the comparison is closed form against parry.
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        group.bench_function(BenchmarkId::new("clearance_1thread", name), |b| {
            b.iter(|| pool.install(|| black_box(clearance(&geom, &scene, &q, true).unwrap())))
        });
        group.bench_function(BenchmarkId::new("parry_clearance_1thread", name), |b| {
            b.iter(|| black_box(parry_clearance(&geom, &scene, &q)))
        });
    }
    group.finish();
}

criterion_group!(benches, fk, collision);
criterion_main!(benches);
