//! Closed-loop benchmarks (issue 3 §5): one period of PVC + thesis controller + thesis plant
//! for 6 joints, and a whole 11-second IRB140-like run at h = 4 ms (2750 periods).
//!
//! The problem is synthetic and identical to `benches/numpy_loop.py` (the same loop written
//! plainly in NumPy, for the ratio in `benches/README.md`): six joints
//! `f_j(s) = A_j sin(π (1 + 0.3 j) s + 0.2 j)` as a 40-segment cubic Hermite spline, and the
//! rest-to-rest profile `v1 = (π/T) √(s(1 − s))` on 201 points with `T = 11 s`, about 1.25
//! times faster than the thesis's input limits allow at its peak, so the PVC saturates.
//! PVC: α = 500, k = 50, the defaults otherwise. Each benchmark runs without and with the
//! IRB140 forward kinematics for the TCP error (`_with_tcp_error`; `numpy_loop.py` computes it).
//!
//! Each is measured in wall time and (`cpu/…`) in CPU time of the benchmark thread, which
//! stays meaningful when other jobs share the cores; `cpu/part_…` measure the parts of one
//! period alone.
//!
//! Run: `cargo bench -p pvc-benches --bench closed_loop`.

use criterion::{criterion_group, Criterion};
use pvc_benches::thread_cpu_ns;
use pvc_core::closed_loop::{LoopSettings, NullSink};
use pvc_core::irb140::{self, Irb140Options};
use pvc_core::path::CubicSplineRef;
use pvc_core::profile::Profile;
use pvc_core::pvc::PvcSettings;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Runs `f` `iters` times and returns the CPU time of this thread it took.
fn cpu_time(iters: u64, mut f: impl FnMut()) -> Duration {
    let t0 = thread_cpu_ns();
    for _ in 0..iters {
        f();
    }
    Duration::from_nanos(thread_cpu_ns() - t0)
}

/// Joint amplitudes (rad), the same as `numpy_loop.py`.
const AMPLITUDE: [f64; 6] = [0.495, 0.385, 0.385, 0.44, 0.385, 0.44];
const DURATION: f64 = 11.0;

struct Fixture {
    breaks: Vec<f64>,
    coeffs: Vec<f64>,
    s: Vec<f64>,
    v1: Vec<f64>,
    v2: Vec<f64>,
}

fn joint(j: usize, s: f64) -> (f64, f64) {
    let x = std::f64::consts::PI * (1.0 + 0.3 * j as f64);
    let p = 0.2 * j as f64;
    (AMPLITUDE[j] * (x * s + p).sin(), AMPLITUDE[j] * x * (x * s + p).cos())
}

fn fixture() -> Fixture {
    let segments = 40;
    let breaks: Vec<f64> = (0..=segments).map(|i| i as f64 / segments as f64).collect();
    let mut coeffs = Vec::new();
    for i in 0..segments {
        let d = breaks[i + 1] - breaks[i];
        for j in 0..6 {
            let ((f0, d0), (f1, d1)) = (joint(j, breaks[i]), joint(j, breaks[i + 1]));
            let c2 = (3.0 * (f1 - f0) / d - 2.0 * d0 - d1) / d;
            let c3 = (2.0 * (f0 - f1) / d + d0 + d1) / (d * d);
            coeffs.extend_from_slice(&[f0, d0, c2, c3]);
        }
    }
    let pi = std::f64::consts::PI;
    let s: Vec<f64> = (0..201).map(|i| i as f64 / 200.0).collect();
    let v1 = s.iter().map(|&x| pi / DURATION * (x * (1.0 - x)).max(0.0).sqrt()).collect();
    let v2 = s.iter().map(|&x| pi * pi / (2.0 * DURATION * DURATION) * (1.0 - 2.0 * x)).collect();
    Fixture { breaks, coeffs, s, v1, v2 }
}

fn settings() -> PvcSettings {
    PvcSettings { alpha: 500.0, k: 50.0, ..PvcSettings::default() }
}

fn options(tcp_error: bool) -> Irb140Options {
    Irb140Options {
        tcp_error,
        loop_settings: LoopSettings { t_max: 60.0, ..LoopSettings::default() },
        ..Default::default()
    }
}

