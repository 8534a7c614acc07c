//! Checks before any solve: the settings, the problem (models, dimensions, boundary speeds),
//! a user's grid, the path and the rows, each error naming what and where.

use super::{rules, SolveSettings};
use crate::error::SolveError;
use crate::problem::Problem;
use crate::rows::GridRows;

pub(super) fn validate_settings(st: &SolveSettings) -> Result<(), SolveError> {
    count(&rules::INTERVALS, st.intervals)?;
    count(&rules::DENSE_FACTOR, st.dense_factor)?;
    real(&rules::SCP_TOLERANCE, st.scp_tolerance)?;
    real(&rules::SOLVER_TOLERANCE, st.solver_tolerance)?;
    real(&rules::FEASIBILITY_TOLERANCE, st.feasibility_tolerance)?;
    count(&rules::SCP_MAX_ITERATIONS, st.scp_max_iterations)?;
    count(&rules::MAX_CLARABEL_ITERATIONS, st.max_clarabel_iterations as usize)?;
    if let Some(rf) = st.refinement {
        real(&rules::REFINEMENT_TARGET, rf.target)?;
        count(&rules::REFINEMENT_MAX_ROUNDS, rf.max_rounds)?;
        count(&rules::REFINEMENT_MAX_INTERVALS, rf.max_intervals)?;
    }
    if let Some(sm) = st.smoothing {
        real(&rules::SMOOTHING_EPSILON, sm.epsilon)?;
        real(&rules::SMOOTHING_WEIGHT_ACCELERATION, sm.weight_acceleration)?;
        real(&rules::SMOOTHING_WEIGHT_INPUT, sm.weight_input)?;
        if sm.weight_acceleration + sm.weight_input == 0.0 {
            let reason = rules::SMOOTHING_WEIGHTS_BOTH_ZERO.into();
            return Err(SolveError::InvalidSettings { name: "smoothing weights", reason });
        }
        count(&rules::SMOOTHING_MAX_ITERATIONS, sm.max_iterations)?;
    }
    Ok(())
}

fn real(rule: &rules::Real, x: f64) -> Result<(), SolveError> {
    if rule.admits(x) {
        return Ok(());
    }
    Err(SolveError::InvalidSettings { name: rule.name, reason: format!("is {x:?}; must be {}", rule.range()) })
}

fn count(rule: &rules::Count, n: usize) -> Result<(), SolveError> {
    match rule.refusal(n as i128) {
        Some(reason) => Err(SolveError::InvalidSettings { name: rule.name, reason }),
        None => Ok(()),
    }
}

/// Model errors, dimensions, boundary speeds; returns `(b_0, b_N)`.
pub(super) fn validate_problem(p: &Problem) -> Result<(f64, f64), SolveError> {
    if let Some((name, e)) = p.model_error() {
        return Err(SolveError::Model { constraint: name.clone(), source: e.clone() });
    }
    let dof = p.path().dof();
    for c in p.constraints() {
        if let Some(found) = c.dof() {
            if found != dof {
                return Err(SolveError::DimensionMismatch { constraint: c.name().to_string(), expected: dof, found });
            }
        }
    }
    let (sd0, sdn) = p.boundary();
    for (name, v) in [("sd_start", sd0), ("sd_end", sdn)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(SolveError::BoundarySpeed { name, value: v });
        }
    }
    Ok((sd0 * sd0, sdn * sdn))
}

/// A user's grid: at least 2 points, finite, strictly increasing, inside the path's range,
/// the path finite at every node.
pub(super) fn validate_grid(p: &Problem, s: &[f64]) -> Result<(), SolveError> {
    let bad = |reason: String| Err(SolveError::InvalidSettings { name: "grid", reason });
    if s.len() < 2 {
        return bad(format!("needs at least 2 points, got {}", s.len()));
    }
    let (s0, sf) = p.path().s_range();
    for (k, &sk) in s.iter().enumerate() {
        if !sk.is_finite() || sk < s0 || sk > sf {
            return bad(format!("point {k} (s = {sk}) is not finite or outside the path's range [{s0}, {sf}]"));
        }
        if k > 0 && sk <= s[k - 1] {
            return bad(format!("point {k} (s = {sk}) is not above point {} (s = {})", k - 1, s[k - 1]));
        }
    }
    path_finite_at(p, s)
}

pub(super) fn path_finite_at(p: &Problem, s: &[f64]) -> Result<(), SolveError> {
    let dof = p.path().dof();
    let (mut q, mut dq, mut ddq) = (vec![0.0; dof], vec![0.0; dof], vec![0.0; dof]);
    for &sk in s {
        p.path().eval(sk, &mut q, &mut dq, &mut ddq);
        if q.iter().chain(&dq).chain(&ddq).any(|v| !v.is_finite()) {
            return Err(SolveError::PathNonFinite { s: sk });
        }
    }
    Ok(())
}

/// Finite coefficients, ordered bounds, and the joint of every row one of the path's `dof`.
pub(super) fn validate_rows(rows: &GridRows, dof: usize) -> Result<(), SolveError> {
    for (k, &sk) in rows.s.iter().enumerate() {
        for r in rows.node(k) {
            let bad = |reason: String| Err(SolveError::BadRow { s: sk, index: k, label: r.label, reason });
            if r.label.joint().is_some_and(|j| j >= dof) {
                return bad(format!("the row is on joint q{}, but the path has {dof} joints", r.label.joint + 1));
            }
            if ![r.m, r.c, r.d, r.g].iter().all(|v| v.is_finite()) {
                return bad(format!("non-finite coefficient (m {}, c {}, d {}, g {})", r.m, r.c, r.d, r.g));
            }
            if r.lo.is_nan() || r.hi.is_nan() || r.lo == f64::INFINITY || r.hi == f64::NEG_INFINITY {
                return bad(format!("bad bounds [{}, {}]", r.lo, r.hi));
            }
            if r.lo >= r.hi {
                return bad(format!("lower bound {} is not below upper bound {}", r.lo, r.hi));
            }
        }
    }
    if let Some(k) = rows.chord_caps.iter().position(|c| c.is_some_and(|c| c.b.is_nan())) {
        return Err(SolveError::Infeasible {
            s: rows.s[k],
            index: k,
            label: None,
            reason: "the velocity limit between the nodes is NaN".into(),
        });
    }
    Ok(())
}
