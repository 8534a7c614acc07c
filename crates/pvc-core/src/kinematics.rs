//! Forward kinematics, to report path-following errors at the tool centre point (TCP) in
//! millimetres, as the thesis's figures 4.15, 4.19, 4.23, 4.28 and 4.33 do.
//!
//! [`ForwardKinematics`] is the boundary (a user supplies their robot's). [`Irb140`] is the
//! ABB IRB140 in standard Denavit–Hartenberg form, `ᵢ₋₁Tᵢ = Rz(θᵢ) Tz(dᵢ) Tx(aᵢ) Rx(αᵢ)`,
//! with `θᵢ = qᵢ + offsetᵢ`.
//!
//! ## Source numbers (ABB IRB140 product specification, dimension drawing)
//!
//! | dimension                                 | value   | DH entry |
//! |-------------------------------------------|---------|----------|
//! | base (floor) to axis 2, vertical          | 352 mm  | `d1`     |
//! | axis 1 to axis 2, horizontal offset       | 70 mm   | `a1`     |
//! | upper arm, axis 2 to axis 3               | 360 mm  | `a2`     |
//! | forearm, axis 3 to wrist centre (axis 5)  | 380 mm  | `d4`     |
//! | wrist centre to tool flange               | 65 mm   | `d6`     |
//!
//! ## Convention
//!
//! Base frame: origin on the floor at axis 1, `z` up, `x` forward. Joint angles in rad,
//! `q = 0` is ABB's calibration pose: upper arm vertical, forearm and flange horizontal
//! along `+x`, so the flange centre is at `(70 + 380 + 65, 0, 352 + 360) = (515, 0, 712)` mm.
//! Axis 1 turns about `+z`; axes 2, 3 and 5 about `+y` at `q = 0` (positive tilts the arm
//! forward and down); axes 4 and 6 about the forearm and flange axis. The DH table:
//!
//! | i | θᵢ        | dᵢ (m) | aᵢ (m) | αᵢ    |
//! |---|-----------|--------|--------|-------|
//! | 1 | q1        | 0.352  | 0.070  | −π/2  |
//! | 2 | q2 − π/2  | 0      | 0.360  | 0     |
//! | 3 | q3        | 0      | 0      | −π/2  |
//! | 4 | q4        | 0.380  | 0      | +π/2  |
//! | 5 | q5        | 0      | 0      | −π/2  |
//! | 6 | q6        | 0.065  | 0      | 0     |
//!
//! The TCP is the flange centre plus an optional tool offset given in the flange frame.

// Joint-indexed loops over several parallel arrays read like the equations.
#![allow(clippy::needless_range_loop)]

/// Position of a robot's tool centre point from its joint angles.
pub trait ForwardKinematics {
    /// Number of joints the map reads.
    fn dof(&self) -> usize;
    /// TCP position (m) in the base frame for joint angles `q` (rad).
    fn tcp_position(&self, q: &[f64]) -> [f64; 3];
}

/// A homogeneous transform: rotation `r` (row-major, `r[row][col]`) and translation `p` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Rotation matrix, row-major.
    pub r: [[f64; 3]; 3],
    /// Translation (m).
    pub p: [f64; 3],
}

impl Pose {
    /// The identity transform.
    pub const IDENTITY: Pose = Pose { r: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], p: [0.0; 3] };

    /// `self · other`.
    pub fn compose(&self, other: &Pose) -> Pose {
        let mut out = Pose { r: [[0.0; 3]; 3], p: self.p };
        for i in 0..3 {
            for j in 0..3 {
                out.r[i][j] = (0..3).map(|k| self.r[i][k] * other.r[k][j]).sum();
            }
            out.p[i] += (0..3).map(|k| self.r[i][k] * other.p[k]).sum::<f64>();
        }
        out
    }

    /// The point `x` given in this frame, expressed in the parent frame.
    pub fn apply(&self, x: [f64; 3]) -> [f64; 3] {
        let mut y = self.p;
        for (i, yi) in y.iter_mut().enumerate() {
            *yi += (0..3).map(|k| self.r[i][k] * x[k]).sum::<f64>();
        }
        y
    }
}

/// One row of a standard Denavit–Hartenberg table (lengths in m, angles in rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DhRow {
    /// Added to the joint angle: `θ = q + theta_offset`.
    pub theta_offset: f64,
    /// Offset along the previous `z`.
    pub d: f64,
    /// Length along the new `x`.
    pub a: f64,
    /// Twist about the new `x`.
    pub alpha: f64,
}

