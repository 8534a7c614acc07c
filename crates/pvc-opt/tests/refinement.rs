//! Grid refinement driven by the dense check, the non-uniform grids it produces, and the
//! automatic backend choice (issue 2 §4: dense violation ≤ 0.1 % of the bound; issue 6:
//! Auto returns the discrete optimum, infeasibility located).
//!
//! The IRB140 lead-through path (`examples/irb140_path.csv`, fitted at 1 mrad) has pauses
//! where the operator stopped and turned: tight curves where `f''` changes fast within an
//! interval of a uniform grid, so the limits break between the nodes by tens of percent at
//! N = 200 and 1000 until the grid is refined there.

#[allow(dead_code)]
#[path = "../../../benches/lib.rs"]
mod fixtures;

mod reference;

use reference::phase_plane_time;

use std::sync::Arc;

use pvc_opt::models::{JointModels, LinearDynamics};
use pvc_opt::path::{CubicSpline, FitOptions, Line};
use pvc_opt::reach;
use pvc_opt::rows::{Constraint, PathPoint, Row, RowKind, RowLabel};
use pvc_opt::solve::{solve_on_grid, Backend, SolveSettings};
use pvc_opt::{BackendUsed, Problem, RefinementOutcome, RefinementSettings, Solution, SolveError};

/// The recording of `examples/irb140_path.csv` (header `q1..q6`, rad, one sample a row).
fn recording() -> Vec<f64> {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/irb140_path.csv");
    let text = std::fs::read_to_string(file).expect("examples/irb140_path.csv is readable");
    text.lines().skip(1).flat_map(|l| l.split(',').map(|x| x.trim().parse::<f64>().expect("a number"))).collect()
}

/// The lead-through path fitted at 1 mrad (as `examples/irb140.toml`).
fn irb140_spline() -> CubicSpline {
    CubicSpline::fit_recording(&recording(), 6, &FitOptions::with_tolerance(1e-3)).expect("the recording fits").0
}

/// The thesis models on the lead-through path.
fn irb140_problem() -> Problem {
    Problem::new(Arc::new(irb140_spline())).with(JointModels::irb140())
}

/// The tests of this file start from the uniform grid of `settings.intervals` intervals on
/// `[0, 1]` (the path's range), not from the grid `pvc_opt::solve` builds from the path.
fn solve(problem: &Problem, settings: &SolveSettings) -> Result<Solution, SolveError> {
    solve_on_grid(problem, &pvc_opt::grid::uniform(0.0, 1.0, settings.intervals), settings)
}

fn settings(n: usize, refinement: Option<RefinementSettings>) -> SolveSettings {
    SolveSettings { intervals: n, refinement, ..SolveSettings::default() }
}

/// Refined from `n` intervals: the target holds, the report says so and matches the solution.
fn refined(problem: &Problem, n: usize) -> Solution {
    let sol = solve(problem, &settings(n, Some(RefinementSettings::default()))).expect("refined solve");
    let rep = sol.refinement.as_ref().expect("a refinement report");
    assert_eq!(rep.outcome, RefinementOutcome::TargetMet, "N = {n}: {rep:?}");
    assert!(sol.check.dense_max <= 1e-3, "N = {n}: dense violation {:e}", sol.check.dense_max);
    assert!(sol.check.collocation_max <= 1e-6);
    let last = rep.history.last().expect("history");
    assert_eq!(
        (last.intervals, last.dense_max, last.traversal_time),
        (sol.intervals(), sol.check.dense_max, sol.traversal_time)
    );
    assert_eq!(rep.history.len(), rep.rounds + 1);
    assert!(sol.s.windows(2).all(|w| w[0] < w[1]));
    sol
}

/// Uniform without refinement (above the target: refinement is what fixes it), then refined:
/// the target holds, every uniform node is kept, the refinement is local. Returns `T`.
fn uniform_then_refined(n: usize) -> f64 {
    let problem = irb140_problem();
    let uniform = solve(&problem, &settings(n, None)).expect("uniform solve");
    assert_eq!(uniform.backend, BackendUsed::Scp);
    assert!(uniform.refinement.is_none());
    assert!(uniform.check.dense_max > 1e-2, "N = {n}: uniform dense violation {:e}", uniform.check.dense_max);
    let sol = refined(&problem, n);
    let rep = sol.refinement.as_ref().unwrap();
    assert!(rep.rounds >= 1);
    assert_eq!(rep.history[0].traversal_time, uniform.traversal_time);
    assert!(uniform.s.iter().all(|x| sol.s.contains(x)));
    // local: far fewer intervals than a uniform grid as fine as the finest interval
    let finest = sol.s.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
    assert!((sol.intervals() as f64) < 0.25 / finest, "N = {n}: {} intervals, finest {finest:e}", sol.intervals());
    println!(
        "N = {n}: uniform dense {:.2e} T {:.6}; refined to {} intervals in {} rounds, dense {:.2e} T {:.6}",
        uniform.check.dense_max,
        uniform.traversal_time,
        sol.intervals(),
        rep.rounds,
        sol.check.dense_max,
        sol.traversal_time
    );
    for r in &rep.history {
        println!(
            "  {} intervals: dense {:.2e} at {:?}, T {:.6}",
            r.intervals, r.dense_max, r.worst_s, r.traversal_time
        );
    }
    sol.traversal_time
}

