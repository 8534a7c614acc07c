//! Forward kinematics of the tool frame, its Jacobian and the velocity-product term `J̇ q̇`,
//! all in the root frame (Pinocchio's `LOCAL_WORLD_ALIGNED`: the linear part is the velocity
//! of the tool point, both parts in root axes), on the placements set by
//! [`RobotModel::set_configuration`].

use nalgebra::{Matrix3, Vector3};

use super::model::{JointMotion, RobotModel, Workspace};
use super::spatial::{Motion, Placement};

impl RobotModel {
    /// The tool pose in the root frame (rotation, position in m).
    pub fn tool_pose(&self, ws: &Workspace) -> Placement {
        match ws.world.last() {
            Some(last) => last.compose(&self.tool),
            None => self.tool,
        }
    }

    /// The tool position in the root frame (m).
    pub fn tool_position(&self, ws: &Workspace) -> Vector3<f64> {
        self.tool_pose(ws).p
    }

    /// Writes the 6×n tool Jacobian into `jac` (row-major: rows 0–2 linear velocity of the
    /// tool point in m/s per unit joint speed, rows 3–5 angular velocity in rad/s, root axes).
    pub fn tool_jacobian(&self, ws: &Workspace, jac: &mut [f64]) {
        let n = self.dof();
        let p = self.tool_position(ws);
        for (i, j) in self.joints.iter().enumerate() {
            let frame = &ws.world[i];
            let (lin, ang) = match j.motion {
                JointMotion::Revolute(u) => {
                    let z = frame.r * u.into_inner();
                    (z.cross(&(p - frame.p)), z)
                }
                JointMotion::Prismatic(u) => (frame.r * u.into_inner(), Vector3::zeros()),
            };
            for r in 0..3 {
                jac[r * n + i] = lin[r];
                jac[(r + 3) * n + i] = ang[r];
            }
        }
    }

    /// The linear part of the tool Jacobian times `dq`: the tool point's velocity (m/s) for
    /// joint speeds `dq`.
    pub fn tool_velocity(&self, ws: &Workspace, dq: &[f64]) -> Vector3<f64> {
        let p = self.tool_position(ws);
        let mut v = Vector3::zeros();
        for (i, j) in self.joints.iter().enumerate() {
            let frame = &ws.world[i];
            v += dq[i]
                * match j.motion {
                    JointMotion::Revolute(u) => (frame.r * u.into_inner()).cross(&(p - frame.p)),
                    JointMotion::Prismatic(u) => frame.r * u.into_inner(),
                };
        }
        v
    }

    /// The tool's classical acceleration at joint speeds `dq` and zero joint acceleration,
    /// `(J̇ q̇)` — linear part (m/s²) and angular part (rad/s²), root axes. The tool point's
    /// acceleration is then `J_v q̈ + J̇_v q̇`. Uses (and overwrites) the twists of `ws`.
    pub fn tool_bias_acceleration(&self, ws: &mut Workspace, dq: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
        let (mut v_prev, mut a_prev) = (Motion::default(), Motion::default());
        for (i, j) in self.joints.iter().enumerate() {
            let x = &ws.local[i];
            let vj = Motion::default().add_scaled(&j.motion.subspace(), dq[i]);
            let v = x.motion_to_child(&v_prev).add_scaled(&vj, 1.0);
            let a = x.motion_to_child(&a_prev).add_scaled(&v.cross_motion(&vj), 1.0);
            ws.v[i] = v;
            ws.a[i] = a;
            (v_prev, a_prev) = (v, a);
        }
        let (v, a) = (self.tool.motion_to_child(&v_prev), self.tool.motion_to_child(&a_prev));
        let r: Matrix3<f64> = self.tool_pose(ws).r;
        // spatial → classical: the tool point's acceleration adds ω × v
        (r * (a.v + v.w.cross(&v.v)), r * a.w)
    }
}
