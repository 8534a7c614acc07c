//! Plan files (docs/plan-format.md) in the CLI: `solve --plan out.plan` writes one through
//! pvc-spec (the problem's path and model, the one writer every face uses), and
//! `inspect x.plan` validates one with pvc-core's loader and summarises it. `inspect` tells
//! a plan from an MCAP log by its first eight bytes, not by its name.

use std::io::Read;
use std::path::Path;

use pvc_core::plan::format::MAGIC;
use pvc_core::plan::PlanSummary;
use pvc_opt::Solution;
use pvc_spec::plan::PlanModel;
use pvc_spec::Spec;

use crate::error::CliError;

/// Before solving: the model the plan will carry, when `--plan` is given (a model a plan
/// cannot carry is a located error naming it).
pub fn prepare(spec: &Spec, plan: Option<&Path>) -> Result<Option<PlanModel>, CliError> {
    if plan.is_none() {
        return Ok(None);
    }
    Ok(Some(spec.plan_model()?))
}

/// After solving: the plan's bytes (checked by the loader inside the writer).
pub fn bytes(spec: &Spec, sol: &Solution, model: &PlanModel, file: &Path) -> Result<Vec<u8>, CliError> {
    spec.plan_bytes(sol, model).map_err(|e| CliError::Write { file: file.to_path_buf(), message: e.to_string() })
}

/// Whether `file` starts with the plan magic `PVCPLAN\0`.
pub fn is_plan(file: &Path) -> bool {
    let mut head = [0u8; 8];
    std::fs::File::open(file).and_then(|mut f| f.read_exact(&mut head)).is_ok() && head == MAGIC
}

/// `inspect x.plan`: validates the plan (every check of pvc-core's loader) and summarises it.
pub fn inspect(file: &Path, json: bool) -> Result<String, CliError> {
    use pvc_spec::plan::ReadPlanError;
    let bad = |message: String| CliError::Result { file: file.to_path_buf(), message };
    let (_, summary) = pvc_spec::plan::read_plan_file(file).map_err(|e| match e {
        ReadPlanError::Read(e) => CliError::Io(e),
        ReadPlanError::Invalid { error, .. } => bad(format!("invalid plan: {error}")),
    })?;
    if json {
        return serde_json::to_string_pretty(&summary_json(&summary))
            .map_err(|e| CliError::Write { file: "stdout".into(), message: e.to_string() });
    }
    Ok(format!("{}: valid plan\n{summary}\n", file.display()))
}

fn summary_json(s: &PlanSummary) -> serde_json::Value {
    serde_json::json!({
        "kind": "plan",
        "version": s.version,
        "bytes": s.bytes,
        "dof": s.dof,
        "segments": s.segments,
        "profile_points": s.profile_points,
        "model": s.model.as_str(),
        "traversal_time": s.traversal_time,
        "time_optimal": s.time_optimal,
        "s_range": [s.s_range.0, s.s_range.1],
    })
}
