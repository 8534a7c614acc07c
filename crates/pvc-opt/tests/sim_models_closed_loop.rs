//! Every model's closed loop on a real solved profile (`sim_models_cases`): without model
//! error each follows its profile in the optimiser's time (T/T* within 0.5 %) with the inputs
//! within their limits whenever the PVC's bounds are consistent; with a plant 20 % heavier
//! than planned the path is still followed and the run is slower. The table is printed by
//! `cargo run --release -p pvc-opt --example simulate_models`.

mod sim_models_cases;

use pvc_core::closed_loop::Outcome;
use pvc_core::pvc::Reason;
use sim_models_cases::{run, Case, Model, Row, Setup};

fn setup() -> &'static Setup {
    static SETUP: std::sync::OnceLock<Setup> = std::sync::OnceLock::new();
    SETUP.get_or_init(|| sim_models_cases::setup(300))
}

fn case(model: Model, k: f64) -> Row {
    let name = format!("{model:?}, k={k}");
    let row = run(setup(), &Case { name, model, pvc: sim_models_cases::pvc(500.0, k) });
    println!("{}", sim_models_cases::table(std::slice::from_ref(&row)));
    row
}

fn ratio(r: &Row) -> f64 {
    r.metrics.time_ratio.unwrap_or(f64::INFINITY)
}

#[test]
fn nominal_runs_follow_their_profiles_in_the_optimisers_time_with_inputs_within_limits() {
    // measured T/T* 0.9999, 1.0006, 1.0022; joint errors 1.92, 1.35, 0.79 mrad. The linear
    // model's error depends on the grid: 0.72 mrad on the uniform grid refined by the old
    // solve, 1.35 mrad on the path-driven grid and on a plain uniform 300 (its profile's s̈
    // steps are sharper); 1.5 mrad is a regression bound on the PD's tracking (ω = 20 rad/s).
    // The joint limits' error is not the tracking's but one braking period's: q3 reverses on
    // its acceleration limit (f'₃ = 0 at s ≈ 0.7272, where the profile meets q3's critical
    // point f''₃ b = q̈max exactly), so the PD's feedback (K_P e₃ ≈ 0.02 rad/s²) leaves q3 no
    // σ̈ and the bounds invert (thesis §4.7). Decelerate holds q3's upper bound ≈ −0.06/β1₃
    // for the first period past the reversal, q2 saturates and keeps a speed error ė₀ the PD
    // absorbs as e ≈ ė₀/(e ω). β1₃ there is the sampling phase's: at h = 4 ms β1₃ = 0.0068,
    // σ̈ = −8.9, q2 at 8.6× its limit, ė₀ = 0.096 rad/s, 1.92 mrad (before the chord caps, on
    // the same arc: 0.031, −1.6, 0.30 mrad); over h = 3.90…4.10 ms both profiles give
    // 0.3…8 mrad. Inputs within limits whenever the bounds are consistent is asserted below.
    for (model, max_error) in [
        (Model::JointLimits { heavier: 1.0 }, 2.5e-3),
        (Model::Linear { heavier: 1.0 }, 1.5e-3),
        (Model::TwoLink { heavier: 1.0, friction: false, noise: false }, 1.5e-3),
    ] {
        let r = case(model, 0.0);
        let m = &r.metrics;
        assert_eq!(m.outcome, Some(Outcome::ReachedEnd), "{model:?}");
        assert!((ratio(&r) - 1.0).abs() < 0.005, "{model:?}: T/T* = {}", ratio(&r));
        assert!(r.max_input_ratio_consistent <= 1.0 + 1e-9, "{model:?}: τ/τmax {}", r.max_input_ratio_consistent);
        assert!(m.max_joint_error < max_error, "{model:?}: joint error {} rad", m.max_joint_error);
        // bounds invert only for a few periods, where a joint's f' crosses 0 with its
        // acceleration on the limit (thesis §4.7): measured 4, 5, 0 of ~800
        let inverted = m.count(Reason::BoundsInverted);
        assert!(inverted * 100 <= m.steps, "{model:?}: {inverted} of {} periods inverted", m.steps);
    }
    let kinematic = case(Model::JointLimits { heavier: 1.0 }, 0.0);
    let speed = kinematic.max_speed_ratio.unwrap();
    // the speed limits bind on this path and hold in closed loop (measured 1.00013: the
    // profile rides q2's limit, which the PVC holds only by following it)
    println!("joint limits: max |q̇|/q̇max = {speed}");
    assert!(speed <= 1.0 + 1e-3, "joint speeds up to {speed} of their limits");
    let arm = case(Model::TwoLink { heavier: 1.0, friction: false, noise: false }, 0.0);
    assert!(arm.metrics.max_tcp_error_mm.unwrap() < 0.5, "tip error {:?} mm", arm.metrics.max_tcp_error_mm);
}

