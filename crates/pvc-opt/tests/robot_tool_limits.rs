//! Tool limits on the welding-like path of the bundled IRB140 (a 0.4 m straight seam, torch
//! down): the tool-speed limit is active and holds between grid points, and the tool speed
//! and acceleration computed independently — pvc-core's Denavit–Hartenberg forward kinematics
//! of the time-domain trajectory, differentiated numerically — never exceed their limits by
//! more than 1e-3 relative.

use std::sync::Arc;

use pvc_core::kinematics::ForwardKinematics;
use pvc_opt::path::CubicSpline;
use pvc_opt::robot::{
    urdf_velocity_limits, RobotModel, ToolAccelerationLimit, ToolFrame, ToolSpeedLimit, TorqueLimits,
};
use pvc_opt::rows::Constraint;
use pvc_opt::{solve, Problem, Solution, SolveSettings};

const URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/robots/irb140.urdf");
const Q_START: [f64; 6] = [-0.4, 0.4, 0.3, 0.0, std::f64::consts::FRAC_PI_2 - 0.7, 0.0];
const DT: f64 = 0.002;

fn setup() -> (Arc<RobotModel>, Arc<CubicSpline>) {
    let model = Arc::new(RobotModel::from_urdf_file(URDF, &ToolFrame::link("tool0")).unwrap());
    let mut ws = model.workspace();
    model.set_configuration(&mut ws, &Q_START);
    let p = model.tool_position(&ws);
    let path = model.tool_line_path(&Q_START, [p.x, p.y + 0.4, p.z], 41).unwrap();
    (model, Arc::new(path))
}

fn problem(model: &Arc<RobotModel>, path: &Arc<CubicSpline>, extra: impl Constraint + 'static) -> Problem {
    Problem::new(path.clone())
        .with(TorqueLimits::from_urdf(model.clone()).unwrap())
        .with(urdf_velocity_limits(model).unwrap())
        .with(extra)
}

/// TCP positions (m) of the trajectory sampled every DT, by pvc-core's DH model.
fn dh_tcp(sol: &Solution, problem: &Problem) -> Vec<[f64; 3]> {
    let traj = sol.trajectory(problem, DT).unwrap();
    let dh = pvc_core::kinematics::Irb140::default();
    (0..traj.len()).map(|i| dh.tcp_position(traj.q_at(i).unwrap())).collect()
}

/// 250 intervals, refined where the dense check needs it (debug builds evaluate RNEA slowly).
fn settings() -> SolveSettings {
    SolveSettings { intervals: 250, ..Default::default() }
}

fn norm(v: [f64; 3]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

#[test]
fn tool_speed_limit_is_active_on_the_weld_and_holds_on_the_trajectory() {
    let (model, path) = setup();
    let v_max = 0.1;
    let problem = problem(&model, &path, ToolSpeedLimit::new(model.clone(), v_max).unwrap());
    let sol = solve(&problem, &settings()).unwrap();
    assert!(sol.check.dense_max <= 1e-3, "dense violation {}", sol.check.dense_max);
    // 0.4 m at 0.1 m/s: the limit is what sets T (4 s plus the short speed-up and stop)
    assert!(sol.traversal_time > 4.0 && sol.traversal_time < 4.05, "T = {}", sol.traversal_time);
    let p = dh_tcp(&sol, &problem);
    let speeds: Vec<f64> = p.windows(3).map(|w| norm([0, 1, 2].map(|i| (w[2][i] - w[0][i]) / (2.0 * DT)))).collect();
    let fastest = speeds.iter().copied().fold(0.0, f64::max);
    assert!(fastest <= v_max * (1.0 + 1e-3), "numerical TCP speed {fastest} m/s above {v_max}");
    let at_limit = speeds.iter().filter(|&&v| v >= v_max * (1.0 - 1e-3)).count();
    assert!(at_limit as f64 > 0.95 * speeds.len() as f64, "active at {at_limit} of {} samples", speeds.len());
    // what binds is named as the tool's row, not a joint's
    let label = sol.binding.iter().flatten().find(|l| l.kind == pvc_opt::rows::RowKind::ToolSpeed);
    assert_eq!(label.map(|l| l.to_string()).as_deref(), Some("tool speed"), "{:?}", sol.binding);
}

fn accelerations(p: &[[f64; 3]]) -> Vec<[f64; 3]> {
    p.windows(3).map(|w| [0, 1, 2].map(|i| (w[2][i] - 2.0 * w[1][i] + w[0][i]) / (DT * DT))).collect()
}

#[test]
fn tool_acceleration_per_axis_holds_on_the_trajectory() {
    let (model, path) = setup();
    let a_max = 0.5;
    let limit = ToolAccelerationLimit::per_axis(model.clone(), a_max).unwrap();
    let problem = problem(&model, &path, limit);
    let sol = solve(&problem, &settings()).unwrap();
    assert!(sol.check.dense_max <= 1e-3, "dense violation {}", sol.check.dense_max);
    // the last sample sits at T, closer than DT to the one before: differences skip it
    let p = dh_tcp(&sol, &problem);
    let acc = accelerations(&p[..p.len() - 1]);
    let worst = acc.iter().flat_map(|a| a.iter().map(|x| x.abs())).fold(0.0, f64::max);
    assert!(worst <= a_max * (1.0 + 1e-3), "numerical TCP acceleration {worst} m/s² above {a_max}");
    assert!(worst >= a_max * 0.99, "the limit is active: {worst}");
}

#[test]
fn tool_acceleration_norm_polytope_is_conservative_on_the_trajectory() {
    let (model, path) = setup();
    let a_max = 0.5;
    let problem = problem(&model, &path, ToolAccelerationLimit::norm(model.clone(), a_max).unwrap());
    let sol = solve(&problem, &settings()).unwrap();
    let p = dh_tcp(&sol, &problem);
    let worst = accelerations(&p[..p.len() - 1]).into_iter().map(norm).fold(0.0, f64::max);
    assert!(worst <= a_max * (1.0 + 1e-3), "numerical |TCP acceleration| {worst} m/s² above {a_max}");
    assert!(worst >= a_max * pvc_opt::robot::NORM_POLYTOPE_SCALE * 0.99, "the limit is active: {worst}");
}
