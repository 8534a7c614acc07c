//! Paths for the optimiser: splines through waypoints, smoothing splines through dense
//! recordings, straight lines, and user paths through [`pvc_core::path::PathEval`].

pub use pvc_core::path::PathEval;
