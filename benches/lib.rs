//! Shared fixtures of the benchmarks (the benches themselves are in `benches/`) and of the
//! peer comparison (`crates/pvc-opt/examples/solve_problem.rs` includes this file, and
//! `benches/compare_peers.py` reads the problem that example exports).
//!
//! Two problems on one path, a C2 cubic spline (chord length, not-a-knot: the defaults of
//! [`SplineOptions`]) through the 8 waypoints [`WAYPOINTS`] of a 6-axis IRB140-like robot:
//!
//! - [`limits_problem`]: joint velocity limits [`QD_MAX`] (ABB's maximum IRB140 joint
//!   speeds) and joint acceleration limits ±[`QDD_MAX`], rest to rest. No velocity-linear
//!   term: one SOCP.
//! - [`thesis_problem`]: the thesis's identified joint models ([`JointModels::irb140`], eq.
//!   4.5, inputs bounded by 5 % of the maximum joint speeds), rest to rest. The models have
//!   `d ≠ 0` (the `q̇` term), so the SOCP backend runs sequential convex programming.
//!
//! Units: rad, rad/s, rad/s²; `s ∈ [0, 1]`.

use std::sync::Arc;

use pvc_opt::models::{AccelerationLimits, JointModels, VelocityLimits, IRB140_MAX_JOINT_SPEED};
use pvc_opt::path::{CubicSpline, SplineOptions};
use pvc_opt::problem::Problem;

/// Number of joints of the fixtures.
pub const DOF: usize = 6;

/// The 8 waypoints (rad), one row per waypoint, joints 1–6 of an IRB140-like arm: a
/// pick-and-place-like sweep of axis 1 over 2.1 rad with the wrist turning, every value inside
/// the IRB140's ranges (axis 1 ±3.14, axis 2 −1.57…1.92, axis 3 −4.01…0.87, axis 4 ±3.49,
/// axis 5 ±2.01, axis 6 ±6.98 rad).
pub const WAYPOINTS: [[f64; DOF]; 8] = [
    [0.00, -0.30, 0.20, 0.00, 0.50, 0.00],
    [0.45, -0.05, 0.05, 0.60, 0.80, 0.90],
    [0.90, 0.25, -0.35, 1.10, 0.35, 1.70],
    [1.20, 0.40, -0.70, 0.60, -0.30, 2.30],
    [0.70, 0.10, -0.40, -0.20, -0.70, 1.60],
    [0.10, -0.20, 0.10, -0.80, -0.20, 0.60],
    [-0.50, -0.40, 0.40, -0.30, 0.40, -0.40],
    [-0.90, -0.15, 0.10, 0.40, 0.90, -1.20],
];

/// Joint velocity limits (rad/s): ABB's maximum joint speeds of the IRB140 (thesis §4.3).
pub const QD_MAX: [f64; DOF] = IRB140_MAX_JOINT_SPEED;

/// Symmetric joint acceleration limits (rad/s²). ABB publishes none; these are plausible
/// for an arm of this size (wrist axes faster) and chosen so that both kinds bind along the
/// path: the time-optimal motion reaches the velocity limits of axes 1 and 4 and the
/// acceleration limits elsewhere (a test below checks both).
pub const QDD_MAX: [f64; DOF] = [24.0, 20.0, 28.0, 50.0, 50.0, 70.0];

/// Interval counts of the SOCP benchmark (issue 2 §7).
pub const SOCP_INTERVALS: [usize; 3] = [100, 1_000, 10_000];

/// Interval count of the SCP benchmark (issue 2 §7).
pub const SCP_INTERVALS: usize = 1_000;

/// The spline through [`WAYPOINTS`] (chord length, not-a-knot).
pub fn waypoint_spline() -> CubicSpline {
    let flat: Vec<f64> = WAYPOINTS.iter().flatten().copied().collect();
    // fixed, valid data: a failure here is a bug in this file, not user input
    CubicSpline::through_waypoints(&flat, DOF, &SplineOptions::default()).expect("fixture waypoints form a spline")
}

