//! Dijkstra, A* and breadth-first search over a [`CsrGraph`], with the
//! [`Planner`]'s reusable scratch space.
//!
//! A better distance pushes a new heap entry; a node is settled the first
//! time it is popped and later entries for it are skipped. A settled node's
//! label and predecessor are final, so predecessor chains never change.
//! [`Method::Dijkstra`](super::Method::Dijkstra) and
//! [`Method::AStar`](super::Method::AStar) are guided by landmark bounds
//! (`landmarks.rs`) on graphs of up to 2^20 nodes; on larger ones Dijkstra
//! searches from both ends at once. The unguided one-sided search
//! (`search_leg::<false, false>`) is their twin in the tests.

use super::{astar_coords, CsrGraph, Planner, SearchNode, NONE};
use crate::geometry::sq_dist;
use crate::{Result, StragenError};

/// The A* heuristic is shrunk by this factor so that rounding in the
/// distance computations can never make it overestimate.
const HEURISTIC_SHRINK: f64 = 1.0 - 1e-9;

impl Planner {
    /// Least-cost leg from `from` to `to` into `leg`: Dijkstra, or A*
    /// guided by the straight-line distance on the cost columns when
    /// `ASTAR`, and by the landmarks' bounds when `ALT` (the larger of the
    /// two when both). Ids are valid and in one component.
    pub(super) fn search_leg<const ASTAR: bool, const ALT: bool>(
        &mut self,
        graph: &CsrGraph,
        from: usize,
        to: usize,
        leg: &mut Vec<usize>,
    ) -> Result<()> {
        let seen = self.begin(graph.n_nodes());
        let settled = seen + 1;
        let (xy, k) = if ASTAR {
            astar_coords(graph)?
        } else {
            (&[][..], 1)
        };
        let goal_xy = if ASTAR {
            &xy[to * k..(to + 1) * k]
        } else {
            &[][..]
        };
        let landmarks = ALT.then(|| graph.landmarks());
        // The distance the costs are measured with (the shorter arc on a
        // periodic column): a consistent heuristic either way.
        let metric = graph.metric();
        let h = |v: usize| -> f64 {
            let straight = if ASTAR {
                let p = &xy[v * k..(v + 1) * k];
                let sq = match metric {
                    None => sq_dist(p, goal_xy),
                    Some(m) => m.sq_dist(p, goal_xy),
                };
                sq.sqrt() * HEURISTIC_SHRINK
            } else {
                0.0
            };
            match landmarks {
                Some(l) => straight.max(l.bound(v, to)),
                None => straight,
            }
        };
        let guided = ASTAR || ALT;
        let targets = graph.targets();
        let costs = graph.costs();
        let Planner {
            search, hval, heap, ..
        } = self;
        heap.clear();
        search[from] = SearchNode {
            dist: 0.0,
            prev: NONE,
            stamp: seen,
        };
        heap.push(h(from), from as u32);
        let mut found = false;
        while let Some((_, v)) = heap.pop() {
            let v = v as usize;
            let node = &mut search[v];
            if node.stamp == settled {
                continue;
            }
            node.stamp = settled;
            let dv = node.dist;
            if v == to {
                found = true;
                break;
            }
            let (lo, hi) = graph.slots(v);
            for (&j, &c) in targets[lo..hi].iter().zip(&costs[lo..hi]) {
                let ju = j as usize;
                let nd = dv + c;
                let sj = &mut search[ju];
                if sj.stamp == settled {
                    continue;
                }
                if sj.stamp != seen {
                    *sj = SearchNode {
                        dist: nd,
                        prev: v as u32,
                        stamp: seen,
                    };
                    let hj = h(ju);
                    if guided {
                        hval[ju] = hj;
                    }
                    heap.push(nd + hj, j);
                } else if nd < sj.dist {
                    sj.dist = nd;
                    sj.prev = v as u32;
                    let f = if guided { nd + hval[ju] } else { nd };
                    heap.push(f, j);
                }
            }
        }
        if !found {
            return Err(StragenError::Unreachable { from, to });
        }
        trace_back(search, from, to, leg);
        Ok(())
    }

