//! Unit tests of the PVC step: hand-computed D.6/D.7 cases, the bounds policies, the forward
//! Euler recurrence of the thesis, open-loop tracking of known profiles, stall and switches.

use super::*;
use crate::profile::ProfileCursor;
use std::vec::Vec;

/// A flat profile on `[0, 10]`: `v1 = 1`, `v2 = 3` (only consistent with Linear; fine for
/// single-step hand checks).
fn flat() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    (vec![0.0, 10.0], vec![1.0, 1.0], vec![3.0, 3.0])
}

fn linear(settings: PvcSettings) -> PvcSettings {
    PvcSettings { interpolation: Interpolation::Linear, ..settings }
}

/// Rest-to-rest trapezoid in `b = v1²`: accelerate at `a` on `[0, 0.3]`, cruise, decelerate
/// on `[0.7, 1]`; `n` intervals. Returns the tables and the exact traversal time.
fn trapezoid(a: f64, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>, f64) {
    let s: Vec<f64> = (0..=n).map(|i| i as f64 / n as f64).collect();
    let b = |x: f64| 2.0 * a * x.min(0.3).min(1.0 - x).max(0.0);
    let v1: Vec<f64> = s.iter().map(|&x| b(x).sqrt()).collect();
    let v2: Vec<f64> = s
        .iter()
        .map(|&x| {
            if x < 0.3 {
                a
            } else if x < 0.7 {
                0.0
            } else {
                -a
            }
        })
        .collect();
    let vc = (0.6 * a).sqrt();
    (s, v1, v2, 2.0 * vc / a + 0.4 / vc)
}

/// One joint `τ = σ̈` (a double integrator): `β1 = 1`, `β2 = 0`, limits `±limit`.
fn double_integrator(pvc: &mut Pvc, p: &Profile<'_>, limit: f64) -> PvcOutput {
    pvc.step(p, &[1.0], &[0.0], &[-limit], &[limit])
}

/// Runs until finished or `max_steps`; returns (steps, outputs).
fn run(pvc: &mut Pvc, p: &Profile<'_>, limit: f64, max_steps: usize) -> (usize, Vec<PvcOutput>) {
    let mut out = Vec::new();
    while !pvc.finished() && out.len() < max_steps {
        out.push(double_integrator(pvc, p, limit));
    }
    (out.len(), out)
}

#[test]
fn saturation_follows_listing_d6() {
    let (s, v1, v2) = flat();
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let settings = linear(PvcSettings { alpha: 2.0, ..PvcSettings::default() });
    let mut pvc = Pvc::new(settings, (0.0, 10.0)).unwrap();
    // u = γ² v2 + α/2 (γ² v1² − σ̇²) = 3 + 1·(1 − 0.25) = 3.75
    pvc.set_state(1.0, 0.5, 1.0);
    let o = pvc.step(&p, &[1.0], &[0.0], &[-1.0], &[2.0]);
    assert_eq!((o.u, o.sigma_ddot, o.lower, o.upper), (3.75, 2.0, -1.0, 2.0));
    assert!(o.limits_active);
    assert_eq!((o.reason, o.limiting_joint), (Reason::SaturatedHigh, Some(0)));
    // β2 = 5 shifts the window to [−6, −3]: held at the upper bound −3
    pvc.set_state(1.0, 0.5, 1.0);
    let o = pvc.step(&p, &[1.0], &[5.0], &[-1.0], &[2.0]);
    assert_eq!((o.sigma_ddot, o.reason, o.limits_active), (2.0 - 5.0, Reason::SaturatedHigh, true));
    pvc.set_state(1.0, 0.5, 1.0);
    let o = pvc.step(&p, &[1.0], &[-5.0], &[-1.0], &[2.0]);
    assert_eq!((o.lower, o.upper, o.sigma_ddot, o.reason), (4.0, 7.0, 4.0, Reason::SaturatedLow));
    // inside [−1, 10]: σ̈ = u, not active
    pvc.set_state(1.0, 0.5, 1.0);
    let o = pvc.step(&p, &[1.0], &[0.0], &[-1.0], &[10.0]);
    assert_eq!((o.sigma_ddot, o.limits_active, o.reason), (3.75, false, Reason::Nominal));
}

/// Joint 0: `β1 = 0.01, β2 = 1.5, τ ∈ [−1, 1]` → `[−250, −50]`, hardness 0.01/2;
/// joint 1: `β1 = 1, β2 = 0, τ ∈ [−2, 2]` → `[−2, 2]`, hardness 1/4. Inverted: −2 > −50.
fn inverted_step(policy: BoundsPolicy) -> PvcOutput {
    let (s, v1, v2) = flat();
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let mut pvc =
        Pvc::new(linear(PvcSettings { bounds_policy: policy, ..PvcSettings::default() }), (0.0, 10.0)).unwrap();
    pvc.set_state(1.0, 1.0, 1.0);
    pvc.step(&p, &[0.01, 1.0], &[1.5, 0.0], &[-1.0, -2.0], &[1.0, 2.0])
}

