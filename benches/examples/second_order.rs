//! T, its distance to the continuous optimum and the dense check of both discretisations on
//! the 6-axis limits fixture (issue 10): `cargo run --release -p pvc-benches --example second_order`.
use pvc_opt::solve::{solve, Backend, Discretisation, SolveSettings};

/// The fixture's continuous optimum (s): benches/README.md, "Side by side with peers".
const T_INF: f64 = 1.325484;

fn main() {
    let problem = pvc_benches::limits_problem();
    if std::env::args().any(|a| a == "--rows-10000") {
        let s = pvc_opt::grid::uniform(0.0, 1.0, std::env::var("SO_N").map_or(10_000, |v| v.parse().unwrap()));
        for d in [Discretisation::FirstOrder, Discretisation::SecondOrder] {
            let mut best = f64::INFINITY;
            for _ in 0..5 {
                let t0 = std::time::Instant::now();
                std::hint::black_box(problem.grid_rows_for(&s, d));
                best = best.min(t0.elapsed().as_secs_f64() * 1e3);
            }
            println!("{d:?}: {best:.2} ms");
        }
        return;
    }
    let s = pvc_opt::grid::uniform(0.0, 1.0, 1000);
    for d in [Discretisation::FirstOrder, Discretisation::SecondOrder] {
        let mut best = f64::INFINITY;
        let mut planes = 0;
        for _ in 0..20 {
            let t0 = std::time::Instant::now();
            let rows = problem.grid_rows_for(&s, d);
            best = best.min(t0.elapsed().as_secs_f64() * 1e3);
            planes = rows.second_order.as_ref().map_or(0, |p| p.planes.len());
        }
        println!("{d:?} rows {best:.2} ms (min of 20), planes {planes}");
    }
    if std::env::args().any(|a| a == "--rows-only") {
        for _ in 0..200 {
            std::hint::black_box(problem.grid_rows_for(&s, Discretisation::SecondOrder));
        }
        return;
    }
    for n in [100, 1000] {
        for d in [Discretisation::FirstOrder, Discretisation::SecondOrder] {
            for backend in [Backend::Auto, Backend::Socp] {
                let st = SolveSettings { intervals: n, discretisation: d, backend, ..SolveSettings::default() };
                match solve(&problem, &st) {
                    Ok(sol) => println!(
                        "N={n} {d:?} {backend:?}: exact {:+.2e} maxδ {:.2e} T={:.9} ({:+.2e} above T∞) dense {:.1e} backend {:?} status {:?} intervals {} est {:?} {:.1} ms",
                        (exact_time(&sol) - T_INF) / T_INF,
                        sol.delta.iter().fold(0.0f64, |m, d| m.max(d.abs())),
                        sol.traversal_time,
                        (sol.traversal_time - T_INF) / T_INF,
                        sol.check.dense_max,
                        sol.backend,
                        sol.status,
                        sol.intervals(),
                        sol.t_error_estimate,
                        sol.solve_time.as_secs_f64() * 1e3
                    ),
                    Err(e) => println!("N={n} {d:?} {backend:?}: {e}"),
                }
            }
        }
    }
}

/// `∫ ds/√b` of the profile, 2000-point midpoint rule per interval after `t = u²` at rest ends.
fn exact_time(sol: &pvc_opt::Solution) -> f64 {
    let mut total = 0.0;
    for k in 0..sol.intervals() {
        let ds = sol.s[k + 1] - sol.s[k];
        let d = sol.delta.get(k).copied().unwrap_or(0.0);
        let b = |t: f64| (sol.b[k] + t * (sol.b[k + 1] - sol.b[k]) + ds * (t * t - t) * d).max(0.0);
        let m = 2000;
        let mut sum = 0.0;
        for i in 0..m {
            let u = (i as f64 + 0.5) / m as f64;
            // t = u² near t = 0 and t = 1 − (1−u)² mirrored: split at ½
            let (t1, w1) = (0.5 * u * u, u); // dt = u du on [0, ½]
            let (t2, w2) = (1.0 - 0.5 * u * u, u);
            sum += w1 / b(t1).sqrt() + w2 / b(t2).sqrt();
        }
        total += ds * sum / m as f64;
    }
    total
}

#[allow(dead_code)]
fn time_rows() {}
