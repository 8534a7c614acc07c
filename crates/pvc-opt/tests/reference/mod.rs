//! The independent reference of the thesis's 2-axis example (eq. 2.8–2.11 with damping,
//! `M = diag(1, 1.5)`, `D = diag(0.5, 0.3)`, `|τ| ≤ 1`, `f(s) = [4, 1]·s`, rest to rest): the
//! bang-bang phase-plane curves integrated by RK4, no optimiser. Shared by the tests that
//! compare against it (`thesis_2axis.rs` also checks it against its closed form).

/// RK4 of `y' = f(v)` over `v ∈ [0, v_end]` in `steps` steps (`f` independent of `y`).
pub fn rk4(f: impl Fn(f64) -> f64, v_end: f64, steps: usize) -> f64 {
    let h = v_end / steps as f64;
    (0..steps)
        .map(|i| {
            let v = i as f64 * h;
            h / 6.0 * (f(v) + 4.0 * f(v + 0.5 * h) + f(v + h))
        })
        .sum()
}

/// Minimum time from the two bang-bang phase-plane curves of eq. 2.20, integrated with ṡ as
/// the independent variable (no singularity at rest): forward from rest with `τ1 = +1`
/// (`4 s̈ + 2 ṡ = 1`), backward from rest at `s = 1` with `τ1 = −1`. Along the forward curve
/// `ds/dṡ = ṡ/s̈ = 4ṡ/(1 − 2ṡ)`, `dt/dṡ = 4/(1 − 2ṡ)`; along the backward one
/// `ds/dṡ = 4ṡ/(1 + 2ṡ)`, `dt/dṡ = 4/(1 + 2ṡ)`. They meet at the speed `v*` where the two
/// distances add up to the path length 1 (bisection); `T = t_fwd(v*) + t_bwd(v*)`.
pub fn phase_plane_time() -> f64 {
    let steps = 4000;
    let dist = |v: f64| rk4(|x| 4.0 * x / (1.0 - 2.0 * x), v, steps) + rk4(|x| 4.0 * x / (1.0 + 2.0 * x), v, steps);
    let (mut lo, mut hi) = (0.0, 0.5 - 1e-12);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if dist(mid) < 1.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let v = 0.5 * (lo + hi);
    rk4(|x| 4.0 / (1.0 - 2.0 * x), v, steps) + rk4(|x| 4.0 / (1.0 + 2.0 * x), v, steps)
}
