//! Where the time of one `pvc_opt::solve` with the default settings goes, on the 6-axis
//! limits fixture of `benches/lib.rs` (the problem of `pvc.solve(spline, VelocityLimits,
//! AccelerationLimits, intervals=N)` in Python, `benches/python_bindings.py`). Prints one JSON
//! object, times in seconds (minimum wall time over `K` runs):
//!
//! - `solve_s`: the whole `pvc_opt::solve` (grid from the path, rows, backend, check, the
//!   refinement rounds if the dense check asks for them, the error estimate);
//! - `grid_s`: the grid from the path (`path_grid::from_path`);
//! - `rows_s`: `Problem::grid_rows` on the solution's grid: `node_rows_s` (the rows at the
//!   nodes, evaluated here through the public `Constraint::rows`) and `chord_s` (the rest: the
//!   `b`-only rows at the interior samples and the chord cuts and caps);
//! - `sweep_s`: `reach::solve` on those rows;
//! - `dense_s`: the dense check on `dense_factor` sub-intervals (`grid::interval_violations`,
//!   the same pass the solve's check makes);
//! - `error_estimate_s`: `solve_s` minus the same solve with `error_estimate = false` (the
//!   coarse grid's rows, pre-checks and sweep);
//! - `rest_s`: `solve_s` minus the stages above (validation, pre-checks, collocation check,
//!   binding rows, result assembly).
//!
//! ```text
//! cargo run --release -p pvc-benches --example solve_breakdown -- [--intervals N] [--repeat K]
//! ```

use pvc_benches as fixtures;

use std::time::{Duration, Instant};

use pvc_opt::rows::{PathPoint, Row};
use pvc_opt::{grid, path_grid, reach, Problem, SolveSettings};
use serde_json::json;

fn best<T>(repeat: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut min = Duration::MAX;
    let mut out = None;
    for _ in 0..repeat {
        let t0 = Instant::now();
        let r = f();
        min = min.min(t0.elapsed());
        out = Some(r);
    }
    (min.as_secs_f64(), out.expect("repeat >= 1"))
}

fn arg(name: &str, default: usize) -> usize {
    let args: Vec<String> = std::env::args().collect();
    args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// The rows of every constraint at the nodes `s` (what `GridRows::build` evaluates before the
/// chord samples).
fn node_rows(problem: &Problem, s: &[f64]) -> Vec<Row> {
    let n = problem.path().dof();
    let (mut q, mut dq, mut ddq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut out = Vec::new();
    for &sk in s {
        problem.path().eval(sk, &mut q, &mut dq, &mut ddq);
        let point = PathPoint { s: sk, q: &q, dq: &dq, ddq: &ddq };
        for c in problem.constraints() {
            c.rows(&point, &mut out);
        }
    }
    out
}

fn main() {
    let (n, repeat) = (arg("--intervals", 1000), arg("--repeat", 200));
    let problem = fixtures::limits_problem();
    let settings = SolveSettings { intervals: n, ..SolveSettings::default() };
    let (solve_s, sol) = best(repeat, || pvc_opt::solve(&problem, &settings).expect("the fixture solves"));
    let no_estimate = SolveSettings { error_estimate: false, ..settings };
    let (solve_no_estimate_s, _) = best(repeat, || pvc_opt::solve(&problem, &no_estimate).expect("the fixture solves"));
    let target = settings.refinement.map(|r| r.target);
    let max = settings.refinement.map_or(n, |r| r.max_intervals);
    let (grid_s, _) = best(repeat, || path_grid::from_path(&problem, n, target, max));
    let (rows_s, rows) = best(repeat, || problem.grid_rows(&sol.s));
    let (node_rows_s, _) = best(repeat, || node_rows(&problem, &sol.s));
    let (sweep_s, _) = best(repeat, || reach::solve(&rows, 0.0, 0.0).expect("the sweep solves"));
    let factor = settings.dense_factor;
    let (dense_s, v) = best(repeat, || grid::interval_violations(&problem, &sol.s, &sol.b, &sol.a, factor));
    let dense_max = v.iter().copied().fold(0.0, f64::max);
    let rounds = sol.refinement.as_ref().map_or(0, |r| r.rounds);
    let error_estimate_s = solve_s - solve_no_estimate_s;
    println!(
        "{}",
        json!({
            "fixture": "limits",
            "intervals": sol.intervals(),
            "refinement_rounds": rounds,
            "dense_factor": factor,
            "solve_s": solve_s,
            "solve_without_estimate_s": solve_no_estimate_s,
            "grid_s": grid_s,
            "rows_s": rows_s,
            "node_rows_s": node_rows_s,
            "chord_s": rows_s - node_rows_s,
            "sweep_s": sweep_s,
            "dense_s": dense_s,
            "error_estimate_s": error_estimate_s,
            "rest_s": solve_s - grid_s - rows_s - sweep_s - dense_s - error_estimate_s,
            "dense_max": dense_max,
            "check_dense_max": sol.check.dense_max,
            "traversal_time_s": sol.traversal_time,
            "t_error_estimate_s": sol.t_error_estimate,
        })
    );
}
