//! Time-domain trajectories (`pvc_opt::trajectory`): the time law against closed forms, the
//! sampled joint values against finite differences and the chain rule, bad input as errors.

use pvc_core::path::PathEval;
use pvc_opt::rows::{Constraint, PathPoint, Row, RowKind, RowLabel};
use pvc_opt::trajectory::{sample_profile, sample_times, TimeLaw, TrajectoryError, MAX_SAMPLES};

/// `f_j(s) = A_j sin(w_j s) + c_j s` on `[0, 1]`: smooth, with closed-form derivatives.
struct SinePath {
    amp: Vec<f64>,
    freq: Vec<f64>,
    slope: Vec<f64>,
}

impl SinePath {
    fn two_axis() -> Self {
        Self { amp: vec![0.3, -0.2], freq: vec![3.0, 5.0], slope: vec![1.0, 0.5] }
    }
}

impl PathEval for SinePath {
    fn dof(&self) -> usize {
        self.amp.len()
    }
    fn s_range(&self) -> (f64, f64) {
        (0.0, 1.0)
    }
    fn eval(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        let s = s.clamp(0.0, 1.0);
        for j in 0..self.dof() {
            let (a, w, c) = (self.amp[j], self.freq[j], self.slope[j]);
            q[j] = a * (w * s).sin() + c * s;
            dq[j] = a * w * (w * s).cos() + c;
            ddq[j] = -a * w * w * (w * s).sin();
        }
    }
}

/// Linear dynamics `τ = M q̈ + D q̇` (diagonal) as input rows: `m = M f'`, `c = M f''`,
/// `d = D f'` (thesis eq. 2.14–2.15).
struct DiagonalDynamics {
    mass: Vec<f64>,
    damping: Vec<f64>,
}

impl Constraint for DiagonalDynamics {
    fn num_rows(&self) -> usize {
        self.mass.len()
    }
    fn rows(&self, p: &PathPoint<'_>, out: &mut Vec<Row>) {
        for j in 0..self.mass.len() {
            out.push(Row {
                m: self.mass[j] * p.dq[j],
                c: self.mass[j] * p.ddq[j],
                d: self.damping[j] * p.dq[j],
                g: 0.0,
                lo: -1.0,
                hi: 1.0,
                label: RowLabel { kind: RowKind::Input, joint: j },
            });
        }
    }
}

fn uniform_grid(n: usize) -> Vec<f64> {
    (0..=n).map(|k| k as f64 / n as f64).collect()
}

/// A rest-to-rest profile `b(s) = 4 s (1 − s)` sampled on the grid (linear between nodes).
fn parabola_profile(n: usize) -> (Vec<f64>, Vec<f64>) {
    let s = uniform_grid(n);
    let b = s.iter().map(|&x| 4.0 * x * (1.0 - x)).collect();
    (s, b)
}

#[test]
fn constant_acceleration_from_rest_reproduces_the_closed_form() {
    // one interval, b: 0 → 4 over Δs = 1, so a = 2, s(t) = t², ṡ = 2t, T = 1
    let law = TimeLaw::new(&[0.0, 1.0], &[0.0, 4.0]).unwrap();
    assert!((law.traversal_time() - 1.0).abs() < 1e-15);
    assert!((law.interval_accelerations()[0] - 2.0).abs() < 1e-15);
    for i in 0..=20 {
        let t = i as f64 / 20.0;
        let st = law.at(t, 0);
        assert!((st.s - t * t).abs() < 1e-14, "s({t}) = {}", st.s);
        assert!((st.sd - 2.0 * t).abs() < 1e-14);
        assert_eq!(st.sdd, 2.0);
    }
}

#[test]
fn decelerating_interval_to_rest_reproduces_the_closed_form() {
    // b: 9 → 0 over Δs = 1.5: a = −3, ṡ = 3 − 3t, s = 3t − 1.5t², T = 1
    let law = TimeLaw::new(&[0.5, 2.0], &[9.0, 0.0]).unwrap();
    assert!((law.traversal_time() - 1.0).abs() < 1e-15);
    for i in 0..=10 {
        let t = i as f64 / 10.0;
        let st = law.at(t, 0);
        assert!((st.s - (0.5 + 3.0 * t - 1.5 * t * t)).abs() < 1e-14);
        assert!((st.sd - (3.0 - 3.0 * t)).abs() < 1e-14);
    }
}

