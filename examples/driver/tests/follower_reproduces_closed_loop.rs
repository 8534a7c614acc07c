//! A plan written from the IRB140 example's solution (pvc-opt's writer), loaded by pvc-core's
//! loader and followed by the follower with the thesis controller and plant, reproduces
//! `pvc_core::closed_loop`'s run on the same solution bit for bit: every period's PVC output,
//! reference and input, and the same end. Run with model error (joint 1 gain × 0.8,
//! Simulation 4) and measurement noise, so the bounds, saturation and scaling all act.

use pvc_core::closed_loop::{LoopSettings, StepRecord};
use pvc_core::controller::ThesisController;
use pvc_core::follower::{Follower, FollowerSettings, FollowerState, Measurement};
use pvc_core::irb140::{self, Irb140Options};
use pvc_core::path::PathEval;
use pvc_core::plan::Plan;
use pvc_core::plant::{JointPlant, Plant};
use pvc_core::pvc::PvcSettings;
use pvc_driver_example::plans::irb140_example;

fn pvc_output_bits(o: &pvc_core::pvc::PvcOutput) -> [u64; 9] {
    [o.sigma, o.sigma_dot, o.sigma_ddot, o.gamma, o.u, o.lower, o.upper, o.v1, o.v2].map(f64::to_bits)
}

#[test]
fn the_follower_on_a_written_plan_reproduces_the_closed_loop_bit_for_bit() {
    let csv = concat!(env!("CARGO_MANIFEST_DIR"), "/../irb140_path.csv");
    let ex = irb140_example(std::path::Path::new(csv), 200).expect("IRB140 example solves");
    let pvc = PvcSettings { alpha: 500.0, k: 50.0, ..PvcSettings::default() };
    let (noise, seed, factors) = ((1e-5, 1e-4), 7, [0.8, 1.0, 1.0, 1.0, 1.0, 1.0]);
    // the closed loop on the solution itself
    let profile = ex.solution.profile().unwrap();
    let options = Irb140Options {
        gain: ex.models.k.clone().try_into().unwrap(),
        time_constant: ex.models.t.clone().try_into().unwrap(),
        gain_factors: factors,
        noise_std: noise,
        seed,
        tcp_error: false,
        loop_settings: LoopSettings { t_max: 30.0, ..LoopSettings::default() },
    };
    let path = ex.path.as_ref();
    let mut reference: Vec<StepRecord> = Vec::new();
    let mut lp = irb140::standard_loop(&path, profile, pvc, &options).unwrap();
    let metrics = lp.run(&mut |r: &StepRecord| reference.push(*r));
    assert!(metrics.reached_end(), "the reference run reaches the end: {metrics:?}");
    assert!(metrics.limits_active_share > 0.0, "the bounds act in this run");

    // the follower on the plan file's bytes
    let bytes = ex.plan().unwrap();
    let plan = Plan::parse(&bytes).unwrap();
    let mut storage = vec![0.0; plan.storage_len()];
    let view = plan.decode(&mut storage).unwrap();
    let (k, t) = (&ex.models.k, &ex.models.t);
    let controller = ThesisController::new(k, t, &irb140::pid_gains()).unwrap();
    let settings = FollowerSettings { pvc, ..FollowerSettings::default() };
    let mut follower = Follower::with_controller(view, settings, controller).unwrap();
    let (mut q0, mut dq, mut ddq) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    view.path.eval(0.0, &mut q0, &mut dq, &mut ddq);
    let (lo, hi) = view.model.input_limits();
    let mut plant = JointPlant::new(k, t, &q0)
        .and_then(|p| p.with_gain_factors(&factors))
        .and_then(|p| p.with_input_limits(lo, hi))
        .and_then(|p| p.with_noise(&[noise.0; 6], &[noise.1; 6], seed))
        .unwrap();
    for (i, r) in reference.iter().enumerate() {
        let (mut q, mut qd) = ([0.0; 6], [0.0; 6]);
        plant.measure(&mut q, &mut qd);
        assert_eq!(q.map(f64::to_bits), r.q_meas[..6].try_into().map(|a: [f64; 6]| a.map(f64::to_bits)).unwrap());
        let sp = follower.step(&Measurement { q: &q, qd: &qd, age: 0.0 });
        assert_eq!(pvc_output_bits(&sp.pvc), pvc_output_bits(&r.pvc), "period {i}: PVC output differs");
        assert_eq!(sp.pvc.reason, r.pvc.reason, "period {i}");
        for j in 0..6 {
            assert_eq!(sp.q_ref[j].to_bits(), r.q_ref[j].to_bits(), "period {i}, q{}: q_ref", j + 1);
            assert_eq!(sp.qd_ref[j].to_bits(), r.qd_ref[j].to_bits(), "period {i}, q{}: qd_ref", j + 1);
            assert_eq!(sp.input[j].to_bits(), r.tau[j].to_bits(), "period {i}, q{}: input", j + 1);
        }
        plant.step(&sp.input[..6], pvc.h);
    }
    assert_eq!(follower.state(), FollowerState::Finished);
    assert_eq!(follower.pvc().sigma(), metrics.final_sigma);
}
