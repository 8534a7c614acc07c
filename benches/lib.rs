//! Shared fixtures of the benchmarks (the benches themselves are in `benches/`).
