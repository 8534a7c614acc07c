//! The reachability sweep against the Clarabel SOCP on the same discrete problem: where both
//! apply (no velocity-linear terms) their `T` agree and both satisfy every row at every
//! collocation point; on seeded random problems both succeed or both report infeasible.
//!
//! The SOCP in a debug build takes seconds at N = 1000 on 6 axes, so N = 10 000 is compared
//! in release by `benches/compare_reach.py` (figures in `benches/README.md`), not here.

#[allow(dead_code)]
#[path = "../../../benches/lib.rs"]
mod fixtures;

use std::sync::Arc;

use pvc_opt::models::{AccelerationLimits, LinearDynamics, VelocityLimits};
use pvc_opt::path::{CubicSpline, Line, SplineOptions};
use pvc_opt::reach;
use pvc_opt::solve::{solve_on_grid, Backend, SolveSettings};
use pvc_opt::{BackendUsed, Problem, SolveError};

/// The uniform grid on `[0, 1]` (last node exactly 1) both backends solve on.
fn grid(n: usize) -> Vec<f64> {
    (0..=n).map(|k| if k == n { 1.0 } else { k as f64 / n as f64 }).collect()
}

/// The uniform grid of `n` intervals, no refinement: both backends on the same discrete problem.
fn settings(n: usize, backend: Backend) -> SolveSettings {
    SolveSettings { intervals: n, backend, refinement: None, ..SolveSettings::default() }
}

/// Solves with both backends at `n` intervals and checks: both satisfy the rows at every
/// collocation point (the solver's own check, tolerance 1e-6), and `|T_socp − T_reach|` is
/// within `rel·T` plus the optimality gap bound the sweep reports. Returns the relative
/// difference.
fn agree(problem: &Problem, n: usize, rel: f64) -> f64 {
    let socp = solve_on_grid(problem, &grid(n), &settings(n, Backend::Socp)).expect("SOCP solves");
    let sweep = solve_on_grid(problem, &grid(n), &settings(n, Backend::Reachability)).expect("reachability solves");
    assert_eq!(sweep.backend, BackendUsed::Reachability);
    for sol in [&socp, &sweep] {
        assert!(
            sol.check.collocation_max <= 1e-6,
            "{:?}: collocation violation {}",
            sol.backend,
            sol.check.collocation_max
        );
    }
    let direct = reach::solve(&problem.grid_rows(&grid(n)), sol_b0(problem), sol_bn(problem)).expect("sweep");
    assert!((direct.time - sweep.traversal_time).abs() <= 1e-12 * direct.time);
    let gap = direct.optimality_gap_bound.unwrap_or(0.0);
    let (ts, tr) = (socp.traversal_time, sweep.traversal_time);
    assert!((ts - tr).abs() <= rel * tr + gap, "N = {n}: SOCP {ts}, reachability {tr}, gap bound {gap}");
    (ts - tr).abs() / tr
}

fn sol_b0(p: &Problem) -> f64 {
    p.boundary().0.powi(2)
}

fn sol_bn(p: &Problem) -> f64 {
    p.boundary().1.powi(2)
}

#[test]
fn thesis_two_axis_example_without_damping_agrees() {
    // eq. 2.8–2.11 with D = 0; the closed form T = 4 s is checked in tests/reach.rs
    let model = LinearDynamics::diagonal(&[1.0, 1.5], &[0.0, 0.0], vec![-1.0; 2], vec![1.0; 2]).unwrap();
    let path = Line::new(&[0.0, 0.0], &[4.0, 1.0]).unwrap();
    let problem = Problem::new(Arc::new(path)).with(model).boundary_speeds(0.0, 0.0);
    // and at N = 10 000 (the 6-axis limits fixture is compared there in release only,
    // benches/README.md: its SOCP takes seconds even then)
    for n in [100, 1000, 10_000] {
        agree(&problem, n, 1e-6);
    }
}

#[test]
fn six_axis_velocity_and_acceleration_spline_agrees() {
    let problem = fixtures::limits_problem();
    for n in [100, 1000] {
        agree(&problem, n, 1e-6);
    }
}

#[test]
fn torque_limited_arm_agrees() {
    // a coupled constant inertia (symmetric, diagonally dominant), no damping, torque bounds
    // that bind on the large axes, velocity limits on the wrist
    let d: [f64; 6] = [2.0, 1.6, 0.8, 0.05, 0.04, 0.02];
    let mass = nalgebra::DMatrix::from_fn(6, 6, |i, j| {
        if i == j {
            d[i]
        } else {
            0.1 * (d[i] * d[j]).sqrt() / (1.0 + (i as f64 - j as f64).abs())
        }
    });
    let tau = vec![9.0, 7.0, 4.0, 0.6, 0.5, 0.3];
    let model =
        LinearDynamics::new(mass, nalgebra::DMatrix::zeros(6, 6), tau.iter().map(|t| -t).collect(), tau).unwrap();
    let problem = Problem::new(Arc::new(fixtures::waypoint_spline()))
        .with(model)
        .with(fixtures::velocity_limits())
        .boundary_speeds(0.0, 0.0);
    // N = 10 000: a Clarabel solve of ~30 s in a debug build, the one such case in the tests
    for n in [100, 1000, 10_000] {
        agree(&problem, n, 1e-6);
    }
}

