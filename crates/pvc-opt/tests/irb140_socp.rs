//! A 6-axis IRB140-like path (C2 spline through 8 waypoints): the thesis's joint models with
//! SCP, and joint velocity + acceleration limits with one SOCP; the exact rows are checked
//! independently here at every collocation point.

use std::sync::Arc;

use pvc_core::path::PathEval;
use pvc_opt::models::{AccelerationLimits, JointModels, VelocityLimits, IRB140_MAX_JOINT_SPEED};
use pvc_opt::path::{CubicSpline, SplineOptions};
use pvc_opt::{solve, Backend, BackendUsed, Problem, SolveSettings, SolveStatus};

/// Eight joint configurations (rad) of a plausible pick-and-place motion.
const WAYPOINTS: [[f64; 6]; 8] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.3, 0.2, -0.1, 0.4, 0.3, -0.5],
    [0.7, 0.45, -0.3, 0.2, 0.6, -0.2],
    [1.0, 0.3, -0.5, -0.3, 0.9, 0.4],
    [0.8, 0.1, -0.2, -0.6, 0.5, 0.9],
    [0.4, -0.1, 0.1, -0.2, 0.1, 0.6],
    [0.1, 0.05, 0.3, 0.3, -0.2, 0.1],
    [-0.2, 0.2, 0.1, 0.5, -0.4, -0.3],
];

fn spline() -> Arc<CubicSpline> {
    let flat: Vec<f64> = WAYPOINTS.iter().flatten().copied().collect();
    Arc::new(CubicSpline::through_waypoints(&flat, 6, &SplineOptions::default()).unwrap())
}

fn socp(n: usize) -> SolveSettings {
    SolveSettings { intervals: n, backend: Backend::Socp, ..Default::default() }
}

/// `(u_i - bound)` of the thesis model recomputed here from the path: `K u = T q̈ + q̇`.
fn max_input_violation(sol: &pvc_opt::Solution, path: &dyn PathEval, m: &JointModels) -> f64 {
    let (mut q, mut dq, mut ddq) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    let mut worst: f64 = 0.0;
    for k in 0..sol.intervals() {
        for node in [k, k + 1] {
            path.eval(sol.s[node], &mut q, &mut dq, &mut ddq);
            let (a, b) = (sol.a[k], sol.b[node]);
            for j in 0..6 {
                let qd = dq[j] * b.sqrt();
                let qdd = dq[j] * a + ddq[j] * b;
                let u = (m.t[j] * qdd + qd) / m.k[j];
                worst = worst.max((u - m.u_max[j]) / m.u_max[j]).max((m.u_min[j] - u) / m.u_max[j]);
            }
        }
    }
    worst
}

#[test]
fn thesis_models_solve_by_scp_and_hold_at_every_collocation_point() {
    let path = spline();
    let models = JointModels::irb140();
    let p = Problem::new(path.clone()).with(models.clone());
    let sol = solve(&p, &socp(1000)).unwrap();
    assert_eq!(sol.status, SolveStatus::Solved);
    assert_eq!(sol.backend, BackendUsed::Scp);
    assert!(sol.iterations.scp_converged, "{:?}", sol.iterations);
    assert!(sol.iterations.scp <= 10, "{:?}", sol.iterations);
    let independent = max_input_violation(&sol, &*path, &models);
    assert!(independent <= 1e-6, "exact rows broken by {independent:e}");
    assert!(sol.check.collocation_max <= 1e-6);
    assert!(sol.check.dense_max <= 1e-3, "{:?}", sol.check);
    // at least one input is on its bound at every node (thesis Fig. 4.9), bar the rest ends
    let on_bound = (1..sol.intervals()).filter(|&k| sol.binding[k].is_some()).count();
    println!(
        "T = {:.4} s, SCP {} it., Clarabel {} it., dense {:.2e}, nodes binding {on_bound}/{}",
        sol.traversal_time,
        sol.iterations.scp,
        sol.iterations.clarabel_total,
        sol.check.dense_max,
        sol.intervals() - 1
    );
    assert!(on_bound as f64 >= 0.9 * (sol.intervals() - 1) as f64);
}

#[test]
fn scp_is_monotone_and_each_iterate_feasible() {
    // stopping after 1, 2, 3 iterations must give feasible profiles with T non-increasing
    let path = spline();
    let models = JointModels::irb140();
    let p = Problem::new(path.clone()).with(models.clone());
    let mut last = f64::INFINITY;
    for iters in 1..=3 {
        let st = SolveSettings { scp_max_iterations: iters, ..socp(200) };
        let sol = solve(&p, &st).unwrap();
        assert!(max_input_violation(&sol, &*path, &models) <= 1e-6);
        assert!(sol.traversal_time <= last * (1.0 + 1e-9), "iteration {iters}: {} > {last}", sol.traversal_time);
        last = sol.traversal_time;
    }
}