#[test]
fn pass_through_hands_u_on_unsaturated_as_the_thesis() {
    let o = inverted_step(BoundsPolicy::PassThrough);
    assert_eq!((o.sigma_ddot, o.limits_active, o.reason), (3.0, false, Reason::BoundsInverted));
    assert!((o.upper + 50.0).abs() < 1e-12 && o.lower == -2.0);
}

#[test]
fn decelerate_takes_the_upper_bound() {
    let o = inverted_step(BoundsPolicy::Decelerate);
    assert!((o.sigma_ddot + 50.0).abs() < 1e-12);
    assert_eq!((o.limits_active, o.reason, o.limiting_joint), (true, Reason::BoundsInverted, Some(0)));
}

#[test]
fn hardest_joint_honours_the_joint_with_the_largest_relative_gain() {
    let o = inverted_step(BoundsPolicy::HardestJoint);
    assert_eq!((o.sigma_ddot, o.limits_active, o.limiting_joint), (-2.0, true, Some(1)));
}

/// A cruise at `σ̇ = 1` on a joint whose demand grows with speed: `β1 = 0.01`,
/// `β2 = 2 σ̇²`, `τ ∈ [−1, 1]`, plus a joint `τ = σ̈` within `±2`. At `σ̇ = 1` the bounds are
/// inverted (§4.7); the input of joint 0 is `0.01 σ̈ + 2 σ̇²`.
fn speed_dependent_run(policy: BoundsPolicy) -> Vec<(PvcOutput, f64)> {
    let (s, v1, v2) = (vec![0.0, 10.0], vec![1.0, 1.0], vec![0.0, 0.0]);
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let settings = PvcSettings { bounds_policy: policy, alpha: 1.0, ..PvcSettings::default() };
    let mut pvc = Pvc::new(settings, (0.0, 10.0)).unwrap();
    pvc.set_state(0.0, 1.0, 1.0);
    (0..200)
        .map(|_| {
            let b2 = 2.0 * pvc.sigma_dot() * pvc.sigma_dot();
            let o = pvc.step(&p, &[0.01, 1.0], &[b2, 0.0], &[-1.0, -2.0], &[1.0, 2.0]);
            (o, 0.01 * o.sigma_ddot + b2)
        })
        .collect()
}

#[test]
fn decelerate_recovers_feasibility_where_pass_through_does_not() {
    let thesis = speed_dependent_run(BoundsPolicy::PassThrough);
    assert!(thesis.iter().all(|(o, tau0)| o.reason == Reason::BoundsInverted && *tau0 > 1.0 + 0.9));
    let safe = speed_dependent_run(BoundsPolicy::Decelerate);
    assert_eq!(safe[0].0.reason, Reason::BoundsInverted);
    // after the first (braking) period every input is within its limits
    for (k, (o, tau0)) in safe.iter().enumerate().skip(1) {
        assert!(*tau0 <= 1.0 + 1e-12 && *tau0 >= -1.0, "step {k}: τ0 = {tau0}, {o:?}");
        assert!(o.sigma_ddot.abs() <= 2.0 + 1e-12, "step {k}: joint 1 out of limits, {o:?}");
        assert!(!o.lower.gt(&o.upper), "step {k}: still inverted");
    }
}

#[test]
fn gamma_decreases_by_eq_3_13_only_under_d7_conditions() {
    let (s, v1, v2) = flat();
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let settings = linear(PvcSettings { k: 50.0, integrator: Integrator::ForwardEuler, ..PvcSettings::default() });
    let mut pvc = Pvc::new(settings, (0.0, 10.0)).unwrap();
    // saturated (u = 3 > 2), γ v1 = 1 ≥ σ̇ = 0.5: γ̇ = 0.5·50·(0.5 − 1) = −12.5, γ = 1 − 0.05
    pvc.set_state(1.0, 0.5, 1.0);
    let o = pvc.step(&p, &[1.0], &[0.0], &[-1.0], &[2.0]);
    assert_eq!(o.reason, Reason::Scaling);
    assert!((pvc.gamma() - 0.95).abs() < 1e-15);
    // not saturated: γ unchanged
    pvc.set_state(1.0, 0.5, 1.0);
    pvc.step(&p, &[1.0], &[0.0], &[-1.0], &[10.0]);
    assert_eq!(pvc.gamma(), 1.0);
    // saturated but σ̇ > γ v1: unchanged
    pvc.set_state(1.0, 1.2, 1.0);
    let o = pvc.step(&p, &[1.0], &[0.0], &[-1.0], &[2.0]);
    assert_eq!((pvc.gamma(), o.reason), (1.0, Reason::SaturatedHigh));
    // v1 = 0: unchanged
    let (s0, z, v2z) = (vec![0.0, 10.0], vec![0.0, 0.0], vec![3.0, 3.0]);
    let pz = Profile::new(&s0, &z, &v2z).unwrap();
    pvc.set_state(1.0, 0.5, 1.0);
    pvc.step(&pz, &[1.0], &[0.0], &[-1.0], &[2.0]);
    assert_eq!(pvc.gamma(), 1.0);
}