#[test]
fn constant_speed_intervals_move_linearly_in_time() {
    // a_k = 0 exactly: no division by a anywhere
    let s = [0.0, 0.2, 0.7, 1.0];
    let law = TimeLaw::new(&s, &[0.25; 4]).unwrap();
    assert!((law.traversal_time() - 2.0).abs() < 1e-14);
    for i in 0..=40 {
        let t = i as f64 * 0.05;
        let st = law.at(t, 0);
        assert!((st.s - 0.5 * t).abs() < 1e-14);
        assert!((st.sd - 0.5).abs() < 1e-15);
        assert_eq!(st.sdd, 0.0);
    }
}

#[test]
fn node_times_are_the_sum_of_interval_durations_and_hit_the_nodes() {
    let (s, b) = parabola_profile(50);
    let law = TimeLaw::new(&s, &b).unwrap();
    let mut t = 0.0;
    for k in 0..50 {
        assert!((law.node_times()[k] - t).abs() < 1e-12);
        let st = law.at(t, 0);
        assert!((st.s - s[k]).abs() < 1e-12, "node {k}");
        assert!((st.sd - b[k].sqrt()).abs() < 1e-9, "node {k}");
        t += 2.0 * (s[k + 1] - s[k]) / (b[k].sqrt() + b[k + 1].sqrt());
    }
    assert!((law.traversal_time() - t).abs() < 1e-12);
}

#[test]
fn last_sample_is_the_traversal_time_and_the_rest_are_uniform() {
    let (s, b) = parabola_profile(40);
    let path = SinePath::two_axis();
    let traj = sample_profile(&path, &[], &s, &b, 0.01).unwrap();
    let t_end = TimeLaw::new(&s, &b).unwrap().traversal_time();
    let n = traj.len();
    assert_eq!(traj.t[n - 1], t_end);
    assert_eq!(traj.traversal_time, t_end);
    assert!(t_end - traj.t[n - 2] <= 0.01 && t_end - traj.t[n - 2] > 0.0);
    for i in 0..n - 1 {
        assert!((traj.t[i] - i as f64 * 0.01).abs() < 1e-12);
    }
    assert_eq!(traj.s[n - 1], 1.0);
    assert_eq!(traj.sd[n - 1], 0.0);
}

#[test]
fn sample_times_end_on_t_when_t_is_a_multiple_of_dt() {
    let t = sample_times(1.0, 0.25).unwrap();
    assert_eq!(t, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
    let t = sample_times(0.1, 1.0).unwrap();
    assert_eq!(t, vec![0.0, 0.1]);
}

#[test]
fn path_parameter_is_monotone_and_stays_on_the_grid_range() {
    let (s, b) = parabola_profile(200);
    let traj = sample_profile(&SinePath::two_axis(), &[], &s, &b, 0.003).unwrap();
    assert_eq!(traj.s[0], 0.0);
    for w in traj.s.windows(2) {
        assert!(w[1] >= w[0]);
    }
    assert!(traj.s.iter().all(|&x| (0.0..=1.0).contains(&x)));
    assert!(traj.sd.iter().all(|&x| x >= 0.0));
}

#[test]
fn joint_velocity_matches_finite_differences_of_position() {
    // central differences of q over 2dt against q̇ = f'(s) ṡ: error O(dt²) away from nodes,
    // where s̈ jumps; with dt = 1e-4 and 20 intervals the bound 1e-5 rad/s is generous
    let (s, b) = parabola_profile(20);
    let dt = 1e-4;
    let traj = sample_profile(&SinePath::two_axis(), &[], &s, &b, dt).unwrap();
    let dof = traj.dof;
    let mut checked = 0;
    for i in 1..traj.len() - 2 {
        for j in 0..dof {
            let fd = (traj.q[(i + 1) * dof + j] - traj.q[(i - 1) * dof + j]) / (2.0 * dt);
            assert!(
                (fd - traj.qd[i * dof + j]).abs() < 1e-5,
                "sample {i} joint {j}: fd {fd} vs {}",
                traj.qd[i * dof + j]
            );
            checked += 1;
        }
    }
    assert!(checked > 1000);
}

#[test]
fn joint_acceleration_matches_finite_differences_of_velocity_inside_intervals() {
    let (s, b) = parabola_profile(20);
    let dt = 1e-4;
    let law = TimeLaw::new(&s, &b).unwrap();
    let traj = sample_profile(&SinePath::two_axis(), &[], &s, &b, dt).unwrap();
    let nodes = law.node_times();
    let near_node = |t: f64| nodes.iter().any(|&tk| (t - tk).abs() < 2.0 * dt);
    let dof = traj.dof;
    for i in 1..traj.len() - 2 {
        if near_node(traj.t[i]) {
            continue;
        }
        for j in 0..dof {
            let fd = (traj.qd[(i + 1) * dof + j] - traj.qd[(i - 1) * dof + j]) / (2.0 * dt);
            assert!((fd - traj.qdd[i * dof + j]).abs() < 1e-4, "sample {i} joint {j}");
        }
    }
}

#[test]
fn inputs_are_the_dynamics_evaluated_on_the_sampled_motion() {
    // τ from the rows (m a + c b + d √b) against M q̈ + D q̇ from the sampled q̇, q̈
    let model = DiagonalDynamics { mass: vec![1.0, 1.5], damping: vec![0.5, 0.3] };
    let (s, b) = parabola_profile(30);
    let traj = sample_profile(&SinePath::two_axis(), &[&model], &s, &b, 0.01).unwrap();
    assert_eq!(traj.inputs, 2);
    assert_eq!(traj.input_joints, vec![0, 1]);
    assert_eq!(traj.tau.len(), traj.len() * 2);
    for i in 0..traj.len() {
        for j in 0..2 {
            let expected = model.mass[j] * traj.qdd[i * 2 + j] + model.damping[j] * traj.qd[i * 2 + j];
            assert!((traj.tau[i * 2 + j] - expected).abs() < 1e-12, "sample {i} joint {j}");
        }
    }
}

#[test]
fn no_input_rows_give_an_empty_input_table() {
    let (s, b) = parabola_profile(10);
    let traj = sample_profile(&SinePath::two_axis(), &[], &s, &b, 0.05).unwrap();
    assert_eq!(traj.inputs, 0);
    assert!(traj.tau.is_empty());
    assert_eq!(traj.tau_at(0), Some(&[][..]));
}

#[test]
fn bad_sample_times_are_errors() {
    let (s, b) = parabola_profile(10);
    let path = SinePath::two_axis();
    for dt in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let err = sample_profile(&path, &[], &s, &b, dt).unwrap_err();
        assert!(matches!(err, TrajectoryError::InvalidSampleTime { .. }), "dt = {dt}: {err:?}");
    }
    let err = sample_profile(&path, &[], &s, &b, 1e-12).unwrap_err();
    assert!(matches!(err, TrajectoryError::TooManySamples { max: MAX_SAMPLES, .. }), "{err:?}");
}

