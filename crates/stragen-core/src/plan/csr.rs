//! The map as a compressed adjacency (CSR) graph with one cost per edge,
//! built once per trained network and shared by every planner.

use super::landmarks::{LandmarkCache, Landmarks};
use crate::geometry::{sq_dist, Metric};
use crate::{Result, StragenError};

/// Largest number of nodes a [`CsrGraph`] holds: node ids are stored as
/// `u32`, and `u32::MAX` is reserved to mean "no node".
pub const MAX_NODES: usize = u32::MAX as usize - 1;

/// An undirected graph in compressed adjacency form: for each node, the
/// neighbours and the cost of the edge to each, in one contiguous array.
///
/// The neighbours of a node are listed in the order their edges appear in the
/// edge list the graph was built from; every "first on ties" rule of the
/// planners refers to this order. The graph also labels its connected
/// components, so a query between two components fails at once, and, when
/// built by [`CsrGraph::euclidean`] or [`CsrGraph::with_metric`], keeps the
/// nodes' coordinates on the cost columns (and their metric) for the A*
/// heuristic.
#[derive(Debug, Clone, PartialEq)]
pub struct CsrGraph {
    /// `offsets[v]..offsets[v + 1]` is node v's slice of `targets` and `costs`.
    offsets: Vec<usize>,
    targets: Vec<u32>,
    costs: Vec<f64>,
    /// Energy diffusion's `mu = 1 / (|N_n| + 1)` of each node.
    mu: Vec<f64>,
    component: Vec<u32>,
    n_components: usize,
    n_edges: usize,
    /// Row-major coordinates on the cost columns, and their count.
    coords: Option<(Vec<f64>, usize)>,
    /// The cost columns' metric when one is periodic; `None`: Euclidean.
    metric: Option<Metric>,
    /// The landmarks' lower bounds, computed on the first search that uses
    /// them.
    landmarks: LandmarkCache,
}

impl CsrGraph {
    /// Builds the graph of `n_nodes` nodes from an undirected edge list (each
    /// edge listed once, in either direction) and one cost per edge.
    ///
    /// Errors: [`StragenError::Shape`] when `costs` and `edges` differ in
    /// length; [`StragenError::UnknownNode`] for an endpoint `>= n_nodes`;
    /// [`StragenError::InvalidParameter`] for a self-loop, an edge listed twice,
    /// a negative cost or more than [`MAX_NODES`] nodes;
    /// [`StragenError::NonFinite`] for a NaN or infinite cost.
    pub fn new(n_nodes: usize, edges: &[(usize, usize)], costs: &[f64]) -> Result<CsrGraph> {
        if n_nodes > MAX_NODES {
            return Err(StragenError::param(
                "n_nodes",
                n_nodes,
                &format!("at most {MAX_NODES} nodes"),
            ));
        }
        if costs.len() != edges.len() {
            return Err(StragenError::Shape {
                what: "edge costs".into(),
                got: format!("{} values", costs.len()),
                expected: format!("{} values, one per edge", edges.len()),
            });
        }
        for (i, &c) in costs.iter().enumerate() {
            if !c.is_finite() {
                return Err(StragenError::NonFinite {
                    what: "edge costs".into(),
                    row: i,
                    col: 0,
                });
            }
            if c < 0.0 {
                return Err(StragenError::param(
                    "edge costs",
                    format!("{c} at edge {i}"),
                    "every cost >= 0",
                ));
            }
        }
        check_edges(n_nodes, edges)?;

        let mut offsets = vec![0usize; n_nodes + 1];
        for &(u, v) in edges {
            offsets[u + 1] += 1;
            offsets[v + 1] += 1;
        }
        for i in 0..n_nodes {
            offsets[i + 1] += offsets[i];
        }
        let slots = 2 * edges.len();
        let mut targets = vec![0u32; slots];
        let mut slot_costs = vec![0.0f64; slots];
        let mut cursor: Vec<usize> = offsets[..n_nodes].to_vec();
        for (&(u, v), &c) in edges.iter().zip(costs) {
            targets[cursor[u]] = v as u32;
            slot_costs[cursor[u]] = c;
            cursor[u] += 1;
            targets[cursor[v]] = u as u32;
            slot_costs[cursor[v]] = c;
            cursor[v] += 1;
        }

        // Each edge once: a neighbour seen twice in one node's list is a repeat.
        let mut mark = vec![u32::MAX; n_nodes];
        for x in 0..n_nodes {
            for &j in &targets[offsets[x]..offsets[x + 1]] {
                if mark[j as usize] == x as u32 {
                    return Err(StragenError::param(
                        "edges",
                        format!("({x}, {j}) listed more than once"),
                        "each undirected edge listed once",
                    ));
                }
                mark[j as usize] = x as u32;
            }
        }

        let mu = (0..n_nodes)
            .map(|v| 1.0 / ((offsets[v + 1] - offsets[v]) as f64 + 1.0))
            .collect();
        let (component, n_components) = label_components(&offsets, &targets);
        Ok(CsrGraph {
            offsets,
            targets,
            costs: slot_costs,
            mu,
            component,
            n_components,
            n_edges: edges.len(),
            coords: None,
            metric: None,
            landmarks: LandmarkCache::default(),
        })
    }