#[test]
fn refinement_brings_the_lead_through_path_within_the_dense_target_at_200() {
    uniform_then_refined(200);
}

/// N = 1000 takes about a minute in a debug build (four SCP solves on 1000–1600 intervals):
/// `cargo test --release -p pvc-opt --test refinement -- --ignored --nocapture`
#[test]
#[ignore = "release-only (a minute in debug)"]
fn refinement_brings_the_lead_through_path_within_the_dense_target_at_1000() {
    uniform_then_refined(1000);
}

#[test]
fn refinement_reports_when_the_target_is_not_reached() {
    let problem = irb140_problem();
    // no re-solve allowed: the violation stays above the target, and the report says so
    let rf = RefinementSettings { max_rounds: 0, ..RefinementSettings::default() };
    let sol = solve(&problem, &settings(200, Some(rf))).expect("solve");
    let rep = sol.refinement.as_ref().expect("report");
    assert_eq!(rep.outcome, RefinementOutcome::MaxRounds);
    assert!(!rep.target_met() && sol.check.dense_max > 1e-3);
    assert_eq!((rep.rounds, sol.intervals()), (0, 200));
    // an interval cap below the grid's size: nothing can be split
    let rf = RefinementSettings { max_intervals: 200, ..RefinementSettings::default() };
    let sol = solve(&problem, &settings(200, Some(rf))).expect("solve");
    assert_eq!(sol.refinement.expect("report").outcome, RefinementOutcome::MaxIntervals);
}

/// The release-only reference: uniform SCP at N = 8000 against the refined solves, printed.
/// `T` converges at first order in the base grid (uniform 9.7900, 9.6969, 9.6723, 9.6590,
/// 9.6517 s at N = 200, 1000, 2000, 4000, 8000) and refinement keeps the base grid outside
/// the violated intervals, so it does not remove that error; it must not add to it: the
/// refined `T` is nearer the reference than the uniform one of the same base N.
/// `cargo test --release -p pvc-opt --test refinement -- --ignored --nocapture`
#[test]
#[ignore = "release-only reference (a uniform N = 8000 SCP, ~45 s in release); prints figures"]
fn refined_time_is_nearer_a_much_finer_uniform_grid() {
    let problem = irb140_problem();
    let reference = solve(&problem, &settings(8000, None)).expect("uniform N = 8000");
    let t_ref = reference.traversal_time;
    println!("uniform N = 8000: T {t_ref:.6} dense {:.2e} time {:?}", reference.check.dense_max, reference.solve_time);
    for n in [200, 1000] {
        let uniform = solve(&problem, &settings(n, None)).expect("uniform");
        let sol = refined(&problem, n);
        let (rel, rel_u) = ((sol.traversal_time - t_ref) / t_ref, (uniform.traversal_time - t_ref) / t_ref);
        println!(
            "N = {n}: uniform T {:.6} dense {:.2e} ({:?}), T vs N = 8000 {rel_u:+.2e}; refined {} intervals, {} rounds, T {:.6} dense {:.2e} ({:?}), T vs N = 8000 {rel:+.2e}",
            uniform.traversal_time,
            uniform.check.dense_max,
            uniform.solve_time,
            sol.intervals(),
            sol.refinement.as_ref().unwrap().rounds,
            sol.traversal_time,
            sol.check.dense_max,
            sol.solve_time
        );
        assert!(
            rel.abs() < rel_u.abs(),
            "N = {n}: refined T {} vs uniform {} vs reference {t_ref}",
            sol.traversal_time,
            uniform.traversal_time
        );
    }
}

fn two_axis(damping: [f64; 2]) -> Problem {
    let line = Line::new(&[0.0, 0.0], &[4.0, 1.0]).unwrap();
    let model = LinearDynamics::diagonal(&[1.0, 1.5], &damping, vec![-1.0; 2], vec![1.0; 2]).unwrap();
    Problem::new(Arc::new(line)).with(model)
}

