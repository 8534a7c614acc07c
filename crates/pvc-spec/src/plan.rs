//! A problem's plan file (docs/plan-format.md): which model the plan carries, chosen once
//! here for every face (`pvc-cli solve --plan`, Python's `Result.write_plan`, the driver
//! example), and the bytes written by pvc-opt's one writer.
//!
//! A plan carries the model the online side bounds and feeds forward with: the thesis's
//! joint models `K u = T q̈ + q̇` (`joint_models`, or a diagonal `linear` model `m q̈ + d q̇ = τ`
//! as `K = 1/d`, `T = m/d` with `u = τ` in its own unit, as the simulation reads it) or, for
//! a kinematic-only problem, the joint acceleration limits (`acceleration_limits`, a double
//! integrator). A coupled `linear` model or a URDF robot has no plan representation yet and
//! is refused before any solve.

use std::sync::Arc;

use pvc_core::path::PathEval;
use pvc_opt::models::{AccelerationLimits, JointModels};
use pvc_opt::plan_writer::{write_plan, PlanPath, PlanWriteError};
use pvc_opt::{Problem, Solution};

use crate::constraints::{Dynamics, Inputs, Lowered};
use crate::path::JointPath;
use crate::simulate::joint_parameters;
use crate::{Spec, SpecError};

/// The model block of a plan, owned.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanModel {
    /// The thesis's joint models with their input limits (rad/s).
    JointModels(JointModels),
    /// Joint acceleration limits (rad/s²), for a problem without a dynamics model.
    JointAcceleration(AccelerationLimits),
}

/// Why a problem's model cannot go into a plan (the message names the model).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanModelError {
    /// The problem's dynamics model has no plan representation.
    #[error(
        "a plan carries joint models (joint_models, or a diagonal linear model) or, without a \
         model, acceleration limits; this problem's `{0}` model cannot be written to a plan"
    )]
    Unsupported(&'static str),
    /// Neither a dynamics model nor acceleration limits.
    #[error(
        "a plan needs a joint_models constraint or, for a kinematic-only problem, an \
         acceleration_limits constraint (the online side's bounds); this problem has neither"
    )]
    NoModel,
}

impl Dynamics {
    /// The model's name in the problem format (`kind = "…"`).
    fn kind_name(&self) -> &'static str {
        match self {
            Dynamics::JointModels { .. } => "joint_models",
            Dynamics::Linear { .. } => "linear",
            Dynamics::Robot { .. } => "robot",
        }
    }
}

impl PlanModel {
    /// The plan model of lowered constraints: the joint models if the problem has them, else
    /// the acceleration limits of a kinematic-only problem.
    pub fn of(lowered: &Lowered) -> Result<Self, PlanModelError> {
        match (&lowered.dynamics, &lowered.inputs, &lowered.accelerations) {
            (Some(d), Some(Inputs { min, max, .. }), _) => match joint_parameters(d) {
                Some((k, t)) => Ok(Self::JointModels(JointModels { k, t, u_min: min.clone(), u_max: max.clone() })),
                None => Err(PlanModelError::Unsupported(d.kind_name())),
            },
            (Some(d), None, _) => Err(PlanModelError::Unsupported(d.kind_name())),
            (None, _, Some((lo, hi))) => {
                Ok(Self::JointAcceleration(AccelerationLimits { qdd_min: lo.clone(), qdd_max: hi.clone() }))
            }
            (None, _, None) => Err(PlanModelError::NoModel),
        }
    }

    fn writer_model(&self) -> pvc_opt::plan_writer::PlanModel<'_> {
        match self {
            Self::JointModels(m) => pvc_opt::plan_writer::PlanModel::JointModels(m),
            Self::JointAcceleration(a) => pvc_opt::plan_writer::PlanModel::JointAcceleration(a),
        }
    }
}

/// The plan bytes of `solution`, solved for `path` (the solver's problem was built on it),
/// carrying `model`. The one call every face writes plans with.
pub fn plan_bytes(path: &JointPath, solution: &Solution, model: &PlanModel) -> Result<Vec<u8>, PlanWriteError> {
    let problem = Problem::new(Arc::new(path.clone()) as Arc<dyn PathEval + Send + Sync>);
    let plan_path = match path {
        JointPath::Line(l) => PlanPath::Line(l),
        JointPath::Spline(s) => PlanPath::Spline(s),
    };
    write_plan(solution, &problem, plan_path, model.writer_model())
}