/// A seeded xorshift generator.
struct Rand(u64);
impl Rand {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

#[test]
fn random_problems_agree_or_are_both_infeasible() {
    // 3 joints, 5 random waypoints, random velocity and acceleration limits, N = 200; boundary
    // speeds that sometimes cannot be braked from or accelerated to. Where both solve, T agrees
    // to 1e-6 or within the sweep's gap bound (coarse grid: the bound is used)
    let mut rng = Rand(0x5eed_0006);
    let (mut feasible, mut infeasible) = (0, 0);
    for case in 0..32 {
        let dof = 3;
        let wp: Vec<f64> = (0..5 * dof).map(|_| rng.uniform(-1.5, 1.5)).collect();
        let Ok(spline) = CubicSpline::through_waypoints(&wp, dof, &SplineOptions::default()) else { continue };
        let vel = VelocityLimits::new((0..dof).map(|_| rng.uniform(0.5, 3.0)).collect()).unwrap();
        let acc = AccelerationLimits::symmetric((0..dof).map(|_| rng.uniform(1.0, 8.0)).collect()).unwrap();
        let n = 200;
        let path = Arc::new(spline);
        // half the cases start moving and a quarter end moving, at 80–100 % of the speed allowed
        // at the first / last node: braking or accelerating for it may be impossible
        let caps = Problem::new(path.clone()).with(vel.clone()).grid_rows(&grid(n)).caps();
        let sd0 = if case % 2 == 0 { caps[0].sqrt() * rng.uniform(0.8, 1.0) } else { 0.0 };
        let sdn = if case % 4 == 1 { caps[n].sqrt() * rng.uniform(0.8, 1.0) } else { 0.0 };
        let problem = Problem::new(path).with(vel).with(acc).boundary_speeds(sd0, sdn);
        let socp = solve_on_grid(&problem, &grid(n), &settings(n, Backend::Socp));
        let direct = reach::solve(&problem.grid_rows(&grid(n)), sd0 * sd0, sdn * sdn);
        match (&socp, &direct) {
            (Ok(s), Ok(r)) => {
                feasible += 1;
                let gap = r.optimality_gap_bound.unwrap_or(0.0);
                assert!(
                    (s.traversal_time - r.time).abs() <= 1e-6 * r.time + gap,
                    "case {case}: SOCP {} vs {} (gap {gap})",
                    s.traversal_time,
                    r.time
                );
            }
            (Err(SolveError::Infeasible { index: i_socp, .. }), Err(reach::ReachError::Infeasible { index, .. })) => {
                infeasible += 1;
                // a braking (or accelerating) infeasibility has no single place: the sweep names
                // the node where the set reachable from the start (or the one that can reach
                // the end) empties, the SOCP an end of the conflict; both must lie within the
                // conflict's length (here a few nodes, allowed: 5 % of the path)
                assert!(i_socp.abs_diff(*index) <= n / 20, "case {case}: {socp:?} / {direct:?}");
            }
            other => panic!("case {case}: backends disagree: {other:?}"),
        }
    }
    assert!(feasible >= 20 && infeasible >= 2, "{feasible} feasible, {infeasible} infeasible cases");
}

#[test]
fn thesis_joint_models_on_a_coarse_grid_are_left_to_scp() {
    // the identified models have d ≠ 0 (the q̇ term): the sweep takes them, but at N = 10 it
    // cannot prove its profile within the accepted gap (scp_tolerance) of the optimum (or cannot continue), and Auto
    // hands the problem to SCP and says so (tests/reach_sqrt.rs: where it can)
    let problem = fixtures::thesis_problem();
    let rows = problem.grid_rows(&grid(10));
    assert!(rows.has_sqrt_terms());
    let accepted = settings(10, Backend::Auto).accepted_gap(true);
    match reach::solve(&rows, 0.0, 0.0) {
        Ok(r) => assert!(r.optimality_gap_bound.is_some_and(|g| g > accepted * r.time), "{r:?}"),
        Err(e) => assert!(
            matches!(e, reach::ReachError::NotControllable { .. } | reach::ReachError::Numerical { .. }),
            "{e:?}"
        ),
    }
    let auto = solve_on_grid(&problem, &grid(10), &settings(10, Backend::Auto)).expect("SCP solves");
    assert_eq!(auto.backend, BackendUsed::Scp);
    assert!(auto.iterations.reach_fallback);
}
