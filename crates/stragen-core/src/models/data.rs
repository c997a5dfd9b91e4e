//! Training data: raw rows and the layout of their columns, validated once.
//! The rows are shared (an [`Arc`]): a model that learns in raw units keeps
//! them without a copy.

use crate::error::check_finite;
use crate::geometry::bounding_box;
use crate::layout::Layout;
use crate::{Result, StragenError};
use std::sync::Arc;

/// Largest magnitude of a data value: squared distances between such values
/// stay finite.
pub const MAX_ABS_VALUE: f64 = 1e150;

/// Training data: raw rows and the layout of their columns, validated once.
#[derive(Debug, Clone)]
pub struct Data {
    raw: Arc<Vec<f64>>,
    n: usize,
    layout: Layout,
}

impl Data {
    /// Validates row-major `raw` against `layout` (its column count), with at
    /// least two rows and only finite values.
    pub fn new(raw: Vec<f64>, layout: Layout) -> Result<Data> {
        let dim = layout.dim();
        if !raw.len().is_multiple_of(dim) {
            return Err(StragenError::Shape {
                what: "data".into(),
                got: format!("{} values", raw.len()),
                expected: format!("rows of {dim} columns"),
            });
        }
        let n = raw.len() / dim;
        if n < 2 {
            return Err(StragenError::EmptyData(format!(
                "training needs at least 2 data rows, got {n}"
            )));
        }
        check_finite("data", &raw, dim)?;
        // Squared distances must stay finite: beyond 1e150 they overflow.
        let (lo, hi) = bounding_box(&raw, dim);
        if let Some(c) = (0..dim).find(|&c| lo[c] < -MAX_ABS_VALUE || hi[c] > MAX_ABS_VALUE) {
            return Err(StragenError::param(
                "data",
                format!("column {c} spanning {:e} to {:e}", lo[c], hi[c]),
                "values within ±1e150 (squared distances beyond overflow)",
            ));
        }
        Ok(Data {
            raw: Arc::new(raw),
            n,
            layout,
        })
    }

    /// Raw rows, row-major.
    pub fn raw(&self) -> &[f64] {
        &self.raw
    }

    /// The raw rows, shared: what a model keeps instead of a copy.
    pub fn shared_raw(&self) -> Arc<Vec<f64>> {
        Arc::clone(&self.raw)
    }

    /// Number of rows.
    pub fn n_rows(&self) -> usize {
        self.n
    }

    /// Number of columns.
    pub fn dim(&self) -> usize {
        self.layout.dim()
    }

    /// A hash of the layout and of every value's bits: equal data, equal
    /// fingerprint (how `partial_fit` checks it continues on the same data).
    pub fn fingerprint(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.layout.hash(&mut h);
        self.raw.iter().for_each(|v| v.to_bits().hash(&mut h));
        h.finish()
    }

    /// The column groups.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }
}
