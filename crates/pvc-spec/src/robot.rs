//! The `[robot]` table: a URDF model with its tool frame (pvc-opt's [`RobotModel`]), and the
//! rules that tie it to the rest of the file — the `urdf_*`/`tool_*` constraints and the
//! `tool_line` path need it, the joint-space dynamics models (`joint_models`, `linear`) do
//! not go with it, and the path has the model's joints.
//!
//! A URDF error is located at `robot.urdf` and names the file and the URDF element (link or
//! joint name) through pvc-opt's [`RobotError`].

use std::sync::Arc;

use pvc_opt::models::VelocityLimits;
use pvc_opt::robot::{
    urdf_velocity_limits, JointRanges, RobotError, RobotModel, ToolAccelerationLimit, ToolFrame, ToolSpeedLimit,
    TorqueLimits,
};

use crate::check::Checker;
use crate::constraints::{Dynamics, Inputs, Lowered};
use crate::error::SpecError;
use crate::schema::{ConstraintSpec, PathSpec, RobotSpec};

/// Loads the `[robot]` model, if there is one; refuses the combinations it does not go with.
pub fn build(
    spec: Option<&RobotSpec>,
    path: &PathSpec,
    constraints: &[ConstraintSpec],
    ck: &Checker<'_>,
) -> Result<Option<Arc<RobotModel>>, SpecError> {
    check_combinations(spec.is_some(), path, constraints, ck)?;
    let Some(spec) = spec else { return Ok(None) };
    let offset = spec.tool_offset.unwrap_or_default();
    let rpy = spec.tool_rpy.unwrap_or_default();
    ck.finite("robot.tool_offset", &offset)?;
    ck.finite("robot.tool_rpy", &rpy)?;
    let file = ck.resolve(&spec.urdf);
    let tool = ToolFrame::link(&spec.tool).with_offset(offset, rpy);
    let model = RobotModel::from_urdf_file(&file, &tool).map_err(|e| {
        let key = if matches!(e, RobotError::UnknownLink { .. }) { "robot.tool" } else { "robot.urdf" };
        ck.error(key, format!("{}: {e}", file.display()))
    })?;
    Ok(Some(Arc::new(model)))
}

/// The path's joints must be the model's.
pub fn check_dof(model: Option<&RobotModel>, path_dof: usize, ck: &Checker<'_>) -> Result<(), SpecError> {
    match model {
        Some(m) if m.dof() != path_dof => {
            let names = m.joint_names().join(", ");
            Err(ck.error(
                "path",
                format!("has {path_dof} joints but the [robot]'s chain to the tool has {} ({names})", m.dof()),
            ))
        }
        _ => Ok(()),
    }
}

fn check_combinations(
    has_robot: bool,
    path: &PathSpec,
    constraints: &[ConstraintSpec],
    ck: &Checker<'_>,
) -> Result<(), SpecError> {
    if !has_robot && matches!(path, PathSpec::ToolLine { .. }) {
        return Err(ck.error("path.kind", "`tool_line` needs a [robot] table (urdf, tool) to run the tool along"));
    }
    for (i, c) in constraints.iter().enumerate() {
        let key = format!("constraint[{}].kind", i + 1);
        if !has_robot && c.needs_robot() {
            let m = format!("`{}` needs a [robot] table (urdf = \"…\", tool = \"link\")", c.kind());
            return Err(ck.error(&key, m));
        }
        if has_robot && matches!(c, ConstraintSpec::JointModels { .. } | ConstraintSpec::Linear { .. }) {
            let m = format!(
                "`{}` is a second dynamics model beside the [robot]'s URDF; use `urdf_torque` for the URDF's \
                 dynamics, or remove [robot]",
                c.kind()
            );
            return Err(ck.error(&key, m));
        }
    }
    Ok(())
}

/// Lowers one `urdf_*`/`tool_*` constraint (at `key`, `constraint[i]`) on `model` into `out`;
/// returns whether it is the dynamics model (`urdf_torque`).
pub(crate) fn lower(
    spec: &ConstraintSpec,
    model: &Arc<RobotModel>,
    key: &str,
    ck: &Checker<'_>,
    out: &mut Lowered,
) -> Result<bool, SpecError> {
    let k = |field: &str| format!("{key}.{field}");
    let err = |field: &'static str| move |e: RobotError| ck.error(&k(field), e.to_string());
    let n = model.dof();
    match spec {
        ConstraintSpec::UrdfTorque { scale, max } => {
            let limits = match (scale, max) {
                (Some(_), Some(_)) => {
                    return Err(ck.error(&k("max"), "give `scale` (of the URDF's efforts) or `max`, not both"))
                }
                (_, Some(max)) => {
                    ck.positive(&k("max"), max, n)?;
                    TorqueLimits::new(model.clone(), max.clone()).map_err(err("max"))?
                }
                (scale, None) => {
                    let urdf = TorqueLimits::from_urdf(model.clone()).map_err(err("kind"))?;
                    match scale {
                        None => urdf,
                        Some(f) => {
                            ck.scalar(&k("scale"), *f, |x| x > 0.0, "> 0")?;
                            let scaled = urdf.tau_max().iter().map(|t| t * f).collect();
                            TorqueLimits::new(model.clone(), scaled).map_err(err("scale"))?
                        }
                    }
                }
            };
            let max = limits.tau_max().to_vec();
            out.inputs = Some(Inputs { min: max.iter().map(|t| -t).collect(), max, unit: "N·m".into() });
            out.dynamics = Some(Dynamics::Robot { model: model.clone() });
            out.constraints.push(Arc::new(limits));
            Ok(true)
        }
        ConstraintSpec::UrdfVelocityLimits { scale } => {
            let mut limits = urdf_velocity_limits(model).map_err(err("kind"))?;
            if let Some(f) = scale {
                ck.scalar(&k("scale"), *f, |x| x > 0.0, "> 0")?;
                let scaled = limits.qd_max.iter().map(|v| v * f).collect();
                limits = VelocityLimits::new(scaled).map_err(|e| ck.error(&k("scale"), e.to_string()))?;
            }
            out.constraints.push(Arc::new(limits));
            Ok(false)
        }
        ConstraintSpec::UrdfJointRanges {} => {
            out.constraints.push(Arc::new(JointRanges::from_urdf(model.clone()).map_err(err("kind"))?));
            Ok(false)
        }
        ConstraintSpec::ToolSpeed { max } => {
            ck.scalar(&k("max"), *max, |x| x > 0.0, "> 0 m/s")?;
            out.constraints.push(Arc::new(ToolSpeedLimit::new(model.clone(), *max).map_err(err("max"))?));
            Ok(false)
        }
        ConstraintSpec::ToolAcceleration { max, bound } => {
            ck.scalar(&k("max"), *max, |x| x > 0.0, "> 0 m/s²")?;
            let limit = match bound.as_deref().unwrap_or(TOOL_ACCELERATION_BOUNDS[0]) {
                "per_axis" => ToolAccelerationLimit::per_axis(model.clone(), *max),
                "norm" => ToolAccelerationLimit::norm(model.clone(), *max),
                other => return Err(ck.unknown_name(&k("bound"), other, &TOOL_ACCELERATION_BOUNDS)),
            };
            out.constraints.push(Arc::new(limit.map_err(err("max"))?));
            Ok(false)
        }
        other => Err(ck.error(&k("kind"), format!("`{}` is not a [robot] constraint", other.kind()))),
    }
}

/// The values of `tool_acceleration`'s `bound`, the default first.
pub const TOOL_ACCELERATION_BOUNDS: [&str; 2] = ["per_axis", "norm"];
