//! The thesis's 2-axis example (eq. 2.8–2.11): `M = diag(1, 1.5)`, `D = diag(0.5, 0.3)`,
//! `|τ_i| ≤ 1`, `f(s) = [4, 1]·s`, rest to rest — solved by the SOCP/SCP and compared with
//! references that use no optimiser.

use std::sync::Arc;

mod reference;

use reference::phase_plane_time;

use pvc_opt::models::LinearDynamics;
use pvc_opt::path::Line;
use pvc_opt::{solve, Backend, BackendUsed, Problem, SolveSettings, SolveStatus};

fn problem(damping: [f64; 2]) -> Problem {
    let line = Line::new(&[0.0, 0.0], &[4.0, 1.0]).unwrap();
    let model = LinearDynamics::diagonal(&[1.0, 1.5], &damping, vec![-1.0; 2], vec![1.0; 2]).unwrap();
    Problem::new(Arc::new(line)).with(model)
}

fn settings(n: usize) -> SolveSettings {
    SolveSettings { intervals: n, backend: Backend::Socp, ..Default::default() }
}

#[test]
fn reference_integration_matches_its_closed_form() {
    // forward: ṡ(t) = (1 − e^{−t/2})/2, s = t/2 − (1 − e^{−t/2}); backward (reversed time u):
    // ṡ = (e^{u/2} − 1)/2, s_from_end = (e^{u/2} − 1) − u/2. Meet where speeds and s agree.
    let f = |t: f64| {
        let v = 0.5 * (1.0 - (-t / 2.0).exp());
        let u = 2.0 * (1.0 + 2.0 * v).ln();
        let s_f = t / 2.0 - (1.0 - (-t / 2.0).exp());
        let s_b = ((u / 2.0).exp() - 1.0) - u / 2.0;
        (s_f + s_b - 1.0, t + u)
    };
    let (mut lo, mut hi) = (0.0, 50.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid).0 < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let closed = f(0.5 * (lo + hi)).1;
    assert!((phase_plane_time() - closed).abs() < 1e-9, "{} vs {closed}", phase_plane_time());
}

#[test]
fn traversal_time_converges_to_the_phase_plane_optimum() {
    let t_ref = phase_plane_time();
    let p = problem([0.5, 0.3]);
    let mut errors = Vec::new();
    for n in [100, 1000] {
        let sol = solve(&p, &settings(n)).unwrap();
        assert_eq!(sol.status, SolveStatus::Solved);
        assert_eq!(sol.backend, BackendUsed::Scp);
        assert!(sol.iterations.scp_converged);
        // on this line the rows are monotone in s between nodes, so the discrete solution
        // is feasible for the continuous problem: it cannot beat the phase-plane optimum
        assert!(sol.traversal_time >= t_ref * (1.0 - 1e-9), "N = {n}: {} < {t_ref}", sol.traversal_time);
        errors.push((sol.traversal_time - t_ref) / t_ref);
        println!(
            "N = {n}: T = {} (ref {t_ref}), SCP {} it., dense {:e}",
            sol.traversal_time, sol.iterations.scp, sol.check.dense_max
        );
    }
    // a_k is constant per interval and the rows hold at both its ends: a first-order
    // scheme, so 10× the intervals should cut the error about 10×
    assert!(errors[0] < 2e-2, "{errors:?}");
    assert!(errors[1] < errors[0] / 5.0, "error must shrink with N: {errors:?}");
}

#[test]
fn tau1_is_on_its_bound_along_the_whole_path_and_tau2_inside() {
    // thesis Fig. 2.3. In the discretisation every interval k imposes the rows at both its
    // ends with its own a_k, so "on the bound" means: at one end of every interval, τ1
    // evaluated with (a_k, b_end) is ±1. τ from eq. 2.20, written here: τ1 = 4 s̈ + 2 ṡ,
    // τ2 = 1.5 s̈ + 0.3 ṡ.
    let sol = solve(&problem([0.5, 0.3]), &settings(400)).unwrap();
    let n = sol.intervals();
    let switch = sol.a.iter().position(|&a| a < 0.0).unwrap();
    assert!(sol.a[..switch].iter().all(|&a| a > 0.0) && sol.a[switch..].iter().all(|&a| a < 0.0), "one switch");
    for k in 0..n {
        let ends = [sol.b[k], sol.b[k + 1]];
        let tau1 = ends.map(|b| 4.0 * sol.a[k] + 2.0 * b.sqrt());
        let tau2 = ends.map(|b| 1.5 * sol.a[k] + 0.3 * b.sqrt());
        let on_bound = tau1.iter().map(|t| (t.abs() - 1.0).abs()).fold(f64::INFINITY, f64::min);
        if k + 1 != switch && k != switch {
            assert!(on_bound < 1e-6, "interval {k}: τ1 = {tau1:?}");
        }
        assert!(tau1.iter().all(|t| t.abs() <= 1.0 + 1e-7), "interval {k}: τ1 = {tau1:?}");
        assert!(tau2.iter().all(|t| t.abs() < 0.9), "interval {k}: τ2 = {tau2:?}");
    }
    // the node table reported in the solution (τ with v2 = mean of the adjacent a) agrees:
    // τ1 within O(Δ√b) of ±1 — away from the rest ends, where √b changes by O(√Δs) over one
    // interval — and τ2 inside
    assert_eq!(sol.tau_joints, vec![0, 1]);
    for k in (2..n - 1).filter(|&k| k != switch && k != switch + 1) {
        assert!(sol.tau_normalized[2 * k].abs() > 0.98, "node {k}");
        assert!(sol.tau_normalized[2 * k + 1].abs() < 0.9, "node {k}");
    }
}

