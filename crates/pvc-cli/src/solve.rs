//! `pvc-cli solve`: problem file → time-optimal profile → summary, JSON, CSV, plots, MCAP.
//!
//! The order guarantees that bad input writes nothing: load and check everything, check that
//! every output directory exists, solve, and only then write the outputs (each atomically).

use std::path::{Path, PathBuf};

use pvc_opt::models::{AccelerationLimits, JointModels, LinearDynamics, VelocityLimits};
use pvc_opt::{Backend, Problem, SmoothingSettings, Solution, SolveError, SolveSettings};

use crate::build::{self, BuiltPath};
use crate::error::CliError;
use crate::plot::{unit_limit_lines, Figure, Panel, Series, Stroke};
use crate::problem::{self, Loaded, ModelSpec};
use crate::result::{row_name, ResultFile};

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

/// A problem ready to solve: the path, the pvc-opt problem and the settings.
pub struct Prepared {
    /// The loaded file.
    pub loaded: Loaded,
    /// The path.
    pub path: BuiltPath,
    /// Joints.
    pub dof: usize,
    /// The solver's problem.
    pub problem: Problem,
    /// The solver's settings.
    pub settings: SolveSettings,
    /// Input limits (model input unit).
    pub input_min: Vec<f64>,
    /// Input limits (model input unit).
    pub input_max: Vec<f64>,
    /// Unit of the inputs (`rad/s` or `N·m`-like `input unit`).
    pub input_unit: String,
}

/// Loads, checks and builds everything a solve needs; writes nothing.
pub fn prepare(file: &Path, intervals: Option<usize>) -> Result<Prepared, CliError> {
    let mut loaded = problem::load(file)?;
    if let Some(n) = intervals {
        loaded.problem.grid.intervals = n;
    }
    let p = &loaded.problem;
    if let (Some(np), Some(nm)) = (problem::path_joints(&p.path), build::model_joints(&p.model)) {
        joint_count(np, nm, "the model")?;
    }
    let path = build::path(&loaded)?;
    let n = pvc_core::path::PathEval::dof(&path.path);
    if let Some(nm) = build::model_joints(&p.model) {
        joint_count(n, nm, "the model")?;
    }
    let (input_min, input_max) = problem::input_limits(&p.limits, n)?;
    let mut pb = Problem::new(build::shared(&path.path));
    let input_unit = match &p.model {
        ModelSpec::JointModels { .. } => {
            let (k, t) = build::joint_models(&p.model, n)?;
            let m = JointModels::new(k, t, input_min.clone(), input_max.clone()).map_err(|e| model_err("model", e))?;
            pb = pb.with(m);
            "rad/s"
        }
        ModelSpec::Linear { mass, damping } => {
            let m = build::matrix("model.mass", mass, n)?;
            let d = build::matrix("model.damping", damping, n)?;
            let to = |v: &[f64]| pvc_opt_matrix(v, n);
            let lin = LinearDynamics::new(to(&m), to(&d), input_min.clone(), input_max.clone())
                .map_err(|e| model_err("model", e))?;
            pb = pb.with(lin);
            "model input unit"
        }
    };
    if let Some(v) = &p.limits.velocity {
        problem::positive_limits("limits.velocity", v, n)?;
        pb = pb.with(VelocityLimits::new(v.clone()).map_err(|e| model_err("limits.velocity", e))?);
    }
    if let Some(a) = &p.limits.acceleration {
        problem::positive_limits("limits.acceleration", a, n)?;
        pb = pb.with(AccelerationLimits::symmetric(a.clone()).map_err(|e| model_err("limits.acceleration", e))?);
    }
    let b = &p.boundary;
    problem::check_scalar("boundary.start_speed", b.start_speed, |x| x >= 0.0, "≥ 0 1/s")?;
    problem::check_scalar("boundary.end_speed", b.end_speed, |x| x >= 0.0, "≥ 0 1/s")?;
    pb = pb.boundary_speeds(b.start_speed, b.end_speed);
    let settings = settings(&loaded)?;
    Ok(Prepared { loaded, path, dof: n, problem: pb, settings, input_min, input_max, input_unit: input_unit.into() })
}

fn pvc_opt_matrix(v: &[f64], n: usize) -> nalgebra::DMatrix<f64> {
    nalgebra::DMatrix::from_row_slice(n, n, v)
}

fn joint_count(path: usize, other: usize, what: &str) -> Result<(), CliError> {
    if path != other {
        let message = format!("has {path} joints but {what} has {other}");
        return Err(CliError::invalid("path", message));
    }
    Ok(())
}

fn model_err(field: &str, e: pvc_opt::ModelError) -> CliError {
    CliError::invalid(field, e.to_string())
}

