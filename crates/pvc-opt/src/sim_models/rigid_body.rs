//! Forward dynamics of any [`RigidBodyDynamics`] model by solving `M(q) q̈ = τ − C q̇ − D q̇ − g`
//! (Cholesky: `M` is symmetric positive definite), for [`RigidBodyPlant`](super::RigidBodyPlant).
//! A model with its own articulated-body algorithm implements
//! [`ForwardDynamics`] directly instead.

use nalgebra::{DMatrix, DVector};
use pvc_core::plant_rigid_body::ForwardDynamics;

use crate::models::RigidBodyDynamics;

/// Forward dynamics from inverse-dynamics terms: `q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − D q̇ − g(q))`.
/// A mass matrix that is not positive definite gives NaN accelerations (the plant then keeps
/// its state).
#[derive(Clone, Debug)]
pub struct ViaMassMatrix<R>(pub R);

impl<R: RigidBodyDynamics> ForwardDynamics for ViaMassMatrix<R> {
    fn dof(&self) -> usize {
        self.0.dof()
    }

    fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        let n = self.0.dof();
        let (mut mass, mut cor, mut grav, mut fric) = (vec![0.0; n * n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.0.mass_matrix(q, &mut mass);
        self.0.coriolis_times_velocity(q, qd, &mut cor);
        self.0.gravity(q, &mut grav);
        self.0.viscous_friction(&mut fric);
        let rhs = DVector::from_fn(n, |i, _| tau[i] - cor[i] - fric[i] * qd[i] - grav[i]);
        // row-major = column-major of the transpose; M is symmetric
        let m = DMatrix::from_column_slice(n, n, &mass);
        match m.cholesky() {
            Some(ch) => qdd[..n].copy_from_slice(ch.solve(&rhs).as_slice()),
            None => qdd[..n].iter_mut().for_each(|x| *x = f64::NAN),
        }
    }
}
