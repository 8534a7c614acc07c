//! Plan files (docs/plan-format.md) in the CLI: `solve --plan out.plan` writes one through
//! pvc-spec (the problem's path and model, the one writer every face uses), and
//! `inspect x.plan` validates one with pvc-core's loader and summarises it. `inspect` tells
//! a plan from an MCAP log by its first eight bytes, not by its name.

use std::io::Read;
use std::path::Path;

use pvc_core::plan::format::{self, ModelKind, HEADER_LEN, MAGIC};
use pvc_core::plan::{Plan, PlanSummary};
use pvc_core::MAX_DOF;
use pvc_opt::Solution;
use pvc_spec::plan::PlanModel;
use pvc_spec::Spec;

use crate::error::CliError;

/// Largest plan file `inspect` reads (bytes): the format's largest (docs/plan-format.md's
/// limits on joints, segments and profile points).
pub fn max_plan_bytes() -> u64 {
    let values = format::payload_values(
        MAX_DOF,
        format::MAX_SEGMENTS as usize,
        format::MAX_PROFILE_POINTS as usize,
        ModelKind::JointModels,
    );
    values.map_or(u64::MAX, |v| (HEADER_LEN + 8 * v) as u64)
}

/// Before solving: the model the plan will carry, when `--plan` is given (a model a plan
/// cannot carry is a located error naming it).
pub fn prepare(spec: &Spec, plan: Option<&Path>) -> Result<Option<PlanModel>, CliError> {
    let Some(file) = plan else { return Ok(None) };
    crate::output::check_writable(file)?;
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
    let read = |source| CliError::Read { what: "plan file", file: file.to_path_buf(), source };
    let size = std::fs::metadata(file).map_err(read)?.len();
    let limit = max_plan_bytes();
    if size > limit {
        let message = format!("{size} bytes; a plan file has at most {limit} (docs/plan-format.md)");
        return Err(CliError::Result { file: file.to_path_buf(), message });
    }
    let bytes = std::fs::read(file).map_err(read)?;
    let plan = Plan::parse(&bytes)
        .map_err(|e| CliError::Result { file: file.to_path_buf(), message: format!("invalid plan: {e}") })?;
    let summary = plan.summary();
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
