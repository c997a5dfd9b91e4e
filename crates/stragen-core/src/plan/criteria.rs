//! Planning on a trained model: edge costs by criterion, start/goal/via
//! targets resolved to nodes (the thesis's pattern completion), and batches.

use super::{plan_batch, CsrGraph, Method, Path, PlanBatch, Planner};
use crate::index::Index;
use crate::layout::{select_cols, Layout};
use crate::models::Model;
use crate::progress::Progress;
use crate::{Result, StragenError};

/// Pairs `plan_many` plans between two progress reports (and Ctrl-C checks).
pub const PLAN_BLOCK: usize = 4096;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// Where a plan starts, ends or passes.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// A node id of the map.
    Node(usize),
    /// A full state (length D, raw units): the node nearest on the model's
    /// neighbourhood columns.
    State(Vec<f64>),
    /// Values of some groups, e.g. only an effector position: the node
    /// nearest on those groups' columns, in raw units.
    Groups(Vec<(String, Vec<f64>)>),
}

/// A trained map ready for planning. Graphs are built once per criterion and
/// cached; the planner is safe to share between threads.
#[derive(Debug)]
pub struct MapPlanner {
    nodes: Vec<f64>,
    dim: usize,
    layout: Layout,
    edges: Vec<(usize, usize)>,
    /// Nearest-node search on the model's own neighbourhood (learning units).
    eta: Vec<usize>,
    eta_index: Index,
    scale: crate::normalize::MinMax,
    graphs: Mutex<HashMap<String, Arc<CsrGraph>>>,
    indexes: Mutex<HashMap<Vec<usize>, Arc<Index>>>,
    /// Planners kept for single queries: sizing a fresh one (zeroing its
    /// scratch arrays) cost about as much as a search on a thesis-size map.
    /// A planner's scratch never changes a result.
    spare: Mutex<Vec<Planner>>,
}

