//! `[grid]`, `[solver]` and `[smoothing]` lowered into pvc-opt's `SolveSettings`: every key
//! left out keeps `SolveSettings::default()` (and `SmoothingSettings::default()`,
//! `RefinementSettings::default()`), so a default exists only there; every key is checked by
//! its rule in `pvc_opt::solve::rules` (the library's), within the limits of pvc-io.

use pvc_opt::solve::rules;
use pvc_opt::{RefinementSettings, SmoothingSettings, SolveSettings};

use crate::check::Checker;
use crate::error::SpecError;
use crate::schema::{GridSpec, RefinementSpec, SmoothingSpec, SolverSpec};

/// Most grid intervals a problem may ask for, before or after refinement: pvc-io's
/// documented limit (docs/robustness.md has the measurement behind it).
pub use pvc_io::limits::MAX_INTERVALS;

/// Largest `dense_factor` (the check evaluates every row `N × dense_factor` times): the
/// library's rule, the same in every face.
pub use rules::MAX_DENSE_FACTOR;

/// The solver settings of a problem.
pub fn solve_settings(
    grid: &GridSpec,
    solver: &SolverSpec,
    smoothing: Option<&SmoothingSpec>,
    ck: &Checker<'_>,
) -> Result<SolveSettings, SpecError> {
    let mut s = SolveSettings::default();
    if let Some(n) = grid.intervals {
        intervals(ck, "grid.intervals", n)?;
        s.intervals = n;
    }
    if let Some(b) = grid.backend {
        s.backend = b;
    }
    if let Some(d) = grid.discretisation {
        s.discretisation = d;
    }
    if let Some(f) = grid.dense_factor {
        ck.count_setting("grid.dense_factor", &rules::DENSE_FACTOR, f as i128)?;
        s.dense_factor = f;
    }
    s.refinement = match &grid.refinement {
        None => s.refinement,
        Some(RefinementSpec::Switch(on)) => on.then(RefinementSettings::default),
        Some(RefinementSpec::Settings(t)) => {
            let mut r = RefinementSettings::default();
            if let Some(x) = t.target {
                ck.real_setting("grid.refinement.target", &rules::REFINEMENT_TARGET, x)?;
                r.target = x;
            }
            if let Some(x) = t.max_rounds {
                ck.count_setting("grid.refinement.max_rounds", &rules::REFINEMENT_MAX_ROUNDS, x as i128)?;
                r.max_rounds = x;
            }
            if let Some(x) = t.max_intervals {
                let rule = rules::REFINEMENT_MAX_INTERVALS.capped(MAX_INTERVALS);
                ck.count_setting("grid.refinement.max_intervals", &rule, x as i128)?;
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
        ck.real_setting("solver.scp_tolerance", &rules::SCP_TOLERANCE, x)?;
        s.scp_tolerance = x;
    }
    if let Some(x) = solver.scp_max_iterations {
        ck.count_setting("solver.scp_max_iterations", &rules::SCP_MAX_ITERATIONS, x as i128)?;
        s.scp_max_iterations = x;
    }
    if let Some(x) = solver.max_clarabel_iterations {
        ck.count_setting("solver.max_clarabel_iterations", &rules::MAX_CLARABEL_ITERATIONS, x.into())?;
        s.max_clarabel_iterations = x;
    }
    if let Some(x) = solver.solver_tolerance {
        ck.real_setting("solver.solver_tolerance", &rules::SOLVER_TOLERANCE, x)?;
        s.solver_tolerance = x;
    }
    if let Some(x) = solver.accept_almost_solved {
        s.accept_almost_solved = x;
    }
    if let Some(x) = solver.feasibility_tolerance {
        ck.real_setting("solver.feasibility_tolerance", &rules::FEASIBILITY_TOLERANCE, x)?;
        s.feasibility_tolerance = x;
    }
    Ok(())
}

fn smoothing_settings(sm: &SmoothingSpec, ck: &Checker<'_>) -> Result<SmoothingSettings, SpecError> {
    let mut out = SmoothingSettings::default();
    if let Some(x) = sm.time_slack {
        ck.real_setting("smoothing.time_slack", &rules::SMOOTHING_EPSILON, x)?;
        out.epsilon = x;
    }
    if let Some(x) = sm.weight_acceleration {
        ck.real_setting("smoothing.weight_acceleration", &rules::SMOOTHING_WEIGHT_ACCELERATION, x)?;
        out.weight_acceleration = x;
    }
    if let Some(x) = sm.weight_input {
        ck.real_setting("smoothing.weight_input", &rules::SMOOTHING_WEIGHT_INPUT, x)?;
        out.weight_input = x;
    }
    if let Some(x) = sm.max_iterations {
        ck.count_setting("smoothing.max_iterations", &rules::SMOOTHING_MAX_ITERATIONS, x as i128)?;
        out.max_iterations = x;
    }
    if out.weight_acceleration + out.weight_input == 0.0 {
        let key = if sm.weight_input.is_some() { "smoothing.weight_input" } else { "smoothing.weight_acceleration" };
        return Err(ck.error(key, rules::SMOOTHING_WEIGHTS_BOTH_ZERO));
    }
    Ok(out)
}

/// `grid.intervals` (or `--intervals`): the library's rule, within [`MAX_INTERVALS`], checked
/// before the grid is allocated.
pub fn intervals(ck: &Checker<'_>, key: &str, n: usize) -> Result<(), SpecError> {
    ck.count_setting(key, &rules::INTERVALS.capped(MAX_INTERVALS), n as i128)
}
