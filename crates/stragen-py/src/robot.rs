//! Robots: the core's kinematic chain, its forward kinematics and the
//! collision queries of its links against a scene. Arrays in, arrays out;
//! every check is the core's.

use crate::arrays::rows;
use crate::call::long_call;
use crate::errors::to_py;
use numpy::ndarray::{Array1, Array3, Array4};
use numpy::{IntoPyArray, PyArray1, PyArray3, PyArray4, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use std::borrow::Cow;
use stragen_core::robot::{self, Chain, Convention, DhRow, Joint, LinkGeometry, Scene, Shape};
use stragen_core::StragenError;

/// A 4x4 transform from a `(4, 4)` array.
fn matrix4(what: &str, m: &PyReadonlyArray2<'_, f64>) -> PyResult<nalgebra::Matrix4<f64>> {
    let (data, r, c) = rows(m);
    if (r, c) != (4, 4) {
        return Err(to_py(StragenError::Shape {
            what: what.into(),
            got: format!("({r}, {c})"),
            expected: "(4, 4), a homogeneous transform".into(),
        }));
    }
    Ok(nalgebra::Matrix4::from_row_slice(&data))
}

/// Row-major configurations from an `(N, dof)` array, checked by the core:
/// the array's own memory when it is C-contiguous (a batch of 1e6 PUMA
/// configurations is 48 MB, whose copy was a tenth of `fk`), else a copy.
/// The calls read it with the GIL released, as numpy's own loops do: the
/// docstrings ask not to write to `q` from another thread meanwhile.
fn configurations<'a>(chain: &Chain, q: &'a PyReadonlyArray2<'_, f64>) -> PyResult<Cow<'a, [f64]>> {
    let d = q.as_array().ncols();
    if d != chain.dof() {
        return Err(to_py(StragenError::Shape {
            what: "q".into(),
            got: format!("(N, {d})"),
            expected: format!("(N, {}), one value per joint", chain.dof()),
        }));
    }
    // `as_slice` also takes a Fortran-ordered array, whose memory is not
    // row-major: only a C-contiguous one is read in place.
    Ok(match q.as_slice() {
        Ok(slice) if q.is_c_contiguous() => Cow::Borrowed(slice),
        _ => Cow::Owned(rows(q).0),
    })
}

/// A serial chain from DH rows `(a, alpha, d, theta_offset, joint)`, a
/// convention (`"standard"` or `"modified"`), base and tool transforms and
/// `(dof, 2)` joint limits.
#[pyclass(name = "Chain", module = "stragen._core", frozen)]
pub struct PyChain {
    pub(crate) chain: Chain,
}

#[pymethods]
impl PyChain {
    #[new]
    #[pyo3(signature = (rows, convention, base, tool, qlim))]
    fn new(
        rows: Vec<(f64, f64, f64, f64, String)>,
        convention: &str,
        base: PyReadonlyArray2<'_, f64>,
        tool: PyReadonlyArray2<'_, f64>,
        qlim: Vec<(f64, f64)>,
    ) -> PyResult<Self> {
        let rows = rows
            .into_iter()
            .enumerate()
            .map(|(i, (a, alpha, d, theta_offset, joint))| {
                let joint = Joint::parse(&format!("rows[{i}].joint"), &joint)?;
                Ok(DhRow {
                    a,
                    alpha,
                    d,
                    theta_offset,
                    joint,
                    qlim: None,
                })
            })
            .collect::<stragen_core::Result<Vec<_>>>()
            .map_err(to_py)?;
        let convention = Convention::parse(convention).map_err(to_py)?;
        let base = matrix4("base", &base)?;
        let tool = matrix4("tool", &tool)?;
        let chain =
            Chain::new(rows, convention, Some(base), Some(tool), Some(qlim)).map_err(to_py)?;
        Ok(PyChain { chain })
    }

    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// Poses of frames `0..dof` (tool not applied), `(N, dof + 1, 4, 4)`.
    fn frames<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray4<f64>>> {
        let data = configurations(&self.chain, &q)?;
        let k = self.chain.dof() + 1;
        let out = long_call(py, None, |_| self.chain.frames(&data))?;
        let n = out.len() / (16 * k);
        let arr = Array4::from_shape_vec((n, k, 4, 4), out).expect("n * k poses");
        Ok(arr.into_pyarray(py))
    }

    /// Effector poses (tool applied), `(N, 4, 4)`.
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let data = configurations(&self.chain, &q)?;
        let out = long_call(py, None, |_| self.chain.fk(&data))?;
        let n = out.len() / 16;
        let arr = Array3::from_shape_vec((n, 4, 4), out).expect("n poses");
        Ok(arr.into_pyarray(py))
    }
}

/// Obstacles `(kind, values)` (`"disc"`/`"sphere"`: centre then radius;
/// `"rectangle"`/`"box"`: lo then hi, then optionally rpy; `"cylinder"`:
/// centre, radius, length, rpy; `"plane"`: normal, offset) or `("mesh",
/// values, file)` (values: xyz, rpy, scale), and a padding distance.
#[pyclass(name = "Scene", module = "stragen._core", frozen)]
pub struct PyScene {
    pub(crate) scene: Scene,
}