#[test]
fn without_damping_time_equals_the_bang_bang_closed_form() {
    // τ1 = 4 s̈ limits |s̈| ≤ 1/4 (τ2 = 1.5 s̈ allows 2/3): accelerate over s ∈ [0, ½], brake
    // over [½, 1]; T = 2·√(2·½ / ¼) = 4 s, exact on a grid with a node at s = ½.
    for n in [10, 100, 1000] {
        let sol = solve(&problem([0.0, 0.0]), &settings(n)).unwrap();
        assert_eq!(sol.backend, BackendUsed::Socp);
        assert_eq!(sol.iterations.scp, 1);
        assert!((sol.traversal_time - 4.0).abs() < 1e-6, "N = {n}: T = {}", sol.traversal_time);
        assert!(sol.check.dense_max < 1e-7, "linear path: rows exact between nodes too");
    }
}

#[test]
fn dense_violation_is_reported_and_small() {
    let sol = solve(&problem([0.5, 0.3]), &settings(1000)).unwrap();
    assert_eq!(sol.check.dense_factor, 10);
    assert!(sol.check.dense_max <= 1e-3, "{:?}", sol.check);
    let profile = sol.profile().unwrap();
    assert_eq!(profile.s_range(), (0.0, 1.0));
}

#[test]
fn single_interval_between_equal_speeds_cruises() {
    // N = 1, ṡ = 0.1 at both ends: a = 0, T = Δs / ṡ = 10 s (τ = D f' ṡ is inside the bounds)
    let p = problem([0.5, 0.3]).boundary_speeds(0.1, 0.1);
    let sol = solve(&p, &settings(1)).unwrap();
    assert!((sol.traversal_time - 10.0).abs() < 1e-12, "{}", sol.traversal_time);
    assert_eq!(sol.a, vec![0.0]);
    assert!((sol.tau[0] - 0.2).abs() < 1e-12, "τ1 = 4·0.5·0.1 = 0.2, got {}", sol.tau[0]);
}

#[test]
fn given_boundary_speeds_are_kept() {
    let p = problem([0.5, 0.3]).boundary_speeds(0.2, 0.1);
    let sol = solve(&p, &settings(200)).unwrap();
    assert!((sol.v1[0] - 0.2).abs() < 1e-12 && (sol.v1[200] - 0.1).abs() < 1e-12);
    assert!(sol.check.collocation_max <= 1e-6);
    // faster than rest to rest on the same grid
    let rest = solve(&problem([0.5, 0.3]), &settings(200)).unwrap();
    assert!(sol.traversal_time < rest.traversal_time);
}

#[test]
fn the_error_estimate_of_t_is_close_to_its_true_error() {
    // T_N − T_∞ against the exact phase-plane T_∞. The scheme is first order but its observed
    // order on this example is a little below 1 (errors 5.7e-2, 8.0e-3 s at N = 100, 1000),
    // so the nested-grid estimate (exact for order 1) reads (2^p − 1) ≈ 0.8 of the error
    let t_ref = phase_plane_time();
    for n in [100, 1000] {
        let sol = solve(&problem([0.5, 0.3]), &settings(n)).unwrap();
        let error = sol.time_optimal - t_ref;
        let estimate = sol.t_error_estimate.expect("an estimate");
        println!("N = {n}: T − T_exact = {error:e}, estimate {estimate:e}, ratio {}", estimate / error);
        // measured 0.76 and 0.83: an observed order p ∈ [0.8, 1] gives 2^p − 1 ∈ [0.74, 1]
        assert!((0.7..=1.0).contains(&(estimate / error)), "N = {n}: estimate {estimate:e}, error {error:e}");
    }
}
