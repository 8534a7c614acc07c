//! Inverse dynamics by the recursive Newton–Euler algorithm (Featherstone 2008, table 5.1):
//! `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` in O(n), on the placements set by
//! [`RobotModel::set_configuration`]. Friction is not part of it (see [`super::torque`]).

use super::model::{RobotModel, Workspace};
use super::spatial::Motion;

impl RobotModel {
    /// Writes `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` (N·m or N) into `tau`, with `q` set by the last
    /// [`set_configuration`](Self::set_configuration) on `ws`, `qd` (rad/s), `qdd` (rad/s²),
    /// gravity included when `with_gravity`. All slices have length n.
    pub fn rnea(&self, ws: &mut Workspace, qd: &[f64], qdd: &[f64], with_gravity: bool, tau: &mut [f64]) {
        // gravity as an upward acceleration of the root (Featherstone §5.3)
        let base = Motion { w: Default::default(), v: if with_gravity { -self.gravity } else { Default::default() } };
        let (mut v_prev, mut a_prev) = (Motion::default(), base);
        for (i, j) in self.joints.iter().enumerate() {
            let x = &ws.local[i];
            let s = j.motion.subspace();
            let vj = Motion::default().add_scaled(&s, qd[i]);
            let v = x.motion_to_child(&v_prev).add_scaled(&s, qd[i]);
            let a = x.motion_to_child(&a_prev).add_scaled(&s, qdd[i]).add_scaled(&v.cross_motion(&vj), 1.0);
            let h = j.inertia.times(&v);
            ws.f[i] = j.inertia.times(&a).add(&v.cross_force(&h));
            ws.v[i] = v;
            ws.a[i] = a;
            (v_prev, a_prev) = (v, a);
        }
        for i in (0..self.joints.len()).rev() {
            tau[i] = self.joints[i].motion.subspace().dot(&ws.f[i]);
            if i > 0 {
                let up = ws.local[i].force_to_parent(&ws.f[i]);
                ws.f[i - 1] = ws.f[i - 1].add(&up);
            }
        }
    }
}
