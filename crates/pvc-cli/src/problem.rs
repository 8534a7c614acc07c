//! The TOML problem format: the schema (serde, unknown fields refused), loading with precise
//! error positions, and validation (finite numbers, joint counts, `lower < upper`).
//!
//! Every field and its unit is documented in `docs/problem-format.md` (also printed by
//! `pvc-cli solve --help`); keep the two in step. Units are SI and radians. This module only
//! reads and checks; turning a problem into solver and simulation objects is `build.rs`.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::CliError;

/// A whole problem file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProblemFile {
    /// Free text naming the problem (printed in summaries and logs).
    #[serde(default)]
    pub name: Option<String>,
    /// The geometric path `q = f(s)`.
    pub path: PathSpec,
    /// The dynamics model.
    pub model: ModelSpec,
    /// Input, velocity and acceleration limits.
    pub limits: LimitsSpec,
    /// Path speeds at both ends.
    #[serde(default)]
    pub boundary: BoundarySpec,
    /// The optimisation grid and backend.
    #[serde(default)]
    pub grid: GridSpec,
    /// The optional smoothing stage (thesis §4.3).
    #[serde(default)]
    pub smoothing: Option<SmoothingSpec>,
    /// Settings of `pvc-cli simulate`.
    #[serde(default)]
    pub simulate: SimulateSpec,
}

/// The path: a straight line, a spline through waypoints, or a fit to a recorded CSV.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum PathSpec {
    /// `f(s) = start + s (end − start)`, `s ∈ [0, 1]` (thesis eq. 2.10).
    Line {
        /// Joint positions at `s = 0` (rad).
        start: Vec<f64>,
        /// Joint positions at `s = 1` (rad).
        end: Vec<f64>,
    },
    /// A C2 cubic spline through the given joint configurations, `s ∈ [0, 1]`.
    Waypoints {
        /// One configuration per row (rad).
        points: Vec<Vec<f64>>,
        /// `chord_length` (default) or `uniform` placement of the waypoints on `s`.
        #[serde(default)]
        parametrisation: Option<String>,
        /// `not_a_knot` (default), `natural` or `zero_slopes` end conditions.
        #[serde(default)]
        boundary: Option<String>,
    },
    /// A smoothing spline fitted to a dense recording (CSV, header `q1..qn`, rad).
    Csv {
        /// CSV file, relative to the problem file's directory.
        file: PathBuf,
        /// Largest allowed deviation of the fit from any sample, per joint (rad).
        tolerance: f64,
        /// Cap on the spline's breakpoints (count, both ends included); default 1000.
        #[serde(default)]
        max_knots: Option<usize>,
    },
}

/// The dynamics model.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ModelSpec {
    /// The thesis's identified joint models `K_i u_i = T_i q̈_i + q̇_i` (eq. 4.5): the input
    /// `u` is a velocity reference (rad/s).
    JointModels {
        /// `irb140`: `K`, `T` of the thesis's table 4.2 (6 joints).
        #[serde(default)]
        preset: Option<String>,
        /// Gains `K_i` (rad/s per rad/s of input, i.e. dimensionless); overrides the preset.
        #[serde(default)]
        gain: Option<Vec<f64>>,
        /// Time constants `T_i` (s); overrides the preset.
        #[serde(default)]
        time_constant: Option<Vec<f64>>,
    },
    /// Linear dynamics `M q̈ + D q̇ = τ` (thesis eq. 2.8).
    Linear {
        /// Inertia matrix `M`, one row per joint (input unit · s²/rad, e.g. kg·m²).
        mass: Vec<Vec<f64>>,
        /// Viscous damping matrix `D`, one row per joint (input unit · s/rad).
        damping: Vec<Vec<f64>>,
    },
}

/// Limits, one entry per joint.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsSpec {
    /// Upper input limits `τmax_i` (model input unit: rad/s for joint models, N·m for linear).
    pub input_max: Vec<f64>,
    /// Lower input limits `τmin_i` (same unit); default `−input_max`.
    #[serde(default)]
    pub input_min: Option<Vec<f64>>,
    /// Joint speed limits `|q̇_i| ≤ v_i` (rad/s); optional.
    #[serde(default)]
    pub velocity: Option<Vec<f64>>,
    /// Joint acceleration limits `|q̈_i| ≤ a_i` (rad/s²); optional.
    #[serde(default)]
    pub acceleration: Option<Vec<f64>>,
}

