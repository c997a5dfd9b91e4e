//! numpy <-> Rust buffer conversion.

use numpy::ndarray::{Array2, ArrayView2};
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;

/// Copies a 2-D float64 array into a row-major buffer, with its shape.
pub fn rows(array: &PyReadonlyArray2<'_, f64>) -> (Vec<f64>, usize, usize) {
    let view = array.as_array();
    let (n, d) = view.dim();
    (copy_rows(view), n, d)
}

/// Copies a 2-D float64 view into a row-major buffer (no Python involved:
/// callable with the GIL released), on huge pages when large
/// (`stragen_core::pages`): learners read its rows at random.
pub fn copy_rows(view: ArrayView2<'_, f64>) -> Vec<f64> {
    match view.as_slice() {
        Some(s) => stragen_core::pages::copied(s),
        None => {
            let mut out = stragen_core::pages::filled(view.len(), 0.0);
            out.iter_mut().zip(view.iter()).for_each(|(o, &v)| *o = v);
            out
        }
    }
}

/// A fresh `(n, d)` float64 array moved from a row-major buffer.
pub fn matrix<'py>(py: Python<'py>, data: Vec<f64>, d: usize) -> Bound<'py, PyArray2<f64>> {
    let n = data.len().checked_div(d).unwrap_or(0);
    Array2::from_shape_vec((n, d), data)
        .unwrap_or_else(|_| Array2::zeros((0, d)))
        .into_pyarray(py)
}

/// A fresh `(m, 2)` int64 array of index pairs.
pub fn pairs<'py>(py: Python<'py>, pairs: &[(usize, usize)]) -> Bound<'py, PyArray2<i64>> {
    let flat: Vec<i64> = pairs
        .iter()
        .flat_map(|&(a, b)| [a as i64, b as i64])
        .collect();
    Array2::from_shape_vec((pairs.len(), 2), flat)
        .unwrap_or_else(|_| Array2::zeros((0, 2)))
        .into_pyarray(py)
}

/// The numpy dtype kind of a numpy scalar or array (`'b'`, `'i'`, `'u'`,
/// `'f'`, `'c'`, ...); `None` for objects that are not numpy's.
pub fn numpy_kind(obj: &Bound<'_, PyAny>) -> Option<char> {
    let dtype = obj.getattr("dtype").ok()?;
    let kind: String = dtype.getattr("kind").ok()?.extract().ok()?;
    kind.chars().next()
}
