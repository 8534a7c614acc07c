//! Paths for Python: `pvc.Path` (the base: `evaluate`, `dof`, `s_range`), `pvc.Spline`
//! (through waypoints, fitted to a recording, or from coefficients) and `pvc.Line`.
//!
//! Each Python object holds its Rust path behind an `Arc`, so a solve can borrow it with the
//! GIL released. Joint positions in rad, `s` dimensionless.

use std::sync::Arc;

use numpy::{PyArray1, PyArrayMethods};
use pvc_core::path::PathEval;
use pvc_opt::names::UnknownName;
use pvc_opt::path::{
    Boundary, CubicSpline, FitOptions, FitReport as RustFitReport, Line, Parametrisation, PathError as RustPathError,
    SplineOptions,
};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::arrays::{count, matrix, to_py1, to_py2, vector, vector_n, vector_or_scalar};
use crate::errors::{guarded, input_err, PathError};
pub use pvc_spec::JointPath;

pub fn path_err(e: RustPathError) -> PyErr {
    PathError::new_err(e.to_string())
}

/// A joint-space path `q = f(s)`; the base class of `Spline` and `Line`.
#[pyclass(subclass, frozen, module = "pvc")]
pub struct Path {
    pub inner: Arc<JointPath>,
}

impl Path {
    fn init(kind: JointPath) -> PyClassInitializer<Self> {
        PyClassInitializer::from(Path { inner: Arc::new(kind) })
    }

    /// A Python path object (a `Spline` or a `Line`) for `path`.
    pub fn wrap(py: Python<'_>, path: JointPath) -> PyResult<Py<Path>> {
        let obj = match path {
            JointPath::Spline(_) => Py::new(py, Path::init(path).add_subclass(Spline))?.into_any(),
            JointPath::Line(_) => Py::new(py, Path::init(path).add_subclass(LinePath))?.into_any(),
        };
        Ok(obj.bind(py).cast::<Path>()?.clone().unbind())
    }
}

#[pymethods]
impl Path {
    /// Number of joints `n`.
    #[getter]
    fn dof(&self) -> usize {
        self.inner.dof()
    }

    /// The parameter interval `(s0, sf)`.
    #[getter]
    fn s_range(&self) -> (f64, f64) {
        self.inner.s_range()
    }

    /// `f(s), f'(s), f''(s)` at every `s` of a 1-D array (or a scalar): three arrays of
    /// shape `(len(s), n)` (or `(n,)` for a scalar). `s` outside the range is clamped.
    fn evaluate<'py>(&self, py: Python<'py>, s: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyTuple>> {
        let (s, scalar) = vector_or_scalar(s, "s")?;
        let n = self.inner.dof();
        let (q, dq, ddq) = guarded("evaluating a path", || Ok(eval_many(&*self.inner, &s)))?;
        if scalar {
            return PyTuple::new(py, [to_py1(py, q), to_py1(py, dq), to_py1(py, ddq)]);
        }
        PyTuple::new(py, [to_py2(py, q, n)?, to_py2(py, dq, n)?, to_py2(py, ddq, n)?])
    }

    fn __repr__(&self) -> String {
        let (s0, sf) = self.inner.s_range();
        match &*self.inner {
            JointPath::Spline(p) => format!("Spline(dof={}, segments={}, s_range=({s0}, {sf}))", p.dof(), p.segments()),
            JointPath::Line(p) => format!("Line(dof={})", p.dof()),
        }
    }
}

/// Row-major `(len(s), n)` values of `f, f', f''`.
pub fn eval_many(path: &dyn PathEval, s: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = path.dof();
    let (mut q, mut dq, mut ddq) = (vec![0.0; s.len() * n], vec![0.0; s.len() * n], vec![0.0; s.len() * n]);
    for (i, &si) in s.iter().enumerate() {
        let r = i * n..(i + 1) * n;
        path.eval(si, &mut q[r.clone()], &mut dq[r.clone()], &mut ddq[r]);
    }
    (q, dq, ddq)
}

/// A C2 piecewise cubic path (through waypoints, fitted to a recording, or from coefficients).
#[pyclass(extends = Path, frozen, module = "pvc")]
pub struct Spline;

fn parametrisation(name: &str) -> PyResult<Parametrisation> {
    name.parse().map_err(|e: UnknownName| input_err(format!("parametrisation {name:?}: {e}")))
}