/// One shape of a scene from `(kind, values)` or `(kind, values, file)`.
fn scene_shape(i: usize, item: &Bound<'_, PyAny>) -> PyResult<Shape> {
    let what = format!("shapes[{i}]");
    if let Ok((kind, values, file)) = item.extract::<(String, Vec<f64>, String)>() {
        if kind != "mesh" || values.len() != 9 {
            return Err(to_py(StragenError::param(
                &what,
                format!("({kind:?}, {} values, {file:?})", values.len()),
                "(\"mesh\", [xyz (3), rpy (3), scale (3)], file)",
            )));
        }
        let three = |k: usize| [values[k], values[k + 1], values[k + 2]];
        return Shape::mesh(
            &what,
            std::path::Path::new(&file),
            three(0),
            three(3),
            three(6),
        )
        .map_err(to_py);
    }
    let (kind, values) = item.extract::<(String, Vec<f64>)>()?;
    Shape::from_parts(&what, &kind, &values).map_err(to_py)
}

#[pymethods]
impl PyScene {
    #[new]
    #[pyo3(signature = (shapes, padding=0.0))]
    fn new(py: Python<'_>, shapes: Vec<Bound<'_, PyAny>>, padding: f64) -> PyResult<Self> {
        let shapes = shapes
            .iter()
            .enumerate()
            .map(|(i, item)| scene_shape(i, item))
            .collect::<PyResult<Vec<_>>>()?;
        let scene = py.detach(|| Scene::new(shapes, padding)).map_err(to_py)?;
        Ok(PyScene { scene })
    }

    /// Number of shapes.
    fn __len__(&self) -> usize {
        self.scene.shapes().len()
    }

    /// The padding distance.
    #[getter]
    fn padding(&self) -> f64 {
        self.scene.padding()
    }

    /// Whether each segment `p0[i] p1[i]` (`(N, 3)` each) comes within
    /// `radius` plus the padding of a shape.
    #[pyo3(signature = (p0, p1, radius=0.0))]
    fn segment_hits<'py>(
        &self,
        py: Python<'py>,
        p0: PyReadonlyArray2<'py, f64>,
        p1: PyReadonlyArray2<'py, f64>,
        radius: f64,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let (a, b) = (segment_ends(&p0, "p0")?, segment_ends(&p1, "p1")?);
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(to_py(StragenError::param(
                "radius",
                radius,
                "a finite radius >= 0",
            )));
        }
        let out = long_call(py, None, |_| {
            Ok(a.iter()
                .zip(&b)
                .map(|(a, b)| self.scene.segment_hits(a, b, radius))
                .collect::<Vec<_>>())
        })?;
        Ok(Array1::from_vec(out).into_pyarray(py))
    }

    /// Distance from each segment to the padded shapes, `(N,)`: signed
    /// (negative when they meet) or unsigned (0 when they meet).
    #[pyo3(signature = (p0, p1, signed=false))]
    fn segment_distance<'py>(
        &self,
        py: Python<'py>,
        p0: PyReadonlyArray2<'py, f64>,
        p1: PyReadonlyArray2<'py, f64>,
        signed: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (a, b) = (segment_ends(&p0, "p0")?, segment_ends(&p1, "p1")?);
        let out = long_call(py, None, |_| {
            Ok(a.iter()
                .zip(&b)
                .map(|(a, b)| {
                    let d = self.scene.segment_signed_distance(a, b, 0.0);
                    if signed {
                        d
                    } else {
                        d.max(0.0)
                    }
                })
                .collect::<Vec<_>>())
        })?;
        Ok(Array1::from_vec(out).into_pyarray(py))
    }
}

/// `(N, 3)` segment ends.
fn segment_ends(p: &PyReadonlyArray2<'_, f64>, what: &str) -> PyResult<Vec<[f64; 3]>> {
    let (data, n, d) = rows(p);
    if d != 3 {
        return Err(to_py(StragenError::Shape {
            what: what.into(),
            got: format!("({n}, {d})"),
            expected: "(N, 3)".into(),
        }));
    }
    stragen_core::error::check_finite(what, &data, 3).map_err(to_py)?;
    Ok(data.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
}

/// Link geometry of `chain` with one radius per link.
pub(crate) fn geometry(chain: &PyChain, radii: Vec<f64>) -> PyResult<LinkGeometry> {
    LinkGeometry::new(chain.chain.clone(), Some(radii)).map_err(to_py)
}

/// Whether each configuration of `q` puts a link (a capsule of the given
/// per-link radius between consecutive frame origins of `chain`, the last
/// ending at the tool point) on a shape of `scene`, `(N,)`.
#[pyfunction]
#[pyo3(signature = (chain, radii, scene, q))]
pub fn collides<'py>(
    py: Python<'py>,
    chain: &PyChain,
    radii: Vec<f64>,
    scene: &PyScene,
    q: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<bool>>> {
    let geom = geometry(chain, radii)?;
    let data = configurations(&chain.chain, &q)?;
    let out = long_call(py, None, |_| robot::collides(&geom, &scene.scene, &data))?;
    Ok(Array1::from_vec(out).into_pyarray(py))
}

/// Clearance of each configuration of `q`: the least distance from the
/// links to the padded shapes, signed (negative when they overlap) or not;
/// `inf` for an empty scene, `(N,)`.
#[pyfunction]
#[pyo3(signature = (chain, radii, scene, q, signed=true))]
pub fn clearance<'py>(
    py: Python<'py>,
    chain: &PyChain,
    radii: Vec<f64>,
    scene: &PyScene,
    q: PyReadonlyArray2<'py, f64>,
    signed: bool,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let geom = geometry(chain, radii)?;
    let data = configurations(&chain.chain, &q)?;
    let out = long_call(py, None, |_| {
        robot::clearance(&geom, &scene.scene, &data, signed)
    })?;
    Ok(Array1::from_vec(out).into_pyarray(py))
}
