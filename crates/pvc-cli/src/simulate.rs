//! `pvc-cli simulate`: solve (or read a result), run the closed loop PVC → thesis controller
//! → plant (with model errors and noise), log every period to MCAP, print the run's figures.
//!
//! Everything is checked and solved before the MCAP file is opened, so bad input writes
//! nothing. Once the run has started, the log is always finished: a run that fails (time
//! limit, stall) or an error while logging still leaves a valid MCAP with the error on `/log`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use pvc_core::closed_loop::{ClosedLoop, LoopSettings, Outcome, RunMetrics, Sink, StepRecord};
use pvc_core::controller::{PidGains, ThesisController};
use pvc_core::kinematics::Irb140;
use pvc_core::path::PathEval;
use pvc_core::plant::JointPlant;
use pvc_core::profile::Profile;
use pvc_core::pvc::{BoundsPolicy, Integrator, Interpolation, Pvc, PvcSettings, Reason};
use pvc_log::{reason_name, Level, LogError, NominalPoint, RunInfo, RunLog};

use crate::build::{self, CliPath};
use crate::error::CliError;
use crate::problem::{self, PvcSpec};
use crate::result::ResultFile;
use crate::sim_report::{run_figure, summary_entries, summary_json, summary_text};
use crate::solve::{prepare, Prepared};

/// Command-line overrides of the problem's `[simulate]` section.
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    /// `--alpha` (1/s per unit of s; see PVC docs).
    pub alpha: Option<f64>,
    /// `--k`.
    pub k: Option<f64>,
    /// `--h` (s).
    pub h: Option<f64>,
    /// `--sfeps`.
    pub sfeps: Option<f64>,
    /// `--model-error JOINT=FACTOR` (1-based joint, factor on the plant's gain).
    pub model_error: Vec<(usize, f64)>,
    /// `--seed`.
    pub seed: Option<u64>,
    /// `--t-max` (s).
    pub t_max: Option<f64>,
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

/// The `pvc` metadata of a log for this problem.
pub fn run_info(prep: &Prepared, command: &str) -> RunInfo {
    let args: Vec<String> = std::env::args().collect();
    let mut extra = BTreeMap::new();
    extra.insert("cli_command".into(), command.to_string());
    RunInfo {
        command: args.join(" "),
        problem_file: prep.loaded.file.display().to_string(),
        problem_text: prep.loaded.text.clone(),
        joints: prep.dof,
        input_unit: prep.input_unit.clone(),
        extra,
    }
}

fn nominal_points(r: &ResultFile) -> Vec<NominalPoint> {
    let t = r.node_times();
    (0..r.s.len())
        .map(|k| NominalPoint {
            t: t[k],
            s: r.s[k],
            v1: r.v1[k],
            v2: r.v2[k],
            tau: r.tau.get(k).cloned().unwrap_or_default(),
            tau_normalized: r.tau_normalized.get(k).cloned().unwrap_or_default(),
        })
        .collect()
}

/// Writes the nominal profile (`/profile/nominal`, one message per grid point).
pub fn log_nominal(log: &mut RunLog, r: &ResultFile) -> Result<(), LogError> {
    for p in nominal_points(r) {
        log.nominal(&p)?;
    }
    Ok(())
}

fn pvc_settings(spec: &PvcSpec, o: &Overrides) -> Result<PvcSettings, CliError> {
    let mut s = PvcSettings::default();
    let pick = |cli: Option<f64>, file: Option<f64>| cli.or(file);
    if let Some(h) = pick(o.h, spec.h) {
        problem::check_scalar("simulate.pvc.h", h, |x| x > 0.0 && x <= 1.0, "in (0, 1] s")?;
        s.h = h;
    }
    if let Some(a) = pick(o.alpha, spec.alpha) {
        problem::check_scalar("simulate.pvc.alpha", a, |x| x >= 0.0, "≥ 0")?;
        s.alpha = a;
    }
    if let Some(k) = pick(o.k, spec.k) {
        problem::check_scalar("simulate.pvc.k", k, |x| x >= 0.0, "≥ 0")?;
        s.k = k;
    }
    if let Some(e) = pick(o.sfeps, spec.sfeps) {
        problem::check_scalar("simulate.pvc.sfeps", e, |x| x >= 0.0, "≥ 0")?;
        s.sfeps = e;
    }
    s.bounds_policy = match spec.bounds_policy.as_deref() {
        None | Some("decelerate") => BoundsPolicy::Decelerate,
        Some("pass_through") => BoundsPolicy::PassThrough,
        Some("hardest_joint") => BoundsPolicy::HardestJoint,
        Some(x) => {
            let m = format!("`{x}`: expected decelerate, pass_through or hardest_joint");
            return Err(CliError::invalid("simulate.pvc.bounds_policy", m));
        }
    };
    s.integrator = match spec.integrator.as_deref() {
        None | Some("exact") => Integrator::ExactConstantAcceleration,
        Some("forward_euler") => Integrator::ForwardEuler,
        Some(x) => {
            return Err(CliError::invalid("simulate.pvc.integrator", format!("`{x}`: expected exact or forward_euler")))
        }
    };
    s.interpolation = match spec.interpolation.as_deref() {
        None | Some("squared_speed") => Interpolation::SquaredSpeed,
        Some("linear") => Interpolation::Linear,
        Some(x) => {
            let m = format!("`{x}`: expected squared_speed or linear");
            return Err(CliError::invalid("simulate.pvc.interpolation", m));
        }
    };
    if let Some(t) = spec.beta_filter_time_constant {
        problem::check_scalar("simulate.pvc.beta_filter_time_constant", t, |x| x > 0.0, "> 0 s")?;
        s.beta_filter_time_constant = Some(t);
    }
    s.validate().map_err(|e| CliError::invalid("simulate.pvc", e.to_string()))?;
    Ok(s)
}

