//! The PVC step allocates nothing: a counting global allocator (this test binary only) sees
//! zero allocations over whole runs with every policy, integrator, interpolation, the `β`
//! filter, hostile inputs, the switch and the stopper.

use pvc_core::profile::Profile;
use pvc_core::pvc::{BoundsPolicy, Integrator, Interpolation, Pvc, PvcSettings};
#[path = "common/counting_alloc.rs"]
mod counting_alloc;

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

#[test]
fn pvc_step_does_not_allocate() {
    let n = 200;
    let s: Vec<f64> = (0..=n).map(|i| i as f64 / n as f64).collect();
    let v1: Vec<f64> = s.iter().map(|&x| (std::f64::consts::PI * x).sin()).collect();
    let v2: Vec<f64> = s.iter().map(|&x| 0.5 * std::f64::consts::PI * (2.0 * std::f64::consts::PI * x).sin()).collect();
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let beta1 = [0.3, -0.2, 0.1, 0.05, -0.02, 0.01];
    let beta2 = [0.1, 0.2, -0.1, 0.0, 0.05, -0.05];
    let (lo, hi) = ([-1.0; 6], [1.0; 6]);
    let hostile = [f64::NAN, f64::INFINITY, 1e300, -1e-300, 0.0, 1.0];
    let mut pvcs = Vec::new();
    for policy in [BoundsPolicy::PassThrough, BoundsPolicy::Decelerate, BoundsPolicy::HardestJoint] {
        for integrator in [Integrator::ForwardEuler, Integrator::ExactConstantAcceleration] {
            for interpolation in [Interpolation::Linear, Interpolation::SquaredSpeed] {
                let settings = PvcSettings {
                    bounds_policy: policy,
                    integrator,
                    interpolation,
                    alpha: 50.0,
                    k: 20.0,
                    beta_filter_time_constant: Some(0.02),
                    ..PvcSettings::default()
                };
                pvcs.push(Pvc::for_profile(settings, &p).unwrap());
            }
        }
    }
    let (finished, allocations) = counting_alloc::allocations_during(|| {
        let mut finished = 0;
        for pvc in pvcs.iter_mut() {
            for k in 0..5_000 {
                let o = if k % 97 == 0 {
                    pvc.step(&p, &hostile, &beta2, &lo, &hi)
                } else {
                    pvc.step(&p, &beta1, &beta2, &lo, &hi)
                };
                std::hint::black_box(o);
                pvc.clear_fault(); // an operator resuming after each fault stop
                if k == 100 {
                    pvc.set_enabled(false);
                }
                if k == 110 {
                    pvc.set_enabled(true);
                }
            }
            finished += usize::from(pvc.finished());
            pvc.reset();
        }
        finished
    });
    assert_eq!(allocations, 0, "the PVC step allocated");
    assert!(finished > 0, "some runs reached the stopper");
}
