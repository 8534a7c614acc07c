//! The path of a problem: [`JointPath`] (a line or a cubic spline, the one type both faces
//! hold, so that it implements the closed loop's [`HintedPath`]) built from the `[path]`
//! table, and the recorded-path CSV reader (`q1..qn`, rad).

use std::path::Path;

use pvc_core::closed_loop::HintedPath;
use pvc_core::path::PathEval;
use pvc_opt::path::{Boundary, CubicSpline, FitOptions, Line, Parametrisation, SplineOptions};
use pvc_opt::robot::RobotModel;

use crate::check::Checker;
use crate::error::{read_csv_text, SpecError};
use crate::schema::PathSpec;

/// A joint-space path `q = f(s)`: a straight line or a C2 cubic spline.
#[derive(Clone, Debug)]
pub enum JointPath {
    /// A straight line in joint space.
    Line(Line),
    /// A cubic spline (through waypoints, fitted to a recording, or from coefficients).
    Spline(CubicSpline),
}

impl PathEval for JointPath {
    fn dof(&self) -> usize {
        match self {
            JointPath::Line(l) => l.dof(),
            JointPath::Spline(s) => s.dof(),
        }
    }

    fn s_range(&self) -> (f64, f64) {
        match self {
            JointPath::Line(l) => l.s_range(),
            JointPath::Spline(s) => s.s_range(),
        }
    }

    fn eval(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        match self {
            JointPath::Line(l) => l.eval(s, q, dq, ddq),
            JointPath::Spline(sp) => sp.eval(s, q, dq, ddq),
        }
    }

    fn breakpoints(&self) -> &[f64] {
        match self {
            JointPath::Line(l) => l.breakpoints(),
            JointPath::Spline(s) => s.breakpoints(),
        }
    }
}

impl HintedPath for JointPath {
    fn eval_hinted(&self, hint: &mut usize, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        match self {
            JointPath::Line(l) => l.eval(s, q, dq, ddq),
            JointPath::Spline(sp) => *hint = sp.as_ref().eval_from(*hint, s, q, dq, ddq),
        }
    }
}

/// The path of a problem with a one-line note for summaries (e.g. the fit's quality).
#[derive(Clone, Debug)]
pub struct BuiltPath {
    /// The path.
    pub path: JointPath,
    /// e.g. "fit of 9001 samples (…): 100 knots, max deviation 7.62e-4 rad".
    pub note: String,
}

/// IK points of a `tool_line` path when `waypoints` is not given.
pub const DEFAULT_TOOL_LINE_WAYPOINTS: usize = 41;

/// Builds the `[path]` table (reading the CSV recording if there is one; a `tool_line` runs
/// the `robot`'s tool).
pub fn build(spec: &PathSpec, robot: Option<&RobotModel>, ck: &Checker<'_>) -> Result<BuiltPath, SpecError> {
    match spec {
        PathSpec::ToolLine { start, end_position, waypoints } => {
            let robot = robot.ok_or_else(|| ck.error("path.kind", "`tool_line` needs a [robot] table"))?;
            ck.joints("path.start", start, robot.dof())?;
            ck.finite("path.end_position", end_position)?;
            let k = waypoints.unwrap_or(DEFAULT_TOOL_LINE_WAYPOINTS);
            ck.count("path.waypoints", k, 2, pvc_opt::robot::MAX_LINE_WAYPOINTS)?;
            let spline = robot.tool_line_path(start, *end_position, k).map_err(|e| ck.error("path", e.to_string()))?;
            let mut ws = robot.workspace();
            robot.set_configuration(&mut ws, start);
            let length = (nalgebra::Vector3::from(*end_position) - robot.tool_position(&ws)).norm();
            let note = format!("tool line of {length:.4} m by inverse kinematics at {k} points");
            Ok(BuiltPath { path: JointPath::Spline(spline), note })
        }
        PathSpec::Line { start, end } => {
            ck.joint_count("path.start", start.len())?;
            ck.positions("path.start", start, start.len())?;
            ck.positions("path.end", end, start.len())?;
            let line = Line::new(start, end).map_err(|e| ck.error("path", e.to_string()))?;
            Ok(BuiltPath { path: JointPath::Line(line), note: "straight line".into() })
        }
        PathSpec::Waypoints { .. } => waypoints(spec, ck),
        PathSpec::Csv { file, tolerance, max_knots } => {
            ck.scalar("path.tolerance", *tolerance, |x| x > 0.0, "> 0 rad")?;
            let file = ck.resolve(file);
            let samples = read_samples(&file)?;
            let mut options = FitOptions::with_tolerance(*tolerance);
            if let Some(k) = max_knots {
                options.max_knots = *k;
            }
            let (spline, report) = CubicSpline::fit_recording(&samples.data, samples.dof, &options)
                .map_err(|e| ck.error("path.file", format!("{}: {e}", file.display())))?;
            let note = format!(
                "fit of {} samples ({}): {} knots, max deviation {:.2e} rad (tolerance {:.1e})",
                report.samples,
                file.display(),
                report.knots,
                report.max_deviation,
                tolerance
            );
            Ok(BuiltPath { path: JointPath::Spline(spline), note })
        }
    }
}

