//! Robots from their URDF for Python: `pvc.Robot` (pvc-opt's [`RobotModel`] with its tool
//! frame: inverse dynamics, mass matrix, gravity, tool pose and Jacobian, forward dynamics,
//! a tool line path by inverse kinematics) and its constraint classes `TorqueLimits`,
//! `ToolSpeedLimit`, `ToolAccelerationLimit`, `JointRanges`, usable in `pvc.solve` like the
//! other `pvc.Constraint`s. A bad URDF raises `pvc.RobotError` (a `pvc.ModelError`) naming the
//! URDF element. Units: SI and radians, root frame, gravity `(0, 0, −9.81)` m/s².

use std::sync::Arc;

use numpy::{PyArray1, PyArray2};
use pvc_opt::robot::{
    urdf_velocity_limits, JointRanges as RRanges, RobotError as RustRobotError, RobotModel,
    ToolAccelerationLimit as RAcc, ToolFrame, ToolSpeedLimit as RSpeed, TorqueLimits as RTorque, Workspace,
};
use pvc_spec::JointPath;
use pyo3::prelude::*;

use crate::arrays::{to_py1, to_py2, vector_n};
use crate::errors::{guarded, input_err, ModelError};
use crate::models::{Constraint, VelocityLimits};
use crate::paths::Path;

pyo3::create_exception!(
    pvc,
    RobotError,
    ModelError,
    "A URDF that cannot be read or describes an impossible robot; the message names the link or joint."
);

/// A float64 array of shape `(k,)`.
type Vector<'py> = Bound<'py, PyArray1<f64>>;
/// A float64 array of shape `(k, m)`.
type Matrix2<'py> = Bound<'py, PyArray2<f64>>;

fn robot_err(e: RustRobotError) -> PyErr {
    RobotError::new_err(e.to_string())
}

/// A rigid-body robot from a URDF: the serial chain from the root link to a tool frame.
#[pyclass(frozen, module = "pvc")]
pub struct Robot {
    pub model: Arc<RobotModel>,
}

impl Robot {
    /// `q` (and the other per-joint vectors) checked, then `f` on a workspace set at `q`.
    fn at<T>(&self, q: &Bound<'_, PyAny>, f: impl FnOnce(&RobotModel, &mut Workspace) -> PyResult<T>) -> PyResult<T> {
        let q = vector_n(q, "q", self.model.dof())?;
        guarded("evaluating a URDF robot", || {
            let mut ws = self.model.workspace();
            self.model.set_configuration(&mut ws, &q);
            f(&self.model, &mut ws)
        })
    }

    fn joint_vector(&self, v: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
        vector_n(v, name, self.model.dof())
    }
}

#[pymethods]
impl Robot {
    /// Loads `path` (a URDF file) with the tool at link `tool`, offset by `tool_offset` (m) and
    /// rotated by `tool_rpy` (rad, roll-pitch-yaw) in that link's frame.
    #[staticmethod]
    #[pyo3(signature = (path, tool, tool_offset=None, tool_rpy=None))]
    fn from_urdf(
        path: std::path::PathBuf,
        tool: &str,
        tool_offset: Option<[f64; 3]>,
        tool_rpy: Option<[f64; 3]>,
    ) -> PyResult<Self> {
        let frame = ToolFrame::link(tool).with_offset(tool_offset.unwrap_or_default(), tool_rpy.unwrap_or_default());
        let model = guarded("loading a URDF", || RobotModel::from_urdf_file(&path, &frame).map_err(robot_err))?;
        Ok(Robot { model: Arc::new(model) })
    }

    /// Joints of the chain to the tool.
    #[getter]
    fn dof(&self) -> usize {
        self.model.dof()
    }

