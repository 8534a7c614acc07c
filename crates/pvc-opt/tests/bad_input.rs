//! Bad input gives a typed error naming what and where (joint, `s`, grid index), never a
//! panic and never a result.

use std::sync::Arc;

use pvc_opt::models::{AccelerationLimits, JointModels, LinearDynamics, RigidBody, RigidBodyDynamics, VelocityLimits};
use pvc_opt::path::{FnPath, Line};
use pvc_opt::rows::{RowKind, RowLabel};
use pvc_opt::{solve, Backend, ModelError, Problem, SmoothingSettings, SolveError, SolveSettings, SolveStatus};

fn line(q1: &[f64]) -> Arc<Line> {
    Arc::new(Line::new(&vec![0.0; q1.len()], q1).unwrap())
}

fn settings(n: usize) -> SolveSettings {
    SolveSettings { intervals: n, backend: Backend::Socp, ..Default::default() }
}

fn two_axis() -> LinearDynamics {
    LinearDynamics::diagonal(&[1.0, 1.5], &[0.5, 0.3], vec![-1.0; 2], vec![1.0; 2]).unwrap()
}

#[test]
fn model_for_six_joints_on_a_two_joint_path_is_a_named_dimension_mismatch() {
    let p = Problem::new(line(&[4.0, 1.0])).with(JointModels::irb140());
    let e = solve(&p, &settings(10)).unwrap_err();
    assert_eq!(e, SolveError::DimensionMismatch { constraint: "joint models".into(), expected: 2, found: 6 });
    assert!(e.to_string().contains("joint models"), "{e}");
}

#[test]
fn lower_bound_not_below_upper_names_the_joint() {
    let e = JointModels::new(vec![1.0; 2], vec![0.02; 2], vec![-0.1, 0.2], vec![0.1, 0.1]).unwrap_err();
    assert_eq!(e, ModelError::BoundsOrder { joint: 1, lo: 0.2, hi: 0.1 });
    // the same built from public fields is caught when the problem is solved
    let m = JointModels { k: vec![1.0; 2], t: vec![0.02; 2], u_min: vec![-0.1, 0.2], u_max: vec![0.1, 0.1] };
    let e = solve(&Problem::new(line(&[1.0, 1.0])).with(m), &settings(10)).unwrap_err();
    assert!(matches!(e, SolveError::Model { source: ModelError::BoundsOrder { joint: 1, .. }, .. }), "{e:?}");
    let e = AccelerationLimits::new(vec![-1.0, 3.0], vec![1.0, 3.0]).unwrap_err();
    assert_eq!(e, ModelError::BoundsOrder { joint: 1, lo: 3.0, hi: 3.0 });
}

#[test]
fn non_positive_velocity_limit_names_the_joint() {
    assert_eq!(
        VelocityLimits::new(vec![1.0, 0.0]).unwrap_err(),
        ModelError::NotPositive { what: "qd_max", joint: 1, value: 0.0 }
    );
    let p = Problem::new(line(&[1.0, 1.0])).with(two_axis()).with(VelocityLimits { qd_max: vec![-2.0, 1.0] });
    let e = solve(&p, &settings(10)).unwrap_err();
    assert!(matches!(e, SolveError::Model { source: ModelError::NotPositive { joint: 0, .. }, .. }), "{e:?}");
    assert!(e.to_string().contains("qd_max of q1 must be positive"), "{e}");
}

