//! `pvc-cli inspect run.mcap`: what a log holds — topics, schemas, counts, time span, the
//! run's summary figures and its warning and error events.

use std::path::Path;

use crate::error::CliError;

/// Reads the log and prints (or returns as JSON) what it holds.
pub fn run(file: &Path, json: bool) -> Result<String, CliError> {
    if crate::plan::is_plan(file) {
        return crate::plan::inspect(file, json);
    }
    let info = pvc_log::inspect(file)?;
    if json {
        let v = serde_json::to_string_pretty(&info)
            .map_err(|e| CliError::Write { file: "stdout".into(), message: e.to_string() })?;
        return Ok(v);
    }
    Ok(text(file, &info))
}

fn text(file: &Path, info: &pvc_log::LogInfo) -> String {
    let mut out = format!("{}: {} messages", file.display(), info.messages);
    if let Some((t0, t1)) = info.time_span {
        out += &format!(", log time {t0:.3} s … {t1:.3} s (simulated time base)");
    }
    out += "\n\ntopics:\n";
    for t in &info.topics {
        out += &format!(
            "  {:<18} {:<18} {:>7} msgs  {:>8.3} … {:>8.3} s  ({}/{})\n",
            t.topic, t.schema_name, t.messages, t.first_time, t.last_time, t.schema_encoding, t.message_encoding
        );
    }
    if let Some(pvc) = info.metadata.get("pvc") {
        for key in ["command", "problem_file", "joints", "input_unit"] {
            if let Some(v) = pvc.get(key) {
                out += &format!("{key}: {v}\n");
            }
        }
    }
    if let Some(summary) = info.metadata.get("summary") {
        out += "\nsummary:\n";
        for (k, v) in summary {
            out += &format!("  {k} = {v}\n");
        }
    }
    let notable: Vec<_> = info.events.iter().filter(|e| e.level >= 3).collect();
    out += &format!("\nevents: {} on /log ({} warnings or errors)\n", info.events.len(), notable.len());
    for e in notable.iter().take(20) {
        let level = if e.level >= 4 { "ERROR" } else { "WARN" };
        out += &format!("  {:>8.3} s  {level}  {}\n", e.time, e.message);
    }
    out
}
