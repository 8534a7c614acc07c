//! Criterion benchmarks of the Clarabel SOCP backend (issue 2 §7), fixtures in `benches/lib.rs`:
//!
//! - `socp_limits/N`: the 6-axis spline through 8 waypoints with joint velocity and
//!   acceleration limits, `Backend::Socp` forced, N = 100, 1 000, 10 000 intervals;
//! - `scp_thesis_models/1000`: the same path with the thesis's IRB140 joint models (SCP);
//! - `long_paths/M`: `pvc_opt::solve` with its defaults (grid from the path, refinement to
//!   a dense check ≤ 1e-3) and the sweep forced, on seeded random walks of M = 8, 1 000
//!   waypoints (`pvc_benches::random_walk_problem`, issue 15); M = 10 000 and the recorded
//!   IRB140 path are reported once, not timed (a quicker equivalent, one solve per case:
//!   `cargo run --release -p pvc-benches --example grid_calibration`).
//!
//! Each case is measured twice: in wall time (`wall/…`) and in CPU time of the benchmark
//! thread (`cpu/…`, `pvc_benches::thread_cpu_ns`), which stays meaningful when
//! other jobs share the cores (this machine has 2 cores and is usually busy). Before timing,
//! each case is solved once and its traversal time, Clarabel status, iterations and
//! constraint violations are printed (criterion reports only time). Sample counts are small
//! for the slow cases. Figures and the command: benches/README.md. Filter with e.g.
//! `cargo bench -p pvc-benches --bench solver -- cpu/`.

use std::time::Duration;

use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use pvc_benches::{limits_problem, random_walk_problem, thesis_problem, thread_cpu_ns, SCP_INTERVALS, SOCP_INTERVALS};
use pvc_opt::problem::Problem;
use pvc_opt::solve::{solve, Backend, SolveSettings};

/// Criterion measurement: CPU time of the benchmark thread, in ns.
struct ThreadCpuTime;

/// Formats nanoseconds as ns / µs / ms / s.
struct NanosFormatter;

impl ValueFormatter for NanosFormatter {
    fn scale_values(&self, typical: f64, values: &mut [f64]) -> &'static str {
        let (factor, unit) = match typical {
            t if t < 1e3 => (1.0, "ns"),
            t if t < 1e6 => (1e-3, "µs"),
            t if t < 1e9 => (1e-6, "ms"),
            _ => (1e-9, "s"),
        };
        values.iter_mut().for_each(|v| *v *= factor);
        unit
    }

    fn scale_throughputs(&self, _typical: f64, _throughput: &Throughput, values: &mut [f64]) -> &'static str {
        // no throughput is configured in these benches; report per-iteration CPU ns unchanged
        let _ = values;
        "ns"
    }

    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

impl Measurement for ThreadCpuTime {
    type Intermediate = u64;
    type Value = u64;

    fn start(&self) -> u64 {
        thread_cpu_ns()
    }
    fn end(&self, start: u64) -> u64 {
        thread_cpu_ns().saturating_sub(start)
    }
    fn add(&self, a: &u64, b: &u64) -> u64 {
        a + b
    }
    fn zero(&self) -> u64 {
        0
    }
    fn to_f64(&self, v: &u64) -> f64 {
        *v as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &NanosFormatter
    }
}

/// One solve on the fixed uniform grid (no refinement rounds): what the targets and the
/// peers, which solve on the same grid, measure.
fn settings(intervals: usize) -> SolveSettings {
    SolveSettings { intervals, backend: Backend::Socp, refinement: None, ..SolveSettings::default() }
}

/// Solves once and prints what criterion does not measure.
fn report(name: &str, problem: &Problem, settings: &SolveSettings) {
    match solve(problem, settings) {
        Ok(sol) => eprintln!(
            "{name}/{}: T = {:.6} s, status {:?}, backend {:?}, Clarabel iterations {}, SCP iterations {} (converged {}), collocation violation {:.2e}, dense violation {:.2e}, solve time {:.1} ms",
            settings.intervals,
            sol.traversal_time,
            sol.status,
            sol.backend,
            sol.iterations.clarabel_total,
            sol.iterations.scp,
            sol.iterations.scp_converged,
            sol.check.collocation_max,
            sol.check.dense_max,
            sol.solve_time.as_secs_f64() * 1e3,
        ),
        Err(e) => eprintln!("{name}/{}: solve failed (timed anyway): {e}", settings.intervals),
    }
}