/// A graded grid on `[0, 1]`: `s_k = t − 0.6·sin(2πt)/(2π)`, `t = k/N`; interval lengths
/// vary smoothly between 0.4/N and 1.6/N, and `s = 0.5` is a node for even N.
fn graded(n: usize) -> Vec<f64> {
    let tau = 2.0 * std::f64::consts::PI;
    (0..=n)
        .map(|k| {
            let t = k as f64 / n as f64;
            if k == n {
                1.0
            } else {
                t - 0.6 * (tau * t).sin() / tau
            }
        })
        .collect()
}

#[test]
fn non_uniform_grids_give_the_same_time_trend_on_the_thesis_line() {
    // with damping (d ≠ 0: SCP) against the phase-plane optimum: the error on a graded grid
    // shrinks with N like the uniform grid's and is of the same size
    let problem = two_axis([0.5, 0.3]);
    let t_ref = phase_plane_time();
    let mut prev = f64::INFINITY;
    for n in [50, 200, 400] {
        // SCP asked for explicitly: Auto may take the reachability sweep here (tests/reach_sqrt.rs)
        let st = SolveSettings { backend: Backend::Socp, ..settings(n, None) };
        let on_graded = solve_on_grid(&problem, &graded(n), &st).expect("graded grid");
        let on_uniform = solve(&problem, &st).expect("uniform grid");
        assert_eq!(on_graded.backend, BackendUsed::Scp);
        let (eg, eu) =
            ((on_graded.traversal_time - t_ref).abs() / t_ref, (on_uniform.traversal_time - t_ref).abs() / t_ref);
        println!("N = {n}: graded error {eg:e}, uniform {eu:e}");
        assert!(eg < prev, "N = {n}: error {eg:e} did not shrink from {prev:e}");
        assert!(eg <= 10.0 * eu.max(1e-7), "N = {n}: graded error {eg:e} vs uniform {eu:e}");
        assert!(on_graded.check.collocation_max <= 1e-6);
        prev = eg;
    }
    assert!(prev < 5e-3, "graded N = 400: error {prev:e}");
}

#[test]
fn both_backends_agree_on_a_non_uniform_grid() {
    // without damping the rows are a-only: the sweep and the SOCP solve the same non-uniform
    // discrete problem; T is the bang-bang 4 s when s = 0.5 is a node (N even)
    let problem = two_axis([0.0, 0.0]);
    let s = graded(100);
    let reach_sol = solve_on_grid(&problem, &s, &SolveSettings { backend: Backend::Reachability, ..settings(1, None) })
        .expect("sweep");
    let socp_sol =
        solve_on_grid(&problem, &s, &SolveSettings { backend: Backend::Socp, ..settings(1, None) }).expect("SOCP");
    assert_eq!(reach_sol.backend, BackendUsed::Reachability);
    assert!((reach_sol.traversal_time - 4.0).abs() <= 1e-9, "T {}", reach_sol.traversal_time);
    assert!(
        (socp_sol.traversal_time - reach_sol.traversal_time).abs() <= 1e-6 * 4.0,
        "SOCP {} vs sweep {}",
        socp_sol.traversal_time,
        reach_sol.traversal_time
    );
    assert_eq!(reach_sol.s, s);
}

#[test]
fn a_user_grid_is_validated() {
    let problem = two_axis([0.5, 0.3]);
    for s in [vec![0.0], vec![0.0, 0.5, 0.5, 1.0], vec![0.0, f64::NAN, 1.0], vec![0.0, 0.5, 1.5]] {
        match solve_on_grid(&problem, &s, &settings(1, None)) {
            Err(SolveError::InvalidSettings { name: "grid", .. }) => {}
            other => panic!("{s:?}: {other:?}"),
        }
    }
}

#[test]
fn auto_finishes_with_the_socp_where_the_sweep_reports_a_gap() {
    // a coarse 6-axis velocity + acceleration path where a joint reverses within an interval:
    // the sweep's greedy profile may lie above the optimum (issue 6); Auto must return the
    // SOCP's discrete optimum then
    let problem = fixtures::limits_problem();
    let n = find_gap_grid(&problem).expect("a coarse grid on which the sweep reports a gap");
    let s = pvc_opt::grid::uniform(0.0, 1.0, n);
    let sweep = reach::solve(&problem.grid_rows(&s), 0.0, 0.0).expect("sweep");
    let gap = sweep.optimality_gap_bound.expect("a gap");
    let auto = solve(&problem, &SolveSettings { backend: Backend::Auto, ..settings(n, None) }).expect("auto");
    let socp = solve(&problem, &SolveSettings { backend: Backend::Socp, ..settings(n, None) }).expect("socp");
    assert_eq!(auto.backend, BackendUsed::Socp, "N = {n}: gap {gap:e} of T {}", sweep.time);
    assert_eq!(auto.traversal_time, socp.traversal_time);
    // the optimum lies within the sweep's certified bracket, below the greedy profile
    assert!(
        auto.traversal_time <= sweep.time * (1.0 + 1e-9)
            && auto.traversal_time >= sweep.time_lower_bound * (1.0 - 1e-9)
    );
}

