//! The TOML problem as serde reads it: every table refuses unknown keys, every optional key
//! is an `Option` whose default lives in the Rust library it is lowered into (pvc-opt's
//! `SolveSettings`, pvc-core's `PvcSettings`, …), never here.
//!
//! Field by field with units: docs/problem-format.md. Units are SI and radians.

use std::path::PathBuf;

use pvc_opt::rows::RowKind;
use pvc_opt::{Backend, Discretisation};
use serde::Deserialize;

/// A whole problem file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProblemFile {
    /// Free text naming the problem (printed in summaries and logs).
    #[serde(default)]
    pub name: Option<String>,
    /// A robot from its URDF with a tool frame: the model of the `urdf_*` and `tool_*`
    /// constraints and of a `tool_line` path.
    #[serde(default)]
    pub robot: Option<RobotSpec>,
    /// The geometric path `q = f(s)`.
    pub path: PathSpec,
    /// The constraints, each a `[[constraint]]` table with a `kind`; at least one.
    #[serde(default, rename = "constraint")]
    pub constraints: Vec<ConstraintSpec>,
    /// Path speeds at both ends.
    #[serde(default)]
    pub boundary: BoundarySpec,
    /// The optimisation grid, its backend and refinement.
    #[serde(default)]
    pub grid: GridSpec,
    /// Tolerances and limits of the convex solves.
    #[serde(default)]
    pub solver: SolverSpec,
    /// The optional smoothing stage (thesis §4.3).
    #[serde(default)]
    pub smoothing: Option<SmoothingSpec>,
    /// The closed-loop simulation.
    #[serde(default)]
    pub simulate: SimulateSpec,
}

/// `[robot]`: a URDF file and the tool frame on it.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// URDF file, relative to the problem file's directory.
    pub urdf: PathBuf,
    /// Name of the link the tool is fixed to (the end of the planned chain).
    pub tool: String,
    /// Offset of the tool point from the tool link's origin, in the link's frame (m); default 0.
    #[serde(default)]
    pub tool_offset: Option<[f64; 3]>,
    /// Orientation of the tool frame in the tool link's frame, roll-pitch-yaw (rad); default 0.
    #[serde(default)]
    pub tool_rpy: Option<[f64; 3]>,
}

/// The path: a straight line, a spline through waypoints, or a fit to a recorded CSV.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum PathSpec {
    /// `f(s) = start + s (end − start)`, `s ∈ [0, 1]` (thesis eq. 2.10).
    Line {
        /// Joint positions at `s = 0` (rad).
        start: Vec<f64>,
        /// Joint positions at `s = 1` (rad).
        end: Vec<f64>,
    },
    /// A C2 cubic spline through the given joint configurations, `s ∈ [0, 1]`.
    Waypoints {
        /// One configuration per row (rad).
        points: Vec<Vec<f64>>,
        /// `chord_length` (default) or `uniform` placement of the waypoints on `s`.
        #[serde(default)]
        parametrisation: Option<String>,
        /// `not_a_knot` (default), `natural` or `clamped` end conditions.
        #[serde(default)]
        boundary: Option<String>,
        /// `f'(0)` of a `clamped` spline (rad per unit of s); default zero.
        #[serde(default)]
        start_slope: Option<Vec<f64>>,
        /// `f'(1)` of a `clamped` spline (rad per unit of s); default zero.
        #[serde(default)]
        end_slope: Option<Vec<f64>>,
    },
    /// A smoothing spline fitted to a dense recording (CSV, header `q1..qn`, rad).
    Csv {
        /// CSV file, relative to the problem file's directory.
        file: PathBuf,
        /// Largest allowed deviation of the fit from any sample, per joint (rad).
        tolerance: f64,
        /// Cap on the spline's breakpoints (count, both ends included); default pvc-opt's.
        #[serde(default)]
        max_knots: Option<usize>,
    },
    /// The `[robot]`'s tool point on a straight line (a welding seam) at a fixed orientation:
    /// inverse kinematics at equally spaced points from `start`, then the C2 spline through
    /// them, `s ∈ [0, 1]`.
    ToolLine {
        /// Joint configuration at `s = 0` (rad); fixes the tool's start point and orientation.
        start: Vec<f64>,
        /// Tool point at `s = 1`, root frame (m).
        end_position: [f64; 3],
        /// IK points along the line, both ends included; default 41.
        #[serde(default)]
        waypoints: Option<usize>,
    },
}

