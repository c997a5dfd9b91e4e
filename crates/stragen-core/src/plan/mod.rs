//! Trajectory planning over a trained map (thesis 6.2.3, 6.3.2, 7.1.2).
//!
//! A trained network is turned once into a [`CsrGraph`]: its nodes, its edges
//! and one cost per edge from the chosen criterion (the distance between the
//! endpoints on a column group, [`CsrGraph::euclidean`] and
//! [`CsrGraph::with_metric`] (the shorter arc on a periodic column), or one
//! per edge,
//! [`CsrGraph::hops`]). A [`Planner`] holds the scratch space of the searches
//! and answers queries on any graph without allocating per node:
//!
//! - [`Method::Diffusion`]: Zeller's (1997) energy diffusion as
//!   docs/thesis-readings.md, reading 10 reads it (synchronous sweeps, the
//!   walk restricted to the previous sweep's nodes): a shortest path in hops.
//! - [`Method::Dijkstra`]: a shortest path in edge cost (bidirectional
//!   Dijkstra on 4-ary heaps).
//! - [`Method::AStar`]: the same length as Dijkstra, guided by the distance
//!   to the goal on the cost columns, measured as the costs are (graphs from
//!   [`CsrGraph::euclidean`] or [`CsrGraph::with_metric`] only).
//! - [`Method::Bfs`]: a shortest path in hops by breadth-first search.
//!
//! The "hops" criterion is a [`CsrGraph::hops`] graph planned with
//! [`Method::Dijkstra`] or [`Method::Bfs`] (both give the fewest hops).
//!
//! [`Planner::plan`] chains legs through ordered via-points (thesis 6.3.2);
//! [`plan_batch`] runs many queries on all threads into a [`PlanBatch`]. Every path is reported
//! with its length: the sum of the graph's edge costs along its nodes.
//!
//! Naive twins, for the tests: [`energy_field_naive`] and [`diffusion_naive`]
//! (dense, unscaled sweeps over every node, as printed).

mod criteria;
mod csr;
mod diffusion;
mod dijkstra;
mod heap;
mod landmarks;

/// Graphs of at most this many nodes are searched with the landmarks'
/// bounds (`landmarks.rs`), whose table takes 64 bytes a node; larger ones
/// by bidirectional Dijkstra and plain A*.
const ALT_MAX_NODES: usize = 1 << 20;

pub use criteria::{MapPlanner, Target};
pub use csr::{euclidean_costs, hop_costs, metric_costs, CsrGraph, MAX_NODES};
pub use diffusion::{diffusion_naive, energy_field_naive};

use crate::progress::Progress;
use crate::{Result, StragenError};

/// Marks "no node" in the `u32` predecessor arrays.
const NONE: u32 = u32::MAX;

/// A planning algorithm; the default is the thesis's energy diffusion.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub enum Method {
    /// Energy diffusion from the goal (thesis 6.2.3): fewest hops.
    #[default]
    Diffusion,
    /// Dijkstra's algorithm (thesis 6.3.2): least total edge cost.
    Dijkstra,
    /// A* with the distance to the goal on the cost columns as heuristic
    /// (Euclidean, or the graph's metric: the shorter arc on a periodic
    /// column): the least total edge cost, as Dijkstra (up to rounding,
    /// about 1e-16 of the length). Needs a graph built by
    /// [`CsrGraph::euclidean`] or [`CsrGraph::with_metric`]; on such graphs
    /// it is the fastest exact
    /// least-cost method (about twice as fast as Dijkstra in `benches/plan.rs`).
    AStar,
    /// Breadth-first search: fewest hops.
    Bfs,
}

impl Method {
    /// The method's name as the Python API spells it: `"diffusion"`,
    /// `"dijkstra"`, `"astar"`, `"bfs"`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Diffusion => "diffusion",
            Method::Dijkstra => "dijkstra",
            Method::AStar => "astar",
            Method::Bfs => "bfs",
        }
    }
}

impl std::str::FromStr for Method {
    type Err = StragenError;

