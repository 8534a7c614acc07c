//! Dynamics models and limits, each lowered to rows `lo ≤ m·a + c·b + d·√b + g ≤ hi`
//! (DESIGN.md; thesis eq. 2.14–2.15) through [`Constraint`].
//!
//! With `q' = f'(s)`, `q'' = f''(s)`, `a = s̈`, `b = ṡ²`: `q̇ = q' √b`, `q̈ = q' a + q'' b`
//! (eq. 2.14). Every model here writes one row per joint at every path point; units are SI
//! and radians (`s` dimensionless, `a` in 1/s², `b` in 1/s²).

use crate::model_error::ModelError;
use crate::rows::{Constraint, PathPoint, Row, RowKind, RowLabel};

fn check_len(what: &'static str, v: &[f64], n: usize) -> Result<(), ModelError> {
    if v.len() != n || n == 0 {
        return Err(ModelError::Length { what, expected: n, found: v.len() });
    }
    Ok(())
}

fn check_finite(what: &'static str, v: &[f64]) -> Result<(), ModelError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(joint) => Err(ModelError::NonFinite { what, joint, value: v[joint] }),
        None => Ok(()),
    }
}

fn check_bounds(lo: &[f64], hi: &[f64]) -> Result<(), ModelError> {
    for (joint, (&l, &h)) in lo.iter().zip(hi).enumerate() {
        if l.is_nan() || h.is_nan() || l == f64::INFINITY || h == f64::NEG_INFINITY {
            return Err(ModelError::NonFinite { what: "bound", joint, value: if l.is_nan() { l } else { h } });
        }
        if l >= h {
            return Err(ModelError::BoundsOrder { joint, lo: l, hi: h });
        }
    }
    Ok(())
}

fn label(kind: RowKind, joint: usize) -> RowLabel {
    RowLabel { kind, joint }
}

/// The thesis's identified joint models (eq. 4.5): `K_i u_i = T_i q̈_i + q̇_i`, input `u_i`
/// a velocity reference in rad/s with `u_min ≤ u ≤ u_max`. Rows (kind `Input`):
/// `m = T f'/K`, `c = T f''/K`, `d = f'/K`, `g = 0`.
#[derive(Clone, Debug, PartialEq)]
pub struct JointModels {
    /// Static gains `K_i` (dimensionless), nonzero.
    pub k: Vec<f64>,
    /// Time constants `T_i` in s, ≥ 0.
    pub t: Vec<f64>,
    /// Lower input bounds in rad/s.
    pub u_min: Vec<f64>,
    /// Upper input bounds in rad/s.
    pub u_max: Vec<f64>,
}

/// ABB's maximum joint speeds of the IRB140 (rad/s), thesis §4.3: pvc-core's
/// [`pvc_core::irb140::MAX_JOINT_SPEED`], the one copy.
pub const IRB140_MAX_JOINT_SPEED: [f64; 6] = pvc_core::irb140::MAX_JOINT_SPEED;

impl JointModels {
    /// The IRB140 models of the thesis, input bounds ±5 % of [`IRB140_MAX_JOINT_SPEED`].
    ///
    /// Parameters are those of the optimisation code (appendix D.1), which the thesis's
    /// results came from: `K5 = 1.0543` there against 1.062 in table 4.2, and `T_i` with the
    /// more digits of D.1 (they agree with table 4.2 to its precision).
    pub fn irb140() -> Self {
        let u: Vec<f64> = IRB140_MAX_JOINT_SPEED.iter().map(|v| pvc_core::irb140::INPUT_LIMIT_FRACTION * v).collect();
        Self {
            k: vec![1.031, 1.077, 1.061, 1.051, 1.0543, 1.062],
            t: vec![0.019086, 0.020433, 0.019129, 0.017158, 0.017909, 0.017447],
            u_min: u.iter().map(|v| -v).collect(),
            u_max: u,
        }
    }

    /// Checked constructor: equal lengths, finite, `K ≠ 0`, `T ≥ 0`, `u_min < u_max`.
    pub fn new(k: Vec<f64>, t: Vec<f64>, u_min: Vec<f64>, u_max: Vec<f64>) -> Result<Self, ModelError> {
        let m = Self { k, t, u_min, u_max };
        m.validate()?;
        Ok(m)
    }

