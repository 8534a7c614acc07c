//! Example 03: `examples/03_six_axis_waypoints.toml` solved from Rust — the same problem file as
//! `pvc-cli solve examples/03_six_axis_waypoints.toml` and `python examples/03_six_axis_waypoints.py`, the same numbers.
//!
//! `cargo run --release -p pvc-spec --example 03_six_axis_waypoints`

use pvc_spec::Spec;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let spec = Spec::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/03_six_axis_waypoints.toml").as_ref())?;
    let solution = spec.solve()?;
    println!("{}: T = {:.6} s ({} intervals)", spec.name(), solution.traversal_time, solution.intervals());
    println!("dense check: max violation {:.2e} of the bound", solution.check.dense_max);
    Ok(())
}