/// A matrix given as rows, or as its diagonal.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum MatrixSpec {
    /// `n` rows of `n` entries.
    Rows(Vec<Vec<f64>>),
    /// The `n` diagonal entries of a diagonal matrix.
    Diagonal(Vec<f64>),
}

/// One constraint along the path. Every kind lowers to rows
/// `lo ≤ m·s̈ + c·ṡ² + d·ṡ + g ≤ hi` (DESIGN.md); the joints must agree with the path's.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ConstraintSpec {
    /// Joint speed limits `|q̇_i| ≤ max_i`.
    VelocityLimits {
        /// `max_i > 0` (rad/s), one per joint.
        max: Vec<f64>,
    },
    /// Joint acceleration limits `min_i ≤ q̈_i ≤ max_i`.
    AccelerationLimits {
        /// Upper limits (rad/s²), one per joint.
        max: Vec<f64>,
        /// Lower limits (rad/s²); default `−max`.
        #[serde(default)]
        min: Option<Vec<f64>>,
    },
    /// The thesis's identified joint models `K_i u_i = T_i q̈_i + q̇_i` (eq. 4.5) with input
    /// limits; the input `u` is a velocity reference (rad/s).
    JointModels {
        /// `irb140`: `K`, `T` and the input limits of the thesis (appendix D.1, §4.3).
        #[serde(default)]
        preset: Option<String>,
        /// Gains `K_i` (dimensionless, non-zero); overrides the preset.
        #[serde(default)]
        gain: Option<Vec<f64>>,
        /// Time constants `T_i` (s, ≥ 0); overrides the preset.
        #[serde(default)]
        time_constant: Option<Vec<f64>>,
        /// Upper input limits (rad/s); overrides the preset.
        #[serde(default)]
        input_max: Option<Vec<f64>>,
        /// Lower input limits (rad/s); default `−input_max`.
        #[serde(default)]
        input_min: Option<Vec<f64>>,
    },
    /// Linear dynamics `M q̈ + D q̇ = τ` (thesis eq. 2.8) with input limits.
    Linear {
        /// Inertia `M`: rows, or the diagonal (input unit · s²/rad, e.g. kg·m²).
        mass: MatrixSpec,
        /// Viscous damping `D`: rows, or the diagonal (input unit · s/rad).
        damping: MatrixSpec,
        /// Upper input limits `τmax_i` (input unit, e.g. N·m).
        input_max: Vec<f64>,
        /// Lower input limits (input unit); default `−input_max`.
        #[serde(default)]
        input_min: Option<Vec<f64>>,
    },
    /// A user's own rows from a CSV file: columns `s`, then per joint `m_q1…`, `c_q1…`,
    /// `d_q1…`, `g_q1…`, `lo_q1…`, `hi_q1…` (the state units: `m` per 1/s², `c` per 1/s²,
    /// `d` per 1/s, `g`, `lo`, `hi` in the row's unit); interpolated linearly in `s`.
    UserRows {
        /// CSV file, relative to the problem file's directory.
        file: PathBuf,
        /// What the rows limit, for messages: `input`, `velocity`, `acceleration` or `other`
        /// (default).
        #[serde(default)]
        row_kind: Option<RowKind>,
        /// Per row of the file, its joint (`"q2"`) or `"none"`; absent: one row per joint.
        #[serde(default)]
        joints: Option<Vec<String>>,
    },
    /// The `[robot]`'s rigid-body dynamics `M(q) q̈ + C(q, q̇) q̇ + g(q) + D q̇ + F_c sign(q̇) = τ`
    /// (damping `D` and Coulomb friction `F_c` from the URDF's `<dynamics>`) with torque
    /// limits `|τ_i| ≤ τmax_i`, `τmax` from `<limit effort>`.
    UrdfTorque {
        /// Factor on the URDF's effort limits (dimensionless, > 0); default 1.
        #[serde(default)]
        scale: Option<f64>,
        /// Torque limits replacing the URDF's (N·m, or N for a prismatic joint), one per joint.
        #[serde(default)]
        max: Option<Vec<f64>>,
    },
    /// Joint speed limits from the `[robot]`'s `<limit velocity>` (rad/s, or m/s).
    UrdfVelocityLimits {
        /// Factor on the URDF's limits (dimensionless, > 0); default 1.
        #[serde(default)]
        scale: Option<f64>,
    },
    /// The path stays inside the `[robot]`'s joint ranges `<limit lower upper>` (rad, or m).
    UrdfJointRanges {},
    /// The tool point's linear speed `|J_v(q) q̇| ≤ max`.
    ToolSpeed {
        /// `max > 0` (m/s).
        max: f64,
    },
    /// The tool point's linear acceleration, per root axis or as a norm, at most `max`.
    ToolAcceleration {
        /// `max > 0` (m/s²).
        max: f64,
        /// `per_axis` (default): `|p̈_x|, |p̈_y|, |p̈_z| ≤ max`; `norm`: `|p̈| ≤ max` (as a
        /// conservative polytope inside the ball, pvc-opt's `ToolAccelerationLimit::norm`).
        #[serde(default)]
        bound: Option<String>,
    },
}

