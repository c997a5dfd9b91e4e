//! Measures of a trained map: validation error (thesis 6.1.2), Marsland's E1
//! and E2 (thesis 5.3), and the training history (thesis Figures 34-36).

use crate::geometry::{sq_dist, Metric};
use crate::index::Index;
use crate::layout::select_cols;
use crate::normalize::MinMax;
use crate::progress::Progress;
use crate::sampling::{rng, BabblingInPlace, MotorBabbling};
use crate::{Result, StragenError};
use serde::{Deserialize, Serialize};

/// Largest number of validation samples a history record may use (their rows
/// are drawn once and kept).
pub const MAX_HISTORY_SAMPLES: usize = 10_000_000;

/// Validation error in raw units of the group and in normalised units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Validation {
    /// Mean distance to the nearest node, raw units of the group.
    pub raw: f64,
    /// The same in min-max normalised units of the data.
    pub normalized: f64,
}

/// How a model's validation error is measured (thesis 6.1.2); `None`
/// fields take the model's defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationOptions {
    /// The group the distance is measured on (default: the model's
    /// validation group).
    pub group: Option<String>,
    /// Motor-Babbling samples drawn.
    pub iterations: usize,
    /// Motor-Babbling candidates a draw (default: the model's).
    pub q: Option<usize>,
    /// Seed of the sample stream (default: derived from the model's seed).
    pub seed: Option<u64>,
    /// Take each sample's node as the model itself picks it (nearest on its
    /// learning columns) instead of nearest on `group`.
    pub model_winner: bool,
}

impl ValidationOptions {
    /// `iterations` samples, every other choice the model's default.
    pub fn new(iterations: usize) -> ValidationOptions {
        ValidationOptions {
            group: None,
            iterations,
            q: None,
            seed: None,
            model_winner: false,
        }
    }
}

/// Training history: one row every `history_every` iterations.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct History {
    /// Iteration of each record.
    pub iteration: Vec<u64>,
    /// Number of nodes.
    pub nodes: Vec<u64>,
    /// Number of edges.
    pub edges: Vec<u64>,
    /// Validation error (raw units of the validation group) on a fixed
    /// validation stream seeded apart from training.
    pub validation_error: Vec<f64>,
    /// The same with each sample's node chosen as the model picks it
    /// (nearest on its learning columns); see [`validation_error`].
    #[serde(default)]
    pub validation_error_winner: Vec<f64>,
    /// First iteration at which `max_nodes` stopped an insertion, if any.
    pub capped_at: Option<u64>,
}

/// One history record, taken apart from the history (on another thread,
/// from a copy of the network): the iteration, the map's size and its two
/// validation errors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Record {
    pub iteration: usize,
    pub nodes: usize,
    pub edges: usize,
    pub error: f64,
    pub winner_error: f64,
}

impl Record {
    /// The record of `net` at `iteration`, with its two validation errors
    /// (nearest on the group, and the model's own winner).
    pub(crate) fn of(iteration: usize, net: &crate::graph::Network, errors: (f64, f64)) -> Record {
        Record {
            iteration,
            nodes: net.n_nodes(),
            edges: net.n_edges(),
            error: errors.0,
            winner_error: errors.1,
        }
    }
}

impl History {
    /// Appends the records, in order.
    pub(crate) fn append(&mut self, records: impl IntoIterator<Item = Record>) {
        for r in records {
            self.iteration.push(r.iteration as u64);
            self.nodes.push(r.nodes as u64);
            self.edges.push(r.edges as u64);
            self.validation_error.push(r.error);
            self.validation_error_winner.push(r.winner_error);
        }
    }
}

/// Largest copy of the babbling columns [`babbling_rows`] makes (larger
/// data is read in place): 8 MiB, a million rows of one column.
const COPIED_COLUMNS_MAX_BYTES: usize = 8 << 20;

/// Rows drawn by `iterations` Motor-Babbling steps over the given columns
/// (thesis 6.1.2: validation samples come from the MB procedure).
pub fn babbling_rows(
    data: &[f64],
    dim: usize,
    cols: &[usize],
    iterations: usize,
    q: usize,
    seed: u64,
) -> Vec<usize> {
    // Small data: the columns copied, so that a draw takes its candidates
    // four at a time (`candidate_scan.rs`); the same rows.
    let n = data.len() / dim.max(1);
    if (1..=4).contains(&cols.len()) && n * cols.len() * 8 <= COPIED_COLUMNS_MAX_BYTES {
        return babbling_rows_of(
            select_cols(data, dim, cols),
            cols.len(),
            iterations,
            q,
            seed,
        );
    }
    // In place: the columns are not copied (twice, as the training's
    // babbling keeps them) for a few draws out of a large data set.
    let mut mb = BabblingInPlace::new(data, dim, cols, q);
    let mut r = rng(seed);
    (0..iterations).map(|_| mb.next(&mut r)).collect()
}

