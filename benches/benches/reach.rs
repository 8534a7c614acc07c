//! Reachability backend benchmarks (issue 6): the 6-axis fixture of `benches/lib.rs` (spline
//! through 8 waypoints, joint velocity and acceleration limits, rest to rest) at N = 100,
//! 1 000 and 10 000 intervals, timing separately
//!
//! - `reach_rows/N`: building the [`GridRows`] from the spline (`Problem::grid_rows`: path
//!   evaluation at the nodes and at the chord samples, every constraint's rows), and
//! - `reach_sweep/N`: `pvc_opt::reach::solve` on those rows (backward pass, forward pass with
//!   the optimality envelope and the check of every row),
//!
//! and `reach_dof/D`: the sweep at N = 1 000 on a D-joint spline (the fixture's waypoints
//! tiled over D joints), to show the cost is linear in the number of joints.
//!
//! Times are CPU time of the benchmark thread (`pvc_benches::thread_cpu_ns`, read
//! around each batch of iterations through criterion's `iter_custom`), which stays meaningful
//! when other jobs share the cores; where that file is missing, wall time.
//!
//! `reach_sqrt_thesis/N` and `reach_sqrt_irb140/N` time the sweep on velocity-linear rows
//! (issue 10): the thesis's damped 2-axis example (`M q̈ + D q̇ = τ` on a line) and the IRB140
//! joint models on the fixture's spline, at N = 1 000 and 10 000, rows built outside the
//! timing; `auto_sqrt_*` the solver's whole call on the uniform grid (`Backend::Auto`, no
//! refinement: rows, sweep — or SCP where the sweep cannot certify — and dense check).
//!
//! `second_order_rows/N`, `second_order_sweep/N`: the same for the second-order
//! discretisation (`Problem::grid_rows_for(.., Discretisation::SecondOrder)`: the rows at the
//! midpoints, each interval's polytope and its projection; the sweep on those polygons).
//!
//! Run: `cargo bench -p pvc-benches --bench reach`. Figures: `benches/README.md`.

use std::hint::black_box;
use std::sync::Arc;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use pvc_benches::{limits_problem, thesis_problem, thread_cpu_ns, QDD_MAX, QD_MAX, WAYPOINTS};
use pvc_opt::models::{AccelerationLimits, LinearDynamics, VelocityLimits};
use pvc_opt::path::{CubicSpline, Line, SplineOptions};
use pvc_opt::reach;
use pvc_opt::solve::{solve_on_grid, Discretisation, SolveSettings};
use pvc_opt::Problem;

/// CPU time of `iters` calls of `f` on this thread. The kernel's counter may advance only at
/// scheduler ticks, so at least 50 ms of calls are made and the time is scaled to `iters`.
fn cpu_time<T>(iters: u64, mut f: impl FnMut() -> T) -> Duration {
    let start = Instant::now();
    let c0 = thread_cpu_ns();
    let mut done = 0u64;
    while done < iters || start.elapsed() < Duration::from_millis(50) {
        black_box(f());
        done += 1;
    }
    let ns = thread_cpu_ns().saturating_sub(c0) as f64 * iters as f64 / done as f64;
    Duration::from_nanos(ns as u64)
}

/// The uniform grid of `pvc_opt::solve` on `[0, 1]`.
fn grid(n: usize) -> Vec<f64> {
    (0..=n).map(|k| if k == n { 1.0 } else { k as f64 / n as f64 }).collect()
}

/// The fixture's waypoints and limits tiled over `dof` joints (copy `i` scaled by
/// `1 + 0.1 i`, so the copies are not identical rows).
fn tiled_problem(dof: usize) -> Problem {
    let wp: Vec<f64> =
        WAYPOINTS.iter().flat_map(|w| (0..dof).map(move |j| w[j % 6] * (1.0 + 0.1 * (j / 6) as f64))).collect();
    let spline =
        CubicSpline::through_waypoints(&wp, dof, &SplineOptions::default()).expect("tiled waypoints form a spline");
    let qd = VelocityLimits::new((0..dof).map(|j| QD_MAX[j % 6]).collect()).expect("valid limits");
    let qdd = AccelerationLimits::symmetric((0..dof).map(|j| QDD_MAX[j % 6]).collect()).expect("valid limits");
    Problem::new(Arc::new(spline)).with(qd).with(qdd).boundary_speeds(0.0, 0.0)
}

