//! Inverse kinematics of the tool frame by damped least squares (Wampler 1986; Buss 2004
//! §5): to turn Cartesian waypoints (a weld seam) into joint waypoints for a path. Offline,
//! local (it converges to the solution near the start configuration), not real-time.

use nalgebra::{DMatrix, DVector, Rotation3, Vector3};

use super::model::RobotModel;
use super::spatial::Placement;

/// Iterations at most of [`RobotModel::inverse_kinematics`].
pub const IK_MAX_ITERATIONS: usize = 200;

/// Damping `λ` of the least-squares step (m or rad).
const DAMPING: f64 = 1e-3;

/// The pose was not reached within [`IK_MAX_ITERATIONS`].
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("inverse kinematics did not converge: {position:e} m and {angle:e} rad from the target")]
pub struct IkError {
    /// Remaining position error (m).
    pub position: f64,
    /// Remaining orientation error (rad).
    pub angle: f64,
}

impl RobotModel {
    /// Joint values that put the tool frame at `target` (root frame), starting from `q`
    /// (overwritten with the answer): position within `tol` m and orientation within `tol` rad.
    pub fn inverse_kinematics(&self, target: &Placement, q: &mut [f64], tol: f64) -> Result<(), IkError> {
        let n = self.dof();
        let mut ws = self.workspace();
        let mut jac = vec![0.0; 6 * n];
        for _ in 0..IK_MAX_ITERATIONS {
            self.set_configuration(&mut ws, q);
            let pose = self.tool_pose(&ws);
            let dp: Vector3<f64> = target.p - pose.p;
            let dr = Rotation3::from_matrix_unchecked(target.r * pose.r.transpose()).scaled_axis();
            if dp.norm() <= tol && dr.norm() <= tol {
                return Ok(());
            }
            self.tool_jacobian(&ws, &mut jac);
            let j = DMatrix::from_row_slice(6, n, &jac);
            let e = DVector::from_iterator(6, dp.iter().chain(dr.iter()).copied());
            let jjt = &j * j.transpose() + DMatrix::identity(6, 6) * (DAMPING * DAMPING);
            let Some(y) = jjt.cholesky().map(|c| c.solve(&e)) else { break };
            let step = j.transpose() * y;
            q.iter_mut().zip(step.iter()).for_each(|(qi, d)| *qi += d);
        }
        self.set_configuration(&mut ws, q);
        let pose = self.tool_pose(&ws);
        let angle = Rotation3::from_matrix_unchecked(target.r * pose.r.transpose()).angle();
        Err(IkError { position: (target.p - pose.p).norm(), angle })
    }
}

/// Most waypoints of [`RobotModel::tool_line_path`].
pub const MAX_LINE_WAYPOINTS: usize = 10_000;

impl RobotModel {
    /// A joint path whose tool point runs along the straight line from its position at
    /// `q_start` to `end` (m, root frame) at the orientation of `q_start`: inverse kinematics
    /// (to 1e-10) at `waypoints` equally spaced points (2 ≤ waypoints ≤ [`MAX_LINE_WAYPOINTS`]),
    /// each started from the previous answer, then the joint-space C2 spline through them
    /// (chord length, not-a-knot; between waypoints the tool leaves the line by the spline's
    /// interpolation error, O(h⁴)).
    pub fn tool_line_path(
        &self,
        q_start: &[f64],
        end: [f64; 3],
        waypoints: usize,
    ) -> Result<crate::path::CubicSpline, super::RobotError> {
        use super::RobotError;
        if !(2..=MAX_LINE_WAYPOINTS).contains(&waypoints) || q_start.len() != self.dof() {
            let reason = format!(
                "{waypoints} waypoints (2 to {MAX_LINE_WAYPOINTS}), {} joint values for {} joints",
                q_start.len(),
                self.dof()
            );
            return Err(RobotError::BadLimit { what: "tool line path", reason });
        }
        let mut ws = self.workspace();
        self.set_configuration(&mut ws, q_start);
        let start = self.tool_pose(&ws);
        let end = Vector3::from(end);
        let mut q = q_start.to_vec();
        let mut all = Vec::with_capacity(waypoints * q.len());
        for k in 0..waypoints {
            let t = k as f64 / (waypoints - 1) as f64;
            let target = Placement { r: start.r, p: start.p + (end - start.p) * t };
            self.inverse_kinematics(&target, &mut q, 1e-10).map_err(|e| RobotError::BadLimit {
                what: "tool line path",
                reason: format!("waypoint {k} at {:?} m: {e}", target.p.as_slice()),
            })?;
            all.extend_from_slice(&q);
        }
        crate::path::CubicSpline::through_waypoints(&all, self.dof(), &Default::default())
            .map_err(|e| RobotError::BadLimit { what: "tool line path", reason: e.to_string() })
    }
}