impl Spec {
    /// The model this problem's plan carries; the error is located at the model's
    /// constraint. Checked before solving, so that `--plan` on a problem it cannot serve
    /// fails before any work.
    pub fn plan_model(&self) -> Result<PlanModel, SpecError> {
        PlanModel::of(&self.lowered).map_err(|e| {
            let at = self
                .tables
                .constraints
                .iter()
                .position(|c| !matches!(c.kind(), "velocity_limits" | "acceleration_limits" | "user_rows"));
            let key = at.map_or_else(|| "constraint".to_string(), |i| format!("constraint[{}].kind", i + 1));
            self.locator.error(&key, e.to_string())
        })
    }

    /// The plan file's bytes for `solution` (a solve of this problem) carrying `model`
    /// (from [`Spec::plan_model`]).
    pub fn plan_bytes(&self, solution: &Solution, model: &PlanModel) -> Result<Vec<u8>, PlanWriteError> {
        plan_bytes(&self.path.path, solution, model)
    }
}

/// Largest plan file read (bytes): the largest the format allows (docs/plan-format.md's
/// limits on joints, segments and profile points), checked before reading.
pub fn max_plan_bytes() -> u64 {
    use pvc_core::plan::format::{payload_values, ModelKind, HEADER_LEN, MAX_PROFILE_POINTS, MAX_SEGMENTS};
    let values =
        payload_values(pvc_core::MAX_DOF, MAX_SEGMENTS as usize, MAX_PROFILE_POINTS as usize, ModelKind::JointModels);
    values.map_or(u64::MAX, |v| (HEADER_LEN + 8 * v) as u64)
}

/// Why a plan file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadPlanError {
    /// The file could not be read, or is larger than any plan can be ([`max_plan_bytes`]).
    #[error(transparent)]
    Read(#[from] pvc_io::IoError),
    /// Refused by pvc-core's loader (corrupted, truncated, wrong version, bad value).
    #[error("plan file {}: invalid plan: {error}", file.display())]
    Invalid {
        /// The file.
        file: std::path::PathBuf,
        /// The loader's reason.
        error: pvc_core::plan::PlanError,
    },
}

/// Reads `file` (size checked before reading) and validates it with pvc-core's loader;
/// returns the bytes and the plan's header.
pub fn read_plan_file(file: &std::path::Path) -> Result<(Vec<u8>, pvc_core::plan::PlanSummary), ReadPlanError> {
    let bytes = pvc_io::read_bytes(file, "plan file", max_plan_bytes())?;
    let summary = pvc_core::plan::Plan::parse(&bytes)
        .map_err(|error| ReadPlanError::Invalid { file: file.to_path_buf(), error })?
        .summary();
    Ok((bytes, summary))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_largest_plan_is_the_format_limits_in_bytes() {
        // header 64 B; breaks m + 1, coefficients 4 m n, profile 3 P, joint models 4 n values
        let (m, n, p) = (1_000_000u64, 12u64, 1_000_000u64);
        assert_eq!(max_plan_bytes(), 64 + 8 * ((m + 1) + 4 * m * n + 3 * p + 4 * n));
    }

    #[test]
    fn a_file_larger_than_any_plan_is_refused_before_reading() {
        let file = tempfile::NamedTempFile::new().unwrap();
        file.as_file().set_len(max_plan_bytes() + 1).unwrap(); // sparse: nothing is written
        let e = read_plan_file(file.path()).unwrap_err();
        assert!(
            matches!(&e, ReadPlanError::Read(pvc_io::IoError::TooLarge { limit, .. }) if *limit == max_plan_bytes()),
            "{e}"
        );
    }

    #[test]
    fn an_empty_file_is_refused_by_the_loader() {
        let file = tempfile::NamedTempFile::new().unwrap();
        let e = read_plan_file(file.path()).unwrap_err();
        assert!(matches!(e, ReadPlanError::Invalid { error: pvc_core::plan::PlanError::Truncated { .. }, .. }), "{e}");
    }
}
