//! Times the reachability backend on the 6-axis benchmark fixture (spline through 8
//! waypoints, joint velocity and acceleration limits, rest to rest; `benches/lib.rs`, this
//! crate's library, so that the criterion benches, this example and `benches/compare_reach.py`
//! share the very same problem) and prints one JSON object.
//!
//! ```text
//! cargo run --release -p pvc-benches --example reach_problem -- [--intervals N] [--repeat K] [--export FILE]
//! ```
//!
//! Two times, each the minimum wall time over `K` runs, in seconds: `rows_time_s` builds the
//! [`GridRows`] from the spline (path evaluation at the nodes and at the chord samples,
//! rows of every constraint), `sweep_time_s` is [`reach::solve`] on them (backward pass,
//! forward pass, envelope, check); `rows_cpu_s`, `sweep_cpu_s` are the mean CPU time of this
//! thread per run over the same `K` runs (Linux `/proc/thread-self/schedstat`; absent
//! elsewhere), steadier than wall time on a busy machine. `--export FILE` writes the problem in the layout of
//! `solve_problem --export` (spline coefficients, limits, grid) with this result's `b = ṡ²`.
//! Units: s, rad, rad/s, rad/s²; `s ∈ [0, 1]`.

use pvc_benches as fixtures;

use std::process::ExitCode;
use std::time::{Duration, Instant};

use pvc_opt::reach::{self, ReachSolution};
use pvc_opt::rows::GridRows;
use serde_json::json;

struct Args {
    intervals: usize,
    repeat: usize,
    export: Option<String>,
}

fn usage() -> &'static str {
    "usage: reach_problem [--intervals N] [--repeat K] [--export FILE]"
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args { intervals: 1000, repeat: 20, export: None };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or_else(|| format!("{flag} needs a value\n{}", usage()));
        match flag.as_str() {
            "--intervals" => args.intervals = count(&value()?, "--intervals")?,
            "--repeat" => args.repeat = count(&value()?, "--repeat")?,
            "--export" => args.export = Some(value()?),
            _ => return Err(format!("unknown argument {flag:?}\n{}", usage())),
        }
    }
    Ok(args)
}

fn count(v: &str, flag: &str) -> Result<usize, String> {
    match v.parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!("{flag} wants a whole number >= 1, got {v:?}")),
    }
}

/// The uniform grid of `pvc_opt::solve` on `[0, 1]`.
fn grid(n: usize) -> Vec<f64> {
    (0..=n).map(|k| if k == n { 1.0 } else { k as f64 / n as f64 }).collect()
}

/// CPU time of this thread (s), if Linux tells it.
fn thread_cpu() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns as f64 * 1e-9)
}

/// Runs `f` `repeat` times; the shortest wall time, the mean CPU time per run (if known) and
/// the last result. The CPU time is taken over a second batch of runs lasting at least
/// 0.5 s, since the kernel's per-thread counter may advance only at scheduler ticks.
fn best<T>(repeat: usize, mut f: impl FnMut() -> T) -> (Duration, Option<f64>, T) {
    let mut out = None;
    let mut min = Duration::MAX;
    for _ in 0..repeat {
        let t0 = Instant::now();
        let r = f();
        min = min.min(t0.elapsed());
        out = Some(r);
    }
    let batch = repeat.max((0.5 / min.as_secs_f64().max(1e-9)) as usize);
    let c0 = thread_cpu();
    for _ in 0..batch {
        std::hint::black_box(f());
    }
    let cpu = c0.zip(thread_cpu()).map(|(a, b)| (b - a) / batch as f64);
    (min, cpu, out.expect("repeat >= 1"))
}

fn run(args: &Args) -> Result<(), String> {
    let problem = fixtures::limits_problem();
    let s = grid(args.intervals);
    let (rows_time, rows_cpu, rows): (Duration, _, GridRows) = best(args.repeat, || problem.grid_rows(&s));
    let (sweep_time, sweep_cpu, sol) = best(args.repeat, || reach::solve(&rows, 0.0, 0.0));
    let sol: ReachSolution = sol.map_err(|e| format!("reachability failed: {e}"))?;
    let result = json!({
        "fixture": "limits",
        "intervals": args.intervals,
        "rows_time_s": rows_time.as_secs_f64(),
        "sweep_time_s": sweep_time.as_secs_f64(),
        "rows_cpu_s": rows_cpu,
        "sweep_cpu_s": sweep_cpu,
        "traversal_time_s": sol.time,
        "time_lower_bound_s": sol.time_lower_bound,
        "optimality_gap_bound_s": sol.optimality_gap_bound,
        "nodes_below_envelope": sol.nodes_below_envelope,
        "max_violation": sol.max_violation,
    });
    if let Some(file) = &args.export {
        let spline = fixtures::waypoint_spline();
        let (qd, qdd) = (fixtures::velocity_limits(), fixtures::acceleration_limits());
        let mut res = result.clone();
        res["b"] = json!(sol.b);
        let doc = json!({
            "units": "s, rad, rad/s, rad/s^2; s in [0, 1]; b = sdot^2 in 1/s^2",
            "fixture": "limits",
            "dof": fixtures::DOF,
            "intervals": args.intervals,
            "path": {"kind": "cubic_spline", "breaks": spline.breaks(), "coeffs": spline.coeffs()},
            "limits": {"qd_max": qd.qd_max, "qdd_min": qdd.qdd_min, "qdd_max": qdd.qdd_max},
            "boundary_speeds": [0.0, 0.0],
            "grid": s,
            "result": res,
        });
        let text = serde_json::to_string(&doc).map_err(|e| format!("cannot encode {file}: {e}"))?;
        std::fs::write(file, text).map_err(|e| format!("cannot write {file}: {e}"))?;
    }
    println!("{result}");
    Ok(())
}

fn main() -> ExitCode {
    match parse_args().and_then(|a| run(&a)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("reach_problem: {e}");
            ExitCode::FAILURE
        }
    }
}
