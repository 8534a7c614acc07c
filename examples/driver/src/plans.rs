//! The plans the example drives. A problem file is solved and written exactly as
//! `pvc-cli solve PROBLEM --plan out.plan` does (pvc-spec's plan path, the one every face
//! uses): the short 6-axis line of `line.toml` for the IRB140's joint models (a few seconds,
//! for tests) or any problem file (e.g. `examples/02_irb140.toml`). [`irb140_example`] is the
//! IRB140 example's recorded path solved on pvc-opt directly (fitted at 1 mrad, without the
//! smoothing stage), for the test against `pvc_core::irb140::standard_loop`.

use std::path::Path;
use std::sync::Arc;

use pvc_opt::models::JointModels;
use pvc_opt::path::{CubicSpline, FitOptions};
use pvc_opt::{solve, Problem, Solution, SolveSettings};
use pvc_spec::plan::{plan_bytes, PlanModel};
use pvc_spec::{JointPath, Spec};

/// The short line's problem file (`examples/driver/line.toml`), built in.
pub const LINE_PROBLEM: &str = include_str!("../line.toml");

/// Why a plan could not be made.
pub type PlanResult<T> = Result<T, Box<dyn std::error::Error + Send + Sync>>;

/// Solves `spec` (on `intervals` grid intervals if given) and writes its plan, as
/// `pvc-cli solve --plan` does.
pub fn spec_plan(mut spec: Spec, intervals: Option<usize>) -> PlanResult<Vec<u8>> {
    if let Some(n) = intervals {
        spec.set_intervals(n)?;
    }
    let model = spec.plan_model()?;
    let solution = spec.solve()?;
    Ok(spec.plan_bytes(&solution, &model)?)
}

/// The plan of a problem file.
pub fn problem_plan(file: &Path, intervals: Option<usize>) -> PlanResult<Vec<u8>> {
    spec_plan(Spec::load(file)?, intervals)
}

/// The short line's problem.
pub fn line_spec() -> PlanResult<Spec> {
    Ok(Spec::parse(LINE_PROBLEM, Path::new("examples/driver/line.toml"))?)
}

/// The short line's plan bytes (`intervals` grid intervals).
pub fn line_plan(intervals: usize) -> PlanResult<Vec<u8>> {
    spec_plan(line_spec()?, Some(intervals))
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
        let model = PlanModel::JointModels(self.models.clone());
        Ok(plan_bytes(&JointPath::Spline(self.path.clone()), &self.solution, &model)?)
    }
}
