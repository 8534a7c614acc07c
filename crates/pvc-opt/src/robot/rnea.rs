//! Inverse dynamics by the recursive Newton–Euler algorithm (Featherstone 2008, table 5.1):
//! `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` in O(n), on the placements set by
//! [`RobotModel::set_configuration`]. Friction is not part of it (see [`super::torque`]).

use super::model::{RobotModel, Workspace};
use super::spatial::{Force, Motion};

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

    /// The torque-row coefficients along a path in one pass (see [`super::TorqueLimits`]):
    /// `m = M f'`, `c = M f'' + C(q, f') f'` and `g = g(q)` — the same numbers as three
    /// [`rnea`](Self::rnea) calls `(0, f')`, `(f', f'')` without gravity and `(0, 0)` with it,
    /// sharing the placements and skipping the velocity terms of the two at rest.
    pub fn path_torque_terms(
        &self,
        ws: &mut Workspace,
        fp: &[f64],
        fpp: &[f64],
        m: &mut [f64],
        c: &mut [f64],
        g: &mut [f64],
    ) {
        let zero = Motion::default();
        let (mut v_prev, mut am_prev, mut ac_prev) = (zero, zero, zero);
        let mut ag_prev = Motion { w: Default::default(), v: -self.gravity };
        for (i, j) in self.joints.iter().enumerate() {
            let x = &ws.local[i];
            let s = j.motion.subspace();
            let vj = s.scaled(fp[i]);
            let v = x.motion_to_child(&v_prev).add_scaled(&vj, 1.0);
            let ac = x.motion_to_child(&ac_prev).add_scaled(&s, fpp[i]).add_scaled(&v.cross_motion(&vj), 1.0);
            let am = x.motion_to_child(&am_prev).add_scaled(&s, fp[i]);
            let ag = x.motion_to_child(&ag_prev);
            let inertia = &j.inertia;
            ws.f[i] = inertia.times(&ac).add(&v.cross_force(&inertia.times(&v)));
            ws.fm[i] = inertia.times(&am);
            ws.fg[i] = inertia.times(&ag);
            (v_prev, am_prev, ac_prev, ag_prev) = (v, am, ac, ag);
        }
        for i in (0..self.joints.len()).rev() {
            let s = self.joints[i].motion.subspace();
            let (fc, fm, fg) = (ws.f[i], ws.fm[i], ws.fg[i]);
            (c[i], m[i], g[i]) = (s.dot(&fc), s.dot(&fm), s.dot(&fg));
            if i > 0 {
                let x = &ws.local[i];
                let up = |f: &Force| x.force_to_parent(f);
                ws.f[i - 1] = ws.f[i - 1].add(&up(&fc));
                ws.fm[i - 1] = ws.fm[i - 1].add(&up(&fm));
                ws.fg[i - 1] = ws.fg[i - 1].add(&up(&fg));
            }
        }
    }
}
