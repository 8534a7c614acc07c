//! Every model's closed loop (`pvc_opt::sim_models`): joint limits only (double integrators,
//! PD + feed-forward), linear `M q̈ + D q̇ = τ` with full matrices (exact ZOH, computed
//! torque), and a planar two-link arm (RK4 rigid body, computed torque), each nominal and
//! with a 20 % heavier plant; prints T/T*, errors, input use and the PVC's reasons.
//!
//! `cargo run --release -p pvc-opt --example simulate_models [-- intervals]` (default 300).

#[path = "../tests/sim_models_cases/mod.rs"]
mod cases;

fn main() {
    let intervals = match std::env::args().nth(1).map(|x| x.parse::<usize>()) {
        None => 300,
        Some(Ok(n)) if n >= 2 => n,
        Some(_) => {
            eprintln!("usage: simulate_models [intervals >= 2]");
            std::process::exit(2);
        }
    };
    let t0 = std::time::Instant::now();
    let setup = cases::setup(intervals);
    println!("{intervals} grid intervals per problem (solves: {:.1} s)\n", t0.elapsed().as_secs_f64());
    let rows: Vec<cases::Row> = cases::cases().iter().map(|c| cases::run(&setup, c)).collect();
    println!("{}", cases::table(&rows));
}
