//! The closed loop PVC → thesis controller → thesis plant on a hand-made six-joint problem:
//! it follows a feasible profile in the profile's own time, slows down (and keeps every input
//! within its limits) on an infeasible one, is bit-for-bit deterministic, and survives
//! hostile measurements.

// Joint-indexed loops over parallel arrays read like the equations.
#![allow(clippy::needless_range_loop)]

mod common;

use common::Fixture;
use pvc_core::closed_loop::{ClosedLoop, LoopSettings, NullSink, Outcome, StepRecord};
use pvc_core::controller::ThesisController;
use pvc_core::irb140::{self, input_limit, Irb140Options};
use pvc_core::kinematics::Irb140;
use pvc_core::plant::{JointPlant, Plant};
use pvc_core::pvc::{PvcSettings, Reason};

fn options(t_star: f64) -> Irb140Options {
    Irb140Options {
        loop_settings: LoopSettings { t_max: 30.0, t_star: Some(t_star), ..LoopSettings::default() },
        ..Default::default()
    }
}

#[test]
fn feasible_profile_is_followed_in_the_profiles_own_time() {
    let fx = Fixture::new(40, 201, 5.0);
    let t_star = fx.t_star();
    let (path, profile) = (fx.path(), fx.profile());
    // without internal feedback (α = 0) and with the thesis's α = 500
    for alpha in [0.0, 500.0] {
        let settings = PvcSettings { alpha, ..PvcSettings::default() };
        let mut lp = irb140::standard_loop(&path, profile, settings, &options(t_star)).unwrap();
        let mut max_tau_ratio = 0.0f64;
        let lim = input_limit();
        let mut sink = |r: &StepRecord| {
            for j in 0..6 {
                max_tau_ratio = max_tau_ratio.max(r.tau[j].abs() / lim[j]);
            }
        };
        let m = lp.run(&mut sink);
        assert_eq!(m.outcome, Some(Outcome::ReachedEnd), "α = {alpha}");
        // the profile is well inside the limits: the PVC never needs to saturate
        assert!(max_tau_ratio < 0.9, "α = {alpha}: inputs up to {max_tau_ratio} of their limits");
        assert_eq!(m.limits_active_share, 0.0, "α = {alpha}");
        // exact integration of the profile's own model: ends within 0.1 % of T*
        assert!(
            (m.traversal_time / t_star - 1.0).abs() < 1e-3,
            "α = {alpha}: T = {} vs T* = {t_star}",
            m.traversal_time
        );
        // feed-forward through the exact model: sub-millimetre tracking
        let tcp = m.max_tcp_error_mm.unwrap();
        assert!(tcp < 0.5, "α = {alpha}: TCP error {tcp} mm");
        assert!(m.max_joint_error < 1e-3, "α = {alpha}: joint error {} rad", m.max_joint_error);
        assert_eq!(m.final_sigma, 1.0);
    }
}

#[test]
fn too_fast_profile_is_slowed_down_and_inputs_stay_within_limits() {
    let fx = Fixture::new(40, 201, 2.0); // 2.5 times as fast: peak speeds above the limits
    let t_star = fx.t_star();
    let (path, profile) = (fx.path(), fx.profile());
    let settings = PvcSettings { alpha: 500.0, ..PvcSettings::default() };
    let mut lp = irb140::standard_loop(&path, profile, settings, &options(t_star)).unwrap();
    let lim = input_limit();
    let mut violations = 0;
    let mut sink = |r: &StepRecord| {
        if r.pvc.reason != Reason::BoundsInverted {
            for j in 0..6 {
                if r.tau[j].abs() > lim[j] * (1.0 + 1e-9) {
                    violations += 1;
                }
            }
        }
    };
    let m = lp.run(&mut sink);
    assert!(m.reached_end());
    assert_eq!(violations, 0, "inputs beyond their limits while the bounds were consistent");
    assert!(m.limits_active_share > 0.1, "limits active {}", m.limits_active_share);
    // slower than the infeasible profile (measured: 1.032)
    assert!(m.time_ratio.unwrap() > 1.01, "T/T* = {:?}", m.time_ratio);
    assert!(m.count(Reason::SaturatedHigh) + m.count(Reason::SaturatedLow) > 0);
    // the path is still followed: the PVC slowed down instead of letting the robot lag
    assert!(m.max_tcp_error_mm.unwrap() < 2.0, "TCP error {:?} mm", m.max_tcp_error_mm);
}

/// Folds every bit of every record into a hash (FNV-1a).
struct BitHash(u64, u64);

impl BitHash {
    fn eat(&mut self, x: f64) {
        for b in x.to_bits().to_le_bytes() {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x100_0000_01b3);
        }
    }
}

