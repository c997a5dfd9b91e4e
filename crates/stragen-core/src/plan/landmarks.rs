//! Lower bounds on the remaining cost of a search from a few landmark nodes
//! (ALT: A*, landmarks and the triangle inequality; Goldberg and Harrelson,
//! "Computing the shortest path: A* search meets graph theory", 2005).
//!
//! The graph is undirected with costs >= 0, so for a landmark `L` in the
//! component of `v` and `t`, `d(v, t) >= |d(L, t) - d(L, v)|`. The largest
//! such bound over the landmarks is a consistent A* heuristic for any cost
//! criterion, distances, hops or torques alike: the search returns a least
//! cost path, as Dijkstra's does, while settling far fewer nodes. The table
//! (one exact distance per node and landmark) is computed once per graph,
//! on the first search that uses it.
//!
//! Landmarks are picked by farthest-point selection: each component of at
//! least [`MIN_COMPONENT`] nodes first gets one, then each new landmark is
//! the node farthest from the landmarks so far (least id on ties), which puts
//! them on the periphery where the bounds are tight.

use super::{CsrGraph, Planner};
use std::sync::OnceLock;

/// Landmarks per graph: one table row (64 bytes) a node.
pub(super) const COUNT: usize = 8;

/// Components smaller than this get no landmark (their searches are short).
const MIN_COMPONENT: usize = 64;

/// Relative shrink of every bound, far above the rounding of the distances.
const SHRINK: f64 = 1.0 - 1e-9;

/// The distances from each landmark, node-major.
#[derive(Debug, Clone)]
pub(super) struct Landmarks {
    /// `dist[v * COUNT + i]`: distance from landmark `i` to node `v`;
    /// infinite when `v` lies in another component (or `i` is unused).
    dist: Vec<f64>,
    /// Absolute slack taken off every bound: rounding of the largest
    /// distance.
    slack: f64,
}

impl Landmarks {
    /// The table of `graph` (exact single-source searches from each
    /// landmark, with `planner`'s scratch space).
    pub(super) fn new(graph: &CsrGraph, planner: &mut Planner) -> Landmarks {
        let n = graph.n_nodes();
        let mut size = vec![0usize; graph.n_components()];
        for v in 0..n {
            if let Some(c) = graph.component(v) {
                size[c] += 1;
            }
        }
        let eligible = |v: usize| graph.component(v).is_some_and(|c| size[c] >= MIN_COMPONENT);
        let mut dist = vec![f64::INFINITY; n * COUNT];
        // Distance from each node to its nearest landmark (infinite: none yet
        // in its component).
        let mut near = vec![f64::INFINITY; n];
        let mut largest = 0.0f64;
        for i in 0..COUNT {
            let mut pick = None;
            let mut far = -1.0;
            for v in (0..n).filter(|&v| eligible(v)) {
                if near[v] > far {
                    (pick, far) = (Some(v), near[v]);
                }
            }
            let Some(mut l) = pick.filter(|_| far > 0.0) else {
                break;
            };
            if far == f64::INFINITY {
                // A component's first landmark: the node farthest from its
                // least id, on the periphery too.
                let Ok(d) = planner.distances(graph, l) else {
                    break;
                };
                l = farthest(&d, l);
            }
            let Ok(d) = planner.distances(graph, l) else {
                break;
            };
            for (v, &dv) in d.iter().enumerate() {
                dist[v * COUNT + i] = dv;
                if dv.is_finite() {
                    near[v] = near[v].min(dv);
                    largest = largest.max(dv);
                }
            }
        }
        Landmarks {
            dist,
            slack: largest * 1e-12,
        }
    }

    /// A lower bound on the least cost from `v` to `t` (0 when no landmark
    /// shares their component).
    #[inline(always)]
    pub(super) fn bound(&self, v: usize, t: usize) -> f64 {
        let dv = &self.dist[v * COUNT..v * COUNT + COUNT];
        let dt = &self.dist[t * COUNT..t * COUNT + COUNT];
        let mut h = 0.0f64;
        for i in 0..COUNT {
            // Two infinities give NaN, which `max` passes over.
            h = h.max((dt[i] - dv[i]).abs());
        }
        (h * SHRINK - self.slack).max(0.0)
    }
}

