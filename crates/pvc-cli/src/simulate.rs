//! `pvc-cli simulate`: solve (or read a result), run the closed loop PVC → thesis controller
//! → plant (with model errors and noise) as pvc-spec composes it, log every period to MCAP
//! with pvc-log's recorder, print the run's figures.
//!
//! Everything is checked and solved before the MCAP file is opened, so bad input writes
//! nothing. Once the run has started, the log is always finished: a run that fails (time
//! limit, stall) or an error while logging still leaves a valid MCAP with the error on `/log`.

use std::path::{Path, PathBuf};

use pvc_log::{Level, Recorder, RunSummary};
use pvc_spec::{Nominal, SimOverrides, SimSetup, Spec};

use crate::error::CliError;
use crate::result::ResultFile;
use crate::sim_report::{run_figure, summary_text, Run, Series};
use crate::solve::{prepare, run_solver};

/// Command-line overrides of the problem's `[simulate]` section, and where the profile comes
/// from.
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    /// Replaced keys of `[simulate]`.
    pub keys: SimOverrides,
    /// `--result result.json`: use this profile instead of solving.
    pub result: Option<PathBuf>,
    /// `--intervals N`.
    pub intervals: Option<usize>,
}

/// Outputs of `simulate`.
#[derive(Clone, Debug, Default)]
pub struct SimOutputs {
    /// `--mcap run.mcap`.
    pub mcap: Option<PathBuf>,
    /// `--plot DIR`.
    pub plot: Option<PathBuf>,
    /// `-o summary.json`.
    pub json: Option<PathBuf>,
}

/// Parses `JOINT=FACTOR` (joint 1-based).
pub fn parse_model_error(s: &str) -> Result<(usize, f64), String> {
    let (j, f) = s.split_once('=').ok_or_else(|| format!("`{s}`: expected JOINT=FACTOR, e.g. 1=0.8"))?;
    let j: usize = j.trim().parse().map_err(|_| format!("`{j}` is not a joint number (1, 2, …)"))?;
    let f: f64 = f.trim().parse().map_err(|_| format!("`{f}` is not a number"))?;
    if j == 0 {
        return Err("joints are numbered from 1".into());
    }
    if !(f.is_finite() && f > 0.0) {
        return Err(format!("factor {f} must be a finite number > 0"));
    }
    Ok((j, f))
}

fn profile_result(spec: &Spec, o: &Overrides, quiet: bool) -> Result<ResultFile, CliError> {
    let Some(file) = &o.result else {
        let sol = run_solver(spec, quiet)?;
        return Ok(ResultFile::from_solution(&sol, &spec.file.display().to_string(), spec.input_unit()));
    };
    let r = ResultFile::read(file)?;
    let (s0, sf) = pvc_core::path::PathEval::s_range(&spec.path.path);
    let (r0, rf) = (r.s[0], r.s[r.s.len() - 1]);
    let bad = |message: String| CliError::Result { file: file.clone(), message };
    if r.dof != spec.dof() {
        return Err(bad(format!("is for {} joints, the problem's path has {}", r.dof, spec.dof())));
    }
    if (r0 - s0).abs() > 1e-9 || (rf - sf).abs() > 1e-9 {
        return Err(bad(format!("profile covers s ∈ [{r0}, {rf}], the path s ∈ [{s0}, {sf}]")));
    }
    Ok(r)
}

/// `simulate`: the whole command. Returns the stdout text.
pub fn run(file: &Path, o: &Overrides, out: &SimOutputs, quiet: bool, json: bool) -> Result<String, CliError> {
    let spec = prepare(file, o.intervals)?;
    let setup = spec.simulation(&o.keys)?;
    for p in [&out.mcap, &out.json].into_iter().flatten() {
        crate::output::check_writable(p)?;
    }
    if let Some(dir) = &out.plot {
        crate::output::check_plot_dir(dir)?;
    }
    let result = profile_result(&spec, o, quiet)?;
    let run = simulate(&spec, &setup, &result, out.mcap.as_deref(), quiet)?;
    if let Some(dir) = &out.plot {
        crate::output::create_dir(dir)?;
        crate::plot::save(&run_figure(&result, &run), dir, "simulate")?;
    }
    let summary = serde_json::to_value(&run.summary)
        .map_err(|e| CliError::Write { file: "stdout".into(), message: e.to_string() })?;
    if let Some(p) = &out.json {
        crate::output::write_atomic(p, summary.to_string().as_bytes())?;
    }
    let text =
        if json { serde_json::to_string_pretty(&summary).unwrap_or_default() } else { summary_text(&spec, &run) };
    if let Some(f) = &run.summary.failure {
        // the summary of a failed run still goes to stdout, the error to stderr
        if json || !quiet {
            crate::print_stdout(&text);
        }
        return Err(CliError::Simulation(f.clone()));
    }
    Ok(text)
}

fn simulate(spec: &Spec, setup: &SimSetup, r: &ResultFile, mcap: Option<&Path>, quiet: bool) -> Result<Run, CliError> {
    let inputs = spec.inputs().ok_or_else(|| CliError::Simulation("the problem has no dynamics model".into()))?;
    let (tau, tau_normalized) = r.flat_inputs();
    let nominal = Nominal {
        s: &r.s,
        b: &r.b,
        v1: &r.v1,
        v2: &r.v2,
        tau: &tau,
        tau_normalized: &tau_normalized,
        traversal_time: r.traversal_time,
        time_optimal: r.time_optimal,
    };
    let mut log = match mcap {
        Some(p) => Some(crate::output::run_log(p, &spec.run_info(&crate::command_line()))?),
        None => None,
    };
    let series = Series { limits: (inputs.min.clone(), inputs.max.clone()), ..Series::default() };
    let mut rec = Recorder::new(log.as_mut(), nominal.points(), &inputs.min, &inputs.max, series);
    rec.started(nominal.traversal_time, nominal.t_star(), &setup.pvc);
    let mut progress = crate::progress::Progress::bar(1000, "simulating", quiet);
    let (s0, sf) = (nominal.s[0], nominal.sf());
    let metrics = setup.run(&spec.path.path, inputs, &nominal, &mut rec, &mut |sigma| {
        progress.update((1000.0 * ((sigma - s0) / (sf - s0)).clamp(0.0, 1.0)) as u64)
    });
    progress.finish();
    let metrics = match metrics {
        Ok(m) => m,
        Err(e) => {
            rec.event(0.0, Level::Error, &e.to_string());
            return Err(CliError::Simulation(e.to_string()));
        }
    };
    let failure = rec.end(&metrics, nominal.t_star(), sf, setup.time_limit(&nominal));
    let (series, limiting, error) = rec.into_parts();
    let summary = RunSummary::new(&metrics, nominal.t_star(), nominal.traversal_time, &limiting, failure, &inputs.unit);
    if let Some(e) = error {
        return Err(CliError::Log(e));
    }
    if let Some(mut log) = log {
        log.summary(summary.entries())?;
        log.finish()?;
    }
    Ok(Run { summary, series })
}