    /// Least-cost leg from `from` to `to` into `leg` by bidirectional
    /// Dijkstra: the side with the shorter queue settles next (measured
    /// faster than balancing by least key);
    /// every improved label is checked against the other side's label of the
    /// same node for the best meeting; the search stops once the two least
    /// keys add up to at least the best meeting. Ids are valid and in one
    /// component.
    pub(super) fn bidirectional_leg(
        &mut self,
        graph: &CsrGraph,
        from: usize,
        to: usize,
        leg: &mut Vec<usize>,
    ) -> Result<()> {
        leg.clear();
        if from == to {
            leg.push(from);
            return Ok(());
        }
        let seen = self.begin(graph.n_nodes());
        let settled = seen + 1;
        let targets = graph.targets();
        let costs = graph.costs();
        let Planner {
            bi, heap, heap_b, ..
        } = self;
        heap.clear();
        heap_b.clear();
        let root = SearchNode {
            dist: 0.0,
            prev: NONE,
            stamp: seen,
        };
        bi[from][0] = root;
        bi[to][1] = root;
        heap.push(0.0, from as u32);
        heap_b.push(0.0, to as u32);
        let mut best = f64::INFINITY;
        let mut meet = NONE;
        while let (Some(kf), Some(kb)) = (heap.peek_key(), heap_b.peek_key()) {
            if kf + kb >= best {
                break;
            }
            let side = usize::from(heap.len() > heap_b.len());
            let queue = if side == 0 { &mut *heap } else { &mut *heap_b };
            let Some((_, v)) = queue.pop() else { break };
            let v = v as usize;
            if bi[v][side].stamp == settled {
                continue;
            }
            bi[v][side].stamp = settled;
            let dv = bi[v][side].dist;
            let (lo, hi) = graph.slots(v);
            for (&j, &c) in targets[lo..hi].iter().zip(&costs[lo..hi]) {
                let nd = dv + c;
                let node = &mut bi[j as usize];
                let sj = node[side];
                if sj.stamp == settled || (sj.stamp == seen && nd >= sj.dist) {
                    continue;
                }
                node[side] = SearchNode {
                    dist: nd,
                    prev: v as u32,
                    stamp: seen,
                };
                queue.push(nd, j);
                let o = node[1 - side];
                // Seen or settled by the other side.
                if o.stamp | 1 == settled && nd + o.dist < best {
                    best = nd + o.dist;
                    meet = j;
                }
            }
        }
        if meet == NONE {
            return Err(StragenError::Unreachable { from, to });
        }
        // From the meeting node back to `from`, then on to `to`.
        let meet = meet as usize;
        let mut v = meet;
        leg.push(v);
        while v != from && bi[v][0].prev != NONE {
            v = bi[v][0].prev as usize;
            leg.push(v);
        }
        leg.reverse();
        let mut v = meet;
        while v != to && bi[v][1].prev != NONE {
            v = bi[v][1].prev as usize;
            leg.push(v);
        }
        Ok(())
    }

    /// Fewest-hops leg from `from` to `to` into `leg` by breadth-first search.
    pub(super) fn bfs_leg(
        &mut self,
        graph: &CsrGraph,
        from: usize,
        to: usize,
        leg: &mut Vec<usize>,
    ) -> Result<()> {
        let seen = self.begin(graph.n_nodes());
        let targets = graph.targets();
        let Planner { search, queue, .. } = self;
        queue.clear();
        search[from].stamp = seen;
        search[from].prev = NONE;
        queue.push(from as u32);
        let mut head = 0;
        let mut found = from == to;
        'search: while head < queue.len() && !found {
            let v = queue[head];
            head += 1;
            let (lo, hi) = graph.slots(v as usize);
            for &j in &targets[lo..hi] {
                let sj = &mut search[j as usize];
                if sj.stamp != seen {
                    sj.stamp = seen;
                    sj.prev = v;
                    if j as usize == to {
                        found = true;
                        break 'search;
                    }
                    queue.push(j);
                }
            }
        }
        if !found {
            return Err(StragenError::Unreachable { from, to });
        }
        trace_back(search, from, to, leg);
        Ok(())
    }

    /// Least-cost distance from `source` to every node (Dijkstra over the
    /// whole component); `f64::INFINITY` for nodes in other components.
    ///
    /// Errors: [`StragenError::UnknownNode`] when `source` does not exist.
    pub fn distances(&mut self, graph: &CsrGraph, source: usize) -> Result<Vec<f64>> {
        graph.check_node(source)?;
        let seen = self.begin(graph.n_nodes());
        let settled = seen + 1;
        let targets = graph.targets();
        let costs = graph.costs();
        let Planner { search, heap, .. } = self;
        heap.clear();
        search[source] = SearchNode {
            dist: 0.0,
            prev: NONE,
            stamp: seen,
        };
        heap.push(0.0, source as u32);
        while let Some((_, v)) = heap.pop() {
            let v = v as usize;
            if search[v].stamp == settled {
                continue;
            }
            search[v].stamp = settled;
            let dv = search[v].dist;
            let (lo, hi) = graph.slots(v);
            for (&j, &c) in targets[lo..hi].iter().zip(&costs[lo..hi]) {
                let nd = dv + c;
                let sj = &mut search[j as usize];
                if sj.stamp != settled && (sj.stamp != seen || nd < sj.dist) {
                    sj.stamp = seen;
                    sj.dist = nd;
                    heap.push(nd, j);
                }
            }
        }
        Ok(search[..graph.n_nodes()]
            .iter()
            .map(|s| {
                if s.stamp == settled {
                    s.dist
                } else {
                    f64::INFINITY
                }
            })
            .collect())
    }
}

