//! The plan written by `pvc-cli solve --plan`, loaded by pvc-core's loader and followed by
//! the follower with `[simulate]`'s controller and plant, reproduces `pvc-cli simulate`'s
//! closed-loop run of the same problem (examples/02_irb140.toml) bit for bit: every period's
//! PVC output, reference and input, and the same end.
//!
//! The CLI solves once (`--plan` and `-o result.json`); `simulate --result` runs on that
//! profile. The period-by-period reference is pvc-spec's `SimSetup::run` on the same profile
//! (the function `pvc-cli simulate` runs), checked against the CLI's summary first.

use std::path::Path;

use assert_cmd::Command;
use pvc_core::closed_loop::StepRecord;
use pvc_core::controller::ThesisController;
use pvc_core::follower::{Follower, FollowerSettings, FollowerState, Measurement};
use pvc_core::path::PathEval;
use pvc_core::plan::Plan;
use pvc_core::plant::{JointPlant, Plant};
use pvc_spec::simulate_plants::PlantSetup;
use pvc_spec::{Nominal, SimOverrides, Spec};
use serde_json::Value;

const PROBLEM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/02_irb140.toml");

fn floats(v: &Value, key: &str) -> Vec<f64> {
    v[key].as_array().unwrap_or_else(|| panic!("{key}")).iter().map(|x| x.as_f64().unwrap()).collect()
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn pvc_output_bits(o: &pvc_core::pvc::PvcOutput) -> [u64; 9] {
    [o.sigma, o.sigma_dot, o.sigma_ddot, o.gamma, o.u, o.lower, o.upper, o.v1, o.v2].map(f64::to_bits)
}

fn cli(args: &[&str]) -> String {
    let out = Command::cargo_bin("pvc-cli").unwrap().args(args).output().unwrap();
    assert!(out.status.success(), "pvc-cli {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn a_cli_plan_followed_reproduces_cli_simulate_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let (plan_file, result_file) = (dir.path().join("irb140.plan"), dir.path().join("result.json"));
    let (plan_arg, result_arg) = (plan_file.to_str().unwrap(), result_file.to_str().unwrap());
    cli(&["solve", PROBLEM, "-q", "--plan", plan_arg, "-o", result_arg]);
    let summary: Value = serde_json::from_str(&cli(&["--json", "simulate", PROBLEM, "--result", result_arg])).unwrap();
    let result: Value = serde_json::from_str(&std::fs::read_to_string(&result_file).unwrap()).unwrap();

    // the reference: simulate's loop on the result's profile, every period recorded
    let spec = Spec::load(Path::new(PROBLEM)).unwrap();
    let setup = spec.simulation(&SimOverrides::default()).unwrap();
    let (s, b, v1, v2) = (floats(&result, "s"), floats(&result, "b"), floats(&result, "v1"), floats(&result, "v2"));
    let nominal = Nominal {
        s: &s,
        b: &b,
        delta: &[],
        v1: &v1,
        v2: &v2,
        tau: &[],
        tau_normalized: &[],
        traversal_time: result["traversal_time"].as_f64().unwrap(),
        time_optimal: result["time_optimal"].as_f64().unwrap(),
    };
    let mut reference: Vec<StepRecord> = Vec::new();
    let metrics = setup.run(&spec.path.path, &nominal, &mut |r: &StepRecord| reference.push(*r), &mut |_| true);
    let metrics = metrics.unwrap();
    assert!(metrics.reached_end(), "{metrics:?}");
    assert_eq!(summary["steps"].as_u64(), Some(metrics.steps), "the reference is the CLI's run");
    for (key, value) in [
        ("traversal_time", metrics.traversal_time),
        ("final_sigma", metrics.final_sigma),
        ("max_joint_error", metrics.max_joint_error),
    ] {
        assert_eq!(summary[key].as_f64().map(f64::to_bits), Some(value.to_bits()), "{key}");
    }

    // the follower on the CLI's plan file
    let bytes = std::fs::read(&plan_file).unwrap();
    let plan = Plan::parse(&bytes).unwrap();
    let mut storage = vec![0.0; plan.storage_len()];
    let view = plan.decode(&mut storage).unwrap();
    let (ps, pv1, pv2) = view.profile.tables();
    assert_eq!((bits(ps), bits(pv1), bits(pv2)), (bits(&s), bits(&v1), bits(&v2)), "the plan's profile");
    let PlantSetup::JointModels(p) = &setup.plant else { panic!("02_irb140 simulates the thesis's joint models") };
    let controller = ThesisController::new(&p.gain, &p.time_constant, &setup.pid).unwrap();
    let settings = FollowerSettings { pvc: setup.pvc, ..FollowerSettings::default() };
    let mut follower = Follower::with_controller(view, settings, controller).unwrap();
    let n = view.path.dof();
    let (mut q0, mut dq, mut ddq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    view.path.eval(s[0], &mut q0, &mut dq, &mut ddq);
    let (lo, hi) = view.model.input_limits();
    let mut plant = JointPlant::new(&p.gain, &p.time_constant, &q0)
        .and_then(|pl| pl.with_gain_factors(&p.gain_factor))
        .and_then(|pl| pl.with_input_limits(lo, hi))
        .unwrap();
    if let Some((nq, nqd, seed)) = &p.noise {
        plant = plant.with_noise(nq, nqd, *seed).unwrap();
    }
    for (i, r) in reference.iter().enumerate() {
        let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
        plant.measure(&mut q, &mut qd);
        assert_eq!(bits(&q), bits(&r.q_meas[..n]), "period {i}: measurement");
        let sp = follower.step(&Measurement { q: &q, qd: &qd, age: 0.0 });
        assert_eq!(pvc_output_bits(&sp.pvc), pvc_output_bits(&r.pvc), "period {i}: PVC output");
        assert_eq!(sp.pvc.reason, r.pvc.reason, "period {i}");
        assert_eq!(bits(&sp.q_ref[..n]), bits(&r.q_ref[..n]), "period {i}: q_ref");
        assert_eq!(bits(&sp.qd_ref[..n]), bits(&r.qd_ref[..n]), "period {i}: qd_ref");
        assert_eq!(bits(&sp.input[..n]), bits(&r.tau[..n]), "period {i}: input");
        plant.step(&sp.input[..n], setup.pvc.h);
    }
    assert_eq!(follower.state(), FollowerState::Finished);
    assert_eq!(follower.pvc().sigma().to_bits(), metrics.final_sigma.to_bits());
}