impl pvc_core::closed_loop::Sink for BitHash {
    fn record(&mut self, r: &StepRecord) {
        self.1 += 1;
        for x in
            [r.t, r.sigma, r.sigma_dot, r.pvc.sigma_ddot, r.pvc.gamma, r.pvc.u, r.pvc.lower, r.pvc.upper, r.joint_error]
        {
            self.eat(x);
        }
        for j in 0..r.dof {
            for x in [r.q_ref[j], r.q[j], r.qd[j], r.q_meas[j], r.beta1[j], r.beta2[j], r.tau[j]] {
                self.eat(x);
            }
        }
        self.eat(r.pvc.reason as u8 as f64);
    }
}

fn noisy_run(seed: u64) -> (u64, u64, pvc_core::closed_loop::RunMetrics) {
    let fx = Fixture::new(40, 201, 3.0);
    let (path, profile) = (fx.path(), fx.profile());
    let opts = Irb140Options {
        noise_std: (1e-4, 1e-3),
        seed,
        gain_factors: [0.8, 1.0, 1.0, 1.1, 1.0, 1.0],
        ..options(fx.t_star())
    };
    let settings = PvcSettings { alpha: 500.0, k: 50.0, ..PvcSettings::default() };
    let mut lp = irb140::standard_loop(&path, profile, settings, &opts).unwrap();
    let mut h = BitHash(0xcbf2_9ce4_8422_2325, 0);
    let m = lp.run(&mut h);
    (h.0, h.1, m)
}

#[test]
fn two_runs_with_the_same_inputs_are_bit_identical() {
    let (a, na, ma) = noisy_run(17);
    let (b, nb, mb) = noisy_run(17);
    assert_eq!((a, na), (b, nb));
    assert_eq!(ma, mb);
    assert_eq!(na, ma.steps);
    // and the hash does see the noise: another seed gives other bits
    let (c, _, _) = noisy_run(18);
    assert_ne!(a, c);
}

#[test]
fn time_limit_ends_a_run_that_cannot_finish() {
    let fx = Fixture::new(40, 201, 5.0);
    let (path, profile) = (fx.path(), fx.profile());
    let opts =
        Irb140Options { loop_settings: LoopSettings { t_max: 1.0, ..LoopSettings::default() }, ..Default::default() };
    let mut lp = irb140::standard_loop(&path, profile, PvcSettings::default(), &opts).unwrap();
    let m = lp.run(&mut NullSink);
    assert_eq!(m.outcome, Some(Outcome::TimeLimit));
    assert_eq!(m.steps, 250);
    assert!((m.traversal_time - 1.0).abs() < 1e-12);
    assert!(m.final_sigma < 1.0 && m.time_ratio.is_none());
}

#[test]
fn a_stalled_pvc_ends_the_run_with_the_stall_reported() {
    // a profile at rest everywhere: u = 0, no progress, the PVC reports a stall
    let fx = Fixture::new(10, 21, 5.0);
    let zero = vec![0.0; fx.s.len()];
    let profile = pvc_core::profile::Profile::new(&fx.s, &zero, &zero).unwrap();
    let path = fx.path();
    let settings = PvcSettings { stall_steps: 10, ..PvcSettings::default() };
    let mut lp = irb140::standard_loop(&path, profile, settings, &options(5.0)).unwrap();
    let m = lp.run(&mut NullSink);
    assert_eq!(m.outcome, Some(Outcome::Stalled));
    assert_eq!(m.count(Reason::Stalled), 1);
    assert_eq!(m.final_sigma, 0.0);
    assert!(m.steps < 20);
}

#[test]
fn settling_phase_holds_the_end_of_the_path() {
    let fx = Fixture::new(40, 201, 5.0);
    let (path, profile) = (fx.path(), fx.profile());
    let mut opts = options(fx.t_star());
    opts.loop_settings.settle_time = 0.5;
    let settings = PvcSettings { alpha: 500.0, ..PvcSettings::default() };
    let mut lp = irb140::standard_loop(&path, profile, settings, &opts).unwrap();
    let mut settling = 0;
    let mut last = None;
    let mut sink = |r: &StepRecord| {
        if r.settling {
            settling += 1;
            assert_eq!(r.pvc.reason, Reason::Stopped);
            assert_eq!((r.sigma, r.sigma_dot), (1.0, 0.0));
        }
        last = Some(*r);
    };
    let m = lp.run(&mut sink);
    assert!(m.reached_end());
    assert_eq!(settling, 125);
    assert!((m.steps as f64 * 0.004 - m.traversal_time - 0.5).abs() < 1e-9);
    // the robot comes to rest on f(sf)
    let r = last.unwrap();
    for j in 0..6 {
        assert!((r.q[j] - common::joint(j, 1.0).0).abs() < 1e-4, "joint {j}");
    }
    assert!(m.max_tcp_error_settling_mm.unwrap() < 0.5);
}

