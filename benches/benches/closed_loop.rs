//! Closed-loop benchmarks (issue 3 §5): one period of PVC + thesis controller + thesis plant
//! for 6 joints, and a whole 11-second IRB140-like run at h = 4 ms (2750 periods).
//!
//! The problem is synthetic and identical to `benches/numpy_loop.py` (the same loop written
//! plainly in NumPy, for the ratio in `benches/README.md`): six joints
//! `f_j(s) = A_j sin(π (1 + 0.3 j) s + 0.2 j)` as a 40-segment cubic Hermite spline, and the
//! rest-to-rest profile `v1 = (π/T) √(s(1 − s))` on 201 points with `T = 11 s`, about 1.25
//! times faster than the thesis's input limits allow at its peak, so the PVC saturates.
//! PVC: α = 500, k = 50, the defaults otherwise.
//!
//! Run: `cargo bench -p pvc-benches --bench closed_loop`.

use criterion::{criterion_group, criterion_main, Criterion};
use pvc_core::closed_loop::{LoopSettings, NullSink};
use pvc_core::irb140::{self, Irb140Options};
use pvc_core::path::CubicSplineRef;
use pvc_core::profile::Profile;
use pvc_core::pvc::PvcSettings;
use std::hint::black_box;
use std::time::Instant;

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

fn options() -> Irb140Options {
    Irb140Options { loop_settings: LoopSettings { t_max: 60.0, ..LoopSettings::default() }, ..Default::default() }
}

fn bench_closed_loop(c: &mut Criterion) {
    let fx = fixture();
    let path = CubicSplineRef::new(&fx.breaks, &fx.coeffs, 6).unwrap();
    let profile = Profile::new(&fx.s, &fx.v1, &fx.v2).unwrap();
    let make = || irb140::standard_loop(&path, profile, settings(), &options()).unwrap();
    let m = make().run(&mut NullSink);
    eprintln!("fixture run: T = {:.3} s, {} steps, limits active {:.1} %, reached end {}", m.traversal_time, m.steps, 100.0 * m.limits_active_share, m.reached_end());

    c.bench_function("closed_loop_step_6dof", |b| {
        b.iter_custom(|iters| {
            // a fresh loop every 2750-odd steps: its setup (~1 step) is amortised, not excluded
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

    c.bench_function("closed_loop_run_11s_h4ms", |b| {
        b.iter(|| {
            let mut lp = make();
            black_box(lp.run(&mut NullSink))
        })
    });
}

criterion_group!(benches, bench_closed_loop);
criterion_main!(benches);