impl DhRow {
    /// `Rz(θ) Tz(d) Tx(a) Rx(α)` with `θ = q + theta_offset`.
    pub fn transform(&self, q: f64) -> Pose {
        self.transform_with(q, libm::sin(self.alpha), libm::cos(self.alpha))
    }

    /// [`transform`](Self::transform) with `sin α`, `cos α` given (precomputed or exact).
    pub fn transform_with(&self, q: f64, sin_alpha: f64, cos_alpha: f64) -> Pose {
        let (st, ct) = libm::sincos(q + self.theta_offset);
        let (sa, ca) = (sin_alpha, cos_alpha);
        Pose {
            r: [[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0.0, sa, ca]],
            p: [self.a * ct, self.a * st, self.d],
        }
    }
}

const HALF_PI: f64 = core::f64::consts::FRAC_PI_2;

/// The DH table of the IRB140 (see the module docs for the source numbers).
pub const IRB140_DH: [DhRow; 6] = [
    DhRow { theta_offset: 0.0, d: 0.352, a: 0.070, alpha: -HALF_PI },
    DhRow { theta_offset: -HALF_PI, d: 0.0, a: 0.360, alpha: 0.0 },
    DhRow { theta_offset: 0.0, d: 0.0, a: 0.0, alpha: -HALF_PI },
    DhRow { theta_offset: 0.0, d: 0.380, a: 0.0, alpha: HALF_PI },
    DhRow { theta_offset: 0.0, d: 0.0, a: 0.0, alpha: -HALF_PI },
    DhRow { theta_offset: 0.0, d: 0.065, a: 0.0, alpha: 0.0 },
];

/// `(sin αᵢ, cos αᵢ)` of [`IRB140_DH`], exact (the twists are 0 and ±π/2).
const IRB140_TWIST: [(f64, f64); 6] = [(-1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (1.0, 0.0), (-1.0, 0.0), (0.0, 1.0)];

/// The ABB IRB140 (six joints), TCP = flange centre + `tool` (m, in the flange frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Irb140 {
    /// Tool offset in the flange frame (m); zero for the flange centre.
    pub tool: [f64; 3],
}

impl Default for Irb140 {
    fn default() -> Self {
        Self { tool: [0.0; 3] }
    }
}

impl Irb140 {
    /// Flange pose in the base frame for joint angles `q` (rad; missing joints read as 0).
    pub fn flange_pose(&self, q: &[f64]) -> Pose {
        let mut t = Pose::IDENTITY;
        for (i, row) in IRB140_DH.iter().enumerate() {
            let (sa, ca) = IRB140_TWIST[i];
            t = t.compose(&row.transform_with(q.get(i).copied().unwrap_or(0.0), sa, ca));
        }
        t
    }

    /// The 6×6 TCP Jacobian at `q` (rad; missing joints read as 0): rows 0–2 the TCP's linear
    /// velocity (m/s per rad/s), rows 3–5 the angular velocity (rad/s per rad/s), base axes.
    /// Joint `i` turns about `z` of DH frame `i − 1`, so its column is `(zᵢ₋₁ × (p − oᵢ₋₁), zᵢ₋₁)`.
    pub fn jacobian(&self, q: &[f64]) -> [[f64; 6]; 6] {
        let mut frames = [Pose::IDENTITY; 6];
        let mut t = Pose::IDENTITY;
        for (i, row) in IRB140_DH.iter().enumerate() {
            frames[i] = t;
            let (sa, ca) = IRB140_TWIST[i];
            t = t.compose(&row.transform_with(q.get(i).copied().unwrap_or(0.0), sa, ca));
        }
        let p = t.apply(self.tool);
        let mut jac = [[0.0; 6]; 6];
        for (i, f) in frames.iter().enumerate() {
            let z = [f.r[0][2], f.r[1][2], f.r[2][2]];
            let d = [p[0] - f.p[0], p[1] - f.p[1], p[2] - f.p[2]];
            let v = [z[1] * d[2] - z[2] * d[1], z[2] * d[0] - z[0] * d[2], z[0] * d[1] - z[1] * d[0]];
            for r in 0..3 {
                jac[r][i] = v[r];
                jac[r + 3][i] = z[r];
            }
        }
        jac
    }
}

impl ForwardKinematics for Irb140 {
    fn dof(&self) -> usize {
        6
    }

    fn tcp_position(&self, q: &[f64]) -> [f64; 3] {
        self.flange_pose(q).apply(self.tool)
    }
}
