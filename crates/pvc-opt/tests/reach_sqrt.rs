//! The reachability sweep on velocity-linear rows (`d·√b`: the thesis's damped 2-axis
//! example, the IRB140 joint models) against SCP on the SOCP, the general solver, on the same
//! discrete problem; every row re-evaluated here at the nodes of the sweep's answer, and the
//! automatic backend choice: the sweep where it proves its answer, SCP where it cannot.
//!
//! SCP in a debug build is slow at N = 1000 (tens of seconds); N = 10 000 is compared in
//! release by `benches/benches/reach.rs` (`reach_sqrt_*`, figures in `benches/README.md`).

#[allow(dead_code)]
#[path = "../../../benches/lib.rs"]
mod fixtures;

use std::sync::Arc;

use pvc_opt::models::LinearDynamics;
use pvc_opt::path::Line;
use pvc_opt::reach::{self, ReachError, ReachSolution};
use pvc_opt::rows::GridRows;
use pvc_opt::solve::{solve_on_grid, Backend, SolveSettings};
use pvc_opt::{BackendUsed, Problem, Solution};

/// The thesis's exact minimum time of the 2-axis example (phase plane, eq. 2.8–2.11), s.
const THESIS_T: f64 = 4.340154008;

fn grid(n: usize) -> Vec<f64> {
    (0..=n).map(|k| if k == n { 1.0 } else { k as f64 / n as f64 }).collect()
}

/// SCP run to a tight tolerance: its `T` is then that of the exact discrete problem's
/// stationary point it reaches (every iterate is feasible, so `T_scp ≥ T*`).
fn settings(backend: Backend) -> SolveSettings {
    SolveSettings { backend, refinement: None, scp_tolerance: 1e-12, ..SolveSettings::default() }
}

/// The thesis's 2-axis example: `M = diag(1, 1.5)`, `D = diag(0.5, 0.3)`, `|τ| ≤ 1`,
/// `f(s) = [4, 1]·s`, rest to rest.
fn thesis_2axis() -> Problem {
    let model = LinearDynamics::diagonal(&[1.0, 1.5], &[0.5, 0.3], vec![-1.0; 2], vec![1.0; 2]).unwrap();
    Problem::new(Arc::new(Line::new(&[0.0, 0.0], &[4.0, 1.0]).unwrap())).with(model).boundary_speeds(0.0, 0.0)
}

/// Largest relative violation of any row at both ends of every interval, recomputed here
/// from the rows and `b` (with `a_k = (b_{k+1} − b_k)/(2Δs_k)`), and of `b ≥ 0`.
fn node_violation(rows: &GridRows, b: &[f64]) -> f64 {
    let mut worst: f64 = b.iter().fold(0.0, |w, &v| w.max(-v));
    for k in 0..rows.intervals() {
        let a = (b[k + 1] - b[k]) / (2.0 * (rows.s[k + 1] - rows.s[k]));
        for node in [k, k + 1] {
            for r in rows.node(node) {
                worst = worst.max(r.relative_violation(a, b[node]));
            }
        }
    }
    worst
}

/// The sweep and SCP on the same grid; checks what holds in every case: the sweep's rows at
/// the nodes, its lower bound below SCP's feasible `T`, and SCP's `T` not below the sweep's
/// where the sweep is certified.
fn sweep_and_scp(problem: &Problem, n: usize) -> (ReachSolution, Solution) {
    let s = grid(n);
    let rows = problem.grid_rows(&s);
    assert!(rows.has_sqrt_terms());
    let sweep = reach::solve(&rows, 0.0, 0.0).expect("the sweep solves");
    let scp = solve_on_grid(problem, &s, &settings(Backend::Socp)).expect("SCP solves");
    assert_eq!(scp.backend, BackendUsed::Scp);
    let v = node_violation(&rows, &sweep.b);
    assert!(v <= 1e-9, "N = {n}: a row is broken by {v:e}");
    let (t, lb, t_scp) = (sweep.time, sweep.time_lower_bound, scp.traversal_time);
    assert!(lb <= t_scp * (1.0 + 1e-12), "N = {n}: lower bound {lb} above SCP's feasible T {t_scp}");
    if sweep.optimality_gap_bound.is_none() {
        assert!(t <= t_scp * (1.0 + 1e-12), "N = {n}: certified T {t} above SCP's {t_scp}");
    }
    println!(
        "N = {n}: sweep T = {t:.12} (lower bound {lb:.12}, {} nodes below the envelope), SCP T = {t_scp:.12} ({} it.)",
        sweep.nodes_below_envelope, scp.iterations.scp
    );
    (sweep, scp)
}

#[test]
fn thesis_two_axis_sweep_is_certified_and_agrees_with_scp() {
    let mut errors = Vec::new();
    for n in [100, 1000] {
        let (sweep, scp) = sweep_and_scp(&thesis_2axis(), n);
        assert_eq!(sweep.optimality_gap_bound, None, "N = {n}: not certified");
        let rel = (scp.traversal_time - sweep.time) / sweep.time;
        assert!(rel.abs() <= 1e-7, "N = {n}: SCP {} vs sweep {} ({rel:e})", scp.traversal_time, sweep.time);
        // on this line the rows are monotone in s between nodes: the discrete profile is a
        // motion within the limits and cannot beat the exact optimum; the error is first order
        assert!(sweep.time >= THESIS_T * (1.0 - 1e-9), "N = {n}: {} below the exact {THESIS_T}", sweep.time);
        errors.push((sweep.time - THESIS_T) / THESIS_T);
    }
    let ratio = errors[0] / errors[1];
    assert!((5.0..10.0).contains(&ratio), "error {errors:?}: not first order (ratio {ratio})");
}

