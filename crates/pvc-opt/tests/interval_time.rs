//! The time along one interval with `s̈` linear in `s` (`pvc_opt::interval_time`) against
//! Gauss–Legendre quadrature and closed forms, over rest ends, tiny `δ` of both signs around
//! the series switch, large `δ`, and the profiles that cannot be traversed.

mod quadrature;

use pvc_opt::interval_time::{IntervalError, QuadraticInterval};

/// `b` at the ends, rest included.
const ENDS: [f64; 5] = [0.0, 1e-4, 0.3, 1.0, 4.0];

/// `x = √(Δs |δ|) / (√b_k + √b_{k+1})`: tiny (the series, both sides of its switch at 1e-3),
/// moderate, and close to the stall at `x = 1` for `δ > 0`.
const X_CONVEX: [f64; 9] = [1e-12, 1e-7, 9.99e-4, 1.001e-3, 0.01, 0.2, 0.5, 0.9, 0.99];

/// For `δ < 0` also far beyond 1 (a strongly concave `b`).
const X_CONCAVE: [f64; 12] = [1e-12, 1e-7, 9.99e-4, 1.001e-3, 0.01, 0.2, 0.5, 0.9, 0.99, 3.0, 30.0, 1e3];

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Every `(Δs, b_k, b_{k+1}, δ)` of the grid that can be traversed.
fn cases() -> Vec<(f64, f64, f64, f64)> {
    let mut out = Vec::new();
    for ds in [0.01, 1.0] {
        for b0 in ENDS {
            for b1 in ENDS {
                let sum = b0.sqrt() + b1.sqrt();
                if sum == 0.0 {
                    continue;
                }
                let delta = |x: f64| (x * sum).powi(2) / ds;
                out.extend(X_CONVEX.iter().map(|&x| (ds, b0, b1, delta(x))));
                out.extend(X_CONCAVE.iter().map(|&x| (ds, b0, b1, -delta(x))));
            }
        }
    }
    out
}

#[test]
fn quadrature_reference_integrates_the_linear_profile_exactly() {
    // the reference against the closed form of δ = 0, so that it can be trusted below
    for (b0, b1) in [(0.0_f64, 1.0_f64), (1.0, 0.0), (0.3, 4.0), (1e-4, 1.0)] {
        let exact = 2.0 * 0.5 / (b0.sqrt() + b1.sqrt());
        assert!(relative(quadrature::duration(0.5, b0, b1, 0.0), exact) < 1e-14);
    }
}

#[test]
fn interval_time_matches_quadrature_over_rest_ends_and_all_sizes_of_delta() {
    let mut worst = (0.0, (0.0, 0.0, 0.0, 0.0));
    for (ds, b0, b1, delta) in cases() {
        let q = QuadraticInterval::new(ds, b0, b1, delta).unwrap_or_else(|e| panic!("{ds} {b0} {b1} {delta}: {e:?}"));
        let err = relative(q.duration(), quadrature::duration(ds, b0, b1, delta));
        if err > worst.0 {
            worst = (err, (ds, b0, b1, delta));
        }
    }
    assert!(worst.0 <= 1e-12, "largest relative error {:e} at (Δs, b_k, b_k+1, δ) = {:?}", worst.0, worst.1);
}

#[test]
fn zero_delta_is_the_linear_formula_bit_for_bit() {
    for (ds, b0, b1) in [(0.01, 0.0, 1.0), (1.0, 0.3, 4.0), (0.37, 1e-4, 1e-4), (2.0, 4.0, 0.0)] {
        let q = QuadraticInterval::new(ds, b0, b1, 0.0).unwrap();
        assert_eq!(q.duration(), 2.0 * ds / (b0.sqrt() + b1.sqrt()));
    }
}

#[test]
fn time_across_the_series_switch_is_continuous() {
    // just below and above x = 1e-3 the series and the closed form agree to round-off
    let (ds, b0, b1) = (0.2, 0.7_f64, 1.3_f64);
    let sum = b0.sqrt() + b1.sqrt();
    for sign in [1.0, -1.0] {
        let at = |x: f64| QuadraticInterval::new(ds, b0, b1, sign * (x * sum).powi(2) / ds).unwrap().duration();
        let (below, above) = (at(1e-3 * (1.0 - 1e-12)), at(1e-3 * (1.0 + 1e-12)));
        assert!(relative(below, above) < 1e-15, "sign {sign}: {below} vs {above}");
    }
}

#[test]
fn rest_at_both_ends_with_falling_acceleration_takes_pi_sqrt_ds_over_delta() {
    // b = Δs |δ| σ (1 − σ): simple harmonic motion over half a period
    for (ds, delta) in [(1.0, -4.0), (0.01, -3.0), (2.5, -1e-6)] {
        let q = QuadraticInterval::new(ds, 0.0, 0.0, delta).unwrap();
        let exact = std::f64::consts::PI * (ds / -delta).sqrt();
        assert!(relative(q.duration(), exact) < 1e-15, "{ds} {delta}");
    }
}

