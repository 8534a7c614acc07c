//! [`Line`]: the straight joint-space line between two configurations, over `s ∈ [0, 1]`.
//!
//! `f(s) = q0 + s (q1 − q0)`, `f' = q1 − q0`, `f'' = 0`: the simplest path, and the one the
//! thesis's 2-axis example uses (`f(s) = [4, 1]·s`, eq. 2.9).

use pvc_core::path::PathEval;

use super::PathError;

/// Straight line from `q0` to `q1` (rad) over `s ∈ [0, 1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    q0: Vec<f64>,
    q1: Vec<f64>,
    delta: Vec<f64>,
}

impl Line {
    /// The line from `q0` to `q1`. Errors: [`PathError::ZeroDof`],
    /// [`PathError::DimensionMismatch`], [`PathError::NonFinite`] (row 0 is `q0`, row 1
    /// `q1`), [`PathError::RepeatedWaypoint`] with `index: 1` when `q0 == q1`.
    pub fn new(q0: &[f64], q1: &[f64]) -> Result<Self, PathError> {
        if q0.is_empty() {
            return Err(PathError::ZeroDof);
        }
        if q1.len() != q0.len() {
            return Err(PathError::DimensionMismatch { what: "line end q1", expected: q0.len(), got: q1.len() });
        }
        for (row, q) in [(0, q0), (1, q1)] {
            if let Some(joint) = q.iter().position(|x| !x.is_finite()) {
                return Err(PathError::NonFinite { row, joint });
            }
        }
        let delta: Vec<f64> = q0.iter().zip(q1).map(|(a, b)| b - a).collect();
        if delta.iter().all(|&d| d == 0.0) {
            return Err(PathError::RepeatedWaypoint { index: 1 });
        }
        Ok(Self { q0: q0.to_vec(), q1: q1.to_vec(), delta })
    }

    /// Start configuration `f(0)` (rad).
    pub fn start(&self) -> &[f64] {
        &self.q0
    }

    /// End configuration `f(1)` (rad).
    pub fn end(&self) -> &[f64] {
        &self.q1
    }

    /// `f' = q1 − q0` (rad per unit of `s`).
    pub fn direction(&self) -> &[f64] {
        &self.delta
    }
}

impl PathEval for Line {
    fn dof(&self) -> usize {
        self.q0.len()
    }

    fn s_range(&self) -> (f64, f64) {
        (0.0, 1.0)
    }

    fn eval(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        let s = if s.is_nan() { 0.0 } else { s.clamp(0.0, 1.0) };
        // (1 − s) q0 + s q1 is exact at both ends, unlike q0 + s (q1 − q0)
        let rows = q.iter_mut().zip(dq.iter_mut()).zip(ddq.iter_mut());
        let ends = self.q0.iter().zip(&self.q1).zip(&self.delta);
        for (((q, dq), ddq), ((&q0, &q1), &d)) in rows.zip(ends) {
            *q = (1.0 - s) * q0 + s * q1;
            *dq = d;
            *ddq = 0.0;
        }
    }
}