/// Everything of the loop except the profile, checked.
struct LoopParts {
    pvc: PvcSettings,
    gain: Vec<f64>,
    time_constant: Vec<f64>,
    pid: Vec<PidGains>,
    gain_factor: Vec<f64>,
    noise: Option<(Vec<f64>, Vec<f64>, u64)>,
    kinematics: Option<Irb140>,
    t_max: Option<f64>,
}

fn loop_parts(prep: &Prepared, o: &Overrides) -> Result<LoopParts, CliError> {
    let n = prep.dof;
    if n > pvc_core::pvc::MAX_DOF {
        let m = format!("has {n} joints; the PVC simulates at most {}", pvc_core::pvc::MAX_DOF);
        return Err(CliError::invalid("path", m));
    }
    let sim = &prep.loaded.problem.simulate;
    let Some((gain, time_constant)) = build::joint_parameters(&prep.loaded.problem.model, n)? else {
        let m = "simulate needs joint models or a diagonal linear model with positive M, D (coupled M, D cannot be simulated yet)";
        return Err(CliError::invalid("model", m));
    };
    if let Some(j) = time_constant.iter().position(|&t| t <= 0.0) {
        return Err(CliError::invalid("model.time_constant", format!("joint {}: the plant needs T > 0 s", j + 1)));
    }
    let c = &sim.controller;
    let kp = problem::per_joint("simulate.controller.kp", &c.kp, n, |_| 20.0)?;
    let ki = problem::per_joint("simulate.controller.ki", &c.ki, n, |_| 1.0)?;
    let kv = problem::per_joint("simulate.controller.kv", &c.kv, n, |j| if j < 3 { 0.5 } else { 0.3 })?;
    let pid = (0..n).map(|j| PidGains { kp: kp[j], ki: ki[j], kv: kv[j] }).collect();
    let mut gain_factor = problem::per_joint("simulate.plant.gain_factor", &sim.plant.gain_factor, n, |_| 1.0)?;
    for &(j, f) in &o.model_error {
        if j > n {
            return Err(CliError::invalid(
                "--model-error",
                format!("joint {j} does not exist (the path has {n} joints)"),
            ));
        }
        gain_factor[j - 1] = f;
    }
    if let Some(j) = gain_factor.iter().position(|&f| f <= 0.0) {
        return Err(CliError::invalid("simulate.plant.gain_factor", format!("joint {}: factor must be > 0", j + 1)));
    }
    let nq = problem::per_joint("simulate.plant.noise_position", &sim.plant.noise_position, n, |_| 0.0)?;
    let nqd = problem::per_joint("simulate.plant.noise_velocity", &sim.plant.noise_velocity, n, |_| 0.0)?;
    if nq.iter().chain(&nqd).any(|&x| x < 0.0) {
        return Err(CliError::invalid("simulate.plant.noise_*", "standard deviations must be ≥ 0"));
    }
    let seed = o.seed.or(sim.plant.seed).unwrap_or(1);
    let noise = nq.iter().chain(&nqd).any(|&x| x > 0.0).then_some((nq, nqd, seed));
    let kinematics = match sim.kinematics.as_deref() {
        None if n == 6 => Some(Irb140 { tool: sim.tool.unwrap_or([0.0; 3]) }),
        None | Some("none") => None,
        Some("irb140") if n == 6 => Some(Irb140 { tool: sim.tool.unwrap_or([0.0; 3]) }),
        Some("irb140") => {
            return Err(CliError::invalid("simulate.kinematics", format!("irb140 needs 6 joints, the path has {n}")))
        }
        Some(x) => return Err(CliError::invalid("simulate.kinematics", format!("`{x}`: expected irb140 or none"))),
    };
    if let Some(tool) = sim.tool {
        problem::check_finite("simulate.tool", &tool)?;
    }
    let t_max = o.t_max.or(sim.t_max);
    if let Some(t) = t_max {
        problem::check_scalar("simulate.t_max", t, |x| x > 0.0, "> 0 s")?;
    }
    let pvc = pvc_settings(&sim.pvc, o)?;
    Ok(LoopParts { pvc, gain, time_constant, pid, gain_factor, noise, kinematics, t_max })
}