/// Samples and measurement time per interval count (the slow cases get few samples).
fn budget(n: usize) -> (usize, u64) {
    match n {
        0..=100 => (30, 4),
        101..=1000 => (15, 6),
        _ => (10, 12),
    }
}

fn socp_limits<M: Measurement + 'static>(c: &mut Criterion<M>, prefix: &str, print: bool) {
    let problem = limits_problem();
    let mut group = c.benchmark_group(format!("{prefix}/socp_limits"));
    for n in SOCP_INTERVALS {
        let st = settings(n);
        if print {
            report("socp_limits", &problem, &st);
        }
        let (samples, secs) = budget(n);
        group.sample_size(samples).measurement_time(Duration::from_secs(secs)).warm_up_time(Duration::from_secs(1));
        group.bench_with_input(BenchmarkId::from_parameter(n), &st, |b, st| b.iter(|| solve(&problem, st)));
    }
    group.finish();
}

fn scp_thesis_models<M: Measurement + 'static>(c: &mut Criterion<M>, prefix: &str, print: bool) {
    let problem = thesis_problem();
    let st = settings(SCP_INTERVALS);
    if print {
        report("scp_thesis_models", &problem, &st);
    }
    let mut group = c.benchmark_group(format!("{prefix}/scp_thesis_models"));
    group.sample_size(10).measurement_time(Duration::from_secs(8)).warm_up_time(Duration::from_secs(1));
    group.bench_with_input(BenchmarkId::from_parameter(SCP_INTERVALS), &st, |b, st| b.iter(|| solve(&problem, st)));
    group.finish();
}

/// Waypoint counts of the long-path benchmark (issue 15); the largest is reported, not timed
/// (minutes per solve).
const WALK_WAYPOINTS: [usize; 3] = [8, 1_000, 10_000];

/// One line on a solve with the defaults (`backend` aside): grid, status, rounds, certificate.
fn report_long(name: &str, problem: &Problem, st: &SolveSettings) {
    match solve(problem, st) {
        Ok(sol) => eprintln!(
            "{name} ({:?}): N = {}, T = {:.4} s, status {:?}, backend {:?}, rounds {}, dense {:.2e}, certified {}, gap {:?} s, {:.1} ms",
            st.backend,
            sol.intervals(),
            sol.traversal_time,
            sol.status,
            sol.backend,
            sol.refinement.as_ref().map_or(0, |r| r.rounds),
            sol.check.dense_max,
            sol.optimality.certified,
            sol.optimality.gap_bound,
            sol.solve_time.as_secs_f64() * 1e3
        ),
        Err(e) => eprintln!("{name}: solve failed: {e}"),
    }
}

/// `long_paths/M`: the defaults with the sweep forced (`Backend::Auto` hands an uncertified
/// sweep to the SOCP, minutes at 63 000 intervals: reported once, not timed), and the
/// recorded IRB140 path with the thesis models and the defaults (reported: refinement rounds).
fn long_paths(c: &mut Criterion<WallTime>) {
    let irb140 = pvc_benches::irb140_recording_problem();
    report_long("irb140_recording", &irb140, &SolveSettings::default());
    let mut group = c.benchmark_group("wall/long_paths");
    for m in WALK_WAYPOINTS {
        let problem = random_walk_problem(m, 1);
        let st = SolveSettings { backend: Backend::Reachability, ..SolveSettings::default() };
        report_long(&format!("long_paths/{m}"), &problem, &st);
        if m <= 1000 {
            report_long(&format!("long_paths/{m}"), &problem, &SolveSettings::default());
            let samples = if m > 100 { 10 } else { 30 };
            group.sample_size(samples).measurement_time(Duration::from_secs(5)).warm_up_time(Duration::from_secs(1));
            group.bench_with_input(BenchmarkId::from_parameter(m), &st, |b, st| b.iter(|| solve(&problem, st)));
        }
    }
    group.finish();
}

fn wall(c: &mut Criterion<WallTime>) {
    socp_limits(c, "wall", true);
    scp_thesis_models(c, "wall", true);
    long_paths(c);
}

fn cpu(c: &mut Criterion<ThreadCpuTime>) {
    socp_limits(c, "cpu", false);
    scp_thesis_models(c, "cpu", false);
}

criterion_group!(wall_benches, wall);
criterion_group! {
    name = cpu_benches;
    config = Criterion::default().with_measurement(ThreadCpuTime);
    targets = cpu
}
criterion_main!(wall_benches, cpu_benches);
