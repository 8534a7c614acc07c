//! `pvc.solve(...)` → `pvc.Result`, its `trajectory(dt)`, and `pvc.Smoothing`.
//!
//! The solve runs with the GIL released. A `Result` keeps its path and constraints (shared,
//! not copied), so `trajectory`, `pvc.Pvc` and `pvc.simulate` read them without the caller
//! passing them again. Arrays are converted to numpy once, when the result is built.

use std::sync::Arc;

use numpy::{PyArray1, PyArray2};
use pvc_core::path::PathEval;
use pvc_opt::names::UnknownName;
use pvc_opt::rows::{Constraint as RConstraint, RowLabel};
use pvc_opt::solution::Solution;
use pvc_opt::solve::rules;
use pvc_opt::trajectory::{sample_law, TimeLaw, Trajectory as RTrajectory};
use pvc_opt::{
    Backend, Discretisation, Problem as Problem_, RefinementOutcome, RefinementSettings, SmoothingSettings,
    SolveError as RSolveError, SolveSettings, SolveStatus,
};
use pvc_spec::Spec;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::arrays::{require_finite, to_py1, to_py2, vector};
use crate::errors::{guarded, input_err, InfeasibleError, ModelError, SolveError};
use crate::models::{Constraint, GridConstraint, JointModels};
use crate::paths::{JointPath, Path};
use crate::problem::Problem;
use pvc_opt::models::JointModels as RJoint;

/// Maps a solver error to the Python class that says what went wrong, with its message.
pub fn solve_err(e: RSolveError) -> PyErr {
    let msg = e.to_string();
    match e {
        RSolveError::Infeasible { .. } => InfeasibleError::new_err(msg),
        RSolveError::Solver { status: SolveStatus::PrimalInfeasible | SolveStatus::AlmostPrimalInfeasible, .. } => {
            InfeasibleError::new_err(msg)
        }
        RSolveError::Model { .. } | RSolveError::DimensionMismatch { .. } => ModelError::new_err(msg),
        _ => SolveError::new_err(msg),
    }
}

fn label_tuple(l: &RowLabel) -> (&'static str, usize) {
    (l.kind.as_str(), l.joint)
}

/// Settings of the smoothing stage (thesis §4.3): with `T <= (1 + epsilon) T*`, minimise the
/// squared differences of `s_ddot` and of the normalised inputs along the grid.
#[pyclass(frozen, module = "pvc", from_py_object)]
#[derive(Clone, Copy)]
pub struct Smoothing(pub SmoothingSettings);

#[pymethods]
impl Smoothing {
    /// Every argument left out takes `SmoothingSettings::default()` (Rust).
    #[new]
    #[pyo3(signature = (epsilon=None, *, weight_acceleration=None, weight_input=None, max_iterations=None))]
    fn new(
        epsilon: Option<f64>,
        weight_acceleration: Option<f64>,
        weight_input: Option<f64>,
        max_iterations: Option<i64>,
    ) -> PyResult<Self> {
        let d = SmoothingSettings::default();
        let max_iterations = match max_iterations {
            Some(m) => count_setting(&rules::SMOOTHING_MAX_ITERATIONS, m)?,
            None => d.max_iterations,
        };
        smoothing_checked(SmoothingSettings {
            epsilon: epsilon.unwrap_or(d.epsilon),
            weight_acceleration: weight_acceleration.unwrap_or(d.weight_acceleration),
            weight_input: weight_input.unwrap_or(d.weight_input),
            max_iterations,
        })
        .map(Smoothing)
    }
    /// Allowed relative increase of the traversal time (default 0.02, the thesis's 2 %).
    #[getter]
    fn epsilon(&self) -> f64 {
        self.0.epsilon
    }
    /// Weight of the squared differences of `s_ddot` (default 1).
    #[getter]
    fn weight_acceleration(&self) -> f64 {
        self.0.weight_acceleration
    }
    /// Weight of the squared differences of the normalised inputs (default 1).
    #[getter]
    fn weight_input(&self) -> f64 {
        self.0.weight_input
    }
    /// Convex solves at most where velocity-linear terms exist (default 2).
    #[getter]
    fn max_iterations(&self) -> usize {
        self.0.max_iterations
    }
    fn __repr__(&self) -> String {
        let s = &self.0;
        format!(
            "Smoothing(epsilon={}, weight_acceleration={}, weight_input={}, max_iterations={})",
            s.epsilon, s.weight_acceleration, s.weight_input, s.max_iterations
        )
    }
}

