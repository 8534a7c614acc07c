//! The smoothing stage (thesis §4.3): `T ≤ (1+ε)·T*` and the quadratic roughness objective,
//! with the SCP restrictions where `d ≠ 0`.

use super::time_optimal::{convex, Run};
use super::{SmoothingSettings, SolveSettings};
use crate::error::SolveError;
use crate::rows::GridRows;
use crate::scp;
use crate::smooth;
use crate::socp::{self, Intervals, Stage};
use crate::solution::{SolveStatus, SolverIterations};

/// The smoothing stage from the time-optimal `b_opt` with `T ≤ (1+ε)·T*`.
pub(super) fn smoothing(
    rows: &GridRows,
    b_opt: &[f64],
    t_opt: f64,
    sm: &SmoothingSettings,
    st: &SolveSettings,
    it: &mut SolverIterations,
) -> Result<(Vec<f64>, SolveStatus), SolveError> {
    let n = rows.intervals();
    let (b0, bn) = (b_opt[0], b_opt[n]);
    let has_d = rows.has_sqrt_terms();
    let run = Run { rows, b0, bn, st };
    let mut lin = scp::next_point(b_opt, &vec![1.0; n + 1]);
    let mut iv = Intervals::default();
    let mut best = b_opt.to_vec();
    let mut obj_prev = f64::INFINITY;
    let mut worst = SolveStatus::Solved;
    for i in 1..=sm.max_iterations {
        let quad = smooth::objective(rows, &lin, b_opt, sm.weight_acceleration, sm.weight_input);
        let stage = Stage { t_max: Some((1.0 + sm.epsilon) * t_opt), quadratic: Some(quad.clone()) };
        let (b, status, k) = convex(&run, &lin, &stage, i, &mut iv, "smoothing-stage")?;
        worst = if status == SolveStatus::Solved { worst } else { status };
        it.smoothing = i;
        it.clarabel_total += k;
        let obj = quad_value(&quad, &b);
        best = b;
        if !has_d || (obj_prev - obj).abs() <= st.scp_tolerance.max(1e-6) * obj.abs().max(1e-300) {
            break;
        }
        obj_prev = obj;
        lin = scp::next_point(&best, &lin);
    }
    Ok((best, worst))
}

fn quad_value(q: &socp::Quadratic, b: &[f64]) -> f64 {
    q.terms
        .iter()
        .map(|&(first, l, l0, w)| {
            let v: f64 = l.iter().enumerate().map(|(o, &c)| b.get(first + o).map_or(0.0, |bk| c * bk)).sum();
            w * (v + l0).powi(2)
        })
        .sum()
}