#[test]
fn exact_gamma_update_is_the_exponential_of_eq_3_13() {
    let (s, v1, v2) = flat();
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let mut pvc = Pvc::new(linear(PvcSettings { k: 50.0, ..PvcSettings::default() }), (0.0, 10.0)).unwrap();
    pvc.set_state(1.0, 0.5, 1.0);
    pvc.step(&p, &[1.0], &[0.0], &[-1.0], &[2.0]);
    let expect = 0.5 + 0.5 * (-50.0f64 * 0.5 * 0.004).exp();
    assert!((pvc.gamma() - expect).abs() < 1e-15);
}

#[test]
fn forward_euler_matches_the_hand_unrolled_thesis_recurrence_bit_for_bit() {
    let (s, v1, v2, _) = trapezoid(1.0, 50);
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let (h, alpha, lim) = (0.004, 500.0, 0.8);
    let settings = linear(PvcSettings { h, alpha, integrator: Integrator::ForwardEuler, ..PvcSettings::default() });
    let mut pvc = Pvc::for_profile(settings, &p).unwrap();
    let (mut sigma, mut sd, mut cursor) = (0.0f64, 0.0f64, ProfileCursor::default());
    for k in 0..400 {
        let (a, b) = p.lookup(&mut cursor, sigma);
        let u = b + 0.5 * alpha * (a * a - sd * sd); // γ = 1
        let sdd = if u < -lim {
            -lim
        } else if u > lim {
            lim
        } else {
            u
        };
        let o = double_integrator(&mut pvc, &p, lim);
        assert_eq!(
            (o.sigma.to_bits(), o.sigma_dot.to_bits(), o.sigma_ddot.to_bits()),
            (sigma.to_bits(), sd.to_bits(), sdd.to_bits()),
            "step {k}"
        );
        sigma += h * sd;
        sd += h * sdd;
    }
    assert!(sigma > 0.3, "the run left the acceleration phase");
}

#[test]
fn exact_scheme_tracks_v1_and_ends_at_the_optimal_time() {
    let (s, v1, v2, t_star) = trapezoid(1.0, 100);
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let h = 0.004;
    let mut pvc = Pvc::for_profile(PvcSettings { h, ..PvcSettings::default() }, &p).unwrap();
    let (steps, out) = run(&mut pvc, &p, 100.0, 10_000);
    assert!(pvc.finished() && pvc.sigma() == 1.0);
    assert_eq!(out.last().unwrap().reason, Reason::Stopping);
    // the stopping period contains T*: (n − 1) h < T* ≤ n h
    assert!(steps as f64 * h >= t_star && (steps - 1) as f64 * h < t_star, "T = {} vs T* = {t_star}", steps as f64 * h);
    // σ̇² = b(σ) = v1(σ)² to rounding, across the breaks of a too (period-averaged v2)
    for o in &out {
        let b = o.sigma.min(0.3).min(1.0 - o.sigma).max(0.0) * 2.0;
        assert!((o.sigma_dot * o.sigma_dot - b).abs() <= 1e-12, "{o:?}");
        assert!(o.reason == Reason::Nominal || o.reason == Reason::Stopping);
    }
}

#[test]
fn narrow_limits_saturate_and_slow_the_path_and_k_scales_the_profile() {
    let (s, v1, v2, t_star) = trapezoid(1.0, 100);
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let mut free = Pvc::for_profile(PvcSettings::default(), &p).unwrap();
    let (n_free, _) = run(&mut free, &p, 0.5, 100_000);
    let t_free = n_free as f64 * 0.004;
    assert!(free.finished() && t_free > 1.2 * t_star, "T = {t_free} vs T* = {t_star}");
    let mut scaled = Pvc::for_profile(PvcSettings { k: 50.0, alpha: 20.0, ..PvcSettings::default() }, &p).unwrap();
    let (n, out) = run(&mut scaled, &p, 0.5, 100_000);
    assert!(scaled.finished() && n > 0);
    assert!(out.iter().any(|o| o.reason == Reason::SaturatedHigh || o.reason == Reason::Scaling));
    assert!(out.iter().any(|o| o.reason == Reason::Scaling));
    assert!(scaled.gamma() < 1.0);
    assert!(out.windows(2).all(|w| w[1].gamma <= w[0].gamma), "γ never increases");
}