    /// The checks of [`new`](Self::new), for a value built from its public fields.
    pub fn validate(&self) -> Result<(), ModelError> {
        let n = self.k.len();
        check_len("K", &self.k, n)?;
        check_len("T", &self.t, n)?;
        check_len("u_min", &self.u_min, n)?;
        check_len("u_max", &self.u_max, n)?;
        check_finite("K", &self.k)?;
        check_finite("T", &self.t)?;
        if let Some(j) = self.k.iter().position(|&k| k == 0.0) {
            return Err(ModelError::NotPositive { what: "|K|", joint: j, value: 0.0 });
        }
        if let Some(j) = self.t.iter().position(|&t| t < 0.0) {
            return Err(ModelError::NotPositive { what: "T", joint: j, value: self.t[j] });
        }
        check_bounds(&self.u_min, &self.u_max)
    }
}

impl Constraint for JointModels {
    /// Its rows involve `a` through `m = f'`-weighted terms: none limits `b` alone between
    /// the nodes (only where `f' = 0` exactly, which the nodes' own rows cover), so the
    /// chord sampling skips them.
    fn b_only_rows(&self, _: &PathPoint<'_>, _: &mut Vec<Row>) {}

    fn validate(&self) -> Result<(), ModelError> {
        JointModels::validate(self)
    }

    fn num_rows(&self) -> usize {
        self.k.len()
    }

    fn rows(&self, p: &PathPoint<'_>, out: &mut Vec<Row>) {
        for j in 0..self.k.len() {
            let (k, t) = (self.k[j], self.t[j]);
            let (dq, ddq) = (p.dq.get(j).copied().unwrap_or(f64::NAN), p.ddq.get(j).copied().unwrap_or(f64::NAN));
            out.push(Row {
                m: t * dq / k,
                c: t * ddq / k,
                d: dq / k,
                g: 0.0,
                lo: self.u_min[j],
                hi: self.u_max[j],
                label: label(RowKind::Input, j),
            });
        }
    }

    fn dof(&self) -> Option<usize> {
        Some(self.k.len())
    }

    fn name(&self) -> &str {
        "joint models"
    }
}

/// Constant-coefficient linear dynamics `M q̈ + D q̇ = τ` (thesis eq. 2.8) with
/// `tau_min ≤ τ ≤ tau_max`. Rows (kind `Input`): `m = M f'`, `c = M f''`, `d = D f'`, `g = 0`.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearDynamics {
    n: usize,
    /// `M`, n×n row-major.
    mass: Vec<f64>,
    /// `D`, n×n row-major.
    damping: Vec<f64>,
    tau_min: Vec<f64>,
    tau_max: Vec<f64>,
}

impl LinearDynamics {
    /// From `M` and `D` (n×n) and the input bounds (length n, `tau_min < tau_max`).
    pub fn new(
        mass: nalgebra::DMatrix<f64>,
        damping: nalgebra::DMatrix<f64>,
        tau_min: Vec<f64>,
        tau_max: Vec<f64>,
    ) -> Result<Self, ModelError> {
        let n = mass.nrows();
        for (what, mat) in [("M", &mass), ("D", &damping)] {
            if mat.nrows() != n || mat.ncols() != n || n == 0 {
                return Err(ModelError::Shape { what, expected: n, rows: mat.nrows(), cols: mat.ncols() });
            }
        }
        let row_major = |m: &nalgebra::DMatrix<f64>| -> Vec<f64> { m.transpose().as_slice().to_vec() };
        let (mass, damping) = (row_major(&mass), row_major(&damping));
        check_finite("M", &mass)?;
        check_finite("D", &damping)?;
        check_len("tau_min", &tau_min, n)?;
        check_len("tau_max", &tau_max, n)?;
        check_bounds(&tau_min, &tau_max)?;
        Ok(Self { n, mass, damping, tau_min, tau_max })
    }

    /// Diagonal `M = diag(mass)`, `D = diag(damping)`.
    pub fn diagonal(mass: &[f64], damping: &[f64], tau_min: Vec<f64>, tau_max: Vec<f64>) -> Result<Self, ModelError> {
        let n = mass.len();
        check_len("damping", damping, n)?;
        let m = nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(mass));
        let d = nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(damping));
        Self::new(m, d, tau_min, tau_max)
    }
}

fn mat_vec(a: &[f64], n: usize, x: &[f64], i: usize) -> f64 {
    (0..n).map(|j| a[i * n + j] * x.get(j).copied().unwrap_or(f64::NAN)).sum()
}

