//! `pvc-spec`: the pvc problem format, owned once. A TOML problem file — the path, one list
//! of `[[constraint]]` tables, boundary speeds, grid, solver, smoothing and the closed-loop
//! simulation — is parsed (unknown keys refused, with a "did you mean"), validated (every
//! error located: file, line and column of the key, the dotted key, joints `q1…qn`) and
//! lowered into pvc-opt's [`Problem`] + [`SolveSettings`] and the simulation's parts.
//! `pvc-cli` and the Python package are thin faces over it.
//!
//! The format, field by field with units: docs/problem-format.md.
//!
//! ```no_run
//! let spec = pvc_spec::Spec::load("examples/01_thesis_2axis.toml".as_ref())?;
//! let solution = spec.solve()?;
//! println!("{}: T = {:.4} s", spec.name(), solution.traversal_time);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::path::{Path, PathBuf};
use std::sync::Arc;

use pvc_core::path::PathEval;
use pvc_opt::{Problem, Solution, SolveError, SolveSettings};

pub mod check;
pub mod constraints;
mod csv_table;
pub mod defaults;
pub mod error;
pub mod locate;
pub mod path;
pub mod plan;
pub mod robot;
pub mod schema;
pub mod settings;
pub mod simulate;
pub mod simulate_plants;
pub mod simulate_robot;
pub mod simulate_scene;
pub mod user_rows;

pub use constraints::{Dynamics, Inputs};
pub use error::SpecError;
pub use path::{BuiltPath, JointPath};
pub use schema::ProblemFile;
pub use simulate::{Nominal, SimOverrides, SimSetup};
pub use user_rows::UserRows;

use check::Checker;
use locate::Locator;

/// A problem file read, validated and lowered.
#[derive(Clone)]
pub struct Spec {
    /// The file as given.
    pub file: PathBuf,
    /// Its text.
    pub text: String,
    /// The parsed tables.
    pub tables: ProblemFile,
    /// The path with its note.
    pub path: BuiltPath,
    /// The lowered constraints, the model's inputs and dynamics.
    pub lowered: constraints::Lowered,
    /// The solver's problem.
    pub problem: Problem,
    /// The solver's settings.
    pub settings: SolveSettings,
    locator: Locator,
}

impl std::fmt::Debug for Spec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Spec").field("file", &self.file).field("problem", &self.problem).finish()
    }
}

impl Spec {
    /// Reads, validates and lowers the problem file `file` (and the CSV files it names,
    /// relative to its directory).
    pub fn load(file: &Path) -> Result<Self, SpecError> {
        let text = pvc_io::read_text(file, "problem file", pvc_io::limits::MAX_TEXT_BYTES)?;
        Self::parse(&text, file)
    }

    /// Validates and lowers problem `text`, read from `file` (which names it in errors and
    /// anchors relative paths).
    pub fn parse(text: &str, file: &Path) -> Result<Self, SpecError> {
        let locator = Locator::new(file, text)?;
        refuse_old_format(&locator)?;
        let tables: ProblemFile = toml::from_str(text).map_err(|e| locator.toml_error(&e))?;
        let ck = Checker::new(&locator);
        let robot = robot::build(tables.robot.as_ref(), &tables.path, &tables.constraints, &ck)?;
        let path = path::build(&tables.path, robot.as_deref(), &ck)?;
        let n = path.path.dof();
        robot::check_dof(robot.as_deref(), n, &ck)?;
        let lowered = constraints::lower(&tables.constraints, n, robot.as_ref(), &ck)?;
        let b = &tables.boundary;
        ck.scalar("boundary.start_speed", b.start_speed, |x| x >= 0.0, "≥ 0 1/s")?;
        ck.scalar("boundary.end_speed", b.end_speed, |x| x >= 0.0, "≥ 0 1/s")?;
        let shared: Arc<dyn PathEval + Send + Sync> = Arc::new(path.path.clone());
        let mut problem = Problem::new(shared).boundary_speeds(b.start_speed, b.end_speed);
        for c in &lowered.constraints {
            problem = problem.with_shared(c.clone());
        }
        let settings = settings::solve_settings(&tables.grid, &tables.solver, tables.smoothing.as_ref(), &ck)?;
        Ok(Spec { file: file.to_path_buf(), text: text.to_string(), tables, path, lowered, problem, settings, locator })
    }

