//! [`CubicSpline`]: an owned C2 piecewise cubic, and its construction through waypoints.
//!
//! The coefficients use the layout of [`pvc_core::path::CubicSplineRef`] (segment `i`, joint
//! `j`: `[c0, c1, c2, c3]` of `c0 + c1 t + c2 t² + c3 t³`, `t = s − breaks[i]`, at
//! `coeffs[(i * dof + j) * 4 ..]`), so the online side evaluates it by borrowing
//! ([`CubicSpline::as_ref`]) without copying.
//!
//! ## Interpolation through waypoints
//!
//! Each joint is interpolated separately over the same breakpoints `s_0 = 0 < … < s_{m-1} = 1`
//! in the moment form: with `h_i = s_{i+1} − s_i`, `d_i = (y_{i+1} − y_i)/h_i` and the unknown
//! second derivatives `M_i = f''(s_i)`, continuity of `f'` at every interior breakpoint gives
//!
//! ```text
//! h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (d_i − d_{i-1}),   i = 1 … m−2,
//! ```
//!
//! closed by two boundary conditions ([`Boundary`]). The system is tridiagonal and strictly
//! diagonally dominant and is solved directly in O(m) by the Thomas algorithm (elimination
//! without pivoting, stable for such matrices); no dense matrix is ever formed.
//!
//! Default choices, and why:
//! - **Chord length** ([`Parametrisation::ChordLength`]): `s_i` is the cumulative Euclidean
//!   distance between consecutive waypoints in joint space (rad), divided by the total, so
//!   `s ∈ [0, 1]` and `|f'(s)|` stays close to the path length everywhere. Uniform spacing makes
//!   `|f'|` jump wherever waypoints are unevenly spaced, which the optimiser sees as artificial
//!   velocity and acceleration peaks, and it overshoots between close waypoints.
//! - **Not-a-knot** ([`Boundary::NotAKnot`]): `f'''` is continuous at `s_1` and at `s_{m-2}`.
//!   It invents nothing about the ends (MATLAB's `spline` and SciPy's `CubicSpline` default to
//!   it, and reproduces any cubic exactly), whereas the natural condition forces `f'' = 0` at
//!   both ends, bending the path there and giving the optimiser an `f''` the user never asked
//!   for. Rest at the ends is a property of the speed profile (`ṡ = 0`), not of the path, so
//!   zero end slopes ([`Boundary::zero_slopes`]) are offered but not the default.
//!
//! Small `m` is handled exactly: `m = 2` gives the straight line under any condition except
//! clamped slopes; `m = 3` with not-a-knot gives the parabola through the three points (both
//! conditions then apply at the single interior breakpoint).

use pvc_core::path::{CubicSplineRef, PathEval};

use super::{check_rows, tridiag, PathError};

/// How waypoints are placed on `s ∈ [0, 1]`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Parametrisation {
    /// Cumulative Euclidean distance in joint space (rad), normalised to `[0, 1]`.
    #[default]
    ChordLength,
    /// Evenly spaced: `s_i = i / (m − 1)`.
    Uniform,
}

/// The two end conditions closing the interpolation system.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Boundary {
    /// Third derivative continuous at the second and the second-to-last breakpoint.
    #[default]
    NotAKnot,
    /// `f''(0) = f''(1) = 0`.
    Natural,
    /// Given end slopes `f'(0) = start`, `f'(1) = end` (one per joint, rad per unit of `s`
    /// over `s ∈ [0, 1]`).
    Clamped {
        /// `f'(0)`, length `dof`.
        start: Vec<f64>,
        /// `f'(1)`, length `dof`.
        end: Vec<f64>,
    },
}

impl Boundary {
    /// Clamped with zero slopes at both ends (`f'(0) = f'(1) = 0`) for `dof` joints.
    pub fn zero_slopes(dof: usize) -> Self {
        Boundary::Clamped { start: vec![0.0; dof], end: vec![0.0; dof] }
    }
}

/// Options of [`CubicSpline::through_waypoints`]; the defaults are chord length and
/// not-a-knot (the [`spline`](crate::path::spline) module says why).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SplineOptions {
    /// Where waypoints sit on `s ∈ [0, 1]`.
    pub parametrisation: Parametrisation,
    /// End conditions.
    pub boundary: Boundary,
}