impl Constraint for LinearDynamics {
    /// Its rows involve `a` through `m = f'`-weighted terms: none limits `b` alone between
    /// the nodes (only where `f' = 0` exactly, which the nodes' own rows cover), so the
    /// chord sampling skips them.
    fn b_only_rows(&self, _: &PathPoint<'_>, _: &mut Vec<Row>) {}

    fn num_rows(&self) -> usize {
        self.n
    }

    fn rows(&self, p: &PathPoint<'_>, out: &mut Vec<Row>) {
        for i in 0..self.n {
            out.push(Row {
                m: mat_vec(&self.mass, self.n, p.dq, i),
                c: mat_vec(&self.mass, self.n, p.ddq, i),
                d: mat_vec(&self.damping, self.n, p.dq, i),
                g: 0.0,
                lo: self.tau_min[i],
                hi: self.tau_max[i],
                label: label(RowKind::Input, i),
            });
        }
    }

    fn dof(&self) -> Option<usize> {
        Some(self.n)
    }

    fn name(&self) -> &str {
        "linear dynamics"
    }
}

/// Rigid-body dynamics `M(q) q̈ + C(q, q̇) q̇ + D q̇ + g(q) = τ` in SI units (N·m, kg·m²).
/// A later URDF/RNEA model implements this trait; matrices are row-major n×n.
pub trait RigidBodyDynamics: Send + Sync {
    /// Number of joints `n`.
    fn dof(&self) -> usize;
    /// Writes the mass matrix `M(q)` (n×n, row-major) into `out`.
    fn mass_matrix(&self, q: &[f64], out: &mut [f64]);
    /// Writes `C(q, q̇) q̇` (length n) into `out`.
    fn coriolis_times_velocity(&self, q: &[f64], qd: &[f64], out: &mut [f64]);
    /// Writes the gravity torques `g(q)` (length n) into `out`.
    fn gravity(&self, q: &[f64], out: &mut [f64]);
    /// Writes the diagonal of the viscous friction `D` (length n); default 0.
    fn viscous_friction(&self, out: &mut [f64]) {
        out.iter_mut().for_each(|x| *x = 0.0);
    }
}

/// A rigid body with torque bounds. Rows (kind `Input`): `m = M f'`,
/// `c = M f'' + C(q, f') f'` (C is quadratic in the velocity, so `C(q, f'√b) f'√b = b·C(q, f') f'`),
/// `d = D f'`, `g = g(q)`.
#[derive(Clone, Debug)]
pub struct RigidBody<R: RigidBodyDynamics> {
    dynamics: R,
    tau_min: Vec<f64>,
    tau_max: Vec<f64>,
}

impl<R: RigidBodyDynamics> RigidBody<R> {
    /// From the dynamics and torque bounds (length `dynamics.dof()`, `tau_min < tau_max`).
    pub fn new(dynamics: R, tau_min: Vec<f64>, tau_max: Vec<f64>) -> Result<Self, ModelError> {
        let n = dynamics.dof();
        check_len("tau_min", &tau_min, n)?;
        check_len("tau_max", &tau_max, n)?;
        check_bounds(&tau_min, &tau_max)?;
        Ok(Self { dynamics, tau_min, tau_max })
    }