    /// The graph with every edge costing 1: the "hops" criterion.
    ///
    /// Errors as [`CsrGraph::new`].
    pub fn hops(n_nodes: usize, edges: &[(usize, usize)]) -> Result<CsrGraph> {
        CsrGraph::new(n_nodes, edges, &hop_costs(edges))
    }

    /// The graph whose edge costs are the Euclidean distances between the
    /// endpoints on the columns `cols` of the row-major node weights
    /// (`weights` holds one row of `dim` values per node, so the graph has
    /// `weights.len() / dim` nodes). It keeps the nodes' coordinates on those
    /// columns, which makes [`Method::AStar`](super::Method::AStar) available.
    ///
    /// Errors as [`euclidean_costs`] and [`CsrGraph::new`].
    pub fn euclidean(
        edges: &[(usize, usize)],
        weights: &[f64],
        dim: usize,
        cols: &[usize],
    ) -> Result<CsrGraph> {
        CsrGraph::with_metric(edges, weights, dim, cols, &Metric::euclidean(cols.len()))
    }

    /// The graph whose edge costs are the distances under `metric` (over
    /// the columns `cols`, in order) between the endpoints: on a periodic
    /// column the shorter arc, so an edge across the seam of a full-circle
    /// joint costs its short way round. It keeps the coordinates and the
    /// metric, and A* measures its heuristic with the same metric (still
    /// consistent: the metric obeys the triangle inequality and every edge
    /// costs the metric distance of its ends). A Euclidean metric gives
    /// [`CsrGraph::euclidean`]'s graph, bit for bit.
    ///
    /// Errors as [`metric_costs`] and [`CsrGraph::new`].
    pub fn with_metric(
        edges: &[(usize, usize)],
        weights: &[f64],
        dim: usize,
        cols: &[usize],
        metric: &Metric,
    ) -> Result<CsrGraph> {
        check_metric(metric, cols)?;
        let coords = gather_columns(weights, dim, cols)?;
        let k = cols.len();
        let costs = costs_from_coords(edges, &coords, k, metric)?;
        let mut graph = CsrGraph::new(coords.len() / k, edges, &costs)?;
        graph.coords = Some((coords, k));
        graph.metric = (!metric.is_euclidean()).then(|| metric.clone());
        Ok(graph)
    }

