//! Joint limits read from the URDF's `<limit>`: velocity limits (the library's
//! [`VelocityLimits`] rows) and position ranges. URDF has no acceleration limits: give them
//! with [`crate::models::AccelerationLimits`].

use std::sync::Arc;

use super::error::RobotError;
use super::model::{JointLimits, RobotModel};
use crate::models::VelocityLimits;
use crate::rows::{Constraint, PathPoint, Row, RowKind, RowLabel};

/// `|q̇_i| ≤ <limit velocity>` (rad/s or m/s) for every chain joint; an error names the first
/// joint without a positive one.
pub fn urdf_velocity_limits(model: &RobotModel) -> Result<VelocityLimits, RobotError> {
    let qd_max = urdf_limit(model, "velocity", |l| l.velocity)?;
    VelocityLimits::new(qd_max).map_err(|e| RobotError::BadLimit { what: "velocity limits", reason: e.to_string() })
}

/// One `<limit>` attribute of every chain joint, each finite and positive (else an error
/// names the joint).
pub(crate) fn urdf_limit(
    model: &RobotModel,
    attribute: &'static str,
    get: fn(&JointLimits) -> f64,
) -> Result<Vec<f64>, RobotError> {
    let check = |(i, j): (usize, &super::model::ChainJoint)| {
        let value = get(&j.limits);
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(RobotError::MissingLimit { joint: j.name.clone(), index: i + 1, attribute, value })
        }
    };
    model.joints.iter().enumerate().map(check).collect()
}

/// The path stays inside the joint ranges `<limit lower upper>`: rows `lower ≤ q_i ≤ upper`
/// that do not depend on the motion (`m = c = d = 0`, `g = f_i(s)`), so the solver's
/// pre-check reports a path leaving its range with `s` and the joint. Continuous joints have
/// no range (`±∞`). Kind `Other`, joint index = joint.
#[derive(Clone, Debug)]
pub struct JointRanges {
    model: Arc<RobotModel>,
}

impl JointRanges {
    /// The ranges of `model`; an error names a revolute or prismatic joint whose
    /// `lower < upper` does not hold (URDF requires both for them).
    pub fn from_urdf(model: Arc<RobotModel>) -> Result<Self, RobotError> {
        for (i, j) in model.joints.iter().enumerate() {
            let (lo, hi) = (j.limits.lower, j.limits.upper);
            if lo.is_nan() || hi.is_nan() || lo >= hi {
                return Err(RobotError::MissingLimit {
                    joint: j.name.clone(),
                    index: i + 1,
                    attribute: "lower/upper",
                    value: hi - lo,
                });
            }
        }
        Ok(Self { model })
    }
}

impl Constraint for JointRanges {
    /// Its rows do not involve the motion (`m = c = d = 0`): none limits `b`.
    fn b_only_rows(&self, _: &PathPoint<'_>, _: &mut Vec<Row>) {}

    fn num_rows(&self) -> usize {
        self.model.dof()
    }

    fn rows(&self, p: &PathPoint<'_>, out: &mut Vec<Row>) {
        for (i, j) in self.model.joints.iter().enumerate() {
            out.push(Row {
                m: 0.0,
                c: 0.0,
                d: 0.0,
                g: p.q.get(i).copied().unwrap_or(f64::NAN),
                lo: j.limits.lower,
                hi: j.limits.upper,
                label: RowLabel { kind: RowKind::Position, joint: i },
            });
        }
    }

    fn dof(&self) -> Option<usize> {
        Some(self.model.dof())
    }

    fn name(&self) -> &str {
        "joint ranges"
    }
}
