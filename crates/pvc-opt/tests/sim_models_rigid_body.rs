//! The rigid-body plant (RK4 over `ViaMassMatrix` forward dynamics) and the computed-torque
//! controller on a planar two-link arm whose dynamics are written in closed form
//! (`sim_models_two_link`): forward dynamics against the closed-form 2×2 inverse, the plant
//! against an integration written here (closed-form dynamics, RK4 at 10 µs), RK4's error at
//! the default 1 ms sub-step and its fourth order, energy conservation of the unforced
//! arm, and the β-form of the controller against its control law.

mod sim_models_two_link;

use pvc_core::controller::{Controller, PathPoint};
use pvc_core::plant::Plant;
use pvc_core::rng::Rng;
use pvc_opt::sim_models::{
    ComputedTorque, ForwardDynamics, RigidBodyPlant, TrackingGains, ViaMassMatrix, WithFriction,
};
use sim_models_two_link::TwoLink;

const H: f64 = 0.004;

fn friction_arm() -> TwoLink {
    TwoLink { friction: [0.3, 0.1], ..TwoLink::nominal() }
}

#[test]
fn forward_dynamics_match_the_closed_form_inverse_at_random_states() {
    let arm = friction_arm().with_payload(0.7);
    let fd = ViaMassMatrix(arm);
    let mut rng = Rng::seed(11);
    let mut u = |s: f64| s * (2.0 * rng.uniform() - 1.0);
    for _ in 0..200 {
        let (q, qd, tau) = ([u(3.0), u(3.0)], [u(2.0), u(2.0)], [u(50.0), u(20.0)]);
        let mut qdd = [0.0; 2];
        fd.forward_dynamics(&q, &qd, &tau, &mut qdd);
        let expected = arm.accel(&q, &qd, &tau);
        for j in 0..2 {
            assert!(
                (qdd[j] - expected[j]).abs() < 1e-10 * (1.0 + expected[j].abs()),
                "q{}: {qdd:?} vs {expected:?}",
                j + 1
            );
        }
    }
}

#[test]
fn added_friction_takes_its_torque_off_the_input_before_the_dynamics() {
    // viscous: the same as the closed form with D; Coulomb: the closed form with τ − F_c sign q̇
    let plain = TwoLink::nominal();
    let viscous = WithFriction::new(ViaMassMatrix(plain), &[0.3, 0.1], &[0.0; 2]).unwrap();
    let coulomb = WithFriction::new(ViaMassMatrix(plain), &[0.0; 2], &[2.0, 1.0]).unwrap();
    let mut rng = Rng::seed(12);
    let mut u = |s: f64| s * (2.0 * rng.uniform() - 1.0);
    for _ in 0..100 {
        let (q, qd, tau) = ([u(3.0), u(3.0)], [u(2.0), u(2.0)], [u(50.0), u(20.0)]);
        let mut qdd = [0.0; 2];
        viscous.forward_dynamics(&q, &qd, &tau, &mut qdd);
        let want = friction_arm().accel(&q, &qd, &tau);
        let mut qdd_c = [0.0; 2];
        coulomb.forward_dynamics(&q, &qd, &tau, &mut qdd_c);
        let want_c = plain.accel(&q, &qd, &[tau[0] - 2.0 * qd[0].signum(), tau[1] - qd[1].signum()]);
        for j in 0..2 {
            assert!((qdd[j] - want[j]).abs() < 1e-10 * (1.0 + want[j].abs()), "viscous q{}", j + 1);
            assert!((qdd_c[j] - want_c[j]).abs() < 1e-10 * (1.0 + want_c[j].abs()), "Coulomb q{}", j + 1);
        }
    }
    assert!(WithFriction::new(ViaMassMatrix(plain), &[-1.0, 0.0], &[0.0; 2]).is_err());
}

/// The torque of the swing test over the period starting at `t` (N·m), held for 4 ms.
fn swing_torque(t: f64) -> [f64; 2] {
    [10.0 * (3.0 * t).sin(), 4.0 * (5.0 * t).cos()]
}

const SWING_START: [f64; 2] = [-1.27, 0.4];

/// 2 s of a swing from rest under gravity and [`swing_torque`], with `substeps` RK4
/// sub-steps per 4 ms period of the plant; the final state.
fn swing(substeps: u32) -> ([f64; 2], [f64; 2]) {
    let mut plant = RigidBodyPlant::new(ViaMassMatrix(friction_arm()), &SWING_START, &[0.0; 2])
        .unwrap()
        .with_substeps(substeps)
        .unwrap();
    for k in 0..500 {
        plant.step(&swing_torque(k as f64 * H), H);
    }
    let (mut q, mut qd) = ([0.0; 2], [0.0; 2]);
    plant.state(&mut q, &mut qd);
    (q, qd)
}

/// The same swing integrated here, independently of the plant: the closed-form
/// `TwoLink::accel` (no Cholesky) and a hand-written RK4 at 10 µs.
fn independent_swing() -> ([f64; 2], [f64; 2]) {
    let arm = friction_arm();
    let (mut q, mut v) = (SWING_START, [0.0; 2]);
    let dt = H / 400.0;
    let add = |x: [f64; 2], c: f64, d: [f64; 2]| [x[0] + c * d[0], x[1] + c * d[1]];
    for k in 0..500 {
        let tau = swing_torque(k as f64 * H);
        for _ in 0..400 {
            let a1 = arm.accel(&q, &v, &tau);
            let (q2, v2) = (add(q, 0.5 * dt, v), add(v, 0.5 * dt, a1));
            let a2 = arm.accel(&q2, &v2, &tau);
            let (q3, v3) = (add(q, 0.5 * dt, v2), add(v, 0.5 * dt, a2));
            let a3 = arm.accel(&q3, &v3, &tau);
            let (q4, v4) = (add(q, dt, v3), add(v, dt, a3));
            let a4 = arm.accel(&q4, &v4, &tau);
            for j in 0..2 {
                q[j] += dt / 6.0 * (v[j] + 2.0 * v2[j] + 2.0 * v3[j] + v4[j]);
                v[j] += dt / 6.0 * (a1[j] + 2.0 * a2[j] + 2.0 * a3[j] + a4[j]);
            }
        }
    }
    (q, v)
}

