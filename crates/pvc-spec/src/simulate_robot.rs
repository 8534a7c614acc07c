//! The parts of a URDF robot's closed loop: the plant's forward dynamics ([`RobotPlantModel`],
//! the "real" robot with its model errors), the computed-torque controller in β-form
//! ([`RobotController`], the planner's model) and the tool position for the tool error
//! ([`RobotTool`]), each over pvc-opt's [`RobotModel`] with a workspace of its own, so no
//! period allocates.
//!
//! Controller (hats: the planner's model at the measured `q`, `q̇`):
//!
//! ```text
//! β1 = M̂(q) f'(σ)                                   (RNEA at q̇ = 0, q̈ = f', no gravity)
//! β2 = M̂(q) (f'' σ̇² + K_V ė + K_P e) + Ĉ q̇ + ĝ + D̂ q̇ + F̂_c sign(q̇)   (one RNEA with gravity)
//! ```
//!
//! so `τ = β1 σ̈ + β2` is the computed-torque law with the friction the planner's torque rows
//! carry. Units: SI and radians (N·m, kg, m).

use std::cell::RefCell;

use pvc_core::controller::{Controller, PathPoint};
use pvc_core::controller_computed_torque::TrackingGains;
use pvc_core::kinematics::ForwardKinematics;
use pvc_core::plant_rigid_body::ForwardDynamics;
use pvc_core::pvc::MAX_DOF;
use pvc_opt::robot::{sign, Inertia, RobotModel, Workspace};

/// Model errors of the simulated robot against the planner's URDF.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotErrors {
    /// Factor on every link's mass and rotational inertia (1 = exact).
    pub mass_factor: f64,
    /// Point mass at the tool frame (kg), unknown to the planner.
    pub payload_mass: f64,
    /// Factor on the URDF's viscous and Coulomb friction (1 = exact).
    pub friction_factor: f64,
}

impl Default for RobotErrors {
    fn default() -> Self {
        Self { mass_factor: 1.0, payload_mass: 0.0, friction_factor: 1.0 }
    }
}

impl RobotErrors {
    /// The "real" robot: `model` with these errors applied.
    pub fn apply(&self, model: &RobotModel) -> RobotModel {
        let mut real = model.clone();
        for j in &mut real.joints {
            j.inertia.mass *= self.mass_factor;
            j.inertia.i_com *= self.mass_factor;
            j.limits.damping *= self.friction_factor;
            j.limits.friction *= self.friction_factor;
        }
        if let Some(last) = real.joints.last_mut() {
            if self.payload_mass > 0.0 {
                let payload = Inertia { mass: self.payload_mass, com: real.tool.p, ..Inertia::zero() };
                last.inertia = last.inertia.merged(&payload);
            }
        }
        real
    }
}

/// Friction torque of joint `j` of `model` at speed `qd` (N·m): `D q̇ + F_c sign(q̇)`.
fn friction(model: &RobotModel, j: usize, qd: f64) -> f64 {
    let l = &model.joints[j].limits;
    finite_or_zero(l.damping) * qd + finite_or_zero(l.friction) * sign(qd)
}

fn finite_or_zero(x: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}

/// The simulated robot's forward dynamics (URDF damping and friction included).
#[derive(Debug)]
pub struct RobotPlantModel {
    model: RobotModel,
    ws: RefCell<Workspace>,
}

impl RobotPlantModel {
    /// The plant of `model` (already carrying its errors, see [`RobotErrors::apply`]).
    pub fn new(model: RobotModel) -> Self {
        let ws = RefCell::new(model.workspace());
        Self { model, ws }
    }
}

impl ForwardDynamics for RobotPlantModel {
    fn dof(&self) -> usize {
        self.model.dof()
    }

    fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        let n = self.model.dof();
        let mut ws = self.ws.borrow_mut();
        self.model.set_configuration(&mut ws, &q[..n]);
        // a singular mass matrix gives NaN: the plant keeps its state and the PVC is told
        if self.model.forward_dynamics(&mut ws, &qd[..n], &tau[..n], &mut qdd[..n]).is_err() {
            qdd[..n].iter_mut().for_each(|x| *x = f64::NAN);
        }
    }
}

/// The computed-torque controller of the module docs.
#[derive(Debug)]
pub struct RobotController {
    model: RobotModel,
    ws: Workspace,
    gains: TrackingGains,
}

impl RobotController {
    /// For the planner's `model` with feedback `gains` (same number of joints, checked by the
    /// closed loop).
    pub fn new(model: RobotModel, gains: TrackingGains) -> Self {
        let ws = model.workspace();
        Self { model, ws, gains }
    }
}

impl Controller for RobotController {
    fn dof(&self) -> usize {
        self.model.dof()
    }

    fn beta(&mut self, r: &PathPoint, q: &[f64], qd: &[f64], beta1: &mut [f64], beta2: &mut [f64]) {
        let n = self.model.dof();
        if q.len() < n || qd.len() < n || beta1.len() < n || beta2.len() < n {
            return;
        }
        let mut acc = [0.0; MAX_DOF];
        for j in 0..n {
            acc[j] = self.gains.reference_acceleration(r, j, q[j], qd[j]);
        }
        let zero = [0.0; MAX_DOF];
        self.model.set_configuration(&mut self.ws, &q[..n]);
        self.model.rnea(&mut self.ws, &zero[..n], &r.df[..n], false, &mut beta1[..n]);
        self.model.rnea(&mut self.ws, &qd[..n], &acc[..n], true, &mut beta2[..n]);
        for j in 0..n {
            beta2[j] += friction(&self.model, j, qd[j]);
        }
    }
}

/// The tool position of a URDF robot, for the tool error.
#[derive(Debug)]
pub struct RobotTool {
    model: RobotModel,
    ws: RefCell<Workspace>,
}

impl RobotTool {
    /// The tool frame of `model`.
    pub fn new(model: RobotModel) -> Self {
        let ws = RefCell::new(model.workspace());
        Self { model, ws }
    }
}

impl ForwardKinematics for RobotTool {
    fn dof(&self) -> usize {
        self.model.dof()
    }

    fn tcp_position(&self, q: &[f64]) -> [f64; 3] {
        let mut ws = self.ws.borrow_mut();
        self.model.set_configuration(&mut ws, q);
        let p = self.model.tool_position(&ws);
        [p.x, p.y, p.z]
    }
}