impl MapPlanner {
    /// A planner over the trained network of `model`.
    pub fn new(model: &dyn Model) -> Result<MapPlanner> {
        let (Some(net), Some(layout)) = (model.network(), model.layout()) else {
            return Err(StragenError::EmptyData(
                "the model is not trained yet: call fit first".into(),
            ));
        };
        if net.n_nodes() == 0 {
            return Err(StragenError::EmptyData("the map has no node".into()));
        }
        let scale = model
            .scale()
            .cloned()
            .unwrap_or_else(|| crate::normalize::MinMax::identity(net.dim()));
        // Learning units: a periodic column's period is scaled with it.
        let mut eta_index = Index::with_metric(scale.metric(layout, net.eta()));
        for i in 0..net.n_nodes() {
            eta_index.push(net.eta_point(i));
        }
        Ok(MapPlanner {
            nodes: model.nodes_raw(),
            dim: net.dim(),
            layout: layout.clone(),
            edges: net.edge_pairs(),
            eta: net.eta().to_vec(),
            eta_index,
            scale,
            graphs: Mutex::new(HashMap::new()),
            indexes: Mutex::new(HashMap::new()),
            spare: Mutex::new(Vec::new()),
        })
    }

    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.nodes.len() / self.dim
    }

    /// The cost of every edge under `criterion`, in the order of the
    /// network's edge list (what interop exports as edge weights).
    pub fn edge_costs(&self, criterion: &str) -> Result<Vec<f64>> {
        let graph = self.graph(criterion)?;
        Ok(self
            .edges
            .iter()
            .map(|&(a, b)| graph.edge_cost(a, b).unwrap_or(f64::NAN))
            .collect())
    }

    /// The criterion used when the caller names none: the thesis's DE,
    /// `"effector"`, when the map has that group, else `"hops"`.
    pub fn default_criterion(&self) -> &'static str {
        if self.layout.cols("effector").is_ok() {
            "effector"
        } else {
            "hops"
        }
    }

    /// The graph whose edge costs follow `criterion`: a group name (the
    /// distance between the ends on that group's columns, raw units; on a
    /// periodic column, a full-circle joint, the shorter arc) or `"hops"`
    /// (one per edge).
    pub fn graph(&self, criterion: &str) -> Result<Arc<CsrGraph>> {
        let mut cache = self.graphs.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(g) = cache.get(criterion) {
            return Ok(g.clone());
        }
        let graph = if criterion == "hops" {
            CsrGraph::hops(self.n_nodes(), &self.edges)?
        } else {
            let cols = self.layout.cols(criterion)?;
            let metric = self.layout.metric(&cols);
            CsrGraph::with_metric(&self.edges, &self.nodes, self.dim, &cols, &metric)?
        };
        let graph = Arc::new(graph);
        cache.insert(criterion.to_string(), graph.clone());
        Ok(graph)
    }

    fn group_index(&self, cols: &[usize]) -> Arc<Index> {
        let mut cache = self.indexes.lock().unwrap_or_else(|p| p.into_inner());
        cache
            .entry(cols.to_vec())
            .or_insert_with(|| {
                // Raw units: wrap-around on the full-circle joints.
                let mut idx = Index::with_metric(self.layout.metric(cols));
                for p in select_cols(&self.nodes, self.dim, cols).chunks_exact(cols.len()) {
                    idx.push(p);
                }
                Arc::new(idx)
            })
            .clone()
    }

    /// The node a target stands for.
    pub fn resolve(&self, target: &Target) -> Result<usize> {
        match target {
            Target::Node(n) => {
                if *n < self.n_nodes() {
                    Ok(*n)
                } else {
                    Err(StragenError::UnknownNode {
                        node: *n,
                        n_nodes: self.n_nodes(),
                    })
                }
            }
            Target::State(x) => {
                if x.len() != self.dim {
                    return Err(StragenError::Shape {
                        what: "target state".into(),
                        got: format!("{} values", x.len()),
                        expected: format!(
                            "{} (one per column) or a {{group: values}} dict",
                            self.dim
                        ),
                    });
                }
                crate::error::check_finite("target state", x, self.dim)?;
                let q: Vec<f64> = self
                    .eta
                    .iter()
                    .map(|&c| self.scale.forward_value(c, x[c]))
                    .collect();
                Ok(self.eta_index.nearest(&q).map_or(0, |(i, _)| i))
            }
            Target::Groups(groups) => {
                if groups.is_empty() {
                    return Err(StragenError::param("target", "{}", "at least one group"));
                }
                let mut cols = Vec::new();
                let mut values = Vec::new();
                for (name, v) in groups {
                    let c = self.layout.cols(name)?;
                    if c.len() != v.len() {
                        return Err(StragenError::Shape {
                            what: format!("target group {name:?}"),
                            got: format!("{} values", v.len()),
                            expected: format!("{} (the group's columns)", c.len()),
                        });
                    }
                    crate::error::check_finite(
                        &format!("target group {name:?}"),
                        v,
                        v.len().max(1),
                    )?;
                    cols.extend(c);
                    values.extend_from_slice(v);
                }
                let idx = self.group_index(&cols);
                Ok(idx.nearest(&values).map_or(0, |(i, _)| i))
            }
        }
    }

    /// Plans from `start` to `goal` through `via`, in order.
    ///
    /// `progress(legs done, legs)` is called after each leg; returning
    /// `false` interrupts.
    pub fn plan(
        &self,
        start: &Target,
        goal: &Target,
        via: &[Target],
        method: Method,
        criterion: &str,
        progress: Progress<'_>,
    ) -> Result<Path> {
        let graph = self.graph(criterion)?;
        let s = self.resolve(start)?;
        let g = self.resolve(goal)?;
        let v = via
            .iter()
            .map(|t| self.resolve(t))
            .collect::<Result<Vec<_>>>()?;
        let spare = || self.spare.lock().unwrap_or_else(|p| p.into_inner());
        let taken = spare().pop();
        let mut planner = taken.unwrap_or_else(|| Planner::with_capacity(self.n_nodes()));
        let path = planner.plan_with_progress(&graph, method, s, g, &v, progress);
        spare().push(planner);
        path
    }

    /// Plans every `(start, goal)` pair in parallel; results in input order,
    /// the same at any thread count. The criterion and every target are
    /// checked first (an unknown group or a malformed target fails the whole
    /// call); then each pair succeeds or fails on its own in the batch.
    ///
    /// Pairs are planned in blocks of [`PLAN_BLOCK`], `progress(done,
    /// total)` between blocks (returning `false` interrupts); blocks change
    /// no result.
    pub fn plan_many(
        &self,
        pairs: &[(Target, Target)],
        method: Method,
        criterion: &str,
        progress: Progress<'_>,
    ) -> Result<PlanBatch> {
        let graph = self.graph(criterion)?;
        // A method that cannot run on this graph fails the call, not each pair.
        if method == Method::AStar {
            super::astar_coords(&graph)?;
        }
        let mut queries = Vec::with_capacity(pairs.len());
        for (a, b) in pairs {
            queries.push((self.resolve(a)?, self.resolve(b)?));
        }
        let mut results = Vec::with_capacity(queries.len());
        for block in queries.chunks(PLAN_BLOCK) {
            results.extend(plan_batch(&graph, method, block).results);
            if !progress(results.len(), queries.len()) {
                return Err(StragenError::Interrupted);
            }
        }
        Ok(PlanBatch { results })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Column, Topology};
    use crate::layout::Group;
    use std::f64::consts::TAU;

    /// A planner over raw `nodes` (x, y, theta1, theta2) with `edges`, both
    /// angles full-circle joints, searched on `eta` in units of `scale`.
    fn planner(
        nodes: Vec<f64>,
        edges: Vec<(usize, usize)>,
        eta: Vec<usize>,
        scale: crate::normalize::MinMax,
    ) -> MapPlanner {
        let g = |name: &str, cols: &[usize]| Group {
            name: name.into(),
            cols: cols.to_vec(),
        };
        let rad = Column {
            unit: "rad".into(),
            topology: Topology::periodic(TAU).unwrap(),
        };
        let layout = Layout::new(4, vec![g("effector", &[0, 1]), g("angles", &[2, 3])])
            .unwrap()
            .with_columns(vec![Column::default(), Column::default(), rad.clone(), rad])
            .unwrap();
        let metric = scale.metric(&layout, &eta);
        let mut eta_index = Index::with_metric(metric);
        for row in nodes.chunks_exact(4) {
            let q: Vec<f64> = eta
                .iter()
                .map(|&c| scale.forward_value(c, row[c]))
                .collect();
            eta_index.push(&q);
        }
        MapPlanner {
            nodes,
            dim: 4,
            layout,
            edges,
            eta,
            eta_index,
            scale,
            graphs: Mutex::new(HashMap::new()),
            indexes: Mutex::new(HashMap::new()),
            spare: Mutex::new(Vec::new()),
        }
    }

    #[test]
    fn angle_targets_wrap_around() {
        let deg = f64::to_radians;
        // theta2 near 0 deg (node 0) and at 330 deg (node 1).
        let nodes = vec![
            0.0,
            0.0,
            deg(10.0),
            deg(2.0), //
            0.0,
            0.0,
            deg(10.0),
            deg(330.0),
        ];
        let p = planner(
            nodes.clone(),
            Vec::new(),
            vec![0, 1],
            crate::normalize::MinMax::identity(4),
        );
        // 355 deg is 7 deg from the node at 2 deg, 25 deg from 330 deg.
        let t = Target::Groups(vec![("angles".into(), vec![deg(10.0), deg(355.0)])]);
        assert_eq!(p.resolve(&t).unwrap(), 0);
        // A whole turn away is the same state.
        let t = Target::Groups(vec![("angles".into(), vec![deg(10.0) - TAU, deg(-5.0)])]);
        assert_eq!(p.resolve(&t).unwrap(), 0);
        let t = Target::Groups(vec![("angles".into(), vec![deg(10.0), deg(320.0)])]);
        assert_eq!(p.resolve(&t).unwrap(), 1);
        // Full-state targets on an angle neighbourhood, in normalised units:
        // the period follows the column's span.
        let scale = crate::normalize::MinMax::fit(&nodes, 4);
        let p = planner(nodes, Vec::new(), vec![2, 3], scale);
        let t = Target::State(vec![0.0, 0.0, deg(10.0), deg(355.0)]);
        assert_eq!(p.resolve(&t).unwrap(), 0);
        let t = Target::State(vec![0.0, 0.0, deg(10.0), deg(320.0)]);
        assert_eq!(p.resolve(&t).unwrap(), 1);
    }

    #[test]
    fn angle_costs_and_astar_cross_the_seam() {
        // theta2 round the circle every 30 deg from 0 to 330 deg, a chain
        // with the edge 330 -- 0 across the seam; theta1 fixed.
        let deg = f64::to_radians;
        let nodes: Vec<f64> = (0..12)
            .flat_map(|i| [0.0, 0.0, deg(10.0), deg(30.0 * i as f64)])
            .collect();
        let mut edges: Vec<(usize, usize)> = (0..11).map(|i| (i, i + 1)).collect();
        edges.push((11, 0));
        let p = planner(
            nodes,
            edges,
            vec![0, 1],
            crate::normalize::MinMax::identity(4),
        );
        let costs = p.edge_costs("angles").unwrap();
        assert!(
            costs.iter().all(|c| (c - deg(30.0)).abs() < 1e-12),
            "{costs:?}"
        );
        // From 60 deg to 300 deg: through 0, 5 edges, not 8 through 180.
        for method in [Method::Dijkstra, Method::AStar] {
            let path = p
                .plan(
                    &Target::Node(2),
                    &Target::Node(10),
                    &[],
                    method,
                    "angles",
                    &mut |_, _| true,
                )
                .unwrap();
            assert_eq!(path.nodes, [2, 1, 0, 11, 10], "{method:?}");
            assert!((path.length - deg(120.0)).abs() < 1e-12);
        }
    }
}