fn profile_result(prep: &Prepared, o: &Overrides, quiet: bool) -> Result<ResultFile, CliError> {
    let Some(file) = &o.result else {
        let sol = crate::solve::run_solver(prep, quiet)?;
        return Ok(ResultFile::from_solution(&sol, &prep.loaded.file.display().to_string(), &prep.input_unit));
    };
    let r = ResultFile::read(file)?;
    let (s0, sf) = prep.path.path.s_range();
    let (r0, rf) = (r.s[0], r.s[r.s.len() - 1]);
    let bad = |message: String| CliError::Result { file: file.clone(), message };
    if r.dof != prep.dof {
        return Err(bad(format!("is for {} joints, the problem's path has {}", r.dof, prep.dof)));
    }
    if (r0 - s0).abs() > 1e-9 || (rf - sf).abs() > 1e-9 {
        return Err(bad(format!("profile covers s ∈ [{r0}, {rf}], the path s ∈ [{s0}, {sf}]")));
    }
    Ok(r)
}

/// Per-period series kept for plots and the summary.
#[derive(Default)]
pub struct Series6 {
    /// σ.
    pub sigma: Vec<f64>,
    /// σ̇ (1/s).
    pub sigma_dot: Vec<f64>,
    /// σ̈ (1/s²).
    pub sigma_ddot: Vec<f64>,
    /// v1(σ) (1/s).
    pub v1: Vec<f64>,
    /// v2(σ) (1/s²).
    pub v2: Vec<f64>,
    /// γ.
    pub gamma: Vec<f64>,
    /// TCP error (mm).
    pub tcp_mm: Vec<[f64; 3]>,
    /// Inputs relative to their limits.
    pub tau_normalized: Vec<Vec<f64>>,
}

/// The sink: every period to MCAP and to the plot series; events on reason changes.
struct Recorder<'a> {
    log: Option<&'a mut RunLog>,
    error: Option<LogError>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    nominal: std::vec::IntoIter<NominalPoint>,
    next_nominal: Option<NominalPoint>,
    series: Series6,
    last_reason: Reason,
    transitions: usize,
    scaling_logged: bool,
    limiting: Vec<u64>,
}

const MAX_TRANSITION_EVENTS: usize = 40;

impl Recorder<'_> {
    fn put(&mut self, f: impl FnOnce(&mut RunLog) -> Result<(), LogError>) {
        if self.error.is_some() {
            return;
        }
        if let Some(log) = self.log.as_deref_mut() {
            if let Err(e) = f(log) {
                self.error = Some(e);
            }
        }
    }

    fn flush_nominal(&mut self, t: f64) {
        while let Some(p) = self.next_nominal.take() {
            if p.t > t {
                self.next_nominal = Some(p);
                return;
            }
            self.put(|log| log.nominal(&p));
            self.next_nominal = self.nominal.next();
        }
    }

    fn events(&mut self, rec: &StepRecord) {
        let (t, o) = (rec.t, &rec.pvc);
        if o.reason != self.last_reason {
            let joint = o.limiting_joint.map(|j| format!(", joint {}", j + 1)).unwrap_or_default();
            let text = format!("{} at σ = {:.4}{joint}", reason_name(o.reason), rec.sigma);
            let level = match o.reason {
                Reason::Stalled | Reason::InvalidInput | Reason::BoundsInverted => Level::Warning,
                _ => Level::Info,
            };
            let important =
                matches!(o.reason, Reason::Stalled | Reason::InvalidInput | Reason::Stopped | Reason::Stopping);
            if important || self.transitions < MAX_TRANSITION_EVENTS {
                self.put(|log| log.event(t, level, &text));
            } else if self.transitions == MAX_TRANSITION_EVENTS {
                self.put(|log| {
                    log.event(t, Level::Info, "further reason changes are not logged (see /pvc/state.reason)")
                });
            }
            self.transitions += 1;
            self.last_reason = o.reason;
        }
        if !self.scaling_logged && o.gamma < 1.0 - 1e-9 {
            self.scaling_logged = true;
            let text = format!("scaling engaged: γ = {:.4} at σ = {:.4}", o.gamma, rec.sigma);
            self.put(|log| log.event(t, Level::Info, &text));
        }
    }
}

