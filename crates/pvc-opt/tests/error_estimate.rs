//! `Solution::t_error_estimate` (nested grids, Richardson for the first-order scheme) against
//! the true error `T_N − T_∞` of a problem with plain joint velocity and acceleration limits,
//! `T_∞` taken from a fine grid (the thesis example's exact answer is in `thesis_2axis.rs`).

#[allow(dead_code)]
#[path = "../../../benches/lib.rs"]
mod fixtures;

use pvc_opt::solve::{solve, SolveSettings};

/// The grid built from the path with `n` intervals, not refined: the error at a known `N`.
fn settings(n: usize) -> SolveSettings {
    SolveSettings { intervals: n, refinement: None, ..SolveSettings::default() }
}

#[test]
fn the_estimate_is_within_a_factor_two_of_the_error_against_a_fine_grid() {
    let problem = fixtures::limits_problem();
    // the reference: N = 100 000, whose own error (≈ C/N, C from the N = 1000 error below) is
    // below 1e-3 of the errors compared
    let fine = SolveSettings { dense_factor: 1, error_estimate: false, ..settings(100_000) };
    let t_ref = solve(&problem, &fine).unwrap().time_optimal;
    for n in [100, 1000] {
        let sol = solve(&problem, &settings(n)).unwrap();
        let error = sol.time_optimal - t_ref;
        let estimate = sol.t_error_estimate.expect("an estimate");
        println!("N = {n}: T = {}, T − T_ref = {error:e}, estimate {estimate:e}", sol.time_optimal);
        // exact for order 1; within a factor 2 while the observed order p has 2^p − 1 ∈ [½, 2]
        assert!(error > 0.0 && (0.5..=2.0).contains(&(estimate / error)), "N = {n}: {estimate:e} vs {error:e}");
    }
}

#[test]
fn the_estimate_can_be_switched_off_and_a_grid_of_knots_alone_has_none() {
    let problem = fixtures::limits_problem();
    let off = solve(&problem, &SolveSettings { error_estimate: false, ..settings(100) }).unwrap();
    assert_eq!(off.t_error_estimate, None);
    // every node a knot of the spline: no coarser nested grid keeps them all
    let knots = solve(&problem, &settings(1)).unwrap();
    assert_eq!(knots.t_error_estimate, None);
}
