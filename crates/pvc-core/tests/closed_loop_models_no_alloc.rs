//! The closed loops of the new plants and the linear computed-torque controller on the
//! hand-made six-joint problem (`common::Fixture`, a rest-to-rest profile of T* ≈ 5 s): each
//! follows the profile in its own time and allocates nothing. Double integrators (PD +
//! feed-forward), the exact linear plant (block-diagonal closed-form `Φ`, `Γ`) and the RK4
//! rigid-body plant over a linear forward-dynamics model, all with measurement noise off.
//! Its own test binary, so no other test's allocations are counted.

mod common;

use common::Fixture;
use pvc_core::closed_loop::{ClosedLoop, LoopSettings, RunMetrics, StepRecord};
use pvc_core::controller::Controller;
use pvc_core::controller_computed_torque::{LinearComputedTorque, TrackingGains, DEFAULT_BANDWIDTH};
use pvc_core::kinematics::Irb140;
use pvc_core::plant::Plant;
use pvc_core::plant_double_integrator::DoubleIntegratorPlant;
use pvc_core::plant_linear::LinearPlant;
use pvc_core::plant_rigid_body::{ForwardDynamics, RigidBodyPlant};
use pvc_core::pvc::{Pvc, PvcSettings};

#[path = "common/counting_alloc.rs"]
mod counting_alloc;

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

const N: usize = 6;
const MASS: [f64; N] = [2.0, 1.5, 1.0, 0.5, 0.4, 0.2];
const DAMPING: [f64; N] = [0.8, 0.6, 0.5, 0.2, 0.2, 0.1];
const LIMIT: f64 = 10.0;

fn diagonal(v: &[f64; N]) -> [f64; N * N] {
    let mut m = [0.0; N * N];
    for j in 0..N {
        m[j * N + j] = v[j];
    }
    m
}

/// Decoupled joints `m q̈ + d q̇ = τ` as forward dynamics.
struct Decoupled;

impl ForwardDynamics for Decoupled {
    fn dof(&self) -> usize {
        N
    }

    fn forward_dynamics(&self, _q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        for j in 0..N {
            qdd[j] = (tau[j] - DAMPING[j] * qd[j]) / MASS[j];
        }
    }
}

/// The exact ZOH of the decoupled joints, `x = (q, q̇)`.
fn linear_plant(h: f64, q0: &[f64]) -> LinearPlant {
    let (mut phi, mut gamma) = ([0.0; 4 * N * N], [0.0; 2 * N * N]);
    for j in 0..N {
        let (m, d) = (MASS[j], DAMPING[j]);
        let (lambda, e) = (d / m, (-d / m * h).exp());
        phi[j * 2 * N + j] = 1.0;
        phi[j * 2 * N + N + j] = (1.0 - e) / lambda;
        phi[(N + j) * 2 * N + N + j] = e;
        gamma[j * N + j] = (h - (1.0 - e) / lambda) / d;
        gamma[(N + j) * N + j] = (1.0 - e) / d;
    }
    LinearPlant::new(&phi, &gamma, h, q0, &[0.0; N]).unwrap()
}

fn run<C: Controller, G: Plant>(fx: &Fixture, controller: C, plant: G) -> RunMetrics {
    let (path, profile) = (fx.path(), fx.profile());
    let settings = PvcSettings { alpha: 500.0, ..PvcSettings::default() };
    let pvc = Pvc::for_profile(settings, &profile).unwrap();
    let loop_settings = LoopSettings { t_max: 20.0, t_star: Some(fx.t_star()), ..LoopSettings::default() };
    let (lo, hi) = ([-LIMIT; N], [LIMIT; N]);
    let mut lp =
        ClosedLoop::new(pvc, profile, &path, controller, plant, None::<Irb140>, &lo, &hi, loop_settings).unwrap();
    let mut worst = 0.0f64;
    let mut sink = |r: &StepRecord| worst = worst.max(r.tau.iter().fold(0.0, |a: f64, t| a.max(t.abs())));
    let (m, during) = counting_alloc::allocations_during(|| lp.run(&mut sink));
    assert_eq!(during, 0, "{during} allocations in {} steps", m.steps);
    assert!(worst <= LIMIT, "|τ| up to {worst}");
    m
}

fn assert_follows(name: &str, m: &RunMetrics) {
    assert!(m.reached_end(), "{name}: {:?}", m.outcome);
    let ratio = m.time_ratio.unwrap();
    assert!((ratio - 1.0).abs() < 0.005, "{name}: T/T* = {ratio}");
    assert!(m.max_joint_error < 1e-4, "{name}: joint error {} rad", m.max_joint_error);
}

#[test]
fn every_new_plant_follows_the_profile_without_a_heap_allocation() {
    let fx = Fixture::new(40, 201, 5.0);
    let mut q0 = [0.0; N];
    for (j, q) in q0.iter_mut().enumerate() {
        *q = common::joint(j, 0.0).0;
    }
    let gains = TrackingGains::critically_damped(N, DEFAULT_BANDWIDTH).unwrap();
    let model = LinearComputedTorque::new(&diagonal(&MASS), &diagonal(&DAMPING), gains).unwrap();

    let pd = LinearComputedTorque::double_integrator(gains);
    let integrators = DoubleIntegratorPlant::new(&q0, &[0.0; N]).unwrap();
    assert_follows("double integrators", &run(&fx, pd, integrators));

    assert_follows("linear", &run(&fx, model.clone(), linear_plant(0.004, &q0)));

    let rigid = RigidBodyPlant::new(Decoupled, &q0, &[0.0; N]).unwrap();
    assert_follows("rigid body (RK4)", &run(&fx, model, rigid));
}
