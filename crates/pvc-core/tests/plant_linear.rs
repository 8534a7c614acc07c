//! The discrete linear plant `x_{k+1} = Φ x_k + Γ τ_k` with the closed-form ZOH of one joint
//! `m q̈ + d q̇ = τ` (the full-matrix exponential is checked in `pvc-opt`'s
//! `tests/sim_models_linear.rs`), its saturation and its refusal of another period.

use pvc_core::plant::{Plant, PlantError};
use pvc_core::plant_linear::LinearPlant;

/// Closed-form `Φ`, `Γ` of `m q̈ + d q̇ = τ` over `h` (λ = d/m, E = e^{−λh}).
fn one_joint(m: f64, d: f64, h: f64) -> ([f64; 4], [f64; 2]) {
    let lambda = d / m;
    let e = (-lambda * h).exp();
    let phi = [1.0, (1.0 - e) / lambda, 0.0, e];
    let gamma = [(h - (1.0 - e) / lambda) / d, (1.0 - e) / d];
    (phi, gamma)
}

#[test]
fn one_joint_follows_the_exact_step_response() {
    // under constant τ from rest: q̇(t) = τ/d (1 − e^{−λt}), q(t) = τ/d (t − (1 − e^{−λt})/λ)
    let (m, d, h, tau) = (2.0, 3.0, 0.004, 1.5);
    let (phi, gamma) = one_joint(m, d, h);
    let mut p = LinearPlant::new(&phi, &gamma, h, &[0.1], &[0.0]).unwrap();
    for _ in 0..250 {
        p.step(&[tau], h);
    }
    let (t, lambda) = (250.0 * h, d / m);
    let (mut q, mut qd) = ([0.0], [0.0]);
    p.state(&mut q, &mut qd);
    let decay = (-lambda * t).exp();
    assert!((qd[0] - tau / d * (1.0 - decay)).abs() < 1e-12, "q̇ {}", qd[0]);
    assert!((q[0] - 0.1 - tau / d * (t - (1.0 - decay) / lambda)).abs() < 1e-12, "q {}", q[0]);
}

#[test]
fn another_period_is_refused_and_counted_and_inputs_saturate() {
    let (phi, gamma) = one_joint(1.0, 1.0, 0.01);
    let mut p =
        LinearPlant::new(&phi, &gamma, 0.01, &[0.0], &[0.0]).unwrap().with_input_limits(&[-1.0], &[1.0]).unwrap();
    p.step(&[1.0], 0.02);
    assert_eq!(p.refused_steps(), 1);
    let (mut q, mut qd) = ([0.0], [0.0]);
    p.state(&mut q, &mut qd);
    assert_eq!((q[0], qd[0]), (0.0, 0.0));
    // τ = 100 is applied as 1: the same state as τ = 1
    let mut twin = p.clone();
    p.step(&[100.0], 0.01);
    twin.step(&[1.0], 0.01);
    let (mut q2, mut qd2) = ([0.0], [0.0]);
    p.state(&mut q, &mut qd);
    twin.state(&mut q2, &mut qd2);
    assert_eq!((q, qd), (q2, qd2));
    assert!(qd[0] > 0.0);
}

#[test]
fn bad_tables_are_refused_with_the_entry() {
    let (phi, gamma) = one_joint(1.0, 1.0, 0.01);
    let mut bad = phi;
    bad[3] = f64::NAN;
    assert_eq!(
        LinearPlant::new(&bad, &gamma, 0.01, &[0.0], &[0.0]).unwrap_err(),
        PlantError::Matrix { row: 1, col: 1 }
    );
    assert!(matches!(LinearPlant::new(&phi[..3], &gamma, 0.01, &[0.0], &[0.0]), Err(PlantError::Dimension { .. })));
    assert_eq!(LinearPlant::new(&phi, &gamma, 0.0, &[0.0], &[0.0]).unwrap_err(), PlantError::Period);
}
