//! Torque limits by inverse dynamics (DESIGN.md, thesis eq. 2.14–2.15): with `q = f(s)`,
//! `q̇ = f' √b`, `q̈ = f' a + f'' b`, the joint torques are
//! `τ = m·a + c·b + d·√b + g` with `m = M f'`, `c = M f'' + C(q, f') f'`, `d = D f'`,
//! `g = g(q) + F_c sign(f')` (`C` is quadratic in the speed, so `C(q, f'√b) f'√b = b·C(q, f') f'`;
//! Coulomb friction takes the sign of the path direction, `q̇ = f'√b` with `b > 0`).
//! Per point one configuration and one fused pass ([`RobotModel::path_torque_terms`]) of three
//! RNEAs: `m = RNEA(q, 0, f')` and `c = RNEA(q, f', f'')` without gravity, `g(q) = RNEA(q, 0, 0)`.

use std::sync::Arc;

use super::dynamics::sign;
use super::error::RobotError;
use super::limits::urdf_limit;
use super::model::RobotModel;
use super::shared::SharedModel;
use crate::rows::{Constraint, PathPoint, Row, RowKind, RowLabel};

/// `|τ_i| ≤ τmax_i` (N·m or N) on every joint of a [`RobotModel`], friction from its URDF.
#[derive(Clone, Debug)]
pub struct TorqueLimits {
    shared: SharedModel,
    tau_max: Vec<f64>,
}

impl TorqueLimits {
    /// Bounds from the URDF's `<limit effort>`; an error names the first joint without one.
    pub fn from_urdf(model: Arc<RobotModel>) -> Result<Self, RobotError> {
        let tau_max = urdf_limit(&model, "effort", |l| l.effort)?;
        Ok(Self { shared: SharedModel::new(model), tau_max })
    }

    /// Bounds `tau_max` (N·m or N, one per joint, finite and positive) given by the caller.
    pub fn new(model: Arc<RobotModel>, tau_max: Vec<f64>) -> Result<Self, RobotError> {
        if tau_max.len() != model.dof() {
            let reason = format!("{} values for {} joints", tau_max.len(), model.dof());
            return Err(RobotError::BadLimit { what: "torque limits", reason });
        }
        if let Some(i) = tau_max.iter().position(|t| !(t.is_finite() && *t > 0.0)) {
            let reason = format!("q{} = {} N·m must be finite and positive", i + 1, tau_max[i]);
            return Err(RobotError::BadLimit { what: "torque limits", reason });
        }
        Ok(Self { shared: SharedModel::new(model), tau_max })
    }

    /// The model.
    pub fn model(&self) -> &Arc<RobotModel> {
        &self.shared.model
    }

    /// The bounds `τmax` (N·m or N).
    pub fn tau_max(&self) -> &[f64] {
        &self.tau_max
    }
}

impl Constraint for TorqueLimits {
    /// Its rows involve `a` through `m = f'`-weighted terms: none limits `b` alone between
    /// the nodes (only where `f' = 0` exactly, which the nodes' own rows cover), so the
    /// chord sampling skips them.
    fn b_only_rows(&self, _: &PathPoint<'_>, _: &mut Vec<Row>) {}

    fn num_rows(&self) -> usize {
        self.tau_max.len()
    }

    fn rows(&self, p: &PathPoint<'_>, out: &mut Vec<Row>) {
        let n = self.tau_max.len();
        if p.q.len() < n || p.dq.len() < n || p.ddq.len() < n {
            // the solver checks dof() first; NaN rows are reported there, never a panic here
            out.extend((0..n).map(|i| nan_row(i, self.tau_max[i])));
            return;
        }
        self.shared.with(|model, ws| {
            model.set_configuration(ws, p.q);
            let [mut m, mut c, mut g] = std::mem::take(&mut ws.rows);
            model.path_torque_terms(ws, p.dq, p.ddq, &mut m, &mut c, &mut g);
            for (i, j) in model.joints.iter().enumerate() {
                out.push(Row {
                    m: m[i],
                    c: c[i],
                    d: j.limits.damping * p.dq[i],
                    g: g[i] + j.limits.friction * sign(p.dq[i]),
                    lo: -self.tau_max[i],
                    hi: self.tau_max[i],
                    label: RowLabel { kind: RowKind::Input, joint: i },
                });
            }
            ws.rows = [m, c, g];
        });
    }

    fn dof(&self) -> Option<usize> {
        Some(self.tau_max.len())
    }

    fn name(&self) -> &str {
        "URDF torque limits"
    }
}

fn nan_row(joint: usize, bound: f64) -> Row {
    Row {
        m: f64::NAN,
        c: f64::NAN,
        d: 0.0,
        g: 0.0,
        lo: -bound,
        hi: bound,
        label: RowLabel { kind: RowKind::Input, joint },
    }
}