#[test]
fn a_plant_20_percent_heavier_is_followed_more_slowly_instead_of_leaving_the_path() {
    // measured (α = 500, k = 50): T/T* 1.099, 1.188, 1.249; joint errors 1.8, 27, 6.5 mrad
    // (the linear run's error comes from one episode of inverted bounds at s ≈ 0.15 where
    // the reference brakes faster than the heavier plant can); tip error 5.2 mm
    for (model, max_error) in [
        (Model::JointLimits { heavier: 1.2 }, 3e-3),
        (Model::Linear { heavier: 1.2 }, 35e-3),
        (Model::TwoLink { heavier: 1.2, friction: false, noise: false }, 10e-3),
    ] {
        let r = case(model, 50.0);
        let m = &r.metrics;
        assert_eq!(m.outcome, Some(Outcome::ReachedEnd), "{model:?}");
        assert!(ratio(&r) > 1.05, "{model:?}: T/T* = {} — not slower than planned", ratio(&r));
        assert!(m.final_gamma < 0.95, "{model:?}: γ = {} — the profile was not scaled down", m.final_gamma);
        assert!(m.max_joint_error < max_error, "{model:?}: joint error {} rad", m.max_joint_error);
        assert!(r.max_input_ratio_consistent <= 1.0 + 1e-9, "{model:?}: τ/τmax {}", r.max_input_ratio_consistent);
    }
}

#[test]
fn the_arm_with_unmodelled_friction_is_slower_and_the_noisy_arm_is_on_time() {
    // friction the controller does not know takes torque the profile counted on: measured
    // T/T* 1.070, joint error 16 mrad, tip error 5.7 mm (the PD's stiffness, ω = 20 rad/s,
    // against M⁻¹ τ_friction); noise (0.1 mrad, 1 mrad/s): T/T* 1.0022, 0.77 mrad
    let friction = case(Model::TwoLink { heavier: 1.0, friction: true, noise: false }, 50.0);
    assert!(friction.metrics.reached_end() && ratio(&friction) > 1.02, "T/T* = {}", ratio(&friction));
    assert!(friction.metrics.max_joint_error < 25e-3, "joint error {} rad", friction.metrics.max_joint_error);
    assert!(friction.max_input_ratio_consistent <= 1.0 + 1e-9);
    let noisy = case(Model::TwoLink { heavier: 1.0, friction: false, noise: true }, 0.0);
    assert!(noisy.metrics.reached_end() && (ratio(&noisy) - 1.0).abs() < 0.005, "T/T* = {}", ratio(&noisy));
    assert!(noisy.metrics.max_joint_error < 1.5e-3, "joint error {} rad", noisy.metrics.max_joint_error);
    assert!(noisy.max_input_ratio_consistent <= 1.0 + 1e-9);
}

#[test]
fn without_profile_scaling_the_heavier_double_integrators_lag_far_behind() {
    // k = 0 keeps asking for the planned acceleration: the joints lag (measured 52 mrad
    // against 1.8 mrad with k = 50)
    let (scaled, unscaled) =
        (case(Model::JointLimits { heavier: 1.2 }, 50.0), case(Model::JointLimits { heavier: 1.2 }, 0.0));
    assert!(unscaled.metrics.max_joint_error > 10.0 * scaled.metrics.max_joint_error);
}

#[test]
fn measurement_noise_is_seeded_and_the_noisy_run_still_follows_the_path() {
    use pvc_core::closed_loop::{LoopSettings, NullSink};
    use pvc_opt::models::AccelerationLimits;
    use pvc_opt::sim_models::{joint_limits_loop, NoiseSpec, SimOptions};
    let solved = &setup().joint_limits;
    let limits = AccelerationLimits::symmetric(sim_models_cases::QDD_MAX.to_vec()).unwrap();
    let t_star = solved.solution.traversal_time;
    let noisy = |seed| {
        let options = SimOptions {
            noise: Some(NoiseSpec { std_q: vec![1e-4; 3], std_qd: vec![1e-3; 3], seed }),
            loop_settings: LoopSettings { t_max: 10.0 * t_star, t_star: Some(t_star), ..LoopSettings::default() },
            ..SimOptions::default()
        };
        let (path, profile) = (solved.path.as_ref(), solved.solution.profile().unwrap());
        let none = None::<sim_models_cases::NoKinematics>;
        let pvc = sim_models_cases::pvc(500.0, 50.0);
        joint_limits_loop(&path, profile, pvc, &limits, &[1.0; 3], none, &options).unwrap().run(&mut NullSink)
    };
    let (a, b, c) = (noisy(1), noisy(1), noisy(2));
    assert_eq!(a, b);
    assert_ne!(a, c);
    assert!(a.reached_end() && a.max_joint_error < 2e-3, "{a:?}");
}

#[test]
fn a_model_of_the_wrong_size_is_refused_with_a_message() {
    use pvc_opt::models::AccelerationLimits;
    use pvc_opt::sim_models::{joint_limits_loop, SimModelError, SimOptions};
    let solved = &setup().joint_limits;
    let (path, profile) = (solved.path.as_ref(), solved.solution.profile().unwrap());
    let limits = AccelerationLimits::symmetric(vec![1.0; 3]).unwrap();
    let none = None::<sim_models_cases::NoKinematics>;
    let pvc = sim_models_cases::pvc(0.0, 0.0);
    let Err(e) = joint_limits_loop(&path, profile, pvc, &limits, &[1.0; 2], none, &SimOptions::default()) else {
        panic!("two gain factors for three joints accepted");
    };
    assert!(matches!(e, SimModelError::Plant(_)), "{e:?}");
    assert_eq!(e.to_string(), "plant: expected 3 joints (1..=12), got 2");
}
