//! Plants and controllers for simulating every dynamics model in closed loop with the PVC,
//! each controller in β-form (`τ = β1 σ̈ + β2`) so that the PVC's bounds on `σ̈` are exact:
//!
//! | model | plant | controller |
//! |---|---|---|
//! | joint limits only | [`DoubleIntegratorPlant`] (`q̈ = u`, exact) | [`LinearComputedTorque::double_integrator`] (PD + feed-forward) |
//! | linear `M q̈ + D q̇ = τ` | [`linear_plant`] → [`LinearPlant`] (exact ZOH) | [`linear_controller`] → [`LinearComputedTorque`] |
//! | rigid body | [`RigidBodyPlant`] over [`ViaMassMatrix`] (RK4), friction error with [`WithFriction`] | [`ComputedTorque`] |
//! | thesis joint models | `pvc_core::plant::JointPlant` | `pvc_core::controller::ThesisController` |
//!
//! The plants and the linear controller live in `pvc-core` (allocation-free, no_std); this
//! module adds what needs linear algebra: the matrix exponential of the linear plant's exact
//! discretisation, the mass-matrix solve of rigid-body forward dynamics, and the
//! computed-torque controller over [`RigidBodyDynamics`](crate::models::RigidBodyDynamics)
//! (the planner's own model trait, so the controller's model is the planner's by default).
//!
//! [`joint_limits_loop`], [`linear_loop`] and [`rigid_body_loop`] compose each pair with a
//! PVC into a ready `ClosedLoop`.
//!
//! Units: SI and radians (`τ` in N·m, `M` in kg·m², `D` in N·m·s/rad, `h` in s).

mod computed_torque;
mod linear;
mod loops;
mod rigid_body;

pub use computed_torque::ComputedTorque;
pub use linear::{linear_controller, linear_plant, zero_order_hold};
pub use loops::{
    joint_limits_loop, linear_loop, rigid_body_loop, JointLimitsLoop, LinearLoop, NoiseSpec, RigidBodyLoop, SimOptions,
};
pub use pvc_core::controller_computed_torque::{LinearComputedTorque, TrackingGains, DEFAULT_BANDWIDTH};
pub use pvc_core::plant_double_integrator::DoubleIntegratorPlant;
pub use pvc_core::plant_friction::WithFriction;
pub use pvc_core::plant_linear::LinearPlant;
pub use pvc_core::plant_rigid_body::{ForwardDynamics, RigidBodyPlant, DEFAULT_SUBSTEPS};
pub use rigid_body::ViaMassMatrix;

use pvc_core::controller::ControllerError;
use pvc_core::plant::PlantError;

/// Why a simulation model could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimModelError {
    /// A matrix of the wrong shape.
    #[error("{what}: expected a {expected}×{expected} matrix, got {rows}×{cols}")]
    Shape { what: &'static str, expected: usize, rows: usize, cols: usize },
    /// `M` is not invertible (the linear plant needs `M⁻¹`).
    #[error("M is singular: the linear plant needs an invertible mass matrix")]
    SingularMass,
    /// The plant rejected its parameters.
    #[error("{0}")]
    Plant(PlantError),
    /// The controller rejected its parameters.
    #[error("{0}")]
    Controller(ControllerError),
    /// The PVC rejected its settings or the profile's range.
    #[error("{0}")]
    Pvc(pvc_core::pvc::PvcError),
    /// The closed loop rejected the composition (dof, input limits, loop settings).
    #[error("{0}")]
    Loop(pvc_core::closed_loop::LoopError),
}

impl From<PlantError> for SimModelError {
    fn from(e: PlantError) -> Self {
        Self::Plant(e)
    }
}

impl From<ControllerError> for SimModelError {
    fn from(e: ControllerError) -> Self {
        Self::Controller(e)
    }
}
