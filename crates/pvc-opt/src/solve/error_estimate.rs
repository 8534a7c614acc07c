//! The estimate of `T`'s discretisation error from nested grids ([`Solution::t_error_estimate`]).
//!
//! The discretisation of [`crate::rows`] (one `a` per interval, the rows at both of its ends)
//! makes `T` first-order in the grid size: `T_N ≈ T_∞ + C/N` (thesis 2-axis example: `T − T_∞`
//! = 5.7e-2, 8.0e-3, 1.0e-3 s at N = 100, 1000, 10 000, the ratio per decade 7–8). So the
//! time-optimal stage is solved once more on the grid with every other node of the final grid
//! removed — the path's knots and both ends kept, so the coarse grid is nested in the fine one
//! and still resolves the knots — and Richardson's first-order step gives
//! `T_N − T_∞ ≈ (T_c − T_N)·N_c/(N − N_c)` (`= T_c − T_N` when exactly every other node goes).
//! Where the observed order is below 1 (coarse grids: 0.85–0.9 on the thesis example) the
//! estimate falls short of the true error by the factor `(2^p − 1)`, about 0.8.
//!
//! The coarse solve repeats only the rows, the located pre-checks and the time-optimal stage
//! (no smoothing, no dense check, no refinement): by the sweep where the sweep solved the
//! fine grid (its gap bound accepted), else by the backend of the settings. Its cost
//! (`benches/examples/error_estimate_cost.rs`, figures in benches/README.md) is about 26 %
//! of a solve by the sweep and 40–60 % by the SOCP/SCP. Where SCP solves, both `T` carry its
//! stopping error (`scp_tolerance`·T): an estimate below that is noise.

use super::on_grid::{time_optimal_on, OnGrid};
use super::{profile_time, Backend, SolveSettings};
use crate::problem::Problem;
use crate::solution::{BackendUsed, Solution, SolverIterations};

/// `T_N − T_∞` (s) estimated from the grid of `sol` and its nested coarse grid (module docs),
/// for the time-optimal `T*` (`sol.time_optimal`); `None` where no coarser grid exists (every
/// node a knot) or the coarse problem fails (e.g. infeasible on the coarser grid).
pub(super) fn t_error_estimate(problem: &Problem, sol: &Solution, b0: f64, bn: f64, st: &SolveSettings) -> Option<f64> {
    let coarse = coarser(&sol.s, problem.path().breakpoints());
    let (n, nc) = (sol.s.len() - 1, coarse.len() - 1);
    if nc == n || (nc < 2 && b0 + bn == 0.0) {
        return None;
    }
    // where the sweep solved the fine grid it solves the coarse one, its gap bound accepted
    // (Auto would hand an uncertified sweep to the SOCP, 10× the cost): T_c is then at most
    // the gap above the coarse optimum, far below T_c − T_N
    let backend = if sol.backend == BackendUsed::Reachability { Backend::Reachability } else { st.backend };
    let st = SolveSettings { smoothing: None, backend, ..*st };
    let mut it = SolverIterations::default();
    let OnGrid { rows, b, .. } = time_optimal_on(problem, &coarse, b0, bn, &st, &mut it).ok()?;
    let t_coarse = profile_time(&coarse, &b, &super::second_order_delta(&rows, &b));
    let dt = t_coarse - sol.time_optimal;
    // T_c − T_N ≈ C (h_c^p − h^p): the error C h^p is (T_c − T_N) / ((N/N_c)^p − 1)
    Some(match rows.second_order {
        None => dt * nc as f64 / (n - nc) as f64,
        Some(_) => dt / ((n as f64 / nc as f64).powi(2) - 1.0),
    })
}

/// Every other node of `s` (the even ones), plus every node that is a knot and the last.
fn coarser(s: &[f64], knots: &[f64]) -> Vec<f64> {
    let last = s.len() - 1;
    // the knots are sorted (path_grid keeps them exactly as nodes)
    let is_knot = |x: f64| knots.binary_search_by(|k| k.total_cmp(&x)).is_ok();
    s.iter().enumerate().filter(|&(k, &x)| k % 2 == 0 || k == last || is_knot(x)).map(|(_, &x)| x).collect()
}

#[cfg(test)]
mod tests {
    use super::coarser;

    #[test]
    fn the_coarse_grid_keeps_the_ends_and_the_knots() {
        let s: Vec<f64> = (0..=7).map(|k| k as f64 / 7.0).collect();
        let c = coarser(&s, &[s[3]]);
        assert_eq!(c, vec![s[0], s[2], s[3], s[4], s[6], s[7]]);
        assert_eq!(coarser(&s[..3], &[]), vec![s[0], s[2]]);
    }
}
