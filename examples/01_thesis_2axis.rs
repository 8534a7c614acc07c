//! Example 01: `examples/01_thesis_2axis.toml` solved and simulated from Rust — the same problem file
//! as `pvc-cli simulate examples/01_thesis_2axis.toml` and `python examples/01_thesis_2axis.py`, the same numbers.
//!
//! `cargo run --release -p pvc-spec --example 01_thesis_2axis`

use pvc_core::closed_loop::NullSink;
use pvc_spec::Spec;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let spec = Spec::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/01_thesis_2axis.toml").as_ref())?;
    let solution = spec.solve()?;
    println!("{}: T = {:.6} s ({} intervals)", spec.name(), solution.traversal_time, solution.intervals());
    let run = spec.simulate(&solution, &mut NullSink)?;
    println!("simulated: T = {:.4} s, T/T* = {:.4}", run.traversal_time, run.time_ratio.unwrap_or(f64::NAN));
    Ok(())
}
