//! Paths for the optimiser: splines through waypoints, least-squares splines through dense
//! recordings, straight lines, and user paths — all read through
//! [`pvc_core::path::PathEval`], the trait a user's own path type implements to plug in.
//!
//! Joint positions are in rad; the path parameter `s` is dimensionless, `s ∈ [0, 1]` for
//! every constructor here except [`FnPath`] (any `[s0, sf]`); `f'` is in rad per unit of
//! `s`, `f''` in rad per unit of `s²`.
//!
//! | what you have | what to build | file |
//! |---|---|---|
//! | a few waypoints (m × n, m ≥ 2) | [`CubicSpline::through_waypoints`]: C2 interpolating cubic, chord length, not-a-knot by default ([`spline`] says why) | `spline.rs` |
//! | a lead-through log (thousands of noisy samples) | [`CubicSpline::fit_recording`]: least-squares C2 cubic within a tolerance, with a [`FitReport`] ([`fit`] gives the method) | `fit.rs`, `param.rs`, `bspline.rs` |
//! | two configurations | [`Line`] | `line.rs` |
//! | `f, f', f''` in closed form | [`FnPath`], or your own `impl PathEval` | `user.rs` |
//!
//! A [`CubicSpline`] owns its coefficients in the layout of
//! [`pvc_core::path::CubicSplineRef`]; [`CubicSpline::as_ref`] lends them to the online side
//! (the PVC) without copying. Every constructor validates its input and returns a
//! [`PathError`] naming the row and joint at fault; none panics on user data.
//!
//! ```
//! use pvc_opt::path::{CubicSpline, PathEval, SplineOptions};
//! // three waypoints of a 2-joint robot, row-major (rad)
//! let waypoints = [0.0, 0.0, 0.4, 0.1, 0.5, 0.5];
//! let path = CubicSpline::through_waypoints(&waypoints, 2, &SplineOptions::default())?;
//! let (mut q, mut dq, mut ddq) = ([0.0; 2], [0.0; 2], [0.0; 2]);
//! path.eval(1.0, &mut q, &mut dq, &mut ddq);
//! assert!((q[0] - 0.5).abs() < 1e-12 && (q[1] - 0.5).abs() < 1e-12);
//! # Ok::<(), pvc_opt::path::PathError>(())
//! ```

mod bspline;
mod error;
pub mod fit;
mod line;
mod param;
pub mod spline;
mod tridiag;
mod user;

pub use error::PathError;
pub use fit::{FitOptions, FitReport};
pub use line::Line;
pub use pvc_core::path::{CubicSplineRef, PathEval};
pub use spline::{Boundary, CubicSpline, Parametrisation, SplineOptions};
pub use user::{FnPath, PathFn};

/// Checks row-major data of `dof` columns: at least `min_rows` rows, all finite. Returns the
/// number of rows.
pub(crate) fn check_rows(data: &[f64], dof: usize, min_rows: usize) -> Result<usize, PathError> {
    if dof == 0 {
        return Err(PathError::ZeroDof);
    }
    #[allow(clippy::manual_is_multiple_of)] // is_multiple_of needs Rust 1.87; MSRV is 1.80
    if data.len() % dof != 0 {
        return Err(PathError::RaggedData { len: data.len(), dof });
    }
    let rows = data.len() / dof;
    if rows < min_rows {
        return Err(PathError::TooFewWaypoints { got: rows, need: min_rows });
    }
    if let Some(k) = data.iter().position(|x| !x.is_finite()) {
        return Err(PathError::NonFinite { row: k / dof, joint: k % dof });
    }
    Ok(rows)
}
