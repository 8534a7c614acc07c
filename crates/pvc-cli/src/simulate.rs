//! `pvc-cli simulate`: solve (or read a result), run the closed loop PVC → controller → plant
//! of the problem's model (with model errors and noise) as pvc-spec composes it, log every
//! period to MCAP with pvc-log's recorder (and a URDF robot's 3D topics), print the run's
//! figures.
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
    if !pvc_spec::check::gain_factor_ok(f) {
        return Err(format!("factor {} must be {}", pvc_io::Num(f), pvc_spec::check::GAIN_FACTOR_RULE));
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
    let mut inputs = vec![("problem file", file)];
    inputs.extend(o.result.as_deref().map(|r| ("result JSON", r)));
    let outputs = [&out.mcap, &out.json].into_iter().flatten().map(|p| p.as_path()).collect();
    let files = crate::output::RunFiles { inputs, outputs, plot: out.plot.as_deref().map(|d| (d, "simulate")) };
    crate::output::check_run(&files)?;
    let spec = prepare(file, o.intervals)?;
    crate::solve::check_with_named_files(&files, &spec)?;
    if let Some(&(j, _)) = o.keys.gain_factors.iter().find(|(j, _)| *j > spec.dof()) {
        let message = format!("q{j} does not exist; the path has q1…q{}", spec.dof());
        return Err(pvc_spec::SpecError::Argument { key: "--model-error".into(), message }.into());
    }
    let setup = spec.simulation(&o.keys)?;
    let result = profile_result(&spec, o, quiet)?;
    // the run's length is known once the profile is: checked before any file is opened
    let t_max = setup.t_max.unwrap_or_else(|| pvc_spec::simulate::default_t_max(result.traversal_time));
    let recorded = out.mcap.is_some() || out.plot.is_some();
    pvc_spec::check::Checker::arguments().periods("simulate.t_max", t_max, setup.pvc.h, recorded)?;
    let run = simulate(&spec, &setup, &result, out.mcap.as_deref(), quiet)?;
    if let Some(dir) = &out.plot {
        crate::output::create_dir(dir)?;
        crate::plot::save(&run_figure(&result, &run), dir, "simulate")?;
    }
    let summary = serde_json::to_value(&run.summary)
        .map_err(|e| CliError::Write { file: "stdout".into(), message: e.to_string() })?;
    if let Some(p) = &out.json {
        crate::output::write_file(p, summary.to_string().as_bytes())?;
    }
    let text =
        if json { serde_json::to_string_pretty(&summary).unwrap_or_default() } else { summary_text(&spec, &run) };
    if let Some(f) = &run.summary.failure {
        // the summary of a failed run still goes to stdout, the error to stderr
        if json || !quiet {
            crate::print_stdout(&text)?;
        }
        return Err(CliError::Simulation(f.clone()));
    }
    Ok(text)
}

fn simulate(spec: &Spec, setup: &SimSetup, r: &ResultFile, mcap: Option<&Path>, quiet: bool) -> Result<Run, CliError> {
    let inputs = &setup.inputs;
    let (tau, tau_normalized) = r.flat_inputs();
    let nominal = Nominal {
        s: &r.s,
        b: &r.b,
        delta: &r.delta,
        v1: &r.v1,
        v2: &r.v2,
        tau: &tau,
        tau_normalized: &tau_normalized,
        traversal_time: r.traversal_time,
        time_optimal: r.time_optimal,
    };
    let mut log = match mcap {
        Some(p) => Some(crate::output::run_log(p, &setup.run_info(spec, &crate::command_line()))?),
        None => None,
    };
    let scene = log.as_ref().and_then(|_| pvc_spec::simulate_scene::Scene::of(setup));
    let series = Series { limits: (inputs.min.clone(), inputs.max.clone()), scene, ..Series::default() };
    let mut rec = Recorder::new(log.as_mut(), nominal.points(), &inputs.min, &inputs.max, series);
    rec.started(nominal.traversal_time, nominal.t_star(), &setup.pvc);
    let mut progress = crate::progress::Progress::bar(1000, "simulating", quiet);
    let (s0, sf) = (nominal.s[0], nominal.sf());
    let metrics = setup.run(&spec.path.path, &nominal, &mut rec, &mut |sigma| {
        progress.update((1000.0 * ((sigma - s0) / (sf - s0)).clamp(0.0, 1.0)) as u64);
        pvc_io::interrupt::requested().is_none()
    });
    progress.finish();
    if let (Ok(m), Some(signal)) = (&metrics, pvc_io::interrupt::requested()) {
        // stopped by Ctrl-C / SIGTERM: finish a valid log of what ran, then exit 130 / 143
        rec.event(
            m.traversal_time,
            Level::Error,
            &format!("interrupted by {} at t = {:.3} s", signal.name(), m.traversal_time),
        );
        let (_, _, error) = rec.into_parts();
        if let Some(log) = log.filter(|_| error.is_none()) {
            log.finish()?;
        }
        return Err(pvc_io::IoError::Interrupted { signal }.into());
    }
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
        if let Some(scene) = &series.scene {
            scene.write(&mut log, &spec.path.path, &nominal)?;
        }
        log.summary(summary.entries())?;
        log.finish()?;
    }
    Ok(Run { summary, series })
}
