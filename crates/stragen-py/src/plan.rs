//! Plan targets from Python objects and paths back to Python dicts.

use crate::arrays::numpy_kind;
use crate::errors::to_py;
use numpy::ndarray::ArrayView2;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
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
        // Extraction goes through `__index__` in C; calling it as a Python
        // method cost a tenth of a short plan.
        return obj
            .extract::<i64>()
            .ok()
            .and_then(|n| usize::try_from(n).ok())
            .map(Target::Node)
            .ok_or_else(|| {
                to_py(StragenError::param(
                    "node",
                    obj,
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

/// What a Python `Path` takes from its map: the class itself
/// (`stragen.plan.Path`), the map's `groups` and its column `periods`, as
/// the Python model keeps them (`_path_parts`) and passes them to each plan.
pub struct PathParts<'py> {
    class: Bound<'py, PyAny>,
    groups: Bound<'py, PyAny>,
    periods: Bound<'py, PyAny>,
}

impl<'py> FromPyObject<'py> for PathParts<'py> {
    fn extract_bound(obj: &Bound<'py, PyAny>) -> PyResult<Self> {
        let (class, groups, periods) = obj.extract()?;
        Ok(PathParts {
            class,
            groups,
            periods,
        })
    }
}

/// A path as a Python `Path` ([`PathParts::class`]): `nodes` (int64),
/// `states` (raw units), `length`, `method`, `criterion`, `energies`
/// (`None` but for diffusion), `groups` and `periods`. The instance is made
/// by `object.__new__` and its `__dict__` filled, since the frozen
/// dataclass's `__init__` sets each field through `object.__setattr__`
/// (docs/design.md, "Planning from Python").
pub fn path_object<'py>(
    py: Python<'py>,
    parts: &PathParts<'py>,
    model: &dyn Model,
    path: Path,
    method: Method,
    criterion: &Bound<'py, PyString>,
) -> PyResult<Bound<'py, PyAny>> {
    let object = py.get_type::<PyAny>();
    let out = object.call_method1(intern!(py, "__new__"), (&parts.class,))?;
    let fields = out.getattr(intern!(py, "__dict__"))?;
    let fields = fields.downcast::<PyDict>()?;
    let nodes: Vec<i64> = path.nodes.iter().map(|&n| n as i64).collect();
    // Arrays copied into numpy's own memory: one object each, where a moved
    // Rust buffer needs a second one to own it.
    fields.set_item(intern!(py, "nodes"), PyArray1::from_slice(py, &nodes))?;
    // The path's states in raw units, node by node (as `Model::nodes_raw`
    // computes them, without converting the whole map).
    let (states, dim) = match (model.network(), model.scale()) {
        (Some(net), Some(scale)) => {
            let mut s = Vec::with_capacity(path.nodes.len() * net.dim());
            for &n in &path.nodes {
                s.extend(scale.inverse_row(net.weights(n)));
            }
            (s, net.dim())
        }
        _ => (Vec::new(), 0),
    };
    let rows = states.len().checked_div(dim).unwrap_or(0);
    let view = ArrayView2::from_shape((rows, dim), &states).map_err(|e| {
        PyValueError::new_err(format!(
            "path states of {} values in rows of {dim}: {e}",
            states.len()
        ))
    })?;
    fields.set_item(intern!(py, "states"), PyArray2::from_array(py, &view))?;
    fields.set_item(intern!(py, "length"), path.length)?;
    fields.set_item(intern!(py, "method"), method_name(py, method))?;
    fields.set_item(intern!(py, "criterion"), criterion)?;
    match path.diffusion {
        Some(t) => fields.set_item(
            intern!(py, "energies"),
            PyArray1::from_slice(py, &t.energies),
        )?,
        None => fields.set_item(intern!(py, "energies"), py.None())?,
    }
    fields.set_item(intern!(py, "groups"), &parts.groups)?;
    fields.set_item(intern!(py, "periods"), &parts.periods)?;
    Ok(out)
}

/// The method's name as an interned Python string.
fn method_name(py: Python<'_>, method: Method) -> &Bound<'_, PyString> {
    match method {
        Method::Diffusion => intern!(py, "diffusion"),
        Method::Dijkstra => intern!(py, "dijkstra"),
        Method::AStar => intern!(py, "astar"),
        Method::Bfs => intern!(py, "bfs"),
    }
}
