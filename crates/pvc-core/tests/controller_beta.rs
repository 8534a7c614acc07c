//! The thesis controller's β-form (eq. 4.9–4.10, derived cleanly in `controller.rs`) is the
//! same controller as eq. 4.6 + 4.7 computed directly: `β1 σ̈ + β2 = τ` for any `σ̈`.

// Joint-indexed loops over parallel arrays read like the equations.
#![allow(clippy::needless_range_loop)]

use pvc_core::controller::{Controller, PathPoint, PidGains, ThesisController};
use pvc_core::rng::Rng;

const K: [f64; 6] = [1.031, 1.077, 1.061, 1.051, 1.062, 1.062];
const T: [f64; 6] = [0.01907, 0.02043, 0.01913, 0.01716, 0.01791, 0.01745];

fn thesis_gains() -> [PidGains; 6] {
    let g = |kv| PidGains { kp: 20.0, ki: 1.0, kv };
    [g(0.5), g(0.5), g(0.5), g(0.3), g(0.3), g(0.3)]
}

fn random_point(rng: &mut Rng) -> PathPoint {
    let mut r = PathPoint::zero(6);
    r.sigma = rng.uniform();
    r.sigma_dot = 2.0 * rng.uniform();
    for j in 0..6 {
        r.f[j] = 3.0 * rng.normal();
        r.df[j] = 3.0 * rng.normal();
        r.ddf[j] = 30.0 * rng.normal();
    }
    r
}

fn assert_close(a: f64, b: f64, what: &str) {
    let tol = 1e-12 * (1.0 + a.abs().max(b.abs()));
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b}");
}

#[test]
fn beta_form_reproduces_the_direct_controller_output_for_any_sigma_ddot() {
    let mut c = ThesisController::new(&K, &T, &thesis_gains()).unwrap();
    let mut rng = Rng::seed(42);
    for case in 0..200 {
        let r = random_point(&mut rng);
        let q: Vec<f64> = (0..6).map(|j| r.f[j] + 0.01 * rng.normal()).collect();
        let qd: Vec<f64> = (0..6).map(|j| r.df[j] * r.sigma_dot + 0.1 * rng.normal()).collect();
        let (mut b1, mut b2) = ([0.0; 6], [0.0; 6]);
        c.beta(&r, &q, &qd, &mut b1, &mut b2);
        for &sdd in &[0.0, 1.0, -3.7, 50.0 * rng.normal(), 1e3] {
            let (mut tau, mut direct) = ([0.0; 6], [0.0; 6]);
            c.input(sdd, &b1, &b2, &mut tau);
            c.direct_input(&r, sdd, &q, &qd, &mut direct);
            for j in 0..6 {
                assert_close(tau[j], direct[j], &format!("case {case}, joint {j}, σ̈ = {sdd}"));
            }
        }
        // the integrator moves between cases, so the K^I term is exercised too
        c.update(&r, &q, &qd, 0.004);
    }
    assert!(c.integral().iter().all(|z| *z != 0.0));
}

#[test]
fn beta1_is_the_inverse_model_times_the_path_tangent() {
    let mut c = ThesisController::new(&K, &T, &thesis_gains()).unwrap();
    let mut r = PathPoint::zero(6);
    r.df[..6].copy_from_slice(&[1.0, -2.0, 0.5, 0.0, 3.0, -1.0]);
    let (mut b1, mut b2) = ([0.0; 6], [0.0; 6]);
    c.beta(&r, &[0.0; 6], &[0.0; 6], &mut b1, &mut b2);
    for j in 0..6 {
        assert_close(b1[j], T[j] * r.df[j] / K[j], "β1 = K⁻¹ T f'");
        // at rest on the reference with an empty integrator: no input beyond β1 σ̈
        assert_eq!(b2[j], 0.0);
    }
}

#[test]
fn nominal_feed_forward_alone_drives_the_model_along_the_reference() {
    // T q̈ + q̇ = K τ must hold for τ of the controller when q = q_ref, q̇ = q̇_ref (no feedback).
    let mut c = ThesisController::new(&K, &T, &thesis_gains()).unwrap();
    let mut rng = Rng::seed(3);
    let r = random_point(&mut rng);
    let q: Vec<f64> = (0..6).map(|j| r.q_ref(j)).collect();
    let qd: Vec<f64> = (0..6).map(|j| r.qd_ref(j)).collect();
    let (mut b1, mut b2, mut tau) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    c.beta(&r, &q, &qd, &mut b1, &mut b2);
    let sdd = 0.7;
    c.input(sdd, &b1, &b2, &mut tau);
    for j in 0..6 {
        assert_close(T[j] * r.qdd_ref(j, sdd) + r.qd_ref(j), K[j] * tau[j], "model identity");
    }
}

#[test]
fn integrator_updates_once_per_period_with_the_position_error() {
    let mut c = ThesisController::new(&K, &T, &thesis_gains()).unwrap();
    let mut r = PathPoint::zero(6);
    r.f[..6].copy_from_slice(&[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
    let q = [0.0; 6];
    c.update(&r, &q, &q, 0.004);
    c.update(&r, &q, &q, 0.004);
    for j in 0..6 {
        assert_close(c.integral()[j], 2.0 * 0.004 * r.f[j], "z = Σ h e");
    }
    // a NaN measurement leaves the integrator as it was
    let mut bad = q;
    bad[2] = f64::NAN;
    c.update(&r, &bad, &q, 0.004);
    assert_close(c.integral()[2], 2.0 * 0.004 * 0.3, "held on NaN");
    c.reset();
    assert!(c.integral().iter().all(|z| *z == 0.0));
}

#[test]
fn invalid_models_and_gains_are_rejected_with_the_joint() {
    use pvc_core::controller::ControllerError;
    let mut k = K;
    k[4] = 0.0;
    assert_eq!(ThesisController::new(&k, &T, &thesis_gains()).unwrap_err(), ControllerError::Model { joint: 4 });
    let mut g = thesis_gains();
    g[1].kv = f64::NAN;
    assert_eq!(ThesisController::new(&K, &T, &g).unwrap_err(), ControllerError::Gain { joint: 1 });
    assert!(matches!(ThesisController::new(&K, &T[..5], &g), Err(ControllerError::Dimension { .. })));
}