    /// Parses a name given by [`Method::name`]; anything else is an
    /// [`StragenError::InvalidParameter`] for `method`.
    fn from_str(s: &str) -> Result<Method> {
        match s {
            "diffusion" => Ok(Method::Diffusion),
            "dijkstra" => Ok(Method::Dijkstra),
            "astar" => Ok(Method::AStar),
            "bfs" => Ok(Method::Bfs),
            _ => Err(StragenError::param(
                "method",
                format!("{s:?}"),
                "one of \"diffusion\", \"dijkstra\", \"astar\", \"bfs\"",
            )),
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A planned path.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    /// Node ids from the start to the goal, through the via-points; each via
    /// point appears once. A query whose stops are all one node gives that
    /// one node.
    pub nodes: Vec<usize>,
    /// Sum of the graph's edge costs along `nodes`, in criterion units
    /// (the number of hops for a [`CsrGraph::hops`] graph).
    pub length: f64,
    /// What energy diffusion saw; `None` for the other methods.
    pub diffusion: Option<DiffusionTrace>,
}

/// The energies along a path planned by energy diffusion (thesis Figures
/// 28-29).
///
/// Each leg (start to first via-point, ..., last via-point to goal) diffuses
/// from its own target, clamped at energy 1. Energies are those at the leg's
/// last sweep, the one at which the leg's start first received energy. A via
/// point belongs to the leg that ends there, so it shows energy 1.
#[derive(Debug, Clone, PartialEq)]
pub struct DiffusionTrace {
    /// Base-10 logarithm of each path node's energy (0 at a leg's target).
    /// Always finite: energies are kept scaled per sweep, so a path of
    /// thousands of hops does not underflow.
    pub log10_energies: Vec<f64>,
    /// The energies themselves, `10^log10_energies`: these do underflow to
    /// 0.0 below about 1e-308 (paths of some hundreds of hops).
    pub energies: Vec<f64>,
    /// Number of sweeps of each leg: the leg's length in hops.
    pub sweeps: Vec<usize>,
}

/// The whole energy field of one diffusion, for plots (thesis Figure 28).
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyField {
    /// For every node of the graph: the sweep at which it first received
    /// energy, which is its distance in hops to the target; `None` for nodes
    /// the diffusion never reached.
    pub first_sweep: Vec<Option<usize>>,
    /// For every node: the base-10 logarithm of its energy after the last
    /// sweep; `-inf` for nodes without energy.
    pub log10_energies: Vec<f64>,
    /// Number of sweeps run: the start's distance in hops to the target.
    pub sweeps: usize,
}

/// Scratch space for planning queries, reused from one query to the next so
/// that a query allocates nothing of the graph's size (only its result).
///
/// A planner is not tied to one graph: it grows to the largest graph it has
/// served. Its state between queries never changes an answer, so any planner
/// gives the same path for the same query. One planner per thread:
/// [`plan_batch`] makes its own.
#[derive(Debug, Clone, Default)]
pub struct Planner {
    /// Query stamp: a node's scratch entries are valid only when their stamp
    /// is `current` ("seen") or, for searches, `current + 1` ("settled").
    current: u32,
    /// A* / BFS / distances, per node id.
    search: Vec<SearchNode>,
    /// Bidirectional Dijkstra, per node id: forward and backward state side
    /// by side (one cache line).
    bi: Vec<[SearchNode; 2]>,
    /// A*: the heuristic of each seen node.
    hval: Vec<f64>,
    heap: heap::MinHeap,
    heap_b: heap::MinHeap,
    /// BFS queue.
    queue: Vec<u32>,
    /// Diffusion, per node id: stamp and position among the reached nodes.
    marks: Vec<Mark>,
    /// Diffusion, per position: reached nodes, level by level (target first).
    order: Vec<u32>,
    /// Diffusion, per position: `mu` of the node.
    mu_pos: Vec<f64>,
    /// Diffusion, per position: energies of the last and the current sweep,
    /// scaled per level.
    e_old: Vec<f64>,
    e_new: Vec<f64>,
    /// Diffusion: positions of the neighbours of position i are
    /// `local[local_start[i]..local_start[i + 1]]`, in adjacency order (known
    /// for every level but the newest).
    local_start: Vec<usize>,
    local: Vec<u32>,
    /// Diffusion: positions `level_start[l]..level_start[l + 1]` are level l.
    level_start: Vec<usize>,
    /// Diffusion: true energy = scaled energy * 2^exp, per level.
    exp_old: Vec<i32>,
    exp_new: Vec<i32>,
    /// One leg of a path.
    leg: Vec<usize>,
}

/// Search state of one node.
#[derive(Debug, Clone, Copy, Default)]
struct SearchNode {
    dist: f64,
    prev: u32,
    stamp: u32,
}

/// Diffusion state of one node.
#[derive(Debug, Clone, Copy, Default)]
struct Mark {
    stamp: u32,
    pos: u32,
}

impl Planner {
    /// An empty planner; it sizes itself on its first query.
    pub fn new() -> Planner {
        Planner::default()
    }

    /// A planner already sized for graphs of up to `n_nodes` nodes.
    pub fn with_capacity(n_nodes: usize) -> Planner {
        let mut p = Planner::default();
        p.grow(n_nodes);
        p
    }

    fn grow(&mut self, n: usize) {
        if self.search.len() < n {
            self.search.resize(n, SearchNode::default());
            self.bi.resize(n, [SearchNode::default(); 2]);
            self.hval.resize(n, 0.0);
            self.marks.resize(n, Mark::default());
        }
    }

    /// Starts a query on a graph of `n` nodes: returns a fresh stamp `c`
    /// ("seen"; `c + 1` is "settled").
    fn begin(&mut self, n: usize) -> u32 {
        self.grow(n);
        if self.current >= u32::MAX - 3 {
            self.search.iter_mut().for_each(|s| s.stamp = 0);
            self.bi.iter_mut().flatten().for_each(|s| s.stamp = 0);
            self.marks.iter_mut().for_each(|m| m.stamp = 0);
            self.current = 0;
        }
        self.current += 2;
        self.current
    }

    /// Plans from `start` to `goal` through the via-points `via`, in order,
    /// with `method`: the concatenation of one shortest leg per pair of
    /// consecutive stops, each joint node listed once.
    ///
    /// Errors: [`StragenError::UnknownNode`] for a stop that does not exist;
    /// [`StragenError::Unreachable`] for the first leg whose ends lie in
    /// different components; [`StragenError::InvalidParameter`] for
    /// [`Method::AStar`] on a graph without coordinates.
    pub fn plan(
        &mut self,
        graph: &CsrGraph,
        method: Method,
        start: usize,
        goal: usize,
        via: &[usize],
    ) -> Result<Path> {
        self.plan_with_progress(graph, method, start, goal, via, &mut |_, _| true)
    }

    /// [`Planner::plan`], calling `progress(legs done, legs)` after each leg;
    /// returning `false` interrupts ([`StragenError::Interrupted`]). A leg is
    /// one search, bounded by the size of the graph.
    pub fn plan_with_progress(
        &mut self,
        graph: &CsrGraph,
        method: Method,
        start: usize,
        goal: usize,
        via: &[usize],
        progress: Progress<'_>,
    ) -> Result<Path> {
        let stops = || {
            std::iter::once(start)
                .chain(via.iter().copied())
                .chain([goal])
        };
        for s in stops() {
            graph.check_node(s)?;
        }
        let mut prev_stop = start;
        for s in stops().skip(1) {
            graph.check_pair(prev_stop, s)?;
            prev_stop = s;
        }
        if method == Method::AStar {
            astar_coords(graph)?;
        }
        let mut nodes = vec![start];
        let mut length = 0.0;
        let mut trace = (method == Method::Diffusion).then(|| DiffusionTrace {
            log10_energies: Vec::new(),
            energies: Vec::new(),
            sweeps: Vec::new(),
        });
        let mut from = start;
        let mut first = true;
        let mut legs_done = 0;
        for to in stops().skip(1) {
            let mut leg = std::mem::take(&mut self.leg);
            leg.clear();
            let leg_result = match (&mut trace, method) {
                (Some(t), _) => {
                    let mark = t.log10_energies.len();
                    let r = self.diffusion_leg(graph, from, to, &mut leg, &mut t.log10_energies);
                    if let Ok(sweeps) = r {
                        t.sweeps.push(sweeps);
                        if !first {
                            // The joint keeps the energy 1 of the leg that ends there.
                            t.log10_energies.remove(mark);
                        }
                    }
                    r.map(|_| ())
                }
                (None, Method::Dijkstra) if graph.n_nodes() <= ALT_MAX_NODES => {
                    self.search_leg::<false, true>(graph, from, to, &mut leg)
                }
                (None, Method::Dijkstra) => self.bidirectional_leg(graph, from, to, &mut leg),
                (None, Method::AStar) if graph.n_nodes() <= ALT_MAX_NODES => {
                    self.search_leg::<true, true>(graph, from, to, &mut leg)
                }
                (None, Method::AStar) => self.search_leg::<true, false>(graph, from, to, &mut leg),
                (None, _) => self.bfs_leg(graph, from, to, &mut leg),
            }
            .and_then(|()| leg_length(graph, &leg, from, to));
            let leg_len = match leg_result {
                Ok(l) => l,
                Err(e) => {
                    self.leg = leg;
                    return Err(e);
                }
            };
            length += leg_len;
            nodes.extend_from_slice(&leg[1..]);
            self.leg = leg;
            from = to;
            first = false;
            legs_done += 1;
            if !progress(legs_done, via.len() + 1) {
                return Err(StragenError::Interrupted);
            }
        }
        if let Some(t) = &mut trace {
            t.energies = t.log10_energies.iter().map(|&x| 10f64.powf(x)).collect();
        }
        Ok(Path {
            nodes,
            length,
            diffusion: trace,
        })
    }

    /// Energy diffusion from `goal` to `start` ([`Method::Diffusion`]).
    pub fn diffusion(&mut self, graph: &CsrGraph, start: usize, goal: usize) -> Result<Path> {
        self.plan(graph, Method::Diffusion, start, goal, &[])
    }

    /// A least-cost path by Dijkstra's algorithm ([`Method::Dijkstra`]).
    pub fn dijkstra(&mut self, graph: &CsrGraph, start: usize, goal: usize) -> Result<Path> {
        self.plan(graph, Method::Dijkstra, start, goal, &[])
    }

    /// A least-cost path by A* ([`Method::AStar`]).
    pub fn astar(&mut self, graph: &CsrGraph, start: usize, goal: usize) -> Result<Path> {
        self.plan(graph, Method::AStar, start, goal, &[])
    }

    /// A fewest-hops path by breadth-first search ([`Method::Bfs`]).
    pub fn bfs(&mut self, graph: &CsrGraph, start: usize, goal: usize) -> Result<Path> {
        self.plan(graph, Method::Bfs, start, goal, &[])
    }
}

/// The result of planning many `(start, goal)` pairs: one typed result a
/// pair, in input order. A failed pair does not stop the others.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlanBatch {
    /// The path of each pair, or why that pair failed
    /// ([`StragenError::Unreachable`], [`StragenError::UnknownNode`], ...).
    pub results: Vec<Result<Path>>,
}

impl PlanBatch {
    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.results.len()
    }

