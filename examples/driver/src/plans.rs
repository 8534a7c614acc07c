//! The plans the example drives, solved by pvc-opt and written by its plan writer: a short
//! 6-axis line for the IRB140's joint models (a few seconds, for tests) and the IRB140
//! example's recorded path (`examples/irb140_path.csv`, fitted at 1 mrad; as
//! `examples/irb140.toml` without the smoothing stage).

use std::path::Path;
use std::sync::Arc;

use pvc_opt::models::JointModels;
use pvc_opt::path::{CubicSpline, FitOptions, Line};
use pvc_opt::plan_writer::{write_plan, PlanModel, PlanPath};
use pvc_opt::{solve, Problem, Solution, SolveSettings};

/// Start of the short line (rad): the IRB140 example path's first configuration, rounded.
pub const LINE_START: [f64; 6] = [0.0, 0.2, 0.1, 0.0, 0.5, 0.0];
/// End of the short line (rad).
pub const LINE_END: [f64; 6] = [0.25, 0.35, -0.05, 0.3, 0.3, 0.4];

/// Why a plan could not be made.
pub type PlanResult<T> = Result<T, Box<dyn std::error::Error + Send + Sync>>;

/// The short line's problem, solution and plan bytes (`intervals` grid intervals).
pub fn line_plan(intervals: usize) -> PlanResult<Vec<u8>> {
    let line = Line::new(&LINE_START, &LINE_END)?;
    let models = JointModels::irb140();
    let problem = Problem::new(Arc::new(line.clone())).with(models.clone());
    let solution = solve(&problem, &SolveSettings { intervals, ..SolveSettings::default() })?;
    Ok(write_plan(&solution, &problem, PlanPath::Line(&line), PlanModel::JointModels(&models))?)
}

/// The IRB140 example: its path, models, problem and time-optimal solution.
pub struct Irb140Example {
    /// The fitted path.
    pub path: CubicSpline,
    /// The thesis's joint models and input limits.
    pub models: JointModels,
    /// The problem.
    pub problem: Problem,
    /// Its solution on `intervals` intervals.
    pub solution: Solution,
}

/// Fits `examples/irb140_path.csv` (header `q1..q6`, rad) and solves it.
pub fn irb140_example(csv: &Path, intervals: usize) -> PlanResult<Irb140Example> {
    let text = std::fs::read_to_string(csv).map_err(|e| format!("{}: {e}", csv.display()))?;
    let mut samples = Vec::new();
    for (i, row) in text.lines().enumerate().skip(1) {
        for v in row.split(',') {
            samples.push(v.trim().parse::<f64>().map_err(|e| format!("{}:{}: {e}", csv.display(), i + 1))?);
        }
    }
    let (path, _) = CubicSpline::fit_recording(&samples, 6, &FitOptions::with_tolerance(1e-3))?;
    let models = JointModels::irb140();
    let problem = Problem::new(Arc::new(path.clone())).with(models.clone());
    // on the given grid, as the thesis (no refinement)
    let settings = SolveSettings { intervals, refinement: None, ..SolveSettings::default() };
    let solution = solve(&problem, &settings)?;
    Ok(Irb140Example { path, models, problem, solution })
}

impl Irb140Example {
    /// The plan bytes.
    pub fn plan(&self) -> PlanResult<Vec<u8>> {
        let (path, model) = (PlanPath::Spline(&self.path), PlanModel::JointModels(&self.models));
        Ok(write_plan(&self.solution, &self.problem, path, model)?)
    }
}
