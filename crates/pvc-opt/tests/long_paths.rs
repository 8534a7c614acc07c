//! Long paths (issue 15): seeded random walks of 100 to 10 000 waypoints with joint velocity
//! and acceleration limits, solved with the defaults, checked by a check written here from
//! the path and `(a, b)` alone (`q̇ = f'·√b`, `q̈ = f'·a + f''·b`, `b` linear and `a` constant
//! on an interval), not by pvc's rows or its dense check.

use std::sync::Arc;

use pvc_opt::models::{AccelerationLimits, VelocityLimits};
use pvc_opt::path::{CubicSpline, PathEval, SplineOptions};
use pvc_opt::{solve, solve_on_grid, Backend, BackendUsed, Problem, Solution, SolveSettings, SolveStatus};

/// A random walk of `m` waypoints, `dof` joints, steps uniform in `[−step, step]` rad
/// (splitmix64, seeded).
fn walk(m: usize, dof: usize, step: f64, seed: u64) -> Vec<f64> {
    let mut x = seed;
    let mut uniform = || {
        x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = x;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut q = vec![0.0; dof];
    let mut out = Vec::with_capacity(m * dof);
    for _ in 0..m {
        for qj in q.iter_mut() {
            *qj += step * (2.0 * uniform() - 1.0);
        }
        out.extend_from_slice(&q);
    }
    out
}

/// The limits of one case: joint speeds (rad/s) and accelerations (rad/s²).
struct Limits {
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

fn case(m: usize, step: f64, seed: u64, limits: &Limits) -> (Arc<CubicSpline>, Problem) {
    let dof = limits.qd.len();
    let path =
        Arc::new(CubicSpline::through_waypoints(&walk(m, dof, step, seed), dof, &SplineOptions::default()).unwrap());
    let problem = Problem::new(path.clone())
        .with(VelocityLimits::new(limits.qd.clone()).unwrap())
        .with(AccelerationLimits::symmetric(limits.qdd.clone()).unwrap());
    (path, problem)
}

/// Largest relative violation of `|q̇_j| ≤ qd_j` (measured on `q̇²`, as `b`-rows are) and
/// `|q̈_j| ≤ qdd_j` at `samples − 1` interior points of every interval.
fn independent_violation(path: &CubicSpline, sol: &Solution, limits: &Limits, samples: usize) -> f64 {
    let n = path.dof();
    let (mut q, mut dq, mut ddq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut worst = 0.0f64;
    for k in 0..sol.a.len() {
        for i in 1..samples {
            let t = i as f64 / samples as f64;
            let s = sol.s[k] + t * (sol.s[k + 1] - sol.s[k]);
            let b = sol.b[k] + t * (sol.b[k + 1] - sol.b[k]);
            path.eval(s, &mut q, &mut dq, &mut ddq);
            for j in 0..n {
                let qd2 = dq[j] * dq[j] * b;
                let qdd = dq[j] * sol.a[k] + ddq[j] * b;
                worst = worst.max((qd2 - limits.qd[j].powi(2)) / limits.qd[j].powi(2));
                worst = worst.max((qdd.abs() - limits.qdd[j]) / limits.qdd[j]);
            }
        }
    }
    worst
}

/// The checks every long-path solve must pass: the status says whether the dense target was
/// met, the independent check agrees with pvc's at the same points and holds between them.
fn check_long(path: &CubicSpline, sol: &Solution, limits: &Limits, label: &str) {
    let target = sol.refinement.as_ref().expect("refinement is on by default").target;
    let mine = independent_violation(path, sol, limits, sol.check.dense_factor);
    let pvc = sol.check.dense_max;
    assert!((mine.max(0.0) - pvc).abs() <= 1e-9 * pvc.max(1.0), "{label}: independent {mine:e} vs pvc {pvc:e}");
    let target_met = sol.refinement.as_ref().unwrap().target_met();
    assert_eq!(target_met, pvc <= target, "{label}");
    assert_eq!(sol.status == SolveStatus::RefinementTargetMissed, !target_met, "{label}: {:?}", sol.status);
    if target_met {
        // between the dense points too (4× more samples): the rows are smooth in s
        let fine = independent_violation(path, sol, limits, 4 * sol.check.dense_factor);
        assert!(fine <= 1.05 * target, "{label}: {fine:e} between the dense points");
    }
}

/// The sweep and the SOCP on the grid of `sol` (solved by `Backend::Auto`, one of the two):
/// equal `T` to 1e-6 where the sweep certifies optimality; else the SOCP's `T` lies between
/// the sweep's lower bound and its `T`, and the sweep's status says whether its gap exceeds
/// the tolerance.
fn backends_agree(problem: &Problem, sol: &Solution, label: &str) {
    let st = |backend| SolveSettings { backend, refinement: None, ..SolveSettings::default() };
    let other = |backend| solve_on_grid(problem, &sol.s, &st(backend)).expect("solve on the same grid");
    let (sweep, socp) = match sol.backend {
        BackendUsed::Reachability => (sol.clone(), other(Backend::Socp)),
        _ => (other(Backend::Reachability), sol.clone()),
    };
    let (tr, ts) = (sweep.traversal_time, socp.traversal_time);
    let opt = sweep.optimality;
    let (lower, gap) = (opt.time_lower_bound.expect("a lower bound"), opt.gap_bound.expect("a gap bound"));
    assert!((lower + gap - tr).abs() <= 1e-9 * tr, "{label}");
    if opt.certified {
        assert!((tr - ts).abs() <= 1e-6 * tr, "{label}: sweep {tr} vs SOCP {ts}, certified");
        assert_eq!(sweep.status, SolveStatus::Solved);
    } else {
        assert!(ts <= tr * (1.0 + 1e-9) && ts >= lower * (1.0 - 1e-9), "{label}: {ts} {opt:?}");
        let accepted = st(Backend::Reachability).accepted_gap(problem.grid_rows(&sol.s).has_sqrt_terms());
        let expected = if gap > accepted * tr { SolveStatus::OptimalityNotProven } else { SolveStatus::Solved };
        assert_eq!(sweep.status, expected, "{label}: gap {gap} of T = {tr}");
    }
    println!("{label}: N = {}, sweep {tr} (certified {}, gap {gap:e}), SOCP {ts}", sol.intervals(), opt.certified);
}

#[test]
fn a_hundred_waypoint_walk_meets_the_dense_target_within_the_refinement_rounds() {
    for (seed, limits, backend) in [
        (1, Limits { qd: vec![2.0; 3], qdd: vec![5.0; 3] }, Backend::Auto),
        (2, Limits { qd: vec![1.0, 3.0, 0.5], qdd: vec![10.0, 2.0, 4.0] }, Backend::Reachability),
    ] {
        let (path, problem) = case(100, 0.5, seed, &limits);
        let sol = solve(&problem, &SolveSettings { backend, ..SolveSettings::default() }).expect("solve");
        let label = format!("100 waypoints, seed {seed}");
        check_long(&path, &sol, &limits, &label);
        // Not "no refinement round": the first grid aims at the typical ratio of the a-priori
        // estimate to the measured violation (path_grid::ESTIMATE_RATIO), so the few intervals
        // where the estimate is tight are split by refinement. Measured on seed 1 (release):
        // 3 rounds to 3 007 intervals in 0.74 s, where the undivided estimate gave 10 016 in
        // 2.05 s without a round — fewer intervals and less time for the user.
        let report = sol.refinement.as_ref().unwrap();
        assert!(report.target_met(), "{label}: {report:?}");
        assert!(sol.intervals() < 6_000, "{label}: {} intervals", sol.intervals());
        // every knot is a node
        assert!(path.breaks().iter().all(|k| sol.s.binary_search_by(|x| x.total_cmp(k)).is_ok()), "{label}");
        if backend == Backend::Auto {
            assert_eq!(sol.status, SolveStatus::Solved, "{label}");
            backends_agree(&problem, &sol, &label);
        }
    }
}

#[test]
fn a_thousand_waypoint_walk_solved_by_the_sweep_holds_the_limits_between_the_nodes() {
    let limits = Limits { qd: vec![2.0; 3], qdd: vec![5.0; 3] };
    let (path, problem) = case(1000, 0.5, 7, &limits);
    let st = SolveSettings { backend: Backend::Reachability, ..SolveSettings::default() };
    let sol = solve(&problem, &st).expect("solve");
    check_long(&path, &sol, &limits, "1000 waypoints");
    assert!(sol.refinement.as_ref().unwrap().target_met(), "{:?}", sol.refinement);
}

#[test]
fn a_target_that_cannot_be_met_is_an_error_level_status() {
    let limits = Limits { qd: vec![2.0; 3], qdd: vec![5.0; 3] };
    let (path, problem) = case(100, 0.5, 1, &limits);
    // an interval cap far below what the limits need
    let rf = pvc_opt::RefinementSettings { max_intervals: 300, ..Default::default() };
    let sol = solve(&problem, &SolveSettings { refinement: Some(rf), ..SolveSettings::default() }).expect("solve");
    assert_eq!(sol.status, SolveStatus::RefinementTargetMissed);
    assert!(!sol.status.is_success());
    check_long(&path, &sol, &limits, "capped");
}

/// `cargo test --release -p pvc-opt --test long_paths -- --ignored --nocapture`
#[test]
#[ignore = "release-only (10 000 waypoints)"]
fn ten_thousand_waypoints() {
    let limits = Limits { qd: vec![2.0; 3], qdd: vec![5.0; 3] };
    let (path, problem) = case(10_000, 0.05, 11, &limits);
    let sol = solve(&problem, &SolveSettings::default()).expect("solve");
    println!("N = {}, {:?}, {:?}, {:?}", sol.intervals(), sol.status, sol.solve_time, sol.refinement);
    check_long(&path, &sol, &limits, "10 000 waypoints");
}