    /// The landmark table (computed on first use).
    pub(super) fn landmarks(&self) -> &Landmarks {
        self.landmarks.get(self)
    }

    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.mu.len()
    }

    /// Number of undirected edges.
    pub fn n_edges(&self) -> usize {
        self.n_edges
    }

    /// Number of neighbours of `node`; `None` for a node that does not exist.
    pub fn degree(&self, node: usize) -> Option<usize> {
        (node < self.n_nodes()).then(|| self.offsets[node + 1] - self.offsets[node])
    }

    /// The neighbours of `node` with the cost of the edge to each, in
    /// adjacency order; empty for a node that does not exist.
    pub fn neighbors(&self, node: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let (lo, hi) = if node < self.n_nodes() {
            (self.offsets[node], self.offsets[node + 1])
        } else {
            (0, 0)
        };
        self.targets[lo..hi]
            .iter()
            .zip(&self.costs[lo..hi])
            .map(|(&j, &c)| (j as usize, c))
    }

    /// The cost of the edge joining `u` and `v`, `None` when there is none.
    pub fn edge_cost(&self, u: usize, v: usize) -> Option<f64> {
        self.neighbors(u).find(|&(j, _)| j == v).map(|(_, c)| c)
    }

    /// The connected component `node` belongs to (components are numbered
    /// `0..n_components()` in order of their lowest node); `None` for a node
    /// that does not exist.
    pub fn component(&self, node: usize) -> Option<usize> {
        self.component.get(node).map(|&c| c as usize)
    }

    /// Number of connected components (an isolated node is one).
    pub fn n_components(&self) -> usize {
        self.n_components
    }

    /// The number of cost columns when the graph was built by
    /// [`CsrGraph::euclidean`] (A* is then available), else `None`.
    pub fn coord_dim(&self) -> Option<usize> {
        self.coords.as_ref().map(|(_, k)| *k)
    }

    // --- internals shared with the planners (ids already validated) ---

    #[inline(always)]
    pub(super) fn slots(&self, v: usize) -> (usize, usize) {
        (self.offsets[v], self.offsets[v + 1])
    }

    #[inline(always)]
    pub(super) fn targets(&self) -> &[u32] {
        &self.targets
    }

    #[inline(always)]
    pub(super) fn costs(&self) -> &[f64] {
        &self.costs
    }

    #[inline(always)]
    pub(super) fn mu(&self) -> &[f64] {
        &self.mu
    }

    pub(super) fn coords(&self) -> Option<(&[f64], usize)> {
        self.coords.as_ref().map(|(c, k)| (c.as_slice(), *k))
    }

    /// The cost columns' metric when it is not Euclidean.
    pub fn metric(&self) -> Option<&Metric> {
        self.metric.as_ref()
    }

    /// Checks that `node` exists.
    pub(super) fn check_node(&self, node: usize) -> Result<()> {
        if node < self.n_nodes() {
            Ok(())
        } else {
            Err(StragenError::UnknownNode {
                node,
                n_nodes: self.n_nodes(),
            })
        }
    }

    /// Checks that both nodes exist and lie in one component.
    pub(super) fn check_pair(&self, from: usize, to: usize) -> Result<()> {
        self.check_node(from)?;
        self.check_node(to)?;
        if self.component[from] == self.component[to] {
            Ok(())
        } else {
            Err(StragenError::Unreachable { from, to })
        }
    }
}

/// Edge costs of the "hops" criterion: 1 for every edge.
pub fn hop_costs(edges: &[(usize, usize)]) -> Vec<f64> {
    vec![1.0; edges.len()]
}

/// Edge costs of a distance criterion: for each edge, the Euclidean distance
/// between its endpoints on the columns `cols` of the row-major node weights
/// (`weights` holds one row of `dim` values per node).
///
/// Errors: [`StragenError::InvalidParameter`] for `dim == 0`, no columns or a
/// column `>= dim`; [`StragenError::Shape`] when `weights.len()` is not a
/// multiple of `dim`; [`StragenError::NonFinite`] for a NaN or infinite
/// weight on a cost column; [`StragenError::UnknownNode`] for an endpoint
/// beyond the last row.
pub fn euclidean_costs(
    edges: &[(usize, usize)],
    weights: &[f64],
    dim: usize,
    cols: &[usize],
) -> Result<Vec<f64>> {
    metric_costs(edges, weights, dim, cols, &Metric::euclidean(cols.len()))
}

/// Edge costs of a distance criterion under `metric` (over the columns
/// `cols`, in order): the shorter arc on a periodic column. A Euclidean
/// metric gives [`euclidean_costs`], bit for bit.
///
/// Errors as [`euclidean_costs`]; [`StragenError::Shape`] when the metric
/// does not have one column per entry of `cols`.
pub fn metric_costs(
    edges: &[(usize, usize)],
    weights: &[f64],
    dim: usize,
    cols: &[usize],
    metric: &Metric,
) -> Result<Vec<f64>> {
    check_metric(metric, cols)?;
    let coords = gather_columns(weights, dim, cols)?;
    costs_from_coords(edges, &coords, cols.len(), metric)
}

/// One metric column per cost column.
fn check_metric(metric: &Metric, cols: &[usize]) -> Result<()> {
    if metric.dim() == cols.len() {
        Ok(())
    } else {
        Err(StragenError::Shape {
            what: "metric".into(),
            got: format!("{} columns", metric.dim()),
            expected: format!("{} columns, one per cost column", cols.len()),
        })
    }
}

/// Endpoints in range, no self-loops.
fn check_edges(n_nodes: usize, edges: &[(usize, usize)]) -> Result<()> {
    for (i, &(u, v)) in edges.iter().enumerate() {
        for node in [u, v] {
            if node >= n_nodes {
                return Err(StragenError::UnknownNode { node, n_nodes });
            }
        }
        if u == v {
            return Err(StragenError::param(
                "edges",
                format!("({u}, {v}) at position {i}"),
                "edges that join two different nodes (no self-loops)",
            ));
        }
    }
    Ok(())
}

