//! An independent reference for the time along an interval of a profile with `s̈` linear in
//! `s`: composite Gauss–Legendre quadrature of `Δs ∫₀^σ dσ' / √b(σ')`, with no closed form.
//! Shared by `interval_time.rs` and `trajectory.rs`.
//!
//! The integrand has a `1/√` singularity at a rest end, so each half of the interval is
//! mapped by `σ' = ½u²` (from the start) or `σ' = σ − ½u²` (from the end); `dσ' = u du`
//! cancels the singularity, and `b` is expanded about the half's own end so that its small
//! values there keep their digits.

/// Gauss–Legendre nodes and weights on `[0, 1]` with `n` points (Newton on `P_n`).
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            // P_n(x) and P_n'(x) by the three-term recurrence
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let step = p1 / dp;
            x -= step;
            if step.abs() < 1e-16 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        out.push((0.5 * (1.0 + x), 0.5 * w));
    }
    out
}

/// `∫₀¹ g(u) du` by `panels` panels of 20-point Gauss–Legendre, the first one graded
/// geometrically towards `u = 0` (halving 80 times), where a nearly singular end (a `b`
/// tiny beside its slope) leaves a feature on the scale `√(b / b')`.
pub fn integrate(g: impl Fn(f64) -> f64, panels: usize) -> f64 {
    let rule = gauss_legendre(20);
    let on = |lo: f64, hi: f64| rule.iter().map(|&(x, w)| w * (hi - lo) * g(lo + x * (hi - lo))).sum::<f64>();
    let h = 1.0 / panels as f64;
    let graded: f64 = (0..80).map(|j| on(h * 0.5_f64.powi(j + 1), h * 0.5_f64.powi(j))).sum();
    graded + (1..panels).map(|p| on(p as f64 * h, (p + 1) as f64 * h)).sum::<f64>()
}

/// Reference time `Δs ∫₀^σ dσ' / √b(σ')` for `b(σ') = (1 − σ') b0 + σ' b1 + Δs δ (σ'² − σ')`
/// (the brief's form, in its own coefficients `b0 + c1 σ' + c2 σ'²`).
pub fn time_to(ds: f64, b0: f64, b1: f64, delta: f64, sigma: f64) -> f64 {
    if sigma == 0.0 {
        return 0.0;
    }
    let c2 = ds * delta;
    let c1 = b1 - b0 - c2;
    let half = 0.5 * sigma;
    // b about σ' = 0 and about σ' = σ (where b = bs, slope c1 + 2 c2 σ); bs with the factor
    // σ(1 − σ) kept whole, so that it keeps its digits next to a rest end at σ = 1
    let bs = (1.0 - sigma) * b0 + sigma * b1 - c2 * sigma * (1.0 - sigma);
    let slope_end = c1 + 2.0 * c2 * sigma;
    let near_start = |v: f64| b0 + c1 * v + c2 * v * v;
    let near_end = |v: f64| bs - slope_end * v + c2 * v * v;
    // σ' = half·u² on [0, half] and σ' = σ − half·u² on [half, σ]: dσ' = 2 half u du
    let panels = 64;
    let first = integrate(|u| 2.0 * half * u / near_start(half * u * u).sqrt(), panels);
    let second = integrate(|u| 2.0 * half * u / near_end(half * u * u).sqrt(), panels);
    ds * (first + second)
}

/// Reference time over the whole interval.
pub fn duration(ds: f64, b0: f64, b1: f64, delta: f64) -> f64 {
    time_to(ds, b0, b1, delta, 1.0)
}
