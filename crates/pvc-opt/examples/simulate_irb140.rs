//! The thesis's simulations (§4.6) on the IRB140 example path: prints the tables of
//! `docs/simulations.md`.
//!
//! `cargo run --release -p pvc-opt --example simulate_irb140 [-- intervals]` (default 300
//! grid intervals; the thesis used 200 elements).

#[path = "../tests/sims/mod.rs"]
mod sims;

fn section(title: &str, setup: &sims::Setup, cases: &[sims::Case]) {
    let rows: Vec<sims::Row> = cases.iter().map(|c| sims::run(setup, c)).collect();
    println!("### {title}\n\n{}", sims::table(&rows));
}

fn main() {
    let intervals = match std::env::args().nth(1).map(|x| x.parse::<usize>()) {
        None => 300,
        Some(Ok(n)) if n >= 2 => n,
        Some(_) => {
            eprintln!("usage: simulate_irb140 [intervals >= 2]");
            std::process::exit(2);
        }
    };
    let t0 = std::time::Instant::now();
    let setup = sims::setup(intervals);
    println!(
        "path: {} spline segments; {} grid intervals; time-optimal T = {:.3} s, smoothed profile (+2 %) T* = {:.3} s (solves: {:.1} s)\n",
        setup.path.segments(),
        intervals,
        setup.optimal.traversal_time,
        setup.smooth.traversal_time,
        t0.elapsed().as_secs_f64()
    );
    section("Thesis PVC (forward Euler, pass-through, linear tables)", &setup, &sims::thesis_cases(sims::thesis_pvc));
    section(
        "Our defaults (exact integration, Decelerate, squared-speed tables)",
        &setup,
        &sims::thesis_cases(sims::our_pvc),
    );
    section("Integrator alone", &setup, &sims::integrator_cases());
    section("Bounds policy alone, with measurement noise", &setup, &sims::policy_cases());
}
