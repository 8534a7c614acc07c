//! The robot model pvc plans with: the serial chain from the root link to the tool frame, one
//! body per moving joint (fixed joints and joints off the chain merged into it), inertias,
//! limits and friction. Built from a URDF by [`super::urdf`]; evaluated by RNEA
//! ([`super::rnea`]) and the kinematics ([`super::kinematics`]) in a [`Workspace`] allocated
//! once, so no evaluation allocates.

use nalgebra::{Unit, Vector3};

use super::spatial::{Force, Inertia, Motion, Placement};

/// Standard gravity (m/s²), pointing along `−z` of the root link.
pub const STANDARD_GRAVITY: f64 = 9.81;

/// How a joint moves its body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointMotion {
    /// Rotation by `q` (rad) about the unit axis (in the joint frame); revolute and continuous.
    Revolute(Unit<Vector3<f64>>),
    /// Translation by `q` (m) along the unit axis (in the joint frame).
    Prismatic(Unit<Vector3<f64>>),
}

impl JointMotion {
    /// The placement of the moved frame in the joint frame at joint value `q`.
    pub fn placement(&self, q: f64) -> Placement {
        match self {
            JointMotion::Revolute(u) => Placement::rotation(u, q),
            JointMotion::Prismatic(u) => Placement::translation(u.into_inner() * q),
        }
    }

    /// The motion subspace `S` (unit joint speed) in the moved frame.
    pub fn subspace(&self) -> Motion {
        match self {
            JointMotion::Revolute(u) => Motion { w: u.into_inner(), v: Vector3::zeros() },
            JointMotion::Prismatic(u) => Motion { w: Vector3::zeros(), v: u.into_inner() },
        }
    }
}

/// The URDF's `<limit>` and `<dynamics>` of a joint, in SI units (rad or m, N·m or N).
/// Missing values are `NaN` (lower/upper of a continuous joint: `±∞`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower position limit (rad or m).
    pub lower: f64,
    /// Upper position limit (rad or m).
    pub upper: f64,
    /// Effort limit `|τ| ≤ effort` (N·m or N); `NaN` or 0 when the URDF has none.
    pub effort: f64,
    /// Velocity limit `|q̇| ≤ velocity` (rad/s or m/s); `NaN` or 0 when the URDF has none.
    pub velocity: f64,
    /// Viscous friction `D` (N·m·s/rad or N·s/m), from `<dynamics damping>`.
    pub damping: f64,
    /// Coulomb friction `F_c` (N·m or N), from `<dynamics friction>`.
    pub friction: f64,
}

/// One moving joint of the chain and the body it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainJoint {
    /// The URDF joint name.
    pub name: String,
    /// The URDF link it moves (its child).
    pub link: String,
    /// The URDF link it hangs from (its parent).
    pub parent_link: String,
    /// The URDF `<origin>` of the joint, in the parent link's frame.
    pub urdf_origin: Placement,
    /// Joint frame in the previous body's frame (fixed joints before it folded in).
    pub origin: Placement,
    /// How it moves.
    pub motion: JointMotion,
    /// Inertia of everything rigidly attached to the moved frame, in that frame.
    pub inertia: Inertia,
    /// Limits and friction.
    pub limits: JointLimits,
}

/// A serial chain from the root link to a tool frame, read from a URDF.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotModel {
    /// The URDF's robot name.
    pub name: String,
    /// The root link (fixed to the world).
    pub root: String,
    /// The tool link.
    pub tool_link: String,
    /// The moving joints from the root to the tool: `q1 … qn` in this order.
    pub joints: Vec<ChainJoint>,
    /// The tool frame in the last body's frame (fixed joints and the tool offset folded in).
    pub tool: Placement,
    /// The tool frame in the tool link's frame (the offset of [`super::ToolFrame`]).
    pub tool_offset: Placement,
    /// Gravity in the root frame (m/s²); `(0, 0, −9.81)` by default.
    pub gravity: Vector3<f64>,
    /// Joints off the chain to the tool, held at 0 and merged into the body they hang from.
    pub locked_joints: Vec<String>,
}

/// Scratch space for one evaluation: per-joint placements, twists, accelerations, forces and
/// world poses. Made once by [`RobotModel::workspace`]; no evaluation allocates.
#[derive(Clone, Debug)]
pub struct Workspace {
    /// Body `i` in body `i − 1` (root for `i = 0`) at the current `q`.
    pub(crate) local: Vec<Placement>,
    /// Body `i` in the root frame.
    pub(crate) world: Vec<Placement>,
    pub(crate) v: Vec<Motion>,
    pub(crate) a: Vec<Motion>,
    pub(crate) f: Vec<Force>,
    /// Forces of the mass and gravity passes of [`RobotModel::path_torque_terms`].
    pub(crate) fm: Vec<Force>,
    pub(crate) fg: Vec<Force>,
    /// Scratch of the mass matrix: n×n, and n-vectors (`zero` stays all zeros).
    pub(crate) mass: Vec<f64>,
    pub(crate) col: Vec<f64>,
    pub(crate) unit: Vec<f64>,
    pub(crate) zero: Vec<f64>,
    /// Scratch of the row producers: three n-vectors.
    pub(crate) rows: [Vec<f64>; 3],
}

impl RobotModel {
    /// Number of moving joints `n`.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Joint names in order (`q1 … qn`).
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// Total mass moved by the joints (kg).
    pub fn moving_mass(&self) -> f64 {
        self.joints.iter().map(|j| j.inertia.mass).sum()
    }

    /// A workspace sized for this model.
    pub fn workspace(&self) -> Workspace {
        let n = self.dof();
        Workspace {
            local: vec![Placement::identity(); n],
            world: vec![Placement::identity(); n],
            v: vec![Motion::default(); n],
            a: vec![Motion::default(); n],
            f: vec![Force::default(); n],
            fm: vec![Force::default(); n],
            fg: vec![Force::default(); n],
            mass: vec![0.0; n * n],
            col: vec![0.0; n],
            unit: vec![0.0; n],
            zero: vec![0.0; n],
            rows: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
        }
    }

    /// Sets the configuration `q` (rad or m, length n; missing joints read as 0): the
    /// placements every later call of RNEA or the kinematics on `ws` uses.
    pub fn set_configuration(&self, ws: &mut Workspace, q: &[f64]) {
        let mut parent = Placement::identity();
        for (i, j) in self.joints.iter().enumerate() {
            let local = j.origin.compose(&j.motion.placement(q.get(i).copied().unwrap_or(0.0)));
            parent = parent.compose(&local);
            ws.local[i] = local;
            ws.world[i] = parent;
        }
    }
}
