//! Models and limits for Python: `pvc.Constraint` (the base) and its subclasses
//! `JointModels`, `LinearDynamics`, `VelocityLimits`, `AccelerationLimits`, and
//! `GridConstraint`, the generic form that takes the coefficients `m, c, d, g` of
//! `lo ≤ m·s̈ + c·ṡ² + d·ṡ + g ≤ hi` on a grid as arrays (for a user's own dynamics from
//! pinocchio, Drake or by hand): pvc-spec's `UserRows`, the same rows a problem file's
//! `user_rows` constraint reads from a CSV.
//!
//! Every constructor validates eagerly, so a bad model raises `pvc.ModelError` where it is
//! built, not later in `solve`. Units: SI and radians (inputs in the model's unit: N·m, or
//! the thesis's velocity reference in rad/s).

use std::sync::Arc;

use numpy::PyArray1;
use pvc_opt::error::ModelError as RustModelError;
use pvc_opt::models::{
    AccelerationLimits as RAcc, JointModels as RJoint, LinearDynamics as RLin, VelocityLimits as RVel,
};
use pvc_opt::names::UnknownName;
use pvc_opt::rows::{Constraint as RConstraint, RowKind};
use pvc_spec::UserRows;
use pyo3::prelude::*;

use crate::arrays::{matrix, ndim, scalar_or_vector_n, to_py1, vector, Matrix};
use crate::errors::{guarded, input_err, ModelError};

fn model_err(e: RustModelError) -> PyErr {
    ModelError::new_err(e.to_string())
}

/// A source of constraint rows along the path: the base class of every model and limit.
#[pyclass(subclass, frozen, module = "pvc")]
pub struct Constraint {
    pub inner: Arc<dyn RConstraint>,
}

impl Constraint {
    fn init(c: impl RConstraint + 'static) -> PyClassInitializer<Self> {
        PyClassInitializer::from(Constraint { inner: Arc::new(c) })
    }
}

#[pymethods]
impl Constraint {
    /// Rows written at every path point.
    #[getter]
    fn num_rows(&self) -> usize {
        self.inner.num_rows()
    }

    /// Joints the constraint is written for (`None`: any).
    #[getter]
    fn dof(&self) -> Option<usize> {
        self.inner.dof()
    }

    /// Short name used in error messages.
    #[getter]
    fn name(&self) -> String {
        self.inner.name().to_string()
    }

    fn __repr__(&self) -> String {
        format!("<pvc constraint {:?}: {} rows>", self.inner.name(), self.inner.num_rows())
    }
}

/// The thesis's identified joint models `K u = T q̈ + q̇` (eq. 4.5), input bounds in rad/s.
#[pyclass(extends = Constraint, frozen, module = "pvc")]
pub struct JointModels(pub RJoint);

#[pymethods]
impl JointModels {
    /// From gains `K` (nonzero), time constants `T` (s, ≥ 0) and input bounds `u_min < u_max`
    /// (rad/s; scalars are broadcast).
    #[new]
    #[pyo3(signature = (K, T, u_min, u_max))]
    #[allow(non_snake_case)]
    fn new(
        K: &Bound<'_, PyAny>,
        T: &Bound<'_, PyAny>,
        u_min: &Bound<'_, PyAny>,
        u_max: &Bound<'_, PyAny>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let k = vector(K, "K")?;
        let n = k.len();
        let t = scalar_or_vector_n(T, "T", n)?;
        let lo = scalar_or_vector_n(u_min, "u_min", n)?;
        let hi = scalar_or_vector_n(u_max, "u_max", n)?;
        let m = guarded("building joint models", || RJoint::new(k, t, lo, hi).map_err(model_err))?;
        Ok(Constraint::init(m.clone()).add_subclass(JointModels(m)))
    }

    /// The IRB140 models of the thesis (appendix D.1), input bounds ±5 % of ABB's maximum
    /// joint speeds (3.49, 3.49, 4.53, 6.28, 6.28, 7.85 rad/s).
    #[staticmethod]
    fn irb140(py: Python<'_>) -> PyResult<Py<JointModels>> {
        let m = RJoint::irb140();
        Py::new(py, Constraint::init(m.clone()).add_subclass(JointModels(m)))
    }

    /// Static gains `K_i`, shape `(n,)`.
    #[getter(K)]
    fn k<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1(py, self.0.k.clone())
    }
    /// Time constants `T_i` (s), shape `(n,)`.
    #[getter(T)]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1(py, self.0.t.clone())
    }
    /// Lower input bounds (rad/s), shape `(n,)`.
    #[getter]
    fn u_min<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1(py, self.0.u_min.clone())
    }
    /// Upper input bounds (rad/s), shape `(n,)`.
    #[getter]
    fn u_max<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1(py, self.0.u_max.clone())
    }
}