/// Path speeds `ṡ` at both ends (1/s); rest (0) by default.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundarySpec {
    /// `ṡ(s0)` (1/s), ≥ 0.
    #[serde(default)]
    pub start_speed: f64,
    /// `ṡ(sf)` (1/s), ≥ 0.
    #[serde(default)]
    pub end_speed: f64,
}

/// The optimisation grid.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Number of intervals `N` of the uniform grid on `[s0, sf]` (default 200).
    #[serde(default = "default_intervals")]
    pub intervals: usize,
    /// `auto` (default), `socp` or `reachability`.
    #[serde(default)]
    pub backend: Option<String>,
}

fn default_intervals() -> usize {
    200
}

impl Default for GridSpec {
    fn default() -> Self {
        Self { intervals: default_intervals(), backend: None }
    }
}

/// The smoothing stage (thesis §4.3): `T ≤ (1 + time_slack) T*`, minimise changes of `a`, `τ`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SmoothingSpec {
    /// Allowed relative increase of the traversal time (dimensionless, e.g. 0.01 for 1 %).
    pub time_slack: f64,
    /// Weight of the squared differences of `a = s̈` between intervals (default 1).
    #[serde(default)]
    pub weight_acceleration: Option<f64>,
    /// Weight of the squared differences of the normalised inputs (default 1).
    #[serde(default)]
    pub weight_input: Option<f64>,
}

/// Settings of `pvc-cli simulate`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulateSpec {
    /// The Path Velocity Controller.
    #[serde(default)]
    pub pvc: PvcSpec,
    /// The joint controllers.
    #[serde(default)]
    pub controller: ControllerSpec,
    /// The simulated robot.
    #[serde(default)]
    pub plant: PlantSpec,
    /// Give up (an error, logged) when σ has not reached sf after this simulated time (s);
    /// default 10 × the optimal traversal time + 1 s.
    #[serde(default)]
    pub t_max: Option<f64>,
    /// Forward kinematics for the TCP error: `irb140` or `none` (default `irb140` for 6 joints).
    #[serde(default)]
    pub kinematics: Option<String>,
    /// Tool point in the flange frame (m), for the TCP error; default `[0, 0, 0]`.
    #[serde(default)]
    pub tool: Option<[f64; 3]>,
}

/// PVC settings (thesis §3.2, appendix D.5–D.7); defaults are pvc-core's `PvcSettings`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PvcSpec {
    /// Sample time `h` (s), in (0, 1]; default 0.004 (the IRB140's).
    #[serde(default)]
    pub h: Option<f64>,
    /// Internal feedback gain `α` of eq. 3.14 (per unit of s), ≥ 0; default 0.
    #[serde(default)]
    pub alpha: Option<f64>,
    /// Velocity-profile scaling gain `k` of eq. 3.10 / D.7 (per unit of s), ≥ 0; default 0.
    #[serde(default)]
    pub k: Option<f64>,
    /// Stopper tolerance `sfeps` (unit of s), ≥ 0; default 1e-6.
    #[serde(default)]
    pub sfeps: Option<f64>,
    /// When σ̈min > σ̈max: `decelerate` (default), `pass_through` (the thesis) or
    /// `hardest_joint`.
    #[serde(default)]
    pub bounds_policy: Option<String>,
    /// `exact` (default: constant σ̈ over the period) or `forward_euler` (Simulink's).
    #[serde(default)]
    pub integrator: Option<String>,
    /// `squared_speed` (default) or `linear` (Simulink's lookup tables).
    #[serde(default)]
    pub interpolation: Option<String>,
    /// Time constant of a low-pass filter on β1, β2 (s); default none.
    #[serde(default)]
    pub beta_filter_time_constant: Option<f64>,
}