    /// The URDF names of the chain's joints, `q1…qn` in order.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model.joint_names().into_iter().map(str::to_string).collect()
    }

    /// Moving joints off the chain, held at 0 and merged into their links.
    #[getter]
    fn locked_joints(&self) -> Vec<String> {
        self.model.locked_joints.clone()
    }

    /// Inverse dynamics `τ = M(q) q̈ + C(q, q̇) q̇ (+ g(q))` (N·m or N), without friction.
    #[pyo3(signature = (q, qd, qdd, gravity=true))]
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        gravity: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (qd, qdd) = (self.joint_vector(qd, "qd")?, self.joint_vector(qdd, "qdd")?);
        let tau = self.at(q, |m, ws| {
            let mut tau = vec![0.0; m.dof()];
            m.rnea(ws, &qd, &qdd, gravity, &mut tau);
            Ok(tau)
        })?;
        Ok(to_py1(py, tau))
    }

    /// Gravity torques `g(q)` (N·m or N).
    fn gravity<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let g = self.at(q, |m, ws| {
            let (zero, mut g) = (vec![0.0; m.dof()], vec![0.0; m.dof()]);
            m.rnea(ws, &zero, &zero, true, &mut g);
            Ok(g)
        })?;
        Ok(to_py1(py, g))
    }

    /// The joint-space mass matrix `M(q)`, shape `(n, n)` (kg·m² or kg).
    fn mass_matrix<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.model.dof();
        let mass = self.at(q, |m, ws| {
            let mut out = vec![0.0; n * n];
            m.mass_matrix(ws, &mut out);
            Ok(out)
        })?;
        to_py2(py, mass, n)
    }

    /// The tool frame in the root frame: `(position (3,) m, rotation (3, 3))`.
    fn tool_pose<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<(Vector<'py>, Matrix2<'py>)> {
        let pose = self.at(q, |m, ws| Ok(m.tool_pose(ws)))?;
        let rotation: Vec<f64> = (0..9).map(|k| pose.r[(k / 3, k % 3)]).collect();
        Ok((to_py1(py, pose.p.as_slice().to_vec()), to_py2(py, rotation, 3)?))
    }

    /// The tool Jacobian, shape `(6, n)`: linear rows (tool-point velocity, m/s per joint
    /// speed) first, then angular (rad/s), root axes.
    fn jacobian<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.model.dof();
        let jac = self.at(q, |m, ws| {
            let mut jac = vec![0.0; 6 * n];
            m.tool_jacobian(ws, &mut jac);
            Ok(jac)
        })?;
        to_py2(py, jac, n)
    }

    /// The tool's acceleration at `q̈ = 0`, `J̇ q̇`: `(linear (3,) m/s², angular (3,) rad/s²)`.
    fn tool_bias_acceleration<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<(Vector<'py>, Vector<'py>)> {
        let qd = self.joint_vector(qd, "qd")?;
        let (lin, ang) = self.at(q, |m, ws| Ok(m.tool_bias_acceleration(ws, &qd)))?;
        Ok((to_py1(py, lin.as_slice().to_vec()), to_py1(py, ang.as_slice().to_vec())))
    }

    /// Joint accelerations `q̈` (rad/s²) under torques `tau`, with the URDF's damping and
    /// Coulomb friction: `M q̈ = τ − C q̇ − g − D q̇ − F_c sign(q̇)`.
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (qd, tau) = (self.joint_vector(qd, "qd")?, self.joint_vector(tau, "tau")?);
        let qdd = self.at(q, |m, ws| {
            let mut qdd = vec![0.0; m.dof()];
            m.forward_dynamics(ws, &qd, &tau, &mut qdd).map_err(|e| ModelError::new_err(e.to_string()))?;
            Ok(qdd)
        })?;
        Ok(to_py1(py, qdd))
    }

    /// A path whose tool point runs on the straight line from its position at `q_start` to
    /// `end` (m, root frame) at `q_start`'s orientation: inverse kinematics at `waypoints`
    /// points, then the C2 spline through them (a `pvc.Spline`, `s ∈ [0, 1]`).
    #[pyo3(signature = (q_start, end, waypoints=pvc_spec::path::DEFAULT_TOOL_LINE_WAYPOINTS))]
    fn tool_line_path(
        &self,
        py: Python<'_>,
        q_start: &Bound<'_, PyAny>,
        end: [f64; 3],
        waypoints: usize,
    ) -> PyResult<Py<Path>> {
        let q = self.joint_vector(q_start, "q_start")?;
        let spline = guarded("a tool line path", || self.model.tool_line_path(&q, end, waypoints).map_err(robot_err))?;
        Path::wrap(py, JointPath::Spline(spline))
    }

    /// Joint speed limits from the URDF's `<limit velocity>` (a `pvc.VelocityLimits`).
    fn velocity_limits(&self, py: Python<'_>) -> PyResult<Py<VelocityLimits>> {
        let limits = urdf_velocity_limits(&self.model).map_err(robot_err)?;
        Py::new(py, constraint(limits).add_subclass(VelocityLimits))
    }

    fn __repr__(&self) -> String {
        format!("<pvc.Robot: {} joints ({})>", self.model.dof(), self.model.joint_names().join(", "))
    }
}