/// `smoothing=`: False (off), True (defaults), a float (epsilon) or a `Smoothing`; `obj` is
/// given.
fn smoothing_arg(obj: &Bound<'_, PyAny>) -> PyResult<Option<SmoothingSettings>> {
    if let Ok(s) = obj.cast::<Smoothing>() {
        return Ok(Some(s.get().0));
    }
    if let Ok(b) = obj.cast::<pyo3::types::PyBool>() {
        return Ok(b.is_true().then(SmoothingSettings::default));
    }
    if let Ok(eps) = obj.extract::<f64>() {
        return smoothing_checked(SmoothingSettings { epsilon: eps, ..SmoothingSettings::default() }).map(Some);
    }
    Err(input_err("smoothing: expected None, a bool, a float (epsilon) or pvc.Smoothing(...)"))
}

/// `refinement=`: True (`RefinementSettings::default()`), False (solve on the grid given
/// only), or a dict with any of `target`, `max_rounds`, `max_intervals`; `obj` is given.
fn refinement_arg(obj: &Bound<'_, PyAny>) -> PyResult<Option<RefinementSettings>> {
    if let Ok(b) = obj.cast::<pyo3::types::PyBool>() {
        return Ok(b.is_true().then(RefinementSettings::default));
    }
    let Ok(d) = obj.cast::<pyo3::types::PyDict>() else {
        return Err(input_err(
            "refinement: expected None/True (on), False (off) or a dict (target, max_rounds, max_intervals)",
        ));
    };
    let mut rf = RefinementSettings::default();
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        let bad = |what: &str| input_err(format!("refinement[{key:?}]: expected {what}"));
        match key.as_str() {
            "target" => rf.target = real_setting(&rules::REFINEMENT_TARGET, v.extract().map_err(|_| bad("a number"))?)?,
            "max_rounds" => {
                rf.max_rounds =
                    count_setting(&rules::REFINEMENT_MAX_ROUNDS, v.extract().map_err(|_| bad("an integer"))?)?
            }
            "max_intervals" => {
                let rule = rules::REFINEMENT_MAX_INTERVALS.capped(pvc_spec::settings::MAX_INTERVALS);
                rf.max_intervals = count_setting(&rule, v.extract().map_err(|_| bad("an integer"))?)?
            }
            _ => return Err(input_err(format!("refinement: unknown key {key:?} (target, max_rounds, max_intervals)"))),
        }
    }
    Ok(Some(rf))
}

fn backend_arg(name: &str) -> PyResult<Backend> {
    name.parse().map_err(|e: UnknownName| input_err(format!("backend {name:?}: {e}")))
}

fn discretisation_arg(name: &str) -> PyResult<Discretisation> {
    name.parse().map_err(|e: UnknownName| input_err(format!("discretisation {name:?}: {e}")))
}

/// Flattens `*constraints` (each a `pvc.Constraint` or a list/tuple of them).
fn collect_constraints(args: &Bound<'_, PyTuple>) -> PyResult<Collected> {
    let mut out = Vec::new();
    let mut grid_intervals = None;
    let mut joint_models = None;
    let mut push = |item: &Bound<'_, PyAny>| -> PyResult<()> {
        let c = item.cast::<Constraint>().map_err(|_| {
            let ty = item.get_type().name().map(|n| n.to_string()).unwrap_or_default();
            input_err(format!("constraints: expected pvc.Constraint objects (models, limits), got {ty}"))
        })?;
        if let Ok(g) = item.cast::<GridConstraint>() {
            grid_intervals.get_or_insert(g.get().grid().to_vec());
        }
        if let Ok(j) = item.cast::<JointModels>() {
            joint_models.get_or_insert(j.get().0.clone());
        }
        out.push(c.get().inner.clone());
        Ok(())
    };
    for arg in args.iter() {
        if arg.cast::<pyo3::types::PyList>().is_ok() || arg.cast::<PyTuple>().is_ok() {
            for item in arg.try_iter()? {
                push(&item?)?;
            }
        } else {
            push(&arg)?;
        }
    }
    Ok(Collected { constraints: out, grid_intervals, joint_models })
}

/// The constraints of a `solve` call and what the bindings remember about them.
struct Collected {
    constraints: Vec<Arc<dyn RConstraint>>,
    /// The first `GridConstraint`'s grid (the default grid).
    grid_intervals: Option<Vec<f64>>,
    /// The first `JointModels` (the default controller and plant of `simulate`).
    joint_models: Option<RJoint>,
}

