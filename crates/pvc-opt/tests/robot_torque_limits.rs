//! Time-optimal motion of URDF robots under torque limits by inverse dynamics: both backends
//! agree, the exact rows hold between grid points, gravity beyond an effort limit is located,
//! and the URDF's friction is planned with (viscous exactly by SCP, Coulomb in `g`).

use std::sync::Arc;

use pvc_opt::path::CubicSpline;
use pvc_opt::robot::{urdf_velocity_limits, RobotModel, ToolFrame, TorqueLimits};
use pvc_opt::rows::RowKind;
use pvc_opt::{solve, Backend, BackendUsed, Problem, SolveError, SolveSettings};

const ROBOTS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/robots");

fn irb140() -> Arc<RobotModel> {
    Arc::new(RobotModel::from_urdf_file(format!("{ROBOTS}/irb140.urdf"), &ToolFrame::link("tool0")).unwrap())
}

fn planar(text: &str) -> Arc<RobotModel> {
    Arc::new(RobotModel::from_urdf_str(text, &ToolFrame::link("tool")).unwrap())
}

fn planar_text() -> String {
    std::fs::read_to_string(format!("{ROBOTS}/planar_2r.urdf")).unwrap()
}

fn spline(waypoints: &[f64], dof: usize) -> Arc<CubicSpline> {
    Arc::new(CubicSpline::through_waypoints(waypoints, dof, &Default::default()).unwrap())
}

/// A large joint-space motion of the IRB140 (rad).
fn irb140_path() -> Arc<CubicSpline> {
    spline(&[-1.0, -0.2, 0.1, 0.0, 0.5, 0.0, 0.0, 0.6, -0.4, 0.8, -0.3, 1.0, 1.0, 0.9, -0.9, 1.5, 0.4, 2.0], 6)
}

/// A swing of the planar arm through the horizontal (rad).
fn planar_path() -> Arc<CubicSpline> {
    spline(&[-1.2, 0.8, 0.0, -0.3, 1.3, 0.9], 2)
}

fn fixed_grid(n: usize, backend: Backend) -> SolveSettings {
    SolveSettings { intervals: n, backend, refinement: None, ..Default::default() }
}

/// Largest |τ_i| / τmax_i over the nodes.
fn torque_use(sol: &pvc_opt::Solution, tau_max: &[f64]) -> f64 {
    let k = sol.tau_joints.len();
    sol.tau
        .chunks(k)
        .flat_map(|row| row.iter().zip(&sol.tau_joints).map(|(t, &j)| t.abs() / tau_max[j]))
        .fold(0.0, f64::max)
}

#[test]
fn irb140_torque_limited_time_agrees_between_backends() {
    let model = irb140();
    let torque = TorqueLimits::from_urdf(model.clone()).unwrap();
    let tau_max = torque.tau_max().to_vec();
    let problem = Problem::new(irb140_path()).with(torque).with(urdf_velocity_limits(&model).unwrap());
    let socp = solve(&problem, &fixed_grid(200, Backend::Socp)).unwrap();
    let reach = solve(&problem, &fixed_grid(200, Backend::Reachability)).unwrap();
    assert_eq!((socp.backend, reach.backend), (BackendUsed::Socp, BackendUsed::Reachability));
    let (ts, tr) = (socp.traversal_time, reach.traversal_time);
    assert!((ts - tr).abs() <= 1e-5 * tr, "SOCP {ts} s, reachability {tr} s");
    // the torque limits, not only the joint speeds, shape the profile
    assert!(torque_use(&reach, &tau_max) > 0.999, "torque use {}", torque_use(&reach, &tau_max));
}

#[test]
fn irb140_torque_limits_hold_between_grid_points() {
    let model = irb140();
    let problem = Problem::new(irb140_path())
        .with(TorqueLimits::from_urdf(model.clone()).unwrap())
        .with(urdf_velocity_limits(&model).unwrap());
    let sol = solve(&problem, &SolveSettings { intervals: 300, ..Default::default() }).unwrap();
    assert!(sol.check.dense_max <= 1e-3, "dense violation {}", sol.check.dense_max);
    assert!(sol.check.collocation_max <= 1e-6);
}

