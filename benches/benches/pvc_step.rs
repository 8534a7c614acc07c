//! PVC step benchmark (issue 3 §5): one `Pvc::step` for 6 joints — bounds (eq. 3.4–3.5),
//! profile interpolation, eq. 3.14, saturation (D.6), scaling (D.7), integration, stopper.
//!
//! Fixture: the rest-to-rest profile `v1 = (π/T) √(s(1 − s))` with `T = 11 s` on 201
//! points (`v2 = v1 dv1/ds`), constant `β1 = (0.30, −0.25, 0.20, 0.15, −0.10, 0.05)`,
//! `β2 = 2e-5 j`, limits `±0.0035`, so that the bounds bind near both ends of the path: with
//! α = 500, k = 50 a traversal takes ~4830 periods, ~1500 of them saturated or scaling. When
//! the PVC finishes it is reset (once per traversal), so the figure is the average over
//! whole traversals.
//!
//! Each case is measured in wall time (`pvc_step/…`) and in CPU time of the benchmark thread
//! (`pvc_step_cpu/…`, `pvc_benches::thread_cpu_ns`, read once per criterion
//! sample of ~0.5 s, flat sampling), which stays meaningful when other jobs share the cores.
//!
//! Run: `cargo bench -p pvc-benches --bench pvc_step`.

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use pvc_benches::thread_cpu_ns;
use pvc_core::profile::Profile;
use pvc_core::pvc::{Pvc, PvcSettings};
use std::hint::black_box;
use std::time::Duration;

const BETA1: [f64; 6] = [0.30, -0.25, 0.20, 0.15, -0.10, 0.05];
const BETA2: [f64; 6] = [0.0, 2e-5, 4e-5, 6e-5, 8e-5, 1e-4];
const TAU_MAX: [f64; 6] = [0.0035; 6];
const TAU_MIN: [f64; 6] = [-0.0035; 6];

fn profile_tables() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (n, t) = (200, 11.0);
    let c = std::f64::consts::PI / t;
    let s: Vec<f64> = (0..=n).map(|i| i as f64 / n as f64).collect();
    let v1: Vec<f64> = s.iter().map(|&x| c * (x * (1.0 - x)).sqrt()).collect();
    // v2 = d(v1²/2)/ds = c² (1 − 2s)/2
    let v2: Vec<f64> = s.iter().map(|&x| c * c * (1.0 - 2.0 * x) / 2.0).collect();
    (s, v1, v2)
}

fn bench_case(c: &mut Criterion, name: &str, settings: PvcSettings) {
    let (s, v1, v2) = profile_tables();
    let p = Profile::new(&s, &v1, &v2).expect("fixture profile is valid");
    let mut pvc = Pvc::for_profile(settings, &p).expect("fixture settings are valid");
    let period = |pvc: &mut Pvc| {
        if pvc.finished() {
            pvc.reset();
        }
        black_box(pvc.step(&p, black_box(&BETA1), black_box(&BETA2), &TAU_MIN, &TAU_MAX))
    };
    let mut group = c.benchmark_group("pvc_step");
    group.bench_function(name, |b| b.iter(|| period(&mut pvc)));
    group.finish();
    // flat sampling, 20 samples of ~0.5 s each: far above the clock's resolution
    let mut group = c.benchmark_group("pvc_step_cpu");
    group.sampling_mode(SamplingMode::Flat).sample_size(20).measurement_time(Duration::from_secs(10));
    group.bench_function(name, |b| {
        b.iter_custom(|iters| {
            let start = thread_cpu_ns();
            for _ in 0..iters {
                period(&mut pvc);
            }
            Duration::from_nanos(thread_cpu_ns().saturating_sub(start))
        })
    });
    group.finish();
}

fn pvc_step(c: &mut Criterion) {
    let tuned = PvcSettings { alpha: 500.0, k: 50.0, ..PvcSettings::default() };
    bench_case(c, "6dof_default", tuned);
    bench_case(c, "6dof_thesis", PvcSettings::thesis(500.0, 50.0));
    bench_case(c, "6dof_beta_filter", PvcSettings { beta_filter_time_constant: Some(0.02), ..tuned });
}

criterion_group!(benches, pvc_step);
criterion_main!(benches);