/// `grid=`: a strictly increasing 1-D array of at least 2 finite points.
fn grid_arg(obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let s = vector(obj, "grid")?;
    if s.len() < 2 {
        return Err(input_err(format!("grid: need at least 2 points, got {}", s.len())));
    }
    if s.len() as i64 - 1 > MAX_INTERVALS {
        return Err(input_err(format!("grid: at most {MAX_INTERVALS} intervals")));
    }
    require_finite(&s, "grid")?;
    Ok(s)
}

/// Largest grid a solve accepts (pvc-spec's limit, the same as a problem file's).
pub const MAX_INTERVALS: i64 = pvc_spec::settings::MAX_INTERVALS as i64;

/// A keyword that is a count, checked by its rule (the library's and a problem file's, in
/// `pvc_opt::solve::rules`), named as the rule names it.
fn count_setting(rule: &rules::Count, v: i64) -> PyResult<usize> {
    let ck = pvc_spec::check::Checker::arguments();
    ck.count_setting(rule.name, rule, v.into()).map_err(|e| input_err(e.to_string()))?;
    // admitted: v ≥ rule.min ≥ 0 and v ≤ rule.max, a usize
    Ok(v as usize)
}

/// A real keyword, checked by its rule (see [`count_setting`]).
fn real_setting(rule: &rules::Real, x: f64) -> PyResult<f64> {
    let ck = pvc_spec::check::Checker::arguments();
    ck.real_setting(rule.name, rule, x).map_err(|e| input_err(e.to_string()))?;
    Ok(x)
}

/// Smoothing settings checked by their rules, each argument named.
fn smoothing_checked(sm: SmoothingSettings) -> PyResult<SmoothingSettings> {
    real_setting(&rules::SMOOTHING_EPSILON, sm.epsilon)?;
    real_setting(&rules::SMOOTHING_WEIGHT_ACCELERATION, sm.weight_acceleration)?;
    real_setting(&rules::SMOOTHING_WEIGHT_INPUT, sm.weight_input)?;
    if sm.weight_acceleration + sm.weight_input == 0.0 {
        return Err(input_err(format!("smoothing: {}", rules::SMOOTHING_WEIGHTS_BOTH_ZERO)));
    }
    Ok(sm)
}

/// The keyword settings of `solve`; each left out (None) keeps the base settings: the
/// problem file's, or `SolveSettings::default()` (Rust).
pub struct SettingArgs<'a, 'py> {
    pub intervals: Option<i64>,
    pub smoothing: Option<&'a Bound<'py, PyAny>>,
    pub refinement: Option<&'a Bound<'py, PyAny>>,
    pub backend: Option<String>,
    pub discretisation: Option<String>,
    pub dense_factor: Option<i64>,
    pub scp_tolerance: Option<f64>,
    pub scp_max_iterations: Option<i64>,
    pub max_clarabel_iterations: Option<i64>,
    pub solver_tolerance: Option<f64>,
    pub accept_almost_solved: Option<bool>,
    pub feasibility_tolerance: Option<f64>,
    pub error_estimate: Option<bool>,
}

impl SettingArgs<'_, '_> {
    /// `base` with every given setting replaced.
    fn apply(&self, mut st: SolveSettings) -> PyResult<SolveSettings> {
        if let Some(n) = self.intervals {
            st.intervals = count_setting(&rules::INTERVALS.capped(pvc_spec::settings::MAX_INTERVALS), n)?;
        }
        if let Some(o) = self.smoothing.filter(|o| !o.is_none()) {
            st.smoothing = smoothing_arg(o)?;
        }
        if let Some(o) = self.refinement.filter(|o| !o.is_none()) {
            st.refinement = refinement_arg(o)?;
        }
        if let Some(b) = &self.backend {
            st.backend = backend_arg(b)?;
        }
        if let Some(d) = &self.discretisation {
            st.discretisation = discretisation_arg(d)?;
        }
        if let Some(f) = self.dense_factor {
            st.dense_factor = count_setting(&rules::DENSE_FACTOR, f)?;
        }
        if let Some(x) = self.scp_tolerance {
            st.scp_tolerance = real_setting(&rules::SCP_TOLERANCE, x)?;
        }
        if let Some(n) = self.scp_max_iterations {
            st.scp_max_iterations = count_setting(&rules::SCP_MAX_ITERATIONS, n)?;
        }
        if let Some(n) = self.max_clarabel_iterations {
            // the rule's limit (100 000) fits a u32
            st.max_clarabel_iterations = count_setting(&rules::MAX_CLARABEL_ITERATIONS, n)? as u32;
        }
        if let Some(x) = self.solver_tolerance {
            st.solver_tolerance = real_setting(&rules::SOLVER_TOLERANCE, x)?;
        }
        st.accept_almost_solved = self.accept_almost_solved.unwrap_or(st.accept_almost_solved);
        if let Some(x) = self.feasibility_tolerance {
            st.feasibility_tolerance = real_setting(&rules::FEASIBILITY_TOLERANCE, x)?;
        }
        st.error_estimate = self.error_estimate.unwrap_or(st.error_estimate);
        Ok(st)
    }
}

