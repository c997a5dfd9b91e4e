//! The network store shared by every model: node weights in one contiguous
//! buffer (node-major, that is a column-major `dim x n` matrix), per-node
//! counters in parallel vectors, and undirected edges stored once with their
//! age in an edge table that per-node adjacency lists point into.
//!
//! Node and edge ids are dense. Removal is swap-with-last plus one fix-up, so
//! it costs O(degree). The nearest-two [`Index`] over the neighbourhood
//! columns (eta) is kept in step with every insert, move and delete.

use crate::adjacency::Adjacency;
use crate::geometry::{ColumnSpace, Metric};
use crate::index::{Index, NearestTwo};
use crate::moves::{Listed, Moves, NeighboursOf, OneNode, WinnerAndNeighbours};
use nalgebra::DMatrixView;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Marks a node that was not created at a data sample (interpolated nodes).
pub const NO_ORIGIN: u32 = u32::MAX;

/// [`Network::move_each_fixed`]'s `CIRCLES` on a linear space.
const LINEAR: usize = 0;
/// [`Network::move_each_fixed`]'s `CIRCLES` on a space whose moves go
/// through [`ColumnSpace::move_toward`] (any number of periodic columns).
const ANY_CIRCLES: usize = usize::MAX;

/// The map size from which [`Network::prefetch_neighbours`] asks for
/// anything: below it the network stays in a core's caches (a 2-D GNG map
/// takes about 300 bytes a node, so 4096 nodes fill a core's 1 MiB L2).
const PREFETCH_FROM_NODES: usize = 4096;

/// An undirected edge between nodes `a` and `b` (stored once) with its age.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Edge {
    /// One end.
    pub a: u32,
    /// The other end.
    pub b: u32,
    /// Age in steps since the edge was last refreshed (GNG, GWR).
    pub age: u32,
}

impl Edge {
    /// The end that is not `n`.
    #[inline]
    pub fn other(&self, n: usize) -> usize {
        if self.a as usize == n {
            self.b as usize
        } else {
            self.a as usize
        }
    }
}

/// Nodes, counters and edges of a growing network.
#[derive(Debug, Clone)]
pub struct Network {
    dim: usize,
    eta: Vec<usize>,
    weights: Vec<f64>,
    /// Times each node won (sigma in STRAGEN).
    pub(crate) wins: Vec<u64>,
    /// Accumulated error (GNG).
    pub(crate) error: Vec<f64>,
    /// Firing counter h (GWR).
    pub(crate) firing: Vec<f64>,
    /// Step at which `error` was last brought up to date (GNG lazy decay).
    pub(crate) stamp: Vec<u64>,
    /// Data row a node was created at, or [`NO_ORIGIN`].
    pub(crate) origin: Vec<u32>,
    /// Number of adaptation steps that moved the node.
    pub(crate) moves: Vec<u32>,
    /// A number given to each node when it is added and never reused, so
    /// that a node can be followed across swap-removals (the history's
    /// nearest-node cache). Not saved: a loaded network numbers afresh.
    serial: Vec<u64>,
    next_serial: u64,
    edges: Vec<Edge>,
    /// Per node: (neighbour, edge id), in a cache line of its own while short.
    adj: Adjacency,
    index: Index,
    eta_buf: Vec<f64>,
    /// How nodes move on each column (the shorter arc on a periodic one).
    space: ColumnSpace,
}

impl Network {
    /// An empty network of `dim`-column nodes searched on columns `eta`.
    pub fn new(dim: usize, eta: Vec<usize>) -> Network {
        let k = eta.len();
        Network {
            dim,
            eta,
            weights: Vec::new(),
            wins: Vec::new(),
            error: Vec::new(),
            firing: Vec::new(),
            stamp: Vec::new(),
            origin: Vec::new(),
            moves: Vec::new(),
            serial: Vec::new(),
            next_serial: 0,
            edges: Vec::new(),
            adj: Adjacency::default(),
            index: Index::new(k),
            eta_buf: vec![0.0; k],
            space: ColumnSpace::linear(dim),
        }
    }

    /// Same as [`Network::new`] but the index always scans (the naive twin).
    pub fn new_brute_force(dim: usize, eta: Vec<usize>) -> Network {
        let k = eta.len();
        Network {
            index: Index::brute_force(k),
            ..Network::new(dim, eta)
        }
    }

    /// The network searched under `metric` on its eta columns (learning
    /// units), for eta columns with a periodic topology; a Euclidean metric
    /// changes nothing. Nodes already added are kept. Only the search
    /// changes: nodes still move along straight lines (see
    /// [`Network::with_space`]); what a restored network needs, which never
    /// learns again.
    pub fn with_metric(mut self, metric: Metric) -> Network {
        if metric.dim() == self.eta.len() && !metric.is_euclidean() {
            let allow_grid = self.index.allows_grid();
            let mut index = Index::with_metric(metric);
            if !allow_grid {
                index = index.without_grid();
            }
            for i in 0..self.n_nodes() {
                index.push(self.index.point(i));
            }
            self.index = index;
        }
        self
    }

    /// The network that learns in `space` (learning units, one entry per
    /// column): nodes move and are inserted along each column's topology
    /// (the shorter arc on a periodic column, wrapped back into its range),
    /// and the search on the eta columns uses the same metric, so that the
    /// winner is the node adaptation moves nearest. A linear space changes
    /// nothing. Nodes already added are kept.
    pub fn with_space(self, space: ColumnSpace) -> Network {
        if space.dim() != self.dim || space.is_linear() {
            return self;
        }
        let metric = space.metric(&self.eta);
        let mut net = self.with_metric(metric);
        net.space = space;
        net
    }

