//! A planar two-link arm in a vertical plane, its dynamics written in closed form (Spong,
//! Hutchinson & Vidyasagar, "Robot Modeling and Control", §7.4): the rigid-body model of the
//! `sim_models` tests. Angles from the horizontal (rad), links of length `l`, centres of mass
//! at `lc`, masses `m` (kg), inertias about the centres `i` (kg·m²), gravity `g` (m/s²)
//! along −y, a point payload at the tip (kg).
#![allow(dead_code)]

use pvc_opt::models::RigidBodyDynamics;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoLink {
    pub l1: f64,
    pub lc1: f64,
    pub lc2: f64,
    pub m1: f64,
    pub m2: f64,
    pub i1: f64,
    pub i2: f64,
    pub g: f64,
    /// Viscous friction per joint (N·m·s/rad).
    pub friction: [f64; 2],
}

impl TwoLink {
    /// A 1 m / 0.8 m arm of 4 kg and 2 kg (uniform rods), no friction.
    pub fn nominal() -> Self {
        let (l1, l2, m1, m2) = (1.0, 0.8, 4.0, 2.0);
        Self {
            l1,
            lc1: 0.5 * l1,
            lc2: 0.5 * l2,
            m1,
            m2,
            i1: m1 * l1 * l1 / 12.0,
            i2: m2 * l2 * l2 / 12.0,
            g: 9.81,
            friction: [0.0; 2],
        }
    }

    /// The same arm carrying a point payload of `kg` at the tip of link 2 (`l2 = 2 lc2`):
    /// link 2's mass, centre of mass and inertia about it change accordingly.
    pub fn with_payload(self, kg: f64) -> Self {
        let l2 = 2.0 * self.lc2;
        let m = self.m2 + kg;
        let lc = (self.m2 * self.lc2 + kg * l2) / m;
        let i = self.i2 + self.m2 * (self.lc2 - lc).powi(2) + kg * (l2 - lc).powi(2);
        Self { m2: m, lc2: lc, i2: i, ..self }
    }

    pub fn mass(&self, q: &[f64]) -> [[f64; 2]; 2] {
        let c2 = q[1].cos();
        let m22 = self.i2 + self.m2 * self.lc2 * self.lc2;
        let m12 = m22 + self.m2 * self.l1 * self.lc2 * c2;
        let m11 = self.i1
            + self.m1 * self.lc1 * self.lc1
            + m22
            + self.m2 * self.l1 * self.l1
            + 2.0 * self.m2 * self.l1 * self.lc2 * c2;
        [[m11, m12], [m12, m22]]
    }

    /// `C(q, q̇) q̇ + g(q)` without friction.
    pub fn bias(&self, q: &[f64], qd: &[f64]) -> [f64; 2] {
        let hh = -self.m2 * self.l1 * self.lc2 * q[1].sin();
        let cor = [hh * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]), -hh * qd[0] * qd[0]];
        let gr = self.gravity_torque(q);
        [cor[0] + gr[0], cor[1] + gr[1]]
    }

    pub fn gravity_torque(&self, q: &[f64]) -> [f64; 2] {
        let c12 = (q[0] + q[1]).cos();
        let g2 = self.m2 * self.lc2 * self.g * c12;
        [(self.m1 * self.lc1 + self.m2 * self.l1) * self.g * q[0].cos() + g2, g2]
    }

    /// Kinetic plus potential energy (J).
    pub fn energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        let m = self.mass(q);
        let kinetic = 0.5 * (m[0][0] * qd[0] * qd[0] + 2.0 * m[0][1] * qd[0] * qd[1] + m[1][1] * qd[1] * qd[1]);
        let potential = (self.m1 * self.lc1 + self.m2 * self.l1) * self.g * q[0].sin()
            + self.m2 * self.lc2 * self.g * (q[0] + q[1]).sin();
        kinetic + potential
    }

    /// `q̈ = M⁻¹ (τ − C q̇ − D q̇ − g)` with the 2×2 inverse written out.
    pub fn accel(&self, q: &[f64], qd: &[f64], tau: &[f64]) -> [f64; 2] {
        let m = self.mass(q);
        let b = self.bias(q, qd);
        let r = [tau[0] - b[0] - self.friction[0] * qd[0], tau[1] - b[1] - self.friction[1] * qd[1]];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        [(m[1][1] * r[0] - m[0][1] * r[1]) / det, (m[0][0] * r[1] - m[1][0] * r[0]) / det]
    }

    /// Tip position (m).
    pub fn tip(&self, q: &[f64]) -> [f64; 2] {
        let l2 = 2.0 * self.lc2;
        [self.l1 * q[0].cos() + l2 * (q[0] + q[1]).cos(), self.l1 * q[0].sin() + l2 * (q[0] + q[1]).sin()]
    }
}

impl RigidBodyDynamics for TwoLink {
    fn dof(&self) -> usize {
        2
    }

    fn mass_matrix(&self, q: &[f64], out: &mut [f64]) {
        let m = self.mass(q);
        out[..4].copy_from_slice(&[m[0][0], m[0][1], m[1][0], m[1][1]]);
    }

    fn coriolis_times_velocity(&self, q: &[f64], qd: &[f64], out: &mut [f64]) {
        let b = self.bias(q, qd);
        let g = self.gravity_torque(q);
        out[0] = b[0] - g[0];
        out[1] = b[1] - g[1];
    }

    fn gravity(&self, q: &[f64], out: &mut [f64]) {
        out[..2].copy_from_slice(&self.gravity_torque(q));
    }

    fn viscous_friction(&self, out: &mut [f64]) {
        out[..2].copy_from_slice(&self.friction);
    }
}

/// The tip of a [`TwoLink`] as a TCP (m, base frame, `z = 0`).
#[derive(Clone, Copy, Debug)]
pub struct Tip(pub TwoLink);

impl pvc_core::kinematics::ForwardKinematics for Tip {
    fn dof(&self) -> usize {
        2
    }

    fn tcp_position(&self, q: &[f64]) -> [f64; 3] {
        let p = self.0.tip(q);
        [p[0], p[1], 0.0]
    }
}
