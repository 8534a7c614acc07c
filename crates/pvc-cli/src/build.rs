//! From a validated problem file to the objects pvc-opt and pvc-core work with: the path,
//! the model and limits (as pvc-opt constraints), the plant and controller parameters.
//!
//! Every check that can name a field is done here, before any solve or output file, so bad
//! input ends with one message and nothing written.

use std::sync::Arc;

use pvc_core::closed_loop::HintedPath;
use pvc_core::path::PathEval;
use pvc_opt::path::{Boundary, CubicSpline, FitOptions, Line, Parametrisation, PathError, SplineOptions};

use crate::error::CliError;
use crate::problem::{self, Loaded, ModelSpec, PathSpec};

/// The path of a problem: a line or a spline (the CLI's own type, so that it can implement
/// the closed loop's [`HintedPath`]).
#[derive(Clone, Debug)]
pub enum CliPath {
    /// A straight line in joint space.
    Line(Line),
    /// A cubic spline (through waypoints or fitted to a recording).
    Spline(CubicSpline),
}

impl PathEval for CliPath {
    fn dof(&self) -> usize {
        match self {
            CliPath::Line(l) => l.dof(),
            CliPath::Spline(s) => s.dof(),
        }
    }

    fn s_range(&self) -> (f64, f64) {
        match self {
            CliPath::Line(l) => l.s_range(),
            CliPath::Spline(s) => s.as_ref().s_range(),
        }
    }

    fn eval(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        match self {
            CliPath::Line(l) => l.eval(s, q, dq, ddq),
            CliPath::Spline(sp) => sp.as_ref().eval(s, q, dq, ddq),
        }
    }
}

impl HintedPath for CliPath {
    fn eval_hinted(&self, hint: &mut usize, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        match self {
            CliPath::Line(l) => l.eval(s, q, dq, ddq),
            CliPath::Spline(sp) => *hint = sp.as_ref().eval_from(*hint, s, q, dq, ddq),
        }
    }
}

/// What was built from the path section, with a note for the summary (fit quality).
pub struct BuiltPath {
    /// The path.
    pub path: CliPath,
    /// e.g. "CSV fit: 412 samples, 38 knots, max deviation 8.1e-4 rad".
    pub note: String,
}

fn path_error(what: &str, e: PathError) -> CliError {
    CliError::Path(format!("{what}: {e}"))
}

/// Builds the path of the problem (reading the CSV file if there is one).
pub fn path(loaded: &Loaded) -> Result<BuiltPath, CliError> {
    match &loaded.problem.path {
        PathSpec::Line { start, end } => {
            problem::check_finite("path.start", start)?;
            problem::check_vec("path.end", end, start.len())?;
            let line = Line::new(start, end).map_err(|e| path_error("path (line)", e))?;
            Ok(BuiltPath { path: CliPath::Line(line), note: "straight line".into() })
        }
        PathSpec::Waypoints { points, parametrisation, boundary } => waypoints(points, parametrisation, boundary),
        PathSpec::Csv { file, tolerance, max_knots } => {
            problem::check_scalar("path.tolerance", *tolerance, |x| x > 0.0, "> 0 rad")?;
            let file = loaded.resolve(file);
            let samples = crate::pathcsv::read(&file)?;
            let mut options = FitOptions::with_tolerance(*tolerance);
            if let Some(k) = max_knots {
                options.max_knots = *k;
            }
            let what = format!("path CSV {}", file.display());
            let (spline, report) =
                CubicSpline::fit_recording(&samples.data, samples.dof, &options).map_err(|e| path_error(&what, e))?;
            let note = format!(
                "fit of {} samples ({}): {} knots, max deviation {:.2e} rad (tolerance {:.1e})",
                report.samples,
                file.display(),
                report.knots,
                report.max_deviation,
                tolerance
            );
            Ok(BuiltPath { path: CliPath::Spline(spline), note })
        }
    }
}

fn waypoints(points: &[Vec<f64>], param: &Option<String>, boundary: &Option<String>) -> Result<BuiltPath, CliError> {
    let dof = points.first().map_or(0, |r| r.len());
    for (i, row) in points.iter().enumerate() {
        problem::check_vec(&format!("path.points[{i}]"), row, dof)?;
    }
    let parametrisation = match param.as_deref() {
        None | Some("chord_length") => Parametrisation::ChordLength,
        Some("uniform") => Parametrisation::Uniform,
        Some(other) => {
            return Err(CliError::invalid(
                "path.parametrisation",
                format!("`{other}`: expected chord_length or uniform"),
            ))
        }
    };
    let boundary = match boundary.as_deref() {
        None | Some("not_a_knot") => Boundary::NotAKnot,
        Some("natural") => Boundary::Natural,
        Some("zero_slopes") => Boundary::zero_slopes(dof),
        Some(other) => {
            return Err(CliError::invalid(
                "path.boundary",
                format!("`{other}`: expected not_a_knot, natural or zero_slopes"),
            ))
        }
    };
    let flat: Vec<f64> = points.iter().flatten().copied().collect();
    let options = SplineOptions { parametrisation, boundary };
    let spline = CubicSpline::through_waypoints(&flat, dof, &options).map_err(|e| path_error("path.points", e))?;
    Ok(BuiltPath { path: CliPath::Spline(spline), note: format!("spline through {} waypoints", points.len()) })
}

