//! The result file of `pvc-cli solve -o result.json` (and its CSV profile), and reading it
//! back for `pvc-cli simulate --result`. Units are in the file itself (`units`) and in
//! docs/problem-format.md.

use std::collections::BTreeMap;
use std::path::Path;

use pvc_opt::rows::{RowKind, RowLabel};
use pvc_opt::solution::Solution;
use pvc_opt::trajectory::TimeLaw;
use pvc_opt::Discretisation;
use serde::{Deserialize, Serialize};

use crate::error::CliError;

/// Format tag written into every result file.
pub const FORMAT: &str = "pvc-result/1";

/// Where the largest dense-check violation is.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct CheckJson {
    /// Largest violation at the collocation points, relative to the bound.
    pub collocation_max: f64,
    /// Largest violation on the denser grid, relative to the bound.
    pub dense_max: f64,
    /// Dense points per interval.
    pub dense_factor: usize,
    /// `s` of the largest dense violation.
    pub worst_s: Option<f64>,
    /// Row of the largest dense violation (e.g. `input q1`).
    pub worst_row: Option<String>,
}

/// The JSON result of a solve.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ResultFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// Unit of every numeric field.
    pub units: BTreeMap<String, String>,
    /// The problem file solved.
    pub problem_file: String,
    /// Traversal time `T` of the profile (s).
    pub traversal_time: f64,
    /// Time-optimal `T*` before smoothing (s).
    pub time_optimal: f64,
    /// Solver status (`solved`, `almost_solved`).
    pub status: String,
    /// Backend (`socp`, `scp`, `reachability`).
    pub backend: String,
    /// What is proven about optimality in the discrete problem: `certified`, and where known
    /// `time_lower_bound` and `gap_bound` (s). Absent in result files of older versions.
    #[serde(default)]
    pub optimality: Option<pvc_opt::Optimality>,
    /// Estimated discretisation error of `time_optimal`, `T*_N − T*_∞` (s), from the nested
    /// grid with every other node removed; null when off or not available. Absent in result
    /// files of older versions.
    #[serde(default)]
    pub t_error_estimate: Option<f64>,
    /// Grid intervals `N`.
    pub intervals: usize,
    /// Joints.
    pub dof: usize,
    /// Convex problems solved in the time-optimal stage.
    pub scp_iterations: usize,
    /// Convex problems solved in the smoothing stage.
    pub smoothing_iterations: usize,
    /// Interior-point iterations over all solves.
    pub interior_point_iterations: u32,
    /// Wall time of the solve (s).
    pub solve_time: f64,
    /// Constraint check.
    pub check: CheckJson,
    /// Grid `s_k`, N+1 values.
    pub s: Vec<f64>,
    /// `b = ṡ²` at the nodes (1/s²).
    pub b: Vec<f64>,
    /// `v1 = ṡ` at the nodes (1/s).
    pub v1: Vec<f64>,
    /// `v2 = s̈` at the nodes (1/s²).
    pub v2: Vec<f64>,
    /// `a = s̈` per interval (1/s²), N values (its mean with the second-order discretisation).
    pub a: Vec<f64>,
    /// The discretisation solved (`first_order`, `second_order`). Absent in result files of
    /// older versions (first order).
    #[serde(default)]
    pub discretisation: Discretisation,
    /// With `second_order`: the change of `s̈` across each interval (1/s², N values; `s̈ =
    /// a_k + (t − ½) δ_k` at the fraction `t` of interval `k`). Absent with `first_order`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub delta: Vec<f64>,
    /// Joints (1-based) of the columns of `tau`.
    pub tau_joints: Vec<usize>,
    /// Inputs at the nodes, one row per node (model input unit).
    pub tau: Vec<Vec<f64>>,
    /// Inputs mapped from their limits to [-1, 1].
    pub tau_normalized: Vec<Vec<f64>>,
    /// Per node, the row at its bound (`input q1`, `velocity q2`, …), or null.
    pub binding: Vec<Option<String>>,
}

/// `input q1`-style name of a row; without a joint the kind alone (`tool_speed`) or with the
/// row's number (`tool_acceleration 2`, `user 1`).
pub fn row_name(label: &RowLabel) -> String {
    match (label.joint(), label.kind) {
        (Some(j), kind) => format!("{kind} q{}", j + 1),
        (None, RowKind::ToolSpeed) => label.kind.to_string(),
        (None, kind) => format!("{kind} {}", label.joint + 1),
    }
}