    /// Whether the batch holds no pair.
    pub fn is_empty(&self) -> bool {
        self.results.is_empty()
    }

    /// Number of pairs planned.
    pub fn n_ok(&self) -> usize {
        self.results.iter().filter(|r| r.is_ok()).count()
    }

    /// Number of pairs that failed.
    pub fn n_failed(&self) -> usize {
        self.len() - self.n_ok()
    }

    /// The first failure, with its pair's position.
    pub fn first_error(&self) -> Option<(usize, &StragenError)> {
        self.results
            .iter()
            .enumerate()
            .find_map(|(k, r)| r.as_ref().err().map(|e| (k, e)))
    }
}

/// Plans every `(start, goal)` pair of `queries` with `method`, split across
/// the threads of the current rayon pool, each worker with its own
/// [`Planner`]. Results are in input order and equal to serial
/// [`Planner::plan`] results whatever the number of threads.
pub fn plan_batch(graph: &CsrGraph, method: Method, queries: &[(usize, usize)]) -> PlanBatch {
    use rayon::prelude::*;
    let chunk = queries
        .len()
        .div_ceil(4 * rayon::current_num_threads().max(1))
        .max(1);
    let results = queries
        .par_chunks(chunk)
        .flat_map_iter(|part| {
            let mut planner = Planner::new();
            part.iter()
                .map(move |&(a, b)| planner.plan(graph, method, a, b, &[]))
        })
        .collect();
    PlanBatch { results }
}

/// The coordinates A* needs, or the error for a graph without them.
pub(crate) fn astar_coords(graph: &CsrGraph) -> Result<(&[f64], usize)> {
    graph.coords().ok_or_else(|| {
        StragenError::param(
            "method",
            "\"astar\"",
            "a criterion that is a group (A* is guided by distances on its columns); \
             with criterion \"hops\" use \"dijkstra\" or \"bfs\"",
        )
    })
}

/// Sum of edge costs along a leg, checking that it joins `from` to `to`.
fn leg_length(graph: &CsrGraph, leg: &[usize], from: usize, to: usize) -> Result<f64> {
    if leg.first() != Some(&from) || leg.last() != Some(&to) {
        return Err(StragenError::Unreachable { from, to });
    }
    let mut length = 0.0;
    for w in leg.windows(2) {
        // The error made only when an edge is missing: `ok_or` built and
        // dropped one an edge (a call to its drop glue each time).
        match graph.edge_cost(w[0], w[1]) {
            Some(cost) => length += cost,
            None => return Err(StragenError::Unreachable { from, to }),
        }
    }
    Ok(length)
}
