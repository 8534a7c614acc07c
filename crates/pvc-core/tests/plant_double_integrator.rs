//! The double-integrator plant `q̈ = g u` against the convolution form of its exact solution
//! under a piecewise-constant input, plus saturation, model-error factors, noise and hostile
//! inputs.

use pvc_core::plant::{Plant, PlantError};
use pvc_core::plant_double_integrator::DoubleIntegratorPlant;

fn state(p: &DoubleIntegratorPlant) -> ([f64; 2], [f64; 2]) {
    let (mut q, mut qd) = ([0.0; 2], [0.0; 2]);
    p.state(&mut q, &mut qd);
    (q, qd)
}

#[test]
fn piecewise_constant_inputs_give_the_convolution_of_the_exact_solution() {
    // q(T) = q0 + q̇0 T + Σ_k u_k h (T − t_k − h/2),  q̇(T) = q̇0 + Σ_k u_k h
    let (q0, qd0, h, steps) = ([0.3, -1.0], [0.5, 0.0], 0.004, 500);
    let mut p = DoubleIntegratorPlant::new(&q0, &qd0).unwrap();
    let u = |k: usize, j: usize| 2.0 * ((k as f64) * 0.03 + j as f64).sin();
    for k in 0..steps {
        p.step(&[u(k, 0), u(k, 1)], h);
    }
    let t_end = steps as f64 * h;
    let (q, qd) = state(&p);
    for j in 0..2 {
        let tail: f64 = (0..steps).map(|k| u(k, j) * h * (t_end - k as f64 * h - 0.5 * h)).sum();
        let speed: f64 = (0..steps).map(|k| u(k, j) * h).sum();
        assert!((q[j] - (q0[j] + qd0[j] * t_end + tail)).abs() < 1e-12, "joint {j}: q {}", q[j]);
        assert!((qd[j] - (qd0[j] + speed)).abs() < 1e-12, "joint {j}: q̇ {}", qd[j]);
    }
}

#[test]
fn inputs_are_saturated_at_the_acceleration_limits_and_scaled_by_the_model_error() {
    let p = DoubleIntegratorPlant::new(&[0.0; 2], &[0.0; 2]).unwrap();
    let mut p = p.with_input_limits(&[-1.0, -2.0], &[1.0, 2.0]).unwrap().with_gain_factors(&[1.0, 0.5]).unwrap();
    p.step(&[10.0, -10.0], 1.0);
    // joint 1: u = 1 → q = 0.5, q̇ = 1; joint 2: u = −2 at half gain → q̈ = −1
    assert_eq!(state(&p), ([0.5, -0.5], [1.0, -1.0]));
    // NaN is applied as no input, an infinite one at the limit: joint 2 gets q̈ = 2·0.5 = 1,
    // q = −0.5 − 1 + 0.5 = −1, q̇ = −1 + 1 = 0
    p.step(&[f64::NAN, f64::INFINITY], 1.0);
    assert_eq!(state(&p), ([1.5, -1.0], [1.0, 0.0]));
}

#[test]
fn a_bad_period_or_an_unbounded_infinite_input_leaves_the_state_unchanged() {
    let mut p = DoubleIntegratorPlant::new(&[1.0], &[2.0]).unwrap();
    for h in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        p.step(&[1.0], h);
    }
    p.step(&[f64::INFINITY], 0.1);
    let (mut q, mut qd) = ([0.0], [0.0]);
    p.state(&mut q, &mut qd);
    assert_eq!((q, qd), ([1.0], [2.0]));
}

#[test]
fn noise_is_seeded_and_only_in_the_measurement() {
    let noisy = |seed| DoubleIntegratorPlant::new(&[0.0], &[0.0]).unwrap().with_noise(&[1e-3], &[1e-2], seed).unwrap();
    let (mut a, mut b, mut c) = (noisy(1), noisy(1), noisy(2));
    let read = |p: &mut DoubleIntegratorPlant| {
        let (mut q, mut qd) = ([0.0], [0.0]);
        p.measure(&mut q, &mut qd);
        (q[0], qd[0])
    };
    let (ra, rb, rc) = (read(&mut a), read(&mut b), read(&mut c));
    assert_eq!(ra, rb);
    assert_ne!(ra, rc);
    assert!(ra.0 != 0.0 && ra.1 != 0.0);
    let (mut q, mut qd) = ([9.0], [9.0]);
    a.state(&mut q, &mut qd);
    assert_eq!((q[0], qd[0]), (0.0, 0.0));
}

#[test]
fn bad_parameters_are_refused_with_the_joint() {
    assert_eq!(DoubleIntegratorPlant::new(&[0.0, f64::NAN], &[0.0; 2]).unwrap_err(), PlantError::Value { joint: 1 });
    assert!(matches!(DoubleIntegratorPlant::new(&[0.0; 2], &[0.0]), Err(PlantError::Dimension { .. })));
    assert!(matches!(DoubleIntegratorPlant::new(&[], &[]), Err(PlantError::Dimension { .. })));
    let p = DoubleIntegratorPlant::new(&[0.0; 2], &[0.0; 2]).unwrap();
    assert_eq!(p.clone().with_gain_factors(&[1.0, 0.0]).unwrap_err(), PlantError::Gain { joint: 1 });
    assert_eq!(
        p.clone().with_input_limits(&[1.0, 0.0], &[0.0, 1.0]).unwrap_err(),
        PlantError::InputLimits { joint: 0 }
    );
    assert_eq!(p.with_noise(&[0.0, -1.0], &[0.0; 2], 0).unwrap_err(), PlantError::Value { joint: 1 });
}