/// Closeness to a bound, as a share of the half-range, at which an input row counts as
/// binding (1 %). The inputs at the nodes are evaluated with the node table `v2` (the mean of
/// the two adjacent intervals' `a`), so a row that is exactly at its bound on the intervals
/// reads a little inside it at the nodes.
pub const BINDING_TOLERANCE: f64 = 1e-2;

/// Per node: the input row within [`BINDING_TOLERANCE`] of its bound (the largest `|τ̂|`),
/// else the solver's own binding row (velocity, acceleration limits), else none.
fn binding(sol: &Solution) -> Vec<Option<String>> {
    let nj = sol.tau_joints.len();
    (0..sol.s.len())
        .map(|k| {
            let row = if nj > 0 { &sol.tau_normalized[k * nj..(k + 1) * nj] } else { &[][..] };
            let best = row.iter().enumerate().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
            match best {
                Some((c, x)) if x.abs() >= 1.0 - BINDING_TOLERANCE => Some(format!("input q{}", sol.tau_joints[c] + 1)),
                _ => sol.binding.get(k).copied().flatten().map(|l| row_name(&l)),
            }
        })
        .collect()
}

fn rows(flat: &[f64], cols: usize) -> Vec<Vec<f64>> {
    if cols == 0 {
        return Vec::new();
    }
    flat.chunks(cols).map(|c| c.to_vec()).collect()
}

/// Units of the result fields.
pub fn units(input_unit: &str) -> BTreeMap<String, String> {
    let pairs = [
        ("traversal_time", "s"),
        ("time_optimal", "s"),
        ("t_error_estimate", "s"),
        ("solve_time", "s"),
        ("s", "1 (path parameter)"),
        ("b", "1/s^2"),
        ("v1", "1/s"),
        ("v2", "1/s^2"),
        ("a", "1/s^2"),
        ("delta", "1/s^2"),
        ("tau", input_unit),
        ("tau_normalized", "1"),
        ("check", "relative to the bound"),
    ];
    pairs.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect()
}

impl ResultFile {
    /// From a solution.
    pub fn from_solution(sol: &Solution, problem_file: &str, input_unit: &str) -> Self {
        let nj = sol.tau_joints.len();
        let check = CheckJson {
            collocation_max: sol.check.collocation_max,
            dense_max: sol.check.dense_max,
            dense_factor: sol.check.dense_factor,
            worst_s: sol.check.worst.map(|(s, _)| s),
            worst_row: sol.check.worst.map(|(_, l)| row_name(&l)),
        };
        Self {
            format: FORMAT.into(),
            units: units(input_unit),
            problem_file: problem_file.into(),
            traversal_time: sol.traversal_time,
            time_optimal: sol.time_optimal,
            status: sol.status.to_string(),
            backend: sol.backend.to_string(),
            optimality: Some(sol.optimality),
            t_error_estimate: sol.t_error_estimate,
            intervals: sol.intervals(),
            dof: sol.dof,
            scp_iterations: sol.iterations.scp,
            smoothing_iterations: sol.iterations.smoothing,
            interior_point_iterations: sol.iterations.clarabel_total,
            solve_time: sol.solve_time.as_secs_f64(),
            check,
            s: sol.s.clone(),
            b: sol.b.clone(),
            v1: sol.v1.clone(),
            v2: sol.v2.clone(),
            a: sol.a.clone(),
            discretisation: sol.discretisation,
            delta: sol.delta.clone(),
            tau_joints: sol.tau_joints.iter().map(|j| j + 1).collect(),
            tau: rows(&sol.tau, nj),
            tau_normalized: rows(&sol.tau_normalized, nj),
            binding: binding(sol),
        }
    }

    /// The nominal time at each node (s), pvc-opt's `TimeLaw` of the tables.
    pub fn node_times(&self) -> Vec<f64> {
        TimeLaw::with_delta(&self.s, &self.b, &self.delta)
            .map(|l| l.node_times().to_vec())
            .unwrap_or_else(|_| vec![0.0; self.s.len()])
    }

    /// The flat (row-major) inputs and their normalised values, as a solution holds them.
    pub fn flat_inputs(&self) -> (Vec<f64>, Vec<f64>) {
        (self.tau.concat(), self.tau_normalized.concat())
    }