/// An owned piecewise cubic `q = f(s)` (joint positions in rad, `s` dimensionless); C2 when
/// built by [`through_waypoints`](Self::through_waypoints) or
/// [`fit_recording`](Self::fit_recording).
#[derive(Clone, Debug, PartialEq)]
pub struct CubicSpline {
    breaks: Vec<f64>,
    coeffs: Vec<f64>,
    dof: usize,
}

impl CubicSpline {
    /// Takes breakpoints and coefficients in the layout of [`CubicSplineRef`], checking it
    /// (no continuity is checked or implied).
    pub fn from_parts(breaks: Vec<f64>, coeffs: Vec<f64>, dof: usize) -> Result<Self, PathError> {
        CubicSplineRef::new(&breaks, &coeffs, dof).map_err(PathError::Layout)?;
        if let Some(k) = coeffs.iter().position(|c| !c.is_finite()) {
            return Err(PathError::NonFinite { row: k / (4 * dof), joint: (k / 4) % dof });
        }
        Ok(Self { breaks, coeffs, dof })
    }

    /// Borrowed view for evaluation without copying (e.g. by the PVC).
    pub fn as_ref(&self) -> CubicSplineRef<'_> {
        // every constructor makes or checks a valid layout and the fields are private: not
        // checked again on every evaluation (debug builds still do)
        CubicSplineRef::new_prechecked(&self.breaks, &self.coeffs, self.dof)
    }

    /// Breakpoints `s_0 < … < s_m` (for the constructors here `s_0 = 0`, `s_m = 1`).
    pub fn breaks(&self) -> &[f64] {
        &self.breaks
    }

    /// Coefficients in the layout of [`CubicSplineRef`].
    pub fn coeffs(&self) -> &[f64] {
        &self.coeffs
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Number of cubic segments (`breaks().len() − 1`).
    pub fn segments(&self) -> usize {
        self.breaks.len() - 1
    }

    /// The C2 cubic spline through `waypoints` (row-major, `m × dof`, rad, `m ≥ 2`) over
    /// `s ∈ [0, 1]`, with the parametrisation and end conditions of `options` (the [`spline`](crate::path::spline) module gives
    /// the equations and the reasons for the defaults).
    ///
    /// Errors: [`PathError::ZeroDof`], [`PathError::RaggedData`],
    /// [`PathError::TooFewWaypoints`], [`PathError::NonFinite`] (also when values so large
    /// that the computation overflows), [`PathError::RepeatedWaypoint`] (two equal consecutive waypoints, a zero-length
    /// segment, under either parametrisation), [`PathError::DimensionMismatch`] for clamped
    /// slopes of the wrong length.
    pub fn through_waypoints(waypoints: &[f64], dof: usize, options: &SplineOptions) -> Result<Self, PathError> {
        let m = check_rows(waypoints, dof, 2)?;
        check_boundary(&options.boundary, dof)?;
        let breaks = waypoint_parameters(waypoints, dof, options.parametrisation)?;
        let mut coeffs = vec![0.0; (m - 1) * dof * 4];
        let mut solver = MomentSolver::new(&breaks, &options.boundary);
        let mut y = vec![0.0; m];
        for j in 0..dof {
            for (i, yi) in y.iter_mut().enumerate() {
                *yi = waypoints[i * dof + j];
            }
            let slopes = match &options.boundary {
                Boundary::Clamped { start, end } => Some((start[j], end[j])),
                _ => None,
            };
            let moments = solver.moments(&y, slopes);
            write_segments(&breaks, &y, moments, dof, j, &mut coeffs);
        }
        // finite input can still overflow (values near f64::MAX): report where, never return it
        if let Some(k) = coeffs.iter().position(|c| !c.is_finite()) {
            return Err(PathError::NonFinite { row: k / (4 * dof), joint: (k / 4) % dof });
        }
        Ok(Self { breaks, coeffs, dof })
    }

    /// Assembles a spline from parts known to be valid (used by the fit).
    pub(crate) fn from_checked(breaks: Vec<f64>, coeffs: Vec<f64>, dof: usize) -> Self {
        Self { breaks, coeffs, dof }
    }
}

impl PathEval for CubicSpline {
    fn dof(&self) -> usize {
        self.dof
    }

    fn s_range(&self) -> (f64, f64) {
        (self.breaks[0], self.breaks[self.breaks.len() - 1])
    }

    fn eval(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        self.as_ref().eval(s, q, dq, ddq);
    }