/// The node of largest finite distance in `d`, least id on ties (`start`
/// when every other is infinite).
fn farthest(d: &[f64], start: usize) -> usize {
    let mut best = (start, 0.0);
    for (v, &dv) in d.iter().enumerate() {
        if dv.is_finite() && dv > best.1 {
            best = (v, dv);
        }
    }
    best.0
}

/// The landmark table of a graph, computed on first use. A cache of the
/// graph's own data, so it takes no part in comparing graphs.
#[derive(Debug, Clone, Default)]
pub(super) struct LandmarkCache(OnceLock<Landmarks>);

impl PartialEq for LandmarkCache {
    fn eq(&self, _: &LandmarkCache) -> bool {
        true
    }
}

impl LandmarkCache {
    /// The table of `graph`, the graph that holds this cache.
    pub(super) fn get(&self, graph: &CsrGraph) -> &Landmarks {
        self.0
            .get_or_init(|| Landmarks::new(graph, &mut Planner::with_capacity(graph.n_nodes())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    /// Points in two clusters far apart plus a few strays, each joined to
    /// its 3 nearest within its cluster: two large components and small
    /// ones. Costs are multiples of 0.5 (zero included), so sums are exact
    /// and ties are many.
    fn graph(rng: &mut Xoshiro256PlusPlus, n: usize) -> CsrGraph {
        let pts: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let dx = match i % 7 {
                    0..=3 => 0.0,
                    4..=5 => 10.0,
                    _ => 20.0 + i as f64,
                };
                (dx + rng.random::<f64>(), rng.random::<f64>())
            })
            .collect();
        let mut edges = std::collections::BTreeSet::new();
        for i in 0..n {
            let mut near: Vec<(f64, usize)> = (0..n)
                .filter(|&j| j != i)
                .map(|j| ((pts[i].0 - pts[j].0).hypot(pts[i].1 - pts[j].1), j))
                .filter(|&(d, _)| d < 2.0)
                .collect();
            near.sort_by(|a, b| a.0.total_cmp(&b.0));
            for &(_, j) in near.iter().take(3) {
                edges.insert((i.min(j), i.max(j)));
            }
        }
        let edges: Vec<(usize, usize)> = edges.into_iter().collect();
        let costs: Vec<f64> = edges
            .iter()
            .map(|_| rng.random_range(0..5) as f64 * 0.5)
            .collect();
        CsrGraph::new(n, &edges, &costs).unwrap()
    }

    #[test]
    fn bounds_never_exceed_the_least_cost() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
        let mut p = Planner::new();
        for _ in 0..6 {
            let n = rng.random_range(150..400);
            let g = graph(&mut rng, n);
            let table = Landmarks::new(&g, &mut p);
            let mut used = 0;
            for t in (0..n).step_by(7) {
                let d = p.distances(&g, t).unwrap();
                for (v, &dv) in d.iter().enumerate() {
                    let b = table.bound(v, t);
                    assert!(b >= 0.0 && (b <= dv || dv.is_infinite() && b == 0.0));
                    used += usize::from(b > 0.0);
                }
            }
            // The bounds are not all zero: the table guides.
            assert!(used > n, "{used} positive bounds");
        }
    }

    /// Dijkstra and A* guided by the landmarks find paths of the least cost
    /// the unguided search finds, also between nodes of small components
    /// (no landmark: no guidance) and from a node to itself.
    #[test]
    fn guided_searches_find_least_cost_paths() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(12);
        let mut p = Planner::new();
        let mut guided = 0;
        for _ in 0..8 {
            let n = rng.random_range(150..400);
            let g = graph(&mut rng, n);
            let len = |leg: &[usize]| -> f64 {
                leg.windows(2)
                    .map(|w| g.edge_cost(w[0], w[1]).unwrap())
                    .sum()
            };
            for _ in 0..60 {
                let (s, t) = (rng.random_range(0..n), rng.random_range(0..n));
                let (mut plain, mut alt) = (Vec::new(), Vec::new());
                let a = p.search_leg::<false, false>(&g, s, t, &mut plain);
                let b = p.search_leg::<false, true>(&g, s, t, &mut alt);
                assert_eq!(a.is_ok(), b.is_ok());
                if a.is_ok() {
                    assert_eq!(len(&plain), len(&alt), "{s} -> {t}");
                    assert_eq!((alt[0], alt[alt.len() - 1]), (s, t));
                    guided += usize::from(g.landmarks().bound(s, t) > 0.0);
                }
            }
        }
        assert!(guided > 100, "{guided} guided queries");
    }
}