fn rows_and_sweep(c: &mut Criterion) {
    let problem = limits_problem();
    for n in [100usize, 1_000, 10_000] {
        let s = grid(n);
        let rows = problem.grid_rows(&s);
        c.bench_with_input(BenchmarkId::new("reach_rows", n), &s, |b, s| {
            b.iter_custom(|it| cpu_time(it, || problem.grid_rows(black_box(s))))
        });
        c.bench_with_input(BenchmarkId::new("reach_sweep", n), &rows, |b, rows| {
            b.iter_custom(|it| {
                cpu_time(it, || reach::solve(black_box(rows), 0.0, 0.0).expect("the fixture is feasible"))
            })
        });
    }
}

fn second_order(c: &mut Criterion) {
    let problem = limits_problem();
    for n in [100usize, 1_000, 10_000] {
        let s = grid(n);
        let rows = problem.grid_rows_for(&s, Discretisation::SecondOrder);
        c.bench_with_input(BenchmarkId::new("second_order_rows", n), &s, |b, s| {
            b.iter_custom(|it| cpu_time(it, || problem.grid_rows_for(black_box(s), Discretisation::SecondOrder)))
        });
        c.bench_with_input(BenchmarkId::new("second_order_sweep", n), &rows, |b, rows| {
            b.iter_custom(|it| {
                cpu_time(it, || reach::solve(black_box(rows), 0.0, 0.0).expect("the fixture is feasible"))
            })
        });
    }
}

fn dof_scaling(c: &mut Criterion) {
    let s = grid(1_000);
    for dof in [1usize, 3, 6, 12, 24] {
        let rows = tiled_problem(dof).grid_rows(&s);
        c.bench_with_input(BenchmarkId::new("reach_dof", dof), &rows, |b, rows| {
            b.iter_custom(|it| {
                cpu_time(it, || reach::solve(black_box(rows), 0.0, 0.0).expect("the tiled problem is feasible"))
            })
        });
    }
}

/// The thesis's 2-axis example: `M = diag(1, 1.5)`, `D = diag(0.5, 0.3)`, `|τ| ≤ 1`,
/// `f(s) = [4, 1]·s`, rest to rest.
fn thesis_2axis() -> Problem {
    let model = LinearDynamics::diagonal(&[1.0, 1.5], &[0.5, 0.3], vec![-1.0; 2], vec![1.0; 2]).expect("valid model");
    Problem::new(Arc::new(Line::new(&[0.0, 0.0], &[4.0, 1.0]).expect("a line"))).with(model).boundary_speeds(0.0, 0.0)
}

fn sqrt_sweep(c: &mut Criterion) {
    for (name, problem) in [("thesis", thesis_2axis()), ("irb140", thesis_problem())] {
        for n in [1_000usize, 10_000] {
            let s = grid(n);
            let rows = problem.grid_rows(&s);
            let r = reach::solve(&rows, 0.0, 0.0).expect("the sweep solves");
            println!("{name} N = {n}: T = {:.9} s, gap bound {:?}", r.time, r.optimality_gap_bound);
            c.bench_with_input(BenchmarkId::new(format!("reach_sqrt_{name}"), n), &rows, |b, rows| {
                b.iter_custom(|it| cpu_time(it, || reach::solve(black_box(rows), 0.0, 0.0).expect("the sweep solves")))
            });
            let st = SolveSettings { intervals: n, refinement: None, ..SolveSettings::default() };
            let sol = solve_on_grid(&problem, &s, &st).expect("the solver solves");
            println!("{name} N = {n}: Auto took {:?}, T = {:.9} s", sol.backend, sol.traversal_time);
            if n <= 1_000 || sol.backend == pvc_opt::BackendUsed::Reachability {
                c.bench_with_input(BenchmarkId::new(format!("auto_sqrt_{name}"), n), &s, |b, s| {
                    b.iter_custom(|it| cpu_time(it, || solve_on_grid(&problem, black_box(s), &st).expect("solves")))
                });
            }
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_secs(2));
    targets = rows_and_sweep, second_order, dof_scaling, sqrt_sweep
}
criterion_main!(benches);
