//! Property tests of the PVC step over random profiles and settings and random, hostile
//! controller inputs (NaN, ±∞, huge and tiny values, wrong lengths in `β1`, `β2` and the
//! limits): `σ` never decreases and stays in `[s0, sf]`, `σ̇ ≥ 0`, `γ ∈ [0, 1]`, every output
//! is finite, a rerun gives the same bits, and a well-posed run ends or reports a stall.
//! While the input is invalid (a fault stop, issue 11 §6) `σ̇` never grows and `σ` advances by
//! at most `h σ̇` a period, and the path comes to rest within the time the held bounds allow.

use proptest::prelude::*;
use pvc_core::profile::Profile;
use pvc_core::pvc::{BoundsPolicy, Integrator, Interpolation, Pvc, PvcOutput, PvcSettings, Reason};

/// splitmix64: the per-step inputs come from a seed so that a case is small to shrink.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Finite but extreme: huge, tiny, zero, ordinary (so that most periods pass the input
    /// check and reach the bounds, saturation, scaling and integration with such values).
    fn extreme(&mut self) -> f64 {
        match self.next() % 8 {
            0 => 1e300 * (self.unit() - 0.5),
            1 => 1e-300 * (self.unit() - 0.5),
            2 => 0.0,
            3 => 1e6 * (self.unit() - 0.5),
            _ => 20.0 * (self.unit() - 0.5),
        }
    }

    /// Mostly ordinary numbers, sometimes the values that broke the thesis's PVC.
    fn hostile(&mut self) -> f64 {
        match self.next() % 16 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 1e300 * (self.unit() - 0.5),
            4 => 1e-300 * (self.unit() - 0.5),
            5 => 0.0,
            _ => 20.0 * (self.unit() - 0.5),
        }
    }
}

#[derive(Clone, Debug)]
struct Case {
    s: Vec<f64>,
    v1: Vec<f64>,
    v2: Vec<f64>,
    settings: PvcSettings,
}

fn profile_strategy() -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>)> {
    (1usize..30).prop_flat_map(|n| {
        (
            -10.0f64..10.0,
            prop::collection::vec(1e-3f64..0.5, n),
            prop::collection::vec(prop_oneof![Just(0.0), 0.0f64..3.0], n + 1),
            prop::collection::vec(-10.0f64..10.0, n + 1),
        )
            .prop_map(|(s0, steps, v1, v2)| {
                let mut s = vec![s0];
                for d in steps {
                    let next = s[s.len() - 1] + d;
                    s.push(next);
                }
                (s, v1, v2)
            })
    })
}

fn settings_strategy() -> impl Strategy<Value = PvcSettings> {
    (
        (
            1e-4f64..0.05,
            prop_oneof![Just(0.0), 0.0f64..1000.0],
            prop_oneof![Just(0.0), 0.0f64..100.0],
            prop_oneof![Just(0.0), 0.0f64..1e-3],
        ),
        (0usize..3, any::<bool>(), any::<bool>(), any::<bool>(), 0.1f64..50.0),
        (
            prop::option::of(1e-3f64..1.0),
            1u32..50,
            prop_oneof![Just(1e6), 1.0f64..1e3],
            0.0f64..1e-3,
            prop_oneof![Just(1e-6), 0.0f64..1e-3],
        ),
    )
        .prop_map(
            |(
                (h, alpha, k, sfeps),
                (policy, euler, linear, landing, override_rate),
                (filter, stall_steps, accel_limit, tol, stall_speed),
            )| PvcSettings {
                h,
                alpha,
                k,
                sfeps,
                beta1_tolerance: tol,
                bounds_policy: [BoundsPolicy::PassThrough, BoundsPolicy::Decelerate, BoundsPolicy::HardestJoint]
                    [policy],
                integrator: if euler { Integrator::ForwardEuler } else { Integrator::ExactConstantAcceleration },
                interpolation: if linear { Interpolation::Linear } else { Interpolation::SquaredSpeed },
                beta_filter_time_constant: filter,
                stall_steps,
                stall_speed,
                accel_limit,
                terminal_landing: landing,
                override_rate,
            },
        )
}

fn case_strategy() -> impl Strategy<Value = Case> {
    (profile_strategy(), settings_strategy()).prop_map(|((s, v1, v2), settings)| Case { s, v1, v2, settings })
}

