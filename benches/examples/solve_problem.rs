//! Solves a named benchmark fixture at a given number of intervals and prints one JSON
//! object: traversal time, status, iterations, solve time, collocation and dense violation.
//! Used by `benches/compare_peers.py`; the fixtures are those of the criterion benches
//! (`benches/lib.rs`, this crate's library, so both use the very same problem).
//!
//! ```text
//! cargo run --release -p pvc-benches --example solve_problem -- \
//!     [--fixture limits|thesis-models] [--intervals N] [--backend socp|auto|reachability] \
//!     [--repeat K] [--export problem.json] [--solver-tolerance TOL] \
//!     [--discretisation first_order|second_order]
//! ```
//!
//! `--repeat K` solves K times and reports the shortest wall time (and all of them) and the
//! shortest CPU time of the solving thread (`cpu_time_s`, Linux only, else null).
//! `--export FILE` also writes the problem as every peer needs it: the spline's breakpoints
//! and coefficients (layout of `pvc_core::path::CubicSplineRef`), the limits or models, the
//! grid, and this solve's result with its `b = ṡ²` at the grid nodes. Units: s, rad, rad/s,
//! rad/s²; `s ∈ [0, 1]`.

use pvc_benches as fixtures;

use std::process::ExitCode;
use std::time::{Duration, Instant};

use fixtures::Fixture;
use pvc_opt::solve::{solve, Backend, Discretisation, SolveSettings};
use pvc_opt::Solution;
use serde_json::{json, Value};

/// Command-line options.
struct Args {
    fixture: Fixture,
    intervals: usize,
    backend: Backend,
    repeat: usize,
    export: Option<String>,
    /// Clarabel's tolerance (`SolveSettings::solver_tolerance`), if given.
    solver_tolerance: Option<f64>,
    discretisation: Discretisation,
}

fn usage() -> String {
    "usage: solve_problem [--fixture limits|thesis-models] [--intervals N] [--backend socp|auto|reachability] [--repeat K] [--export FILE] [--solver-tolerance TOL] [--discretisation first_order|second_order]".into()
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args {
        fixture: Fixture::Limits,
        intervals: 1000,
        backend: Backend::Socp,
        repeat: 1,
        export: None,
        solver_tolerance: None,
        discretisation: Discretisation::FirstOrder,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or_else(|| format!("{flag} needs a value\n{}", usage()));
        match flag.as_str() {
            "--fixture" => {
                let v = value()?;
                args.fixture = Fixture::from_name(&v).ok_or_else(|| format!("unknown fixture {v:?}\n{}", usage()))?;
            }
            "--intervals" => args.intervals = parse_count(&value()?, "--intervals")?,
            "--repeat" => args.repeat = parse_count(&value()?, "--repeat")?,
            "--backend" => {
                args.backend = match value()?.as_str() {
                    "socp" => Backend::Socp,
                    "auto" => Backend::Auto,
                    "reachability" => Backend::Reachability,
                    other => return Err(format!("unknown backend {other:?}\n{}", usage())),
                }
            }
            "--export" => args.export = Some(value()?),
            "--discretisation" => {
                args.discretisation = match value()?.as_str() {
                    "first_order" => Discretisation::FirstOrder,
                    "second_order" => Discretisation::SecondOrder,
                    other => return Err(format!("unknown discretisation {other:?}\n{}", usage())),
                }
            }
            "--solver-tolerance" => {
                let v = value()?;
                let tol = v.parse::<f64>().ok().filter(|t| t.is_finite() && *t > 0.0);
                args.solver_tolerance =
                    Some(tol.ok_or_else(|| format!("--solver-tolerance wants a number > 0, got {v:?}"))?);
            }
            "-h" | "--help" => return Err(usage()),
            other => return Err(format!("unknown argument {other:?}\n{}", usage())),
        }
    }
    Ok(args)
}

fn parse_count(v: &str, flag: &str) -> Result<usize, String> {
    match v.parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!("{flag} wants a whole number ≥ 1, got {v:?}")),
    }
}

/// CPU time of the solving thread (Linux; `None` elsewhere, where the shared helper falls back
/// to wall time).
fn thread_cpu_time() -> Option<Duration> {
    cfg!(target_os = "linux").then(|| Duration::from_nanos(fixtures::thread_cpu_ns()))
}

/// Wall and CPU time of the solves.
#[derive(Default)]
struct Timings {
    wall: Vec<Duration>,
    cpu: Vec<Duration>,
}