#[test]
fn a_stall_short_of_sf_is_reported_and_held_at_rest() {
    // v1 = 1 but v2 = −1 and α = 0: at rest u = −1, no progress possible
    let (s, v1, v2) = (vec![0.0, 1.0], vec![1.0, 1.0], vec![-1.0, -1.0]);
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let settings = linear(PvcSettings { stall_steps: 10, ..PvcSettings::default() });
    let mut pvc = Pvc::for_profile(settings, &p).unwrap();
    pvc.set_state(0.5, 0.0, 1.0);
    let out: Vec<PvcOutput> = (0..12).map(|_| double_integrator(&mut pvc, &p, 10.0)).collect();
    assert!(out[..9].iter().all(|o| o.reason == Reason::Nominal));
    assert!(out[9..]
        .iter()
        .all(|o| o.reason == Reason::Stalled && o.sigma == 0.5 && o.sigma_dot == 0.0 && o.sigma_ddot == 0.0));
    assert!(pvc.stalled() && !pvc.finished());
}

#[test]
fn switched_off_holds_every_integrator() {
    let (s, v1, v2, _) = trapezoid(1.0, 20);
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let mut pvc = Pvc::for_profile(PvcSettings::default(), &p).unwrap();
    for _ in 0..50 {
        double_integrator(&mut pvc, &p, 10.0);
    }
    let sigma = pvc.sigma();
    pvc.set_enabled(false);
    for _ in 0..10 {
        let o = double_integrator(&mut pvc, &p, 10.0);
        assert_eq!((o.reason, o.sigma, o.sigma_dot, o.sigma_ddot), (Reason::Off, sigma, 0.0, 0.0));
    }
    pvc.set_enabled(true);
    let o = double_integrator(&mut pvc, &p, 10.0);
    assert_eq!((o.sigma, o.sigma_dot), (sigma, 0.0));
    assert!(o.sigma_ddot > 0.0);
}

#[test]
fn after_the_stopper_the_pvc_reports_stopped_at_sf() {
    let (s, v1, v2, _) = trapezoid(1.0, 20);
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let mut pvc = Pvc::for_profile(PvcSettings::default(), &p).unwrap();
    run(&mut pvc, &p, 100.0, 10_000);
    assert!(pvc.finished());
    let o = double_integrator(&mut pvc, &p, 100.0);
    assert_eq!((o.reason, o.sigma, o.sigma_dot, o.sigma_ddot), (Reason::Stopped, 1.0, 0.0, 0.0));
    pvc.reset();
    assert_eq!((pvc.sigma(), pvc.sigma_dot(), pvc.gamma(), pvc.finished()), (0.0, 0.0, 1.0, false));
}

#[test]
fn unusable_inputs_hold_the_last_bounds_and_latch_a_fault_stop() {
    let (s, v1, v2) = flat();
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let mut pvc = Pvc::new(linear(PvcSettings::default()), (0.0, 10.0)).unwrap();
    // before any usable input: σ̈ ≤ 0
    let o = pvc.step(&p, &[f64::NAN], &[0.0], &[-1.0], &[2.0]);
    assert_eq!((o.reason, o.sigma_ddot, o.upper), (Reason::InvalidInput, 0.0, 0.0));
    assert!(pvc.faulted());
    pvc.clear_fault();
    for _ in 0..200 {
        pvc.step(&p, &[1.0], &[0.0], &[-1.0], &[2.0]);
    }
    assert!(pvc.sigma_dot() > 0.5, "moving before the fault: σ̇ = {}", pvc.sigma_dot());
    for bad in [[f64::INFINITY, 0.0], [1.0, f64::NAN], [1.0, f64::NEG_INFINITY]] {
        let o = pvc.step(&p, &[bad[0]], &[bad[1]], &[-1.0], &[2.0]);
        // the last usable bounds are held, and the PVC brakes within them
        assert_eq!((o.reason, o.lower, o.upper), (Reason::InvalidInput, -1.0, 2.0));
        assert!((-1.0..0.0).contains(&o.sigma_ddot), "σ̈ = {}", o.sigma_ddot);
    }
    // valid input again: still braking until told to resume
    let o = pvc.step(&p, &[1.0], &[0.0], &[-1.0], &[2.0]);
    assert_eq!(o.reason, Reason::FaultStop);
    assert!(o.sigma_ddot < 0.0);
    let o = pvc.step(&p, &[1.0, 1.0], &[0.0], &[-1.0], &[2.0]);
    assert_eq!(o.reason, Reason::InvalidInput);
    let many = [1.0; MAX_DOF + 1];
    let o = pvc.step(&p, &many, &[0.0; MAX_DOF + 1], &[-1.0; MAX_DOF + 1], &[2.0; MAX_DOF + 1]);
    assert_eq!(o.reason, Reason::InvalidInput);
    for _ in 0..2000 {
        pvc.step(&p, &[1.0], &[0.0], &[-1.0], &[2.0]);
    }
    assert_eq!((pvc.sigma_dot(), pvc.speed_scale()), (0.0, 0.0), "at rest after the fault stop");
    let o = pvc.step(&p, &[1.0], &[0.0], &[-1.0], &[2.0]);
    assert_eq!((o.reason, o.sigma_ddot), (Reason::FaultStop, 0.0));
    pvc.clear_fault();
    for _ in 0..300 {
        pvc.step(&p, &[1.0], &[0.0], &[-1.0], &[2.0]);
    }
    assert_eq!(pvc.speed_scale(), 1.0);
    assert!(pvc.sigma_dot() > 0.5, "resumed: σ̇ = {}", pvc.sigma_dot());
}

