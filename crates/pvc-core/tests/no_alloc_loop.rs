//! The closed-loop step (PVC + thesis controller + thesis plant with noise + kinematics)
//! allocates nothing: a counting global allocator sees zero allocations during whole runs.
//! Its own test binary, so no other test's allocations are counted.

mod common;

use common::Fixture;
use pvc_core::closed_loop::{LoopSettings, NullSink, StepRecord};
use pvc_core::irb140::{self, Irb140Options};
use pvc_core::pvc::PvcSettings;

#[path = "common/counting_alloc.rs"]
mod counting_alloc;

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

#[test]
fn closed_loop_runs_without_a_single_heap_allocation() {
    let fx = Fixture::new(40, 201, 2.0);
    let (path, profile) = (fx.path(), fx.profile());
    let opts = Irb140Options {
        gain_factors: [0.8, 1.0, 1.0, 1.0, 1.0, 1.0],
        noise_std: (1e-5, 1e-4),
        seed: 3,
        loop_settings: LoopSettings { t_max: 20.0, settle_time: 0.2, t_star: Some(fx.t_star()), stop_on_stall: true },
        ..Default::default()
    };
    let settings =
        PvcSettings { alpha: 500.0, k: 50.0, beta_filter_time_constant: Some(0.01), ..PvcSettings::default() };
    let mut lp = irb140::standard_loop(&path, profile, settings, &opts).unwrap();
    let mut steps = 0u64;
    let mut sigma_sum = 0.0;
    let mut sink = |r: &StepRecord| {
        steps += 1;
        sigma_sum += r.sigma;
    };
    let (m, during) = counting_alloc::allocations_during(|| lp.run(&mut sink));
    assert_eq!(during, 0, "{during} allocations in {} steps", m.steps);
    // the run did real work: saturation, scaling, the end of the path
    assert!(m.reached_end() && m.steps > 400 && steps == m.steps && sigma_sum > 0.0);
    assert!(m.limits_active_share > 0.0);

    // and a second loop stepped by hand with the null sink
    let mut lp = irb140::standard_loop(&path, profile, settings, &opts).unwrap();
    let ((), during) = counting_alloc::allocations_during(|| {
        for _ in 0..1000 {
            lp.step(&mut NullSink);
        }
    });
    assert_eq!(during, 0);
}