#[test]
fn non_finite_inputs_are_rejected() {
    let e = JointModels::new(vec![1.0, f64::NAN], vec![0.02; 2], vec![-0.1; 2], vec![0.1; 2]).unwrap_err();
    assert!(matches!(e, ModelError::NonFinite { what: "K", joint: 1, .. }), "{e:?}");
    let p = Problem::new(line(&[1.0, 1.0])).with(two_axis()).boundary_speeds(f64::NAN, 0.0);
    assert!(matches!(solve(&p, &settings(10)).unwrap_err(), SolveError::BoundarySpeed { name: "sd_start", .. }));
    let p = Problem::new(line(&[1.0, 1.0])).with(two_axis()).boundary_speeds(0.0, -1.0);
    assert!(matches!(solve(&p, &settings(10)).unwrap_err(), SolveError::BoundarySpeed { name: "sd_end", .. }));
    // a user path that turns NaN beyond s = 0.5
    let bad = FnPath::new(
        1,
        (0.0, 1.0),
        |s, q| q[0] = s,
        |s, dq| dq[0] = if s > 0.5 { f64::NAN } else { 1.0 },
        |_, ddq| ddq[0] = 0.0,
    )
    .unwrap();
    let m = LinearDynamics::diagonal(&[1.0], &[0.0], vec![-1.0], vec![1.0]).unwrap();
    let e = solve(&Problem::new(Arc::new(bad)).with(m), &settings(10)).unwrap_err();
    assert_eq!(e, SolveError::PathNonFinite { s: 0.6 });
    let st = SolveSettings { solver_tolerance: f64::NAN, ..settings(10) };
    assert!(matches!(
        solve(&Problem::new(line(&[1.0, 1.0])).with(two_axis()), &st).unwrap_err(),
        SolveError::InvalidSettings { name: "solver_tolerance", .. }
    ));
    // a relative accuracy of 100 % or more would accept any sweep answer as solved
    for tol in [1.0, 0.0, f64::INFINITY] {
        let st = SolveSettings { scp_tolerance: tol, ..settings(10) };
        let e = solve(&Problem::new(line(&[1.0, 1.0])).with(two_axis()), &st).unwrap_err();
        assert!(matches!(e, SolveError::InvalidSettings { name: "scp_tolerance", .. }), "{tol}: {e:?}");
        assert!(e.to_string().contains("(0, 1)"), "{e}");
    }
}

#[test]
fn fewer_than_one_interval_is_an_invalid_setting() {
    let p = Problem::new(line(&[1.0, 1.0])).with(two_axis());
    assert!(matches!(solve(&p, &settings(0)).unwrap_err(), SolveError::InvalidSettings { name: "intervals", .. }));
    // one interval from rest to rest never moves
    assert!(matches!(solve(&p, &settings(1)).unwrap_err(), SolveError::InvalidSettings { name: "intervals", .. }));
}

/// Two unit masses; gravity on joint 1 grows with joint 0: `g_1 = 3 q_0`.
struct Leaning;

impl RigidBodyDynamics for Leaning {
    fn dof(&self) -> usize {
        2
    }
    fn mass_matrix(&self, _q: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[1.0, 0.0, 0.0, 1.0]);
    }
    fn coriolis_times_velocity(&self, _q: &[f64], _qd: &[f64], out: &mut [f64]) {
        out.fill(0.0);
    }
    fn gravity(&self, q: &[f64], out: &mut [f64]) {
        out[0] = 0.0;
        out[1] = 3.0 * q[0];
    }
}

#[test]
fn gravity_beyond_the_torque_bound_is_located_at_s_and_joint() {
    // joint 1 does not move along the path, so its torque is g_1 = 3 s: beyond 1 for s > 1/3
    let body = RigidBody::new(Leaning, vec![-1.0; 2], vec![1.0; 2]).unwrap();
    let p = Problem::new(line(&[1.0, 0.0])).with(body);
    match solve(&p, &settings(100)).unwrap_err() {
        SolveError::Infeasible { s, index, label, reason } => {
            assert_eq!(index, 34);
            assert!((s - 0.34).abs() < 1e-12);
            assert_eq!(label, Some(RowLabel { kind: RowKind::Input, joint: 1 }));
            assert!(reason.contains("gravity"), "{reason}");
        }
        e => panic!("{e:?}"),
    }
}

#[test]
fn boundary_speed_above_the_velocity_limit_is_located() {
    // f' = [1, 2] and |q̇| ≤ 1: ṡ ≤ 1/2 everywhere, the start asks for ṡ = 1
    let p =
        Problem::new(line(&[1.0, 2.0])).with(VelocityLimits::new(vec![1.0, 1.0]).unwrap()).boundary_speeds(1.0, 0.0);
    match solve(&p, &settings(10)).unwrap_err() {
        SolveError::Infeasible { s, index, label, .. } => {
            assert_eq!((s, index), (0.0, 0));
            assert_eq!(label, Some(RowLabel { kind: RowKind::Velocity, joint: 1 }));
        }
        e => panic!("{e:?}"),
    }
}

