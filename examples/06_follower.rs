//! Example 06: `examples/06_follower.toml` solved, written as a plan file and followed from
//! Rust with pvc-core's driver follower — one call per 4 ms control period — as
//! `python examples/06_follower.py` does with `pvc.Follower`, to the same numbers.
//!
//! The robot here is perfect (it measures the last setpoint); the operator halves the speed
//! override at 25 % of the path, pauses at 50 % and resumes 0.5 s after the robot came to rest.
//!
//! `cargo run --release -p pvc-spec --example 06_follower`

use pvc_core::follower::{Follower, FollowerSettings, FollowerState, Measurement};
use pvc_core::path::PathEval;
use pvc_core::plan::Plan;
use pvc_spec::Spec;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let spec = Spec::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/06_follower.toml").as_ref())?;
    let solution = spec.solve()?;
    println!("{}: T = {:.6} s ({} intervals)", spec.name(), solution.traversal_time, solution.intervals());
    let bytes = spec.plan_bytes(&solution, &spec.plan_model()?)?;

    // what a driver does once at start-up: check the plan, decode it into storage it owns
    let plan = Plan::parse(&bytes)?;
    let mut storage = vec![0.0; plan.storage_len()];
    let view = plan.decode(&mut storage)?;
    let settings = FollowerSettings::default();
    let mut follower = Follower::new(view, settings)?;
    let n = view.path.dof();
    let (_, u_max) = view.model.input_limits();
    let (mut q, mut qd, mut dq, mut ddq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    view.path.eval(view.profile.s_range().0, &mut q, &mut dq, &mut ddq);
    let (mut periods, mut paused, mut usage, mut progress) = (0usize, 0usize, 0.0f64, 0.0);
    while follower.state() != FollowerState::Finished {
        if follower.pvc().speed_override() == 1.0 && (0.25..0.5).contains(&progress) {
            follower.set_speed_override(0.5);
        } else if progress >= 0.5 && paused == 0 && follower.state() == FollowerState::Running {
            follower.pause();
        }
        if follower.state() == FollowerState::Paused {
            paused += 1;
            if paused == 125 {
                follower.resume(); // 0.5 s at rest
            }
        }
        let sp = follower.step(&Measurement { q: &q, qd: &qd, age: 0.0 });
        q.copy_from_slice(&sp.q_ref[..n]); // a perfect robot
        qd.copy_from_slice(&sp.qd_ref[..n]);
        (progress, periods) = (sp.progress, periods + 1);
        usage = (0..n).map(|j| sp.input[j].abs() / u_max[j]).fold(usage, f64::max);
    }
    let time = periods as f64 * settings.pvc.h;
    println!("followed: {periods} periods ({time:.3} s), {paused} paused, max |u|/u_max = {usage:.6}");
    Ok(())
}
