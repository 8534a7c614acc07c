//! The closed-loop cases of the `sim_models` plants and controllers, shared by
//! `tests/sim_models_closed_loop.rs` (which asserts them) and `examples/simulate_models.rs`
//! (which prints them): one solved problem per model — joint velocity and acceleration
//! limits (3 joints), linear `M q̈ + D q̇ = τ` with full matrices (3 joints), and the planar
//! two-link arm of `sim_models_two_link` with a 1 kg payload — each simulated nominally and
//! with a model error, using the real profiles of `pvc_opt::solve`.
#![allow(dead_code)]

#[path = "../sim_models_two_link/mod.rs"]
pub mod two_link;

use std::sync::Arc;

use nalgebra::DMatrix;
use pvc_core::closed_loop::{LoopSettings, RunMetrics, Sink, StepRecord, REASONS};
use pvc_core::kinematics::ForwardKinematics;
use pvc_core::pvc::{PvcSettings, Reason};
use pvc_opt::models::{AccelerationLimits, LinearDynamics, RigidBody, VelocityLimits};
use pvc_opt::path::{CubicSpline, SplineOptions};
use pvc_opt::sim_models::{self, NoiseSpec, SimOptions, ViaMassMatrix, WithFriction};
use pvc_opt::{solve, Problem, Solution, SolveSettings};
use two_link::{Tip, TwoLink};

/// No TCP: the loops of the joint-space cases.
pub struct NoKinematics;

impl ForwardKinematics for NoKinematics {
    fn dof(&self) -> usize {
        0
    }

    fn tcp_position(&self, _q: &[f64]) -> [f64; 3] {
        [0.0; 3]
    }
}

/// Waypoints of the 3-joint path (rad), rest to rest.
pub const WAYPOINTS_3: [f64; 12] = [0.0, 0.0, 0.0, 0.8, -0.5, 0.6, 1.2, 0.4, -0.3, 0.5, 1.0, 0.8];
/// Waypoints of the two-link arm (rad), from below the horizontal up and over.
pub const WAYPOINTS_2R: [f64; 8] = [-1.2, 0.5, -0.4, 1.2, 0.3, 0.6, 0.9, -0.3];

pub const QD_MAX: [f64; 3] = [1.0, 1.2, 1.5];
pub const QDD_MAX: [f64; 3] = [2.0, 3.0, 4.0];
pub const TAU_MAX_3: [f64; 3] = [6.0, 5.0, 3.0];
pub const TAU_MAX_2R: [f64; 2] = [60.0, 20.0];
/// The payload the planner assumes on the two-link arm (kg).
pub const PAYLOAD: f64 = 1.0;

/// Friction of the simulated arm that its controller does not know: viscous (N·m·s/rad) and
/// Coulomb (N·m) per joint.
pub const FRICTION: ([f64; 2], [f64; 2]) = ([0.5, 0.2], [1.0, 0.3]);
/// Measurement noise of the noisy arm: σ_q (rad), σ_q̇ (rad/s) per joint.
pub const NOISE: ([f64; 2], [f64; 2]) = ([1e-4; 2], [1e-3; 2]);

pub fn mass() -> DMatrix<f64> {
    DMatrix::from_row_slice(3, 3, &[2.0, 0.4, -0.2, 0.4, 1.5, 0.3, -0.2, 0.3, 1.0])
}

pub fn damping() -> DMatrix<f64> {
    DMatrix::from_row_slice(3, 3, &[1.0, 0.3, 0.1, 0.3, 0.8, -0.2, 0.1, -0.2, 0.6])
}

pub fn arm() -> TwoLink {
    TwoLink::nominal().with_payload(PAYLOAD)
}

fn neg(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| -x).collect()
}

/// A solved problem: the path, its time-optimal solution, the input limits of the PVC.
pub struct Solved {
    pub path: CubicSpline,
    pub solution: Solution,
    pub tau_min: Vec<f64>,
    pub tau_max: Vec<f64>,
}

fn solved(path: CubicSpline, problem: Problem, tau_max: &[f64], intervals: usize) -> Solved {
    let settings = SolveSettings { intervals, ..SolveSettings::default() };
    let solution = solve(&problem, &settings).expect("time-optimal solve");
    Solved { path, solution, tau_min: neg(tau_max), tau_max: tau_max.to_vec() }
}

fn spline(points: &[f64], dof: usize) -> CubicSpline {
    CubicSpline::through_waypoints(points, dof, &SplineOptions::default()).expect("spline")
}

/// The three problems, solved on `intervals` grid intervals.
pub struct Setup {
    pub joint_limits: Solved,
    pub linear: Solved,
    pub two_link: Solved,
}