fn constraint(c: impl pvc_opt::rows::Constraint + 'static) -> PyClassInitializer<Constraint> {
    PyClassInitializer::from(Constraint { inner: Arc::new(c) })
}

/// `|τ_i| ≤ τmax_i` by inverse dynamics with the URDF's friction.
#[pyclass(extends = Constraint, frozen, module = "pvc")]
pub struct TorqueLimits;

#[pymethods]
impl TorqueLimits {
    /// Limits `tau_max` (N·m or N, one per joint), else the URDF's `<limit effort>` times `scale`.
    #[new]
    #[pyo3(signature = (robot, tau_max=None, scale=1.0))]
    fn new(robot: &Robot, tau_max: Option<&Bound<'_, PyAny>>, scale: f64) -> PyResult<PyClassInitializer<Self>> {
        let model = robot.model.clone();
        let limits = match tau_max {
            Some(t) => {
                if scale != 1.0 {
                    return Err(input_err("TorqueLimits: give tau_max or scale, not both"));
                }
                RTorque::new(model, vector_n(t, "tau_max", robot.model.dof())?)
            }
            None => RTorque::from_urdf(model.clone())
                .and_then(|l| RTorque::new(model, l.tau_max().iter().map(|t| t * scale).collect())),
        }
        .map_err(robot_err)?;
        Ok(constraint(limits).add_subclass(TorqueLimits))
    }
}

/// `|tool-point velocity| ≤ v_max` (m/s).
#[pyclass(extends = Constraint, frozen, module = "pvc")]
pub struct ToolSpeedLimit;

#[pymethods]
impl ToolSpeedLimit {
    /// The tool point's speed at most `v_max` (m/s, > 0).
    #[new]
    fn new(robot: &Robot, v_max: f64) -> PyResult<PyClassInitializer<Self>> {
        let limit = RSpeed::new(robot.model.clone(), v_max).map_err(robot_err)?;
        Ok(constraint(limit).add_subclass(ToolSpeedLimit))
    }
}

/// The tool point's linear acceleration at most `a_max` (m/s²), per root axis or as a norm.
#[pyclass(extends = Constraint, frozen, module = "pvc")]
pub struct ToolAccelerationLimit;

#[pymethods]
impl ToolAccelerationLimit {
    /// `|p̈_x|, |p̈_y|, |p̈_z| ≤ a_max`, or with `norm=True` `|p̈| ≤ a_max` (as a conservative
    /// polytope inside the ball).
    #[new]
    #[pyo3(signature = (robot, a_max, norm=false))]
    fn new(robot: &Robot, a_max: f64, norm: bool) -> PyResult<PyClassInitializer<Self>> {
        let model = robot.model.clone();
        let limit = if norm { RAcc::norm(model, a_max) } else { RAcc::per_axis(model, a_max) }.map_err(robot_err)?;
        Ok(constraint(limit).add_subclass(ToolAccelerationLimit))
    }
}

/// The path stays inside the URDF's joint ranges `<limit lower upper>` (rad or m).
#[pyclass(extends = Constraint, frozen, module = "pvc")]
pub struct JointRanges;

#[pymethods]
impl JointRanges {
    /// The ranges of `robot`'s chain joints (continuous joints have none).
    #[new]
    fn new(robot: &Robot) -> PyResult<PyClassInitializer<Self>> {
        let ranges = RRanges::from_urdf(robot.model.clone()).map_err(robot_err)?;
        Ok(constraint(ranges).add_subclass(JointRanges))
    }
}

/// Registers the robot classes and `RobotError`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("RobotError", m.py().get_type::<RobotError>())?;
    m.add_class::<Robot>()?;
    m.add_class::<TorqueLimits>()?;
    m.add_class::<ToolSpeedLimit>()?;
    m.add_class::<ToolAccelerationLimit>()?;
    m.add_class::<JointRanges>()?;
    Ok(())
}
