//! The thesis's 2-axis example (eq. 2.8–2.11): `M = diag(1, 1.5)`, `D = diag(0.5, 0.3)`,
//! `|τ_i| ≤ 1`, straight line `f(s) = [4, 1]·s`, rest to rest.
//!
//! Solves it with the default backend (the reachability sweep), with the Clarabel SOCP
//! (SCP for the damping terms) and with the second-order discretisation at a few grid sizes, then
//! once more with the smoothing stage, and prints the traversal time, status, iterations,
//! solve time and the largest violations of the exact constraints, and the estimate of `T`'s
//! discretisation error against the exact optimum with what the estimate costs.
//!
//! Run: `cargo run --release -p pvc-opt --example thesis_2axis`

use std::sync::Arc;

use pvc_opt::models::LinearDynamics;
use pvc_opt::path::Line;
use pvc_opt::{solve, Backend, Discretisation, Problem, SmoothingSettings, Solution, SolveSettings};

/// The exact optimum (phase-plane integration, `tests/reference`), s.
const T_EXACT: f64 = 4.340154008;

fn report(label: &str, sol: &Solution) {
    println!(
        "{label:<22} T = {:.6} s  status {:?}  backend {:?}  SCP {} it. ({})  Clarabel {} it.  solve {:.1} ms  \
         violation: collocation {:.1e}, dense ({}×) {:.1e}",
        sol.traversal_time,
        sol.status,
        sol.backend,
        sol.iterations.scp + sol.iterations.smoothing,
        if sol.iterations.scp_converged { "converged" } else { "not converged" },
        sol.iterations.clarabel_total,
        sol.solve_time.as_secs_f64() * 1e3,
        sol.check.collocation_max,
        sol.check.dense_factor,
        sol.check.dense_max,
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let line = Line::new(&[0.0, 0.0], &[4.0, 1.0])?;
    let model = LinearDynamics::diagonal(&[1.0, 1.5], &[0.5, 0.3], vec![-1.0, -1.0], vec![1.0, 1.0])?;
    let problem = Problem::new(Arc::new(line)).with(model);
    println!("thesis 2-axis example: M = diag(1, 1.5), D = diag(0.5, 0.3), |tau| <= 1, f(s) = [4, 1] s, rest to rest");
    for n in [100, 1000, 10000] {
        // the default backend: the reachability sweep, which proves its answer optimal here
        let auto = solve(&problem, &SolveSettings { intervals: n, ..Default::default() })?;
        report(&format!("N = {n}, Auto"), &auto);
        let settings = SolveSettings { intervals: n, backend: Backend::Socp, ..Default::default() };
        let sol = solve(&problem, &settings)?;
        report(&format!("N = {n}"), &sol);
        // the cost of the error estimate: the same solve without it
        let without = solve(&problem, &SolveSettings { error_estimate: false, ..settings })?;
        println!(
            "{:<22} T − T_exact = {:.3e} s, estimate {:.3e} s; solve {:.1} ms without the estimate",
            "",
            sol.time_optimal - T_EXACT,
            sol.t_error_estimate.unwrap_or(f64::NAN),
            without.solve_time.as_secs_f64() * 1e3,
        );
        // the second order: SCP over linearised polygons, the grid graded in time near rest
        let second = SolveSettings { intervals: n, discretisation: Discretisation::SecondOrder, ..Default::default() };
        let sol = solve(&problem, &second)?;
        report(&format!("N = {n}, second order"), &sol);
        println!(
            "{:<22} T − T_exact = {:.3e} s, estimate {:.3e} s on {} intervals",
            "",
            sol.time_optimal - T_EXACT,
            sol.t_error_estimate.unwrap_or(f64::NAN),
            sol.intervals(),
        );
    }
    let smoothing = SmoothingSettings { epsilon: 0.02, ..Default::default() };
    let settings = SolveSettings { intervals: 1000, smoothing: Some(smoothing), ..Default::default() };
    let sol = solve(&problem, &settings)?;
    report("N = 1000, smoothed 2 %", &sol);
    let (ra, rt) = sol.roughness();
    println!("{:<22} T* = {:.6} s, roughness: a {ra:.3e}, inputs {rt:.3e}", "", sol.time_optimal);
    Ok(())
}