#[test]
fn the_beta_filter_smooths_a_step_in_beta2() {
    let (s, v1, v2) = flat();
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let (h, t) = (0.004, 0.04);
    let settings = linear(PvcSettings { h, beta_filter_time_constant: Some(t), ..PvcSettings::default() });
    let mut pvc = Pvc::new(settings, (0.0, 10.0)).unwrap();
    let o = pvc.step(&p, &[1.0], &[0.0], &[-1.0], &[2.0]);
    assert_eq!(o.upper, 2.0);
    // β2 jumps to 1: the upper bound 2 − β2_filtered follows 2 − (1 − e^{−kh/T})
    for k in 1..=5 {
        let o = pvc.step(&p, &[1.0], &[1.0], &[-1.0], &[2.0]);
        let expect = 2.0 - (1.0 - (-(k as f64) * h / t).exp());
        assert!((o.upper - expect).abs() < 1e-12, "k = {k}: {} vs {expect}", o.upper);
    }
}

#[test]
fn settings_out_of_range_are_rejected_by_name() {
    let bad = |f: fn(&mut PvcSettings)| {
        let mut s = PvcSettings::default();
        f(&mut s);
        match s.validate() {
            Err(PvcError::InvalidSetting { name, .. }) => name,
            other => panic!("expected an error, got {other:?}"),
        }
    };
    assert_eq!(bad(|s| s.h = 0.0), "h");
    assert_eq!(bad(|s| s.h = f64::NAN), "h");
    assert_eq!(bad(|s| s.alpha = -1.0), "alpha");
    assert_eq!(bad(|s| s.k = f64::INFINITY), "k");
    assert_eq!(bad(|s| s.sfeps = f64::NAN), "sfeps");
    assert_eq!(bad(|s| s.beta1_tolerance = -1e-9), "beta1_tolerance");
    assert_eq!(bad(|s| s.beta_filter_time_constant = Some(0.0)), "beta_filter_time_constant");
    assert_eq!(bad(|s| s.stall_steps = 0), "stall_steps");
    assert_eq!(bad(|s| s.accel_limit = 0.0), "accel_limit");
    assert!(PvcSettings::default().validate().is_ok());
    assert_eq!(Pvc::new(PvcSettings::default(), (1.0, 1.0)).unwrap_err(), PvcError::InvalidRange { s0: 1.0, sf: 1.0 });
    let wide_eps = PvcSettings { sfeps: 2.0, ..PvcSettings::default() };
    assert!(matches!(Pvc::new(wide_eps, (0.0, 1.0)), Err(PvcError::InvalidSetting { name: "sfeps", .. })));
}

#[test]
fn squared_speed_interpolation_is_consistent_with_the_v1_table() {
    let (s, v1, v2) = (vec![0.0, 0.5, 1.0], vec![0.0, 2.0, 1.0], vec![9.0, 9.0, 9.0]);
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let mut pvc = Pvc::for_profile(PvcSettings::default(), &p).unwrap();
    // b = 0 → 4 on [0, 0.5]: at 0.25 b = 2, v2 = 4/(2·0.5) = 4; on [0.5, 1] b = 4 → 1: v2 = −3
    assert_eq!(pvc.profile_at(&p, 0.25), (2.0f64.sqrt(), 4.0, 2.0));
    assert_eq!(pvc.profile_at(&p, 0.75), (2.5f64.sqrt(), -3.0, 2.5));
    assert_eq!(pvc.profile_at(&p, 2.0), (1.0, 0.0, 1.0));
}