#[test]
fn start_too_fast_to_brake_within_the_path_is_infeasible_with_the_row() {
    // |q̈| ≤ 0.01 on a unit line: from ṡ = 0.4 braking needs 0.4²/(2·0.01) = 8 > 1 of path
    let p =
        Problem::new(line(&[1.0])).with(AccelerationLimits::symmetric(vec![0.01]).unwrap()).boundary_speeds(0.4, 0.0);
    match solve(&p, &settings(50)).unwrap_err() {
        SolveError::Infeasible { label, reason, .. } => {
            assert_eq!(label, Some(RowLabel { kind: RowKind::Acceleration, joint: 0 }));
            assert!(reason.contains("interval"), "{reason}");
        }
        e => panic!("{e:?}"),
    }
}

#[test]
fn nothing_limiting_the_speed_is_unbounded() {
    let p = Problem::new(line(&[1.0, 1.0]));
    assert!(matches!(solve(&p, &settings(10)).unwrap_err(), SolveError::Unbounded { .. }));
}

#[test]
fn solver_stopped_on_iterations_returns_its_status_not_a_result() {
    let p = Problem::new(line(&[4.0, 1.0])).with(two_axis());
    let st = SolveSettings { max_clarabel_iterations: 2, ..settings(50) };
    match solve(&p, &st).unwrap_err() {
        SolveError::Solver { status, stage, scp_iteration, .. } => {
            assert_eq!(status, SolveStatus::MaxIterations);
            assert_eq!((stage, scp_iteration), ("time-optimal", 1));
        }
        e => panic!("{e:?}"),
    }
}

#[test]
fn reachability_backend_takes_velocity_linear_terms_and_auto_follows_its_certificate() {
    // the sweep solves rows with d·√b (tests/reach_sqrt.rs compares it with SCP); Auto
    // returns its answer where the gap it proves is within the accepted gap, SCP's otherwise
    let p = Problem::new(line(&[4.0, 1.0])).with(two_axis());
    let own = solve(&p, &SolveSettings { backend: Backend::Reachability, ..settings(20) }).unwrap();
    assert_eq!(own.backend, pvc_opt::BackendUsed::Reachability);
    let accepted = settings(20).accepted_gap(true);
    let proven = own.optimality.gap_bound.is_some_and(|g| g <= accepted * own.traversal_time);
    let auto = solve(&p, &SolveSettings { backend: Backend::Auto, ..settings(20) }).unwrap();
    let expected = if proven { pvc_opt::BackendUsed::Reachability } else { pvc_opt::BackendUsed::Scp };
    assert_eq!(auto.backend, expected);
    assert_eq!(auto.iterations.reach_fallback, !proven);
}

#[test]
fn a_setting_outside_its_rule_is_refused_with_the_rules_words() {
    use pvc_opt::solve::rules;
    let p = Problem::new(line(&[1.0, 1.0])).with(two_axis());
    let refused = |st: SolveSettings| solve(&p, &st).unwrap_err().to_string();
    // a Clarabel tolerance of 1 or more is no tolerance (before: only finite and > 0)
    let e = refused(SolveSettings { solver_tolerance: 5.0, ..settings(10) });
    assert_eq!(e, format!("invalid setting solver_tolerance: is 5.0; must be {}", rules::SOLVER_TOLERANCE.range()));
    assert_eq!(rules::SOLVER_TOLERANCE.range(), "in (0, 1)");
    let smoothing = Some(SmoothingSettings { epsilon: 2.0, ..Default::default() });
    let e = refused(SolveSettings { smoothing, ..settings(10) });
    assert_eq!(e, "invalid setting smoothing.epsilon: is 2.0; must be in (0, 1] (at most T = 2·T*)");
    let e = refused(SolveSettings { dense_factor: rules::MAX_DENSE_FACTOR + 1, ..settings(10) });
    assert_eq!(e, "invalid setting dense_factor: is 10001; the limit is 10000");
    let e = refused(SolveSettings { max_clarabel_iterations: 0, ..settings(10) });
    assert_eq!(e, "invalid setting max_clarabel_iterations: is 0; must be at least 1");
}