/// [`babbling_rows`] over rows already reduced to the babbling's `k`
/// columns (`eta`, row-major), which it takes: no second copy of them.
pub fn babbling_rows_of(
    eta: Vec<f64>,
    k: usize,
    iterations: usize,
    q: usize,
    seed: u64,
) -> Vec<usize> {
    let mut mb = MotorBabbling::new(eta, k, q);
    let mut r = rng(seed);
    (0..iterations).map(|_| mb.next(&mut r)).collect()
}

/// [`babbling_rows_of`] over `n` rows of `k` columns read in place by
/// `eta_of(row, out)` ([`MotorBabbling::in_place`]): the same rows without
/// the copy of the columns.
pub fn babbling_rows_reading(
    n: usize,
    k: usize,
    iterations: usize,
    q: usize,
    seed: u64,
    mut eta_of: impl FnMut(usize, &mut [f64]),
) -> Vec<usize> {
    let mut mb = MotorBabbling::in_place(n, k, q);
    let mut r = rng(seed);
    (0..iterations)
        .map(|_| mb.next_reading(&mut r, &mut eta_of))
        .collect()
}

/// Mean distance from the given data rows to their nearest node, on columns
/// `cols`, with the nearest node chosen on those same columns. `nodes` and
/// `data` are row-major with `dim` columns, in the same units.
pub fn mean_nearest_distance(
    nodes: &[f64],
    data: &[f64],
    dim: usize,
    cols: &[usize],
    rows: &[usize],
) -> f64 {
    let mut index = Index::new(cols.len());
    for node in select_cols(nodes, dim, cols).chunks_exact(cols.len()) {
        index.push(node);
    }
    let mut q = vec![0.0; cols.len()];
    let mut total = 0.0;
    for &r in rows {
        for (slot, &c) in q.iter_mut().zip(cols) {
            *slot = data[r * dim + c];
        }
        if let Some((_, d2)) = index.nearest(&q) {
            total += d2.sqrt();
        }
    }
    total / rows.len().max(1) as f64
}

/// Mean distance on `cols` (raw units) from the given data rows to the node
/// `net` itself picks for them: nearest on its eta columns, in its learning
/// units (`learn` holds the data in those units). No index is rebuilt.
pub fn mean_winner_distance(
    net: &crate::graph::Network,
    learn: &[f64],
    nodes_raw: &[f64],
    data_raw: &[f64],
    dim: usize,
    cols: &[usize],
    rows: &[usize],
) -> f64 {
    let eta = net.eta();
    let mut q = vec![0.0; eta.len()];
    let mut won = Vec::with_capacity(rows.len());
    for &r in rows {
        for (slot, &c) in q.iter_mut().zip(eta) {
            *slot = learn[r * dim + c];
        }
        won.push(net.nearest(&q).map_or(0, |(i, _)| i));
    }
    mean_distance_to(nodes_raw, data_raw, dim, cols, rows, &won)
}

/// The model's own winner search, for [`validation_error`].
#[derive(Debug)]
pub struct Winner<'a> {
    index: Index,
    /// The data in the model's learning units, row-major.
    data: &'a [f64],
    dim: usize,
    cols: Vec<usize>,
}

impl<'a> Winner<'a> {
    /// A search over `nodes` (learning units) on `cols`, for rows of `data`
    /// (learning units, `dim` columns), under the model's search `metric`
    /// (`None`: Euclidean; see [`crate::graph::Network::eta_metric`]).
    pub fn new(
        nodes: &[f64],
        data: &'a [f64],
        dim: usize,
        cols: &[usize],
        metric: Option<&Metric>,
    ) -> Winner<'a> {
        let mut index = match metric {
            Some(m) if m.dim() == cols.len() => Index::with_metric(m.clone()),
            _ => Index::new(cols.len()),
        };
        for node in select_cols(nodes, dim, cols).chunks_exact(cols.len()) {
            index.push(node);
        }
        Winner {
            index,
            data,
            dim,
            cols: cols.to_vec(),
        }
    }

    /// The node nearest data row `row` on the search columns.
    pub fn winner(&self, row: usize) -> usize {
        let q: Vec<f64> = self
            .cols
            .iter()
            .map(|&c| self.data[row * self.dim + c])
            .collect();
        self.index.nearest(&q).map_or(0, |(i, _)| i)
    }
}

