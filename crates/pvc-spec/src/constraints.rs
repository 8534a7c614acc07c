//! The `[[constraint]]` list lowered into pvc-opt constraints, in file order, each checked
//! against the path's joints; and what the simulation needs to know of the dynamics model.
//!
//! A new kind is one variant in `schema.rs`, one arm here and its section of
//! docs/problem-format.md. The kinds of a `[robot]` (`urdf_*`, `tool_*`) lower in `robot.rs`.

use std::sync::Arc;

use pvc_opt::models::{AccelerationLimits, JointModels, LinearDynamics, VelocityLimits};
use pvc_opt::robot::RobotModel;
use pvc_opt::rows::{Constraint, RowKind};

use crate::check::Checker;
use crate::error::SpecError;
use crate::schema::{ConstraintSpec, MatrixSpec};

/// The actuator inputs of the problem's dynamics model: limits and unit.
#[derive(Clone, Debug, PartialEq)]
pub struct Inputs {
    /// Lower limits, one per joint (in `unit`).
    pub min: Vec<f64>,
    /// Upper limits, one per joint (in `unit`).
    pub max: Vec<f64>,
    /// Unit of the inputs: `rad/s` for the thesis's velocity-reference joint models,
    /// `input unit` for a linear model (whatever unit `M`, `D` were written in, e.g. N·m).
    pub unit: String,
}

/// The dynamics model, as the simulation needs it.
#[derive(Clone, Debug, PartialEq)]
pub enum Dynamics {
    /// `K_i u_i = T_i q̈_i + q̇_i`: gains (dimensionless) and time constants (s).
    JointModels {
        /// `K_i`.
        gain: Vec<f64>,
        /// `T_i` (s).
        time_constant: Vec<f64>,
    },
    /// `M q̈ + D q̇ = τ`, both `n × n` row-major.
    Linear {
        /// `M`.
        mass: Vec<f64>,
        /// `D`.
        damping: Vec<f64>,
    },
    /// A rigid-body robot from its URDF (`M(q) q̈ + C(q, q̇) q̇ + g(q) + friction = τ`, N·m / N).
    Robot {
        /// The URDF model with its tool frame.
        model: Arc<pvc_opt::robot::RobotModel>,
    },
}

/// The lowered constraint list.
#[derive(Clone, Default)]
pub struct Lowered {
    /// pvc-opt constraints, in file order.
    pub constraints: Vec<Arc<dyn Constraint>>,
    /// The dynamics model's inputs, if there is a model.
    pub inputs: Option<Inputs>,
    /// The dynamics model, if there is one.
    pub dynamics: Option<Dynamics>,
    /// The joint acceleration limits `(min, max)` (rad/s²), if a constraint gives them: the
    /// input bounds of a kinematic-only (double-integrator) simulation.
    pub accelerations: Option<(Vec<f64>, Vec<f64>)>,
}

/// Lowers every constraint for a path of `n` joints (`robot`: the `[robot]` model, which the
/// `urdf_*` and `tool_*` kinds need).
pub fn lower(
    specs: &[ConstraintSpec],
    n: usize,
    robot: Option<&Arc<RobotModel>>,
    ck: &Checker<'_>,
) -> Result<Lowered, SpecError> {
    if specs.is_empty() {
        return Err(ck.error(
            "constraint",
            "the problem has no constraint; add at least one [[constraint]] table with a kind \
             (velocity_limits, acceleration_limits, joint_models, linear, user_rows; with [robot]: \
             urdf_torque, urdf_velocity_limits, urdf_joint_ranges, tool_speed, tool_acceleration)",
        ));
    }
    let mut out = Lowered::default();
    let mut model_at: Option<usize> = None;
    for (i, spec) in specs.iter().enumerate() {
        let key = format!("constraint[{}]", i + 1);
        let model = match (spec.needs_robot(), robot) {
            (true, Some(robot)) => crate::robot::lower(spec, robot, &key, ck, &mut out)?,
            (true, None) => {
                return Err(ck.error(&format!("{key}.kind"), format!("`{}` needs a [robot] table", spec.kind())))
            }
            (false, _) => lower_one(spec, n, &key, ck, &mut out)?,
        };
        if model {
            if let Some(first) = model_at {
                let m = format!(
                    "a second dynamics model ({}); constraint[{first}] is already one (at most one model per problem)",
                    spec.kind()
                );
                return Err(ck.error(&format!("{key}.kind"), m));
            }
            model_at = Some(i + 1);
        }
    }
    Ok(out)
}