impl Sink for Recorder<'_> {
    fn record(&mut self, rec: &StepRecord) {
        self.flush_nominal(rec.t);
        self.events(rec);
        let o = &rec.pvc;
        if let Some(j) = o.limiting_joint {
            if o.limits_active && j < self.limiting.len() {
                self.limiting[j] += 1;
            }
        }
        let state = pvc_log::state_message(rec);
        let joints = pvc_log::joints_message(rec, &self.lo, &self.hi);
        let norm = joints.input_normalized.clone();
        self.put(|log| log.state(&state));
        self.put(|log| log.joints(&joints));
        if let (Some(tcp), Some(mm)) = (pvc_log::tcp_message(rec), rec.tcp_error_mm) {
            self.put(|log| log.tcp_error(&tcp));
            self.series.tcp_mm.push(mm);
        }
        let s = &mut self.series;
        s.sigma.push(o.sigma);
        s.sigma_dot.push(o.sigma_dot);
        s.sigma_ddot.push(o.sigma_ddot);
        s.v1.push(o.v1);
        s.v2.push(o.v2);
        s.gamma.push(o.gamma);
        s.tau_normalized.push(norm);
    }
}

/// What a run produced, for the summary.
pub struct Run {
    /// The loop's metrics.
    pub metrics: RunMetrics,
    /// Per-period series for the figure.
    pub series: Series6,
    /// Saturated periods per limiting joint.
    pub limiting: Vec<u64>,
    /// Time-optimal traversal time (s).
    pub t_star: f64,
    /// Why the run did not finish, if it did not.
    pub failure: Option<String>,
    /// Traversal time of the nominal (possibly smoothed) profile (s).
    pub nominal_time: f64,
}

/// `simulate`: the whole command. Returns the stdout text.
pub fn run(file: &Path, o: &Overrides, out: &SimOutputs, quiet: bool, json: bool) -> Result<String, CliError> {
    let prep = prepare(file, o.intervals)?;
    let parts = loop_parts(&prep, o)?;
    for p in [&out.mcap, &out.json].into_iter().flatten() {
        crate::output::check_writable(p)?;
    }
    if let Some(dir) = &out.plot {
        crate::solve::check_plot_dir(dir)?;
    }
    let result = profile_result(&prep, o, quiet)?;
    let mut log = match &out.mcap {
        Some(p) => Some(RunLog::create(p, &run_info(&prep, "simulate"))?),
        None => None,
    };
    let run = simulate(&prep, &parts, &result, log.as_mut(), quiet);
    let run = match run {
        Ok(r) => r,
        Err(e) => {
            if let Some(l) = log.as_mut() {
                let _ = l.event(l.last_time(), Level::Error, &e.to_string());
            }
            return Err(e);
        }
    };
    let summary = summary_json(&prep, &run);
    if let Some(mut l) = log {
        let entries = summary_entries(&summary);
        let finish = l.summary(entries).and_then(|_| l.finish());
        finish?;
    }
    if let Some(dir) = &out.plot {
        std::fs::create_dir_all(dir).map_err(|e| CliError::Write { file: dir.clone(), message: e.to_string() })?;
        crate::plot::save(&run_figure(&result, &run), dir, "simulate")?;
    }
    if let Some(p) = &out.json {
        crate::output::write_atomic(p, summary.to_string().as_bytes())?;
    }
    if let Some(f) = &run.failure {
        // the summary of a failed run still goes to stdout, the error to stderr
        if json {
            crate::print_stdout(&serde_json::to_string_pretty(&summary).unwrap_or_default());
        } else if !quiet {
            crate::print_stdout(&summary_text(&prep, &run));
        }
        return Err(CliError::Simulation(f.clone()));
    }
    if json {
        return serde_json::to_string_pretty(&summary)
            .map_err(|e| CliError::Write { file: "stdout".into(), message: e.to_string() });
    }
    Ok(summary_text(&prep, &run))
}