    /// How nodes move on each column.
    pub fn space(&self) -> &ColumnSpace {
        &self.space
    }

    /// Number of columns of a node.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The neighbourhood columns the search uses.
    pub fn eta(&self) -> &[usize] {
        &self.eta
    }

    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.wins.len()
    }

    /// Number of edges.
    pub fn n_edges(&self) -> usize {
        self.edges.len()
    }

    /// Weights of node `i`.
    #[inline]
    pub fn weights(&self, i: usize) -> &[f64] {
        &self.weights[i * self.dim..(i + 1) * self.dim]
    }

    /// All weights, node-major (`n_nodes * dim` values).
    pub fn all_weights(&self) -> &[f64] {
        &self.weights
    }

    /// The first value of the network that is NaN or infinite (a weight or
    /// a counter), described, or `None` when every value is finite. A
    /// learner whose parameters make it unstable is caught by this.
    pub fn non_finite(&self) -> Option<String> {
        let dim = self.dim.max(1);
        if let Some(i) = self.weights.iter().position(|v| !v.is_finite()) {
            let (node, col) = (i / dim, i % dim);
            return Some(format!(
                "node {node}'s weight in column {col} is {}",
                self.weights[i]
            ));
        }
        let counters = [
            ("accumulated error", &self.error),
            ("firing counter", &self.firing),
        ];
        counters.iter().find_map(|(what, values)| {
            values
                .iter()
                .position(|v| !v.is_finite())
                .map(|node| format!("node {node}'s {what} is {}", values[node]))
        })
    }

    /// The weights as a `dim x n_nodes` nalgebra matrix view (a node is a column).
    pub fn matrix(&self) -> DMatrixView<'_, f64> {
        DMatrixView::from_slice(&self.weights, self.dim, self.n_nodes())
    }

    /// Times node `i` won.
    pub fn wins(&self, i: usize) -> u64 {
        self.wins[i]
    }

    /// Data row node `i` was created at, if any.
    pub fn origin(&self, i: usize) -> Option<usize> {
        (self.origin[i] != NO_ORIGIN).then_some(self.origin[i] as usize)
    }

    /// Number of adaptation steps that moved node `i`.
    pub fn moves(&self, i: usize) -> u32 {
        self.moves[i]
    }

    /// Accumulated error of node `i` as stored (GNG keeps it lazily decayed).
    pub fn stored_error(&self, i: usize) -> f64 {
        self.error[i]
    }

    /// Firing counter of node `i` (GWR).
    pub fn firing(&self, i: usize) -> f64 {
        self.firing[i]
    }

    /// Eta coordinates of node `i`.
    #[inline]
    pub fn eta_point(&self, i: usize) -> &[f64] {
        self.index.point(i)
    }

    /// Eta coordinates of every node, node-major (`n_nodes * eta().len()`).
    pub fn eta_coords(&self) -> &[f64] {
        self.index.coords()
    }

    /// The serial number of every node, by id: distinct for every node the
    /// network ever held, so a node keeps its serial when a removal renames
    /// it, and a new node never takes an old serial.
    pub fn serials(&self) -> &[u64] {
        &self.serial
    }

    /// Distance between nodes `i` and `j` on the eta columns (Euclidean,
    /// or under the metric given by [`Network::with_metric`]).
    #[inline]
    pub fn eta_dist(&self, i: usize, j: usize) -> f64 {
        self.index
            .sq_dist(self.eta_point(i), self.eta_point(j))
            .sqrt()
    }

    /// [`Network::eta_dist`] from node `i` to each of its neighbours, in
    /// its list's order, into `out` (cleared first): the same values, by
    /// fixed-size arrays for 1 to 4 Euclidean eta columns (STRAGEN's
    /// on-line pruning measures a winner's edges every step, and the
    /// loops of run-time length were most of its cost).
    pub fn neighbour_eta_dists(&self, i: usize, out: &mut Vec<f64>) {
        out.clear();
        match (self.index.metric(), self.eta.len()) {
            (None, 1) => self.neighbour_dists_fixed::<1>(i, out),
            (None, 2) => self.neighbour_dists_fixed::<2>(i, out),
            (None, 3) => self.neighbour_dists_fixed::<3>(i, out),
            (None, 4) => self.neighbour_dists_fixed::<4>(i, out),
            _ => self.neighbour_dists_any(i, out),
        }
    }

    /// [`Network::neighbour_eta_dists`] on any metric and eta columns.
    fn neighbour_dists_any(&self, i: usize, out: &mut Vec<f64>) {
        out.extend(
            self.adj
                .list(i)
                .iter()
                .map(|&(n, _)| self.eta_dist(i, n as usize)),
        );
    }

    /// [`Network::neighbour_eta_dists`] over `K` Euclidean eta columns:
    /// [`crate::geometry::sq_dist`]'s sum, term for term.
    #[inline(always)]
    fn neighbour_dists_fixed<const K: usize>(&self, i: usize, out: &mut Vec<f64>) {
        // Every node's eta point has the index's K values.
        let at = |j: usize| self.eta_point(j).first_chunk::<K>().copied();
        let Some(p) = at(i) else {
            return self.neighbour_dists_any(i, out);
        };
        for &(n, _) in self.adj.list(i) {
            let Some(q) = at(n as usize) else {
                out.clear();
                return self.neighbour_dists_any(i, out);
            };
            let mut s = 0.0;
            for (x, y) in p.iter().zip(&q) {
                let d = x - y;
                s += d * d;
            }
            out.push(s.sqrt());
        }
    }

    /// Squared distance from node `i` to a point given on the eta columns,
    /// under the search's metric.
    #[inline]
    pub fn eta_sq_dist_to(&self, i: usize, q_eta: &[f64]) -> f64 {
        self.index.sq_dist(self.eta_point(i), q_eta)
    }

    /// The eta columns' metric, when it is not Euclidean (a periodic column).
    pub fn eta_metric(&self) -> Option<&Metric> {
        self.index.metric()
    }

    /// The weights halfway between nodes `i` and `j` into `out` (`dim`
    /// values), along each column's topology: where a node is inserted
    /// between two.
    pub fn midpoint_of(&self, i: usize, j: usize, out: &mut [f64]) {
        self.space
            .midpoint_into(self.weights(i), self.weights(j), out);
    }

    /// The weights halfway between node `i` and the point `x` (`dim`
    /// values) into `out`, along each column's topology.
    pub fn midpoint_to(&self, i: usize, x: &[f64], out: &mut [f64]) {
        self.space.midpoint_into(self.weights(i), x, out);
    }

    fn eta_of(&mut self, w: &[f64]) {
        for (slot, &c) in self.eta_buf.iter_mut().zip(&self.eta) {
            *slot = w[c];
        }
    }

    /// Adds a node with weights `w` (length `dim`); returns its id.
    pub fn add_node(&mut self, w: &[f64], origin: Option<usize>) -> usize {
        let id = self.n_nodes();
        self.weights.extend_from_slice(&w[..self.dim]);
        self.wins.push(0);
        self.error.push(0.0);
        self.firing.push(0.0);
        self.stamp.push(0);
        self.origin.push(origin.map_or(NO_ORIGIN, |o| o as u32));
        self.moves.push(0);
        self.serial.push(self.next_serial);
        self.next_serial += 1;
        self.adj.push_node();
        self.eta_of(w);
        let eta = std::mem::take(&mut self.eta_buf);
        self.index.push(&eta);
        self.eta_buf = eta;
        id
    }

    /// Replaces the weights of node `i`.
    pub fn set_weights(&mut self, i: usize, w: &[f64]) {
        let dim = self.dim;
        self.weights[i * dim..(i + 1) * dim].copy_from_slice(&w[..dim]);
        self.sync_index(i);
    }

    /// Moves node `i` a fraction `rate` of the way towards `x`: the whole
    /// weight vector, `w += rate * (x - w)`, along the shorter arc on a
    /// periodic column of the network's space ([`Network::with_space`]).
    #[inline]
    pub fn move_toward(&mut self, i: usize, x: &[f64], rate: f64) {
        self.move_each(
            OneNode {
                node: i as u32,
                rate,
            },
            x,
        );
    }

    /// [`Network::move_toward`] on any space and any number of eta columns.
    fn move_one(&mut self, i: usize, x: &[f64], rate: f64) {
        let dim = self.dim;
        self.space
            .move_toward(&mut self.weights[i * dim..(i + 1) * dim], x, rate);
        self.moves[i] = self.moves[i].saturating_add(1);
        self.sync_index(i);
    }

    /// Whether the map is large enough for [`Network::prefetch_adjacency`]
    /// and [`Network::prefetch_neighbours`] to ask for anything: below
    /// it, it stays in a core's caches.
    #[inline]
    pub fn prefetches(&self) -> bool {
        self.n_nodes() >= PREFETCH_FROM_NODES
    }

    /// Asks the CPU for node `i`'s list of neighbours (maps of 4096 nodes
    /// and more), so that work not needing it can run while it comes.
    #[inline]
    pub fn prefetch_adjacency(&self, i: usize) {
        if self.prefetches() {
            self.adj.prefetch(i);
        }
    }

    /// Asks the CPU for what a winner's step reads of its neighbours (their
    /// weights, move counts and index entries, and the edges' ages), all at
    /// once: on a map too large for the caches these are a few dozen
    /// random cache lines, which the step would otherwise wait for one
    /// neighbour at a time. Smaller maps skip it.
    #[inline(always)]
    pub fn prefetch_neighbours(&self, i: usize) {
        if self.prefetches() {
            self.prefetch_neighbours_now(i);
        }
    }

    /// [`Network::prefetch_neighbours`] on a large map: apart, so that a
    /// small map's step pays for the size check alone, not for a call.
    #[inline(never)]
    fn prefetch_neighbours_now(&self, i: usize) {
        for &(n, e) in self.adj.list(i) {
            let n = n as usize;
            crate::prefetch::prefetch(&self.weights[n * self.dim]);
            crate::prefetch::prefetch(&self.moves[n]);
            crate::prefetch::prefetch(&self.edges[e as usize]);
            self.index.prefetch_point(n);
        }
    }

    /// [`Network::move_toward`] for each `(node, rate)` of `moves` in turn
    /// (a winner and its neighbours): the same moves, with what each move
    /// looks up (the space's topology, the eta columns, the index's kind)
    /// taken once for all of them over 1 to 4 eta columns.
    pub fn move_all_toward(&mut self, moves: &[(u32, f64)], x: &[f64]) {
        self.move_each(Listed(moves), x);
    }

    /// [`Network::move_all_toward`] for node `i`'s neighbours, in its
    /// list's order, read in place rather than copied out first.
    pub fn move_neighbours_toward(&mut self, i: usize, x: &[f64], rate: f64) {
        self.move_each(NeighboursOf { node: i, rate }, x);
    }

    /// [`Network::move_toward`] for winner `i` by `winner_rate`, then
    /// [`Network::move_neighbours_toward`] by `neighbour_rate`: the same
    /// moves in the same order, in one loop, so that what the moves look
    /// up is looked up once for the step (docs/design.md, "Maps in 1 to 4
    /// dimensions", the bullet "A step's moves in one run").
    #[inline(always)]
    pub fn move_winner_and_neighbours_toward(
        &mut self,
        i: usize,
        x: &[f64],
        winner_rate: f64,
        neighbour_rate: f64,
    ) {
        let moves = WinnerAndNeighbours {
            winner: i,
            winner_rate,
            rate: neighbour_rate,
        };
        self.move_each(moves, x);
    }

    /// Moves each node of `moves` by its rate towards `x`.
    #[inline(always)]
    fn move_each(&mut self, moves: impl Moves, x: &[f64]) {
        if self.space.is_linear() {
            self.move_each_fixed::<LINEAR>(moves, x);
        } else {
            self.move_each_on_circles(moves, x);
        }
    }

    /// [`Network::move_each`] on a space with a periodic column (a robot's
    /// full-circle joint among the columns): the same fixed-size path, each
    /// weight vector moved along its columns' topology, apart so that the
    /// linear path stays small where the learners inline it. A node at a
    /// time, the two-link dataset's periodic angles made GNG's 40 000-signal
    /// fit 10.5 ms against 7.5 for the same rows as a plain array; this
    /// way, 9.5. One or two periodic columns are moved in the loop itself
    /// ([`crate::geometry::FixedCircles::move_row`]), without a call a node.
    #[inline(never)]
    fn move_each_on_circles(&mut self, moves: impl Moves, x: &[f64]) {
        match self.space.n_circles() {
            1 => self.move_each_fixed::<1>(moves, x),
            2 => self.move_each_fixed::<2>(moves, x),
            _ => self.move_each_fixed::<ANY_CIRCLES>(moves, x),
        }
    }

    /// The fixed-size path for 1 to 4 eta columns, the per-node path past
    /// them. `CIRCLES`: the space's number of periodic columns, or
    /// [`ANY_CIRCLES`] ([`LINEAR`]: none).
    #[inline(always)]
    fn move_each_fixed<const CIRCLES: usize>(&mut self, moves: impl Moves, x: &[f64]) {
        match self.eta.len() {
            1 => self.move_all_fixed::<1, CIRCLES>(moves, x),
            2 => self.move_all_fixed::<2, CIRCLES>(moves, x),
            3 => self.move_all_fixed::<3, CIRCLES>(moves, x),
            4 => self.move_all_fixed::<4, CIRCLES>(moves, x),
            _ => {
                // Set aside while the nodes move: a move never changes the
                // topology.
                let adj = std::mem::take(&mut self.adj);
                for (i, rate) in moves.each(&adj) {
                    self.move_one(i as usize, x, rate);
                }
                self.adj = adj;
            }
        }
    }

    /// The eta columns are read once for the list and each node's weights
    /// sliced once: calling [`Network::sync_fixed`] a node instead cost
    /// 3 M of a 40k GNG fit's 72 M instructions. `CIRCLES`: as
    /// [`Network::move_each_fixed`]; one or two periodic columns are copied
    /// out of the space once for the list ([`ColumnSpace::fixed_circles`]).
    #[inline(always)]
    fn move_all_fixed<const K: usize, const CIRCLES: usize>(
        &mut self,
        moves: impl Moves,
        x: &[f64],
    ) {
        let Network {
            dim,
            eta,
            weights,
            moves: counts,
            index,
            space,
            adj,
            ..
        } = self;
        let ids = moves.each(adj);
        let rows = MovedRows::<K> {
            dim: *dim,
            eta: std::array::from_fn(|j| eta[j]),
            weights,
            moves: counts,
            index,
        };
        let any = |w: &mut [f64], rate| space.move_toward(w, x, rate);
        match CIRCLES {
            LINEAR => rows.move_each(ids, |w, rate| crate::geometry::move_linear(w, x, rate)),
            1 => match space.fixed_circles::<1>(x) {
                Some(c) => rows.move_each(ids, |w, rate| c.move_row(w, x, rate)),
                None => rows.move_each(ids, any),
            },
            2 => match space.fixed_circles::<2>(x) {
                Some(c) => rows.move_each(ids, |w, rate| c.move_row(w, x, rate)),
                None => rows.move_each(ids, any),
            },
            _ => rows.move_each(ids, any),
        }
    }

    /// Hands node `i`'s eta coordinates to the index: gathered into a
    /// fixed-size array for 1 to 4 eta columns (a GNG fit moves nodes
    /// some 200 000 times, and the loops of run-time length cost about a
    /// quarter of each move's instructions: 159 against 122).
    #[inline]
    fn sync_index(&mut self, i: usize) {
        match self.eta.len() {
            1 => self.sync_fixed::<1>(i),
            2 => self.sync_fixed::<2>(i),
            3 => self.sync_fixed::<3>(i),
            4 => self.sync_fixed::<4>(i),
            _ => {
                let w = &self.weights[i * self.dim..(i + 1) * self.dim];
                for (slot, &c) in self.eta_buf.iter_mut().zip(&self.eta) {
                    *slot = w[c];
                }
                self.index.set(i, &self.eta_buf);
            }
        }
    }

    #[inline(always)]
    fn sync_fixed<const K: usize>(&mut self, i: usize) {
        let w = &self.weights[i * self.dim..(i + 1) * self.dim];
        let p: [f64; K] = std::array::from_fn(|j| w[self.eta[j]]);
        self.index.set_fixed(i, p);
    }

    /// Nearest and second-nearest node of a point given on the eta columns.
    #[inline]
    pub fn nearest_two(&self, q_eta: &[f64]) -> Option<NearestTwo> {
        self.index.nearest_two(q_eta)
    }

    /// Nearest node of a point given on the eta columns, with its squared distance.
    #[inline]
    pub fn nearest(&self, q_eta: &[f64]) -> Option<(usize, f64)> {
        self.index.nearest(q_eta)
    }

    /// Whether the nearest-two search currently uses the grid.
    pub fn uses_grid(&self) -> bool {
        self.index.uses_grid()
    }

    /// Whether the nearest-two search currently uses the loose k-d tree
    /// (5 to 8 eta columns).
    pub fn uses_tree(&self) -> bool {
        self.index.uses_tree()
    }

    /// The edge table.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// Edge `e`.
    pub fn edge(&self, e: usize) -> &Edge {
        &self.edges[e]
    }

    /// Mutable access to the age of edge `e`.
    pub fn age_mut(&mut self, e: usize) -> &mut u32 {
        &mut self.edges[e].age
    }

    /// Ages every edge of node `i` by one (saturating) and appends to `out`
    /// the neighbour across each edge now older than `max_age`, in the
    /// list's order: GNG's and GWR's step 7, read in place.
    pub fn age_edges_of(&mut self, i: usize, max_age: usize, out: &mut Vec<usize>) {
        let Network { adj, edges, .. } = self;
        for &(n, e) in adj.list(i) {
            let age = &mut edges[e as usize].age;
            *age = age.saturating_add(1);
            if *age as usize > max_age {
                out.push(n as usize);
            }
        }
    }

    /// Neighbours of node `i` with the id of the joining edge.
    #[inline]
    pub fn adjacency(&self, i: usize) -> &[(u32, u32)] {
        self.adj.list(i)
    }

    /// Neighbours of node `i`.
    pub fn neighbors(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        self.adj.list(i).iter().map(|&(n, _)| n as usize)
    }

    /// Number of neighbours of node `i`.
    #[inline]
    pub fn degree(&self, i: usize) -> usize {
        self.adj.degree(i)
    }

    /// The edge joining `a` and `b`, if any. O(degree).
    pub fn find_edge(&self, a: usize, b: usize) -> Option<usize> {
        let (x, y) = if self.degree(a) <= self.degree(b) {
            (a, b)
        } else {
            (b, a)
        };
        self.adj
            .list(x)
            .iter()
            .find(|&&(n, _)| n as usize == y)
            .map(|&(_, e)| e as usize)
    }

    /// Joins `a` and `b` (age 0) unless already joined; returns the edge id
    /// and whether it was created. Self-loops are refused (`None`).
    pub fn connect(&mut self, a: usize, b: usize) -> Option<(usize, bool)> {
        if a == b {
            return None;
        }
        // Through `a`'s list alone: a step's winner's is in cache, and the
        // second's length would be one more random load on a large map.
        if let Some(&(_, e)) = self.adj.list(a).iter().find(|&&(n, _)| n as usize == b) {
            return Some((e as usize, false));
        }
        let e = self.edges.len();
        let (lo, hi) = (a.min(b), a.max(b));
        self.edges.push(Edge {
            a: lo as u32,
            b: hi as u32,
            age: 0,
        });
        self.adj.push(a, (b as u32, e as u32));
        self.adj.push(b, (a as u32, e as u32));
        Some((e, true))
    }

    fn unlink(&mut self, node: usize, e: usize) {
        if let Some(pos) = self
            .adj
            .list(node)
            .iter()
            .position(|&(_, x)| x as usize == e)
        {
            self.adj.remove(node, pos);
        }
    }

    fn relabel_edge(&mut self, node: usize, from: usize, to: usize) {
        for entry in self.adj.list_mut(node) {
            if entry.1 as usize == from {
                entry.1 = to as u32;
            }
        }
    }

    /// Removes edge `e`; the last edge takes id `e`.
    pub fn remove_edge(&mut self, e: usize) {
        let Edge { a, b, .. } = self.edges[e];
        self.unlink(a as usize, e);
        self.unlink(b as usize, e);
        let last = self.edges.len() - 1;
        if e != last {
            let moved = self.edges[last];
            self.edges[e] = moved;
            self.relabel_edge(moved.a as usize, last, e);
            self.relabel_edge(moved.b as usize, last, e);
        }
        self.edges.pop();
    }

    /// Removes the edge joining `a` and `b`; returns whether there was one.
    pub fn disconnect(&mut self, a: usize, b: usize) -> bool {
        match self.find_edge(a, b) {
            Some(e) => {
                self.remove_edge(e);
                true
            }
            None => false,
        }
    }

    /// Removes node `i` and its edges; the last node takes id `i`.
    pub fn remove_node(&mut self, i: usize) {
        while let Some(&(_, e)) = self.adj.list(i).last() {
            self.remove_edge(e as usize);
        }
        let last = self.n_nodes() - 1;
        let dim = self.dim;
        if i != last {
            self.weights
                .copy_within(last * dim..(last + 1) * dim, i * dim);
            self.wins[i] = self.wins[last];
            self.error[i] = self.error[last];
            self.firing[i] = self.firing[last];
            self.stamp[i] = self.stamp[last];
            self.origin[i] = self.origin[last];
            self.moves[i] = self.moves[last];
            self.serial[i] = self.serial[last];
            // The last node's list moves to id i below (`swap_remove`); its
            // entries are read one at a time, as the loop rewrites others.
            for k in 0..self.adj.degree(last) {
                let (nb, e) = self.adj.list(last)[k];
                let edge = &mut self.edges[e as usize];
                if edge.a as usize == last {
                    edge.a = i as u32;
                } else {
                    edge.b = i as u32;
                }
                if edge.a > edge.b {
                    std::mem::swap(&mut edge.a, &mut edge.b);
                }
                for entry in self.adj.list_mut(nb as usize) {
                    if entry.1 == e {
                        entry.0 = i as u32;
                    }
                }
            }
        }
        self.weights.truncate(last * dim);
        self.wins.pop();
        self.error.pop();
        self.firing.pop();
        self.stamp.pop();
        self.origin.pop();
        self.moves.pop();
        self.serial.pop();
        self.adj.swap_remove(i);
        self.index.swap_remove(i);
    }

    /// Keeps the nodes with `keep[i]` true, in their order, and the edges
    /// between kept nodes, in their order. Ids are renumbered densely.
    pub fn retain_nodes(&mut self, keep: &[bool]) {
        let mut fresh = Network {
            index: self.index.cleared(),
            space: self.space.clone(),
            ..Network::new(self.dim, self.eta.clone())
        };
        let mut new_id = vec![u32::MAX; self.n_nodes()];
        for i in (0..self.n_nodes()).filter(|&i| keep[i]) {
            let j = fresh.add_node(self.weights(i), self.origin(i));
            fresh.wins[j] = self.wins[i];
            fresh.error[j] = self.error[i];
            fresh.firing[j] = self.firing[i];
            fresh.stamp[j] = self.stamp[i];
            fresh.moves[j] = self.moves[i];
            fresh.serial[j] = self.serial[i];
            new_id[i] = j as u32;
        }
        for edge in &self.edges {
            let (a, b) = (new_id[edge.a as usize], new_id[edge.b as usize]);
            if a != u32::MAX && b != u32::MAX {
                let (e, _) = fresh
                    .connect(a as usize, b as usize)
                    .expect("distinct kept ends");
                fresh.edges[e].age = edge.age;
            }
        }
        fresh.next_serial = self.next_serial;
        *self = fresh;
    }

    /// Removes every node without a neighbour, keeping the others' order.
    /// Returns how many were removed.
    pub fn remove_isolated(&mut self) -> usize {
        let keep: Vec<bool> = (0..self.n_nodes()).map(|i| self.degree(i) > 0).collect();
        let removed = keep.iter().filter(|k| !**k).count();
        if removed > 0 {
            self.retain_nodes(&keep);
        }
        removed
    }

    /// Connected-component label of every node (labels `0..count`, in order
    /// of each component's lowest node) and the number of components.
    pub fn components(&self) -> (Vec<usize>, usize) {
        let n = self.n_nodes();
        let mut label = vec![usize::MAX; n];
        let mut queue = VecDeque::new();
        let mut count = 0;
        for s in 0..n {
            if label[s] != usize::MAX {
                continue;
            }
            label[s] = count;
            queue.push_back(s);
            while let Some(u) = queue.pop_front() {
                for v in self.neighbors(u) {
                    if label[v] == usize::MAX {
                        label[v] = count;
                        queue.push_back(v);
                    }
                }
            }
            count += 1;
        }
        (label, count)
    }

    /// Whether removing edge `e` would split its component (the edge is a
    /// bridge). Two breadth-first searches, one from each end, expanded in
    /// turn: the cost is bounded by the smaller side or the shortest cycle.
    pub fn is_bridge(&self, e: usize, scratch: &mut BridgeScratch) -> bool {
        let Edge { a, b, .. } = self.edges[e];
        scratch.prepare(self.n_nodes());
        let gen = scratch.generation;
        let (a, b) = (a as usize, b as usize);
        scratch.mark[a] = (gen, 1);
        scratch.mark[b] = (gen, 2);
        scratch.queues[0].clear();
        scratch.queues[1].clear();
        scratch.queues[0].push_back(a);
        scratch.queues[1].push_back(b);
        loop {
            for side in 0..2 {
                let Some(u) = scratch.queues[side].pop_front() else {
                    return true;
                };
                let me = side as u8 + 1;
                for &(v, edge) in self.adj.list(u) {
                    if edge as usize == e {
                        continue;
                    }
                    let v = v as usize;
                    let (g, s) = scratch.mark[v];
                    if g == gen {
                        if s != me {
                            return false;
                        }
                    } else {
                        scratch.mark[v] = (gen, me);
                        scratch.queues[side].push_back(v);
                    }
                }
            }
        }
    }

    /// Edges as `(a, b)` pairs, in edge-id order.
    pub fn edge_pairs(&self) -> Vec<(usize, usize)> {
        self.edges
            .iter()
            .map(|e| (e.a as usize, e.b as usize))
            .collect()
    }

    /// Checks the internal invariants (for tests): every edge joins two live
    /// distinct nodes, appears in both adjacency lists, no duplicate edges,
    /// and the index matches the weights.
    pub fn check_invariants(&self) -> Result<(), String> {
        let n = self.n_nodes();
        let mut seen = std::collections::HashSet::new();
        for (id, e) in self.edges.iter().enumerate() {
            let (a, b) = (e.a as usize, e.b as usize);
            if a >= n || b >= n || a == b {
                return Err(format!("edge {id} joins {a} and {b} with {n} nodes"));
            }
            if !seen.insert((a.min(b), a.max(b))) {
                return Err(format!("edge {a}-{b} stored twice"));
            }
            if !self.adj.list(a).contains(&(b as u32, id as u32))
                || !self.adj.list(b).contains(&(a as u32, id as u32))
            {
                return Err(format!("edge {id} missing from an adjacency list"));
            }
        }
        let total: usize = (0..n).map(|i| self.degree(i)).sum();
        if total != 2 * self.edges.len() {
            return Err("adjacency lists hold stale entries".into());
        }
        for i in 0..n {
            let w = self.weights(i);
            if self
                .eta
                .iter()
                .zip(self.eta_point(i))
                .any(|(&c, &v)| w[c] != v)
            {
                return Err(format!("index out of step for node {i}"));
            }
        }
        Ok(())
    }
}