fn bench_closed_loop(c: &mut Criterion) {
    let fx = fixture();
    let path = CubicSplineRef::new(&fx.breaks, &fx.coeffs, 6).unwrap();
    let profile = Profile::new(&fx.s, &fx.v1, &fx.v2).unwrap();
    for (suffix, tcp) in [("", false), ("_with_tcp_error", true)] {
        let make = || irb140::standard_loop(&path, profile, settings(), &options(tcp)).unwrap();
        let m = make().run(&mut NullSink);
        eprintln!(
            "fixture run{suffix}: T = {:.3} s, {} steps, limits active {:.1} %, max TCP error {:?} mm, reached end {}",
            m.traversal_time,
            m.steps,
            100.0 * m.limits_active_share,
            m.max_tcp_error_mm,
            m.reached_end()
        );

        c.bench_function(&format!("closed_loop_step_6dof{suffix}"), |b| {
            b.iter_custom(|iters| {
                // a fresh loop every 2982 steps: its setup (~1 step) is amortised, not excluded
                let mut lp = make();
                let t0 = Instant::now();
                for _ in 0..iters {
                    if lp.done() {
                        lp = make();
                    }
                    lp.step(black_box(&mut NullSink));
                }
                t0.elapsed()
            })
        });
        c.bench_function(&format!("cpu/closed_loop_step_6dof{suffix}"), |b| {
            b.iter_custom(|iters| {
                let mut lp = make();
                cpu_time(iters, || {
                    if lp.done() {
                        lp = make();
                    }
                    lp.step(black_box(&mut NullSink));
                })
            })
        });
        c.bench_function(&format!("closed_loop_run_11s_h4ms{suffix}"), |b| {
            b.iter(|| {
                let mut lp = make();
                black_box(lp.run(&mut NullSink))
            })
        });
        c.bench_function(&format!("cpu/closed_loop_run_11s_h4ms{suffix}"), |b| {
            b.iter_custom(|iters| {
                cpu_time(iters, || {
                    let mut lp = make();
                    black_box(lp.run(&mut NullSink));
                })
            })
        });
    }
}

/// The parts of one period, each alone (same fixture, mid-path state).
fn bench_parts(c: &mut Criterion) {
    use pvc_core::closed_loop::HintedPath;
    use pvc_core::controller::{Controller, PathPoint, ThesisController};
    use pvc_core::kinematics::{ForwardKinematics, Irb140};
    use pvc_core::plant::{JointPlant, Plant};
    use pvc_core::pvc::Pvc;
    let fx = fixture();
    let path = CubicSplineRef::new(&fx.breaks, &fx.coeffs, 6).unwrap();
    let profile = Profile::new(&fx.s, &fx.v1, &fx.v2).unwrap();
    let mut r = PathPoint::zero(6);
    r.sigma = 0.4;
    r.sigma_dot = 0.2;
    let mut hint = 0;
    c.bench_function("cpu/part_path_eval_hinted", |b| {
        b.iter_custom(|iters| {
            cpu_time(iters, || {
                path.eval_hinted(&mut hint, black_box(0.4), &mut r.f[..6], &mut r.df[..6], &mut r.ddf[..6])
            })
        })
    });
    let mut ctrl = ThesisController::new(&irb140::GAIN, &irb140::TIME_CONSTANT, &irb140::pid_gains()).unwrap();
    let (q, qd) = ([0.1; 6], [0.01; 6]);
    let (mut b1, mut b2, mut tau) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    c.bench_function("cpu/part_controller_beta_input_update", |b| {
        b.iter_custom(|iters| {
            cpu_time(iters, || {
                ctrl.beta(black_box(&r), &q, &qd, &mut b1, &mut b2);
                ctrl.input(black_box(0.1), &b1, &b2, &mut tau);
                ctrl.update(&r, &q, &qd, 0.004);
            })
        })
    });
    let lim = irb140::input_limit();
    let lo = lim.map(|x| -x);
    let mut plant = JointPlant::new(&irb140::GAIN, &irb140::TIME_CONSTANT, &[0.0; 6])
        .unwrap()
        .with_input_limits(&lo, &lim)
        .unwrap();
    let (mut qm, mut qdm) = ([0.0; 6], [0.0; 6]);
    c.bench_function("cpu/part_plant_measure_step", |b| {
        b.iter_custom(|iters| {
            cpu_time(iters, || {
                plant.measure(&mut qm, &mut qdm);
                plant.step(black_box(&tau), 0.004);
            })
        })
    });
    let pvc0 = Pvc::new(settings(), (0.0, 1.0)).unwrap();
    let mut pvc = pvc0.clone();
    c.bench_function("cpu/part_pvc_step", |b| {
        b.iter_custom(|iters| {
            cpu_time(iters, || {
                if pvc.finished() {
                    pvc = pvc0.clone();
                }
                black_box(pvc.step(&profile, &b1, &b2, &lo, &lim));
            })
        })
    });
    let robot = Irb140::default();
    c.bench_function("cpu/part_irb140_forward_kinematics", |b| {
        b.iter_custom(|iters| {
            cpu_time(iters, || {
                black_box(robot.tcp_position(black_box(&q)));
            })
        })
    });
}

criterion_group!(benches, bench_closed_loop, bench_parts);

/// `PVC_LOOP_RUNS=n` runs the whole fixture run `n` times and exits, without criterion: for
/// counting instructions with `valgrind --tool=callgrind` (figures in `benches/README.md`).
fn main() {
    if let Some(n) = std::env::var("PVC_LOOP_RUNS").ok().and_then(|v| v.parse::<u32>().ok()) {
        let tcp = std::env::var("PVC_LOOP_TCP").is_ok_and(|v| v == "1");
        let fx = fixture();
        let path = CubicSplineRef::new(&fx.breaks, &fx.coeffs, 6).unwrap();
        let profile = Profile::new(&fx.s, &fx.v1, &fx.v2).unwrap();
        for _ in 0..n {
            let mut lp = irb140::standard_loop(&path, profile, settings(), &options(tcp)).unwrap();
            black_box(lp.run(&mut NullSink));
        }
        return;
    }
    benches();
    criterion::Criterion::default().configure_from_args().final_summary();
}