pub fn setup(intervals: usize) -> Setup {
    let p3 = spline(&WAYPOINTS_3, 3);
    let limits = AccelerationLimits::symmetric(QDD_MAX.to_vec()).unwrap();
    let kinematic = Problem::new(Arc::new(p3.clone())).with(VelocityLimits::new(QD_MAX.to_vec()).unwrap()).with(limits);
    let joint_limits = solved(p3.clone(), kinematic, &QDD_MAX, intervals);
    let model = LinearDynamics::new(mass(), damping(), neg(&TAU_MAX_3), TAU_MAX_3.to_vec()).unwrap();
    let linear = solved(p3.clone(), Problem::new(Arc::new(p3)).with(model), &TAU_MAX_3, intervals);
    let p2 = spline(&WAYPOINTS_2R, 2);
    let body = RigidBody::new(arm(), neg(&TAU_MAX_2R), TAU_MAX_2R.to_vec()).unwrap();
    let two_link = solved(p2.clone(), Problem::new(Arc::new(p2)).with(body), &TAU_MAX_2R, intervals);
    Setup { joint_limits, linear, two_link }
}

/// Which plant and which model error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Model {
    /// Double integrators; the joints reach `1/factor` of the commanded acceleration
    /// (`factor` = 1.2: 20 % heavier than planned).
    JointLimits { heavier: f64 },
    /// Linear dynamics; the plant's `M` is `heavier` times the planner's.
    Linear { heavier: f64 },
    /// The two-link arm; the plant's payload is `heavier` times the planner's, with
    /// [`FRICTION`] the controller does not know of, with [`NOISE`] on the measurements.
    TwoLink { heavier: f64, friction: bool, noise: bool },
}

/// One closed-loop run.
#[derive(Clone, Debug)]
pub struct Case {
    pub name: String,
    pub model: Model,
    pub pvc: PvcSettings,
}

/// Our PVC defaults with `α`, `k` (per unit of `s`), `h` = 4 ms.
pub fn pvc(alpha: f64, k: f64) -> PvcSettings {
    PvcSettings { alpha, k, ..PvcSettings::default() }
}

/// Nominal and 20 % heavier runs for each model, with `α = 500` and `k = 0` / `k = 50`.
pub fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    for (label, model) in [
        ("joint limits", Model::JointLimits { heavier: 1.0 }),
        ("joint limits, 20 % heavier", Model::JointLimits { heavier: 1.2 }),
        ("linear M, D", Model::Linear { heavier: 1.0 }),
        ("linear M, D, M 20 % heavier", Model::Linear { heavier: 1.2 }),
        ("two-link arm", Model::TwoLink { heavier: 1.0, friction: false, noise: false }),
        ("two-link arm, payload 20 % heavier", Model::TwoLink { heavier: 1.2, friction: false, noise: false }),
        ("two-link arm, unmodelled friction", Model::TwoLink { heavier: 1.0, friction: true, noise: false }),
        ("two-link arm, measurement noise", Model::TwoLink { heavier: 1.0, friction: false, noise: true }),
    ] {
        for k in [0.0, 50.0] {
            out.push(Case { name: format!("{label}, α=500, k={k}"), model, pvc: pvc(500.0, k) });
        }
    }
    out
}

/// What a run did to the inputs.
struct Watch {
    lo: Vec<f64>,
    hi: Vec<f64>,
    max_input_ratio: f64,
    max_input_ratio_consistent: f64,
    /// Joint speed limits (rad/s) of the problem, if it has them.
    qd_max: Option<Vec<f64>>,
    max_speed_ratio: f64,
}

impl Sink for Watch {
    fn record(&mut self, r: &StepRecord) {
        if let Some(qd_max) = &self.qd_max {
            for (j, v) in qd_max.iter().enumerate() {
                self.max_speed_ratio = self.max_speed_ratio.max(r.qd[j].abs() / v);
            }
        }
        for j in 0..r.dof {
            let ratio = if r.tau[j] >= 0.0 { r.tau[j] / self.hi[j] } else { r.tau[j] / self.lo[j] };
            self.max_input_ratio = self.max_input_ratio.max(ratio);
            if r.pvc.lower <= r.pvc.upper {
                self.max_input_ratio_consistent = self.max_input_ratio_consistent.max(ratio);
            }
        }
    }
}

/// The result of one case.
#[derive(Clone, Debug)]
pub struct Row {
    pub name: String,
    pub t_star: f64,
    pub metrics: RunMetrics,
    /// `max τ_j / τ_limit_j` over the run (beyond 1 the plant saturates).
    pub max_input_ratio: f64,
    /// The same over the periods whose bounds were consistent (the PVC's guarantee: ≤ 1).
    pub max_input_ratio_consistent: f64,
    /// `max |q̇_j| / q̇max_j` of the true joint speeds, for the problem with speed limits.
    pub max_speed_ratio: Option<f64>,
}

