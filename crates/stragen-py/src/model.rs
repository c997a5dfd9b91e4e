//! The native model class: one Python type over the core's `Model` trait.

use crate::arrays::{copy_rows, matrix, pairs};
use crate::call::{long_call, short_call};
use crate::errors::{busy, to_py};
use crate::plan::{path_object, target, FlatPaths, PathParts};
use numpy::{IntoPyArray, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::sync::{Arc, Mutex, OnceLock, RwLock};
use stragen_core::geometry::{Column, Topology};
use stragen_core::layout::{Group, Layout};
use stragen_core::metrics::ValidationOptions;
use stragen_core::models::{Data, Model, Progress};
use stragen_core::plan::{MapPlanner, Method};
use stragen_core::StragenError;

/// A planning method by name; `None` is the core's default.
fn parse_method(name: Option<&str>) -> PyResult<Method> {
    name.map_or(Ok(Method::default()), |m| m.parse().map_err(to_py))
}

/// Maps of up to this many nodes plan holding the GIL: a search over them
/// takes microseconds (docs/design.md, "Planning from Python").
const HELD_PLAN_NODES: usize = 2048;

/// The criterion a plan was asked for, or the planner's default.
fn criterion_or_default<'py>(
    py: Python<'py>,
    criterion: Option<Bound<'py, PyString>>,
    planner: &MapPlanner,
) -> Bound<'py, PyString> {
    criterion.unwrap_or_else(|| PyString::intern(py, planner.default_criterion()))
}

/// A non-negative integer argument, refused with a ValueError naming it.
pub fn count(name: &str, value: i64) -> PyResult<usize> {
    usize::try_from(value).map_err(|_| to_py(StragenError::param(name, value, "an integer >= 0")))
}

/// A seed: any integer in 0..2^64.
fn seed(value: Option<i128>) -> PyResult<Option<u64>> {
    value
        .map(|v| {
            u64::try_from(v)
                .map_err(|_| to_py(StragenError::param("seed", v, "an integer in [0, 2**64)")))
        })
        .transpose()
}

/// The layout of an array's columns: `[(group, columns)]` and, when known,
/// each column's unit and period (`None`: linear).
pub fn layout(
    points: &PyReadonlyArray2<'_, f64>,
    groups: Vec<(String, Vec<i64>)>,
    units: Option<Vec<String>>,
    periods: Option<Vec<Option<f64>>>,
) -> PyResult<Layout> {
    let d = points.as_array().ncols();
    let groups = groups
        .into_iter()
        .map(|(name, cols)| {
            let cols = cols
                .into_iter()
                .map(|c| {
                    usize::try_from(c).map_err(|_| {
                        StragenError::Layout(format!("group {name:?} names column {c}"))
                    })
                })
                .collect::<Result<Vec<_>, _>>()?;
            Ok(Group { name, cols })
        })
        .collect::<Result<Vec<_>, StragenError>>()
        .map_err(to_py)?;
    let mut layout = Layout::new(d, groups).map_err(to_py)?;
    if units.is_some() || periods.is_some() {
        let units = units.unwrap_or_else(|| vec![String::new(); d]);
        let periods = periods.unwrap_or_else(|| vec![None; units.len()]);
        if periods.len() != units.len() {
            return Err(to_py(StragenError::Layout(format!(
                "{} column periods for {} column units",
                periods.len(),
                units.len()
            ))));
        }
        let columns = units
            .into_iter()
            .zip(periods)
            .map(|(unit, period)| {
                let topology = match period {
                    None => Topology::Linear,
                    Some(p) => Topology::periodic(p)?,
                };
                Ok(Column { unit, topology })
            })
            .collect::<Result<Vec<_>, StragenError>>()
            .map_err(to_py)?;
        layout = layout.with_columns(columns).map_err(to_py)?;
    }
    Ok(layout)
}

/// A trained or untrained network of any kind (STRAGEN, GNG, GWR).
///
/// Frozen: every method takes `&self`, so threads never meet a borrow
/// error. The model lives in an immutable [`Snapshot`] that `fit` replaces
/// whole when it succeeds: reads (and plans) during a fit see the last
/// consistent state. A fit started while another fit or a plan runs raises
/// `stragen.exceptions.BusyError`.
#[pyclass(module = "stragen._core", name = "Model", frozen)]
pub struct PyModel {
    current: RwLock<Arc<Snapshot>>,
    activity: Mutex<Activity>,
}

/// One consistent state of a model, with the planner over it built on first use.
pub struct Snapshot {
    /// The model.
    pub model: Box<dyn Model>,
    planner: OnceLock<Arc<MapPlanner>>,
}

