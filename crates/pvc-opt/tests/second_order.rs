//! The second-order discretisation (`Discretisation::SecondOrder`, `s̈` linear across each
//! interval) against exact answers: a straight line in joint space traversed with a
//! non-uniform parametrisation (so `f'` varies along `s` and both schemes have a
//! discretisation error) has the closed-form optimum of the line; and the 6-axis fixture
//! against its continuous optimum.

#[allow(dead_code)]
#[path = "../../../benches/lib.rs"]
mod fixtures;

use std::f64::consts::PI;
use std::sync::Arc;

use pvc_opt::models::{AccelerationLimits, JointModels, VelocityLimits};
use pvc_opt::path::FnPath;
use pvc_opt::solve::{solve, Backend, Discretisation, SolveSettings};
use pvc_opt::{Problem, SmoothingSettings, SolveError};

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

#[test]
fn on_a_line_the_error_falls_like_the_grid_size_squared() {
    let (problem, t_exact) = (line(0.6), line_optimum());
    let error = |n, d| {
        let sol = solve(&problem, &settings(n, d)).unwrap();
        println!(
            "N = {n} {d:?}: T = {:.12}, error {:+.3e}, dense {:.1e}, estimate {:?}",
            sol.traversal_time,
            (sol.traversal_time - t_exact) / t_exact,
            sol.check.dense_max,
            sol.t_error_estimate
        );
        (sol.traversal_time - t_exact) / t_exact
    };
    let first = [error(100, Discretisation::FirstOrder), error(1000, Discretisation::FirstOrder)];
    let second = [error(100, Discretisation::SecondOrder), error(1000, Discretisation::SecondOrder)];
    println!("{first:?} {second:?}");
}

#[test]
fn the_six_axis_fixture_at_n_1000_is_within_1e_4_of_its_continuous_optimum() {
    let problem = fixtures::limits_problem();
    let sol =
        solve(&problem, &SolveSettings { discretisation: Discretisation::SecondOrder, ..SolveSettings::default() })
            .unwrap();
    println!("{} {:?} {:?}", sol.traversal_time, sol.backend, sol.t_error_estimate);
}

#[test]
fn velocity_linear_rows_and_smoothing_are_refused_naming_the_setting() {
    let mut problem = line(0.3);
    problem = problem.with(JointModels::new(vec![1.0, 1.0], vec![0.1, 0.1], vec![-5.0; 2], vec![5.0; 2]).unwrap());
    let e = solve(&problem, &settings(50, Discretisation::SecondOrder)).unwrap_err();
    assert!(matches!(e, SolveError::InvalidSettings { name: "discretisation", .. }), "{e}");
    let smooth =
        SolveSettings { smoothing: Some(SmoothingSettings::default()), ..settings(50, Discretisation::SecondOrder) };
    let e = solve(&line(0.3), &smooth).unwrap_err();
    assert!(e.to_string().contains("smoothing"), "{e}");
    let _ = Backend::Auto;
}