pub fn run(setup: &Setup, case: &Case) -> Row {
    let solved = match case.model {
        Model::JointLimits { .. } => &setup.joint_limits,
        Model::Linear { .. } => &setup.linear,
        Model::TwoLink { .. } => &setup.two_link,
    };
    let t_star = solved.solution.traversal_time;
    let noisy = matches!(case.model, Model::TwoLink { noise: true, .. });
    let noise = noisy.then(|| NoiseSpec { std_q: NOISE.0.to_vec(), std_qd: NOISE.1.to_vec(), seed: 7 });
    let options = SimOptions {
        noise,
        loop_settings: LoopSettings { t_max: 10.0 * t_star + 1.0, t_star: Some(t_star), ..LoopSettings::default() },
        ..SimOptions::default()
    };
    let (path, profile) = (solved.path.as_ref(), solved.solution.profile().expect("profile"));
    let tau = (solved.tau_min.as_slice(), solved.tau_max.as_slice());
    let qd_max = matches!(case.model, Model::JointLimits { .. }).then(|| QD_MAX.to_vec());
    let mut watch = Watch {
        lo: solved.tau_min.clone(),
        hi: solved.tau_max.clone(),
        max_input_ratio: 0.0,
        max_input_ratio_consistent: 0.0,
        qd_max,
        max_speed_ratio: 0.0,
    };
    let metrics = match case.model {
        Model::JointLimits { heavier } => {
            let limits = AccelerationLimits::symmetric(QDD_MAX.to_vec()).unwrap();
            let factors = [1.0 / heavier; 3];
            let none = None::<NoKinematics>;
            sim_models::joint_limits_loop(&path, profile, case.pvc, &limits, &factors, none, &options)
                .expect("loop")
                .run(&mut watch)
        }
        Model::Linear { heavier } => {
            let (m, d) = (mass(), damping());
            let real_m = &m * heavier;
            let none = None::<NoKinematics>;
            sim_models::linear_loop(&path, profile, case.pvc, (&m, &d), (&real_m, &d), tau, none, &options)
                .expect("loop")
                .run(&mut watch)
        }
        Model::TwoLink { heavier, friction, .. } => {
            let real = ViaMassMatrix(TwoLink::nominal().with_payload(PAYLOAD * heavier));
            let (viscous, coulomb) = if friction { FRICTION } else { ([0.0; 2], [0.0; 2]) };
            let real = WithFriction::new(real, &viscous, &coulomb).expect("friction");
            let tip = Some(Tip(arm()));
            sim_models::rigid_body_loop(&path, profile, case.pvc, arm(), real, tau, tip, &options)
                .expect("loop")
                .run(&mut watch)
        }
    };
    Row {
        name: case.name.clone(),
        t_star,
        metrics,
        max_input_ratio: watch.max_input_ratio,
        max_input_ratio_consistent: watch.max_input_ratio_consistent,
        max_speed_ratio: watch.qd_max.is_some().then_some(watch.max_speed_ratio),
    }
}

/// The PVC's reasons over a run, most frequent first, as "name share %".
pub fn reasons(m: &RunMetrics) -> String {
    let total = m.steps.max(1) as f64;
    let mut v: Vec<(Reason, u64)> = REASONS.iter().map(|&r| (r, m.count(r))).filter(|&(_, c)| c > 0).collect();
    v.sort_by_key(|&(_, c)| std::cmp::Reverse(c));
    v.iter()
        .map(|(r, c)| format!("{} {c} ({:.1} %)", r.as_str(), 100.0 * *c as f64 / total))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A Markdown table of the rows.
pub fn table(rows: &[Row]) -> String {
    let mut s = String::from(concat!(
        "| run | end | T* (s) | T (s) | T/T* | max joint error (mrad) | max TCP error (mm) ",
        "| max τ/τmax (bounds consistent) | limits active | reasons |\n",
        "|---|---|---|---|---|---|---|---|---|---|\n",
    ));
    for r in rows {
        let m = &r.metrics;
        let tcp = m.max_tcp_error_mm.map_or("–".to_string(), |x| format!("{x:.3}"));
        s += &format!(
            "| {} | {} | {:.3} | {:.3} | {:.4} | {:.3} | {tcp} | {:.3} ({:.6}) | {:.0} % | {} |\n",
            r.name,
            m.outcome.map_or("running".to_string(), |o| format!("{o:?}")),
            r.t_star,
            m.traversal_time,
            m.time_ratio.unwrap_or(f64::NAN),
            1e3 * m.max_joint_error,
            r.max_input_ratio,
            r.max_input_ratio_consistent,
            100.0 * m.limits_active_share,
            reasons(m)
        );
    }
    s
}
