//! The exactly discretised joint model `K/((T s + 1) s)` (zero-order hold) against an
//! independent fine RK4 integration of `T q̈ + q̇ = K u`, plus saturation, model-error factors
//! and seeded noise.

// Joint-indexed loops over parallel arrays read like the equations.
#![allow(clippy::needless_range_loop)]

use pvc_core::plant::{JointPlant, Plant, PlantError};

const K: [f64; 6] = [1.031, 1.077, 1.061, 1.051, 1.062, 1.062];
const T: [f64; 6] = [0.01907, 0.02043, 0.01913, 0.01716, 0.01791, 0.01745];

/// RK4 of `q̇ = w`, `ẇ = (K u − w)/T` over `h` with `n` substeps.
fn rk4(k: f64, t: f64, u: f64, mut q: f64, mut w: f64, h: f64, n: usize) -> (f64, f64) {
    let f = |w: f64| (k * u - w) / t;
    let dt = h / n as f64;
    for _ in 0..n {
        let (k1q, k1w) = (w, f(w));
        let (k2q, k2w) = (w + 0.5 * dt * k1w, f(w + 0.5 * dt * k1w));
        let (k3q, k3w) = (w + 0.5 * dt * k2w, f(w + 0.5 * dt * k2w));
        let (k4q, k4w) = (w + dt * k3w, f(w + dt * k3w));
        q += dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
        w += dt / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
    }
    (q, w)
}

#[test]
fn zero_order_hold_step_matches_fine_rk4_of_the_ode() {
    let q0 = [0.1, -0.2, 0.3, 0.0, 1.0, -1.0];
    let mut plant = JointPlant::new(&K, &T, &q0).unwrap();
    let (mut q_ref, mut w_ref) = (q0, [0.0; 6]);
    let h = 0.004;
    for step in 0..300 {
        // piecewise-constant inputs that change sign: the ZOH holds each over one period
        let u: Vec<f64> = (0..6).map(|j| 0.2 * ((step as f64) * 0.05 + j as f64).sin()).collect();
        plant.step(&u, h);
        for j in 0..6 {
            (q_ref[j], w_ref[j]) = rk4(K[j], T[j], u[j], q_ref[j], w_ref[j], h, 400);
        }
        let (mut q, mut w) = ([0.0; 6], [0.0; 6]);
        plant.state(&mut q, &mut w);
        for j in 0..6 {
            assert!((q[j] - q_ref[j]).abs() < 1e-12, "step {step} joint {j}: q {} vs {}", q[j], q_ref[j]);
            assert!((w[j] - w_ref[j]).abs() < 1e-11, "step {step} joint {j}: q̇ {} vs {}", w[j], w_ref[j]);
        }
    }
}

#[test]
fn constant_input_settles_to_the_velocity_k_u_with_lag_t() {
    // Closed form of the step response: q(t) = K u (t − T (1 − e^{−t/T})).
    let mut plant = JointPlant::new(&K[..1], &T[..1], &[0.0]).unwrap();
    let (u, h) = (0.15, 0.004);
    for _ in 0..250 {
        plant.step(&[u], h);
    }
    let t = 250.0 * h;
    let (mut q, mut w) = ([0.0], [0.0]);
    plant.state(&mut q, &mut w);
    let expected = K[0] * u * (t - T[0] * (1.0 - (-t / T[0]).exp()));
    assert!((q[0] - expected).abs() < 1e-13, "{} vs {expected}", q[0]);
    assert!((w[0] - K[0] * u).abs() < 1e-15);
}

#[test]
fn step_size_can_change_between_steps() {
    // two steps of h/2 equal one step of h under the same held input (exactness of the ZOH)
    let (mut a, mut b) = (JointPlant::new(&K, &T, &[0.0; 6]).unwrap(), JointPlant::new(&K, &T, &[0.0; 6]).unwrap());
    let u = [0.1, -0.1, 0.2, -0.2, 0.3, -0.3];
    a.step(&u, 0.004);
    b.step(&u, 0.002);
    b.step(&u, 0.002);
    let (mut qa, mut wa, mut qb, mut wb) = ([0.0; 6], [0.0; 6], [0.0; 6], [0.0; 6]);
    a.state(&mut qa, &mut wa);
    b.state(&mut qb, &mut wb);
    for j in 0..6 {
        assert!((qa[j] - qb[j]).abs() < 1e-16 && (wa[j] - wb[j]).abs() < 1e-15, "joint {j}");
    }
}