/// PID gains of the thesis's controller (eq. 4.6–4.10, §4.5), one per joint or one for all.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// `K^P` (input unit per rad, 1/s for velocity inputs); default 20.
    #[serde(default)]
    pub kp: Option<Vec<f64>>,
    /// `K^I` (input unit per rad·s, 1/s²); default 1.
    #[serde(default)]
    pub ki: Option<Vec<f64>>,
    /// `K^V` (input unit per rad/s, dimensionless); default 0.5 for joints 1–3, 0.3 after.
    #[serde(default)]
    pub kv: Option<Vec<f64>>,
}

/// The simulated robot: the model with errors and noise.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantSpec {
    /// Factor on each joint's gain `K_i` (dimensionless, 1 = exact model; thesis Simulation 4
    /// uses 0.8 on joint 1).
    #[serde(default)]
    pub gain_factor: Option<Vec<f64>>,
    /// Standard deviation of the position measurement noise per joint (rad); default 0.
    #[serde(default)]
    pub noise_position: Option<Vec<f64>>,
    /// Standard deviation of the velocity measurement noise per joint (rad/s); default 0.
    #[serde(default)]
    pub noise_velocity: Option<Vec<f64>>,
    /// Seed of the noise generator (integer); default 1.
    #[serde(default)]
    pub seed: Option<u64>,
}

/// A problem file read from disk, with its text and directory for relative paths.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The parsed problem.
    pub problem: ProblemFile,
    /// The path as given on the command line.
    pub file: PathBuf,
    /// The text of the file.
    pub text: String,
}

impl Loaded {
    /// Resolves a path written in the problem file relative to the file's directory.
    pub fn resolve(&self, p: &Path) -> PathBuf {
        if p.is_absolute() {
            return p.to_path_buf();
        }
        match self.file.parent() {
            Some(dir) => dir.join(p),
            None => p.to_path_buf(),
        }
    }
}

/// Reads and parses a problem file; does not validate numbers (see [`validate`]).
pub fn load(file: &Path) -> Result<Loaded, CliError> {
    let text = crate::error::read_text(file, "problem file")?;
    let problem = parse(&text).map_err(|message| CliError::Toml { file: file.to_path_buf(), message })?;
    Ok(Loaded { problem, file: file.to_path_buf(), text })
}

/// Parses TOML text; the error text has line and column (toml's own message).
pub fn parse(text: &str) -> Result<ProblemFile, String> {
    toml::from_str(text).map_err(|e| locate(text, &e))
}

/// `line L, column C: message` from a toml error's byte span.
fn locate(text: &str, e: &toml::de::Error) -> String {
    let message = e.message().trim().to_string();
    match e.span() {
        Some(span) => {
            let before = text.get(..span.start).unwrap_or(text);
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("line {line}, column {column}: {message}")
        }
        None => message,
    }
}

/// Checks one vector: length `n` and finite entries, naming the field and joint.
pub fn check_vec(field: &str, v: &[f64], n: usize) -> Result<(), CliError> {
    if v.len() != n {
        return Err(CliError::invalid(field, format!("has {} entries but the path has {n} joints", v.len())));
    }
    check_finite(field, v)
}

/// Checks that every entry is finite, naming the field and (1-based) joint.
pub fn check_finite(field: &str, v: &[f64]) -> Result<(), CliError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(j) => {
            Err(CliError::invalid(field, format!("entry {} (joint {}) is {}, not a finite number", j + 1, j + 1, v[j])))
        }
        None => Ok(()),
    }
}

/// Checks a scalar: finite and inside `(lo, hi)` style constraints given as a predicate.
pub fn check_scalar(field: &str, x: f64, ok: impl Fn(f64) -> bool, what: &str) -> Result<(), CliError> {
    if !x.is_finite() {
        return Err(CliError::invalid(field, format!("is {x}, not a finite number")));
    }
    if !ok(x) {
        return Err(CliError::invalid(field, format!("is {x}; must be {what}")));
    }
    Ok(())
}