#[test]
fn irb140_joint_models_sweep_agrees_with_scp_and_bounds_its_gap_honestly() {
    let problem = fixtures::thesis_problem();
    // N = 100: coarse, the stages are not monotone where joints reverse; the greedy profile is
    // slower than SCP's but its gap bound covers the difference
    let (sweep, scp) = sweep_and_scp(&problem, 100);
    let gap = sweep.optimality_gap_bound.expect("not certified at N = 100");
    assert!(sweep.time - gap <= scp.traversal_time, "gap bound {gap} does not reach SCP's T");
    // N = 1000: the same T as SCP's (the envelope stays a few 1e-6 above: damped joints at
    // their cruise speed can reach a little more from a lower speed)
    let (sweep, scp) = sweep_and_scp(&problem, 1000);
    let rel = (scp.traversal_time - sweep.time) / sweep.time;
    assert!(rel.abs() <= 1e-7, "SCP {} vs sweep {} ({rel:e})", scp.traversal_time, sweep.time);
    let gap = sweep.optimality_gap_bound.expect("not certified at N = 1000");
    assert!(gap <= 1e-5 * sweep.time, "{gap}");
    // a gap proven within scp_tolerance (1e-5 by default) is accepted: SCP, the alternative,
    // stops at that tolerance without any bound on its distance to the optimum
    let st = SolveSettings { backend: Backend::Auto, refinement: None, error_estimate: false, ..Default::default() };
    assert!(gap > st.accepted_gap(false) * sweep.time && gap <= st.accepted_gap(true) * sweep.time);
    let auto = solve_on_grid(&problem, &grid(1000), &st).unwrap();
    assert_eq!((auto.backend, auto.status), (BackendUsed::Reachability, pvc_opt::SolveStatus::Solved));
    assert!(!auto.iterations.reach_fallback && !auto.optimality.certified);
    assert_eq!((auto.traversal_time, auto.optimality.gap_bound), (sweep.time, Some(gap)));
    // the accepted gap follows scp_tolerance: asked for 1e-7, Auto would hand this grid to SCP
    let strict = SolveSettings { scp_tolerance: 1e-7, ..st };
    assert!(gap > strict.accepted_gap(true) * sweep.time);
}

#[test]
fn auto_takes_the_sweep_where_it_certifies_and_scp_where_not_and_says_so() {
    let n = 1000;
    let auto = solve_on_grid(&thesis_2axis(), &grid(n), &settings(Backend::Auto)).unwrap();
    assert_eq!(auto.backend, BackendUsed::Reachability);
    assert!(auto.optimality.certified && !auto.iterations.reach_fallback);
    assert_eq!(auto.iterations.clarabel_total, 0);
    let direct = reach::solve(&thesis_2axis().grid_rows(&grid(n)), 0.0, 0.0).unwrap();
    assert!((auto.traversal_time - direct.time).abs() <= 1e-12 * direct.time);
    // the IRB140 models on a coarse grid: the sweep's gap is above the accepted one, SCP answers
    let problem = fixtures::thesis_problem();
    let auto = solve_on_grid(&problem, &grid(100), &settings(Backend::Auto)).unwrap();
    assert_eq!(auto.backend, BackendUsed::Scp);
    assert!(auto.iterations.reach_fallback && !auto.optimality.certified);
    let socp = solve_on_grid(&problem, &grid(100), &settings(Backend::Socp)).unwrap();
    assert!(!socp.iterations.reach_fallback);
    assert_eq!(auto.traversal_time, socp.traversal_time);
    // the reachability backend asked for explicitly returns its own answer with its gap
    let own = solve_on_grid(&problem, &grid(100), &settings(Backend::Reachability)).unwrap();
    assert_eq!(own.backend, BackendUsed::Reachability);
    assert!(own.optimality.gap_bound.is_some_and(|g| g > 0.0) && !own.optimality.certified);
}

#[test]
fn a_velocity_linear_term_without_an_acceleration_term_is_refused() {
    let mut rows = thesis_2axis().grid_rows(&grid(4));
    rows.rows[3].m = 0.0;
    match reach::solve(&rows, 0.0, 0.0) {
        Err(ReachError::SqrtTerm { index: 1, label, .. }) => assert_eq!(label.joint, 1),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_solvers_defaults_take_the_sweep_on_the_thesis_example() {
    // what `pvc.solve` and the CLI call: the path-driven grid of 1000 intervals, refinement on
    let sol = pvc_opt::solve(&thesis_2axis(), &SolveSettings { intervals: 1000, ..SolveSettings::default() }).unwrap();
    assert_eq!(sol.backend, BackendUsed::Reachability);
    assert!(sol.optimality.certified && sol.iterations.scp_converged && !sol.iterations.reach_fallback);
    assert!(sol.check.dense_max <= 1e-3, "{:?}", sol.check);
    assert!(sol.traversal_time >= THESIS_T * (1.0 - 1e-9) && sol.traversal_time <= THESIS_T * (1.0 + 3e-3));
}