#[test]
fn gravity_beyond_the_effort_limit_is_located_at_the_joint() {
    // joint 1 holds 29.4 N·m of gravity with the arm horizontal; allow 20
    let text = planar_text().replace(r#"effort="40""#, r#"effort="20""#);
    let model = planar(&text);
    let path = planar_path();
    let problem = Problem::new(path.clone()).with(TorqueLimits::from_urdf(model.clone()).unwrap());
    match solve(&problem, &fixed_grid(200, Backend::Auto)) {
        Err(SolveError::Infeasible { s, label: Some(label), .. }) => {
            assert_eq!((label.kind, label.joint), (RowKind::Input, 0));
            // the gravity torque of joint 1 at the reported s exceeds its 20 N·m
            let (mut q, mut dq, mut ddq) = (vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]);
            pvc_core::path::PathEval::eval(&*path, s, &mut q, &mut dq, &mut ddq);
            let mut ws = model.workspace();
            model.set_configuration(&mut ws, &q);
            let mut g = [0.0; 2];
            model.rnea(&mut ws, &[0.0; 2], &[0.0; 2], true, &mut g);
            assert!(g[0].abs() > 20.0, "gravity torque {} N·m at s = {s}", g[0]);
        }
        other => panic!("expected a located infeasibility, got {other:?}"),
    }
}

fn with_dynamics(damping: f64, friction: f64) -> String {
    planar_text().replace(
        r#"<dynamics damping="0" friction="0"/>"#,
        &format!(r#"<dynamics damping="{damping}" friction="{friction}"/>"#),
    )
}

#[test]
fn viscous_friction_is_planned_by_scp_and_holds_between_grid_points() {
    let problem = |text: &str| Problem::new(planar_path()).with(TorqueLimits::from_urdf(planar(text)).unwrap());
    // SCP asked for explicitly: Auto may take the reachability sweep here (tests/reach_sqrt.rs)
    let settings = SolveSettings { intervals: 200, backend: Backend::Socp, ..Default::default() };
    let smooth = solve(&problem(&planar_text()), &settings).unwrap();
    let rough = solve(&problem(&with_dynamics(2.0, 0.0)), &settings).unwrap();
    assert_eq!(rough.backend, BackendUsed::Scp);
    assert!(rough.iterations.scp_converged && rough.iterations.scp > 1, "{:?}", rough.iterations);
    assert!(rough.check.dense_max <= 1e-3, "dense violation {}", rough.check.dense_max);
    assert!(
        rough.traversal_time > smooth.traversal_time * 1.001,
        "{} vs {}",
        rough.traversal_time,
        smooth.traversal_time
    );
}

#[test]
fn zero_friction_equals_the_frictionless_urdf_and_coulomb_friction_slows_down() {
    let problem = |text: &str| Problem::new(planar_path()).with(TorqueLimits::from_urdf(planar(text)).unwrap());
    let settings = fixed_grid(200, Backend::Auto);
    let without = planar_text().replace(r#"<dynamics damping="0" friction="0"/>"#, "");
    let t_none = solve(&problem(&without), &settings).unwrap().traversal_time;
    let t_zero = solve(&problem(&with_dynamics(0.0, 0.0)), &settings).unwrap().traversal_time;
    assert_eq!(t_none, t_zero);
    let coulomb = solve(&problem(&with_dynamics(0.0, 3.0)), &settings).unwrap();
    assert_eq!(coulomb.backend, BackendUsed::Reachability, "Coulomb friction lives in g: no SCP needed");
    assert!(coulomb.traversal_time > t_zero * 1.001, "{} vs {t_zero}", coulomb.traversal_time);
}

#[test]
fn a_path_leaving_the_urdf_joint_range_is_located() {
    use pvc_opt::robot::JointRanges;
    // joint 2 runs from 0 to 3.5 rad, past its <limit upper> (3.14159 rad) at s ≈ 0.898
    let model = planar(&planar_text());
    let path = Arc::new(pvc_opt::path::Line::new(&[0.0, 0.0], &[0.5, 3.5]).unwrap());
    let upper = model.joints[1].limits.upper;
    let problem = Problem::new(path)
        .with(TorqueLimits::from_urdf(model.clone()).unwrap())
        .with(JointRanges::from_urdf(model).unwrap());
    match solve(&problem, &fixed_grid(100, Backend::Auto)) {
        Err(SolveError::Infeasible { s, label: Some(label), .. }) => {
            assert_eq!((label.kind, label.joint), (RowKind::Position, 1));
            assert_eq!(label.to_string(), "q2 position");
            assert!(3.5 * s > upper && 3.5 * (s - 0.01) <= upper, "first grid point past the limit, s = {s}");
        }
        other => panic!("expected a located infeasibility, got {other:?}"),
    }
}