/// Reusable marks for [`Network::is_bridge`], so a check does not clear O(n).
#[derive(Debug, Default)]
pub struct BridgeScratch {
    mark: Vec<(u32, u8)>,
    generation: u32,
    queues: [VecDeque<usize>; 2],
}

impl BridgeScratch {
    fn prepare(&mut self, n: usize) {
        if self.mark.len() < n {
            self.mark.resize(n, (0, 0));
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.mark.fill((0, 0));
            self.generation = 1;
        }
    }
}

/// The parts of a [`Network`] a list of moves writes, borrowed apart
/// from its space ([`Network::move_all_fixed`]), so that what a move
/// reads of the space can stay in registers for the whole list.
struct MovedRows<'a, const K: usize> {
    dim: usize,
    eta: [usize; K],
    weights: &'a mut [f64],
    moves: &'a mut [u32],
    index: &'a mut Index,
}

impl<const K: usize> MovedRows<'_, K> {
    /// Moves the row of each node of `ids` by `move_row` at the node's
    /// rate, counts the move and hands the node's eta coordinates to the
    /// index.
    #[inline(always)]
    fn move_each(
        self,
        ids: impl Iterator<Item = (u32, f64)>,
        mut move_row: impl FnMut(&mut [f64], f64),
    ) {
        let dim = self.dim;
        for (i, rate) in ids {
            let i = i as usize;
            let w = &mut self.weights[i * dim..(i + 1) * dim];
            move_row(w, rate);
            let p: [f64; K] = std::array::from_fn(|j| w[self.eta[j]]);
            self.moves[i] = self.moves[i].saturating_add(1);
            self.index.set_fixed(i, p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Network {
        // 0-1-2-3-0 cycle plus a pendant 4 on 3.
        let mut net = Network::new(2, vec![0, 1]);
        for p in [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [-1.0, 1.0]] {
            net.add_node(&p, None);
        }
        for (a, b) in [(0, 1), (1, 2), (2, 3), (3, 0), (3, 4)] {
            net.connect(a, b);
        }
        net
    }

    /// A node's neighbour distances are `eta_dist` each, bit for bit, in
    /// the list's order: over 1 to 5 eta columns (the fixed-size path and
    /// past it), Euclidean or with a periodic column.
    #[test]
    fn neighbour_distances_are_each_edges_eta_dist() {
        let mut r = crate::sampling::rng(5);
        for (k, periodic) in (1..=5).flat_map(|k| [(k, false), (k, true)]) {
            let eta: Vec<usize> = (0..k).collect();
            let mut net = Network::new(6, eta);
            if periodic {
                let mut t = vec![crate::geometry::Topology::Linear; 6];
                t[0] = crate::geometry::Topology::periodic(1.5).unwrap();
                net = net.with_space(ColumnSpace::new(t, vec![-0.75; 6]).unwrap());
            }
            for _ in 0..30 {
                let w: Vec<f64> = (0..6)
                    .map(|_| crate::sampling::unit(&mut r) * 1.5 - 0.75)
                    .collect();
                net.add_node(&w, None);
            }
            for _ in 0..90 {
                let (a, b) = (
                    crate::sampling::below(&mut r, 30),
                    crate::sampling::below(&mut r, 30),
                );
                if a != b {
                    net.connect(a, b);
                }
            }
            let mut got = Vec::new();
            for i in 0..30 {
                net.neighbour_eta_dists(i, &mut got);
                let want: Vec<u64> = net
                    .neighbors(i)
                    .map(|n| net.eta_dist(i, n).to_bits())
                    .collect();
                let got_bits: Vec<u64> = got.iter().map(|d| d.to_bits()).collect();
                assert_eq!(got_bits, want, "k {k}, periodic {periodic}, node {i}");
            }
        }
    }

    /// Moving a node list at once is moving its nodes one by one: the same
    /// weights, move counts and search answers, on 1 to 5 eta columns of
    /// 6-column nodes (1 to 4 take the fixed-size path), repeated ids
    /// included, on spaces with 0 to 3 periodic columns.
    #[test]
    fn moving_a_node_list_is_moving_each_node() {
        use crate::geometry::Topology;
        let mut r = crate::sampling::rng(4);
        let point = |r: &mut crate::sampling::Rng| -> Vec<f64> {
            (0..6)
                .map(|_| crate::sampling::unit(r) * 4.0 - 2.0)
                .collect()
        };
        // 1 to 5 eta columns, on a space with 0 to 3 periodic columns (the
        // moves' paths for a line, one circle, two, and more).
        for (k, circles) in (1..=5).flat_map(|k| (0..=3).map(move |c| (k, c))) {
            let eta: Vec<usize> = (0..k).map(|j| (2 * j + 1) % 6).collect();
            let mut one = Network::new(6, eta);
            if circles > 0 {
                let mut t = vec![Topology::Linear; 6];
                for &c in &[1, 4, 0][..circles] {
                    t[c] = Topology::periodic(1.5).unwrap();
                }
                one = one.with_space(ColumnSpace::new(t, vec![-2.0; 6]).unwrap());
            }
            for _ in 0..40 {
                one.add_node(&point(&mut r), None);
            }
            for _ in 0..80 {
                let (a, b) = (
                    crate::sampling::below(&mut r, 40),
                    crate::sampling::below(&mut r, 40),
                );
                one.connect(a, b);
            }
            let mut all = one.clone();
            for _ in 0..30 {
                let ids: Vec<u32> = (0..5)
                    .map(|_| crate::sampling::below(&mut r, 40) as u32)
                    .collect();
                let x = point(&mut r);
                // The oracle: each node by the path of any space and any
                // number of eta columns.
                let moves: Vec<(u32, f64)> = ids
                    .iter()
                    .map(|&i| (i, 0.1 + 0.1 * f64::from(i % 5)))
                    .collect();
                for &(i, rate) in &moves {
                    one.move_one(i as usize, &x, rate);
                }
                all.move_all_toward(&moves, &x);
                // A node's neighbours, read in place from its list.
                let c = crate::sampling::below(&mut r, 40);
                let x = point(&mut r);
                for n in one.neighbors(c).collect::<Vec<_>>() {
                    one.move_one(n, &x, 0.3);
                }
                all.move_neighbours_toward(c, &x, 0.3);
                // A winner, then its neighbours at their own rate.
                let c = crate::sampling::below(&mut r, 40);
                let x = point(&mut r);
                one.move_one(c, &x, 0.5);
                for n in one.neighbors(c).collect::<Vec<_>>() {
                    one.move_one(n, &x, 0.05);
                }
                all.move_winner_and_neighbours_toward(c, &x, 0.5, 0.05);
            }
            let bits = |n: &Network| {
                n.all_weights()
                    .iter()
                    .map(|v| v.to_bits())
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&one), bits(&all), "k {k}, {circles} periodic");
            assert!((0..40).all(|i| one.moves(i) == all.moves(i)), "k {k}");
            for _ in 0..50 {
                let q: Vec<f64> = (0..k)
                    .map(|_| crate::sampling::unit(&mut r) * 4.0 - 2.0)
                    .collect();
                assert_eq!(one.nearest_two(&q), all.nearest_two(&q), "k {k}");
            }
            all.check_invariants().unwrap();
        }
    }

    #[test]
    fn serials_follow_nodes_and_are_never_reused() {
        let mut net = square();
        assert_eq!(net.serials(), &[0, 1, 2, 3, 4]);
        // Node 4 takes id 1: its serial goes with it.
        net.remove_node(1);
        assert_eq!(net.serials(), &[0, 4, 2, 3]);
        net.add_node(&[5.0, 5.0], None);
        assert_eq!(net.serials(), &[0, 4, 2, 3, 5]);
        net.retain_nodes(&[true, false, true, true, true]);
        assert_eq!(net.serials(), &[0, 2, 3, 5]);
        net.add_node(&[6.0, 6.0], None);
        assert_eq!(net.serials()[4], 6);
    }

    #[test]
    fn edges_are_stored_once() {
        let mut net = square();
        assert_eq!(net.connect(1, 0), Some((0, false)));
        assert_eq!(net.connect(2, 2), None);
        assert_eq!(net.n_edges(), 5);
        assert_eq!(net.find_edge(4, 3), Some(4));
        assert!(net.disconnect(0, 1));
        assert!(!net.disconnect(0, 1));
        net.check_invariants().unwrap();
    }

    #[test]
    fn node_removal_keeps_ids_dense() {
        let mut net = square();
        net.remove_node(1);
        net.check_invariants().unwrap();
        assert_eq!(net.n_nodes(), 4);
        // Node 4 (pendant) took id 1.
        assert_eq!(net.weights(1), &[-1.0, 1.0]);
        assert!(net.find_edge(1, 3).is_some());
        assert_eq!(net.n_edges(), 3);
    }

    #[test]
    fn components_and_bridges() {
        let mut net = square();
        let mut scratch = BridgeScratch::default();
        let pendant = net.find_edge(3, 4).unwrap();
        assert!(net.is_bridge(pendant, &mut scratch));
        let cycle = net.find_edge(0, 1).unwrap();
        assert!(!net.is_bridge(cycle, &mut scratch));
        assert_eq!(net.components().1, 1);
        net.remove_edge(pendant);
        let (label, count) = net.components();
        assert_eq!(count, 2);
        assert_ne!(label[4], label[0]);
        assert_eq!(net.remove_isolated(), 1);
        net.check_invariants().unwrap();
        assert_eq!(net.n_nodes(), 4);
    }

    #[test]
    fn retain_preserves_order() {
        let mut net = square();
        net.retain_nodes(&[true, false, true, true, true]);
        net.check_invariants().unwrap();
        assert_eq!(net.edge_pairs(), vec![(1, 2), (0, 2), (2, 3)]);
    }

    #[test]
    fn random_churn_keeps_invariants() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(3);
        let mut net = Network::new(3, vec![0, 2]);
        for _ in 0..5000 {
            let n = net.n_nodes();
            match rng.random_range(0..6) {
                0 | 1 => {
                    let p: [f64; 3] = [rng.random(), rng.random(), rng.random()];
                    net.add_node(&p, None);
                }
                2 | 3 if n >= 2 => {
                    net.connect(rng.random_range(0..n), rng.random_range(0..n));
                }
                4 if net.n_edges() > 0 => net.remove_edge(rng.random_range(0..net.n_edges())),
                5 if n > 0 => {
                    let i = rng.random_range(0..n);
                    if rng.random_bool(0.5) {
                        net.remove_node(i);
                    } else {
                        net.move_toward(i, &[0.5, 0.5, 0.5], 0.3);
                    }
                }
                _ => {}
            }
        }
        net.check_invariants().unwrap();
        assert!(net.n_nodes() > 100);
    }
}
