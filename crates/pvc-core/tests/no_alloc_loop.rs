//! The closed-loop step (PVC + thesis controller + thesis plant with noise + kinematics)
//! allocates nothing: a counting global allocator sees zero allocations during whole runs.
//! Its own test binary, so no other test's allocations are counted.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use common::Fixture;
use pvc_core::closed_loop::{LoopSettings, NullSink, StepRecord};
use pvc_core::irb140::{self, Irb140Options};
use pvc_core::pvc::PvcSettings;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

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
    let settings = PvcSettings { alpha: 500.0, k: 50.0, beta_filter_time_constant: Some(0.01), ..PvcSettings::default() };
    let mut lp = irb140::standard_loop(&path, profile, settings, &opts).unwrap();
    let mut steps = 0u64;
    let mut sigma_sum = 0.0;
    let mut sink = |r: &StepRecord| {
        steps += 1;
        sigma_sum += r.sigma;
    };
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let m = lp.run(&mut sink);
    let during = ALLOCATIONS.load(Ordering::SeqCst) - before;
    assert_eq!(during, 0, "{during} allocations in {} steps", m.steps);
    // the run did real work: saturation, scaling, the end of the path
    assert!(m.reached_end() && m.steps > 400 && steps == m.steps && sigma_sum > 0.0);
    assert!(m.limits_active_share > 0.0);

    // and a second loop stepped by hand with the null sink
    let mut lp = irb140::standard_loop(&path, profile, settings, &opts).unwrap();
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for _ in 0..1000 {
        lp.step(&mut NullSink);
    }
    assert_eq!(ALLOCATIONS.load(Ordering::SeqCst) - before, 0);
}
