//! The URDF robot's loop parts against independent formulas: the computed-torque controller's
//! β-form (two RNEA passes) gives the input of the direct law `M(q)(q̈_ref + K_V ė + K_P e) +
//! C q̇ + g` with `M` built column by column; a payload adds its mass at the tool frame and its
//! weight's torque `m g × r` about the first joint's vertical axis is zero, about the others not.

#[path = "urdf_problem/mod.rs"]
#[allow(dead_code)] // shared with simulate_models.rs and the example; this file needs only the model
mod urdf_problem;

use pvc_core::controller::{Controller, PathPoint};
use pvc_core::controller_computed_torque::TrackingGains;
use pvc_spec::simulate_robot::{RobotController, RobotErrors};

#[test]
fn the_beta_form_is_the_computed_torque_law_for_any_path_acceleration() {
    let model = urdf_problem::irb140();
    let gains = TrackingGains::critically_damped(6, 20.0).unwrap();
    let mut c = RobotController::new((*model).clone(), gains);
    let q = [0.3, -0.2, 0.5, 0.1, 0.7, -0.4];
    let qd = [0.2, -0.5, 0.4, 1.0, -0.3, 0.6];
    let mut r = PathPoint::zero(6);
    r.sigma = 0.4;
    r.sigma_dot = 0.8;
    r.f[..6].copy_from_slice(&[0.31, -0.18, 0.52, 0.08, 0.69, -0.41]);
    r.df[..6].copy_from_slice(&[0.5, -0.2, 0.3, 0.9, -0.4, 0.1]);
    r.ddf[..6].copy_from_slice(&[-0.3, 0.6, 0.2, -0.1, 0.5, 0.8]);
    let (mut b1, mut b2) = ([0.0; 6], [0.0; 6]);
    c.beta(&r, &q, &qd, &mut b1, &mut b2);
    let mut ws = model.workspace();
    model.set_configuration(&mut ws, &q);
    let mut mass = [0.0; 36];
    model.mass_matrix(&mut ws, &mut mass);
    let mut bias = [0.0; 6];
    model.rnea(&mut ws, &qd, &[0.0; 6], true, &mut bias); // C q̇ + g
    for sigma_ddot in [-3.0, 0.0, 2.5] {
        let acc: Vec<f64> = (0..6).map(|j| r.qdd_ref(j, sigma_ddot) + gains.feedback(&r, j, q[j], qd[j])).collect();
        for i in 0..6 {
            let direct = bias[i] + (0..6).map(|k| mass[i * 6 + k] * acc[k]).sum::<f64>();
            let beta = b1[i] * sigma_ddot + b2[i];
            assert!((beta - direct).abs() < 1e-9 * (1.0 + direct.abs()), "q{}: {beta} vs {direct}", i + 1);
        }
    }
}

#[test]
fn a_payload_adds_its_mass_at_the_tool_frame() {
    let planned = urdf_problem::irb140();
    let real = RobotErrors { payload_mass: 1.5, ..RobotErrors::default() }.apply(&planned);
    assert!((real.moving_mass() - planned.moving_mass() - 1.5).abs() < 1e-12);
    let q = [0.3, -0.2, 0.5, 0.1, 0.7, -0.4];
    let gravity = |m: &pvc_opt::robot::RobotModel| {
        let mut ws = m.workspace();
        m.set_configuration(&mut ws, &q);
        let mut g = [0.0; 6];
        m.rnea(&mut ws, &[0.0; 6], &[0.0; 6], true, &mut g);
        (g, m.tool_position(&ws))
    };
    let ((g0, p0), (g1, p1)) = (gravity(&planned), gravity(&real));
    assert_eq!(p0, p1, "the tool frame does not move");
    // q1 turns about the vertical: a weight has no torque about it
    assert!((g1[0] - g0[0]).abs() < 1e-9, "q1: {}", g1[0] - g0[0]);
    // q2 (horizontal axis through the shoulder): torque of 1.5 kg at the tool, |m g × r| bounded by m g |r|
    let shoulder_reach = (p0.x * p0.x + p0.y * p0.y).sqrt();
    let dg2 = (g1[1] - g0[1]).abs();
    assert!(dg2 > 0.1 && dg2 <= 1.5 * 9.81 * (shoulder_reach + 0.07) + 1e-9, "q2: {dg2} N·m");
}
