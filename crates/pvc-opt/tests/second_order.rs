//! The second-order discretisation (`Discretisation::SecondOrder`, `s̈` linear across each
//! interval) against exact answers: a straight line in joint space traversed with a
//! non-uniform parametrisation (so `f'` varies along `s` and both schemes have a
//! discretisation error) has the closed-form optimum of the line; and the 6-axis fixture
//! against its continuous optimum; the thesis's damped 2-axis example (velocity-linear rows)
//! against its exact optimum.

#[allow(dead_code)]
#[path = "../../../benches/lib.rs"]
mod fixtures;

use std::f64::consts::PI;
use std::sync::Arc;

use pvc_opt::models::{AccelerationLimits, LinearDynamics, VelocityLimits};
use pvc_opt::path::{FnPath, Line};
use pvc_opt::solve::{solve, Backend, Discretisation, SolveSettings};
use pvc_opt::{Problem, SmoothingSettings, SolveError, SolveStatus};

/// Joint displacements of the line (rad), and its limits (rad/s, rad/s²).
const L: [f64; 2] = [1.2, -0.8];
const V: [f64; 2] = [1.5, 1.4];
const A: [f64; 2] = [4.0, 2.0];

/// `q(s) = L·g(s)`, `g(s) = s + w sin(2πs)/(2π)`: `g' = 1 + w cos(2πs) > 0`, so the path is
/// the line from 0 to `L`, traversed at a speed in `s` that varies by ±`w`.
fn line(w: f64) -> Problem {
    let g = move |s: f64| {
        [
            s + w * (2.0 * PI * s).sin() / (2.0 * PI),
            1.0 + w * (2.0 * PI * s).cos(),
            -2.0 * PI * w * (2.0 * PI * s).sin(),
        ]
    };
    let path = FnPath::new(
        2,
        (0.0, 1.0),
        move |s, q| q.iter_mut().zip(L).for_each(|(q, l)| *q = l * g(s)[0]),
        move |s, q| q.iter_mut().zip(L).for_each(|(q, l)| *q = l * g(s)[1]),
        move |s, q| q.iter_mut().zip(L).for_each(|(q, l)| *q = l * g(s)[2]),
    )
    .unwrap();
    Problem::new(Arc::new(path))
        .with(VelocityLimits::new(V.to_vec()).unwrap())
        .with(AccelerationLimits::symmetric(A.to_vec()).unwrap())
}

/// The line's minimum time, rest to rest: in `u = g(s) ∈ [0, 1]` the limits are
/// `|u̇| ≤ min V_j/|L_j|`, `|ü| ≤ min A_j/|L_j|`; bang-coast-bang (the speed limit is reached).
fn line_optimum() -> f64 {
    let vu = V.iter().zip(L).map(|(v, l)| v / l.abs()).fold(f64::INFINITY, f64::min);
    let au = A.iter().zip(L).map(|(a, l)| a / l.abs()).fold(f64::INFINITY, f64::min);
    assert!(vu * vu / au < 1.0, "the speed limit is reached");
    1.0 / vu + vu / au
}

fn settings(n: usize, d: Discretisation) -> SolveSettings {
    SolveSettings { intervals: n, discretisation: d, refinement: None, ..SolveSettings::default() }
}

/// `(T − T_exact)/T_exact`, the dense check and the error estimate relative to `T_exact`.
fn errors(problem: &Problem, n: usize, d: Discretisation, t_exact: f64) -> (f64, f64, f64) {
    let sol = solve(problem, &settings(n, d)).unwrap();
    let rel = (sol.traversal_time - t_exact) / t_exact;
    let estimate = sol.t_error_estimate.expect("an estimate") / t_exact;
    println!(
        "N = {n} {d:?}: T = {:.12}, error {rel:+.3e}, estimate {estimate:+.3e}, dense {:.1e}",
        sol.traversal_time, sol.check.dense_max
    );
    (rel, sol.check.dense_max, estimate)
}

#[test]
fn on_a_line_the_error_falls_like_the_grid_size_squared_and_the_estimate_tracks_it() {
    let (problem, t_exact) = (line(0.6), line_optimum());
    let first = [100, 1000].map(|n| errors(&problem, n, Discretisation::FirstOrder, t_exact).0);
    let second = [100, 1000].map(|n| errors(&problem, n, Discretisation::SecondOrder, t_exact));
    // first order: 10× per decade (5.6e-3, 5.5e-4); second: 77× (1.3e-4, 1.7e-6)
    assert!((8.0..12.5).contains(&(first[0] / first[1])), "{first:?}");
    assert!(second[0].0 / second[1].0 > 50.0, "{second:?}");
    assert!(second[1].0 < 5e-6 && first[1] > 100.0 * second[1].0, "{first:?} {second:?}");
    for (rel, dense, estimate) in second {
        // T is the exact time of a profile that holds the limits up to the dense check's
        // violation: never below the optimum by more than that allows
        assert!(rel > -dense, "{rel:e} below the optimum, dense {dense:e}");
        assert!((0.5..2.0).contains(&(estimate / rel)), "estimate {estimate:e} against the error {rel:e}");
    }
    assert!(second[1].1 < 1e-5, "dense {:e}", second[1].1);
}