#[test]
fn velocity_and_acceleration_limits_solve_at_every_n() {
    let path = spline();
    let p = Problem::new(path)
        .with(VelocityLimits::new(IRB140_MAX_JOINT_SPEED.to_vec()).unwrap())
        .with(AccelerationLimits::symmetric(vec![20.0, 20.0, 25.0, 30.0, 30.0, 40.0]).unwrap());
    let mut times = Vec::new();
    for n in [100, 1000] {
        let sol = solve(&p, &socp(n)).unwrap();
        assert_eq!(sol.status, SolveStatus::Solved, "N = {n}");
        assert_eq!(sol.backend, BackendUsed::Socp);
        assert!(sol.check.collocation_max <= 1e-6, "N = {n}: {:?}", sol.check);
        println!(
            "N = {n}: T = {:.5} s, Clarabel {} it., dense {:.2e}",
            sol.traversal_time, sol.iterations.clarabel_total, sol.check.dense_max
        );
        if n >= 1000 {
            assert!(sol.check.dense_max <= 1e-3, "N = {n}: {:?}", sol.check);
        }
        times.push(sol.traversal_time);
    }
    // the discretisation error is first order in Δs: the two grids agree closely
    assert!((times[1] - times[0]).abs() < 0.02 * times[1], "{times:?}");
}

/// Not a timed test (nothing is asserted on time): prints solve times and statuses for a
/// quick look in release, `cargo test --release -p pvc-opt --test irb140_socp -- --ignored
/// --nocapture`. The benchmarks in `benches/` are the reference figures.
#[test]
#[ignore]
fn print_solve_times_in_release() {
    let limits = Problem::new(spline())
        .with(VelocityLimits::new(IRB140_MAX_JOINT_SPEED.to_vec()).unwrap())
        .with(AccelerationLimits::symmetric(vec![20.0, 20.0, 25.0, 30.0, 30.0, 40.0]).unwrap());
    // PVC_CASES=vel100,vel1000,vel10000,scp1000,scp10000,smooth1000 selects cases (e.g. for
    // perf stat); default: all but the two slowest
    let cases = std::env::var("PVC_CASES").unwrap_or_else(|_| "vel100,vel1000,vel10000,scp1000".into());
    for n in [100, 1000, 10000].into_iter().filter(|n| cases.split(',').any(|c| c == format!("vel{n}"))) {
        let sol = solve(&limits, &socp(n)).unwrap();
        println!(
            "vel+acc N = {n}: {:?} T = {:.6} s, Clarabel {} it., {:.1} ms, dense {:.2e}",
            sol.status,
            sol.traversal_time,
            sol.iterations.clarabel_total,
            sol.solve_time.as_secs_f64() * 1e3,
            sol.check.dense_max
        );
    }
    let models = Problem::new(spline()).with(JointModels::irb140());
    for (n, smooth) in [(1000, false), (10000, false), (1000, true)] {
        let name = format!("{}{n}", if smooth { "smooth" } else { "scp" });
        if !cases.split(',').any(|c| c == name) {
            continue;
        }
        let smoothing = smooth.then(pvc_opt::SmoothingSettings::default);
        let sol = solve(&models, &SolveSettings { smoothing, ..socp(n) }).unwrap();
        println!(
            "thesis models N = {n}{}: {:?} T = {:.6} s, SCP {} it., Clarabel {} it., {:.1} ms, dense {:.2e}",
            if smooth { " smoothed" } else { "" },
            sol.status,
            sol.traversal_time,
            sol.iterations.scp,
            sol.iterations.clarabel_total,
            sol.solve_time.as_secs_f64() * 1e3,
            sol.check.dense_max
        );
    }
}