/// solve(path_or_problem, *constraints, intervals=None, grid=None, s_dot_start=None,
///       s_dot_end=None, smoothing=None, refinement=None, backend=None, dense_factor=None, ...)
///       -> Result
///
/// The minimum-time speed profile along `path` (a pvc.Path) under every constraint given
/// (models and limits, or lists of them; at least one) — or of a `pvc.Problem` loaded from a
/// problem file (then no constraints: the file's; the result is the CLI's, bit for bit).
/// Units: SI and radians. Every keyword left out (None) takes the problem file's value, else
/// the Rust default (`pvc_opt::SolveSettings::default()`); see pvc/_pvc.pyi.
///
/// Releases the GIL. Raises pvc.InfeasibleError (where and which joint), pvc.ModelError,
/// pvc.SolveError, pvc.InputError. Full reference: pvc/_pvc.pyi.
#[pyfunction]
#[pyo3(signature = (
    path, *constraints, intervals=None, grid=None, s_dot_start=None, s_dot_end=None, smoothing=None,
    refinement=None, backend=None, dense_factor=None, scp_tolerance=None, scp_max_iterations=None,
    max_clarabel_iterations=None, solver_tolerance=None, accept_almost_solved=None,
    feasibility_tolerance=None, error_estimate=None, discretisation=None
))]
#[allow(clippy::too_many_arguments)]
pub fn solve(
    py: Python<'_>,
    path: &Bound<'_, PyAny>,
    constraints: &Bound<'_, PyTuple>,
    intervals: Option<&Bound<'_, PyAny>>,
    grid: Option<&Bound<'_, PyAny>>,
    s_dot_start: Option<&Bound<'_, PyAny>>,
    s_dot_end: Option<&Bound<'_, PyAny>>,
    smoothing: Option<&Bound<'_, PyAny>>,
    refinement: Option<&Bound<'_, PyAny>>,
    backend: Option<&Bound<'_, PyAny>>,
    dense_factor: Option<&Bound<'_, PyAny>>,
    scp_tolerance: Option<&Bound<'_, PyAny>>,
    scp_max_iterations: Option<&Bound<'_, PyAny>>,
    max_clarabel_iterations: Option<&Bound<'_, PyAny>>,
    solver_tolerance: Option<&Bound<'_, PyAny>>,
    accept_almost_solved: Option<&Bound<'_, PyAny>>,
    feasibility_tolerance: Option<&Bound<'_, PyAny>>,
    error_estimate: Option<&Bound<'_, PyAny>>,
    discretisation: Option<&Bound<'_, PyAny>>,
) -> PyResult<SolveResult> {
    // every keyword converted here, so that a wrong type is an InputError naming it
    use crate::arrays::arg;
    let (number, integer, flag) = ("a number", "an integer", "True or False");
    let args = SettingArgs {
        intervals: arg(intervals, "intervals", integer)?,
        smoothing,
        refinement,
        backend: arg(backend, "backend", "a string (\"auto\", \"socp\", \"reachability\")")?,
        discretisation: arg(discretisation, "discretisation", "a string (\"first_order\", \"second_order\")")?,
        dense_factor: arg(dense_factor, "dense_factor", integer)?,
        scp_tolerance: arg(scp_tolerance, "scp_tolerance", number)?,
        scp_max_iterations: arg(scp_max_iterations, "scp_max_iterations", integer)?,
        max_clarabel_iterations: arg(max_clarabel_iterations, "max_clarabel_iterations", integer)?,
        solver_tolerance: arg(solver_tolerance, "solver_tolerance", number)?,
        accept_almost_solved: arg(accept_almost_solved, "accept_almost_solved", flag)?,
        feasibility_tolerance: arg(feasibility_tolerance, "feasibility_tolerance", number)?,
        error_estimate: arg(error_estimate, "error_estimate", flag)?,
    };
    let s_dot_start: Option<f64> = arg(s_dot_start, "s_dot_start", number)?;
    let s_dot_end: Option<f64> = arg(s_dot_end, "s_dot_end", number)?;
    if let Ok(p) = path.cast::<Problem>() {
        if !constraints.is_empty() || grid.is_some() || s_dot_start.is_some() || s_dot_end.is_some() {
            return Err(input_err(
                "solve(problem): the constraints, grid and boundary speeds are the problem file's; \
                 only settings (intervals, smoothing, backend, …) may be given",
            ));
        }
        return solve_problem(py, &p.get().spec, &args);
    }
    let path = path
        .cast::<Path>()
        .map_err(|_| input_err("path: expected a pvc.Path (pvc.Spline, pvc.Line) or a pvc.Problem"))?
        .get()
        .inner
        .clone();
    let Collected { constraints: cs, grid_intervals, joint_models } = collect_constraints(constraints)?;
    if cs.is_empty() {
        return Err(input_err("solve: give at least one constraint (a model or a limit)"));
    }
    let settings = args.apply(SolveSettings::default())?;
    let ck = pvc_spec::check::Checker::arguments();
    for (name, v) in [("s_dot_start", s_dot_start), ("s_dot_end", s_dot_end)] {
        ck.optional(name, v, |x| x >= 0.0, "≥ 0 1/s").map_err(|e| input_err(e.to_string()))?;
    }
    let grid = match (grid, intervals) {
        (Some(_), Some(_)) => return Err(input_err("solve: give either intervals or grid, not both")),
        (Some(g), None) => Some(grid_arg(g)?),
        (None, Some(_)) => None,
        (None, None) => grid_intervals,
    };
    let shared: Arc<dyn PathEval + Send + Sync> = path.clone();
    let mut problem = Problem_::new(shared).boundary_speeds(s_dot_start.unwrap_or(0.0), s_dot_end.unwrap_or(0.0));
    for c in &cs {
        problem = problem.with_shared(c.clone());
    }
    let solution = crate::errors::interruptible(py, "solving", move || {
        match &grid {
            Some(s) => pvc_opt::solve_on_grid(&problem, s, &settings),
            None => pvc_opt::solve(&problem, &settings),
        }
        .map_err(solve_err)
    })?;
    let mut result = SolveResult::new(py, solution, path, cs)?;
    result.joint_models = joint_models;
    Ok(result)
}