fn boundary(
    name: &str,
    start: Option<&Bound<'_, PyAny>>,
    end: Option<&Bound<'_, PyAny>>,
    dof: usize,
) -> PyResult<Boundary> {
    let start = start.map(|o| vector_n(o, "start_slope", dof)).transpose()?;
    let end = end.map(|o| vector_n(o, "end_slope", dof)).transpose()?;
    Boundary::named(name, start, end, dof).map_err(|e| input_err(format!("boundary {name:?}: {e}")))
}

fn spline_object(py: Python<'_>, spline: CubicSpline) -> PyResult<Py<Spline>> {
    Py::new(py, Path::init(JointPath::Spline(spline)).add_subclass(Spline))
}

#[pymethods]
impl Spline {
    /// The C2 cubic spline through `waypoints` (shape `(m, n)`, rad, `m ≥ 2`) over
    /// `s ∈ [0, 1]`.
    #[staticmethod]
    #[pyo3(signature = (waypoints, *, parametrisation="chord_length", boundary="not_a_knot", start_slope=None, end_slope=None))]
    fn through_waypoints(
        py: Python<'_>,
        waypoints: &Bound<'_, PyAny>,
        parametrisation: &str,
        boundary: &str,
        start_slope: Option<&Bound<'_, PyAny>>,
        end_slope: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Py<Spline>> {
        let w = matrix(waypoints, "waypoints")?;
        let options = SplineOptions {
            parametrisation: self::parametrisation(parametrisation)?,
            boundary: self::boundary(boundary, start_slope, end_slope, w.cols)?,
        };
        let spline = guarded("building a spline", || {
            CubicSpline::through_waypoints(&w.data, w.cols, &options).map_err(path_err)
        })?;
        spline_object(py, spline)
    }

    /// Least-squares C2 cubic spline through a dense recording (`samples` of shape
    /// `(k, n)`, rad), with knots added until every sample lies within `tolerance` (rad).
    /// Returns `(spline, report)`.
    #[staticmethod]
    #[pyo3(signature = (samples, tolerance=1e-3, *, initial_segments=4, max_knots=1000, min_samples_per_segment=8, noise_deadband=4.0, best_effort=false))]
    #[allow(clippy::too_many_arguments)]
    fn fit_recording(
        py: Python<'_>,
        samples: &Bound<'_, PyAny>,
        tolerance: f64,
        initial_segments: i64,
        max_knots: i64,
        min_samples_per_segment: i64,
        noise_deadband: f64,
        best_effort: bool,
    ) -> PyResult<(Py<Spline>, FitReport)> {
        let w = matrix(samples, "samples")?;
        let options = FitOptions {
            tolerance,
            initial_segments: count("initial_segments", initial_segments, 0)?,
            max_knots: count("max_knots", max_knots, 0)?,
            min_samples_per_segment: count("min_samples_per_segment", min_samples_per_segment, 0)?,
            noise_deadband,
            best_effort,
        };
        let (spline, report) = py.detach(|| {
            guarded("fitting a recording", || CubicSpline::fit_recording(&w.data, w.cols, &options).map_err(path_err))
        })?;
        Ok((spline_object(py, spline)?, FitReport(report)))
    }

    /// A spline from breakpoints (shape `(m+1,)`, strictly increasing) and coefficients
    /// (shape `(m, n, 4)`: `c0 + c1 t + c2 t² + c3 t³`, `t = s − breaks[i]`). No continuity
    /// is checked or implied.
    #[staticmethod]
    fn from_coefficients(
        py: Python<'_>,
        breaks: &Bound<'_, PyAny>,
        coefficients: &Bound<'_, PyAny>,
    ) -> PyResult<Py<Spline>> {
        let breaks = vector(breaks, "breaks")?;
        let (coeffs, dof) = coefficient_array(coefficients, breaks.len())?;
        let spline = guarded("building a spline", || CubicSpline::from_parts(breaks, coeffs, dof).map_err(path_err))?;
        spline_object(py, spline)
    }

    /// Breakpoints `s_0 < … < s_m`, shape `(m+1,)`.
    #[getter]
    fn breaks<'py>(self_: PyRef<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        let py = self_.py();
        let path = self_.as_super();
        match &*path.inner {
            JointPath::Spline(s) => to_py1(py, s.breaks().to_vec()),
            JointPath::Line(_) => to_py1(py, vec![0.0, 1.0]),
        }
    }