/// The 6-axis fixture's continuous optimum (s): first-order extrapolation of pvc's T from
/// N = 40 000 and 100 000 (benches/README.md, "Side by side with peers").
const SIX_AXIS_T_INF: f64 = 1.325484;

#[test]
fn the_six_axis_fixture_at_n_1000_is_within_1e_4_of_its_continuous_optimum() {
    let problem = fixtures::limits_problem();
    let second =
        solve(&problem, &SolveSettings { discretisation: Discretisation::SecondOrder, ..SolveSettings::default() })
            .unwrap();
    let first = solve(&problem, &SolveSettings::default()).unwrap();
    let rel = (second.traversal_time - SIX_AXIS_T_INF) / SIX_AXIS_T_INF;
    println!(
        "second order: T = {} ({rel:+.2e}), dense {:.1e}, {:?}, {} intervals; first order: T = {}",
        second.traversal_time,
        second.check.dense_max,
        second.backend,
        second.intervals(),
        first.traversal_time
    );
    // 1.8e-5 above (the first order: 1.0e-3 above; copp and toppra at this grid: 1.0e-3)
    assert!(rel.abs() < 1e-4, "{rel:e}");
    assert!(second.check.dense_max < 1e-4 && second.status.is_success(), "{:?}", second.check);
    assert_eq!((second.intervals(), first.intervals()), (1000, 1000));
    assert!(second.traversal_time < first.traversal_time - 1e-3);
}

/// Sweep and SOCP on the fixture at `n` intervals, second order: `[T_sweep, T_socp]`.
fn both_backends(n: usize) -> [f64; 2] {
    let problem = fixtures::limits_problem();
    [Backend::Reachability, Backend::Socp].map(|backend| {
        let st = SolveSettings { backend, error_estimate: false, ..settings(n, Discretisation::SecondOrder) };
        solve(&problem, &st).unwrap().traversal_time
    })
}

#[test]
#[ignore = "release-only (the SOCP at N = 10 000, ~20 s in debug)"]
fn the_sweep_and_the_socp_agree_on_the_second_order_problem_at_n_10000() {
    let t = both_backends(10_000);
    assert!((t[0] - t[1]).abs() < 1e-6 * t[1], "{t:?}");
}

#[test]
fn the_sweep_and_the_socp_agree_on_the_second_order_problem() {
    for n in [100, 1000] {
        let t = both_backends(n);
        println!("N = {n}: sweep {} SOCP {}", t[0], t[1]);
        // the sweep is proven within AUTO_GAP of its optimum where Auto takes it; at N = 100
        // it is not (Auto solves the SOCP) and lies above by its gap
        let tol = if n == 100 { 1e-3 } else { 1e-6 };
        assert!((t[0] - t[1]).abs() < tol * t[1] && t[0] >= t[1] * (1.0 - 1e-7), "N = {n}: {t:?}");
    }
}

#[test]
fn the_trajectory_of_a_second_order_profile_ends_at_its_time_and_holds_the_limits() {
    let problem = line(0.6);
    // a dense check 100× finer than the grid, finer than the trajectory's samples (6 per interval)
    let sol =
        solve(&problem, &SolveSettings { dense_factor: 100, ..settings(200, Discretisation::SecondOrder) }).unwrap();
    assert!(sol.delta.iter().any(|d| d.abs() > 1e-3), "s̈ varies within the intervals");
    let traj = sol.trajectory(&problem, 1e-3).unwrap();
    let last = traj.len() - 1;
    assert!((traj.t[last] - sol.traversal_time).abs() < 1e-9 * sol.traversal_time);
    let mut worst = 0.0_f64;
    for i in 0..traj.len() {
        for j in 0..2 {
            worst = worst.max(traj.qd_at(i).unwrap()[j].abs() / V[j] - 1.0);
            worst = worst.max(traj.qdd_at(i).unwrap()[j].abs() / A[j] - 1.0);
        }
    }
    // the sampled motion breaks no limit by more than the dense check measured
    assert!(worst <= sol.check.dense_max + 1e-9, "{worst:e} vs dense {:e}", sol.check.dense_max);
}
#[test]
fn smoothing_is_refused_naming_the_setting() {
    let smooth =
        SolveSettings { smoothing: Some(SmoothingSettings::default()), ..settings(50, Discretisation::SecondOrder) };
    let e = solve(&line(0.3), &smooth).unwrap_err();
    assert!(matches!(e, SolveError::InvalidSettings { name: "discretisation", .. }), "{e}");
    assert!(e.to_string().contains("smoothing"), "{e}");
}