fn settings(loaded: &Loaded) -> Result<SolveSettings, CliError> {
    let p = &loaded.problem;
    if p.grid.intervals < 2 {
        return Err(CliError::invalid("grid.intervals", format!("is {}; must be ≥ 2", p.grid.intervals)));
    }
    let backend = match p.grid.backend.as_deref() {
        None | Some("auto") => Backend::Auto,
        Some("socp") => Backend::Socp,
        Some("reachability") => Backend::Reachability,
        Some(o) => {
            return Err(CliError::invalid("grid.backend", format!("`{o}`: expected auto, socp or reachability")))
        }
    };
    let smoothing = match &p.smoothing {
        None => None,
        Some(s) => {
            problem::check_scalar("smoothing.time_slack", s.time_slack, |x| x > 0.0, "> 0")?;
            let mut out = SmoothingSettings { epsilon: s.time_slack, ..SmoothingSettings::default() };
            if let Some(w) = s.weight_acceleration {
                problem::check_scalar("smoothing.weight_acceleration", w, |x| x >= 0.0, "≥ 0")?;
                out.weight_acceleration = w;
            }
            if let Some(w) = s.weight_input {
                problem::check_scalar("smoothing.weight_input", w, |x| x >= 0.0, "≥ 0")?;
                out.weight_input = w;
            }
            Some(out)
        }
    };
    Ok(SolveSettings { intervals: p.grid.intervals, backend, smoothing, ..SolveSettings::default() })
}

/// Runs the solver (with a spinner after a second), mapping its errors to one message.
pub fn run_solver(prep: &Prepared, quiet: bool) -> Result<Solution, CliError> {
    let spinner = crate::progress::Progress::spinner("solving", quiet);
    let r = pvc_opt::solve(&prep.problem, &prep.settings);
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
    let prep = prepare(file, out.intervals)?;
    for p in [&out.json, &out.csv, &out.mcap].into_iter().flatten() {
        crate::output::check_writable(p)?;
    }
    if let Some(dir) = &out.plot {
        check_plot_dir(dir)?;
    }
    let sol = run_solver(&prep, quiet)?;
    let result = ResultFile::from_solution(&sol, &file.display().to_string(), &prep.input_unit);
    write_outputs(&prep, &result, out)?;
    if json {
        return serde_json::to_string_pretty(&summary_json(&prep, &result))
            .map_err(|e| CliError::Write { file: "stdout".into(), message: e.to_string() });
    }
    Ok(summary_text(&prep, &result) + &refinement_text(&sol))
}

/// One line on the grid refinement of `pvc_opt` (empty when it was off), saying whether the
/// dense-check target was met.
fn refinement_text(sol: &Solution) -> String {
    let Some(rep) = &sol.refinement else { return String::new() };
    let first = rep.history.first().map_or(sol.intervals(), |r| r.intervals);
    let outcome = match &rep.outcome {
        pvc_opt::RefinementOutcome::TargetMet => "target met".to_string(),
        other => format!("TARGET NOT MET ({other:?})"),
    };
    format!(
        "grid refinement: {first} → {} intervals in {} rounds, dense target {:.0e}: {outcome}\n",
        sol.intervals(),
        rep.rounds,
        rep.target
    )
}

/// Checks that a plot directory exists or can be created (its parent exists).
pub fn check_plot_dir(dir: &Path) -> Result<(), CliError> {
    if dir.is_dir() {
        return Ok(());
    }
    crate::output::check_writable(&dir.join("x")).or_else(|_| crate::output::check_writable(dir))
}

fn write_outputs(prep: &Prepared, result: &ResultFile, out: &Outputs) -> Result<(), CliError> {
    if let Some(p) = &out.json {
        let text = serde_json::to_string_pretty(result)
            .map_err(|e| CliError::Write { file: p.clone(), message: e.to_string() })?;
        crate::output::write_atomic(p, text.as_bytes())?;
    }
    if let Some(p) = &out.csv {
        crate::output::write_atomic(p, result.csv().as_bytes())?;
    }
    if let Some(dir) = &out.plot {
        std::fs::create_dir_all(dir).map_err(|e| CliError::Write { file: dir.clone(), message: e.to_string() })?;
        crate::plot::save(&profile_figure(result, &prep.input_unit), dir, "solve")?;
    }
    if let Some(p) = &out.mcap {
        let mut log = pvc_log::RunLog::create(p, &crate::simulate::run_info(prep, "solve"))?;
        log.event(0.0, pvc_log::Level::Info, &format!("solved: T = {:.4} s", result.traversal_time))?;
        crate::simulate::log_nominal(&mut log, result)?;
        log.summary(summary_entries(result))?;
        log.finish()?;
    }
    Ok(())
}

/// The solve's summary figures (MCAP `summary` metadata).
pub fn summary_entries(r: &ResultFile) -> std::collections::BTreeMap<String, String> {
    let mut m = std::collections::BTreeMap::new();
    m.insert("optimal_traversal_time".into(), format!("{}", r.traversal_time));
    m.insert("time_optimal".into(), format!("{}", r.time_optimal));
    m.insert("solve_status".into(), r.status.clone());
    m.insert("intervals".into(), r.intervals.to_string());
    m.insert("dense_check_max".into(), format!("{}", r.check.dense_max));
    m
}