/// The columns `cols` of each row, packed row-major, after validation.
fn gather_columns(weights: &[f64], dim: usize, cols: &[usize]) -> Result<Vec<f64>> {
    if dim == 0 {
        return Err(StragenError::param("dim", dim, "at least 1 column"));
    }
    if !weights.len().is_multiple_of(dim) {
        return Err(StragenError::Shape {
            what: "node weights".into(),
            got: format!("{} values", weights.len()),
            expected: format!("a multiple of {dim} columns"),
        });
    }
    if cols.is_empty() {
        return Err(StragenError::param("cols", "[]", "at least one column"));
    }
    if let Some(&c) = cols.iter().find(|&&c| c >= dim) {
        return Err(StragenError::param(
            "cols",
            format!("{cols:?} (column {c})"),
            &format!("column indices below {dim}"),
        ));
    }
    let n = weights.len() / dim;
    let mut out = Vec::with_capacity(n * cols.len());
    for (row, w) in weights.chunks_exact(dim).enumerate() {
        for &c in cols {
            let x = w[c];
            if !x.is_finite() {
                return Err(StragenError::NonFinite {
                    what: "node weights".into(),
                    row,
                    col: c,
                });
            }
            out.push(x);
        }
    }
    Ok(out)
}

/// Edge lengths under `metric` over packed coordinates of `k` columns.
fn costs_from_coords(
    edges: &[(usize, usize)],
    coords: &[f64],
    k: usize,
    metric: &Metric,
) -> Result<Vec<f64>> {
    let n = coords.len() / k;
    check_edges(n, edges)?;
    let row = |u: usize| &coords[u * k..(u + 1) * k];
    Ok(edges
        .iter()
        .map(|&(u, v)| {
            if metric.is_euclidean() {
                sq_dist(row(u), row(v)).sqrt()
            } else {
                metric.sq_dist(row(u), row(v)).sqrt()
            }
        })
        .collect())
}

