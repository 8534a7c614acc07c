//! `pvc-cli solve`: problem file → time-optimal profile → summary, JSON, CSV, plots, MCAP.
//!
//! The order guarantees that bad input writes nothing: check every output against the inputs
//! and each other, load and check everything (pvc-spec), solve, and only then write the
//! outputs (each through pvc-io, via `output`).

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
    /// `--plan out.plan`.
    pub plan: Option<PathBuf>,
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
    // the solve writes nothing: a signal during it ends the process at once (130 / 143)
    let r = pvc_io::interrupt::exit_on_signal_during(|| spec.solve());
    spinner.finish();
    let sol = r.map_err(|e| CliError::Solve(solve_message(&e) + &boundary_hint(spec, &e)))?;
    if !(sol.traversal_time.is_finite() && sol.traversal_time > 0.0) {
        // a limit so small that the speed vanishes: no usable profile, not "solved"
        let t = pvc_io::Num(sol.traversal_time);
        return Err(CliError::Solve(format!("the traversal time is {t} s, not a finite time: a limit is too small")));
    }
    if !sol.status.is_success() {
        // a qualified result (refinement target missed, optimality not proven) is no profile
        // to hand to a robot: no output is written, and the exit code says so
        let (dense, n) = (pvc_io::Num(sol.check.dense_max), sol.intervals());
        let gap = sol.optimality.gap_bound.map(|g| format!(", optimality gap up to {} s", pvc_io::Num(g)));
        return Err(CliError::Solve(format!(
            "status {}: dense check {dense} of the bound at N = {n}{}; raise `grid.intervals` or relax the target",
            sol.status,
            gap.unwrap_or_default()
        )));
    }
    Ok(sol)
}

/// For an infeasibility at the first or last grid point while a boundary speed is not zero:
/// that key is the likely cause, named as the user wrote it.
fn boundary_hint(spec: &Spec, e: &SolveError) -> String {
    let SolveError::Infeasible { index, .. } = e else { return String::new() };
    let b = &spec.tables.boundary;
    let (key, speed) = if *index == 0 { ("start_speed", b.start_speed) } else { ("end_speed", b.end_speed) };
    let at_end = *index == 0 || *index >= spec.settings.intervals;
    if !at_end || speed == 0.0 {
        return String::new();
    }
    format!(" (is `boundary.{key}` = {} 1/s reachable?)", pvc_io::Num(speed))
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
    let outputs = [&out.json, &out.csv, &out.mcap, &out.plan].into_iter().flatten().map(|p| p.as_path()).collect();
    let plot = out.plot.as_deref().map(|dir| (dir, "solve"));
    let files = crate::output::RunFiles { inputs: vec![("problem file", file)], outputs, plot };
    crate::output::check_run(&files)?;
    let spec = prepare(file, out.intervals)?;
    check_with_named_files(&files, &spec)?;
    let plan_model = crate::plan::prepare(&spec, out.plan.as_deref())?;
    let sol = run_solver(&spec, quiet)?;
    let result = ResultFile::from_solution(&sol, &file.display().to_string(), spec.input_unit());
    if let (Some(p), Some(model)) = (&out.plan, &plan_model) {
        let bytes = crate::plan::bytes(&spec, &sol, model, p)?;
        crate::output::write_file(p, &bytes)?;
    }
    write_outputs(&spec, &sol, &result, out)?;
    if json {
        return serde_json::to_string_pretty(&summary_json(&spec, &result))
            .map_err(|e| CliError::Write { file: "stdout".into(), message: e.to_string() });
    }
    Ok(summary_text(&spec, &result) + &refinement_text(&sol))
}

/// The run's files with the CSV files the problem names (a path recording, user rows) as
/// inputs too, so no output can replace them.
pub fn check_with_named_files(files: &crate::output::RunFiles, spec: &Spec) -> Result<(), CliError> {
    let named = spec.input_files();
    let mut files =
        crate::output::RunFiles { inputs: files.inputs.clone(), outputs: files.outputs.clone(), plot: files.plot };
    files.inputs.extend(named.iter().map(|p| ("file named by the problem", p.as_path())));
    crate::output::check_run(&files)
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
        crate::output::write_file(p, text.as_bytes())?;
    }
    if let Some(p) = &out.csv {
        crate::output::write_file(p, result.csv().as_bytes())?;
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