    /// The dynamics.
    pub fn dynamics(&self) -> &R {
        &self.dynamics
    }
}

impl<R: RigidBodyDynamics> Constraint for RigidBody<R> {
    /// Its rows involve `a` through `m = f'`-weighted terms: none limits `b` alone between
    /// the nodes (only where `f' = 0` exactly, which the nodes' own rows cover), so the
    /// chord sampling skips them.
    fn b_only_rows(&self, _: &PathPoint<'_>, _: &mut Vec<Row>) {}

    fn num_rows(&self) -> usize {
        self.dynamics.dof()
    }

    fn rows(&self, p: &PathPoint<'_>, out: &mut Vec<Row>) {
        let n = self.dynamics.dof();
        let (mut mass, mut cor, mut grav, mut fric) = (vec![0.0; n * n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.dynamics.mass_matrix(p.q, &mut mass);
        self.dynamics.coriolis_times_velocity(p.q, p.dq, &mut cor);
        self.dynamics.gravity(p.q, &mut grav);
        self.dynamics.viscous_friction(&mut fric);
        for i in 0..n {
            let dq = p.dq.get(i).copied().unwrap_or(f64::NAN);
            out.push(Row {
                m: mat_vec(&mass, n, p.dq, i),
                c: mat_vec(&mass, n, p.ddq, i) + cor[i],
                d: fric[i] * dq,
                g: grav[i],
                lo: self.tau_min[i],
                hi: self.tau_max[i],
                label: label(RowKind::Input, i),
            });
        }
    }

    fn dof(&self) -> Option<usize> {
        Some(self.dynamics.dof())
    }

    fn name(&self) -> &str {
        "rigid body"
    }
}

/// Joint velocity limits `|q̇_i| ≤ qd_max_i` (rad/s, > 0): the `b`-only rows
/// `f'_i² b ≤ qd_max_i²` (kind `Velocity`).
#[derive(Clone, Debug, PartialEq)]
pub struct VelocityLimits {
    /// Maximum joint speeds in rad/s, positive.
    pub qd_max: Vec<f64>,
}

impl VelocityLimits {
    /// Checked constructor: finite, positive limits.
    pub fn new(qd_max: Vec<f64>) -> Result<Self, ModelError> {
        let v = Self { qd_max };
        v.validate()?;
        Ok(v)
    }

    /// The checks of [`new`](Self::new).
    pub fn validate(&self) -> Result<(), ModelError> {
        check_len("qd_max", &self.qd_max, self.qd_max.len())?;
        for (joint, &v) in self.qd_max.iter().enumerate() {
            if v.is_nan() {
                return Err(ModelError::NonFinite { what: "qd_max", joint, value: v });
            }
            if v <= 0.0 {
                return Err(ModelError::NotPositive { what: "qd_max", joint, value: v });
            }
        }
        Ok(())
    }
}

impl Constraint for VelocityLimits {
    fn validate(&self) -> Result<(), ModelError> {
        VelocityLimits::validate(self)
    }

    fn num_rows(&self) -> usize {
        self.qd_max.len()
    }

    fn rows(&self, p: &PathPoint<'_>, out: &mut Vec<Row>) {
        for (j, &v) in self.qd_max.iter().enumerate() {
            let dq = p.dq.get(j).copied().unwrap_or(f64::NAN);
            // non-positive limits are caught by the solver's row check (hi ≤ lo)
            let hi = if v > 0.0 { v * v } else { v };
            out.push(Row {
                m: 0.0,
                c: dq * dq,
                d: 0.0,
                g: 0.0,
                lo: f64::NEG_INFINITY,
                hi,
                label: label(RowKind::Velocity, j),
            });
        }
    }

    fn dof(&self) -> Option<usize> {
        Some(self.qd_max.len())
    }

    fn name(&self) -> &str {
        "velocity limits"
    }
}

/// Joint acceleration limits `qdd_min ≤ q̈ ≤ qdd_max` (rad/s²): rows `m = f'`, `c = f''`
/// (kind `Acceleration`).
#[derive(Clone, Debug, PartialEq)]
pub struct AccelerationLimits {
    /// Lower limits in rad/s².
    pub qdd_min: Vec<f64>,
    /// Upper limits in rad/s².
    pub qdd_max: Vec<f64>,
}

impl AccelerationLimits {
    /// Checked constructor: equal lengths, `qdd_min < qdd_max`.
    pub fn new(qdd_min: Vec<f64>, qdd_max: Vec<f64>) -> Result<Self, ModelError> {
        check_len("qdd_max", &qdd_max, qdd_min.len())?;
        check_bounds(&qdd_min, &qdd_max)?;
        Ok(Self { qdd_min, qdd_max })
    }

    /// Symmetric limits `|q̈_i| ≤ qdd_max_i`.
    pub fn symmetric(qdd_max: Vec<f64>) -> Result<Self, ModelError> {
        Self::new(qdd_max.iter().map(|v| -v).collect(), qdd_max)
    }
}

impl Constraint for AccelerationLimits {
    /// Its rows involve `a` through `m = f'`-weighted terms: none limits `b` alone between
    /// the nodes (only where `f' = 0` exactly, which the nodes' own rows cover), so the
    /// chord sampling skips them.
    fn b_only_rows(&self, _: &PathPoint<'_>, _: &mut Vec<Row>) {}

    fn validate(&self) -> Result<(), ModelError> {
        AccelerationLimits::new(self.qdd_min.clone(), self.qdd_max.clone()).map(|_| ())
    }

    fn num_rows(&self) -> usize {
        self.qdd_min.len().min(self.qdd_max.len())
    }

    fn rows(&self, p: &PathPoint<'_>, out: &mut Vec<Row>) {
        for j in 0..self.num_rows() {
            let (dq, ddq) = (p.dq.get(j).copied().unwrap_or(f64::NAN), p.ddq.get(j).copied().unwrap_or(f64::NAN));
            out.push(Row {
                m: dq,
                c: ddq,
                d: 0.0,
                g: 0.0,
                lo: self.qdd_min[j],
                hi: self.qdd_max[j],
                label: label(RowKind::Acceleration, j),
            });
        }
    }

    fn dof(&self) -> Option<usize> {
        Some(self.num_rows())
    }

    fn name(&self) -> &str {
        "acceleration limits"
    }
}