/// Reads `M` or `D`: an `(n, n)` matrix, or a 1-D array of its diagonal.
fn square(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Matrix> {
    if ndim(obj, name)? == 1 {
        let v = vector(obj, name)?;
        let n = v.len();
        let mut data = vec![0.0; n * n];
        for (i, x) in v.iter().enumerate() {
            data[i * n + i] = *x;
        }
        return Ok(Matrix { data, rows: n, cols: n });
    }
    matrix(obj, name)
}

/// Constant-coefficient linear dynamics `M q̈ + D q̇ = τ` (thesis eq. 2.8), `tau_min ≤ τ ≤ tau_max`.
#[pyclass(extends = Constraint, frozen, module = "pvc")]
pub struct LinearDynamics;

#[pymethods]
impl LinearDynamics {
    /// `M`, `D`: `(n, n)` matrices or 1-D diagonals; `tau_min`, `tau_max`: scalars or `(n,)`.
    #[new]
    #[pyo3(signature = (M, D, tau_min, tau_max))]
    #[allow(non_snake_case)]
    fn new(
        M: &Bound<'_, PyAny>,
        D: &Bound<'_, PyAny>,
        tau_min: &Bound<'_, PyAny>,
        tau_max: &Bound<'_, PyAny>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let (m, d) = (square(M, "M")?, square(D, "D")?);
        let n = m.rows;
        let lo = scalar_or_vector_n(tau_min, "tau_min", n)?;
        let hi = scalar_or_vector_n(tau_max, "tau_max", n)?;
        let dm = |x: &Matrix| nalgebra_matrix(x);
        let model = guarded("building linear dynamics", || RLin::new(dm(&m), dm(&d), lo, hi).map_err(model_err))?;
        Ok(Constraint::init(model).add_subclass(LinearDynamics))
    }
}

fn nalgebra_matrix(x: &Matrix) -> nalgebra::DMatrix<f64> {
    nalgebra::DMatrix::from_row_slice(x.rows, x.cols, &x.data)
}

/// Joint velocity limits `|q̇_i| ≤ qd_max_i` (rad/s, > 0).
#[pyclass(extends = Constraint, frozen, module = "pvc")]
pub struct VelocityLimits;

#[pymethods]
impl VelocityLimits {
    /// `qd_max`: shape `(n,)`, rad/s, positive.
    #[new]
    fn new(qd_max: &Bound<'_, PyAny>) -> PyResult<PyClassInitializer<Self>> {
        let v = vector(qd_max, "qd_max")?;
        let c = guarded("building velocity limits", || RVel::new(v).map_err(model_err))?;
        Ok(Constraint::init(c).add_subclass(VelocityLimits))
    }
}

/// Joint acceleration limits `qdd_min ≤ q̈ ≤ qdd_max` (rad/s²).
#[pyclass(extends = Constraint, frozen, module = "pvc")]
pub struct AccelerationLimits;

#[pymethods]
impl AccelerationLimits {
    /// `qdd_max`: shape `(n,)`, rad/s²; `qdd_min` defaults to `-qdd_max` (symmetric).
    #[new]
    #[pyo3(signature = (qdd_max, qdd_min=None))]
    fn new(qdd_max: &Bound<'_, PyAny>, qdd_min: Option<&Bound<'_, PyAny>>) -> PyResult<PyClassInitializer<Self>> {
        let hi = vector(qdd_max, "qdd_max")?;
        let lo = match qdd_min {
            Some(o) => scalar_or_vector_n(o, "qdd_min", hi.len())?,
            None => hi.iter().map(|x| -x).collect(),
        };
        let c = guarded("building acceleration limits", || RAcc::new(lo, hi).map_err(model_err))?;
        Ok(Constraint::init(c).add_subclass(AccelerationLimits))
    }
}

/// The generic form: coefficients `m, c, d, g` of `lo ≤ m·s̈ + c·ṡ² + d·ṡ + g ≤ hi` given on a
/// grid `s` (shape `(N+1,)`), each of shape `(N+1, n)` (one row per joint, or per entry of
/// `joints`) or `(N+1,)` (a single row on no joint); `lo`, `hi` scalars, `(n,)` or `(N+1, n)`
/// (`(N+1,)` for a single row). The dense check evaluates these rows by the same linear
/// interpolation: it proves the interpolated rows, not the model they were sampled from.
#[pyclass(extends = Constraint, frozen, module = "pvc")]
pub struct GridConstraint {
    s: Vec<f64>,
}

/// A bound given as a scalar, `(n,)` or `(N+1, n)` (for a single row also `(N+1,)`), expanded
/// to `(N+1) × n`.
fn bound_table(obj: &Bound<'_, PyAny>, name: &str, points: usize, n: usize, single: bool) -> PyResult<Vec<f64>> {
    let dims = ndim(obj, name)?;
    if single && dims == 1 {
        return crate::arrays::vector(obj, name).and_then(|v| match v.len() {
            1 => Ok(vec![v[0]; points]),
            x if x == points => Ok(v),
            x => Err(input_err(format!("{name}: expected {points} values (one per grid point), got {x}"))),
        });
    }
    if dims == 2 {
        let m = crate::arrays::matrix_shape(obj, name, points, n, "(one row per grid point)")?;
        return Ok(m.data);
    }
    let v = scalar_or_vector_n(obj, name, n)?;
    Ok((0..points).flat_map(|_| v.iter().copied()).collect())
}

#[pymethods]
impl GridConstraint {
    #[new]
    #[pyo3(signature = (s, m, c, d, g, lo, hi, *, kind="input", joints=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        s: &Bound<'_, PyAny>,
        m: &Bound<'_, PyAny>,
        c: &Bound<'_, PyAny>,
        d: &Bound<'_, PyAny>,
        g: &Bound<'_, PyAny>,
        lo: &Bound<'_, PyAny>,
        hi: &Bound<'_, PyAny>,
        kind: &str,
        joints: Option<Vec<Option<i64>>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let s = vector(s, "s")?;
        if s.len() < 2 {
            return Err(input_err(format!("s: need at least 2 grid points, got {}", s.len())));
        }
        let points = s.len();
        // m of shape (N+1,): one row, on no joint unless `joints` says otherwise
        let single = ndim(m, "m")? == 1;
        let mm = if single { Matrix { rows: points, cols: 1, data: vector(m, "m")? } } else { matrix(m, "m")? };
        let n = mm.cols;
        if (single && mm.data.len() != points) || (!single && mm.rows != points) || n == 0 {
            let got = if single { format!("({},)", mm.data.len()) } else { format!("({}, {n})", mm.rows) };
            return Err(input_err(format!(
                "m: expected shape ({points}, n) or ({points},) for {points} grid points, got {got}"
            )));
        }
        let mut tables = vec![mm.data];
        for (obj, name) in [(c, "c"), (d, "d"), (g, "g")] {
            tables.push(if single {
                crate::arrays::vector_n(obj, name, points)
                    .map_err(|_| input_err(format!("{name}: expected shape ({points},) (like m)")))?
            } else {
                crate::arrays::matrix_shape(obj, name, points, n, "(like m)")?.data
            });
        }
        tables.push(bound_table(lo, "lo", points, n, single)?);
        tables.push(bound_table(hi, "hi", points, n, single)?);
        let kind: RowKind = kind.parse().map_err(|e: UnknownName| input_err(format!("kind {kind:?}: {e}")))?;
        let t: [&[f64]; 6] = std::array::from_fn(|k| tables[k].as_slice());
        let placed = match joints {
            Some(j) => Some(row_joints(&j)?),
            None if single => Some(vec![None]),
            None => None,
        };
        let err = |e: pvc_spec::user_rows::UserRowsError| ModelError::new_err(e.to_string());
        let mut table = UserRows::new(s.clone(), n, t, kind).map_err(err)?;
        if let Some(p) = placed {
            table = table.with_joints(&p).map_err(err)?;
        }
        Ok(Constraint::init(table).add_subclass(GridConstraint { s }))
    }

    /// The grid the coefficients are given on, shape `(N+1,)`.
    #[getter(s)]
    fn s_py<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1(py, self.s.clone())
    }

    /// Intervals of the coefficient grid (`len(s) - 1`).
    #[getter(intervals)]
    fn intervals_py(&self) -> usize {
        self.intervals()
    }
}

/// `joints=[…]`: per row a joint index ≥ 0 or None.
fn row_joints(joints: &[Option<i64>]) -> PyResult<Vec<Option<usize>>> {
    let one = |j: &Option<i64>| match *j {
        None => Ok(None),
        Some(x) => usize::try_from(x)
            .map(Some)
            .map_err(|_| input_err(format!("joints: {x} is not a joint index (≥ 0) or None"))),
    };
    joints.iter().map(one).collect()
}

impl GridConstraint {
    /// Intervals of the coefficient grid (`len(s) - 1`).
    pub fn intervals(&self) -> usize {
        self.s.len() - 1
    }

    /// The coefficient grid.
    pub fn grid(&self) -> &[f64] {
        &self.s
    }
}

/// Registers the model classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Constraint>()?;
    m.add_class::<JointModels>()?;
    m.add_class::<LinearDynamics>()?;
    m.add_class::<VelocityLimits>()?;
    m.add_class::<AccelerationLimits>()?;
    m.add_class::<GridConstraint>()?;
    Ok(())
}
