//! The history's validation samples of a run ([`super::common::Setup`]):
//! the distinct data rows they are, in raw and learning units, and their
//! nearest-node caches ([`HistoryError`]).
//!
//! A signal model's samples are drawn by the run's first record rather
//! than before the training (docs/design.md, "History records aside"):
//! recorded on a second thread, the draw (a Motor Babbling pass of 1000
//! draws, 2 % of GNG's 40 000-signal fit) runs there instead of ahead of
//! the first signal. The draw reads the first data's rows alone,
//! whatever was streamed in before it, so the samples are the same.

use crate::geometry::Metric;
use crate::graph::Network;
use crate::history_error::HistoryError;
use crate::metrics::babbling_rows;
use crate::normalize::MinMax;

/// The history's validation samples, drawn.
#[derive(Debug, Clone)]
pub(crate) struct Validation {
    /// The distinct data rows the samples are (of the first data, so that
    /// streamed states do not move them), raw units, row-major: what the
    /// history reads instead of the whole data.
    raw: Vec<f64>,
    /// The same rows in learning units; empty when they are the raw units.
    learn: Vec<f64>,
    error: HistoryError,
}

/// What a [`Validation`] is built from: the data and its learning units.
#[derive(Clone, Copy)]
pub(crate) struct Source<'a> {
    /// The data in raw units, row-major.
    pub raw: &'a [f64],
    pub dim: usize,
    /// Raw units to learning units; `None` when they are the same.
    pub scale: Option<&'a MinMax>,
    /// The network's search (eta) columns.
    pub features: &'a [usize],
}

impl Validation {
    /// Validation samples `rows` of the data (row numbers), measured on
    /// columns `val_cols`, for a network searching its features under
    /// `metric` (see [`HistoryError::new`]). Only the distinct rows are
    /// kept.
    pub(crate) fn new(
        source: Source<'_>,
        val_cols: &[usize],
        rows: Vec<usize>,
        metric: Option<&Metric>,
    ) -> Validation {
        let dim = source.dim;
        let mut distinct = rows.clone();
        distinct.sort_unstable();
        distinct.dedup();
        // Each sample's place among the distinct rows (always found).
        let local: Vec<usize> = rows
            .iter()
            .map(|r| distinct.binary_search(r).unwrap_or_else(|i| i))
            .collect();
        let raw: Vec<f64> = distinct
            .iter()
            .flat_map(|&r| source.raw[r * dim..(r + 1) * dim].iter().copied())
            .collect();
        let learn: Vec<f64> = match source.scale {
            Some(scale) => raw
                .chunks_exact(dim)
                .flat_map(|row| (0..dim).map(move |c| scale.forward_value(c, row[c])))
                .collect(),
            None => Vec::new(),
        };
        let error = HistoryError::new(
            &raw,
            learning_rows(&raw, &learn, source.scale),
            dim,
            val_cols,
            source.features,
            local,
            source.scale,
            metric,
        );
        Validation { raw, learn, error }
    }

    /// Validation errors of `net` in raw units of the validation columns:
    /// to the nearest node on them, and to the node the net itself picks.
    pub(crate) fn record(&mut self, net: &Network, scale: Option<&MinMax>) -> (f64, f64) {
        let learn = learning_rows(&self.raw, &self.learn, scale);
        self.error.record(net, &self.raw, learn, scale)
    }

    /// The same samples searched afresh at every record (the naive twin of
    /// the nearest-node caches, for the tests).
    pub(crate) fn naive(self) -> Validation {
        Validation {
            error: self.error.naive(),
            ..self
        }
    }
}

/// The samples' rows in learning units: `learn`, or the raw rows
/// themselves where the units are the same (no `scale`).
fn learning_rows<'v>(raw: &'v [f64], learn: &'v [f64], scale: Option<&MinMax>) -> &'v [f64] {
    if scale.is_some() {
        learn
    } else {
        raw
    }
}

/// The history's validation samples, not drawn yet: `samples` Motor
/// Babbling draws (`q` candidates each, stream `seed`) over columns
/// `val_cols` of the first `rows` data rows.
#[derive(Debug, Clone)]
pub(crate) struct ValidationDraw {
    pub val_cols: Vec<usize>,
    pub samples: usize,
    pub q: usize,
    pub seed: u64,
    pub rows: usize,
    /// The network's search metric.
    pub metric: Metric,
}

impl ValidationDraw {
    /// The samples, drawn.
    pub(crate) fn draw(&self, source: Source<'_>) -> Validation {
        let first = &source.raw[..self.rows * source.dim];
        let rows = babbling_rows(
            first,
            source.dim,
            &self.val_cols,
            self.samples,
            self.q,
            self.seed,
        );
        Validation::new(source, &self.val_cols, rows, Some(&self.metric))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Topology;

    /// A draw reads the first data's rows alone: rows streamed in before
    /// it change neither the samples nor their records.
    #[test]
    fn a_draw_reads_the_first_rows_alone() {
        let dim = 3;
        let row = |i: usize| [(i % 17) as f64, ((i * 7) % 23) as f64 / 3.0, (i % 5) as f64];
        let all: Vec<f64> = (0..600).flat_map(row).collect();
        let scale = MinMax::fit(&all[..300 * dim], dim);
        let draw = ValidationDraw {
            val_cols: vec![0, 1],
            samples: 200,
            q: 10,
            seed: 5,
            rows: 300,
            metric: Metric::new(vec![Topology::Linear; 2]),
        };
        let mut net = Network::new(dim, vec![0, 1]);
        for i in [3, 40, 77, 150] {
            let p = row(i).map(|v| v / 20.0);
            net.add_node(&p, None);
        }
        for scale in [None, Some(&scale)] {
            let source = |raw| Source {
                raw,
                dim,
                scale,
                features: &[0, 1],
            };
            let mut first = draw.draw(source(&all[..300 * dim]));
            let mut streamed = draw.draw(source(&all));
            assert_eq!(first.raw, streamed.raw);
            assert_eq!(first.learn, streamed.learn);
            let bits = |v: &mut Validation| {
                let (a, b) = v.record(&net, scale);
                (a.to_bits(), b.to_bits())
            };
            assert_eq!(bits(&mut first), bits(&mut streamed));
        }
    }
}