fn distance(a: &([f64; 2], [f64; 2]), b: &([f64; 2], [f64; 2])) -> (f64, f64) {
    let dq = (a.0[0] - b.0[0]).abs().max((a.0[1] - b.0[1]).abs());
    let dqd = (a.1[0] - b.1[0]).abs().max((a.1[1] - b.1[1]).abs());
    (dq, dqd)
}

/// [`independent_swing`], computed once for the tests of this file.
fn reference() -> &'static ([f64; 2], [f64; 2]) {
    static REFERENCE: std::sync::OnceLock<([f64; 2], [f64; 2])> = std::sync::OnceLock::new();
    REFERENCE.get_or_init(independent_swing)
}

#[test]
fn the_plant_at_10_us_agrees_with_the_independent_integration_to_rounding() {
    let (dq, dqd) = distance(&swing(400), reference());
    assert!(dq < 1e-12 && dqd < 1e-11, "|Δq| = {dq:e}, |Δq̇| = {dqd:e}");
}

#[test]
fn rk4_at_the_default_sub_step_is_within_1e8_of_a_hundred_times_finer_step() {
    let reference = reference();
    let default = swing(pvc_opt::sim_models::DEFAULT_SUBSTEPS); // 1 ms
    let (dq, dqd) = distance(&default, reference);
    println!("RK4 at 1 ms vs 10 µs after 2 s: |Δq| = {dq:.2e} rad, |Δq̇| = {dqd:.2e} rad/s");
    // measured 2.8e-10 rad, 1.2e-9 rad/s
    assert!(dq < 1e-8 && dqd < 1e-8, "|Δq| = {dq:e}, |Δq̇| = {dqd:e}");
}

#[test]
fn rk4_error_falls_at_least_with_the_fourth_power_of_the_sub_step() {
    let reference = reference();
    let e: Vec<f64> = [2, 4, 8].iter().map(|&n| distance(&swing(n), reference).0).collect();
    println!("RK4 error at 2, 1, 0.5 ms: {:.2e}, {:.2e}, {:.2e} rad", e[0], e[1], e[2]);
    // measured 7.5e-9, 2.8e-10, 1.2e-11 rad: observed orders 4.7 and 4.6 (a wrong stage
    // weight would give order 1 or 2)
    for w in e.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(order > 3.8, "halving the sub-step divides the error by 2^{order:.2}");
    }
}

#[test]
fn the_unforced_frictionless_arm_conserves_its_energy() {
    let arm = TwoLink::nominal();
    let (q0, qd0) = ([0.2, 1.0], [0.0, 2.0]);
    let mut plant = RigidBodyPlant::new(ViaMassMatrix(arm), &q0, &qd0).unwrap();
    let e0 = arm.energy(&q0, &qd0);
    let mut drift = 0.0f64;
    for _ in 0..1250 {
        plant.step(&[0.0, 0.0], H);
        let (mut q, mut qd) = ([0.0; 2], [0.0; 2]);
        plant.state(&mut q, &mut qd);
        drift = drift.max((arm.energy(&q, &qd) - e0).abs());
    }
    println!("energy {e0:.4} J, largest drift over 5 s {drift:.2e} J");
    // measured 3.3e-7 J on 16 J while the arm swings through tens of J of potential energy
    assert!(drift < 1e-6, "energy drift {drift:e} J");
}

#[test]
fn computed_torque_beta_form_equals_its_control_law_and_linearises_the_exact_arm() {
    let arm = friction_arm();
    let gains = TrackingGains::critically_damped(2, 20.0).unwrap();
    let mut c = ComputedTorque::new(arm, gains).unwrap();
    let mut rng = Rng::seed(5);
    let mut u = |s: f64| s * (2.0 * rng.uniform() - 1.0);
    for _ in 0..200 {
        let mut r = PathPoint::zero(2);
        r.sigma_dot = u(1.0).abs();
        for j in 0..2 {
            (r.f[j], r.df[j], r.ddf[j]) = (u(2.0), u(2.0), u(2.0));
        }
        let (q, qd, sdd) = ([u(2.0), u(2.0)], [u(2.0), u(2.0)], u(3.0));
        let (mut b1, mut b2, mut tau, mut direct) = ([0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2]);
        c.beta(&r, &q, &qd, &mut b1, &mut b2);
        c.input(sdd, &b1, &b2, &mut tau);
        c.direct_input(&r, sdd, &q, &qd, &mut direct);
        // applied to the exact arm, τ gives q̈ = q̈_ref + K_V ė + K_P e (closed-form inverse)
        let qdd = arm.accel(&q, &qd, &tau);
        for j in 0..2 {
            assert!((tau[j] - direct[j]).abs() < 1e-10 * (1.0 + direct[j].abs()), "q{}", j + 1);
            let want = r.qdd_ref(j, sdd) + 40.0 * (r.qd_ref(j) - qd[j]) + 400.0 * (r.q_ref(j) - q[j]);
            assert!((qdd[j] - want).abs() < 1e-9 * (1.0 + want.abs()), "q{}: q̈ {} vs {want}", j + 1, qdd[j]);
        }
    }
}