/// Lowers one constraint into `out`; returns whether it is a dynamics model.
fn lower_one(
    spec: &ConstraintSpec,
    n: usize,
    key: &str,
    ck: &Checker<'_>,
    out: &mut Lowered,
) -> Result<bool, SpecError> {
    let k = |field: &str| format!("{key}.{field}");
    let model_err = |e: pvc_opt::ModelError| ck.error(key, e.to_string());
    match spec {
        ConstraintSpec::VelocityLimits { max } => {
            ck.positive(&k("max"), max, n)?;
            out.constraints.push(Arc::new(VelocityLimits::new(max.clone()).map_err(model_err)?));
            Ok(false)
        }
        ConstraintSpec::AccelerationLimits { max, min } => {
            let (lo, hi) = ck.limits(&k("max"), &k("min"), max, min.as_deref(), n)?;
            out.constraints.push(Arc::new(AccelerationLimits::new(lo.clone(), hi.clone()).map_err(model_err)?));
            out.accelerations = Some((lo, hi));
            Ok(false)
        }
        ConstraintSpec::JointModels { preset, gain, time_constant, input_max, input_min } => {
            let base = match preset.as_deref() {
                None => None,
                Some("irb140") => Some(JointModels::irb140()),
                Some(other) => return Err(ck.unknown_name(&k("preset"), other, &["irb140"])),
            };
            let pick = |given: &Option<Vec<f64>>, field: &str, from: fn(&JointModels) -> &Vec<f64>| {
                given
                    .clone()
                    .or_else(|| base.as_ref().map(|b| from(b).clone()))
                    .ok_or_else(|| ck.error(&k(field), format!("is missing (give `{field}`, or preset = \"irb140\")")))
            };
            let gain = pick(gain, "gain", |b| &b.k)?;
            let time_constant = pick(time_constant, "time_constant", |b| &b.t)?;
            ck.joints(&k("gain"), &gain, n)?;
            ck.joints(&k("time_constant"), &time_constant, n)?;
            if let Some(j) = gain.iter().position(|&x| x == 0.0) {
                return Err(ck.error(&k("gain"), format!("q{}: K must be non-zero", j + 1)));
            }
            if let Some(j) = time_constant.iter().position(|&x| x < 0.0) {
                return Err(ck.error(&k("time_constant"), format!("q{}: T must be ≥ 0 s", j + 1)));
            }
            let (lo, hi) = match (input_max, &base) {
                (Some(max), _) => ck.limits(&k("input_max"), &k("input_min"), max, input_min.as_deref(), n)?,
                (None, Some(b)) if input_min.is_none() => (b.u_min.clone(), b.u_max.clone()),
                _ => return Err(ck.error(&k("input_max"), "is missing (give it, or preset = \"irb140\")")),
            };
            let m = JointModels::new(gain.clone(), time_constant.clone(), lo.clone(), hi.clone()).map_err(model_err)?;
            out.constraints.push(Arc::new(m));
            out.inputs = Some(Inputs { min: lo, max: hi, unit: "rad/s".into() });
            out.dynamics = Some(Dynamics::JointModels { gain, time_constant });
            Ok(true)
        }
        ConstraintSpec::Linear { mass, damping, input_max, input_min } => {
            let m = matrix(&k("mass"), mass, n, ck)?;
            let diagonal: Vec<f64> = (0..n).map(|i| m[i * (n + 1)]).collect();
            ck.each(&k("mass"), &diagonal, |x| x > 0.0, "> 0 on the diagonal (a mass matrix is positive definite)")?;
            let d = matrix(&k("damping"), damping, n, ck)?;
            let (lo, hi) = ck.limits(&k("input_max"), &k("input_min"), input_max, input_min.as_deref(), n)?;
            let to = |v: &[f64]| nalgebra::DMatrix::from_row_slice(n, n, v);
            let lin = LinearDynamics::new(to(&m), to(&d), lo.clone(), hi.clone()).map_err(model_err)?;
            out.constraints.push(Arc::new(lin));
            out.inputs = Some(Inputs { min: lo, max: hi, unit: "input unit".into() });
            out.dynamics = Some(Dynamics::Linear { mass: m, damping: d });
            Ok(true)
        }
        ConstraintSpec::UserRows { file, row_kind, joints } => {
            let placed = joints.as_deref().map(|j| row_joints(&k("joints"), j, n, ck)).transpose()?;
            let kind = row_kind.unwrap_or(RowKind::Other);
            let rows = crate::user_rows::read_csv(&ck.resolve(file), kind, placed.as_deref())?;
            if let Some(m) = rows.joints().filter(|&m| m != n) {
                let m = format!("{} has rows for {m} joints but the path has {n} (or give `joints`)", file.display());
                return Err(ck.error(&k("file"), m));
            }
            out.constraints.push(Arc::new(rows));
            Ok(false)
        }
        _ => Err(ck.error(&k("kind"), format!("`{}` needs a [robot] table", spec.kind()))),
    }
}

/// A user-rows `joints` list: `"q1"…"qn"` (0-based out) or `"none"`.
fn row_joints(key: &str, names: &[String], n: usize, ck: &Checker<'_>) -> Result<Vec<Option<usize>>, SpecError> {
    let one = |name: &String| match name.as_str() {
        "none" => Ok(None),
        x => match x.strip_prefix('q').and_then(|j| j.parse::<usize>().ok()) {
            Some(j) if (1..=n).contains(&j) => Ok(Some(j - 1)),
            _ => Err(ck.error(key, format!("`{name}` is neither a joint of the path (q1…q{n}) nor `none`"))),
        },
    };
    names.iter().map(one).collect()
}

/// A square `n × n` matrix, row-major, from rows or a diagonal; finite.
fn matrix(key: &str, m: &MatrixSpec, n: usize, ck: &Checker<'_>) -> Result<Vec<f64>, SpecError> {
    match m {
        MatrixSpec::Diagonal(d) => {
            ck.joints(key, d, n)?;
            Ok((0..n * n).map(|i| if i % (n + 1) == 0 { d[i / (n + 1)] } else { 0.0 }).collect())
        }
        MatrixSpec::Rows(rows) => {
            if rows.len() != n {
                return Err(ck.error(key, format!("has {} rows but the path has {n} joints", rows.len())));
            }
            let mut out = Vec::with_capacity(n * n);
            for (i, r) in rows.iter().enumerate() {
                ck.joints(&format!("{key}[{}]", i + 1), r, n)?;
                out.extend_from_slice(r);
            }
            Ok(out)
        }
    }
}