    /// The problem's `name`, else its file.
    pub fn name(&self) -> String {
        self.tables.name.clone().unwrap_or_else(|| self.file.display().to_string())
    }

    /// The files the problem names (a path recording, user rows, …), resolved: inputs of a
    /// run as much as the problem file, which no output may replace.
    pub fn input_files(&self) -> Vec<PathBuf> {
        self.locator.named_files()
    }

    /// Joints of the path.
    pub fn dof(&self) -> usize {
        self.path.path.dof()
    }

    /// The dynamics model's inputs (limits and unit), if the problem has a model.
    pub fn inputs(&self) -> Option<&Inputs> {
        self.lowered.inputs.as_ref()
    }

    /// Replaces `grid.intervals` (the CLI's `--intervals`), checked as the key is.
    pub fn set_intervals(&mut self, n: usize) -> Result<(), SpecError> {
        settings::intervals(&Checker::new(&self.locator), "grid.intervals", n)?;
        self.settings.intervals = n;
        Ok(())
    }

    /// Solves the time-optimal (and, with `[smoothing]`, smoothed) profile.
    pub fn solve(&self) -> Result<Solution, SolveError> {
        pvc_opt::solve(&self.problem, &self.settings)
    }

    /// The `pvc` metadata of a run log of this problem; `command` is what produced it.
    pub fn run_info(&self, command: &str) -> pvc_log::RunInfo {
        pvc_log::RunInfo {
            command: command.to_string(),
            problem_file: self.file.display().to_string(),
            problem_text: self.text.clone(),
            joints: self.dof(),
            input_unit: self.input_unit().to_string(),
            extra: Default::default(),
        }
    }

    /// Unit of the model's inputs (`-` for a kinematic-only problem).
    pub fn input_unit(&self) -> &str {
        self.inputs().map_or("-", |i| i.unit.as_str())
    }

    /// Runs `[simulate]` on `solution` (as `pvc-cli simulate` does, without its log), each
    /// period handed to `sink`.
    pub fn simulate<S: pvc_core::closed_loop::Sink>(
        &self,
        solution: &Solution,
        sink: &mut S,
    ) -> Result<pvc_core::closed_loop::RunMetrics, simulate::SimulateError> {
        let setup = self.simulation(&SimOverrides::default())?;
        Ok(setup.run(&self.path.path, &Nominal::of(solution), sink, &mut |_| true)?)
    }

    /// The closed loop's parts from `[simulate]`, with `overrides` applied.
    pub fn simulation(&self, overrides: &SimOverrides) -> Result<SimSetup, SpecError> {
        let ck = Checker::new(&self.locator);
        let setup = simulate::setup(&self.tables.simulate, overrides, &self.lowered, self.dof(), &ck)?;
        ck.sfeps("simulate.pvc.sfeps", setup.pvc.sfeps, pvc_core::path::PathEval::s_range(&self.path.path))?;
        if let Some(t) = setup.t_max {
            let rule = format!("≥ h = {} s (at least one period)", pvc_io::Num(setup.pvc.h));
            ck.scalar("simulate.t_max", t, |x| x >= setup.pvc.h, &rule)?;
        }
        Ok(setup)
    }
}

/// The first version of the format had `[model]` and `[limits]`; say what replaced them.
fn refuse_old_format(loc: &Locator) -> Result<(), SpecError> {
    for key in ["model", "limits"] {
        if loc.has(key) {
            return Err(loc.error(
                key,
                "the [model] and [limits] tables are replaced by [[constraint]] tables with a kind: \
                 `kind = \"joint_models\"` or `\"linear\"` (with input_max), `\"velocity_limits\"` (max), \
                 `\"acceleration_limits\"` (max); see docs/problem-format.md, \"From [model] and [limits]\"",
            ));
        }
    }
    Ok(())
}