impl Snapshot {
    /// The planner over the trained map (built once per snapshot).
    pub fn planner(&self) -> PyResult<Arc<MapPlanner>> {
        if let Some(p) = self.planner.get() {
            return Ok(p.clone());
        }
        let p = Arc::new(MapPlanner::new(&*self.model).map_err(to_py)?);
        Ok(self.planner.get_or_init(|| p).clone())
    }
}

/// What runs on a model now.
#[derive(Default)]
struct Activity {
    fitting: bool,
    plans: usize,
}

/// Marks a fit or a plan as running until dropped.
struct Running<'a> {
    activity: &'a Mutex<Activity>,
    fit: bool,
}

impl Drop for Running<'_> {
    fn drop(&mut self) {
        let mut a = lock(self.activity);
        if self.fit {
            a.fitting = false;
        } else {
            a.plans -= 1;
        }
    }
}

/// A mutex's value, also after a panic elsewhere poisoned it (the
/// counters stay meaningful).
fn lock(m: &Mutex<Activity>) -> std::sync::MutexGuard<'_, Activity> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl PyModel {
    fn wrap(model: Box<dyn Model>) -> PyModel {
        PyModel {
            current: RwLock::new(Arc::new(Snapshot {
                model,
                planner: OnceLock::new(),
            })),
            activity: Mutex::new(Activity::default()),
        }
    }

    /// The current state (cheap: a reference count).
    pub fn snapshot(&self) -> Arc<Snapshot> {
        self.current
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }

    fn replace(&self, model: Box<dyn Model>) {
        let next = Arc::new(Snapshot {
            model,
            planner: OnceLock::new(),
        });
        *self.current.write().unwrap_or_else(|e| e.into_inner()) = next;
    }

    /// Registers a running fit, or BusyError when a fit or plan runs.
    fn start_fit(&self) -> PyResult<Running<'_>> {
        let mut a = lock(&self.activity);
        if a.fitting || a.plans > 0 {
            let what = if a.fitting {
                "another fit".to_string()
            } else {
                format!("{} plan(s)", a.plans)
            };
            return Err(busy(&format!(
                "cannot fit while {what} run(s) on this model; wait for it, or fit a copy (copy.copy(model))"
            )));
        }
        a.fitting = true;
        Ok(Running {
            activity: &self.activity,
            fit: true,
        })
    }

    /// Runs `work` on a copy of the model as a registered fit (BusyError
    /// when a fit or plan runs), and takes the copy when it succeeds.
    fn train<F>(&self, py: Python<'_>, progress: Option<Py<PyAny>>, work: F) -> PyResult<()>
    where
        F: FnOnce(&mut Box<dyn Model>, Progress<'_>) -> stragen_core::Result<()> + Send,
    {
        let _running = self.start_fit()?;
        let mut model = self.snapshot().model.clone();
        let model = long_call(py, progress.as_ref(), move |report| {
            work(&mut model, report)?;
            Ok(model)
        })?;
        self.replace(model);
        Ok(())
    }

    /// Registers a running plan (plans may run together and during a fit).
    fn start_plan(&self) -> Running<'_> {
        lock(&self.activity).plans += 1;
        Running {
            activity: &self.activity,
            fit: false,
        }
    }
}

#[pymethods]
impl PyModel {
    /// A model of `kind` from `{name: value}` parameters; names, defaults
    /// and checks are the core's, and a missing name or `None` keeps the
    /// default.
    #[staticmethod]
    fn new(kind: &str, params: &Bound<'_, PyDict>) -> PyResult<PyModel> {
        let values = crate::params::values(params)?;
        let model = stragen_core::models::build(kind, &values).map_err(to_py)?;
        Ok(PyModel::wrap(model))
    }

