//! `pvc-opt`: the offline half of pvc — the time-optimal speed profile along a fixed path.
//!
//! Pipeline (DESIGN.md): path `f, f', f''` → grid `s_k` → constraint rows (models, limits)
//! → backend (Clarabel SOCP, reachability sweep) → `(s, b, a)` → checks → profile /
//! trajectory. Units are SI and radians throughout.

pub mod path;
pub mod reach;
pub mod rows;
