//! Plan targets from Python objects and paths back to Python dicts.

use crate::arrays::numpy_kind;
use crate::errors::to_py;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyString};
use stragen_core::models::Model;
use stragen_core::plan::{Method, Path, PlanBatch, Target};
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
    // `object.__new__`, looked up once.
    static NEW_OBJECT: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    let new_object = NEW_OBJECT.get_or_try_init(py, || {
        py.get_type::<PyAny>()
            .getattr(intern!(py, "__new__"))
            .map(Bound::unbind)
    })?;
    let out = new_object.bind(py).call1((&parts.class,))?;
    let fields = out.getattr(intern!(py, "__dict__"))?;
    let fields = fields.downcast::<PyDict>()?;
    // Arrays made in numpy's memory and written there: no Rust buffer to
    // copy from (the states of a short path were a tenth of its cost).
    let k = path.nodes.len();
    let nodes = PyArray1::<i64>::zeros(py, [k], false);
    // SAFETY: the array was just made, contiguous, and nothing else holds it.
    for (out, &n) in unsafe { nodes.as_slice_mut() }?.iter_mut().zip(&path.nodes) {
        *out = n as i64;
    }
    fields.set_item(intern!(py, "nodes"), nodes)?;
    let states = PyArray2::<f64>::zeros(py, [k, state_dim(model)], false);
    // SAFETY: as above.
    write_states(model, &path.nodes, unsafe { states.as_slice_mut() }?);
    fields.set_item(intern!(py, "states"), states)?;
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

/// Columns of a state of the map (0 before training).
fn state_dim(model: &dyn Model) -> usize {
    model.network().map_or(0, |net| net.dim())
}

/// Appends the states of `nodes` in raw units, node by node (as
/// `Model::nodes_raw` computes them, without converting the whole map).
fn push_states(model: &dyn Model, nodes: &[usize], out: &mut Vec<f64>) {
    let start = out.len();
    out.resize(start + nodes.len() * state_dim(model), 0.0);
    write_states(model, nodes, &mut out[start..]);
}

/// The states of `nodes` written into `out`, `nodes.len()` rows of the
/// map's columns.
fn write_states(model: &dyn Model, nodes: &[usize], out: &mut [f64]) {
    if let (Some(net), Some(scale)) = (model.network(), model.scale()) {
        let dim = net.dim();
        for (row, &n) in out.chunks_exact_mut(dim.max(1)).zip(nodes) {
            scale.inverse_row_into(net.weights(n), row);
        }
    }
}

/// The paths of a batch laid end to end, in raw units: what
/// `stragen.plan.PathBatch` holds. Pair `k`'s nodes are
/// `nodes[offsets[k]..offsets[k + 1]]` (none for a failed pair), and so
/// are its rows of `states` and, for diffusion, of `energies`.
pub struct FlatPaths {
    /// Every path's nodes, one path after the other.
    pub nodes: Vec<i64>,
    /// Where each pair's nodes start, and one past the last.
    pub offsets: Vec<i64>,
    /// Each pair's length (NaN for a failed pair).
    pub lengths: Vec<f64>,
    /// The nodes' states, row-major, `dim` columns.
    pub states: Vec<f64>,
    /// Columns of `states`.
    pub dim: usize,
    /// The nodes' diffusion energies (normalised per sweep); `None` for the
    /// other methods.
    pub energies: Option<Vec<f64>>,
    /// The failed pairs, by index, with their errors.
    pub failures: Vec<(usize, StragenError)>,
}

impl FlatPaths {
    /// Lays out a batch's results (no Python involved: callable with the
    /// GIL released).
    pub fn new(model: &dyn Model, batch: PlanBatch, method: Method) -> FlatPaths {
        let dim = state_dim(model);
        let total: usize = batch
            .results
            .iter()
            .map(|r| r.as_ref().map_or(0, |p| p.nodes.len()))
            .sum();
        let mut flat = FlatPaths {
            nodes: Vec::with_capacity(total),
            offsets: Vec::with_capacity(batch.len() + 1),
            lengths: Vec::with_capacity(batch.len()),
            states: Vec::with_capacity(total * dim),
            dim,
            energies: (method == Method::Diffusion).then(|| Vec::with_capacity(total)),
            failures: Vec::new(),
        };
        flat.offsets.push(0);
        for (k, result) in batch.results.into_iter().enumerate() {
            match result {
                Ok(path) => {
                    flat.nodes.extend(path.nodes.iter().map(|&n| n as i64));
                    push_states(model, &path.nodes, &mut flat.states);
                    if let (Some(out), Some(t)) = (&mut flat.energies, &path.diffusion) {
                        out.extend_from_slice(&t.energies);
                    }
                    flat.lengths.push(path.length);
                }
                Err(e) => {
                    flat.failures.push((k, e));
                    flat.lengths.push(f64::NAN);
                }
            }
            flat.offsets.push(flat.nodes.len() as i64);
        }
        flat
    }

    /// The batch as a dict of numpy arrays (`nodes`, `offsets`, `lengths`,
    /// `states`, `energies` or `None`) and `failures`, a list of
    /// `(index, exception)`.
    pub fn into_dict(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let out = PyDict::new(py);
        out.set_item("nodes", self.nodes.into_pyarray(py))?;
        out.set_item("offsets", self.offsets.into_pyarray(py))?;
        out.set_item("lengths", self.lengths.into_pyarray(py))?;
        out.set_item("states", crate::arrays::matrix(py, self.states, self.dim))?;
        out.set_item("energies", self.energies.map(|e| e.into_pyarray(py)))?;
        let failures = self
            .failures
            .into_iter()
            .map(|(k, e)| (k, to_py(e).into_value(py)))
            .collect::<Vec<_>>();
        out.set_item("failures", failures)?;
        Ok(out)
    }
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