/// Every field of an output as bits, to compare runs exactly.
fn bits(o: &PvcOutput) -> [u64; 10] {
    [
        o.sigma.to_bits(),
        o.sigma_dot.to_bits(),
        o.sigma_ddot.to_bits(),
        o.gamma.to_bits(),
        o.u.to_bits(),
        o.lower.to_bits(),
        o.upper.to_bits(),
        o.v1.to_bits(),
        o.v2.to_bits(),
        (o.reason as u64) << 8 | u64::from(o.limits_active) << 1 | o.limiting_joint.map_or(255, |j| j as u64) << 16,
    ]
}

/// Runs `steps` periods with hostile inputs from `seed`, checking the invariants each period.
fn hostile_run(case: &Case, seed: u64, steps: usize) -> Result<Vec<[u64; 10]>, TestCaseError> {
    let p = Profile::new(&case.s, &case.v1, &case.v2).unwrap();
    let (s0, sf) = p.s_range();
    let mut pvc = Pvc::for_profile(case.settings, &p).unwrap();
    let mut rng = Rng(seed);
    let finite_only = seed % 2 == 1;
    let mut log = Vec::with_capacity(steps);
    let mut last_sigma = s0;
    for k in 0..steps {
        let n = (rng.next() % 8) as usize;
        let lens = if rng.next() % 20 < 1 { [n, n + 1, n, n] } else { [n; 4] };
        let fill = |len: usize, rng: &mut Rng| -> Vec<f64> {
            (0..len).map(|_| if finite_only { rng.extreme() } else { rng.hostile() }).collect()
        };
        let (b1, b2, lo, hi) =
            (fill(lens[0], &mut rng), fill(lens[1], &mut rng), fill(lens[2], &mut rng), fill(lens[3], &mut rng));
        if rng.next() % 50 < 1 {
            pvc.set_enabled(!pvc.enabled());
        }
        // an operator clearing fault stops and moving the speed override
        match rng.next() % 40 {
            0..=3 => pvc.clear_fault(),
            4 => pvc.set_speed_override(rng.unit()),
            5 => pvc.set_speed_override(1.0),
            _ => {}
        }
        let o = pvc.step(&p, &b1, &b2, &lo, &hi);
        let fields = [o.sigma, o.sigma_dot, o.sigma_ddot, o.gamma, o.u, o.lower, o.upper, o.v1, o.v2];
        prop_assert!(fields.iter().all(|x| x.is_finite()), "step {k}: non-finite output {o:?}");
        prop_assert!(o.sigma >= last_sigma && o.sigma <= sf, "step {k}: σ = {} after {last_sigma}", o.sigma);
        prop_assert!(pvc.sigma() >= o.sigma && pvc.sigma() <= sf, "step {k}: next σ = {}", pvc.sigma());
        prop_assert!(o.sigma_dot >= 0.0 && pvc.sigma_dot() >= 0.0, "step {k}: σ̇ < 0, {o:?}");
        prop_assert!(
            (0.0..=1.0).contains(&o.gamma) && (0.0..=1.0).contains(&pvc.gamma()),
            "step {k}: γ = {}",
            pvc.gamma()
        );
        prop_assert!(o.sigma_ddot.abs() <= case.settings.accel_limit);
        last_sigma = o.sigma;
        log.push(bits(&o));
    }
    Ok(log)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn hostile_inputs_keep_the_state_finite_monotone_and_in_range(case in case_strategy(), seed in any::<u64>()) {
        hostile_run(&case, seed, 400)?;
    }

    #[test]
    fn reruns_are_bit_identical(case in case_strategy(), seed in any::<u64>()) {
        let first = hostile_run(&case, seed, 300)?;
        let second = hostile_run(&case, seed, 300)?;
        prop_assert_eq!(first, second);
    }

    /// A double integrator `τ = c σ̈` with limits `±L` (well-posed: finite, consistent
    /// inputs) either reaches `sf` or reports a stall within four times the profile's own
    /// traversal time `T* = Σ 2Δs/(v1_i + v1_{i+1})` (at least 400 000 periods).
    /// The profile has no stretch with `v1 = 0` at both ends (there eq. 3.14 creeps on with
    /// `σ̇ ∝ 1/t` and reports the stall only once `σ̇ ≤ stall_speed`, too late for a test).
    #[test]
    fn a_well_posed_run_ends_or_reports_a_stall(mut case in case_strategy(), c in 0.1f64..10.0, limit in 0.05f64..100.0) {
        for i in 1..case.v1.len() {
            if case.v1[i] == 0.0 && case.v1[i - 1] == 0.0 {
                case.v1[i] = 0.5;
            }
        }
        let t_star: f64 = (1..case.s.len()).map(|i| 2.0 * (case.s[i] - case.s[i - 1]) / (case.v1[i] + case.v1[i - 1])).sum();
        let p = Profile::new(&case.s, &case.v1, &case.v2).unwrap();
        let (s0, sf) = p.s_range();
        let mut pvc = Pvc::for_profile(case.settings, &p).unwrap();
        let max_steps = ((4.0 * t_star / case.settings.h) as usize).clamp(400_000, 5_000_000);
        let mut outcome = None;
        for _ in 0..max_steps {
            let o = pvc.step(&p, &[c], &[0.0], &[-limit], &[limit]);
            prop_assert!(o.sigma >= s0 && o.sigma <= sf && o.sigma_dot >= 0.0);
            if pvc.finished() || o.reason == Reason::Stalled {
                outcome = Some(o.reason);
                break;
            }
        }
        prop_assert!(outcome.is_some(), "neither finished nor stalled after {max_steps} periods (T* = {t_star}): σ = {}, σ̇ = {}, γ = {}", pvc.sigma(), pvc.sigma_dot(), pvc.gamma());
        if pvc.finished() {
            prop_assert_eq!(pvc.sigma(), sf);
        }
    }

    /// A double integrator `τ = c σ̈`, `|τ| ≤ L`, valid for `valid` periods, then NaN in `β2`
    /// for good: from then on `σ̇` never increases, `σ` advances by at most `h σ̇` each
    /// period (never more than the speed at the fault allows), and the path is at rest (or at
    /// `sf`) within the scale's ramp `1/override_rate` plus the braking time at the held bound
    /// `L/c` (or `accel_limit`), two periods of rounding.
    #[test]
    fn an_invalid_input_brakes_to_rest_and_never_advances_more_than_the_speed_allows(
        case in case_strategy(), c in 0.1f64..10.0, limit in 0.05f64..100.0, valid in 0usize..400,
    ) {
        let p = Profile::new(&case.s, &case.v1, &case.v2).unwrap();
        let mut pvc = Pvc::for_profile(case.settings, &p).unwrap();
        let h = case.settings.h;
        for _ in 0..valid {
            pvc.step(&p, &[c], &[0.0], &[-limit], &[limit]);
        }
        let sd_fault = pvc.sigma_dot();
        // the hardest braking: the held bound −L/c, or the PVC's own accel_limit
        let decel = (limit / c).min(case.settings.accel_limit);
        let allowed = 1.0 / case.settings.override_rate + sd_fault / decel + 2.0 * h;
        let periods = (allowed / h).ceil() as usize + 1;
        for k in 0..periods.min(2_000_000) {
            let (sigma, sd) = (pvc.sigma(), pvc.sigma_dot());
            let o = pvc.step(&p, &[c], &[f64::NAN], &[-limit], &[limit]);
            prop_assert!(o.reason == Reason::InvalidInput || o.reason == Reason::Stopped, "period {k}: {:?}", o.reason);
            prop_assert!(pvc.sigma_dot() <= sd, "period {k}: σ̇ grew from {sd} to {}", pvc.sigma_dot());
            // (rounding of σ + h σ̇ + h² σ̈/2: a few ulps of σ)
            let ulps = 4.0 * f64::EPSILON * sigma.abs().max(1.0);
            prop_assert!(pvc.sigma() - sigma <= h * sd + ulps || pvc.finished(), "period {k}: σ advanced {} > h σ̇ = {}", pvc.sigma() - sigma, h * sd);
            prop_assert!(o.sigma_ddot <= 0.0, "period {k}: σ̈ = {} > 0 in a fault stop", o.sigma_ddot);
        }
        prop_assert!(pvc.sigma_dot() == 0.0, "not at rest {allowed} s after the fault: σ̇ = {} (from {sd_fault})", pvc.sigma_dot());
    }
}
