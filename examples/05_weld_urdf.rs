//! Example 05: `examples/05_weld_urdf.toml` solved from Rust — the same problem file as
//! `pvc-cli solve examples/05_weld_urdf.toml` and `python examples/05_weld_urdf.py`, the same numbers.
//!
//! `cargo run --release -p pvc-spec --example 05_weld_urdf`

use pvc_spec::Spec;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let spec = Spec::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/05_weld_urdf.toml").as_ref())?;
    let solution = spec.solve()?;
    println!("{}: T = {:.6} s ({} intervals)", spec.name(), solution.traversal_time, solution.intervals());
    println!("dense check: max violation {:.2e} of the bound", solution.check.dense_max);
    Ok(())
}
