//! `[grid]`, `[solver]` and `[smoothing]` lowered into pvc-opt's `SolveSettings`: every key
//! left out keeps `SolveSettings::default()` (and `SmoothingSettings::default()`,
//! `RefinementSettings::default()`), so a default exists only there.

use pvc_opt::{RefinementSettings, SmoothingSettings, SolveSettings};

use crate::check::Checker;
use crate::error::SpecError;
use crate::schema::{GridSpec, RefinementSpec, SmoothingSpec, SolverSpec};

/// Most grid intervals a problem may ask for, before or after refinement: pvc-io's
/// documented limit (docs/robustness.md has the measurement behind it).
pub use pvc_io::limits::MAX_INTERVALS;

/// Largest `dense_factor` (the check evaluates every row `N × dense_factor` times).
pub const MAX_DENSE_FACTOR: usize = 10_000;

/// The solver settings of a problem.
pub fn solve_settings(
    grid: &GridSpec,
    solver: &SolverSpec,
    smoothing: Option<&SmoothingSpec>,
    ck: &Checker<'_>,
) -> Result<SolveSettings, SpecError> {
    let mut s = SolveSettings::default();
    if let Some(n) = grid.intervals {
        ck.count("grid.intervals", n, 2, MAX_INTERVALS)?;
        s.intervals = n;
    }
    if let Some(b) = grid.backend {
        s.backend = b;
    }
    if let Some(f) = grid.dense_factor {
        ck.count("grid.dense_factor", f, 1, MAX_DENSE_FACTOR)?;
        s.dense_factor = f;
    }
    s.refinement = match &grid.refinement {
        None => s.refinement,
        Some(RefinementSpec::Switch(on)) => on.then(RefinementSettings::default),
        Some(RefinementSpec::Settings(t)) => {
            let mut r = RefinementSettings::default();
            if let Some(x) = t.target {
                ck.scalar("grid.refinement.target", x, |x| x > 0.0, "> 0")?;
                r.target = x;
            }
            if let Some(x) = t.max_rounds {
                ck.count("grid.refinement.max_rounds", x, 0, 100)?;
                r.max_rounds = x;
            }
            if let Some(x) = t.max_intervals {
                ck.count("grid.refinement.max_intervals", x, 2, MAX_INTERVALS)?;
                r.max_intervals = x;
            }
            Some(r)
        }
    };
    if let Some(on) = grid.error_estimate {
        s.error_estimate = on;
    }
    solver_keys(solver, &mut s, ck)?;
    if let Some(sm) = smoothing {
        s.smoothing = Some(smoothing_settings(sm, ck)?);
    }
    Ok(s)
}

fn solver_keys(solver: &SolverSpec, s: &mut SolveSettings, ck: &Checker<'_>) -> Result<(), SpecError> {
    if let Some(x) = solver.scp_tolerance {
        ck.scalar("solver.scp_tolerance", x, |x| x > 0.0 && x < 1.0, "in (0, 1)")?;
        s.scp_tolerance = x;
    }
    if let Some(x) = solver.scp_max_iterations {
        ck.count("solver.scp_max_iterations", x, 1, 10_000)?;
        s.scp_max_iterations = x;
    }
    if let Some(x) = solver.max_clarabel_iterations {
        ck.count("solver.max_clarabel_iterations", x as usize, 1, 100_000)?;
        s.max_clarabel_iterations = x;
    }
    if let Some(x) = solver.solver_tolerance {
        ck.scalar("solver.solver_tolerance", x, |x| x > 0.0 && x < 1.0, "in (0, 1)")?;
        s.solver_tolerance = x;
    }
    if let Some(x) = solver.accept_almost_solved {
        s.accept_almost_solved = x;
    }
    if let Some(x) = solver.feasibility_tolerance {
        ck.scalar("solver.feasibility_tolerance", x, |x| x > 0.0, "> 0")?;
        s.feasibility_tolerance = x;
    }
    Ok(())
}

fn smoothing_settings(sm: &SmoothingSpec, ck: &Checker<'_>) -> Result<SmoothingSettings, SpecError> {
    let mut out = SmoothingSettings::default();
    if let Some(x) = sm.time_slack {
        // T ≤ (1 + slack)·T*: more than doubling the time is not smoothing a minimum-time profile
        ck.scalar("smoothing.time_slack", x, |x| x > 0.0 && x <= 1.0, "in (0, 1] (at most T = 2·T*)")?;
        out.epsilon = x;
    }
    if let Some(x) = sm.weight_acceleration {
        ck.scalar("smoothing.weight_acceleration", x, |x| x >= 0.0, "≥ 0")?;
        out.weight_acceleration = x;
    }
    if let Some(x) = sm.weight_input {
        ck.scalar("smoothing.weight_input", x, |x| x >= 0.0, "≥ 0")?;
        out.weight_input = x;
    }
    if let Some(x) = sm.max_iterations {
        ck.count("smoothing.max_iterations", x, 1, 1000)?;
        out.max_iterations = x;
    }
    Ok(out)
}