/// Gains `K_i` and time constants `T_i` (s) of joint models.
pub type JointParameters = (Vec<f64>, Vec<f64>);

/// The model as the thesis's joint-model parameters `K`, `T`, when it has that form: joint
/// models, or a diagonal linear model (`K = 1/d`, `T = m/d`). `None` for a coupled `M`, `D`.
pub fn joint_parameters(model: &ModelSpec, n: usize) -> Result<Option<JointParameters>, CliError> {
    match model {
        ModelSpec::JointModels { .. } => {
            let (k, t) = joint_models(model, n)?;
            Ok(Some((k, t)))
        }
        ModelSpec::Linear { mass, damping } => {
            let (m, d) = (matrix("model.mass", mass, n)?, matrix("model.damping", damping, n)?);
            let diagonal = (0..n).all(|i| (0..n).all(|j| i == j || (m[i * n + j] == 0.0 && d[i * n + j] == 0.0)));
            if !diagonal || (0..n).any(|i| d[i * n + i] <= 0.0 || m[i * n + i] <= 0.0) {
                return Ok(None);
            }
            let k = (0..n).map(|i| 1.0 / d[i * n + i]).collect();
            let t = (0..n).map(|i| m[i * n + i] / d[i * n + i]).collect();
            Ok(Some((k, t)))
        }
    }
}

/// `K`, `T` of a joint-models section (preset and overrides), checked for `n` joints.
pub fn joint_models(model: &ModelSpec, n: usize) -> Result<(Vec<f64>, Vec<f64>), CliError> {
    let ModelSpec::JointModels { preset, gain, time_constant } = model else {
        return Err(CliError::invalid("model.kind", "is not joint_models"));
    };
    let (mut k, mut t) = match preset.as_deref() {
        Some("irb140") => {
            let m = pvc_opt::models::JointModels::irb140();
            (Some(m.k), Some(m.t))
        }
        Some(other) => {
            return Err(CliError::invalid("model.preset", format!("`{other}` is not a known preset (irb140)")))
        }
        None => (None, None),
    };
    if gain.is_some() {
        k = gain.clone();
    }
    if time_constant.is_some() {
        t = time_constant.clone();
    }
    let k = k.ok_or_else(|| CliError::invalid("model.gain", "is missing (give it, or preset = \"irb140\")"))?;
    let t =
        t.ok_or_else(|| CliError::invalid("model.time_constant", "is missing (give it, or preset = \"irb140\")"))?;
    problem::check_vec("model.gain", &k, n)?;
    problem::check_vec("model.time_constant", &t, n)?;
    if let Some(j) = k.iter().position(|&x| x == 0.0) {
        return Err(CliError::invalid("model.gain", format!("joint {}: K must be non-zero", j + 1)));
    }
    if let Some(j) = t.iter().position(|&x| x < 0.0) {
        return Err(CliError::invalid("model.time_constant", format!("joint {}: T must be ≥ 0 s", j + 1)));
    }
    Ok((k, t))
}

/// A square `n × n` matrix from TOML rows, row-major, finite.
pub fn matrix(field: &str, rows: &[Vec<f64>], n: usize) -> Result<Vec<f64>, CliError> {
    if rows.len() != n {
        return Err(CliError::invalid(field, format!("has {} rows but the path has {n} joints", rows.len())));
    }
    let mut out = Vec::with_capacity(n * n);
    for (i, r) in rows.iter().enumerate() {
        problem::check_vec(&format!("{field}[{i}]"), r, n)?;
        out.extend_from_slice(r);
    }
    Ok(out)
}

/// The number of joints of the model section, if it says (for the count check against the
/// path).
pub fn model_joints(model: &ModelSpec) -> Option<usize> {
    match model {
        ModelSpec::JointModels { preset, gain, time_constant } => gain
            .as_ref()
            .map(|v| v.len())
            .or(time_constant.as_ref().map(|v| v.len()))
            .or(preset.as_deref().filter(|p| *p == "irb140").map(|_| 6)),
        ModelSpec::Linear { mass, .. } => Some(mass.len()),
    }
}

/// Shared handle of the path for pvc-opt.
pub fn shared(path: &CliPath) -> Arc<dyn PathEval + Send + Sync> {
    Arc::new(path.clone())
}