impl ConstraintSpec {
    /// The `kind` as written in the file.
    pub fn kind(&self) -> &'static str {
        match self {
            ConstraintSpec::VelocityLimits { .. } => "velocity_limits",
            ConstraintSpec::AccelerationLimits { .. } => "acceleration_limits",
            ConstraintSpec::JointModels { .. } => "joint_models",
            ConstraintSpec::Linear { .. } => "linear",
            ConstraintSpec::UserRows { .. } => "user_rows",
            ConstraintSpec::UrdfTorque { .. } => "urdf_torque",
            ConstraintSpec::UrdfVelocityLimits { .. } => "urdf_velocity_limits",
            ConstraintSpec::UrdfJointRanges {} => "urdf_joint_ranges",
            ConstraintSpec::ToolSpeed { .. } => "tool_speed",
            ConstraintSpec::ToolAcceleration { .. } => "tool_acceleration",
        }
    }

    /// Whether the kind needs the `[robot]` table.
    pub fn needs_robot(&self) -> bool {
        matches!(
            self,
            ConstraintSpec::UrdfTorque { .. }
                | ConstraintSpec::UrdfVelocityLimits { .. }
                | ConstraintSpec::UrdfJointRanges {}
                | ConstraintSpec::ToolSpeed { .. }
                | ConstraintSpec::ToolAcceleration { .. }
        )
    }
}

/// Path speeds `ṡ` at both ends (1/s); rest (0) by default.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundarySpec {
    /// `ṡ(s0)` (1/s), ≥ 0.
    #[serde(default)]
    pub start_speed: f64,
    /// `ṡ(sf)` (1/s), ≥ 0.
    #[serde(default)]
    pub end_speed: f64,
}

/// The optimisation grid.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Intervals `N` of the uniform grid on `[s0, sf]`; default pvc-opt's (1000).
    #[serde(default)]
    pub intervals: Option<usize>,
    /// `auto` (default), `socp` or `reachability`.
    #[serde(default)]
    pub backend: Option<Backend>,
    /// `first_order` (default: `s̈` constant per interval) or `second_order` (`s̈` linear).
    #[serde(default)]
    pub discretisation: Option<Discretisation>,
    /// Sub-intervals of the dense check per interval; default pvc-opt's (10).
    #[serde(default)]
    pub dense_factor: Option<usize>,
    /// Grid refinement: `false` (off), `true` (defaults) or a table.
    #[serde(default)]
    pub refinement: Option<RefinementSpec>,
    /// Estimate `T`'s discretisation error from the nested grid; default pvc-opt's (on).
    #[serde(default)]
    pub error_estimate: Option<bool>,
}

