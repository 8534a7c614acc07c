//! What `T_error_estimate` costs: the CPU time of the solving thread with and without the
//! estimate (`SolveSettings::error_estimate`), shortest of `--repeat K` solves, per problem
//! and backend, and the estimate itself. CPU time, not wall time, so a loaded machine
//! changes the figures little.
//!
//! ```text
//! cargo run --release -p pvc-benches --example error_estimate_cost -- [--repeat K] [--max-intervals N]
//! ```

use std::sync::Arc;

use pvc_benches as fixtures;
use pvc_opt::models::LinearDynamics;
use pvc_opt::path::Line;
use pvc_opt::solve::{solve, Backend, SolveSettings};
use pvc_opt::Problem;

/// The thesis's 2-axis example (`M q̈ + D q̇ = τ`; exact T = 4.340154008 s): SCP.
fn thesis_2axis() -> Problem {
    let line = Line::new(&[0.0, 0.0], &[4.0, 1.0]).expect("fixed line");
    let model = LinearDynamics::diagonal(&[1.0, 1.5], &[0.5, 0.3], vec![-1.0; 2], vec![1.0; 2]).expect("fixed model");
    Problem::new(Arc::new(line)).with(model)
}

/// Shortest thread CPU time (s) of `repeat` solves, and the last estimate.
fn cpu(problem: &Problem, settings: &SolveSettings, repeat: usize) -> (f64, Option<f64>) {
    let mut best = f64::INFINITY;
    let mut estimate = None;
    for _ in 0..repeat {
        let t0 = fixtures::thread_cpu_ns();
        let sol = solve(problem, settings).expect("the fixtures solve");
        best = best.min((fixtures::thread_cpu_ns() - t0) as f64 * 1e-9);
        estimate = sol.t_error_estimate;
    }
    (best, estimate)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let (mut repeat, mut max_n) = (3, 10_000);
    while let Some(flag) = args.next() {
        let value: usize = args.next().and_then(|v| v.parse().ok()).expect("--repeat K / --max-intervals N");
        match flag.as_str() {
            "--repeat" => repeat = value.max(1),
            "--max-intervals" => max_n = value,
            other => panic!("unknown argument {other:?}"),
        }
    }
    let cases = [
        ("6-axis limits", fixtures::limits_problem(), Backend::Auto),
        ("6-axis limits", fixtures::limits_problem(), Backend::Socp),
        ("IRB140 models", fixtures::thesis_problem(), Backend::Socp),
        ("thesis 2-axis", thesis_2axis(), Backend::Socp),
    ];
    println!("problem        backend  N       CPU without  CPU with   share   estimate (s)");
    for (name, problem, backend) in &cases {
        for n in [100, 1000, 10_000].into_iter().filter(|&n| n <= max_n) {
            let on = SolveSettings { intervals: n, backend: *backend, refinement: None, ..Default::default() };
            let off = SolveSettings { error_estimate: false, ..on };
            let (t_off, _) = cpu(problem, &off, repeat);
            let (t_on, est) = cpu(problem, &on, repeat);
            println!(
                "{name:<14} {:<8} {n:<7} {:>8.2} ms  {:>8.2} ms  {:>+5.0} %  {:.3e}",
                backend.as_str(),
                t_off * 1e3,
                t_on * 1e3,
                100.0 * (t_on - t_off) / t_off,
                est.unwrap_or(f64::NAN)
            );
        }
    }
}