    fn breakpoints(&self) -> &[f64] {
        &self.breaks
    }
}

fn check_boundary(boundary: &Boundary, dof: usize) -> Result<(), PathError> {
    if let Boundary::Clamped { start, end } = boundary {
        for (what, v) in [("clamped start slopes", start), ("clamped end slopes", end)] {
            if v.len() != dof {
                return Err(PathError::DimensionMismatch { what, expected: dof, got: v.len() });
            }
        }
        for (row, v) in [(0, start), (1, end)] {
            if let Some(joint) = v.iter().position(|x| !x.is_finite()) {
                return Err(PathError::NonFinite { row, joint });
            }
        }
    }
    Ok(())
}

/// The breakpoints `s_i ∈ [0, 1]` of the waypoints (chord length or uniform); rejects equal
/// consecutive waypoints under either parametrisation.
pub(crate) fn waypoint_parameters(waypoints: &[f64], dof: usize, p: Parametrisation) -> Result<Vec<f64>, PathError> {
    let m = waypoints.len() / dof;
    let mut s = vec![0.0; m];
    for i in 1..m {
        let (a, b) = (&waypoints[(i - 1) * dof..i * dof], &waypoints[i * dof..(i + 1) * dof]);
        let chord = a.iter().zip(b).map(|(x, y)| (y - x) * (y - x)).sum::<f64>().sqrt();
        if chord == 0.0 {
            return Err(PathError::RepeatedWaypoint { index: i });
        }
        s[i] = s[i - 1] + if p == Parametrisation::ChordLength { chord } else { 1.0 };
    }
    let total = s[m - 1];
    for si in s.iter_mut() {
        *si /= total;
    }
    // exact ends whatever the rounding of the division
    s[m - 1] = 1.0;
    // a chord below the rounding of the cumulative sum would give equal breakpoints
    if let Some(i) = (1..m).find(|&i| s[i] <= s[i - 1]) {
        return Err(PathError::RepeatedWaypoint { index: i });
    }
    Ok(s)
}

/// The tridiagonal moment system for one set of breakpoints and boundary conditions, solved
/// joint by joint (module docs give the equations).
struct MomentSolver<'a> {
    h: Vec<f64>,
    boundary: &'a Boundary,
    sub: Vec<f64>,
    diag: Vec<f64>,
    sup: Vec<f64>,
    rhs: Vec<f64>,
    work: Vec<f64>,
    moments: Vec<f64>,
}

impl<'a> MomentSolver<'a> {
    fn new(breaks: &[f64], boundary: &'a Boundary) -> Self {
        let m = breaks.len();
        let h: Vec<f64> = breaks.windows(2).map(|w| w[1] - w[0]).collect();
        let z = || vec![0.0; m];
        Self { h, boundary, sub: z(), diag: z(), sup: z(), rhs: z(), work: z(), moments: z() }
    }

    /// Second derivatives `M_i = f''(s_i)` of the interpolant of `y`.
    fn moments(&mut self, y: &[f64], slopes: Option<(f64, f64)>) -> &[f64] {
        let m = y.len();
        self.moments.iter_mut().for_each(|x| *x = 0.0);
        match (self.boundary, slopes) {
            (Boundary::Clamped { .. }, Some((v0, v1))) => self.clamped(y, v0, v1),
            (Boundary::NotAKnot, _) if m == 3 => self.parabola(y),
            (Boundary::NotAKnot, _) if m >= 4 => self.not_a_knot(y),
            // natural for any m; not-a-knot with m = 2: the line, all moments 0
            _ if m >= 3 => self.natural(y),
            _ => {}
        }
        &self.moments
    }

    fn slope(&self, y: &[f64], i: usize) -> f64 {
        (y[i + 1] - y[i]) / self.h[i]
    }

    /// Interior row `i` (continuity of `f'` at `s_i`) into system row `r`.
    fn interior_row(&mut self, y: &[f64], i: usize, r: usize) {
        let (hl, hr) = (self.h[i - 1], self.h[i]);
        self.sub[r] = hl;
        self.diag[r] = 2.0 * (hl + hr);
        self.sup[r] = hr;
        self.rhs[r] = 6.0 * (self.slope(y, i) - self.slope(y, i - 1));
    }

