//! Follower benchmarks (issue 13): one `Follower::step` for 6 joints (measurement checks,
//! path evaluation, the model's `β`, the PVC step, the input), and plan load + validation
//! (`Plan::parse` + `Plan::decode`) of a 10 000-point plan.
//!
//! Fixtures (`benches/lib.rs`): the 6-axis waypoint spline with the thesis's joint models
//! (`thesis_problem`, 200 intervals, SCP) for the step, its plan written by
//! `pvc_opt::plan_writer`, a perfect robot measuring the last setpoint (the follower is
//! cloned back to the start when it finishes, so the figure averages whole traversals,
//! α = 500, k = 50); the same spline with velocity and acceleration limits
//! (`limits_problem`) on 9 999 intervals for the load (a 10 000-point profile).
//!
//! Wall time (`…/…`) and CPU time of the benchmark thread (`…_cpu/…`, flat sampling).
//!
//! Run: `cargo bench -p pvc-benches --bench follower`.

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use pvc_benches::{acceleration_limits, limits_problem, thesis_problem, thread_cpu_ns, waypoint_spline};
use pvc_core::follower::{Follower, FollowerSettings, FollowerState, Measurement};
use pvc_core::path::PathEval;
use pvc_core::plan::Plan;
use pvc_core::pvc::PvcSettings;
use pvc_opt::models::JointModels;
use pvc_opt::plan_writer::{write_plan, PlanModel, PlanPath};
use pvc_opt::{solve, SolveSettings};
use std::hint::black_box;
use std::time::Duration;

fn cpu_group(c: &mut Criterion, group: &str, name: &str, mut work: impl FnMut()) {
    let mut g = c.benchmark_group(group);
    g.sampling_mode(SamplingMode::Flat).sample_size(20).measurement_time(Duration::from_secs(10));
    g.bench_function(name, |b| {
        b.iter_custom(|iters| {
            let start = thread_cpu_ns();
            for _ in 0..iters {
                work();
            }
            Duration::from_nanos(thread_cpu_ns().saturating_sub(start))
        })
    });
    g.finish();
}

fn follower_step(c: &mut Criterion) {
    let spline = waypoint_spline();
    let problem = thesis_problem();
    let solution =
        solve(&problem, &SolveSettings { intervals: 200, ..SolveSettings::default() }).expect("fixture solves");
    let models = JointModels::irb140();
    let bytes = write_plan(&solution, &problem, PlanPath::Spline(&spline), PlanModel::JointModels(&models))
        .expect("fixture plan");
    let plan = Plan::parse(&bytes).expect("fixture plan parses");
    let mut storage = vec![0.0; plan.storage_len()];
    let view = plan.decode(&mut storage).expect("fixture plan decodes");
    let settings =
        FollowerSettings { pvc: PvcSettings { alpha: 500.0, k: 50.0, ..PvcSettings::default() }, ..Default::default() };
    let start = Follower::new(view, settings).expect("fixture follower");
    let mut f = start.clone();
    let (mut q, mut qd, mut ddq) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    view.path.eval(0.0, &mut q, &mut qd, &mut ddq); // the robot at rest at f(s0)
    qd = [0.0; 6];
    let mut period = move || {
        if f.state() == FollowerState::Finished {
            f = start.clone();
        }
        let sp = f.step(black_box(&Measurement { q: &q, qd: &qd, age: 0.0 }));
        q.copy_from_slice(&sp.q_ref[..6]);
        qd.copy_from_slice(&sp.qd_ref[..6]);
        black_box(sp);
    };
    let mut g = c.benchmark_group("follower_step");
    g.bench_function("6dof_joint_models", |b| b.iter(&mut period));
    g.finish();
    cpu_group(c, "follower_step_cpu", "6dof_joint_models", period);
}

fn plan_load(c: &mut Criterion) {
    let problem = limits_problem();
    let settings = SolveSettings { intervals: 9_999, ..SolveSettings::default() };
    let solution = solve(&problem, &settings).expect("fixture solves");
    let (spline, limits) = (waypoint_spline(), acceleration_limits());
    let bytes = write_plan(&solution, &problem, PlanPath::Spline(&spline), PlanModel::JointAcceleration(&limits))
        .expect("fixture plan");
    let mut storage = vec![0.0; 200_000];
    assert_eq!(Plan::parse(&bytes).expect("parses").summary().profile_points, 10_000);
    let mut load = || {
        let plan = Plan::parse(black_box(&bytes)).expect("parses");
        black_box(plan.decode(&mut storage).expect("decodes").summary);
    };
    let mut g = c.benchmark_group("plan_load");
    g.bench_function("parse_decode_10000_points", |b| b.iter(&mut load));
    g.finish();
    cpu_group(c, "plan_load_cpu", "parse_decode_10000_points", load);
}

criterion_group!(benches, follower_step, plan_load);
criterion_main!(benches);