/// The result as JSON (without the profile).
fn summary(args: &Args, sol: &Solution, times: &Timings) -> Value {
    let best = times.wall.iter().min().copied().unwrap_or_default();
    let best_cpu = times.cpu.iter().min().map(Duration::as_secs_f64);
    json!({
        "fixture": args.fixture.name(),
        "intervals": sol.intervals(),
        "backend": sol.backend,
        "traversal_time_s": sol.traversal_time,
        "status": sol.status,
        "clarabel_iterations": sol.iterations.clarabel_total,
        "scp_iterations": sol.iterations.scp,
        "scp_converged": sol.iterations.scp_converged,
        "solve_time_s": best.as_secs_f64(),
        "solve_times_s": times.wall.iter().map(Duration::as_secs_f64).collect::<Vec<_>>(),
        "cpu_time_s": best_cpu,
        "collocation_violation": sol.check.collocation_max,
        "dense_violation": sol.check.dense_max,
        "dense_factor": sol.check.dense_factor,
        "worst": sol.check.worst.map(|(s, label)| json!({"s": s, "kind": label.kind, "joint": label.joint})),
    })
}

/// The grid the solver uses: `N` uniform intervals on the path's `s`-range, last node `sf`
/// exactly (as in `pvc_opt::solve`); exported even when the solve fails, so peers still run.
fn uniform_grid(s0: f64, sf: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|k| if k == n { sf } else { s0 + (sf - s0) * k as f64 / n as f64 }).collect()
}

/// The problem as the peers need it, with this solve's result (and profile `b`, if solved).
fn export(args: &Args, grid: &[f64], result: &Value) -> Value {
    let spline = fixtures::waypoint_spline();
    let (qd, qdd) = (fixtures::velocity_limits(), fixtures::acceleration_limits());
    let models = pvc_opt::models::JointModels::irb140();
    let constraints = match args.fixture {
        Fixture::Limits => json!({"qd_max": qd.qd_max, "qdd_min": qdd.qdd_min, "qdd_max": qdd.qdd_max}),
        Fixture::ThesisModels => {
            json!({"joint_models": {"k": models.k, "t": models.t, "u_min": models.u_min, "u_max": models.u_max}})
        }
    };
    json!({
        "units": "s, rad, rad/s, rad/s^2; s in [0, 1]; b = sdot^2 in 1/s^2",
        "fixture": args.fixture.name(),
        "dof": fixtures::DOF,
        "intervals": grid.len() - 1,
        "waypoints": fixtures::WAYPOINTS,
        "path": {
            "kind": "cubic_spline",
            "layout": "segment i, joint j: [c0, c1, c2, c3] of c0 + c1 t + c2 t^2 + c3 t^3, t = s - breaks[i], at coeffs[(i * dof + j) * 4]",
            "breaks": spline.breaks(),
            "coeffs": spline.coeffs(),
        },
        "limits": constraints,
        "boundary_speeds": [0.0, 0.0],
        "grid": grid,
        "result": result,
    })
}

fn write_export(file: &str, doc: &Value) -> Result<(), String> {
    let text = serde_json::to_string(doc).map_err(|e| format!("cannot encode {file}: {e}"))?;
    std::fs::write(file, text).map_err(|e| format!("cannot write {file}: {e}"))
}

/// Solves `--repeat` times. On success prints the summary; on a failed solve prints
/// `{"status": "error", "error": …}` (and still exports the problem) and fails.
fn run(args: &Args) -> Result<(), String> {
    let problem = args.fixture.problem();
    // one solve on the uniform grid the peers use too: no refinement rounds
    let mut settings = SolveSettings {
        intervals: args.intervals,
        backend: args.backend,
        refinement: None,
        discretisation: args.discretisation,
        ..SolveSettings::default()
    };
    if let Some(tol) = args.solver_tolerance {
        settings.solver_tolerance = tol;
    }
    let mut times = Timings::default();
    let mut last = None;
    for _ in 0..args.repeat {
        let (start, cpu0) = (Instant::now(), thread_cpu_time());
        let outcome = solve(&problem, &settings);
        times.wall.push(start.elapsed());
        if let (Some(c0), Some(c1)) = (cpu0, thread_cpu_time()) {
            times.cpu.push(c1.saturating_sub(c0));
        }
        match outcome {
            Ok(sol) => last = Some(sol),
            Err(e) => {
                let result = json!({"fixture": args.fixture.name(), "intervals": args.intervals, "status": "error", "error": e.to_string(),
                    "solve_time_s": times.wall[times.wall.len() - 1].as_secs_f64()});
                if let Some(file) = &args.export {
                    let (s0, sf) = problem.path().s_range();
                    write_export(file, &export(args, &uniform_grid(s0, sf, args.intervals), &result))?;
                }
                println!("{result}");
                return Err(format!("solve failed: {e}"));
            }
        }
    }
    let sol = last.ok_or("no solve ran")?;
    let result = summary(args, &sol, &times);
    if let Some(file) = &args.export {
        let mut with_profile = result.clone();
        with_profile["b"] = json!(sol.b);
        with_profile["delta"] = json!(sol.delta);
        write_export(file, &export(args, &sol.s, &with_profile))?;
    }
    println!("{result}");
    Ok(())
}

fn main() -> ExitCode {
    match parse_args().and_then(|a| run(&a)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("solve_problem: {e}");
            ExitCode::FAILURE
        }
    }
}