/// `refinement = true | false` or `[grid.refinement]` with any of its keys.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum RefinementSpec {
    /// On with the defaults, or off.
    Switch(bool),
    /// On with these settings.
    Settings(RefinementTable),
}

/// The keys of `[grid.refinement]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RefinementTable {
    /// Largest admissible dense-check violation, relative to the bound.
    #[serde(default)]
    pub target: Option<f64>,
    /// Re-solves at most.
    #[serde(default)]
    pub max_rounds: Option<usize>,
    /// Intervals at most on a refined grid.
    #[serde(default)]
    pub max_intervals: Option<usize>,
}

/// Tolerances and limits of the convex solves; defaults pvc-opt's `SolveSettings`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// SCP stops when `T` changes by at most this fraction (dimensionless).
    #[serde(default)]
    pub scp_tolerance: Option<f64>,
    /// SCP iterations at most.
    #[serde(default)]
    pub scp_max_iterations: Option<usize>,
    /// Clarabel's interior-point iterations per convex solve at most.
    #[serde(default)]
    pub max_clarabel_iterations: Option<u32>,
    /// Clarabel's gap and feasibility tolerances.
    #[serde(default)]
    pub solver_tolerance: Option<f64>,
    /// Accept Clarabel's `almost_solved` when the check proves the constraints hold.
    #[serde(default)]
    pub accept_almost_solved: Option<bool>,
    /// Largest relative violation at a collocation point for a solution to be returned.
    #[serde(default)]
    pub feasibility_tolerance: Option<f64>,
}

/// The smoothing stage (thesis §4.3): `T ≤ (1 + time_slack) T*`, minimise changes of `a`, `τ`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SmoothingSpec {
    /// Allowed relative increase of the traversal time (dimensionless, e.g. 0.01 for 1 %).
    #[serde(default)]
    pub time_slack: Option<f64>,
    /// Weight of the squared differences of `a = s̈` between intervals.
    #[serde(default)]
    pub weight_acceleration: Option<f64>,
    /// Weight of the squared differences of the normalised inputs.
    #[serde(default)]
    pub weight_input: Option<f64>,
    /// Convex solves at most in this stage where velocity-linear terms exist.
    #[serde(default)]
    pub max_iterations: Option<usize>,
}

/// The closed-loop simulation: PVC, controller, plant.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulateSpec {
    /// The Path Velocity Controller.
    #[serde(default)]
    pub pvc: PvcSpec,
    /// The joint controllers.
    #[serde(default)]
    pub controller: ControllerSpec,
    /// The simulated robot.
    #[serde(default)]
    pub plant: PlantSpec,
    /// Give up when σ has not reached sf after this simulated time (s); default
    /// 10 × the nominal traversal time + 1 s.
    #[serde(default)]
    pub t_max: Option<f64>,
    /// Simulated time after the end (s); default 0.
    #[serde(default)]
    pub settle_time: Option<f64>,
    /// Forward kinematics for the TCP error: `irb140` or `none`; default `irb140` for 6
    /// joints, else `none`.
    #[serde(default)]
    pub kinematics: Option<String>,
    /// Tool point in the flange frame (m), for the TCP error; default `[0, 0, 0]`.
    #[serde(default)]
    pub tool: Option<[f64; 3]>,
}