#[test]
fn thesis_scheme_stalls_within_one_over_alpha_of_a_rest_to_rest_end_and_reports_it() {
    // §4.4 "implementation issues": σ̇ reaches 0 before sf. At rest in the last interval
    // (b = 2a(sf − σ), v2 = −a) eq. 3.14 gives u = −a + α a (sf − σ) ≤ 0 within 1/α of sf.
    let (s, v1, v2, _) = trapezoid(1.0, 100);
    let p = Profile::new(&s, &v1, &v2).unwrap();
    for alpha in [0.0, 500.0] {
        let mut pvc = Pvc::for_profile(PvcSettings::thesis(alpha, 0.0), &p).unwrap();
        let (_, out) = run(&mut pvc, &p, 100.0, 2_000);
        let last = out.last().unwrap();
        assert!(!pvc.finished() && pvc.stalled(), "α = {alpha}");
        assert_eq!((last.reason, last.sigma_dot, last.sigma_ddot), (Reason::Stalled, 0.0, 0.0));
        assert!(last.sigma < 1.0 - 1e-3, "α = {alpha}: σ = {}", last.sigma);
        if alpha > 0.0 {
            assert!(1.0 - last.sigma <= 1.0 / alpha, "α = {alpha}: σ = {}", last.sigma);
        }
        assert!(out.iter().all(|o| o.sigma.is_finite() && o.sigma_dot >= 0.0 && o.sigma_ddot.is_finite()));
    }
}

#[test]
fn default_scheme_lands_exactly_at_sf_even_with_zero_sfeps() {
    let (s, v1, v2, _) = trapezoid(1.0, 100);
    let p = Profile::new(&s, &v1, &v2).unwrap();
    for alpha in [0.0, 500.0] {
        let mut pvc = Pvc::for_profile(PvcSettings { sfeps: 0.0, alpha, ..PvcSettings::default() }, &p).unwrap();
        let (_, out) = run(&mut pvc, &p, 100.0, 2_000);
        assert!(pvc.finished() && pvc.sigma() == 1.0, "α = {alpha}");
        // the last period starts within one period's braking of sf, slower than a·h
        let last = out.last().unwrap();
        assert!(last.sigma_dot <= 1.0 * 0.004 && last.reason == Reason::Stopping, "{last:?}");
    }
}

#[test]
fn landing_lets_a_slow_entry_reach_sf_where_eq_3_14_stops_short() {
    // trapezoid, last interval [0.99, 1]: b(0.992) = 2·0.008 = 0.016; enter at half speed
    let (s, v1, v2, _) = trapezoid(1.0, 100);
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let slow = 0.5 * 0.016f64.sqrt();
    for landing in [true, false] {
        let mut pvc =
            Pvc::for_profile(PvcSettings { terminal_landing: landing, ..PvcSettings::default() }, &p).unwrap();
        pvc.set_state(0.992, slow, 1.0);
        let (_, out) = run(&mut pvc, &p, 100.0, 5_000);
        if landing {
            // l = −σ̇²/(2d) = −0.004/0.016 = −0.25 > v2 = −1: brake only that much
            assert!((out[0].sigma_ddot + 0.25).abs() < 1e-12 && out[0].reason == Reason::Stopping, "{:?}", out[0]);
            assert!(pvc.finished() && pvc.sigma() == 1.0);
        } else {
            // eq. 3.14 brakes at v2 = −1 and comes to rest after σ̇²/2 = 0.002
            assert!(!pvc.finished() && pvc.stalled());
            assert!((pvc.sigma() - 0.994).abs() < 1e-12, "σ = {}", pvc.sigma());
        }
    }
}

#[test]
fn a_saturated_landing_stops_short_and_is_not_snapped_to_sf() {
    let (s, v1, v2, _) = trapezoid(1.0, 100);
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let mut pvc = Pvc::for_profile(PvcSettings::default(), &p).unwrap();
    pvc.set_state(0.992, 0.016f64.sqrt(), 1.0);
    // β1 = 1, β2 = 5, τ ∈ [−10, 0]: σ̈ ∈ [−15, −5], harder than the landing's −1
    let mut last = None;
    for _ in 0..50 {
        last = Some(pvc.step(&p, &[1.0], &[5.0], &[-10.0], &[0.0]));
    }
    // rest after b/(2·5) = 0.0016
    assert!(!pvc.finished() && (pvc.sigma() - 0.9936).abs() < 1e-12, "σ = {}", pvc.sigma());
    assert_eq!(last.unwrap().reason, Reason::Stalled);
}