#[test]
fn bad_profiles_are_errors_naming_the_index() {
    assert_eq!(TimeLaw::new(&[0.0], &[1.0]).unwrap_err(), TrajectoryError::TooShort { got: 1 });
    assert_eq!(TimeLaw::new(&[0.0, 1.0], &[1.0]).unwrap_err(), TrajectoryError::LengthMismatch { grid: 2, b: 1 });
    assert_eq!(
        TimeLaw::new(&[0.0, 0.5, 0.5], &[0.0, 1.0, 0.0]).unwrap_err(),
        TrajectoryError::NotIncreasing { index: 2, s: 0.5 }
    );
    assert_eq!(
        TimeLaw::new(&[0.0, 0.5, 1.0], &[0.0, f64::NAN, 0.0]).unwrap_err(),
        TrajectoryError::NonFinite { what: "b", index: 1 }
    );
    assert!(matches!(
        TimeLaw::new(&[0.0, 0.5, 1.0], &[0.0, -0.1, 0.0]).unwrap_err(),
        TrajectoryError::NegativeSpeed { index: 1, .. }
    ));
    assert_eq!(
        TimeLaw::new(&[0.0, 0.5, 1.0, 1.5], &[1.0, 0.0, 0.0, 1.0]).unwrap_err(),
        TrajectoryError::Stall { interval: 1, s0: 0.5, s1: 1.0 }
    );
}

#[test]
fn round_off_negative_speeds_read_as_rest() {
    let law = TimeLaw::new(&[0.0, 1.0], &[-1e-15, 4.0]).unwrap();
    assert!((law.traversal_time() - 1.0).abs() < 1e-12);
}

// --- from a solved problem -------------------------------------------------------------

mod solved {
    use std::sync::Arc;

    use pvc_opt::models::{AccelerationLimits, LinearDynamics, VelocityLimits};
    use pvc_opt::path::{CubicSpline, Line, SplineOptions};
    use pvc_opt::problem::Problem;
    use pvc_opt::solve::{solve, Backend, SolveSettings};
    use pvc_opt::trajectory::{sample, TimeLaw, TrajectoryError};

    fn settings(intervals: usize) -> SolveSettings {
        SolveSettings { intervals, backend: Backend::Socp, ..SolveSettings::default() }
    }

