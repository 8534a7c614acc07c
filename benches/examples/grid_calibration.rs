//! Calibration of the first grid of `pvc_opt::solve` (`pvc_opt::path_grid::ESTIMATE_RATIO`):
//! solves each case with the defaults and prints its grid, refinement rounds, dense check and
//! time, and, per interval of the final grid, the ratio of the a-priori estimate
//! (`path_grid::estimated_violations`) to the measured dense violation (intervals measured
//! above 1 % of the worst).
//!
//! ```text
//! cargo run --release -p pvc-benches --example grid_calibration -- [CASES]
//! ```
//!
//! CASES: letters, default all: `i` the recorded IRB140 path with the thesis's joint models and
//! smoothing as `examples/02_irb140.toml` (≥ 200 intervals, `T ≤ 1.01 T*`), `n` the same without
//! smoothing, `8` / `h` / `k` random walks of 8 / 100 / 1 000 waypoints (`random_walk_problem`,
//! `k` with the sweep forced), `x` 10 000 waypoints (sweep forced; not in the default), `t` the 8-waypoint IRB140 path with the joint models.

use pvc_opt::solve::{solve, Backend, SolveSettings};
use pvc_opt::{Problem, SmoothingSettings};

fn run(name: &str, problem: &Problem, st: &SolveSettings) {
    let sol = match solve(problem, st) {
        Ok(sol) => sol,
        Err(e) => return eprintln!("{name}: {e}"),
    };
    let history: Vec<(usize, f64)> =
        sol.refinement.iter().flat_map(|r| r.history.iter().map(|h| (h.intervals, h.dense_max))).collect();
    println!(
        "{name}: N = {}, status {:?}, dense {:.2e}, {:.2} s, rounds (N, dense) {history:?}",
        sol.intervals(),
        sol.status,
        sol.check.dense_max,
        sol.solve_time.as_secs_f64()
    );
    let estimate = pvc_opt::path_grid::estimated_violations(problem, &sol.s);
    let measured = pvc_opt::grid::interval_violations(problem, &sol.s, &sol.b, &sol.a, st.dense_factor);
    let floor = 1e-2 * sol.check.dense_max;
    let mut ratios: Vec<f64> =
        estimate.iter().zip(&measured).filter(|(_, m)| **m > floor && **m > 0.0).map(|(e, m)| e / m).collect();
    if ratios.is_empty() {
        return;
    }
    ratios.sort_by(f64::total_cmp);
    let q = |f: f64| ratios[((ratios.len() - 1) as f64 * f) as usize];
    println!(
        "  estimate / measured over {} intervals: min {:.2}, 10 % {:.2}, median {:.2}, 90 % {:.2}, max {:.2}",
        ratios.len(),
        q(0.0),
        q(0.1),
        q(0.5),
        q(0.9),
        q(1.0)
    );
}

fn main() {
    let cases = std::env::args().nth(1).unwrap_or_else(|| "in8hkt".into());
    let irb140 = || pvc_benches::irb140_recording_problem().boundary_speeds(0.0, 0.0);
    let smooth = SmoothingSettings { epsilon: 0.01, ..Default::default() };
    let sweep = SolveSettings { backend: Backend::Reachability, ..Default::default() };
    for c in cases.chars() {
        match c {
            'i' => run(
                "irb140 smoothing",
                &irb140(),
                &SolveSettings { intervals: 200, smoothing: Some(smooth), ..Default::default() },
            ),
            'n' => run("irb140", &irb140(), &SolveSettings { intervals: 200, ..Default::default() }),
            '8' => run("walk 8", &pvc_benches::random_walk_problem(8, 1), &SolveSettings::default()),
            'h' => run("walk 100", &pvc_benches::random_walk_problem(100, 1), &SolveSettings::default()),
            'k' => run("walk 1000 (sweep)", &pvc_benches::random_walk_problem(1000, 1), &sweep),
            'x' => run("walk 10 000 (sweep)", &pvc_benches::random_walk_problem(10_000, 1), &sweep),
            't' => run("thesis 8 waypoints", &pvc_benches::thesis_problem(), &SolveSettings::default()),
            other => eprintln!("unknown case {other:?}"),
        }
    }
}
