//! Min-max normalisation per column (thesis 6.1) and its inverse.

use serde::{Deserialize, Serialize};

/// Per-column minimum and span of the training data. A constant column has
/// span 0 and maps to 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MinMax {
    /// Column minima.
    pub lo: Vec<f64>,
    /// Column spans (max - min).
    pub span: Vec<f64>,
}

impl MinMax {
    /// Fits the column ranges of row-major `data` with `dim` columns.
    pub fn fit(data: &[f64], dim: usize) -> MinMax {
        let (lo, hi) = crate::geometry::bounding_box(data, dim);
        let span = lo.iter().zip(&hi).map(|(a, b)| b - a).collect();
        MinMax { lo, span }
    }

    /// The identity map for `dim` columns (models that learn in raw units).
    pub fn identity(dim: usize) -> MinMax {
        MinMax {
            lo: vec![0.0; dim],
            span: vec![1.0; dim],
        }
    }

    /// The metric of `layout`'s columns `cols` in the units this scale
    /// normalises into: a period `p` of column `c` becomes `p / span[c]`
    /// (a constant column, which maps to 0, keeps its period). Euclidean
    /// when every column is linear.
    pub fn metric(
        &self,
        layout: &crate::layout::Layout,
        cols: &[usize],
    ) -> crate::geometry::Metric {
        let factors: Vec<f64> = cols
            .iter()
            .map(|&c| match self.span.get(c) {
                Some(&s) if s > 0.0 => 1.0 / s,
                _ => 1.0,
            })
            .collect();
        layout.metric(cols).scaled(&factors)
    }

    /// Number of columns.
    pub fn dim(&self) -> usize {
        self.lo.len()
    }

    /// Normalises one value of column `c`.
    #[inline]
    pub fn forward_value(&self, c: usize, x: f64) -> f64 {
        let s = self.span[c];
        if s > 0.0 {
            (x - self.lo[c]) / s
        } else {
            0.0
        }
    }

    /// Normalises row-major `data` into a new buffer.
    pub fn forward(&self, data: &[f64]) -> Vec<f64> {
        let dim = self.dim();
        data.iter()
            .enumerate()
            .map(|(i, &x)| self.forward_value(i % dim, x))
            .collect()
    }

    /// Maps one normalised value of column `c` back to raw units.
    #[inline]
    pub fn inverse_value(&self, c: usize, x: f64) -> f64 {
        raw_value(x, self.lo[c], self.span[c])
    }

    /// Maps one normalised row back to raw units, column by column.
    pub fn inverse_row<'a>(&'a self, row: &'a [f64]) -> impl Iterator<Item = f64> + 'a {
        row.iter()
            .zip(self.lo.iter().zip(&self.span))
            .map(|(&x, (&lo, &span))| raw_value(x, lo, span))
    }

    /// [`MinMax::inverse_row`] written into `out` (as long as `row`).
    #[inline]
    pub fn inverse_row_into(&self, row: &[f64], out: &mut [f64]) {
        for (o, x) in out.iter_mut().zip(self.inverse_row(row)) {
            *o = x;
        }
    }

    /// Maps normalised row-major `data` back to raw units.
    pub fn inverse(&self, data: &[f64]) -> Vec<f64> {
        let dim = self.dim();
        data.iter()
            .enumerate()
            .map(|(i, &x)| self.inverse_value(i % dim, x))
            .collect()
    }
}

/// A normalised value in raw units: the one expression of the inverse map.
#[inline]
fn raw_value(x: f64, lo: f64, span: f64) -> f64 {
    x * span + lo
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_constant_column() {
        let data = [0.0, 5.0, 1.0, 10.0, 5.0, 1.0];
        let m = MinMax::fit(&data, 3);
        assert_eq!(m.forward(&data), vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
        assert_eq!(m.inverse(&m.forward(&data)), data.to_vec());
    }

    #[test]
    fn a_row_written_in_place_is_the_row_mapped_back() {
        let data = [0.0, 5.0, 1.0, 10.0, 5.0, 1.0, 3.3, -2.0, 7.5];
        let m = MinMax::fit(&data, 3);
        for row in m.forward(&data).chunks_exact(3) {
            let mut out = [f64::NAN; 3];
            m.inverse_row_into(row, &mut out);
            assert_eq!(out.to_vec(), m.inverse_row(row).collect::<Vec<_>>());
        }
    }
}