/// The input limits `(min, max)` with `min < max` per joint, checked against `n` joints.
pub fn input_limits(l: &LimitsSpec, n: usize) -> Result<(Vec<f64>, Vec<f64>), CliError> {
    check_vec("limits.input_max", &l.input_max, n)?;
    let min = match &l.input_min {
        Some(v) => {
            check_vec("limits.input_min", v, n)?;
            v.clone()
        }
        None => l.input_max.iter().map(|x| -x).collect(),
    };
    for (j, (lo, hi)) in min.iter().zip(&l.input_max).enumerate() {
        if lo >= hi {
            let msg = format!("joint {}: lower limit {lo} ≥ upper limit {hi}", j + 1);
            return Err(CliError::invalid("limits.input_min/input_max", msg));
        }
    }
    Ok((min, l.input_max.clone()))
}

/// A symmetric limit vector (velocity, acceleration): `n` finite entries, each > 0.
pub fn positive_limits(field: &str, v: &[f64], n: usize) -> Result<(), CliError> {
    check_vec(field, v, n)?;
    match v.iter().position(|&x| x <= 0.0) {
        Some(j) => Err(CliError::invalid(field, format!("joint {}: limit {} must be > 0", j + 1, v[j]))),
        None => Ok(()),
    }
}

/// Joints of the path as written in the file, when the file says (line, waypoints); a CSV
/// path's count comes from its header.
pub fn path_joints(p: &PathSpec) -> Option<usize> {
    match p {
        PathSpec::Line { start, .. } => Some(start.len()),
        PathSpec::Waypoints { points, .. } => points.first().map(|r| r.len()),
        PathSpec::Csv { .. } => None,
    }
}

/// Expands a per-joint option given as one value for all joints or one per joint.
pub fn per_joint(
    field: &str,
    v: &Option<Vec<f64>>,
    n: usize,
    default: impl Fn(usize) -> f64,
) -> Result<Vec<f64>, CliError> {
    match v {
        None => Ok((0..n).map(default).collect()),
        Some(v) if v.len() == 1 => {
            check_finite(field, v)?;
            Ok(vec![v[0]; n])
        }
        Some(v) => {
            check_vec(field, v, n)?;
            Ok(v.clone())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn example(name: &str) -> String {
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples").join(name)).unwrap()
    }

    #[test]
    fn both_examples_parse_with_their_sections() {
        let p = parse(&example("thesis_2axis.toml")).unwrap();
        assert!(matches!(p.path, PathSpec::Line { .. }));
        assert!(matches!(p.model, ModelSpec::Linear { .. }));
        assert_eq!(p.grid.intervals, 200);
        let p = parse(&example("irb140.toml")).unwrap();
        assert!(matches!(p.path, PathSpec::Csv { tolerance, .. } if tolerance == 1e-3));
        assert_eq!(p.limits.input_max.len(), 6);
        assert_eq!(p.simulate.pvc.alpha, Some(500.0));
        assert!(p.smoothing.is_some());
    }

    #[test]
    fn an_unknown_field_in_a_nested_section_is_located() {
        let text = example("thesis_2axis.toml").replace("k = 0.0 ", "kk = 0.0 ");
        let e = parse(&text).unwrap_err();
        assert!(e.contains("unknown field `kk`"), "{e}");
        let line = text.lines().position(|l| l.starts_with("kk =")).unwrap() + 1;
        assert!(e.starts_with(&format!("line {line}, column 1")), "{e}");
    }

    #[test]
    fn input_limits_default_to_symmetric_and_refuse_inverted_pairs() {
        let l = LimitsSpec { input_max: vec![1.0, 2.0], input_min: None, velocity: None, acceleration: None };
        assert_eq!(input_limits(&l, 2).unwrap(), (vec![-1.0, -2.0], vec![1.0, 2.0]));
        let l = LimitsSpec { input_min: Some(vec![0.0, 2.0]), ..l };
        let e = input_limits(&l, 2).unwrap_err().to_string();
        assert!(e.contains("joint 2"), "{e}");
    }

    #[test]
    fn per_joint_values_expand_one_value_to_all_joints() {
        assert_eq!(per_joint("f", &Some(vec![2.0]), 3, |_| 0.0).unwrap(), vec![2.0; 3]);
        assert_eq!(per_joint("f", &None, 2, |j| j as f64).unwrap(), vec![0.0, 1.0]);
        assert!(per_joint("f", &Some(vec![1.0, 2.0]), 3, |_| 0.0).is_err());
    }
}