/// Solves a loaded problem file exactly as `pvc-cli solve` does (its problem, its settings
/// with the given ones replaced).
fn solve_problem(py: Python<'_>, spec: &Arc<Spec>, args: &SettingArgs<'_, '_>) -> PyResult<SolveResult> {
    let settings = args.apply(spec.settings)?;
    let problem = spec.clone();
    let solution = crate::errors::interruptible(py, "solving", move || {
        pvc_opt::solve(&problem.problem, &settings).map_err(solve_err)
    })?;
    let path = Arc::new(spec.path.path.clone());
    let mut result = SolveResult::new(py, solution, path, spec.lowered.constraints.clone())?;
    result.spec = Some(spec.clone());
    Ok(result)
}

/// A solved speed profile on the grid s_0 < ... < s_N: arrays s, b, v1 (1/s), v2 (1/s²) at the
/// nodes, a per interval, tau / tau_normalized (N+1, inputs); T (s), status, backend,
/// iterations, solve_time (s), dense_violation, collocation_violation, refinement;
/// trajectory(dt) for the time domain.
#[pyclass(frozen, module = "pvc", name = "Result")]
pub struct SolveResult {
    pub solution: Arc<Solution>,
    pub path: Arc<JointPath>,
    pub constraints: Vec<Arc<dyn RConstraint>>,
    /// The `JointModels` solved with, if any (the default models of `simulate`).
    pub joint_models: Option<RJoint>,
    /// The problem file solved, if it came from one (its `[simulate]` is `simulate`'s).
    pub spec: Option<Arc<Spec>>,
    arrays: ResultArrays,
}

struct ResultArrays {
    s: Py<PyArray1<f64>>,
    b: Py<PyArray1<f64>>,
    v1: Py<PyArray1<f64>>,
    v2: Py<PyArray1<f64>>,
    a: Py<PyArray1<f64>>,
    delta: Py<PyArray1<f64>>,
    tau: Py<PyArray2<f64>>,
    tau_normalized: Py<PyArray2<f64>>,
}