    /// The model's kind: "stragen", "gng" or "gwr".
    #[getter]
    fn kind(&self) -> &'static str {
        self.snapshot().model.kind()
    }

    /// Trains on `points` with column `groups` for `t_max` iterations.
    /// `progress(done, total)` is called between chunks; Ctrl-C interrupts,
    /// leaving the model as it was before the call. The model trains as a
    /// copy and replaces the current state only when training succeeds.
    #[pyo3(signature = (points, groups, t_max, progress=None, units=None, periods=None))]
    fn fit(
        &self,
        py: Python<'_>,
        points: PyReadonlyArray2<'_, f64>,
        groups: Vec<(String, Vec<i64>)>,
        t_max: i64,
        progress: Option<Py<PyAny>>,
        units: Option<Vec<String>>,
        periods: Option<Vec<Option<f64>>>,
    ) -> PyResult<()> {
        let t_max = count("t_max", t_max)?;
        let layout = layout(&points, groups, units, periods)?;
        let view = points.as_array();
        // The copy and its checks run with the GIL released, as training.
        self.train(py, progress, move |model, report| {
            let data = Data::new(copy_rows(view), layout)?;
            model.fit(&data, t_max, report)
        })
    }

    /// Trains `t` more iterations on the same data, continuing exactly where
    /// training stopped (the core's `Model::partial_fit`); as `fit`, on a
    /// copy that replaces the current state only on success.
    #[pyo3(signature = (points, groups, t, progress=None, units=None, periods=None))]
    fn partial_fit(
        &self,
        py: Python<'_>,
        points: PyReadonlyArray2<'_, f64>,
        groups: Vec<(String, Vec<i64>)>,
        t: i64,
        progress: Option<Py<PyAny>>,
        units: Option<Vec<String>>,
        periods: Option<Vec<Option<f64>>>,
    ) -> PyResult<()> {
        let t = count("t", t)?;
        let layout = layout(&points, groups, units, periods)?;
        let view = points.as_array();
        self.train(py, progress, move |model, report| {
            let data = Data::new(copy_rows(view), layout)?;
            model.partial_fit(&data, t, report)
        })
    }

    /// Replaces columns `cols` of every node with `values` (`(n_nodes,
    /// len(cols))`, raw units); the edges stay. As a fit, on a copy that
    /// replaces the current state only on success (BusyError while a fit or
    /// plan runs).
    fn set_node_columns(
        &self,
        py: Python<'_>,
        cols: Vec<usize>,
        values: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<()> {
        let (values, _, _) = crate::arrays::rows(&values);
        self.train(py, None, move |model, _| {
            stragen_core::models::edit::set_node_columns(model.as_mut(), &cols, &values)
        })
    }

    /// An independent model in the same state (cheap: the state is shared
    /// until one of them is fitted again).
    fn copy(&self) -> PyModel {
        let snap = self.snapshot();
        PyModel {
            current: RwLock::new(snap),
            activity: Mutex::new(Activity::default()),
        }
    }

    /// Pickle support through the versioned JSON document (never pickle's
    /// own object graph).
    fn __reduce__(&self, py: Python<'_>) -> PyResult<(Py<PyAny>, (String,))> {
        let text = self.to_json(py)?;
        let from_json = py.get_type::<PyModel>().getattr("from_json")?;
        Ok((from_json.unbind(), (text,)))
    }

    /// Whether the model has been trained.
    #[getter]
    fn trained(&self) -> bool {
        self.snapshot().model.network().is_some()
    }

    /// Number of nodes (0 before training).
    #[getter]
    fn n_nodes(&self) -> usize {
        self.snapshot().model.network().map_or(0, |n| n.n_nodes())
    }

    /// Number of edges (0 before training).
    #[getter]
    fn n_edges(&self) -> usize {
        self.snapshot().model.network().map_or(0, |n| n.n_edges())
    }

    /// Node weights in raw data units, `(n, D)` float64.
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let snap = self.snapshot();
        let model = &snap.model;
        let d = model.layout().map_or(0, |l| l.dim());
        matrix(py, model.nodes_raw(), d)
    }

    /// Edges as an `(m, 2)` int64 array of node indices.
    #[getter]
    fn edges<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<i64>> {
        let list = self
            .snapshot()
            .model
            .network()
            .map(|n| n.edge_pairs())
            .unwrap_or_default();
        pairs(py, &list)
    }

    /// Times each node won, int64.
    #[getter]
    fn wins<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<i64>> {
        let v: Vec<i64> = self
            .snapshot()
            .model
            .network()
            .map(|n| (0..n.n_nodes()).map(|i| n.wins(i) as i64).collect())
            .unwrap_or_default();
        v.into_pyarray(py)
    }

    /// Data row each node was created at (-1 for interpolated nodes), int64.
    #[getter]
    fn origins<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<i64>> {
        let v: Vec<i64> = self
            .snapshot()
            .model
            .network()
            .map(|n| {
                (0..n.n_nodes())
                    .map(|i| n.origin(i).map_or(-1, |o| o as i64))
                    .collect()
            })
            .unwrap_or_default();
        v.into_pyarray(py)
    }

    /// Adaptation steps that moved each node, int64.
    #[getter]
    fn moves<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<i64>> {
        let v: Vec<i64> = self
            .snapshot()
            .model
            .network()
            .map(|n| (0..n.n_nodes()).map(|i| n.moves(i) as i64).collect())
            .unwrap_or_default();
        v.into_pyarray(py)
    }

    /// Node weights in the model's learning units (normalised for STRAGEN).
    #[getter]
    fn nodes_internal<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        match self.snapshot().model.network() {
            Some(n) => matrix(py, n.all_weights().to_vec(), n.dim()),
            None => matrix(py, Vec::new(), 0),
        }
    }

    /// The training history as a dict of arrays.
    #[getter]
    fn history<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let snap = self.snapshot();
        let h = snap.model.history();
        let out = PyDict::new(py);
        let ints = |v: &[u64]| v.iter().map(|&x| x as i64).collect::<Vec<i64>>();
        out.set_item("iteration", ints(&h.iteration).into_pyarray(py))?;
        out.set_item("nodes", ints(&h.nodes).into_pyarray(py))?;
        out.set_item("edges", ints(&h.edges).into_pyarray(py))?;
        out.set_item(
            "validation_error",
            h.validation_error.clone().into_pyarray(py),
        )?;
        out.set_item(
            "validation_error_winner",
            h.validation_error_winner.clone().into_pyarray(py),
        )?;
        out.set_item("capped_at", h.capped_at)?;
        Ok(out)
    }

    /// What the off-line pruning phase removed, as a dict (None otherwise).
    #[getter]
    fn prune_report<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        match self
            .snapshot()
            .model
            .extras()
            .get("prune")
            .filter(|v| !v.is_null())
        {
            None => Ok(None),
            Some(v) => Ok(Some(
                py.import("json")?.call_method1("loads", (v.to_string(),))?,
            )),
        }
    }

    /// The unit of each column of the training data (`""` where none was
    /// given); empty before training.
    #[getter]
    fn units(&self) -> Vec<String> {
        let snap = self.snapshot();
        snap.model.layout().map_or_else(Vec::new, |l| {
            (0..l.dim()).map(|c| l.column(c).unit).collect()
        })
    }

    /// The period of each column of the training data (`None`: linear);
    /// empty before training.
    #[getter]
    fn periods(&self) -> Vec<Option<f64>> {
        let snap = self.snapshot();
        snap.model.layout().map_or_else(Vec::new, |l| {
            (0..l.dim())
                .map(|c| l.column(c).topology.period())
                .collect()
        })
    }

    /// The groups of the training data, `[(name, columns)]`.
    #[getter]
    fn groups(&self) -> Vec<(String, Vec<usize>)> {
        self.snapshot()
            .model
            .layout()
            .map(|l| {
                l.groups()
                    .iter()
                    .map(|g| (g.name.clone(), g.cols.clone()))
                    .collect()
            })
            .unwrap_or_default()
    }

    /// Validation error (thesis 6.1.2): `(raw, normalised)` mean distance from
    /// `iterations` Motor-Babbling samples of `points` to their nearest node.
    #[pyo3(signature = (points, groups, iterations, group=None, q=None, seed=None, model_winner=false))]
    #[allow(clippy::too_many_arguments)]
    fn validation_error(
        &self,
        py: Python<'_>,
        points: PyReadonlyArray2<'_, f64>,
        groups: Vec<(String, Vec<i64>)>,
        iterations: i64,
        group: Option<String>,
        q: Option<i64>,
        seed: Option<i128>,
        model_winner: bool,
    ) -> PyResult<(f64, f64)> {
        let iterations = count("iterations", iterations)?;
        let q = q.map(|v| count("q", v)).transpose()?;
        let seed = self::seed(seed)?;
        let layout = layout(&points, groups, None, None)?;
        let view = points.as_array();
        let options = ValidationOptions {
            group,
            iterations,
            q,
            seed,
            model_winner,
        };
        let snap = self.snapshot();
        let v = long_call(py, None, |report| {
            let data = Data::new(copy_rows(view), layout)?;
            snap.model.validation_error(&data, &options, report)
        })?;
        Ok((v.raw, v.normalized))
    }

    /// The parameters, every default filled in, as a JSON object.
    fn params_json(&self) -> String {
        self.snapshot().model.params_value().to_string()
    }

    /// The model as a versioned JSON document (see `stragen_core::persist`).
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        let snap = self.snapshot();
        let model = &snap.model;
        py.detach(|| stragen_core::persist::to_json(&**model))
            .map_err(to_py)
    }

    /// Reads a model from a JSON document written by `to_json`.
    #[staticmethod]
    fn from_json(py: Python<'_>, text: &str) -> PyResult<PyModel> {
        let inner = py
            .detach(|| stragen_core::persist::from_json(text))
            .map_err(to_py)?;
        Ok(PyModel::wrap(inner))
    }

    /// Plans from `start` to `goal` through `via` (thesis 6.2.3, 6.3.2).
    /// Targets are node ids, full states, or `{group: values}` dicts;
    /// `method` and `criterion` default to the core's choice (`None`).
    /// `parts` is `(Path, groups, periods)`: the Python class of the
    /// result and what it takes from the map ([`path_object`]).
    #[pyo3(signature = (parts, start, goal, via=None, method=None, criterion=None))]
    #[allow(clippy::too_many_arguments)]
    fn plan<'py>(
        &self,
        py: Python<'py>,
        parts: PathParts<'py>,
        start: &Bound<'py, PyAny>,
        goal: &Bound<'py, PyAny>,
        via: Option<Vec<Bound<'py, PyAny>>>,
        method: Option<&str>,
        criterion: Option<Bound<'py, PyString>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let _running = self.start_plan();
        let method = parse_method(method)?;
        let (start, goal) = (target(start)?, target(goal)?);
        let via = via
            .unwrap_or_default()
            .iter()
            .map(target)
            .collect::<PyResult<Vec<_>>>()?;
        let snap = self.snapshot();
        let planner = snap.planner()?;
        let criterion = criterion_or_default(py, criterion, &planner);
        let name = criterion.to_str()?;
        let search = |report: &mut dyn FnMut(usize, usize) -> bool| {
            planner.plan(&start, &goal, &via, method, name, report)
        };
        let small = snap
            .model
            .network()
            .is_none_or(|net| net.n_nodes() <= HELD_PLAN_NODES);
        let path = if small {
            short_call(py, search)
        } else {
            long_call(py, None, search)
        }?;
        path_object(py, &parts, snap.model.as_ref(), path, method, &criterion)
    }

    /// Plans every `(starts[i], goals[i])` pair in parallel (the GIL is
    /// released). Returns the paths laid end to end ([`FlatPaths`]), with
    /// each failed pair's exception (a `stragen.exceptions` instance).
    #[pyo3(signature = (starts, goals, method=None, criterion=None))]
    fn plan_batch<'py>(
        &self,
        py: Python<'py>,
        starts: Vec<Bound<'py, PyAny>>,
        goals: Vec<Bound<'py, PyAny>>,
        method: Option<&str>,
        criterion: Option<Bound<'py, PyString>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        if starts.len() != goals.len() {
            return Err(to_py(StragenError::Shape {
                what: "goals".into(),
                got: format!("{} targets", goals.len()),
                expected: format!("{} (one per start)", starts.len()),
            }));
        }
        let _running = self.start_plan();
        let method = parse_method(method)?;
        let pairs = starts
            .iter()
            .zip(&goals)
            .map(|(a, b)| Ok((target(a)?, target(b)?)))
            .collect::<PyResult<Vec<_>>>()?;
        let snap = self.snapshot();
        let planner = snap.planner()?;
        let criterion = criterion_or_default(py, criterion, &planner);
        let name = criterion.to_str()?;
        let model = snap.model.as_ref();
        let flat = long_call(py, None, |report| {
            let batch = planner.plan_many(&pairs, method, name, report)?;
            Ok(FlatPaths::new(model, batch, method))
        })?;
        let out = flat.into_dict(py)?;
        out.set_item("method", method.name())?;
        out.set_item("criterion", criterion)?;
        Ok(out)
    }

    /// The cost of every edge (in `edges` order) under `criterion`: a group
    /// (distance on its columns, raw units) or `"hops"`; `None` is the
    /// planner's default criterion.
    #[pyo3(signature = (criterion=None))]
    fn edge_costs<'py>(
        &self,
        py: Python<'py>,
        criterion: Option<String>,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let planner = self.snapshot().planner()?;
        let criterion = criterion.unwrap_or_else(|| planner.default_criterion().to_string());
        Ok(planner
            .edge_costs(&criterion)
            .map_err(to_py)?
            .into_pyarray(py))
    }

    /// Index of the node a target resolves to (pattern completion).
    fn resolve(&self, target_obj: &Bound<'_, PyAny>) -> PyResult<usize> {
        let t = target(target_obj)?;
        self.snapshot().planner()?.resolve(&t).map_err(to_py)
    }

    fn __repr__(&self) -> String {
        format!(
            "<stragen._core.Model kind={} nodes={} edges={}>",
            self.kind(),
            self.n_nodes(),
            self.n_edges()
        )
    }
}