    /// Coefficients, shape `(m, n, 4)` (layout in `from_coefficients`).
    #[getter]
    fn coefficients<'py>(self_: PyRef<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let py = self_.py();
        let path = self_.as_super();
        let JointPath::Spline(s) = &*path.inner else {
            return Err(input_err("not a spline"));
        };
        let flat = to_py2(py, s.coeffs().to_vec(), 4)?;
        flat.reshape([s.segments(), s.dof(), 4]).map(|a| a.into_any())
    }
}

/// Reads an `(m, n, 4)` coefficient array; returns the flat data and `n`.
fn coefficient_array(obj: &Bound<'_, PyAny>, nbreaks: usize) -> PyResult<(Vec<f64>, usize)> {
    let py = obj.py();
    let np = py.import("numpy")?;
    let arr = np
        .call_method1("asarray", (obj,))
        .map_err(|e| input_err(format!("coefficients: not convertible to a numeric array ({e})")))?;
    let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
    let segments = nbreaks.saturating_sub(1);
    if shape.len() != 3 || shape[0] != segments || shape[2] != 4 {
        return Err(input_err(format!(
            "coefficients: expected shape ({segments}, n, 4) for {nbreaks} breaks, got {shape:?}"
        )));
    }
    let flat = arr.call_method1("reshape", (-1,))?;
    Ok((vector(&flat, "coefficients")?, shape[1]))
}

/// What `Spline.fit_recording` achieved; deviations `|f(s_k) − q_k|` in rad.
#[pyclass(frozen, module = "pvc")]
pub struct FitReport(RustFitReport);

#[pymethods]
impl FitReport {
    /// Largest deviation over all samples and joints (rad).
    #[getter]
    fn max_deviation(&self) -> f64 {
        self.0.max_deviation
    }
    /// Root mean square of the deviations (rad).
    #[getter]
    fn rms_deviation(&self) -> f64 {
        self.0.rms_deviation
    }
    /// Sample (0-based row) with the largest deviation.
    #[getter]
    fn worst_sample(&self) -> usize {
        self.0.worst_sample
    }
    /// Joint (0-based) with the largest deviation.
    #[getter]
    fn worst_joint(&self) -> usize {
        self.0.worst_joint
    }
    /// Breakpoints of the spline, both ends included.
    #[getter]
    fn knots(&self) -> usize {
        self.0.knots
    }
    /// Samples in the recording.
    #[getter]
    fn samples(&self) -> usize {
        self.0.samples
    }
    /// Fits solved (refinement rounds).
    #[getter]
    fn iterations(&self) -> usize {
        self.0.iterations
    }
    /// Whether `max_deviation <= tolerance`.
    #[getter]
    fn tolerance_met(&self) -> bool {
        self.0.tolerance_met
    }
    /// Estimated standard deviation of the recording's noise per joint (rad), shape `(n,)`.
    #[getter]
    fn noise_std<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1(py, self.0.noise_std.clone())
    }
    /// The parameter `s_k` in `[0, 1]` given to each sample, shape `(k,)`.
    #[getter]
    fn sample_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1(py, self.0.sample_s.clone())
    }
    fn __repr__(&self) -> String {
        let r = &self.0;
        format!(
            "FitReport(max_deviation={:e}, rms_deviation={:e}, knots={}, samples={}, tolerance_met={})",
            r.max_deviation, r.rms_deviation, r.knots, r.samples, r.tolerance_met
        )
    }
}

/// The straight joint-space line `f(s) = q0 + s (q1 − q0)`, `s ∈ [0, 1]`.
#[pyclass(extends = Path, frozen, module = "pvc", name = "Line")]
pub struct LinePath;

#[pymethods]
impl LinePath {
    /// The line from `q0` to `q1` (each shape `(n,)`, rad).
    #[new]
    fn new(q0: &Bound<'_, PyAny>, q1: &Bound<'_, PyAny>) -> PyResult<PyClassInitializer<Self>> {
        let (q0, q1) = (vector(q0, "q0")?, vector(q1, "q1")?);
        let line = guarded("building a line", || Line::new(&q0, &q1).map_err(path_err))?;
        Ok(Path::init(JointPath::Line(line)).add_subclass(LinePath))
    }
}

/// Registers the path classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Path>()?;
    m.add_class::<Spline>()?;
    m.add_class::<LinePath>()?;
    m.add_class::<FitReport>()?;
    Ok(())
}