/// The first N in a coarse range at which the sweep's gap bound exceeds `AUTO_GAP`·T.
fn find_gap_grid(problem: &Problem) -> Option<usize> {
    (20..=120).step_by(2).find(|&n| {
        let r = reach::solve(&problem.grid_rows(&pvc_opt::grid::uniform(0.0, 1.0, n)), 0.0, 0.0);
        r.is_ok_and(|r| r.optimality_gap_bound.is_some_and(|g| g > pvc_opt::solve::AUTO_GAP * r.time))
    })
}

/// A user's row: `ṡ² ≥ b_min` for `s ∈ [from, to]`, no bound elsewhere.
struct MinSpeed {
    from: f64,
    to: f64,
    b_min: f64,
}

impl Constraint for MinSpeed {
    fn num_rows(&self) -> usize {
        1
    }
    fn rows(&self, point: &PathPoint<'_>, out: &mut Vec<Row>) {
        let inside = (self.from..=self.to).contains(&point.s);
        let label = RowLabel { kind: RowKind::Other, joint: 0 };
        let (c, lo) = if inside { (1.0, self.b_min) } else { (0.0, f64::NEG_INFINITY) };
        out.push(Row { m: 0.0, c, d: 0.0, g: 0.0, lo, hi: f64::INFINITY, label });
    }
}

#[test]
fn auto_reports_the_sweeps_located_infeasibility() {
    // a minimum speed above the velocity limits on s ∈ [0.45, 0.55]: each row alone is
    // satisfiable (no pre-check sees it), together they are not; the sweep locates the first
    // node of the range, and Auto and Reachability return that as the solver's located error
    let n = 200;
    let base = fixtures::limits_problem();
    let s = pvc_opt::grid::uniform(0.0, 1.0, n);
    let cap = base.grid_rows(&s).caps()[90..=110].iter().fold(0.0f64, |m, &c| m.max(c));
    let problem = base.with(MinSpeed { from: 0.45, to: 0.55, b_min: 2.0 * cap });
    let Err(reach::ReachError::Infeasible { index, s: s_at, causes }) = reach::solve(&problem.grid_rows(&s), 0.0, 0.0)
    else {
        panic!("the sweep finds the minimum speed infeasible")
    };
    assert_eq!(index, 90, "{causes:?}");
    let row = causes.iter().find_map(|c| match c {
        reach::Binding::Row { label, .. } => Some(*label),
        _ => None,
    });
    assert!(row.is_some(), "{causes:?}");
    for backend in [Backend::Auto, Backend::Reachability] {
        match solve(&problem, &SolveSettings { backend, ..settings(n, None) }) {
            Err(SolveError::Infeasible { index: i, s: si, label, reason }) => {
                assert_eq!((i, si, label), (index, s_at, row), "{backend:?}: {reason}");
                assert!(reason.contains("conflicting"), "{reason}");
            }
            other => panic!("{backend:?}: {other:?}"),
        }
    }
}

/// Uniform SCP on the lead-through path at growing N (how fast `T` converges), printed.
#[test]
#[ignore = "exploration; prints figures"]
fn print_uniform_convergence() {
    let problem = irb140_problem();
    for n in [200, 400, 1000, 2000, 4000] {
        let sol = solve(&problem, &settings(n, None)).expect("uniform");
        println!(
            "uniform N = {n}: T {:.6} dense {:.2e} at {:?} ({:?})",
            sol.traversal_time, sol.check.dense_max, sol.check.worst, sol.solve_time
        );
    }
}

/// The collocation accuracy of the SCP on fine grids of the thesis line, printed.
#[test]
#[ignore = "exploration; prints figures"]
fn print_two_axis_fine_grids() {
    let problem = two_axis([0.5, 0.3]);
    for n in [800, 1600, 2000] {
        let st = settings(n, None);
        let u = solve(&problem, &st).map(|s| (s.traversal_time, s.check.collocation_max));
        let g = solve_on_grid(&problem, &graded(n), &st).map(|s| (s.traversal_time, s.check.collocation_max));
        println!("N = {n}: uniform {u:?}; graded {g:?}");
    }
}