/// The velocity limits [`QD_MAX`].
pub fn velocity_limits() -> VelocityLimits {
    VelocityLimits { qd_max: QD_MAX.to_vec() }
}

/// The acceleration limits ±[`QDD_MAX`].
pub fn acceleration_limits() -> AccelerationLimits {
    AccelerationLimits { qdd_min: QDD_MAX.iter().map(|v| -v).collect(), qdd_max: QDD_MAX.to_vec() }
}

/// The spline with velocity and acceleration limits, rest to rest (one SOCP).
pub fn limits_problem() -> Problem {
    Problem::new(Arc::new(waypoint_spline()))
        .with(velocity_limits())
        .with(acceleration_limits())
        .boundary_speeds(0.0, 0.0)
}

/// The spline with the thesis's IRB140 joint models, rest to rest (SCP).
pub fn thesis_problem() -> Problem {
    Problem::new(Arc::new(waypoint_spline())).with(JointModels::irb140()).boundary_speeds(0.0, 0.0)
}

/// The named fixtures, for the example's command line and the comparison script.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fixture {
    /// [`limits_problem`].
    Limits,
    /// [`thesis_problem`].
    ThesisModels,
}

impl Fixture {
    /// All fixtures.
    pub const ALL: [Fixture; 2] = [Fixture::Limits, Fixture::ThesisModels];

    /// The name used on command lines: `limits`, `thesis-models`.
    pub fn name(self) -> &'static str {
        match self {
            Fixture::Limits => "limits",
            Fixture::ThesisModels => "thesis-models",
        }
    }

    /// The fixture called `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }

    /// Its problem.
    pub fn problem(self) -> Problem {
        match self {
            Fixture::Limits => limits_problem(),
            Fixture::ThesisModels => thesis_problem(),
        }
    }
}

/// IRB140 joint ranges (rad) the waypoints must respect: `(min, max)` per axis (ABB's
/// product specification: ±180°, −90…+110°, −230…+50°, ±200°, ±115°, ±400°).
pub const IRB140_JOINT_RANGES: [(f64, f64); DOF] = [
    (deg(-180.0), deg(180.0)),
    (deg(-90.0), deg(110.0)),
    (deg(-230.0), deg(50.0)),
    (deg(-200.0), deg(200.0)),
    (deg(-115.0), deg(115.0)),
    (deg(-400.0), deg(400.0)),
];

/// Degrees to radians.
const fn deg(x: f64) -> f64 {
    x * (std::f64::consts::PI / 180.0)
}

/// CPU time of the calling thread in ns: `clock_gettime(CLOCK_THREAD_CPUTIME_ID)` on Linux
/// (exact to the nanosecond, unlike `/proc/thread-self/schedstat`, which advances only at
/// scheduler events and reads 0 over short samples); a monotonic clock elsewhere.
pub fn thread_cpu_ns() -> u64 {
    #[cfg(target_os = "linux")]
    {
        #[repr(C)]
        struct Timespec {
            tv_sec: i64,
            tv_nsec: i64,
        }
        extern "C" {
            fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
        }
        const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
        let mut ts = Timespec { tv_sec: 0, tv_nsec: 0 };
        // SAFETY: `ts` is a valid, writable timespec; the call only writes it.
        if unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) } == 0 {
            return ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64;
        }
    }
    static START: std::sync::OnceLock<std::time::Instant> = std::sync::OnceLock::new();
    START.get_or_init(std::time::Instant::now).elapsed().as_nanos() as u64
}