/// Component label of every node by breadth-first search, numbered in order
/// of each component's lowest node.
fn label_components(offsets: &[usize], targets: &[u32]) -> (Vec<u32>, usize) {
    let n = offsets.len() - 1;
    let mut label = vec![u32::MAX; n];
    let mut queue: Vec<u32> = Vec::new();
    let mut count = 0u32;
    for root in 0..n {
        if label[root] != u32::MAX {
            continue;
        }
        label[root] = count;
        queue.clear();
        queue.push(root as u32);
        let mut head = 0;
        while head < queue.len() {
            let v = queue[head] as usize;
            head += 1;
            for &j in &targets[offsets[v]..offsets[v + 1]] {
                if label[j as usize] == u32::MAX {
                    label[j as usize] = count;
                    queue.push(j);
                }
            }
        }
        count += 1;
    }
    (label, count as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adjacency_in_edge_order_with_costs() {
        let g = CsrGraph::new(4, &[(0, 1), (2, 0), (1, 2)], &[1.0, 2.0, 3.0]).unwrap();
        assert_eq!(g.n_nodes(), 4);
        assert_eq!(g.n_edges(), 3);
        assert_eq!(g.neighbors(0).collect::<Vec<_>>(), [(1, 1.0), (2, 2.0)]);
        assert_eq!(g.neighbors(2).collect::<Vec<_>>(), [(0, 2.0), (1, 3.0)]);
        assert_eq!(g.degree(3), Some(0));
        assert_eq!(g.degree(4), None);
        assert_eq!(g.neighbors(9).count(), 0);
        assert_eq!(g.edge_cost(1, 2), Some(3.0));
        assert_eq!(g.edge_cost(2, 1), Some(3.0));
        assert_eq!(g.edge_cost(0, 3), None);
        assert_eq!(g.n_components(), 2);
        assert_eq!(g.component(2), Some(0));
        assert_eq!(g.component(3), Some(1));
        assert_eq!(g.component(4), None);
        assert_eq!(g.coord_dim(), None);
    }

    #[test]
    fn rejects_bad_edges_and_costs() {
        let e = [(0, 1), (1, 2)];
        assert!(matches!(
            CsrGraph::new(3, &e, &[1.0]),
            Err(StragenError::Shape { .. })
        ));
        assert!(matches!(
            CsrGraph::new(2, &e, &[1.0, 1.0]),
            Err(StragenError::UnknownNode {
                node: 2,
                n_nodes: 2
            })
        ));
        assert!(matches!(
            CsrGraph::new(3, &[(0, 1), (1, 1)], &[1.0, 1.0]),
            Err(StragenError::InvalidParameter { .. })
        ));
        assert!(matches!(
            CsrGraph::new(3, &[(0, 1), (1, 0)], &[1.0, 1.0]),
            Err(StragenError::InvalidParameter { .. })
        ));
        assert!(matches!(
            CsrGraph::new(3, &e, &[1.0, -0.5]),
            Err(StragenError::InvalidParameter { .. })
        ));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(
                CsrGraph::new(3, &e, &[bad, 1.0]),
                Err(StragenError::NonFinite {
                    what: "edge costs".into(),
                    row: 0,
                    col: 0
                })
            );
        }
        assert!(CsrGraph::new(0, &[], &[]).is_ok());
        assert!(CsrGraph::new(3, &e, &[0.0, 0.0]).is_ok());
    }

    #[test]
    fn euclidean_costs_on_a_column_subset() {
        // Rows (x, junk, y): costs use columns 0 and 2 only.
        let w = [0.0, 99.0, 0.0, 3.0, -7.0, 4.0, 3.0, 1e9, 0.0];
        let e = [(0, 1), (1, 2), (2, 0)];
        assert_eq!(
            euclidean_costs(&e, &w, 3, &[0, 2]).unwrap(),
            [5.0, 4.0, 3.0]
        );
        let g = CsrGraph::euclidean(&e, &w, 3, &[0, 2]).unwrap();
        assert_eq!(g.n_nodes(), 3);
        assert_eq!(g.coord_dim(), Some(2));
        assert_eq!(g.edge_cost(1, 0), Some(5.0));
        assert_eq!(hop_costs(&e), [1.0, 1.0, 1.0]);
        assert_eq!(CsrGraph::hops(3, &e).unwrap().edge_cost(0, 1), Some(1.0));
    }

    #[test]
    fn periodic_costs_take_the_shorter_arc() {
        use crate::geometry::Topology;
        use std::f64::consts::TAU;
        // Rows (x, angle): 0-1 crosses the seam, 1-2 does not.
        let w = [0.0, 3.0, 0.0, -3.0, 1.0, -2.0];
        let e = [(0, 1), (1, 2)];
        let circle = Topology::periodic(TAU).unwrap();
        let m = Metric::new(vec![Topology::Linear, circle]);
        let c = metric_costs(&e, &w, 2, &[0, 1], &m).unwrap();
        assert!((c[0] - (TAU - 6.0)).abs() < 1e-12, "{c:?}");
        assert!((c[1] - 2f64.sqrt()).abs() < 1e-12);
        let g = CsrGraph::with_metric(&e, &w, 2, &[0, 1], &m).unwrap();
        assert_eq!(g.edge_cost(0, 1), Some(c[0]));
        assert_eq!(g.metric(), Some(&m));
        // A Euclidean metric is the Euclidean graph.
        let plain = Metric::euclidean(2);
        assert_eq!(
            CsrGraph::with_metric(&e, &w, 2, &[0, 1], &plain).unwrap(),
            CsrGraph::euclidean(&e, &w, 2, &[0, 1]).unwrap()
        );
        assert_eq!(euclidean_costs(&e, &w, 2, &[0, 1]).unwrap()[0], 6.0);
        let err = metric_costs(&e, &w, 2, &[0, 1], &Metric::euclidean(1)).unwrap_err();
        assert!(matches!(err, StragenError::Shape { .. }), "{err}");
    }

    #[test]
    fn euclidean_rejects_bad_input() {
        let w = [0.0, 0.0, 1.0, 1.0];
        let e = [(0, 1)];
        assert!(euclidean_costs(&e, &w, 0, &[0]).is_err());
        assert!(matches!(
            euclidean_costs(&e, &w, 3, &[0]),
            Err(StragenError::Shape { .. })
        ));
        assert!(euclidean_costs(&e, &w, 2, &[]).is_err());
        assert!(euclidean_costs(&e, &w, 2, &[2]).is_err());
        assert!(matches!(
            euclidean_costs(&[(0, 2)], &w, 2, &[0, 1]),
            Err(StragenError::UnknownNode { node: 2, .. })
        ));
        assert_eq!(
            euclidean_costs(&e, &[0.0, 0.0, 1.0, f64::NAN], 2, &[0, 1]),
            Err(StragenError::NonFinite {
                what: "node weights".into(),
                row: 1,
                col: 1
            })
        );
        // A NaN outside the cost columns does not matter.
        assert!(euclidean_costs(&e, &[0.0, 0.0, 1.0, f64::NAN], 2, &[0]).is_ok());
        assert!(CsrGraph::euclidean(&[(1, 1)], &w, 2, &[0, 1]).is_err());
    }
}