/// Follows predecessors from `to` back to `from`; writes the leg in order.
fn trace_back(search: &[SearchNode], from: usize, to: usize, leg: &mut Vec<usize>) {
    leg.clear();
    let mut v = to;
    leg.push(v);
    while v != from {
        let p = search[v].prev;
        if p == NONE {
            break; // cannot happen for a node the search reached
        }
        v = p as usize;
        leg.push(v);
    }
    leg.reverse();
}

#[cfg(test)]
mod tests {
    use super::super::{CsrGraph, Method, Planner};

    #[test]
    fn dijkstra_prefers_cheap_detours_and_bfs_fewer_hops() {
        // 0 -1- 1 -1- 2 and a direct expensive edge 0 -5- 2.
        let g = CsrGraph::new(3, &[(0, 1), (1, 2), (0, 2)], &[1.0, 1.0, 5.0]).unwrap();
        let mut p = Planner::new();
        let d = p.dijkstra(&g, 0, 2).unwrap();
        assert_eq!(d.nodes, [0, 1, 2]);
        assert_eq!(d.length, 2.0);
        assert_eq!(d.diffusion, None);
        let b = p.bfs(&g, 0, 2).unwrap();
        assert_eq!(b.nodes, [0, 2]);
        assert_eq!(b.length, 5.0);
        assert_eq!(p.distances(&g, 0).unwrap(), [0.0, 1.0, 2.0]);
    }

    #[test]
    fn bidirectional_equals_one_sided_dijkstra() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(3);
        let mut p = Planner::new();
        for _ in 0..200 {
            let n = rng.random_range(2..40);
            let mut edges = Vec::new();
            for u in 0..n {
                for v in u + 1..n {
                    if rng.random_range(0..n) < 3 {
                        edges.push((u, v));
                    }
                }
            }
            let costs: Vec<f64> = edges
                .iter()
                .map(|_| (rng.random_range(0..4) as f64) * 0.5)
                .collect();
            let g = CsrGraph::new(n, &edges, &costs).unwrap();
            let (s, t) = (rng.random_range(0..n), rng.random_range(0..n));
            let mut one = Vec::new();
            let mut two = Vec::new();
            let a = p.search_leg::<false, false>(&g, s, t, &mut one);
            let b = p.bidirectional_leg(&g, s, t, &mut two);
            assert_eq!(a.is_ok(), b.is_ok());
            if a.is_ok() {
                let len = |leg: &[usize]| -> f64 {
                    leg.windows(2)
                        .map(|w| g.edge_cost(w[0], w[1]).unwrap())
                        .sum()
                };
                assert_eq!(len(&one), len(&two), "{s} -> {t}: {one:?} vs {two:?}");
                assert_eq!((two[0], two[two.len() - 1]), (s, t));
            }
        }
    }

    #[test]
    fn astar_needs_coordinates() {
        let g = CsrGraph::hops(2, &[(0, 1)]).unwrap();
        let mut p = Planner::new();
        assert!(p.astar(&g, 0, 1).is_err());
        assert!(p.plan(&g, Method::AStar, 0, 0, &[]).is_err());
    }

    #[test]
    fn stamps_survive_wraparound() {
        let g = CsrGraph::hops(3, &[(0, 1), (1, 2)]).unwrap();
        let mut p = Planner::with_capacity(3);
        p.current = u32::MAX - 7;
        for _ in 0..6 {
            assert_eq!(p.dijkstra(&g, 0, 2).unwrap().nodes, [0, 1, 2]);
            assert_eq!(p.bfs(&g, 2, 0).unwrap().nodes, [2, 1, 0]);
        }
        assert!(p.current < 100, "the stamp wrapped around");
    }

    #[test]
    fn zero_cost_edges() {
        let g = CsrGraph::new(4, &[(0, 1), (1, 2), (2, 3), (0, 3)], &[0.0, 0.0, 0.0, 0.0]).unwrap();
        let mut p = Planner::new();
        let d = p.dijkstra(&g, 0, 2).unwrap();
        assert_eq!(d.length, 0.0);
        assert_eq!(d.nodes.len(), 3);
    }
}