/// PVC settings (thesis §3.2, appendix D.5–D.7); defaults pvc-core's `PvcSettings`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PvcSpec {
    /// `default` (pvc-core's `PvcSettings::default()`) or `thesis` (`PvcSettings::thesis`:
    /// the Simulink PVC of §4.4); the other keys override it.
    #[serde(default)]
    pub preset: Option<String>,
    /// Sample time `h` (s), in (0, 1].
    #[serde(default)]
    pub h: Option<f64>,
    /// Internal feedback gain `α` of eq. 3.14 (per unit of s), ≥ 0.
    #[serde(default)]
    pub alpha: Option<f64>,
    /// Velocity-profile scaling gain `k` of eq. 3.10 / D.7 (per unit of s), ≥ 0.
    #[serde(default)]
    pub k: Option<f64>,
    /// Stopper tolerance `sfeps` (unit of s), ≥ 0.
    #[serde(default)]
    pub sfeps: Option<f64>,
    /// Tolerance on `|β1|` below which a joint sets no bound (input unit · s²).
    #[serde(default)]
    pub beta1_tolerance: Option<f64>,
    /// When σ̈min > σ̈max: `decelerate`, `pass_through` (the thesis) or `hardest_joint`.
    #[serde(default)]
    pub bounds_policy: Option<String>,
    /// `exact` (constant σ̈ over the period) or `forward_euler` (Simulink's).
    #[serde(default)]
    pub integrator: Option<String>,
    /// `squared_speed` or `linear` (Simulink's lookup tables).
    #[serde(default)]
    pub interpolation: Option<String>,
    /// Time constant of a low-pass filter on β1, β2 (s); default none.
    #[serde(default)]
    pub beta_filter_time_constant: Option<f64>,
    /// Still periods in a row short of sf that count as a stall.
    #[serde(default)]
    pub stall_steps: Option<u32>,
    /// σ̇ (1/s) at or below which a period counts as still.
    #[serde(default)]
    pub stall_speed: Option<f64>,
    /// Largest |σ̈| the PVC ever applies (1/s²).
    #[serde(default)]
    pub accel_limit: Option<f64>,
    /// Steer the last interval so that a rest-to-rest profile lands exactly at sf.
    #[serde(default)]
    pub terminal_landing: Option<bool>,
}

/// PID gains of the thesis's controller (eq. 4.6–4.10, §4.5), one per joint or one for all;
/// defaults pvc-core's `irb140::pid_gains` (the thesis's §4.5).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// `K^P` (input unit per rad).
    #[serde(default)]
    pub kp: Option<Vec<f64>>,
    /// `K^I` (input unit per rad·s).
    #[serde(default)]
    pub ki: Option<Vec<f64>>,
    /// `K^V` (input unit per rad/s).
    #[serde(default)]
    pub kv: Option<Vec<f64>>,
    /// Bandwidth `ω` (rad/s) of the computed-torque controllers (kinematic-only, linear and
    /// URDF models): critically damped feedback `K_P = ω²`, `K_V = 2ω`; default
    /// `pvc_core::controller_computed_torque::DEFAULT_BANDWIDTH`.
    #[serde(default)]
    pub bandwidth: Option<f64>,
}

/// The simulated robot: the model with errors and noise.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantSpec {
    /// Factor on each joint's gain `K_i` (dimensionless, 1 = exact model; thesis Simulation 4
    /// uses 0.8 on joint 1); one per joint or one for all.
    #[serde(default)]
    pub gain_factor: Option<Vec<f64>>,
    /// Standard deviation of the position measurement noise (rad), one per joint or one for all.
    #[serde(default)]
    pub noise_position: Option<Vec<f64>>,
    /// Standard deviation of the velocity measurement noise (rad/s), one per joint or one for all.
    #[serde(default)]
    pub noise_velocity: Option<Vec<f64>>,
    /// Seed of the noise generator (integer); default 0.
    #[serde(default)]
    pub seed: Option<u64>,
    /// Factor on the plant's masses (dimensionless, 1 = exact): `M` of a linear model, every
    /// link's mass and inertia of a URDF robot.
    #[serde(default)]
    pub mass_factor: Option<f64>,
    /// A payload the planner did not know (kg), a point mass at the URDF robot's tool frame.
    #[serde(default)]
    pub payload_mass: Option<f64>,
    /// Factor on the URDF's viscous and Coulomb friction in the plant (dimensionless).
    #[serde(default)]
    pub friction_factor: Option<f64>,
    /// RK4 sub-steps per control period of the URDF robot's plant; default
    /// `pvc_core::plant_rigid_body::DEFAULT_SUBSTEPS`.
    #[serde(default)]
    pub substeps: Option<u32>,
}