#[test]
fn mismatched_parts_are_rejected() {
    use pvc_core::closed_loop::LoopError;
    use pvc_core::pvc::Pvc;
    let fx = Fixture::new(10, 21, 5.0);
    let (path, profile) = (fx.path(), fx.profile());
    let c = ThesisController::new(&irb140::GAIN[..5], &irb140::TIME_CONSTANT[..5], &irb140::pid_gains()[..5]).unwrap();
    let p = JointPlant::new(&irb140::GAIN, &irb140::TIME_CONSTANT, &[0.0; 6]).unwrap();
    let pvc = Pvc::new(PvcSettings::default(), (0.0, 1.0)).unwrap();
    let lim = input_limit();
    let r = ClosedLoop::new(
        pvc.clone(),
        profile,
        &path,
        c,
        p.clone(),
        Some(Irb140::default()),
        &lim,
        &lim,
        LoopSettings::default(),
    );
    assert!(matches!(r, Err(LoopError::Dimension { expected: 6, got: 5 })));
    let c = ThesisController::new(&irb140::GAIN, &irb140::TIME_CONSTANT, &irb140::pid_gains()).unwrap();
    let mut bad = lim;
    bad[3] = -1.0;
    let r = ClosedLoop::new(pvc, profile, &path, c, p, Some(Irb140::default()), &lim, &bad, LoopSettings::default());
    assert!(matches!(r, Err(LoopError::InputLimits { joint: 3 })));
}

/// A plant that corrupts its measurements with NaN, ±∞ and huge values on a schedule.
struct Hostile {
    inner: JointPlant,
    rng: pvc_core::rng::Rng,
    rate: f64,
}

impl Plant for Hostile {
    fn dof(&self) -> usize {
        6
    }
    fn measure(&mut self, q: &mut [f64], qd: &mut [f64]) {
        self.inner.measure(q, qd);
        for x in q.iter_mut().chain(qd.iter_mut()) {
            if self.rng.uniform() < self.rate {
                *x = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300][(self.rng.next_u64() % 5) as usize];
            }
        }
    }
    fn state(&self, q: &mut [f64], qd: &mut [f64]) {
        self.inner.state(q, qd)
    }
    fn step(&mut self, input: &[f64], h: f64) {
        self.inner.step(input, h)
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]
    #[test]
    fn hostile_measurements_never_break_the_pvc_invariants(seed in 0u64..1000, rate in 0.0f64..0.3, alpha in 0.0f64..50.0, k in 0.0f64..20.0) {
        let fx = Fixture::new(20, 51, 2.0);
        let (path, profile) = (fx.path(), fx.profile());
        let (s0, sf) = profile.s_range();
        let lim = input_limit();
        let lo = lim.map(|x| -x);
        let mut q0 = [0.0; 6];
        for (j, q) in q0.iter_mut().enumerate() {
            *q = common::joint(j, 0.0).0;
        }
        let inner = JointPlant::new(&irb140::GAIN, &irb140::TIME_CONSTANT, &q0).unwrap().with_input_limits(&lo, &lim).unwrap();
        let plant = Hostile { inner, rng: pvc_core::rng::Rng::seed(seed), rate };
        let c = ThesisController::new(&irb140::GAIN, &irb140::TIME_CONSTANT, &irb140::pid_gains()).unwrap();
        let settings = PvcSettings { alpha, k, ..PvcSettings::default() };
        let pvc = pvc_core::pvc::Pvc::new(settings, (s0, sf)).unwrap();
        let ls = LoopSettings { t_max: 20.0, ..LoopSettings::default() };
        let mut lp = ClosedLoop::new(pvc, profile, &path, c, plant, Some(Irb140::default()), &lo, &lim, ls).unwrap();
        let mut prev = s0;
        let mut ok = true;
        let mut sink = |r: &StepRecord| {
            let o = &r.pvc;
            let finite = [o.sigma, o.sigma_dot, o.sigma_ddot, o.gamma, o.u, o.lower, o.upper].iter().all(|x| x.is_finite());
            ok &= finite && r.sigma >= prev && r.sigma >= s0 && r.sigma <= sf && r.sigma_dot >= 0.0;
            ok &= r.q[..6].iter().all(|x| x.is_finite());
            prev = r.sigma;
        };
        let m = lp.run(&mut sink);
        proptest::prop_assert!(ok);
        proptest::prop_assert!(m.outcome.is_some());
        proptest::prop_assert!(m.steps <= 5000);
    }
}
