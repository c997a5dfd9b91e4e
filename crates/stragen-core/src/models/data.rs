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
    /// The values go through a multiply-rotate mix, a few instructions
    /// each (SipHash a value at a time was 2 % of a 40k GNG fit); the
    /// fingerprint is never stored, so its function may change.
    pub fn fingerprint(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.layout.hash(&mut h);
        let mut mix = 0u64;
        for v in self.raw.iter() {
            mix = (mix ^ v.to_bits())
                .wrapping_mul(0x9E37_79B9_7F4A_7C15)
                .rotate_left(29);
        }
        (mix, self.raw.len()).hash(&mut h);
        h.finish()
    }

    /// The column groups.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::Group;

    fn data(raw: Vec<f64>) -> Data {
        let layout = Layout::new(
            3,
            vec![Group {
                name: "a".into(),
                cols: vec![0, 1, 2],
            }],
        )
        .unwrap();
        Data::new(raw, layout).unwrap()
    }

    /// Equal data, equal fingerprint; any one value changed by one bit, two
    /// values swapped, or a row more, another.
    #[test]
    fn the_fingerprint_follows_every_value() {
        let raw: Vec<f64> = (0..300).map(|i| (i as f64 * 0.37).sin()).collect();
        let base = data(raw.clone()).fingerprint();
        assert_eq!(data(raw.clone()).fingerprint(), base);
        for i in [0, 1, 150, 299] {
            let mut other = raw.clone();
            other[i] = f64::from_bits(other[i].to_bits() ^ 1);
            assert_ne!(data(other).fingerprint(), base, "value {i}");
        }
        let mut swapped = raw.clone();
        swapped.swap(10, 11);
        assert_ne!(data(swapped).fingerprint(), base);
        let mut longer = raw.clone();
        longer.extend([0.0; 3]);
        assert_ne!(data(longer).fingerprint(), base);
    }
}
