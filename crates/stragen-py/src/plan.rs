//! Plan targets from Python objects and paths back to Python dicts.

use crate::arrays::numpy_kind;
use crate::errors::to_py;
use numpy::IntoPyArray;
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use stragen_core::models::Model;
use stragen_core::plan::{Method, Path, Target};
use stragen_core::StragenError;

/// A plan target from a Python object: a node id (a Python or numpy
/// integer), a `{group: values}` dict, or a full state (a sequence of floats).
pub fn target(obj: &Bound<'_, PyAny>) -> PyResult<Target> {
    use pyo3::types::{PyBool, PyInt};
    // A Python int first: asking it for a dtype raises (and builds) an
    // AttributeError, which cost a third of a short plan.
    let python_int = obj.is_instance_of::<PyInt>() && !obj.is_instance_of::<PyBool>();
    let numpy_int = !python_int
        && matches!(numpy_kind(obj), Some('i' | 'u'))
        && obj.getattr("ndim")?.extract::<usize>()? == 0;
    if python_int || numpy_int {
        let index = obj.call_method0("__index__")?;
        return index
            .extract::<i128>()
            .ok()
            .and_then(|n| usize::try_from(n).ok())
            .map(Target::Node)
            .ok_or_else(|| {
                to_py(StragenError::param(
                    "node",
                    index,
                    "a node id (an integer >= 0)",
                ))
            });
    }
    if let Ok(d) = obj.downcast::<PyDict>() {
        let mut groups = Vec::new();
        for (k, v) in d.iter() {
            let name: String = k.extract().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err("target dict keys must be group names")
            })?;
            let values = floats(&v, &format!("target group {name:?}"))?;
            groups.push((name, values));
        }
        return Ok(Target::Groups(groups));
    }
    Ok(Target::State(floats(obj, "target state")?))
}

/// A flat list of floats from a number, a sequence or a numpy array.
fn floats(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    if let Ok(x) = obj.extract::<f64>() {
        return Ok(vec![x]);
    }
    let np = obj.py().import("numpy")?;
    let complex = np
        .call_method1("asarray", (obj,))
        .is_ok_and(|a| numpy_kind(&a) == Some('c'));
    if complex {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "{what} must be real numbers, got complex values"
        )));
    }
    let arr = np.call_method1("asarray", (obj, "float64")).map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(format!(
            "{what} must be numbers, got {}",
            obj.repr().map(|r| r.to_string()).unwrap_or_default()
        ))
    })?;
    let flat = arr.call_method0("ravel")?;
    let ndim: usize = arr.getattr("ndim")?.extract()?;
    if ndim > 1 {
        return Err(to_py(StragenError::Shape {
            what: what.to_string(),
            got: format!("{ndim} dimensions"),
            expected: "a flat list of numbers".into(),
        }));
    }
    flat.call_method0("tolist")?.extract()
}

/// A path as a dict, with the method and criterion that made it.
pub fn path_dict<'py>(
    py: Python<'py>,
    model: &dyn Model,
    path: Path,
    method: Method,
    criterion: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item(intern!(py, "method"), method.name())?;
    out.set_item(intern!(py, "criterion"), criterion)?;
    let nodes: Vec<i64> = path.nodes.iter().map(|&n| n as i64).collect();
    out.set_item(intern!(py, "nodes"), nodes.into_pyarray(py))?;
    // The path's states in raw units, node by node (as `Model::nodes_raw`
    // computes them, without converting the whole map).
    let (states, dim) = match (model.network(), model.scale()) {
        (Some(net), Some(scale)) => {
            let mut s = Vec::with_capacity(path.nodes.len() * net.dim());
            for &n in &path.nodes {
                s.extend(
                    net.weights(n)
                        .iter()
                        .enumerate()
                        .map(|(c, &w)| scale.inverse_value(c, w)),
                );
            }
            (s, net.dim())
        }
        _ => (Vec::new(), 0),
    };
    out.set_item(
        intern!(py, "states"),
        crate::arrays::matrix(py, states, dim),
    )?;
    out.set_item(intern!(py, "length"), path.length)?;
    match path.diffusion {
        Some(t) => {
            out.set_item(intern!(py, "energies"), t.energies.into_pyarray(py))?;
            out.set_item(
                intern!(py, "log10_energies"),
                t.log10_energies.into_pyarray(py),
            )?;
            out.set_item(intern!(py, "sweeps"), t.sweeps)?;
        }
        None => {
            out.set_item(intern!(py, "energies"), py.None())?;
            out.set_item(intern!(py, "log10_energies"), py.None())?;
            out.set_item(intern!(py, "sweeps"), py.None())?;
        }
    }
    Ok(out)
}