impl SolveResult {
    pub fn new(
        py: Python<'_>,
        sol: Solution,
        path: Arc<JointPath>,
        constraints: Vec<Arc<dyn RConstraint>>,
    ) -> PyResult<Self> {
        let nj = sol.tau_joints.len();
        let matrix = |v: &[f64]| -> PyResult<Py<PyArray2<f64>>> {
            if nj == 0 {
                return Ok(to_py2(py, Vec::new(), 1)?
                    .reshape_with_order([sol.s.len(), 0], numpy::npyffi::NPY_ORDER::NPY_CORDER)?
                    .unbind());
            }
            Ok(to_py2(py, v.to_vec(), nj)?.unbind())
        };
        let arrays = ResultArrays {
            s: to_py1(py, sol.s.clone()).unbind(),
            b: to_py1(py, sol.b.clone()).unbind(),
            v1: to_py1(py, sol.v1.clone()).unbind(),
            v2: to_py1(py, sol.v2.clone()).unbind(),
            a: to_py1(py, sol.a.clone()).unbind(),
            delta: to_py1(py, if sol.delta.is_empty() { vec![0.0; sol.a.len()] } else { sol.delta.clone() }).unbind(),
            tau: matrix(&sol.tau)?,
            tau_normalized: matrix(&sol.tau_normalized)?,
        };
        Ok(Self { solution: Arc::new(sol), path, constraints, joint_models: None, spec: None, arrays })
    }
}

use numpy::PyArrayMethods;

