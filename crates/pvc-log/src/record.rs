//! From the closed loop's per-period [`StepRecord`] to the messages of the layout: the one
//! mapping used by the CLI and the Python package, so both write the same fields.

use pvc_core::closed_loop::StepRecord;
use pvc_core::pvc::Reason;

use crate::topics::{Joints, PvcState, TcpError};

/// The name of a PVC reason as logged in `/pvc/state.reason` (snake case): the core's own
/// [`Reason::as_str`], so logs, the CLI and Python all spell it the same.
pub fn reason_name(r: Reason) -> &'static str {
    r.as_str()
}

/// `x` mapped affinely from `[lo, hi]` to `[−1, 1]` (unchanged when a limit is infinite).
pub fn normalize(x: f64, lo: f64, hi: f64) -> f64 {
    if lo.is_finite() && hi.is_finite() && hi > lo {
        (2.0 * x - (hi + lo)) / (hi - lo)
    } else {
        x
    }
}

/// `/pvc/state` of one period.
pub fn state_message(r: &StepRecord) -> PvcState {
    let o = &r.pvc;
    PvcState {
        t: r.t,
        sigma: o.sigma,
        sigma_dot: o.sigma_dot,
        sigma_ddot: o.sigma_ddot,
        gamma: o.gamma,
        u: o.u,
        sigma_ddot_min: o.lower,
        sigma_ddot_max: o.upper,
        v1_nominal: o.v1,
        v2_nominal: o.v2,
        limits_active: o.limits_active,
        reason: reason_name(o.reason).into(),
    }
}

/// `/joints` of one period; `lo`, `hi` are the input limits (one per joint).
pub fn joints_message(r: &StepRecord, lo: &[f64], hi: &[f64]) -> Joints {
    let n = r.dof.min(lo.len()).min(hi.len());
    Joints {
        t: r.t,
        sigma: r.sigma,
        q_ref: r.q_ref[..n].to_vec(),
        q: r.q[..n].to_vec(),
        dq_ref: r.qd_ref[..n].to_vec(),
        dq: r.qd[..n].to_vec(),
        error: (0..n).map(|j| r.q_ref[j] - r.q[j]).collect(),
        input: r.tau[..n].to_vec(),
        input_min: lo[..n].to_vec(),
        input_max: hi[..n].to_vec(),
        input_normalized: (0..n).map(|j| normalize(r.tau[j], lo[j], hi[j])).collect(),
    }
}

/// `/tcp_error` of one period (m), when the loop has kinematics.
pub fn tcp_message(r: &StepRecord) -> Option<TcpError> {
    r.tcp_error_mm.map(|e| {
        let [x, y, z] = e.map(|v| v * 1e-3);
        TcpError { t: r.t, sigma: r.sigma, x, y, z, norm: (x * x + y * y + z * z).sqrt() }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalize_maps_the_limits_to_minus_one_and_one() {
        assert_eq!(normalize(-0.2, -0.2, 0.6), -1.0);
        assert_eq!(normalize(0.6, -0.2, 0.6), 1.0);
        assert!(normalize(0.2, -0.2, 0.6).abs() < 1e-15);
        assert_eq!(normalize(3.0, f64::NEG_INFINITY, 1.0), 3.0);
    }
}