#[test]
fn a_perfect_square_profile_has_its_logarithmic_time() {
    // b = c (σ* − σ)² with σ* = 2 (ṡ falls linearly in s): Δt = Δs ln(σ*/(σ* − 1)) / √c
    let (ds, c) = (0.5, 3.0);
    let (b0, b1) = (4.0 * c, c);
    // b(σ) = (1 − σ) b0 + σ b1 − Δs δ σ (1 − σ) with Δs δ = c
    let q = QuadraticInterval::new(ds, b0, b1, c / ds).unwrap();
    let exact = ds * 2.0_f64.ln() / c.sqrt();
    assert!(relative(q.duration(), exact) < 1e-15);
}

#[test]
fn time_to_a_point_matches_quadrature_and_inverts_to_the_point() {
    let sigmas = [1e-12, 1e-6, 0.01, 0.3, 0.5, 0.77, 0.999, 1.0 - 1e-9];
    let mut worst_time = 0.0_f64;
    let mut worst_inverse = 0.0_f64;
    for (ds, b0, b1, delta) in cases() {
        let q = QuadraticInterval::new(ds, b0, b1, delta).unwrap();
        for &sigma in &sigmas {
            let t = q.time_to(sigma);
            worst_time = worst_time.max(relative(t, quadrature::time_to(ds, b0, b1, delta, sigma)));
            let back = q.fraction_at(t);
            worst_inverse = worst_inverse.max(relative(back, sigma));
        }
        assert_eq!(q.time_to(0.0), 0.0);
        assert_eq!(q.time_to(1.0), q.duration());
        assert_eq!(q.fraction_at(0.0), 0.0);
        assert_eq!(q.fraction_at(q.duration()), 1.0);
    }
    assert!(worst_time <= 1e-12, "time to a point: largest relative error {worst_time:e}");
    assert!(worst_inverse <= 1e-13, "inverse: largest relative error in σ {worst_inverse:e}");
}

#[test]
fn time_to_a_point_is_increasing() {
    for (ds, b0, b1, delta) in cases() {
        let q = QuadraticInterval::new(ds, b0, b1, delta).unwrap();
        let mut last = 0.0;
        for i in 1..=200 {
            let t = q.time_to(i as f64 / 200.0);
            assert!(t > last, "{ds} {b0} {b1} {delta} at σ = {}", i as f64 / 200.0);
            last = t;
        }
    }
}

#[test]
fn speed_and_acceleration_follow_the_profile() {
    // b(σ) in the brief's form, s̈ = a_k + (σ − ½) δ, and db/ds = 2 s̈ by central differences
    let (ds, b0, b1, delta) = (0.4, 0.5, 2.0, -3.0);
    let q = QuadraticInterval::new(ds, b0, b1, delta).unwrap();
    let a_mean = (b1 - b0) / (2.0 * ds);
    for i in 0..=10 {
        let sigma = i as f64 / 10.0;
        let b = (1.0 - sigma) * b0 + sigma * b1 + ds * (sigma * sigma - sigma) * delta;
        assert!((q.b_at(sigma) - b).abs() < 1e-15);
        assert!((q.speed_at(sigma) - b.sqrt()).abs() < 1e-15);
        assert!((q.acceleration_at(sigma) - (a_mean + (sigma - 0.5) * delta)).abs() < 1e-14);
        let h = 1e-6;
        let slope = (q.b_at(sigma + h) - q.b_at(sigma - h)) / (2.0 * h * ds);
        assert!((slope - 2.0 * q.acceleration_at(sigma)).abs() < 1e-8);
    }
}

#[test]
fn profiles_that_cannot_be_traversed_are_errors() {
    // rest at both ends without a falling s̈
    assert_eq!(QuadraticInterval::new(1.0, 0.0, 0.0, 0.0), Err(IntervalError::Stall));
    assert_eq!(QuadraticInterval::new(1.0, 0.0, 0.0, 2.0), Err(IntervalError::Stall));
    // b = 1 − 10 σ (1 − σ) dips to −1.5 at σ = ½
    let Err(IntervalError::ZeroSpeed { sigma, b_min }) = QuadraticInterval::new(1.0, 1.0, 1.0, 10.0) else {
        panic!("a negative b between the nodes is accepted")
    };
    assert!((sigma - 0.5).abs() < 1e-15 && (b_min + 1.5).abs() < 1e-15, "{sigma} {b_min}");
    // b = (1 − 2σ)² touches zero at σ = ½: infinite time
    let Err(IntervalError::ZeroSpeed { sigma, b_min }) = QuadraticInterval::new(1.0, 1.0, 1.0, 4.0) else {
        panic!("a profile touching zero is accepted")
    };
    assert!((sigma - 0.5).abs() < 1e-15 && b_min.abs() < 1e-15);
    // from rest with s̈(0) = 0: b = σ², ṡ ∝ s − s_k never leaves
    assert_eq!(QuadraticInterval::new(1.0, 0.0, 1.0, 1.0), Err(IntervalError::ZeroSpeed { sigma: 0.0, b_min: 0.0 }));
    for bad in [(0.0, 1.0, 1.0, 1.0), (1.0, -1.0, 1.0, 0.5), (1.0, 1.0, 1.0, f64::NAN), (10.0, 1.0, 1.0, 1e308)] {
        assert_eq!(QuadraticInterval::new(bad.0, bad.1, bad.2, bad.3), Err(IntervalError::Invalid), "{bad:?}");
    }
}