/// Mean distance on `cols` from data row `rows[k]` to node `nodes_of[k]`.
fn mean_distance_to(
    nodes: &[f64],
    data: &[f64],
    dim: usize,
    cols: &[usize],
    rows: &[usize],
    nodes_of: &[usize],
) -> f64 {
    let total: f64 = rows
        .iter()
        .zip(nodes_of)
        .map(|(&r, &n)| {
            cols.iter()
                .map(|&c| (data[r * dim + c] - nodes[n * dim + c]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .sum();
    total / rows.len().max(1) as f64
}

/// Validation error (thesis 6.1.2, docs/thesis-readings.md, reading 11): the mean distance from
/// `iterations` Motor-Babbling samples of `data` to their nearest node, on
/// columns `cols`; in raw units and in the data's min-max normalised units.
///
/// With `winner`, each sample's node is instead the model's own winner (the
/// node nearest on the model's learning columns, in its learning units), and
/// the error is still measured on `cols`: the reading under which a GNG that
/// learns on the full vector has the thesis's Table 7 error.
#[allow(clippy::too_many_arguments)]
pub fn validation_error(
    nodes_raw: &[f64],
    data_raw: &[f64],
    dim: usize,
    cols: &[usize],
    iterations: usize,
    q: usize,
    seed: u64,
    winner: Option<Winner<'_>>,
    progress: Progress<'_>,
) -> Result<Validation> {
    crate::error::check_finite("the model's nodes", nodes_raw, dim)?;
    if nodes_raw.is_empty() {
        return Err(StragenError::EmptyData(
            "the network has no node to validate".into(),
        ));
    }
    if data_raw.is_empty() {
        return Err(StragenError::EmptyData("validation data has no row".into()));
    }
    if iterations == 0 {
        return Err(StragenError::param("iterations", 0, "at least 1"));
    }
    if q == 0 {
        return Err(StragenError::param("q", 0, "at least 1"));
    }
    // Stream the draws in blocks: any number of iterations in bounded memory.
    let scale = MinMax::fit(data_raw, dim);
    let (nodes_norm, data_norm) = (scale.forward(nodes_raw), scale.forward(data_raw));
    let mut mb = BabblingInPlace::new(data_raw, dim, cols, q);
    let mut r = rng(seed);
    let (mut raw, mut normalized) = (0.0, 0.0);
    let mut rows = Vec::with_capacity(iterations.min(1 << 16));
    let mut left = iterations;
    while left > 0 {
        rows.clear();
        rows.extend((0..left.min(1 << 16)).map(|_| mb.next(&mut r)));
        left -= rows.len();
        let share = rows.len() as f64 / iterations as f64;
        match &winner {
            None => {
                raw += share * mean_nearest_distance(nodes_raw, data_raw, dim, cols, &rows);
                normalized +=
                    share * mean_nearest_distance(&nodes_norm, &data_norm, dim, cols, &rows);
            }
            Some(w) => {
                let won: Vec<usize> = rows.iter().map(|&r| w.winner(r)).collect();
                raw += share * mean_distance_to(nodes_raw, data_raw, dim, cols, &rows, &won);
                normalized +=
                    share * mean_distance_to(&nodes_norm, &data_norm, dim, cols, &rows, &won);
            }
        }
        if !progress(iterations - left, iterations) {
            return Err(StragenError::Interrupted);
        }
    }
    // Never a number made from NaN: a map whose nodes overflowed is an error.
    if !(raw.is_finite() && normalized.is_finite()) {
        return Err(StragenError::NonFinite {
            what: "the validation error (the model's nodes or the data overflow)".into(),
            row: 0,
            col: 0,
        });
    }
    Ok(Validation { raw, normalized })
}

/// Marsland's E1 (thesis 5.3): the sum over edges of the squared distance
/// between the joined nodes, on columns `cols`.
pub fn e1(nodes: &[f64], dim: usize, edges: &[(usize, usize)], cols: &[usize]) -> f64 {
    edges
        .iter()
        .map(|&(a, b)| {
            cols.iter()
                .map(|&c| (nodes[a * dim + c] - nodes[b * dim + c]).powi(2))
                .sum::<f64>()
        })
        .sum()
}

/// Marsland's E2 (thesis 5.3): for each data row, the squared distances to
/// every node weighted by a softmax of `-v` times those distances, summed.
/// `v = inf` keeps only the winner: the sum of squared quantisation errors.
pub fn e2(nodes: &[f64], data: &[f64], dim: usize, cols: &[usize], v: f64) -> f64 {
    let node_cols = select_cols(nodes, dim, cols);
    let k = cols.len();
    let mut d2 = Vec::with_capacity(node_cols.len() / k.max(1));
    let mut q = vec![0.0; k];
    let mut total = 0.0;
    for row in data.chunks_exact(dim) {
        for (slot, &c) in q.iter_mut().zip(cols) {
            *slot = row[c];
        }
        d2.clear();
        d2.extend(node_cols.chunks_exact(k).map(|w| sq_dist(w, &q)));
        let min = d2.iter().copied().fold(f64::INFINITY, f64::min);
        if v.is_infinite() {
            total += min;
        } else {
            // Softmax shifted by the minimum for stability.
            let weights: Vec<f64> = d2.iter().map(|&d| (-v * (d - min)).exp()).collect();
            let norm: f64 = weights.iter().sum();
            total += d2.iter().zip(&weights).map(|(d, w)| d * w).sum::<f64>() / norm;
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Small data is drawn from a copy of its columns, on vectors: the rows
    /// of the in-place sampler, for 1 to 5 columns (5: in place).
    #[test]
    fn validation_rows_of_copied_columns_are_the_in_place_rows() {
        let dim = 6;
        let data: Vec<f64> = (0..900 * dim)
            .map(|i| ((i * 7919) % 113) as f64 / 9.0)
            .collect();
        for cols in [
            &[3][..],
            &[0, 5],
            &[4, 1, 2],
            &[0, 1, 2, 3],
            &[5, 4, 3, 2, 1],
        ] {
            let mut mb = BabblingInPlace::new(&data, dim, cols, 100);
            let mut r = rng(77);
            let want: Vec<usize> = (0..2000).map(|_| mb.next(&mut r)).collect();
            assert_eq!(
                babbling_rows(&data, dim, cols, 2000, 100, 77),
                want,
                "{cols:?}"
            );
        }
    }

    #[test]
    fn the_model_winner_is_searched_under_the_model_metric() {
        use crate::geometry::{Metric, Topology};
        // Nodes at angles 3 and 0, a sample at -3: 0.28 from the first
        // round the circle, 3 from the second along the line.
        let (nodes, data) = ([3.0, 0.0], [-3.0]);
        let circle = Metric::new(vec![Topology::periodic(std::f64::consts::TAU).unwrap()]);
        assert_eq!(
            Winner::new(&nodes, &data, 1, &[0], Some(&circle)).winner(0),
            0
        );
        assert_eq!(Winner::new(&nodes, &data, 1, &[0], None).winner(0), 1);
    }

    #[test]
    fn e1_and_e2_on_a_tiny_net() {
        // Nodes at (0,0), (3,0), (0,4); edges 0-1 and 0-2.
        let nodes = [0.0, 0.0, 3.0, 0.0, 0.0, 4.0];
        assert_eq!(e1(&nodes, 2, &[(0, 1), (0, 2)], &[0, 1]), 9.0 + 16.0);
        assert_eq!(e1(&nodes, 2, &[(1, 2)], &[0]), 9.0);
        // Data at (1,0) and (0,3): winners at squared distances 1 and 1.
        let data = [1.0, 0.0, 0.0, 3.0];
        assert_eq!(e2(&nodes, &data, 2, &[0, 1], f64::INFINITY), 2.0);
        // v = 0: plain mean of squared distances per row.
        let row1 = (1.0 + 4.0 + 17.0) / 3.0;
        let row2 = (9.0 + 18.0 + 1.0) / 3.0;
        assert!((e2(&nodes, &data, 2, &[0, 1], 0.0) - (row1 + row2)).abs() < 1e-12);
        // Large v approaches the winner-only value.
        assert!((e2(&nodes, &data, 2, &[0, 1], 50.0) - 2.0).abs() < 1e-9);
    }

    #[test]
    fn validation_error_is_zero_on_the_data_itself() {
        let data: Vec<f64> = (0..40).map(|i| (i as f64 * 0.37).sin()).collect();
        let v =
            validation_error(&data, &data, 2, &[0, 1], 100, 5, 1, None, &mut |_, _| true).unwrap();
        assert_eq!(v.raw, 0.0);
        assert_eq!(v.normalized, 0.0);
        // One node at the origin: error = mean norm of the sampled rows.
        let v = validation_error(
            &[0.0, 0.0],
            &[3.0, 4.0, 3.0, 4.0],
            2,
            &[0, 1],
            10,
            2,
            0,
            None,
            &mut |_, _| true,
        )
        .unwrap();
        assert_eq!(v.raw, 5.0);
        assert!(validation_error(&[], &data, 2, &[0], 10, 1, 0, None, &mut |_, _| true).is_err());
        assert!(validation_error(&data, &data, 2, &[0], 0, 1, 0, None, &mut |_, _| true).is_err());
        // Interrupted between blocks; nodes that are not finite are refused.
        let stop = validation_error(&data, &data, 2, &[0], 200_000, 1, 0, None, &mut |_, _| {
            false
        });
        assert_eq!(stop, Err(StragenError::Interrupted));
        let nan = [f64::NAN, 0.0];
        assert!(matches!(
            validation_error(&nan, &data, 2, &[0], 10, 1, 0, None, &mut |_, _| true),
            Err(StragenError::NonFinite { .. })
        ));
    }
}