/// `b = v1² = (π/T)² s (1 − s)` on 201 points, `T* = Σ 2Δs/(v1_i + v1_{i+1})` ≈ 11 s.
fn smooth_profile() -> (Vec<f64>, Vec<f64>, Vec<f64>, f64) {
    let c = std::f64::consts::PI / 11.0;
    let s: Vec<f64> = (0..=200).map(|i| i as f64 / 200.0).collect();
    let v1: Vec<f64> = s.iter().map(|&x| c * (x * (1.0 - x)).sqrt()).collect();
    let v2: Vec<f64> = s.iter().map(|&x| c * c * (1.0 - 2.0 * x) / 2.0).collect();
    let t_star = (1..s.len()).map(|i| 2.0 * (s[i] - s[i - 1]) / (v1[i] + v1[i - 1])).sum();
    (s, v1, v2, t_star)
}

/// Open loop on a double integrator with wide limits: `(T/T*, finished, stalled, σ_end, σ̇ at
/// the start of the last period)`.
fn open_loop(settings: PvcSettings) -> (f64, bool, bool, f64, f64) {
    let (s, v1, v2, t_star) = smooth_profile();
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let mut pvc = Pvc::for_profile(settings, &p).unwrap();
    let (mut k, mut last_sd) = (0usize, 0.0);
    while !pvc.finished() && !pvc.stalled() && k < 100_000 {
        last_sd = double_integrator(&mut pvc, &p, 10.0).sigma_dot;
        k += 1;
    }
    (k as f64 * settings.h / t_star, pvc.finished(), pvc.stalled(), pvc.sigma(), last_sd)
}

#[test]
fn default_scheme_ends_at_t_star_and_the_thesis_scheme_stalls_with_alpha() {
    let (_, _, _, t_star) = smooth_profile();
    for h in [0.004, 0.0005] {
        for alpha in [0.0, 500.0] {
            let (ratio, finished, _, sigma, last_sd) = open_loop(PvcSettings { h, alpha, ..PvcSettings::default() });
            assert!(finished && sigma == 1.0);
            // one period, plus the time the stopper saves on the last sfeps at the final
            // deceleration a = (π/11)² · 0.995 / 2: √(2 sfeps / a)
            let a = (std::f64::consts::PI / 11.0).powi(2) * 0.995 / 2.0;
            let saved = (2.0 * 1e-6 / a).sqrt();
            assert!((ratio - 1.0).abs() * t_star <= h + saved, "h = {h}, α = {alpha}: T/T* = {ratio}");
            // the last period starts at most a·h before the speed at sf − sfeps, √(2 a sfeps)
            assert!(last_sd <= (2.0 * a * 1e-6).sqrt() + a * h, "h = {h}: ends at σ̇ = {last_sd}");
        }
        let (_, finished, stalled, sigma, _) = open_loop(PvcSettings { h, ..PvcSettings::thesis(500.0, 0.0) });
        assert!(!finished && stalled && 1.0 - sigma < 1.0 / 500.0, "h = {h}: σ = {sigma}");
    }
}

/// The table in the module docs of `pvc.rs`:
/// `cargo test -p pvc-core --lib scheme_comparison_table -- --ignored --nocapture`.
#[test]
#[ignore = "prints a table for the docs"]
fn scheme_comparison_table() {
    let euler = PvcSettings { integrator: Integrator::ForwardEuler, alpha: 500.0, ..PvcSettings::default() };
    let linear = PvcSettings { interpolation: Interpolation::Linear, alpha: 500.0, ..PvcSettings::default() };
    let rows = [
        ("thesis(0, 0)", PvcSettings::thesis(0.0, 0.0)),
        ("thesis(500, 0)", PvcSettings::thesis(500.0, 0.0)),
        ("default, Euler, α = 500", euler),
        ("default, Linear, α = 500", linear),
        ("default (α = 0)", PvcSettings::default()),
        ("default, α = 500", PvcSettings { alpha: 500.0, ..PvcSettings::default() }),
    ];
    std::println!("| settings | h (ms) | T/T* | end |\n|---|---|---|---|");
    for h in [0.004, 0.0005] {
        for (name, st) in rows {
            let (ratio, finished, _, sigma, sd) = open_loop(PvcSettings { h, ..st });
            let end = if finished {
                std::format!("at sf, σ̇ = {sd:.1e}/s in the last period")
            } else {
                std::format!("stalled at σ = {sigma:.6}")
            };
            std::println!("| {name} | {} | {ratio:.4} | {end} |", h * 1e3);
        }
    }
}