    /// Reads a result file written by `solve -o`, checking the tables.
    pub fn read(file: &Path) -> Result<Self, CliError> {
        let text = pvc_io::read_text(file, "result JSON", pvc_io::limits::MAX_TEXT_BYTES)?;
        let bad = |message: String| CliError::Result { file: file.to_path_buf(), message };
        let r: ResultFile = serde_json::from_str(&text).map_err(|e| {
            let key = serde_json::from_str::<serde_json::Value>(&text).ok().and_then(|v| non_number(&v, ""));
            let key = key.map(|k| format!("`{k}` is not a number; ")).unwrap_or_default();
            bad(format!("{key}line {}, column {}: {e}", e.line(), e.column()))
        })?;
        if r.format != FORMAT {
            return Err(bad(format!("format `{}`, expected `{FORMAT}`", r.format)));
        }
        if let Err(e) = pvc_core::profile::Profile::new(&r.s, &r.v1, &r.v2) {
            return Err(bad(pvc_spec::simulate::profile_message(e)));
        }
        if let Err(e) = TimeLaw::with_delta(&r.s, &r.b, &r.delta) {
            return Err(bad(format!("profile tables s, b, delta are not usable: {e}")));
        }
        if !(r.traversal_time.is_finite() && r.traversal_time > 0.0) {
            let t = pvc_io::Num(r.traversal_time);
            return Err(bad(format!("traversal_time {t} is not a positive number of seconds")));
        }
        if let Some(message) = v2_mismatch(&r) {
            return Err(bad(message));
        }
        let from_tables = r.node_times().last().copied().unwrap_or(0.0);
        if (r.traversal_time - from_tables).abs() > 1e-6 * from_tables.max(1e-9) {
            let (t, tt) = (pvc_io::Num(r.traversal_time), pvc_io::Num(from_tables));
            return Err(bad(format!("traversal_time {t} s does not match the profile tables s, b ({tt} s)")));
        }
        Ok(r)
    }

    /// The profile as CSV: `s,v1,v2,b,t,tau_q1..,tau_normalized_q1..` (units in docs).
    pub fn csv(&self) -> String {
        let t = self.node_times();
        let mut out = String::from("s,t,v1,v2,b");
        for j in &self.tau_joints {
            out += &format!(",tau_q{j}");
        }
        for j in &self.tau_joints {
            out += &format!(",tau_normalized_q{j}");
        }
        out.push('\n');
        for (k, tk) in t.iter().enumerate() {
            out += &format!("{},{tk},{},{},{}", self.s[k], self.v1[k], self.v2[k], self.b[k]);
            for row in [&self.tau, &self.tau_normalized] {
                if let Some(r) = row.get(k) {
                    for x in r {
                        out += &format!(",{x}");
                    }
                }
            }
            out.push('\n');
        }
        out
    }
}

/// The dotted key of the first `null` (or other non-number) inside an array of numbers
/// (`v1[37]`), to name it when the typed parse fails.
fn non_number(v: &serde_json::Value, at: &str) -> Option<String> {
    use serde_json::Value;
    match v {
        Value::Object(m) => {
            m.iter().find_map(|(k, x)| non_number(x, &if at.is_empty() { k.clone() } else { format!("{at}.{k}") }))
        }
        Value::Array(items) if items.iter().any(|x| x.is_number()) => {
            items.iter().position(|x| !x.is_number() && !x.is_array()).map(|i| format!("{at}[{}]", i + 1))
        }
        Value::Array(items) => items.iter().enumerate().find_map(|(i, x)| non_number(x, &format!("{at}[{}]", i + 1))),
        _ => None,
    }
}

/// `v2` must be the node table of `a_k = (b_{k+1} − b_k) / (2 Δs_k)` (the mean of the adjacent
/// intervals' `a`, the end interval's at both ends), as `solve -o` writes it; the first node
/// where it is not, in words.
fn v2_mismatch(r: &ResultFile) -> Option<String> {
    let n = r.s.len().checked_sub(1).filter(|&n| n > 0 && r.b.len() == n + 1 && r.v2.len() == n + 1)?;
    let a: Vec<f64> = (0..n).map(|k| (r.b[k + 1] - r.b[k]) / (2.0 * (r.s[k + 1] - r.s[k]))).collect();
    let scale = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let expected = pvc_opt::solution::node_accelerations(&a, &r.delta);
    (0..=n).find_map(|k| {
        let expected = expected[k];
        let off = (r.v2[k] - expected).abs();
        (off.is_nan() || off > 1e-6 * scale + 1e-12).then(|| {
            let (given, want, s) = (pvc_io::Num(r.v2[k]), pvc_io::Num(expected), pvc_io::Num(r.s[k]));
            format!("`v2` at s = {s} is {given} 1/s², but the tables s, b give {want} 1/s²")
        })
    })
}