#[test]
fn model_error_factor_scales_the_gain() {
    let factors = [0.8, 1.0, 1.0, 1.0, 1.0, 1.0];
    let mut nominal = JointPlant::new(&K, &T, &[0.0; 6]).unwrap();
    let mut slow = JointPlant::new(&K, &T, &[0.0; 6]).unwrap().with_gain_factors(&factors).unwrap();
    assert!((slow.gains()[0] - 0.8 * K[0]).abs() < 1e-15);
    let u = [0.1; 6];
    for _ in 0..10 {
        nominal.step(&u, 0.004);
        slow.step(&u, 0.004);
    }
    let (mut qn, mut qs, mut w) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    nominal.state(&mut qn, &mut w);
    slow.state(&mut qs, &mut w);
    // the response is linear in K: joint 1 moves 0.8 times as far, the others the same
    assert!((qs[0] - 0.8 * qn[0]).abs() < 1e-15);
    assert_eq!(&qs[1..], &qn[1..]);
}

#[test]
fn input_is_saturated_at_the_actuator_limits_and_nan_is_applied_as_zero() {
    let lim = [0.1745, 0.1745, 0.2265, 0.314, 0.314, 0.3925];
    let neg: Vec<f64> = lim.iter().map(|x| -x).collect();
    let mut sat = JointPlant::new(&K, &T, &[0.0; 6]).unwrap().with_input_limits(&neg, &lim).unwrap();
    let mut at_limit = JointPlant::new(&K, &T, &[0.0; 6]).unwrap();
    let big = [10.0, -10.0, f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 0.0];
    let clipped = [lim[0], -lim[1], lim[2], -lim[3], 0.0, 0.0];
    sat.step(&big, 0.004);
    at_limit.step(&clipped, 0.004);
    let (mut a, mut b, mut wa, mut wb) = ([0.0; 6], [0.0; 6], [0.0; 6], [0.0; 6]);
    sat.state(&mut a, &mut wa);
    at_limit.state(&mut b, &mut wb);
    assert_eq!(a, b);
    assert_eq!(wa, wb);
    assert!(a.iter().chain(wa.iter()).all(|x| x.is_finite()));
}

#[test]
fn seeded_noise_is_reproducible_and_has_the_requested_spread() {
    let make = |seed| {
        JointPlant::new(&K[..2], &T[..2], &[0.0, 0.0]).unwrap().with_noise(&[1e-3, 0.0], &[0.0, 2e-2], seed).unwrap()
    };
    let (mut a, mut b) = (make(9), make(9));
    let (mut sq_q, mut sq_qd) = (0.0, 0.0);
    let n = 20_000;
    for _ in 0..n {
        let (mut qa, mut wa, mut qb, mut wb) = ([0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2]);
        a.measure(&mut qa, &mut wa);
        b.measure(&mut qb, &mut wb);
        assert_eq!((qa, wa), (qb, wb));
        assert_eq!((qa[1], wa[0]), (0.0, 0.0));
        sq_q += qa[0] * qa[0];
        sq_qd += wa[1] * wa[1];
    }
    let (sd_q, sd_qd) = ((sq_q / n as f64).sqrt(), (sq_qd / n as f64).sqrt());
    assert!((sd_q / 1e-3 - 1.0).abs() < 0.03, "{sd_q}");
    assert!((sd_qd / 2e-2 - 1.0).abs() < 0.03, "{sd_qd}");
}

#[test]
fn invalid_parameters_name_the_joint() {
    let mut t = T;
    t[3] = 0.0;
    assert_eq!(JointPlant::new(&K, &t, &[0.0; 6]).unwrap_err(), PlantError::TimeConstant { joint: 3 });
    let p = JointPlant::new(&K, &T, &[0.0; 6]).unwrap();
    let err = p.with_input_limits(&[0.0; 6], &[1.0, 1.0, -1.0, 1.0, 1.0, 1.0]).unwrap_err();
    assert_eq!(err, PlantError::InputLimits { joint: 2 });
    assert!(matches!(JointPlant::new(&K, &T[..4], &[0.0; 6]), Err(PlantError::Dimension { .. })));
}
