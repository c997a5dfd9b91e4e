//! Dijkstra, A* and breadth-first search over a [`CsrGraph`], with the
//! [`Planner`]'s reusable scratch space.
//!
//! The heap holds `(key, node)` with the key an `f64 >= 0` as its bit
//! pattern (for non-negative floats the bit order is the numeric order).
//! Entries are never decreased in place: a better distance pushes a new entry
//! and the old one is skipped when popped (its key no longer matches).

use super::{astar_coords, CsrGraph, Planner, NONE};
use crate::index::sq_dist;
use crate::{Result, StragenError};
use std::cmp::Reverse;

/// The A* heuristic is shrunk by this factor so that rounding in the
/// distance computations can never make it overestimate.
const HEURISTIC_SHRINK: f64 = 1.0 - 1e-9;

impl Planner {
    /// Least-cost leg from `from` to `to` into `leg` (Dijkstra, or A* when
    /// `ASTAR`). Ids are valid and in one component.
    pub(super) fn search_leg<const ASTAR: bool>(
        &mut self,
        graph: &CsrGraph,
        from: usize,
        to: usize,
        leg: &mut Vec<usize>,
    ) -> Result<()> {
        let s = self.begin(graph.n_nodes());
        let coords = if ASTAR {
            astar_coords(graph)?
        } else {
            (&[][..], 1)
        };
        let (xy, k) = coords;
        let goal_xy = if ASTAR {
            &xy[to * k..(to + 1) * k]
        } else {
            &[][..]
        };
        let h = |v: usize| -> f64 {
            if ASTAR {
                sq_dist(&xy[v * k..(v + 1) * k], goal_xy).sqrt() * HEURISTIC_SHRINK
            } else {
                0.0
            }
        };
        let targets = graph.targets();
        let costs = graph.costs();
        let Planner {
            stamp,
            dist,
            hval,
            prev,
            heap,
            ..
        } = self;
        heap.clear();
        stamp[from] = s;
        dist[from] = 0.0;
        prev[from] = NONE;
        let h0 = h(from);
        if ASTAR {
            hval[from] = h0;
        }
        heap.push(Reverse((h0.to_bits(), from as u32)));
        let mut found = false;
        while let Some(Reverse((key, v))) = heap.pop() {
            let v = v as usize;
            let dv = dist[v];
            let f = if ASTAR { dv + hval[v] } else { dv };
            if key != f.to_bits() {
                continue; // stale: v was reached more cheaply since
            }
            if v == to {
                found = true;
                break;
            }
            let (lo, hi) = graph.slots(v);
            for p in lo..hi {
                let j = targets[p] as usize;
                let nd = dv + costs[p];
                if stamp[j] != s {
                    stamp[j] = s;
                    let hj = h(j);
                    if ASTAR {
                        hval[j] = hj;
                    }
                    dist[j] = nd;
                    prev[j] = v as u32;
                    heap.push(Reverse(((nd + hj).to_bits(), j as u32)));
                } else if nd < dist[j] {
                    dist[j] = nd;
                    prev[j] = v as u32;
                    let fj = if ASTAR { nd + hval[j] } else { nd };
                    heap.push(Reverse((fj.to_bits(), j as u32)));
                }
            }
        }
        if !found {
            return Err(StragenError::Unreachable { from, to });
        }
        trace_back(prev, from, to, leg);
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
        let s = self.begin(graph.n_nodes());
        let targets = graph.targets();
        let Planner {
            stamp, prev, order, ..
        } = self;
        order.clear();
        stamp[from] = s;
        prev[from] = NONE;
        order.push(from as u32);
        let mut head = 0;
        let mut found = from == to;
        'search: while head < order.len() && !found {
            let v = order[head] as usize;
            head += 1;
            let (lo, hi) = graph.slots(v);
            for &j in &targets[lo..hi] {
                let ju = j as usize;
                if stamp[ju] != s {
                    stamp[ju] = s;
                    prev[ju] = v as u32;
                    if ju == to {
                        found = true;
                        break 'search;
                    }
                    order.push(j);
                }
            }
        }
        if !found {
            return Err(StragenError::Unreachable { from, to });
        }
        trace_back(prev, from, to, leg);
        Ok(())
    }

    /// Least-cost distance from `source` to every node (Dijkstra over the
    /// whole component); `f64::INFINITY` for nodes in other components.
    ///
    /// Errors: [`StragenError::UnknownNode`] when `source` does not exist.
    pub fn distances(&mut self, graph: &CsrGraph, source: usize) -> Result<Vec<f64>> {
        graph.check_node(source)?;
        let s = self.begin(graph.n_nodes());
        let targets = graph.targets();
        let costs = graph.costs();
        let Planner {
            stamp, dist, heap, ..
        } = self;
        heap.clear();
        stamp[source] = s;
        dist[source] = 0.0;
        heap.push(Reverse((0f64.to_bits(), source as u32)));
        while let Some(Reverse((key, v))) = heap.pop() {
            let v = v as usize;
            let dv = dist[v];
            if key != dv.to_bits() {
                continue;
            }
            let (lo, hi) = graph.slots(v);
            for p in lo..hi {
                let j = targets[p] as usize;
                let nd = dv + costs[p];
                if stamp[j] != s || nd < dist[j] {
                    stamp[j] = s;
                    dist[j] = nd;
                    heap.push(Reverse((nd.to_bits(), j as u32)));
                }
            }
        }
        Ok((0..graph.n_nodes())
            .map(|v| {
                if stamp[v] == s {
                    dist[v]
                } else {
                    f64::INFINITY
                }
            })
            .collect())
    }
}

/// Follows predecessors from `to` back to `from`; writes the leg in order.
fn trace_back(prev: &[u32], from: usize, to: usize, leg: &mut Vec<usize>) {
    leg.clear();
    let mut v = to;
    leg.push(v);
    while v != from {
        let p = prev[v];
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
        p.current = u32::MAX - 2;
        for _ in 0..6 {
            assert_eq!(p.dijkstra(&g, 0, 2).unwrap().nodes, [0, 1, 2]);
            assert_eq!(p.bfs(&g, 2, 0).unwrap().nodes, [2, 1, 0]);
        }
        assert!(p.current < 20);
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
