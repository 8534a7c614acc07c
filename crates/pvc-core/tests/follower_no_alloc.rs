//! The follower's step allocates nothing: a counting global allocator (this test binary
//! only) sees zero allocations over whole runs with a speed override, a pause, a fault stop
//! from NaN and stale measurements, resumes, and the end of the path; parse and decode
//! allocate nothing either.

use pvc_core::follower::{Follower, FollowerSettings, FollowerState, Measurement};
use pvc_core::plan::Plan;

#[path = "common/counting_alloc.rs"]
mod counting_alloc;
#[path = "common/plan_bytes.rs"]
mod plan_bytes;

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

#[test]
fn parse_decode_and_follower_steps_do_not_allocate() {
    let q0 = [0.1, -0.2, 0.3, 0.0, 0.5, -0.1];
    let d = [0.5, 1.0, -0.25, 0.3, -0.6, 0.2];
    let bytes = plan_bytes::encode(&plan_bytes::line_plan(&q0, &d, &[2.0, 3.0, 1.0, 4.0, 4.0, 5.0], 1001));
    let mut storage = vec![0.0; 200_000];
    let (finished, allocations) = counting_alloc::allocations_during(|| {
        let plan = Plan::parse(&bytes).unwrap();
        let view = plan.decode(&mut storage).unwrap();
        let mut f = Follower::new(view, FollowerSettings::default()).unwrap();
        let (mut q, mut qd) = (q0, [0.0; 6]);
        for k in 0..5_000 {
            match k {
                50 => f.set_speed_override(0.4),
                150 => f.pause(),
                300 => f.resume(),
                400 => f.set_speed_override(1.0),
                _ => {}
            }
            let mut meas = Measurement { q: &q, qd: &qd, age: 0.0 };
            let nan = [f64::NAN; 6];
            if (500..520).contains(&k) {
                meas.qd = &nan;
            }
            if (600..610).contains(&k) {
                meas.age = 1.0;
            }
            if k == 700 || k == 900 {
                f.resume();
            }
            let sp = f.step(&meas);
            q.copy_from_slice(&sp.q_ref[..6]);
            qd.copy_from_slice(&sp.qd_ref[..6]);
            std::hint::black_box(sp);
        }
        f.state() == FollowerState::Finished
    });
    assert_eq!(allocations, 0, "parse, decode or the follower step allocated");
    assert!(finished, "the run reached the end of the path");
}
