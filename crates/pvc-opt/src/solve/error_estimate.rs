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
//! fine grid (its gap bound accepted), else by the backend of the settings. Where the sweep
//! may solve, it starts on a second thread beside the fine solve, for the first grid
//! ([`Coarse::start`]); it is kept where refinement left that grid and the sweep solved it
//! (the same arithmetic, so the same estimate), else solved again afterwards. Its CPU cost
//! (`benches/examples/error_estimate_cost.rs`, figures in benches/README.md) is about 26 %
//! of a solve by the sweep and 40–60 % by the SOCP/SCP. Where SCP solves, both `T` carry its
//! stopping error (`scp_tolerance`·T): an estimate below that is noise.

use super::on_grid::{time_optimal_on, OnGrid};
use super::{profile_time, Backend, Discretisation, SolveSettings};
use crate::problem::Problem;
use crate::solution::{BackendUsed, Solution, SolverIterations};

/// `T_N − T_∞` (s) estimated from the grid of `sol` and its nested coarse grid (module docs),
/// for the time-optimal `T*` (`sol.time_optimal`); `None` where no coarser grid exists (every
/// node a knot) or the coarse problem fails (e.g. infeasible on the coarser grid). `early`:
/// the coarse solve already done ([`Coarse::start`]), used where it fits `sol`.
pub(super) fn t_error_estimate(
    problem: &Problem,
    sol: &Solution,
    b0: f64,
    bn: f64,
    st: &SolveSettings,
    early: Option<Coarse>,
) -> Option<f64> {
    let coarse = match early.filter(|c| c.fits(sol)) {
        Some(c) => c,
        None => Coarse::solve(problem, &sol.s, sol.backend, b0, bn, st)?,
    };
    let (n, nc) = (sol.s.len() - 1, coarse.s.len() - 1);
    let dt = coarse.time? - sol.time_optimal;
    // T_c − T_N ≈ C (h_c^p − h^p): the error C h^p is (T_c − T_N) / ((N/N_c)^p − 1)
    Some(match st.discretisation {
        Discretisation::FirstOrder => dt * nc as f64 / (n - nc) as f64,
        Discretisation::SecondOrder => dt / ((n as f64 / nc as f64).powi(2) - 1.0),
    })
}

/// The time-optimal `T` on the coarse grid of a fine grid, and what it was solved for.
pub(super) struct Coarse {
    /// The fine grid and the backend that solved it.
    fine: Vec<f64>,
    fine_backend: BackendUsed,
    /// The coarse grid (nodes), and `T_c` (`None` where it failed).
    s: Vec<f64>,
    time: Option<f64>,
}

impl Coarse {
    /// Solves the coarse grid of `fine` as for a fine solve by `fine_backend`; `None` where no
    /// coarser grid exists.
    fn solve(
        problem: &Problem,
        fine: &[f64],
        fine_backend: BackendUsed,
        b0: f64,
        bn: f64,
        st: &SolveSettings,
    ) -> Option<Self> {
        let s = coarser(fine, problem.path().breakpoints());
        let (n, nc) = (fine.len() - 1, s.len() - 1);
        if nc == n || (nc < 2 && b0 + bn == 0.0) {
            return None;
        }
        // where the sweep solved the fine grid it solves the coarse one, its gap bound accepted
        // (Auto would hand an uncertified sweep to the SOCP, 10× the cost): T_c is then at most
        // the gap above the coarse optimum, far below T_c − T_N
        let backend = if fine_backend == BackendUsed::Reachability { Backend::Reachability } else { st.backend };
        let st = SolveSettings { smoothing: None, backend, ..*st };
        let mut it = SolverIterations::default();
        let time = time_optimal_on(problem, &s, b0, bn, &st, None, &mut it)
            .ok()
            .map(|OnGrid { rows, b, .. }| profile_time(&s, &b, &super::second_order_delta(&rows, &b)));
        Some(Self { fine: fine.to_vec(), fine_backend, s, time })
    }

    /// The coarse solve of the grid `s` as the sweep would do it, started on a second thread
    /// while the fine solve runs (the fine grid stays `s` unless refinement splits it; the
    /// answer is the same as [`Coarse::solve`]'s where it [`fits`](Self::fits)). `None` where
    /// no core is free or no thread can be made (the estimate is then solved afterwards).
    pub(super) fn start<'a>(
        scope: &'a std::thread::Scope<'a, '_>,
        problem: &'a Problem,
        s: &'a [f64],
        b0: f64,
        bn: f64,
        st: &'a SolveSettings,
    ) -> Option<std::thread::ScopedJoinHandle<'a, Option<Self>>> {
        // a core of its own while it runs: the fine solve's chunks take only the others
        let core = crate::parallel::reserve(1);
        if core.count() == 0 {
            return None;
        }
        let thread = std::thread::Builder::new().name("pvc-error-estimate".into());
        thread
            .spawn_scoped(scope, move || {
                crate::parallel::Helpers::adopt();
                let _core = core;
                Self::solve(problem, s, BackendUsed::Reachability, b0, bn, st)
            })
            .ok()
    }

    /// Solved for the grid and the backend choice of `sol`.
    fn fits(&self, sol: &Solution) -> bool {
        let backend = |b: BackendUsed| b == BackendUsed::Reachability;
        self.fine == sol.s && backend(self.fine_backend) == backend(sol.backend)
    }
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