#[test]
fn hardest_joint_ignores_a_joint_that_sigma_ddot_barely_moves() {
    // joint 0 reverses: β1 = 1e-4 (above the tolerance), β2 = 0.2 > τmax = 0.1, so its window
    // is [(−0.1 − 0.2)/1e-4, (0.1 − 0.2)/1e-4] = [−3000, −1000]; joint 1 (τ = σ̈, |τ| ≤ 2)
    // needs σ̈ ≥ −2. Inverted. σ̈ hardly changes joint 0's input (1e-4 per unit).
    let (s, v1, v2) = flat();
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let step = |policy: BoundsPolicy| {
        let mut pvc =
            Pvc::new(linear(PvcSettings { bounds_policy: policy, ..PvcSettings::default() }), (0.0, 10.0)).unwrap();
        pvc.set_state(1.0, 1.0, 1.0);
        pvc.step(&p, &[1e-4, 1.0], &[0.2, 0.0], &[-0.1, -2.0], &[0.1, 2.0])
    };
    let hard = step(BoundsPolicy::HardestJoint);
    assert_eq!((hard.sigma_ddot, hard.limiting_joint, hard.reason), (-2.0, Some(1), Reason::BoundsInverted));
    // Decelerate commands σ̈max = −1000: the path comes to rest inside the period, so the
    // acceleration applied over it is −σ̇/h = −250
    let brake = step(BoundsPolicy::Decelerate);
    assert!((brake.upper + 1000.0).abs() < 1e-9 && brake.limiting_joint == Some(0), "{brake:?}");
    assert_eq!(brake.sigma_ddot, -1.0 / 0.004);
    assert_eq!(Reason::BoundsInverted.to_string(), "bounds_inverted");
}

/// A PVC on `p` at `σ = 0` moving at `σ̇ = 1`.
fn moving_at_full_speed(p: &Profile<'_>) -> Pvc {
    let mut pvc = Pvc::for_profile(PvcSettings::default(), p).unwrap();
    pvc.set_state(0.0, 1.0, 1.0);
    pvc
}

/// A constant profile `v1 = 1`, `v2 = 0` (consistent) and a double integrator with wide
/// limits: an override of 0.5 ramps the speed down at `override_rate` and holds it at exactly
/// 0.5 (the tracking command lands on `κ v1` each period, unsaturated).
#[test]
fn a_speed_override_scales_the_path_speed_exactly() {
    let (s, v1, v2) = (vec![0.0, 100.0], vec![1.0, 1.0], vec![0.0, 0.0]);
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let mut pvc = moving_at_full_speed(&p);
    pvc.set_speed_override(0.5);
    // 0.5 / (2/s · 0.004 s) = 62.5 periods of ramp
    for k in 0..100 {
        let o = pvc.step(&p, &[1.0], &[0.0], &[-100.0], &[100.0]);
        assert!(o.sigma_ddot <= 0.0, "period {k}");
    }
    assert_eq!(pvc.speed_scale(), 0.5);
    assert!((pvc.sigma_dot() - 0.5).abs() < 1e-12, "σ̇ = {}", pvc.sigma_dot());
    let o = pvc.step(&p, &[1.0], &[0.0], &[-100.0], &[100.0]);
    assert_eq!((o.reason, o.sigma_ddot.abs() < 1e-9), (Reason::Nominal, true));
}

/// Override 0: brakes to rest, then holds with [`Reason::Paused`] and never reports a stall;
/// back to 1 it leaves the rest point again.
#[test]
fn an_override_of_zero_pauses_without_stalling_and_one_resumes() {
    let (s, v1, v2) = (vec![0.0, 100.0], vec![1.0, 1.0], vec![0.0, 0.0]);
    let p = Profile::new(&s, &v1, &v2).unwrap();
    let mut pvc = moving_at_full_speed(&p);
    pvc.set_speed_override(0.0);
    for _ in 0..200 {
        pvc.step(&p, &[1.0], &[0.0], &[-100.0], &[100.0]);
    }
    let sigma = pvc.sigma();
    for _ in 0..100 {
        let o = pvc.step(&p, &[1.0], &[0.0], &[-100.0], &[100.0]);
        assert_eq!((o.reason, o.sigma, o.sigma_dot), (Reason::Paused, sigma, 0.0));
    }
    assert!(!pvc.stalled());
    pvc.set_speed_override(1.0);
    for _ in 0..200 {
        pvc.step(&p, &[1.0], &[0.0], &[-100.0], &[100.0]);
    }
    assert!((pvc.sigma_dot() - 1.0).abs() < 1e-12, "σ̇ = {}", pvc.sigma_dot());
}