/// A seeded random walk of `m` waypoints and [`WALK_DOF`] joints, steps uniform in
/// `[−0.5, 0.5]` rad per joint (splitmix64), as a spline (chord length, not-a-knot), with
/// joint velocity limits 2 rad/s and acceleration limits ±5 rad/s², rest to rest: the long
/// path of issue 15 (a new user's first try on a recorded or planned path).
pub fn random_walk_problem(m: usize, seed: u64) -> Problem {
    let mut x = seed;
    let mut uniform = || {
        x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = x;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut q = [0.0; WALK_DOF];
    let mut waypoints = Vec::with_capacity(m * WALK_DOF);
    for _ in 0..m {
        for qj in q.iter_mut() {
            *qj += uniform() - 0.5;
        }
        waypoints.extend_from_slice(&q);
    }
    let path = CubicSpline::through_waypoints(&waypoints, WALK_DOF, &SplineOptions::default()).expect("a walk fits");
    Problem::new(Arc::new(path))
        .with(VelocityLimits::new(vec![2.0; WALK_DOF]).expect("positive"))
        .with(AccelerationLimits::symmetric(vec![5.0; WALK_DOF]).expect("positive"))
}

/// Joints of [`random_walk_problem`].
pub const WALK_DOF: usize = 3;

/// The recorded lead-through path `examples/irb140_path.csv` (header `q1..q6`, rad) fitted
/// at 1 mrad as `examples/irb140.toml` does, with the thesis's joint models, rest to rest.
pub fn irb140_recording_problem() -> Problem {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/irb140_path.csv");
    let text = std::fs::read_to_string(file).expect("examples/irb140_path.csv is readable");
    let samples: Vec<f64> =
        text.lines().skip(1).flat_map(|l| l.split(',').map(|x| x.trim().parse::<f64>().expect("a number"))).collect();
    let fit = pvc_opt::path::FitOptions::with_tolerance(1e-3);
    let path = CubicSpline::fit_recording(&samples, DOF, &fit).expect("the recording fits").0;
    Problem::new(Arc::new(path)).with(JointModels::irb140())
}

#[cfg(test)]
mod tests {
    use super::*;
    use pvc_core::path::PathEval;
    use pvc_opt::solve::{solve, Backend, SolveSettings};

    #[test]
    fn waypoints_lie_inside_the_irb140_ranges() {
        for (i, w) in WAYPOINTS.iter().enumerate() {
            for (j, (&q, &(lo, hi))) in w.iter().zip(&IRB140_JOINT_RANGES).enumerate() {
                assert!(lo < q && q < hi, "waypoint {i} joint {j}: {q} outside [{lo}, {hi}]");
            }
        }
    }

    #[test]
    fn spline_passes_through_every_waypoint() {
        let spline = waypoint_spline();
        let (mut q, mut dq, mut ddq) = ([0.0; DOF], [0.0; DOF], [0.0; DOF]);
        for (i, &s) in spline.breaks().iter().enumerate() {
            spline.eval(s, &mut q, &mut dq, &mut ddq);
            for j in 0..DOF {
                assert!((q[j] - WAYPOINTS[i][j]).abs() < 1e-12, "waypoint {i} joint {j}");
            }
        }
    }

    #[test]
    fn both_limit_kinds_bind_in_the_limits_fixture() {
        // the fixture is meant to exercise both kinds: the sampled motion of the solution
        // reaches (within 2 %) some joint's velocity limit and some joint's acceleration limit
        let problem = limits_problem();
        let settings = SolveSettings { intervals: 200, backend: Backend::Socp, ..SolveSettings::default() };
        let sol = solve(&problem, &settings).unwrap();
        let traj = sol.trajectory(&problem, 1e-3).unwrap();
        let peak = |values: &[f64], limit: &[f64; DOF]| {
            values.chunks(DOF).flat_map(|row| row.iter().zip(limit).map(|(v, l)| v.abs() / l)).fold(0.0, f64::max)
        };
        let (vel, acc) = (peak(&traj.qd, &QD_MAX), peak(&traj.qdd, &QDD_MAX));
        assert!(vel > 0.98, "largest |q̇|/q̇max = {vel}");
        assert!(acc > 0.98, "largest |q̈|/q̈max = {acc}");
    }
}