/// The thesis's damped 2-axis example (`M q̈ + D q̇ = τ`, `|τ| ≤ 1`, eq. 2.8–2.11): its exact
/// minimum time (phase-plane integration, `tests/reference`), s.
const THESIS_T: f64 = 4.340154008;

fn thesis_2axis() -> Problem {
    let model = LinearDynamics::diagonal(&[1.0, 1.5], &[0.5, 0.3], vec![-1.0; 2], vec![1.0; 2]).unwrap();
    Problem::new(Arc::new(Line::new(&[0.0, 0.0], &[4.0, 1.0]).unwrap())).with(model).boundary_speeds(0.0, 0.0)
}

/// Velocity-linear rows (`d·√b`) by SCP over linearised polygons, on a grid graded in time
/// near rest (`grid::split_by_time`): `T` converges like `Δs²` (first order: like `Δs`), the
/// exact rows hold at the samples and between them to the dense check, and the estimate
/// tracks the true error.
#[test]
fn the_damped_thesis_example_converges_at_second_order_and_within_2e_5_at_n_1000() {
    let defaults =
        |n| SolveSettings { intervals: n, discretisation: Discretisation::SecondOrder, ..Default::default() };
    let mut errors = Vec::new();
    for n in [250, 1000] {
        let sol = solve(&thesis_2axis(), &defaults(n)).unwrap();
        let error = sol.time_optimal - THESIS_T;
        assert_eq!(sol.status, SolveStatus::Solved, "N = {n}");
        assert!(sol.check.collocation_max <= 1e-6, "N = {n}: {:?}", sol.check);
        assert!(sol.check.dense_max <= 1e-3, "N = {n}: dense {:e}", sol.check.dense_max);
        let estimate = sol.t_error_estimate.unwrap();
        assert!(estimate > 0.5 * error && estimate < 2.0 * error, "N = {n}: estimate {estimate:e}, error {error:e}");
        errors.push((n, sol.intervals(), error, sol.check.dense_max));
    }
    let (_, intervals, e1000, dense) = errors[1];
    // the targets at N = 1000: within 2e-5 s of the exact time, dense check ≤ 1e-4
    assert!(e1000 > 0.0 && e1000 <= 2e-5, "{errors:?}");
    assert!(dense <= 1e-4, "{errors:?}");
    // 4× the intervals: 16× smaller at second order (first order: 4×)
    assert!(errors[0].2 / e1000 > 10.0, "{errors:?}");
    // graded near rest: at most twice the intervals asked for
    assert!((1000..=2000).contains(&intervals), "{errors:?}");
    let first = SolveSettings { discretisation: Discretisation::FirstOrder, ..defaults(1000) };
    let t1 = solve(&thesis_2axis(), &first).unwrap().time_optimal;
    assert!(t1 - THESIS_T > 100.0 * e1000, "first order {:e}", t1 - THESIS_T);
}

/// Both backends on the damped example's second order: every SCP step by the sweep (which
/// certifies it here) or by the SOCP, from the same first reference and grid.
#[test]
fn the_sweep_and_the_socp_agree_on_the_damped_second_order_problem() {
    let by = |backend| {
        let st = SolveSettings { backend, ..settings(100, Discretisation::SecondOrder) };
        solve(&thesis_2axis(), &st).unwrap()
    };
    let (sweep, socp) = (by(Backend::Reachability), by(Backend::Socp));
    assert_eq!(sweep.intervals(), socp.intervals());
    let rel = (sweep.time_optimal - socp.time_optimal).abs() / socp.time_optimal;
    assert!(rel < 1e-6, "sweep {} vs SOCP {}: {rel:e}", sweep.time_optimal, socp.time_optimal);
}

#[test]
#[ignore = "release-only (N = 20 000, the limit of a problem file)"]
fn at_the_interval_limit_the_rows_hold_at_the_nodes() {
    // δ is a second difference of b: a sweep answer a rounding outside the polygon crosses
    // its bounds by that times 1/Δs²; the δ chosen there must still hold the rows
    let sol = solve(&fixtures::limits_problem(), &settings(20_000, Discretisation::SecondOrder)).unwrap();
    assert!(sol.check.collocation_max < 1e-8, "{:?}", sol.check);
}