    /// The thesis's example (eq. 2.8–2.11): `M = diag(1, 1.5)`, `D = diag(0.5, 0.3)`,
    /// `|τ| ≤ 1`, `f(s) = [4, 1] s`, rest to rest.
    fn thesis_example() -> Problem {
        let line = Line::new(&[0.0, 0.0], &[4.0, 1.0]).unwrap();
        let model = LinearDynamics::diagonal(&[1.0, 1.5], &[0.5, 0.3], vec![-1.0; 2], vec![1.0; 2]).unwrap();
        Problem::new(Arc::new(line)).with(model)
    }

    #[test]
    fn inputs_stay_within_bounds_between_nodes_on_a_line() {
        // on a line f'' = 0, so τ = m a_k + d ṡ(t): linear in t on each interval, hence
        // bounded by its values at the two ends, which the solver bounded (both-ends rows)
        let problem = thesis_example();
        let sol = solve(&problem, &settings(100)).unwrap();
        let traj = sample(&sol, &problem, 1e-3).unwrap();
        assert_eq!(traj.inputs, 2);
        let worst = traj.tau.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
        assert!(worst <= 1.0 + 1e-6, "largest |τ| at the samples: {worst}");
        // τ1 is on its bound along the path (thesis Fig. 2.3), up to the discretisation: with
        // a_k constant, τ1 = m a_k + d1 ṡ(t) reaches the bound at one end of interval k and
        // departs from it by at most d1 |ṡ_{k+1} − ṡ_k| (d1 = D11 f'_1 = 0.5 · 4)
        let law = TimeLaw::new(&sol.s, &sol.b).unwrap();
        let (mut hint, mut off) = (0, 0);
        for i in 0..traj.len() {
            let st = law.at(traj.t[i], hint);
            hint = st.interval;
            let k = st.interval;
            let slack = 2.0 * (sol.v1[k + 1] - sol.v1[k]).abs() + 1e-6;
            if traj.tau[i * 2].abs() < 1.0 - slack {
                off += 1;
            }
        }
        // the only exception: the few intervals around the switch from +1 to −1
        assert!(off as f64 <= 0.01 * traj.len() as f64, "{off} of {} samples off the bound", traj.len());
    }

    #[test]
    fn last_sample_is_the_solutions_traversal_time() {
        let problem = thesis_example();
        let sol = solve(&problem, &settings(50)).unwrap();
        let traj = sol.trajectory(&problem, 0.004).unwrap();
        let t_last = traj.t[traj.len() - 1];
        assert!((t_last - sol.traversal_time).abs() <= 1e-9 * sol.traversal_time, "{t_last} vs {}", sol.traversal_time);
        assert!(sol.traversal_time - traj.t[traj.len() - 2] <= 0.004);
        assert_eq!(traj.q_at(traj.len() - 1).unwrap(), &[4.0, 1.0]);
        assert_eq!(traj.qd_at(traj.len() - 1).unwrap(), &[0.0, 0.0]);
    }

    #[test]
    fn sampled_joint_speeds_respect_the_velocity_limits() {
        let waypoints = [0.0, 0.0, 0.0, 0.6, -0.4, 0.3, 1.0, 0.2, -0.5, 1.4, 0.9, 0.2];
        let spline = CubicSpline::through_waypoints(&waypoints, 3, &SplineOptions::default()).unwrap();
        let qd_max = vec![1.0, 0.8, 1.2];
        let problem = Problem::new(Arc::new(spline))
            .with(VelocityLimits { qd_max: qd_max.clone() })
            .with(AccelerationLimits::symmetric(vec![4.0, 4.0, 6.0]).unwrap());
        let sol = solve(&problem, &settings(100)).unwrap();
        let traj = sample(&sol, &problem, 1e-3).unwrap();
        let mut worst = 0.0_f64;
        for i in 0..traj.len() {
            for (j, &v) in traj.qd_at(i).unwrap().iter().enumerate() {
                worst = worst.max(v.abs() / qd_max[j] - 1.0);
            }
        }
        // b is capped by the smallest bmax sampled over each interval (rows.rs); between those
        // samples bmax can dip by O(Δs²): far below 1e-4 of the limit at N = 100
        assert!(worst <= 1e-4, "largest relative overspeed at the samples: {worst:e}");
        // and the limits do bind somewhere (the test would be vacuous otherwise)
        assert!(worst > -1e-3, "no joint reaches its limit: {worst}");
    }

    #[test]
    fn a_problem_of_another_dof_is_an_error() {
        let problem = thesis_example();
        let sol = solve(&problem, &settings(20)).unwrap();
        let other = Problem::new(Arc::new(Line::new(&[0.0; 3], &[1.0; 3]).unwrap()));
        assert_eq!(sample(&sol, &other, 0.01).unwrap_err(), TrajectoryError::DofMismatch { path: 3, expected: 2 });
    }
}