#[test]
fn socp_and_reachability_agree_on_the_same_discrete_problem() {
    // two independent backends of the same discretisation (rows at both interval ends, chord cuts)
    let p = Problem::new(spline())
        .with(VelocityLimits::new(IRB140_MAX_JOINT_SPEED.to_vec()).unwrap())
        .with(AccelerationLimits::symmetric(vec![20.0, 20.0, 25.0, 30.0, 30.0, 40.0]).unwrap());
    // the same uniform grid for both (no refinement); the sweep forced (Auto would finish
    // with the SOCP where the sweep's gap bound exceeds 1e-6·T)
    let socp_sol = solve(&p, &SolveSettings { refinement: None, ..socp(300) }).unwrap();
    let auto = solve(
        &p,
        &SolveSettings { intervals: 300, backend: Backend::Reachability, refinement: None, ..Default::default() },
    )
    .unwrap();
    assert_eq!(auto.backend, BackendUsed::Reachability);
    let (ts, tr) = (socp_sol.traversal_time, auto.traversal_time);
    // the SOCP is the global optimum; reachability is greedy (optimal where stages are
    // monotone): T_socp ≤ T_reach up to the solver tolerance, and the two agree closely
    assert!(ts <= tr * (1.0 + 1e-7), "SOCP {ts} vs reach {tr}");
    assert!((tr - ts).abs() <= 1e-5 * ts, "SOCP {ts} vs reach {tr}");
    let db = socp_sol.b.iter().zip(&auto.b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    let bmax = socp_sol.b.iter().copied().fold(0.0, f64::max);
    assert!(db <= 1e-3 * bmax, "profiles differ by {db} (max b {bmax})");
}

/// A planar two-link arm (unit lengths, point masses 1 kg at the link ends, g = 9.81 m/s²)
/// with viscous friction: `M(q)`, `C(q, q̇) q̇`, `g(q)` in closed form.
struct TwoLink;

impl TwoLink {
    fn torque(q: &[f64], qd: &[f64], qdd: &[f64]) -> [f64; 2] {
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let m = [[3.0 + 2.0 * c2, 1.0 + c2], [1.0 + c2, 1.0]];
        let cor = [-s2 * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]), s2 * qd[0] * qd[0]];
        let g = [9.81 * (2.0 * q[0].cos() + (q[0] + q[1]).cos()), 9.81 * (q[0] + q[1]).cos()];
        let fr = [0.5, 0.3];
        [0, 1].map(|i| m[i][0] * qdd[0] + m[i][1] * qdd[1] + cor[i] + fr[i] * qd[i] + g[i])
    }
}

impl pvc_opt::models::RigidBodyDynamics for TwoLink {
    fn dof(&self) -> usize {
        2
    }
    fn mass_matrix(&self, q: &[f64], out: &mut [f64]) {
        let c2 = q[1].cos();
        out.copy_from_slice(&[3.0 + 2.0 * c2, 1.0 + c2, 1.0 + c2, 1.0]);
    }
    fn coriolis_times_velocity(&self, q: &[f64], qd: &[f64], out: &mut [f64]) {
        let s2 = q[1].sin();
        out[0] = -s2 * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]);
        out[1] = s2 * qd[0] * qd[0];
    }
    fn gravity(&self, q: &[f64], out: &mut [f64]) {
        out[0] = 9.81 * (2.0 * q[0].cos() + (q[0] + q[1]).cos());
        out[1] = 9.81 * (q[0] + q[1]).cos();
    }
    fn viscous_friction(&self, out: &mut [f64]) {
        out.copy_from_slice(&[0.5, 0.3]);
    }
}

#[test]
fn rigid_body_with_gravity_coriolis_and_friction_solves_and_holds_exactly() {
    let flat = [0.0, 0.0, 0.6, -0.4, 1.2, 0.3, 1.5, 0.9];
    let path = Arc::new(CubicSpline::through_waypoints(&flat, 2, &SplineOptions::default()).unwrap());
    let tau_max = [60.0, 25.0];
    let body = pvc_opt::models::RigidBody::new(TwoLink, tau_max.map(|t| -t).to_vec(), tau_max.to_vec()).unwrap();
    let sol = solve(&Problem::new(path.clone()).with(body), &socp(400)).unwrap();
    assert_eq!(sol.backend, BackendUsed::Scp);
    assert!(sol.iterations.scp_converged);
    // τ recomputed here from q, q̇ = f'√b, q̈ = f' a + f'' b at every collocation point
    let (mut q, mut dq, mut ddq) = ([0.0; 2], [0.0; 2], [0.0; 2]);
    let mut worst: f64 = 0.0;
    let mut on_bound = 0;
    for k in 0..sol.intervals() {
        let mut near = false;
        for node in [k, k + 1] {
            path.eval(sol.s[node], &mut q, &mut dq, &mut ddq);
            let (a, b) = (sol.a[k], sol.b[node]);
            let qd = dq.map(|x| x * b.sqrt());
            let qdd = [0, 1].map(|j| dq[j] * a + ddq[j] * b);
            let tau = TwoLink::torque(&q, &qd, &qdd);
            for j in 0..2 {
                let rel = tau[j].abs() / tau_max[j];
                worst = worst.max(rel - 1.0);
                near |= rel > 1.0 - 1e-6;
            }
        }
        on_bound += usize::from(near);
    }
    assert!(worst <= 1e-6, "torque bound broken by {worst:e}");
    assert!(on_bound as f64 >= 0.95 * sol.intervals() as f64, "time-optimal: some torque on its bound ({on_bound})");
}
