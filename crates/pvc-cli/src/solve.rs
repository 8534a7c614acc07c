//! `pvc-cli solve`: problem file → time-optimal profile → summary, JSON, CSV, plots, MCAP.
//!
//! The order guarantees that bad input writes nothing: load and check everything (pvc-spec),
//! check that every output directory exists, solve, and only then write the outputs (each
//! atomically, through `output`).

use std::path::{Path, PathBuf};

use pvc_log::Level;
use pvc_opt::{Solution, SolveError};
use pvc_spec::Spec;

use crate::error::CliError;
use crate::result::{row_name, ResultFile};
use crate::solve_report::{profile_figure, summary_entries, summary_json, summary_text};

/// Outputs asked for on the command line.
#[derive(Clone, Debug, Default)]
pub struct Outputs {
    /// `-o result.json`.
    pub json: Option<PathBuf>,
    /// `--csv profile.csv`.
    pub csv: Option<PathBuf>,
    /// `--plot DIR`.
    pub plot: Option<PathBuf>,
    /// `--mcap run.mcap`.
    pub mcap: Option<PathBuf>,
    /// `--intervals N`.
    pub intervals: Option<usize>,
}

/// Loads and checks the problem (and `--intervals`); writes nothing.
pub fn prepare(file: &Path, intervals: Option<usize>) -> Result<Spec, CliError> {
    let mut spec = Spec::load(file)?;
    if let Some(n) = intervals {
        spec.set_intervals(n)?;
    }
    Ok(spec)
}

/// Runs the solver (with a spinner after a second), mapping its errors to one message.
pub fn run_solver(spec: &Spec, quiet: bool) -> Result<Solution, CliError> {
    let spinner = crate::progress::Progress::spinner("solving", quiet);
    let r = spec.solve();
    spinner.finish();
    r.map_err(|e| CliError::Solve(solve_message(&e)))
}

fn solve_message(e: &SolveError) -> String {
    match e {
        SolveError::Infeasible { s, index, label, reason } => {
            let row = label.as_ref().map(row_name).unwrap_or_else(|| "the constraints".into());
            format!("infeasible at s = {s:.4} (grid point {index}): {row} cannot be met — {reason}")
        }
        other => other.to_string(),
    }
}

/// `solve`: the whole command. Returns the text (or JSON) summary for stdout.
pub fn run(file: &Path, out: &Outputs, quiet: bool, json: bool) -> Result<String, CliError> {
    let spec = prepare(file, out.intervals)?;
    for p in [&out.json, &out.csv, &out.mcap].into_iter().flatten() {
        crate::output::check_writable(p)?;
    }
    if let Some(dir) = &out.plot {
        crate::output::check_plot_dir(dir)?;
    }
    let sol = run_solver(&spec, quiet)?;
    let result = ResultFile::from_solution(&sol, &file.display().to_string(), spec.input_unit());
    write_outputs(&spec, &sol, &result, out)?;
    if json {
        return serde_json::to_string_pretty(&summary_json(&spec, &result))
            .map_err(|e| CliError::Write { file: "stdout".into(), message: e.to_string() });
    }
    Ok(summary_text(&spec, &result) + &refinement_text(&sol))
}

/// One line on the grid refinement of `pvc_opt` (empty when it was off), saying whether the
/// dense-check target was met.
fn refinement_text(sol: &Solution) -> String {
    let Some(rep) = &sol.refinement else { return String::new() };
    let first = rep.history.first().map_or(sol.intervals(), |r| r.intervals);
    let outcome = match &rep.outcome {
        pvc_opt::RefinementOutcome::TargetMet => "target met".to_string(),
        other => format!("TARGET NOT MET ({other})"),
    };
    format!(
        "grid refinement: {first} → {} intervals in {} rounds, dense target {:.0e}: {outcome}\n",
        sol.intervals(),
        rep.rounds,
        rep.target
    )
}

fn write_outputs(spec: &Spec, sol: &Solution, result: &ResultFile, out: &Outputs) -> Result<(), CliError> {
    if let Some(p) = &out.json {
        let text = serde_json::to_string_pretty(result)
            .map_err(|e| CliError::Write { file: p.clone(), message: e.to_string() })?;
        crate::output::write_atomic(p, text.as_bytes())?;
    }
    if let Some(p) = &out.csv {
        crate::output::write_atomic(p, result.csv().as_bytes())?;
    }
    if let Some(dir) = &out.plot {
        crate::output::create_dir(dir)?;
        crate::plot::save(&profile_figure(result, spec.input_unit()), dir, "solve")?;
    }
    if let Some(p) = &out.mcap {
        let mut log = crate::output::run_log(p, &spec.run_info(&crate::command_line()))?;
        log.event(0.0, Level::Info, &format!("solved: T = {:.4} s", result.traversal_time))?;
        for point in pvc_spec::Nominal::of(sol).points() {
            log.nominal(&point)?;
        }
        log.summary(summary_entries(result))?;
        log.finish()?;
    }
    Ok(())
}