#[pymethods]
impl SolveResult {
    /// Grid `s_0 < … < s_N`, shape `(N+1,)`.
    #[getter]
    fn s(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.arrays.s.clone_ref(py)
    }
    /// `b = s_dot²` at the nodes (1/s²), shape `(N+1,)`.
    #[getter]
    fn b(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.arrays.b.clone_ref(py)
    }
    /// Nominal path speed `v1 = s_dot` at the nodes (1/s), shape `(N+1,)`.
    #[getter]
    fn v1(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.arrays.v1.clone_ref(py)
    }
    /// Nominal path acceleration `v2 = s_ddot` at the nodes (1/s²), shape `(N+1,)`.
    #[getter]
    fn v2(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.arrays.v2.clone_ref(py)
    }
    /// `s_ddot` per interval (1/s²), shape `(N,)`: `(b[k+1] - b[k]) / (2 Δs_k)`.
    #[getter]
    fn a(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.arrays.a.clone_ref(py)
    }
    /// The change of `s_ddot` across each interval (1/s²), shape `(N,)`: `s_ddot = a[k] +
    /// (t - 1/2) delta[k]` at the fraction `t` of interval `k` (`b` quadratic in `s`); zeros
    /// with discretisation="first_order" (`s_ddot` constant on each interval).
    #[getter]
    fn delta(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.arrays.delta.clone_ref(py)
    }
    /// The discretisation solved: "first_order" or "second_order".
    #[getter]
    fn discretisation(&self) -> &'static str {
        self.solution.discretisation.as_str()
    }
    /// Inputs (rows of kind "input") at the nodes, shape `(N+1, len(tau_joints))`.
    #[getter]
    fn tau(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.arrays.tau.clone_ref(py)
    }
    /// `tau` mapped from `[lo, hi]` to `[-1, 1]` (±1: on a bound).
    #[getter]
    fn tau_normalized(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.arrays.tau_normalized.clone_ref(py)
    }
    /// Joint of each column of `tau`.
    #[getter]
    fn tau_joints(&self) -> Vec<usize> {
        self.solution.tau_joints.clone()
    }
    /// Traversal time `T = Σ 2Δs_k / (√b_k + √b_{k+1})` in s.
    #[getter(T)]
    fn t(&self) -> f64 {
        self.solution.traversal_time
    }
    /// Same as `T`.
    #[getter]
    fn traversal_time(&self) -> f64 {
        self.solution.traversal_time
    }
    /// Time-optimal `T*` before smoothing (s); equal to `T` without smoothing.
    #[getter]
    fn time_optimal(&self) -> f64 {
        self.solution.time_optimal
    }
    /// Estimated discretisation error of `time_optimal`, `T*_N − T*_∞` (s), or None.
    #[getter]
    fn t_error_estimate(&self) -> Option<f64> {
        self.solution.t_error_estimate
    }
    /// How the last convex solve ended: "solved" or an accepted "almost_solved".
    #[getter]
    fn status(&self) -> String {
        self.solution.status.to_string()
    }
    /// Which backend solved it: "socp", "scp" or "reachability".
    #[getter]
    fn backend(&self) -> &'static str {
        self.solution.backend.as_str()
    }
    /// Interior-point iterations summed over every Clarabel solve (0 for reachability).
    #[getter]
    fn iterations(&self) -> u32 {
        self.solution.iterations.clarabel_total
    }
    /// Convex problems solved in the time-optimal stage (1 without velocity-linear terms).
    #[getter]
    fn scp_iterations(&self) -> usize {
        self.solution.iterations.scp
    }
    /// Whether SCP stopped on its tolerance.
    #[getter]
    fn scp_converged(&self) -> bool {
        self.solution.iterations.scp_converged
    }
    /// Convex problems solved in the smoothing stage (0 without smoothing).
    #[getter]
    fn smoothing_iterations(&self) -> usize {
        self.solution.iterations.smoothing
    }
    /// Wall time of the whole Rust solve in s (rows, convex solves, checks).
    #[getter]
    fn solve_time(&self) -> f64 {
        self.solution.solve_time.as_secs_f64()
    }
    /// Largest relative violation of the exact constraints on the grid `dense_factor`×
    /// denser than the solve grid (between grid points).
    #[getter]
    fn dense_violation(&self) -> f64 {
        self.solution.check.dense_max
    }
    /// Largest relative violation at the collocation points.
    #[getter]
    fn collocation_violation(&self) -> f64 {
        self.solution.check.collocation_max
    }
    /// Where the largest dense violation is: `(s, kind, joint)`, or None.
    #[getter]
    fn worst_violation(&self) -> Option<(f64, &'static str, usize)> {
        self.solution.check.worst.map(|(s, l)| (s, l.kind.as_str(), l.joint))
    }
    /// Per node, the row closest to its bound as `(kind, joint)`, or None where nothing binds.
    #[getter]
    fn binding(&self) -> Vec<Option<(&'static str, usize)>> {
        self.solution.binding.iter().map(|b| b.as_ref().map(label_tuple)).collect()
    }
    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.solution.dof
    }
    /// Number of grid intervals `N`.
    #[getter]
    fn intervals(&self) -> usize {
        self.solution.intervals()
    }
    /// What grid refinement did, or None when it was off: a dict with `target`, `rounds`,
    /// `outcome` ("target_met", "max_rounds", "max_intervals", "no_dense_check",
    /// "solve_failed"), `error` (of a failed re-solve, else None) and `history` (a list of
    /// `(intervals, dense_violation, T)` of every solve, the last being this result's).
    #[getter]
    fn refinement<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, pyo3::types::PyDict>>> {
        let Some(rf) = &self.solution.refinement else { return Ok(None) };
        let d = pyo3::types::PyDict::new(py);
        d.set_item("target", rf.target)?;
        d.set_item("rounds", rf.rounds)?;
        let error = match &rf.outcome {
            RefinementOutcome::SolveFailed { error } => Some(error.clone()),
            _ => None,
        };
        d.set_item("outcome", rf.outcome.as_str())?;
        d.set_item("error", error)?;
        let history: Vec<(usize, f64, f64)> =
            rf.history.iter().map(|r| (r.intervals, r.dense_max, r.traversal_time)).collect();
        d.set_item("history", history)?;
        Ok(Some(d))
    }
    /// What is proven about optimality in the discrete problem: a dict with `certified`
    /// (bool), `time_lower_bound` and `gap_bound` (s, or None where no bound is known).
    #[getter]
    fn optimality<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let o = &self.solution.optimality;
        let d = pyo3::types::PyDict::new(py);
        d.set_item("certified", o.certified)?;
        d.set_item("time_lower_bound", o.time_lower_bound)?;
        d.set_item("gap_bound", o.gap_bound)?;
        Ok(d)
    }
    /// `(Σ (a_{k+1} - a_k)², Σ Σ (τ̂_{k+1} - τ̂_k)²)`: the smoothing stage's measures.
    fn roughness(&self) -> (f64, f64) {
        self.solution.roughness()
    }
    /// The plan file's bytes (docs/plan-format.md), as `pvc-cli solve --plan` writes them.
    fn plan_bytes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyBytes>> {
        Ok(pyo3::types::PyBytes::new(py, &crate::plan::plan_bytes(self)?))
    }
    /// Writes the plan file to `path` (atomically).
    fn write_plan(&self, path: std::path::PathBuf) -> PyResult<()> {
        crate::plan::write_plan(self, &path)
    }
    /// The trajectory sampled every `dt` seconds (see `Trajectory`).
    fn trajectory(&self, py: Python<'_>, dt: f64) -> PyResult<Trajectory> {
        let sol = self.solution.clone();
        let path = self.path.clone();
        let cs = self.constraints.clone();
        let traj = py.detach(|| {
            guarded("sampling a trajectory", || {
                let refs: Vec<&dyn RConstraint> = cs.iter().map(|c| &**c).collect();
                let law = TimeLaw::with_delta(&sol.s, &sol.b, &sol.delta).map_err(|e| input_err(e.to_string()))?;
                sample_law(&*path, &refs, &law, dt).map_err(|e| input_err(e.to_string()))
            })
        })?;
        Trajectory::new(py, traj)
    }
    /// The figures a user judges a solve by (docs/accuracy.md): `T`, status, backend, grid,
    /// the dense check, the discretisation error estimate and, where the sweep's answer is
    /// kept with a proven gap, that gap.
    fn __repr__(&self) -> String {
        let s = &self.solution;
        let estimate = s.t_error_estimate.map_or(String::new(), |e| format!(", t_error_estimate={e:+.2e} s"));
        let gap = s.optimality.gap_bound.filter(|_| !s.optimality.certified);
        let gap = gap.map_or(String::new(), |g| format!(", gap_bound={g:.2e} s"));
        format!(
            "Result(T={:.6} s, status={:?}, backend={:?}, intervals={}, iterations={}, dense_violation={:.2e}{estimate}{gap}, solve_time={:.4} s)",
            s.traversal_time,
            self.status(),
            self.backend(),
            s.intervals(),
            s.iterations.clarabel_total,
            s.check.dense_max,
            s.solve_time.as_secs_f64()
        )
    }
}