/// Figures 2.1–2.3 / 4.7–4.9: `v1(s)`, `v2(s)`, `τ_i/τmax_i`.
pub fn profile_figure(r: &ResultFile, input_unit: &str) -> Figure {
    let s = r.s.clone();
    let mut tau = Vec::new();
    for (c, j) in r.tau_joints.iter().enumerate() {
        let y = r.tau_normalized.iter().map(|row| row[c]).collect();
        tau.push(Series::new(format!("q{j}"), s.clone(), y, c, Stroke::Solid));
    }
    tau.extend(unit_limit_lines(&s));
    Figure {
        panels: vec![
            Panel {
                title: format!("Velocity profile v1(s), T = {:.3} s", r.traversal_time),
                x_label: "path parameter s [-]".into(),
                y_label: "v1 = ds/dt [1/s]".into(),
                series: vec![Series::new("v1", s.clone(), r.v1.clone(), 0, Stroke::Solid)],
            },
            Panel {
                title: "Acceleration profile v2(s)".into(),
                x_label: "path parameter s [-]".into(),
                y_label: "v2 = d²s/dt² [1/s²]".into(),
                series: vec![Series::new("v2", s.clone(), r.v2.clone(), 1, Stroke::Solid)],
            },
            Panel {
                title: format!("Normalised inputs τ_i / τmax_i (τ in {input_unit})"),
                x_label: "path parameter s [-]".into(),
                y_label: "τ / τmax [-]".into(),
                series: tau,
            },
        ],
    }
}

/// Where each row binds: `(row, s_start, s_end, last node)` for consecutive grid points
/// with the same binding row.
fn binding_spans(r: &ResultFile) -> Vec<(String, f64, f64, usize)> {
    let mut spans: Vec<(String, f64, f64, usize)> = Vec::new();
    for (k, b) in r.binding.iter().enumerate() {
        let Some(name) = b else { continue };
        match spans.last_mut() {
            // stretches of one row with gaps of up to 3 grid points read as one
            Some(last) if &last.0 == name && k <= last.3 + 4 => {
                last.2 = r.s[k];
                last.3 = k;
            }
            _ => spans.push((name.clone(), r.s[k], r.s[k], k)),
        }
    }
    spans
}

fn binding_text(r: &ResultFile) -> String {
    let spans = binding_spans(r);
    if spans.is_empty() {
        return "  nothing binds (the profile is limited by the boundary speeds only)\n".into();
    }
    let mut out = String::new();
    for (name, a, b, _) in spans.iter().take(12) {
        out += &format!("  {name:<16} s ∈ [{a:.3}, {b:.3}]\n");
    }
    if spans.len() > 12 {
        out += &format!("  … and {} more stretches\n", spans.len() - 12);
    }
    out
}

/// The first summary line of both commands: the problem's name (or file), joints, the path.
pub fn header_line(prep: &Prepared) -> String {
    let name = prep.loaded.problem.name.clone().unwrap_or_else(|| prep.loaded.file.display().to_string());
    format!("{name}: {} joints, {}\n", prep.dof, prep.path.note)
}

fn summary_text(prep: &Prepared, r: &ResultFile) -> String {
    let mut out = header_line(prep);
    out += &format!(
        "T = {:.4} s (time-optimal {:.4} s)   grid N = {}   status {} ({})\n",
        r.traversal_time, r.time_optimal, r.intervals, r.status, r.backend
    );
    out += &format!(
        "iterations: {} convex solves ({} smoothing), {} interior-point   solve time {:.3} s\n",
        r.scp_iterations, r.smoothing_iterations, r.interior_point_iterations, r.solve_time
    );
    out += "binding constraints:\n";
    out += &binding_text(r);
    let worst = match (&r.check.worst_row, r.check.worst_s) {
        (Some(row), Some(s)) => format!(" ({row} at s = {s:.4})"),
        _ => String::new(),
    };
    out += &format!(
        "dense check ({}× grid): max violation {:.2e} of the bound{worst}; at collocation points {:.2e}\n",
        r.check.dense_factor, r.check.dense_max, r.check.collocation_max
    );
    out
}

fn summary_json(prep: &Prepared, r: &ResultFile) -> serde_json::Value {
    serde_json::json!({
        "problem_file": prep.loaded.file.display().to_string(),
        "dof": prep.dof,
        "path": prep.path.note,
        "traversal_time": r.traversal_time,
        "time_optimal": r.time_optimal,
        "intervals": r.intervals,
        "status": r.status,
        "backend": r.backend,
        "scp_iterations": r.scp_iterations,
        "smoothing_iterations": r.smoothing_iterations,
        "interior_point_iterations": r.interior_point_iterations,
        "solve_time": r.solve_time,
        "check": r.check,
        "binding": binding_spans(r).iter().map(|(row, a, b, _)| serde_json::json!({"row": row, "s_start": a, "s_end": b})).collect::<Vec<_>>(),
    })
}