    /// Unknowns `M_1 … M_{m-2}`, `M_0 = M_{m-1} = 0`. Row `r` dominance:
    /// `2(h_l + h_r) > h_l + h_r`.
    fn natural(&mut self, y: &[f64]) {
        let n = y.len() - 2;
        for r in 0..n {
            self.interior_row(y, r + 1, r);
        }
        self.solve_into(n, 1);
    }

    /// Unknowns `M_0 … M_{m-1}`; end rows `2h M_0 + h M_1 = 6(d_0 − v0)` and
    /// `h M_{m-2} + 2h M_{m-1} = 6(v1 − d_{m-2})`: dominant (`2h > h`).
    fn clamped(&mut self, y: &[f64], v0: f64, v1: f64) {
        let m = y.len();
        let (h0, hl) = (self.h[0], self.h[m - 2]);
        (self.diag[0], self.sup[0], self.rhs[0]) = (2.0 * h0, h0, 6.0 * (self.slope(y, 0) - v0));
        for i in 1..m - 1 {
            self.interior_row(y, i, i);
        }
        (self.sub[m - 1], self.diag[m - 1]) = (hl, 2.0 * hl);
        self.rhs[m - 1] = 6.0 * (v1 - self.slope(y, m - 2));
        self.solve_into(m, 0);
    }

    /// `m = 3`, not-a-knot: the parabola through the three points, `f'' = 2 f[s0, s1, s2]`.
    fn parabola(&mut self, y: &[f64]) {
        let curvature = 2.0 * (self.slope(y, 1) - self.slope(y, 0)) / (self.h[0] + self.h[1]);
        self.moments.iter_mut().for_each(|x| *x = curvature);
    }

    /// `m ≥ 4`, not-a-knot. `f'''` continuous at `s_1` gives
    /// `M_0 = M_1 − h_0 (M_2 − M_1)/h_1`; substituted into row 1 it becomes
    /// `(h_0+h_1)(h_0+2h_1)/h_1 · M_1 + (h_1²−h_0²)/h_1 · M_2 = r_1`, dominant because
    /// `h_0 + 2h_1 > |h_1 − h_0|`; the same at the far end (mirrored).
    fn not_a_knot(&mut self, y: &[f64]) {
        let m = y.len();
        let n = m - 2;
        for r in 0..n {
            self.interior_row(y, r + 1, r);
        }
        let (h0, h1) = (self.h[0], self.h[1]);
        self.diag[0] = (h0 + h1) * (h0 + 2.0 * h1) / h1;
        self.sup[0] = (h1 * h1 - h0 * h0) / h1;
        let (hp, hl) = (self.h[m - 3], self.h[m - 2]);
        self.diag[n - 1] = (hp + hl) * (2.0 * hp + hl) / hp;
        self.sub[n - 1] = (hp * hp - hl * hl) / hp;
        self.solve_into(n, 1);
        let mm = &mut self.moments;
        mm[0] = mm[1] - h0 * (mm[2] - mm[1]) / h1;
        mm[m - 1] = mm[m - 2] + hl * (mm[m - 2] - mm[m - 3]) / hp;
    }

    /// Solves the first `n` rows and stores the result at `moments[offset..offset + n]`.
    fn solve_into(&mut self, n: usize, offset: usize) {
        let rhs = &mut self.rhs[..n];
        tridiag::solve_in_place(&self.sub[..n], &self.diag[..n], &self.sup[..n], rhs, &mut self.work[..n]);
        self.moments[offset..offset + n].copy_from_slice(rhs);
    }
}

/// Writes joint `j`'s segments from values `y` and moments: on `[s_i, s_{i+1}]`,
/// `c0 = y_i`, `c1 = d_i − h_i (2M_i + M_{i+1})/6`, `c2 = M_i/2`, `c3 = (M_{i+1} − M_i)/(6h_i)`.
fn write_segments(breaks: &[f64], y: &[f64], moments: &[f64], dof: usize, j: usize, coeffs: &mut [f64]) {
    for i in 0..breaks.len() - 1 {
        let h = breaks[i + 1] - breaks[i];
        let d = (y[i + 1] - y[i]) / h;
        let (ml, mr) = (moments[i], moments[i + 1]);
        let k = (i * dof + j) * 4;
        coeffs[k] = y[i];
        coeffs[k + 1] = d - h * (2.0 * ml + mr) / 6.0;
        coeffs[k + 2] = 0.5 * ml;
        coeffs[k + 3] = (mr - ml) / (6.0 * h);
    }
}
