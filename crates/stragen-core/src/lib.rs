//! stragen-core: growing self-organizing networks (GNG, GWR, STRAGEN) that
//! learn a robot's state space, and trajectory planning over what they learned.
//!
//! Pure Rust, no Python. The Python package `stragen` wraps this crate through
//! the `stragen-py` binding crate.
//!
//! # The pipeline
//!
//! dataset ([`models::Data`]: rows and a [`layout::Layout`] of named column
//! groups) → normalise ([`normalize::MinMax`]) → sample ([`sampling`]:
//! random order, Motor Babbling) → learn ([`models`]: a [`graph::Network`]
//! of nodes and aged edges, searched through the [`index::Index`]) → prune
//! (STRAGEN off-line, [`models::stragen::prune`]) → plan ([`plan`]) → path
//! ([`plan::Path`]). STRAGEN normalises and samples by itself; the first
//! steps are spelled out here to show what it does.
//!
//! ```
//! use stragen_core::layout::{select_cols, Group, Layout};
//! use stragen_core::models::stragen::{Stragen, StragenParams};
//! use stragen_core::models::{Data, Model};
//! use stragen_core::normalize::MinMax;
//! use stragen_core::plan::{MapPlanner, Method, Target};
//! use stragen_core::sampling::{rng, unit, MotorBabbling};
//!
//! // Dataset: states of a point on an annulus, columns (x, y, angle).
//! let mut r = rng(0);
//! let mut raw = Vec::new();
//! for _ in 0..2000 {
//!     let a = unit(&mut r) * std::f64::consts::TAU;
//!     let radius = 1.0 + unit(&mut r);
//!     raw.extend([radius * a.cos(), radius * a.sin(), a]);
//! }
//! let group = |name: &str, cols: &[usize]| Group { name: name.into(), cols: cols.to_vec() };
//! let layout = Layout::new(3, vec![group("effector", &[0, 1]), group("angles", &[2])])?;
//! let data = Data::new(raw, layout)?;
//!
//! // Normalise: min-max per column (thesis 6.1).
//! let scale = MinMax::fit(data.raw(), data.dim());
//! let unit_rows = scale.forward(data.raw());
//! // Sample: Motor Babbling draws rows spread over the effector columns.
//! let mut babbling = MotorBabbling::new(select_cols(&unit_rows, 3, &[0, 1]), 2, 100);
//! assert!(babbling.next(&mut r) < data.n_rows());
//!
//! // Learn the graph and its index, then prune (STRAGEN off-line).
//! let mut net = Stragen::new(StragenParams { online: false, ..Default::default() })?;
//! net.fit(&data, 10_000, &mut |_done, _total| true)?;
//! let graph = net.network().expect("trained");
//! assert!(graph.n_nodes() > 20 && graph.n_edges() > graph.n_nodes());
//! assert_eq!(net.prune_report().expect("off-line").draws, 10_000);
//!
//! // Plan around the hole, from one side of the annulus to the other.
//! let planner = MapPlanner::new(&net)?;
//! let at = |x: f64| Target::Groups(vec![("effector".into(), vec![x, 0.0])]);
//! let path = planner.plan(&at(1.5), &at(-1.5), &[], Method::Dijkstra, "effector", &mut |_, _| true)?;
//! assert!(path.length > 3.0, "the straight line through the hole is 3 long");
//! // The path's states, in raw units: it starts near (1.5, 0).
//! let nodes = net.nodes_raw();
//! let states: Vec<&[f64]> = path.nodes.iter().map(|&n| &nodes[n * 3..n * 3 + 3]).collect();
//! assert!((states[0][0] - 1.5).abs() < 0.3 && states[0][1].abs() < 0.3);
//! # Ok::<(), stragen_core::StragenError>(())
//! ```

#![warn(missing_docs)]

pub mod adjacency;
pub(crate) mod candidate_scan;
pub(crate) mod column_pairs;
pub(crate) mod draw_ahead;
pub mod error;
pub mod filter;
pub mod geometry;
pub mod graph;
pub mod history_error;
pub mod history_schedule;
pub mod index;
pub mod layout;
pub mod metrics;
pub mod models;
pub mod motion;
pub(crate) mod moves;
pub mod nearest_cache;
pub mod normalize;
pub mod pages;
pub mod params;
pub mod persist;
pub mod plan;
pub(crate) mod prefetch;
pub mod progress;
pub(crate) mod records_aside;
pub mod robot;
pub mod sampling;
pub(crate) mod second_core;

pub use error::{Result, StragenError};
