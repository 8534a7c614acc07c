//! The linear computed-torque controller: its β-form `τ = β1 σ̈ + β2` equals the control law
//! `τ = M (q̈_ref + K_V ė + K_P e) + D q̇` computed directly, at random states, for full
//! matrices and for the double integrator's PD + feed-forward.

use pvc_core::controller::{Controller, PathPoint};
use pvc_core::controller_computed_torque::{LinearComputedTorque, TrackingGains};
use pvc_core::rng::Rng;

fn random_point(rng: &mut Rng, n: usize) -> (PathPoint, Vec<f64>, Vec<f64>) {
    let mut r = PathPoint::zero(n);
    let mut u = || 2.0 * rng.uniform() - 1.0;
    r.sigma = u().abs();
    r.sigma_dot = u().abs();
    for j in 0..n {
        (r.f[j], r.df[j], r.ddf[j]) = (u(), u(), u());
    }
    let q = (0..n).map(|_| u()).collect();
    let qd = (0..n).map(|_| u()).collect();
    (r, q, qd)
}

#[test]
fn beta_form_equals_the_control_law_for_full_matrices() {
    let mass = [2.0, 0.3, -0.1, 0.3, 1.5, 0.2, -0.1, 0.2, 1.0];
    let damping = [0.5, -0.2, 0.0, 0.1, 0.4, 0.05, 0.0, 0.3, 0.2];
    let gains = TrackingGains::new(&[100.0, 200.0, 300.0], &[20.0, 25.0, 30.0]).unwrap();
    let mut c = LinearComputedTorque::new(&mass, &damping, gains).unwrap();
    let mut rng = Rng::seed(3);
    for _ in 0..200 {
        let (r, q, qd) = random_point(&mut rng, 3);
        let sdd = 4.0 * rng.uniform() - 2.0;
        let (mut b1, mut b2, mut tau, mut direct) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
        c.beta(&r, &q, &qd, &mut b1, &mut b2);
        c.input(sdd, &b1, &b2, &mut tau);
        c.direct_input(&r, sdd, &q, &qd, &mut direct);
        for i in 0..3 {
            assert!((tau[i] - direct[i]).abs() < 1e-12, "row {i}: β-form {} vs direct {}", tau[i], direct[i]);
        }
    }
}

#[test]
fn double_integrator_controller_is_pd_plus_feed_forward() {
    // u = f' σ̈ + f'' σ̇² + K_V (f' σ̇ − q̇) + K_P (f − q), by hand
    let gains = TrackingGains::critically_damped(1, 10.0).unwrap();
    let mut c = LinearComputedTorque::double_integrator(gains);
    let mut r = PathPoint::zero(1);
    (r.sigma_dot, r.f[0], r.df[0], r.ddf[0]) = (0.5, 1.0, 2.0, -4.0);
    let (mut b1, mut b2, mut u) = ([0.0], [0.0], [0.0]);
    c.beta(&r, &[0.9], &[0.8], &mut b1, &mut b2);
    c.input(3.0, &b1, &b2, &mut u);
    let expected = 2.0 * 3.0 + -4.0 * 0.25 + 20.0 * (2.0 * 0.5 - 0.8) + 100.0 * (1.0 - 0.9);
    assert_eq!(b1[0], 2.0);
    assert!((u[0] - expected).abs() < 1e-12, "u = {} vs {expected}", u[0]);
}

#[test]
fn bad_models_and_gains_are_refused() {
    use pvc_core::controller::ControllerError;
    assert!(matches!(TrackingGains::new(&[1.0, 2.0], &[1.0]), Err(ControllerError::Dimension { .. })));
    assert_eq!(TrackingGains::new(&[1.0, f64::NAN], &[1.0; 2]).unwrap_err(), ControllerError::Gain { joint: 1 });
    assert!(TrackingGains::critically_damped(2, 0.0).is_err());
    let g = TrackingGains::critically_damped(2, 10.0).unwrap();
    assert!(matches!(LinearComputedTorque::new(&[1.0; 3], &[0.0; 4], g), Err(ControllerError::Dimension { .. })));
    let bad = [1.0, 0.0, f64::INFINITY, 1.0];
    assert_eq!(LinearComputedTorque::new(&bad, &[0.0; 4], g).unwrap_err(), ControllerError::Model { joint: 1 });
}
