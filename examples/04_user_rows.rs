//! Example 04: `examples/04_user_rows.toml` solved from Rust — the same problem file as
//! `pvc-cli solve examples/04_user_rows.toml` and `python examples/04_user_rows.py`, the same numbers.
//!
//! `cargo run --release -p pvc-spec --example 04_user_rows`

use pvc_spec::Spec;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let spec = Spec::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/04_user_rows.toml").as_ref())?;
    let solution = spec.solve()?;
    println!("{}: T = {:.6} s ({} intervals)", spec.name(), solution.traversal_time, solution.intervals());
    println!("dense check: max violation {:.2e} of the bound", solution.check.dense_max);
    Ok(())
}