fn waypoints(spec: &PathSpec, ck: &Checker<'_>) -> Result<BuiltPath, SpecError> {
    let PathSpec::Waypoints { points, parametrisation, boundary, start_slope, end_slope } = spec else {
        return Err(ck.error("path.kind", "is not waypoints"));
    };
    if points.len() < 2 {
        return Err(ck.error("path.points", format!("has {} waypoints; a path needs at least 2", points.len())));
    }
    let limit = pvc_io::limits::MAX_WAYPOINTS;
    if points.len() > limit {
        return Err(ck.error("path.points", format!("has {} waypoints; the limit is {limit}", points.len())));
    }
    let dof = points.first().map_or(0, |r| r.len());
    ck.joint_count("path.points[1]", dof)?;
    for (i, row) in points.iter().enumerate() {
        ck.positions(&format!("path.points[{}]", i + 1), row, dof)?;
    }
    for (key, slope) in [("path.start_slope", start_slope), ("path.end_slope", end_slope)] {
        if let Some(v) = slope {
            ck.joints(key, v, dof)?;
        }
    }
    let param = parametrisation.as_deref().unwrap_or(Parametrisation::default().as_str());
    let parametrisation = ck.name("path.parametrisation", param, Parametrisation::NAMES)?;
    let name = boundary.as_deref().unwrap_or("not_a_knot");
    let boundary = Boundary::named(name, start_slope.clone(), end_slope.clone(), dof)
        .map_err(|e| ck.error("path.boundary", format!("`{name}`: {e}")))?;
    let flat: Vec<f64> = points.iter().flatten().copied().collect();
    let options = SplineOptions { parametrisation, boundary };
    let spline =
        CubicSpline::through_waypoints(&flat, dof, &options).map_err(|e| ck.error("path.points", e.to_string()))?;
    Ok(BuiltPath { path: JointPath::Spline(spline), note: format!("spline through {} waypoints", points.len()) })
}

/// Samples of a recorded path: row-major positions (rad).
#[derive(Clone, Debug, PartialEq)]
pub struct Samples {
    /// Number of joints (columns).
    pub dof: usize,
    /// `rows × dof` positions, row-major (rad).
    pub data: Vec<f64>,
}

/// Reads a recorded path: a header `q1,…,qn`, then one row of joint positions (rad) per
/// sample; lines starting with `#` are comments. Every error names the line.
pub fn read_samples(file: &Path) -> Result<Samples, SpecError> {
    let text = read_csv_text(file, "path CSV")?;
    let table = crate::csv_table::parse(&text, |n| Ok((1..=n).map(|j| format!("q{j}")).collect()), true)
        .map_err(|message| SpecError::Csv { file: file.to_path_buf(), message })?;
    let csv_err = |message: String| SpecError::Csv { file: file.to_path_buf(), message };
    let (joints, samples) = (table.columns, table.data.len() / table.columns.max(1));
    if joints > pvc_io::limits::MAX_JOINTS {
        return Err(csv_err(format!("has {joints} joint columns; the limit is {} joints", pvc_io::limits::MAX_JOINTS)));
    }
    if samples > pvc_io::limits::MAX_RECORDING_SAMPLES {
        let limit = pvc_io::limits::MAX_RECORDING_SAMPLES;
        return Err(csv_err(format!("has {samples} samples; the limit is {limit} samples")));
    }
    Ok(Samples { dof: table.columns, data: table.data })
}