fn simulate(
    prep: &Prepared,
    parts: &LoopParts,
    r: &ResultFile,
    log: Option<&mut RunLog>,
    quiet: bool,
) -> Result<Run, CliError> {
    let n = prep.dof;
    let path: &CliPath = &prep.path.path;
    let profile = Profile::new(&r.s, &r.v1, &r.v2).map_err(|e| CliError::Solve(format!("profile unusable: {e:?}")))?;
    let setup = |e: String| CliError::Simulation(format!("setup: {e}"));
    let (s0, _) = profile.s_range();
    let (mut q0, mut dq, mut ddq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    path.eval(s0, &mut q0, &mut dq, &mut ddq);
    let controller =
        ThesisController::new(&parts.gain, &parts.time_constant, &parts.pid).map_err(|e| setup(e.to_string()))?;
    let mut plant = JointPlant::new(&parts.gain, &parts.time_constant, &q0)
        .and_then(|p| p.with_gain_factors(&parts.gain_factor))
        .and_then(|p| p.with_input_limits(&prep.input_min, &prep.input_max))
        .map_err(|e| setup(e.to_string()))?;
    if let Some((nq, nqd, seed)) = &parts.noise {
        plant = plant.with_noise(nq, nqd, *seed).map_err(|e| setup(e.to_string()))?;
    }
    let pvc = Pvc::new(parts.pvc, profile.s_range()).map_err(|e| setup(e.to_string()))?;
    // T*: the time-optimal traversal time (before smoothing), the thesis's reference.
    let t_star = if r.time_optimal > 0.0 { r.time_optimal } else { r.traversal_time };
    let t_max = parts.t_max.unwrap_or(10.0 * r.traversal_time + 1.0);
    let settings = LoopSettings { t_max, settle_time: 0.0, t_star: Some(t_star), ..LoopSettings::default() };
    let mut cl = ClosedLoop::new(
        pvc,
        profile,
        path,
        controller,
        plant,
        parts.kinematics,
        &prep.input_min,
        &prep.input_max,
        settings,
    )
    .map_err(|e| setup(e.to_string()))?;
    let mut nominal = nominal_points(r).into_iter();
    let next_nominal = nominal.next();
    let mut rec = Recorder {
        log,
        error: None,
        lo: prep.input_min.clone(),
        hi: prep.input_max.clone(),
        nominal,
        next_nominal,
        series: Series6::default(),
        last_reason: Reason::Off,
        transitions: 0,
        scaling_logged: false,
        limiting: vec![0; n],
    };
    let text = format!(
        "started: nominal T = {:.4} s (T* = {t_star:.4} s), h = {} s, α = {}, k = {}",
        r.traversal_time, parts.pvc.h, parts.pvc.alpha, parts.pvc.k
    );
    rec.put(|l| l.event(0.0, Level::Info, &text));
    let mut progress = crate::progress::Progress::bar(1000, "simulating", quiet);
    while !cl.done() {
        cl.step(&mut rec);
        if let Some(e) = rec.error.take() {
            return Err(CliError::Log(e));
        }
        progress.update((1000.0 * cl.pvc().sigma().clamp(0.0, 1.0)) as u64);
    }
    progress.finish();
    let metrics = *cl.metrics();
    let t_end = cl.time();
    // keep the file in log-time order: nominal points up to the end, the end event, the rest
    rec.flush_nominal(t_end);
    let failure = match metrics.outcome {
        Some(Outcome::ReachedEnd) => {
            let text = format!(
                "reached the end: T = {:.4} s, T/T* = {:.4}",
                metrics.traversal_time,
                metrics.traversal_time / t_star
            );
            rec.put(|l| l.event(t_end, Level::Info, &text));
            None
        }
        Some(Outcome::Stalled) => {
            let text = format!(
                "stalled at σ = {:.4} of {:.4} after {t_end:.3} s: the PVC came to rest short of the end",
                metrics.final_sigma,
                r.s[r.s.len() - 1]
            );
            rec.put(|l| l.event(t_end, Level::Error, &text));
            Some(text)
        }
        _ => {
            let text = format!(
                "did not reach the end of the path within t_max = {t_max} s (σ = {:.4} of {:.4}, last reason {})",
                metrics.final_sigma,
                r.s[r.s.len() - 1],
                reason_name(rec.last_reason)
            );
            rec.put(|l| l.event(t_end, Level::Error, &text));
            Some(text)
        }
    };
    rec.flush_nominal(f64::INFINITY);
    if let Some(e) = rec.error.take() {
        return Err(CliError::Log(e));
    }
    Ok(Run { metrics, series: rec.series, limiting: rec.limiting, t_star, failure, nominal_time: r.traversal_time })
}