/// A time-domain trajectory sampled every `dt` (the last sample at exactly `T`).
#[pyclass(frozen, module = "pvc")]
pub struct Trajectory {
    #[pyo3(get)]
    t: Py<PyArray1<f64>>,
    #[pyo3(get)]
    s: Py<PyArray1<f64>>,
    #[pyo3(get)]
    s_dot: Py<PyArray1<f64>>,
    #[pyo3(get)]
    s_ddot: Py<PyArray1<f64>>,
    #[pyo3(get)]
    q: Py<PyArray2<f64>>,
    #[pyo3(get)]
    qd: Py<PyArray2<f64>>,
    #[pyo3(get)]
    qdd: Py<PyArray2<f64>>,
    #[pyo3(get)]
    tau: Py<PyArray2<f64>>,
    #[pyo3(get)]
    tau_joints: Vec<usize>,
    #[pyo3(get, name = "T")]
    traversal_time: f64,
}

impl Trajectory {
    fn new(py: Python<'_>, tr: RTrajectory) -> PyResult<Self> {
        let len = tr.t.len();
        let tau = if tr.inputs == 0 {
            numpy::PyArray2::<f64>::zeros(py, [len, 0], false).unbind()
        } else {
            to_py2(py, tr.tau, tr.inputs)?.unbind()
        };
        Ok(Self {
            t: to_py1(py, tr.t).unbind(),
            s: to_py1(py, tr.s).unbind(),
            s_dot: to_py1(py, tr.sd).unbind(),
            s_ddot: to_py1(py, tr.sdd).unbind(),
            q: to_py2(py, tr.q, tr.dof)?.unbind(),
            qd: to_py2(py, tr.qd, tr.dof)?.unbind(),
            qdd: to_py2(py, tr.qdd, tr.dof)?.unbind(),
            tau,
            tau_joints: tr.input_joints,
            traversal_time: tr.traversal_time,
        })
    }
}

#[pymethods]
impl Trajectory {
    fn __len__(&self, py: Python<'_>) -> usize {
        self.t.bind(py).len().unwrap_or(0)
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        format!("Trajectory(samples={}, T={:.6} s)", self.__len__(py), self.traversal_time)
    }
}

/// Registers `solve`, `Result`, `Trajectory`, `Smoothing`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(solve, m)?)?;
    m.add_class::<SolveResult>()?;
    m.add_class::<Trajectory>()?;
    m.add_class::<Smoothing>()?;
    Ok(())
}
