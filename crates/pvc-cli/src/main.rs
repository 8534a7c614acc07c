//! `pvc-cli`: solve, simulate and inspect from problem files.
use clap::Parser;

/// Minimum-time path following for industrial robots.
#[derive(Parser)]
#[command(name = "pvc-cli", version, about)]
struct Cli {}

fn main() {
    let _ = Cli::parse();
}
