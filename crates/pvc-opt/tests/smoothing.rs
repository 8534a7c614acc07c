//! The smoothing stage (thesis §4.3): `T ≤ (1+ε)·T*`, and the profile is smoother than the
//! time-optimal one in the stage's own roughness measure, while the exact rows still hold.

use std::sync::Arc;

use pvc_opt::models::{JointModels, LinearDynamics};
use pvc_opt::path::{CubicSpline, Line, SplineOptions};
use pvc_opt::{solve, Backend, Problem, SmoothingSettings, Solution, SolveSettings};

fn settings(n: usize, smoothing: Option<SmoothingSettings>) -> SolveSettings {
    SolveSettings { intervals: n, backend: Backend::Socp, smoothing, solver_tolerance: 1e-10, ..Default::default() }
}

/// Solves without and with smoothing; checks the time budget and the exact rows.
fn both(p: &Problem, n: usize, epsilon: f64) -> (Solution, Solution) {
    let opt = solve(p, &settings(n, None)).unwrap();
    let sm = SmoothingSettings { epsilon, ..Default::default() };
    let smooth = solve(p, &settings(n, Some(sm))).unwrap();
    assert!((smooth.time_optimal - opt.traversal_time).abs() <= 1e-9 * opt.traversal_time);
    assert!(
        smooth.traversal_time <= (1.0 + epsilon) * opt.traversal_time * (1.0 + 1e-9),
        "{} > (1+ε)·{}",
        smooth.traversal_time,
        opt.traversal_time
    );
    assert!(smooth.traversal_time >= opt.traversal_time * (1.0 - 1e-9), "cannot beat the optimum");
    assert!(smooth.check.collocation_max <= 1e-6, "{:?}", smooth.check);
    assert!(smooth.iterations.smoothing >= 1);
    (opt, smooth)
}

fn measure(sol: &Solution) -> f64 {
    let (ra, rt) = sol.roughness();
    ra + rt
}

#[test]
fn smoothing_keeps_the_time_budget_and_lowers_roughness_on_the_thesis_example() {
    let line = Line::new(&[0.0, 0.0], &[4.0, 1.0]).unwrap();
    let model = LinearDynamics::diagonal(&[1.0, 1.5], &[0.5, 0.3], vec![-1.0; 2], vec![1.0; 2]).unwrap();
    let (opt, smooth) = both(&Problem::new(Arc::new(line)).with(model), 200, 0.02);
    let ((ra0, rt0), (ra1, rt1)) = (opt.roughness(), smooth.roughness());
    println!(
        "T* {} → {}; roughness a {ra0:e} → {ra1:e}, τ {rt0:e} → {rt1:e}",
        opt.traversal_time, smooth.traversal_time
    );
    assert!(ra1 < ra0 && rt1 < rt0, "a {ra0:e} → {ra1:e}, τ {rt0:e} → {rt1:e}");
}

#[test]
fn smoothing_without_damping_is_one_convex_solve_and_smoother() {
    let line = Line::new(&[0.0, 0.0], &[4.0, 1.0]).unwrap();
    let model = LinearDynamics::diagonal(&[1.0, 1.5], &[0.0, 0.0], vec![-1.0; 2], vec![1.0; 2]).unwrap();
    let (opt, smooth) = both(&Problem::new(Arc::new(line)).with(model), 200, 0.05);
    assert_eq!(smooth.iterations.smoothing, 1);
    assert!(measure(&smooth) < measure(&opt));
}

#[test]
fn smoothing_the_irb140_thesis_models_lowers_roughness() {
    let wp: Vec<f64> = [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.3, 0.2, -0.1, 0.4, 0.3, -0.5],
        [0.7, 0.45, -0.3, 0.2, 0.6, -0.2],
        [1.0, 0.3, -0.5, -0.3, 0.9, 0.4],
    ]
    .iter()
    .flatten()
    .copied()
    .collect();
    let spline = CubicSpline::through_waypoints(&wp, 6, &SplineOptions::default()).unwrap();
    let (opt, smooth) = both(&Problem::new(Arc::new(spline)).with(JointModels::irb140()), 200, 0.02);
    println!(
        "T* {} → {}; roughness {:e} → {:e}",
        opt.traversal_time,
        smooth.traversal_time,
        measure(&opt),
        measure(&smooth)
    );
    assert!(measure(&smooth) < measure(&opt));
}
