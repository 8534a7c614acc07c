//! The rigid-body version of the thesis's Simulations 1–4 (§4.6) on the bundled IRB140 URDF
//! with a 5 kg payload: nominal (α = 0), internal feedback (α = 500), profile scaling
//! (α = 500, k = 50), and a payload 20 % heavier than the planner assumed (6 kg). Prints
//! T/T*, the tool error and the PVC's reasons (docs/simulations.md).
//!
//! `cargo run --release -p pvc-spec --example simulate_urdf`

#[path = "../tests/urdf_problem/mod.rs"]
mod urdf_problem;

use pvc_core::closed_loop::NullSink;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let runs = [
        ("Sim 1: α=0, k=0", "[simulate.pvc]\nalpha = 0.0\nk = 0.0"),
        ("Sim 2: α=500, k=0", "[simulate.pvc]\nalpha = 500.0\nk = 0.0"),
        ("Sim 3: α=500, k=50", "[simulate.pvc]\nalpha = 500.0\nk = 50.0"),
        (
            "Sim 4: Sim 3, payload 6 kg (planned 5 kg)",
            "[simulate.pvc]\nalpha = 500.0\nk = 50.0\n[simulate.plant]\npayload_mass = 1.0",
        ),
    ];
    let solution = urdf_problem::spec("").solve()?;
    println!("IRB140 URDF, {} kg payload planned: T* = {:.4} s\n", urdf_problem::PAYLOAD, solution.time_optimal);
    println!("| run | T (s) | T/T* | max tool error (mm) | max joint error (rad) | limits active | final γ | reasons (share of moving periods) |");
    println!("|---|---|---|---|---|---|---|---|");
    for (name, simulate) in runs {
        let spec = urdf_problem::spec(simulate);
        let m = spec.simulate(&solution, &mut NullSink)?;
        let reasons: Vec<String> =
            pvc_log::reason_shares(&m).iter().map(|(r, x)| format!("{r} {:.1} %", 100.0 * x)).collect();
        println!(
            "| {name} | {:.3} | {} | {:.3} | {:.2e} | {:.1} % | {:.3} | {} |",
            m.traversal_time,
            m.time_ratio.map_or("did not reach sf".into(), |r| format!("{r:.4}")),
            m.max_tcp_error_mm.unwrap_or(f64::NAN),
            m.max_joint_error,
            100.0 * m.limits_active_share,
            m.final_gamma,
            reasons.join(", ")
        );
    }
    Ok(())
}
