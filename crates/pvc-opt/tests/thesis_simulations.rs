//! The thesis's simulations (§4.6) on our IRB140 example path with the optimal profile from
//! `pvc-opt`, asserting the qualitative results and the ratios to beat. The numbers are in
//! `docs/simulations.md` (printed by `examples/simulate_irb140.rs`).

mod sims;

use pvc_core::closed_loop::Outcome;
use pvc_core::pvc::PvcSettings;
use sims::{our_pvc, run, Case, Row, Setup, SIM4_ERROR};

fn ratio(r: &Row) -> f64 {
    r.metrics.time_ratio.unwrap_or(f64::INFINITY)
}

fn t(r: &Row) -> f64 {
    r.metrics.traversal_time
}

/// The fitted path and both profiles, solved once for all tests of this file (300 intervals).
fn setup() -> &'static Setup {
    static SETUP: std::sync::OnceLock<Setup> = std::sync::OnceLock::new();
    SETUP.get_or_init(|| sims::setup(300))
}

fn ours(setup: &Setup) -> Vec<Row> {
    sims::thesis_cases(our_pvc).iter().map(|c| run(setup, c)).collect()
}

#[test]
fn thesis_simulations_show_the_qualitative_results_and_beat_the_thesis_ratios() {
    let setup = setup();
    let rows = ours(setup);
    println!("{}", sims::table(&rows));
    let [s1, s2, s3, s4, s5] = [&rows[0], &rows[1], &rows[2], &rows[3], &rows[4]];
    for r in &rows {
        assert_eq!(r.metrics.outcome, Some(Outcome::ReachedEnd), "{}", r.name);
    }

    // α > 0 recovers the speed lost at α = 0
    assert!(t(s2) < t(s1), "Sim 2 {} s vs Sim 1 {} s", t(s2), t(s1));

    // k > 0 scales the profile down (γ < 1) and never speeds up; with the model error of
    // Simulation 4 it slows down markedly against k = 0
    assert!(s3.metrics.final_gamma < 1.0 && t(s3) >= t(s2) - 0.004);
    let s4_k0 = &run(setup, &Case::new("Sim 4 with k=0", our_pvc(500.0, 0.0, 0.004), SIM4_ERROR));
    assert!(t(s4) > t(s4_k0) + 0.1, "k=50: {} s, k=0: {} s", t(s4), t(s4_k0));
    assert!(s4.metrics.final_gamma < 0.9);

    // with model error the path is still followed with mm-level TCP error, at a cost in time
    let tcp = |r: &Row| r.metrics.max_tcp_error_mm.unwrap();
    assert!(tcp(s4) < 2.0 && tcp(s4) > 2.0 * tcp(s3), "Sim 4 {} mm, Sim 3 {} mm", tcp(s4), tcp(s3));
    assert!(ratio(s4) > 1.1);
    for r in [s1, s2, s3, s5] {
        assert!(tcp(r) < 0.5, "{}: {} mm", r.name, tcp(r));
    }

    // with the accurate integrator the runs with internal feedback end within 0.5 % of T*
    for r in [s2, s3, s5] {
        assert!((ratio(r) - 1.0).abs() < 0.005, "{}: T/T* = {}", r.name, ratio(r));
    }
    // faster sampling follows the profile more closely
    assert!(tcp(s5) < tcp(s2));

    // the thesis's ratios 1.029, 1.025, 1.052, 1.27 (its own path) are beaten
    for (r, thesis) in [(s1, 1.029), (s2, 1.025), (s3, 1.052), (s4, 1.27)] {
        assert!(ratio(r) < thesis, "{}: {} vs the thesis's {thesis}", r.name, ratio(r));
    }
}

#[test]
fn exact_integration_follows_the_profile_and_arrives_at_rest_where_forward_euler_does_not() {
    let setup = setup();
    let with = |integrator| {
        let pvc = PvcSettings { integrator, ..our_pvc(0.0, 0.0, 0.004) };
        run(setup, &Case::new(format!("Sim 1, {integrator:?}"), pvc, [1.0; 6]))
    };
    let euler = with(pvc_core::pvc::Integrator::ForwardEuler);
    let exact = with(pvc_core::pvc::Integrator::ExactConstantAcceleration);
    println!("{}", sims::table(&[euler.clone(), exact.clone()]));
    assert!(euler.metrics.reached_end() && exact.metrics.reached_end());
    // without internal feedback nothing corrects the integration error: forward Euler drifts
    // off the nominal profile and the PVC has to saturate to hold it, exact integration
    // follows it (saturating only where the feedback pushes an input over its limit) ...
    let share = |r: &Row| r.metrics.limits_active_share;
    assert!(share(&exact) < 0.5 * share(&euler), "limits active: exact {} vs Euler {}", share(&exact), share(&euler));
    assert!((ratio(&exact) - 1.0).abs() < 0.01, "exact T/T* = {}", ratio(&exact));
    // ... and arrives at sf closer to rest (the profile ends at rest)
    assert!(
        exact.sigma_dot_at_stop < euler.sigma_dot_at_stop,
        "σ̇ at sf: exact {} vs Euler {}",
        exact.sigma_dot_at_stop,
        euler.sigma_dot_at_stop
    );
}

#[test]
fn every_bounds_policy_finishes_under_heavy_noise_with_inputs_near_their_limits() {
    let setup = setup();
    let rows: Vec<Row> =
        sims::policy_cases().iter().filter(|c| !c.name.contains("β filter")).map(|c| run(setup, c)).collect();
    println!("{}", sims::table(&rows));
    for r in &rows {
        assert!(r.metrics.reached_end(), "{}", r.name);
        assert!(r.metrics.max_tcp_error_mm.unwrap() < 3.0, "{}", r.name);
    }
    // without the filter, τ leaves its limits only in periods with inverted bounds
    for r in &rows {
        let inverted = r.metrics.count(pvc_core::pvc::Reason::BoundsInverted);
        assert!(
            inverted > 0 || r.max_input_ratio <= 1.0 + 1e-9,
            "{}: τ/τmax {} with no inversion",
            r.name,
            r.max_input_ratio
        );
    }
}
