//! One step of the PVC's integrators `σ, σ̇` (thesis eq. 3.14, first two lines) and `γ`
//! (eq. 3.13), for the two schemes of [`Integrator`].
//!
//! Both schemes forbid backward motion (`σ̇ ≥ 0`, the thesis's assumption for eq. 3.7): when a
//! step's deceleration would make `σ̇` negative, the path comes to rest inside the step and the
//! acceleration actually applied over the period is `−σ̇/h`. This module knows nothing of
//! bounds, profiles or the stopper.

/// How `σ̈` is integrated over a control period of length `h`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Integrator {
    /// Exactly the thesis's Simulink model (forward Euler, §4.4): `σ_{k+1} = σ_k + h σ̇_k`,
    /// `σ̇_{k+1} = σ̇_k + h σ̈_k`, `γ_{k+1} = γ_k + h γ̇_k`. `σ` advances with the *old* `σ̇`.
    /// Use it to reproduce the thesis's runs. (Unlike Simulink, `γ` is not let past its
    /// target `σ̇/v1` when `h σ̇ k > 1`.)
    ForwardEuler,
    /// Exact integration of a `σ̈` held constant over the period (what a zero-order hold
    /// applies): `σ += h σ̇ + h²/2 σ̈`, `σ̇ += h σ̈`; a stop inside the period advances `σ` by the
    /// exact stopping distance `σ̇²/(2|σ̈|)`. `γ` is integrated exactly for the period's frozen
    /// `σ̇` and target `γ̂ = σ̇/v1`: `γ = γ̂ + (γ − γ̂) exp(−k σ̇ h)` (eq. 3.13 is linear in `γ`),
    /// which never overshoots `γ̂`. The default.
    #[default]
    ExactConstantAcceleration,
}

/// The state after one period and the acceleration actually applied over it (1/s²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Advanced {
    pub sigma: f64,
    pub sigma_dot: f64,
    pub sigma_ddot: f64,
}

/// Advances `(σ, σ̇)` by `h` under the acceleration `sdd`, never letting `σ̇` go below 0.
#[inline]
pub(crate) fn advance(scheme: Integrator, h: f64, sigma: f64, sd: f64, sdd: f64) -> Advanced {
    let sd_new = sd + h * sdd;
    match scheme {
        Integrator::ForwardEuler => {
            let sigma_new = sigma + h * sd;
            if sd_new >= 0.0 {
                Advanced { sigma: sigma_new, sigma_dot: sd_new, sigma_ddot: sdd }
            } else {
                Advanced { sigma: sigma_new, sigma_dot: 0.0, sigma_ddot: -sd / h }
            }
        }
        Integrator::ExactConstantAcceleration => {
            if sd_new >= 0.0 {
                Advanced { sigma: sigma + h * sd + 0.5 * h * h * sdd, sigma_dot: sd_new, sigma_ddot: sdd }
            } else {
                // comes to rest at t = −σ̇/σ̈ < h, after σ̇²/(2|σ̈|); sdd < 0 here
                Advanced { sigma: sigma + sd * sd / (-2.0 * sdd), sigma_dot: 0.0, sigma_ddot: -sd / h }
            }
        }
    }
}

/// Advances `γ` by `h` under eq. 3.13 with `γ̇ = σ̇ k (γ̂ − γ)`, `γ̂ = σ̇/v1` (the caller has
/// checked D.7's condition, so `γ̂ ≤ γ`). The result is clamped to `[γ̂, γ] ⊂ [0, 1]`: eq.
/// 3.13 moves `γ` towards `γ̂` and never past it, but a forward-Euler step with
/// `h σ̇ k > 1` would (down to 0, which stops the path for good, or below); a non-finite
/// result keeps `γ`.
#[inline]
pub(crate) fn advance_gamma(scheme: Integrator, h: f64, k: f64, gamma: f64, sd: f64, v1: f64) -> f64 {
    let target = sd / v1;
    let next = match scheme {
        Integrator::ForwardEuler => gamma + h * (sd * k * (target - gamma)),
        Integrator::ExactConstantAcceleration => target + (gamma - target) * libm::exp(-k * sd * h),
    };
    if next.is_finite() {
        // `γ v1 ≥ σ̇` does not imply `σ̇/v1 ≤ γ` after rounding: never let the bounds cross
        let hi = gamma.clamp(0.0, 1.0);
        next.clamp(target.clamp(0.0, 1.0).min(hi), hi)
    } else {
        gamma
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forward_euler_advances_sigma_with_the_old_speed() {
        let a = advance(Integrator::ForwardEuler, 0.5, 1.0, 2.0, 4.0);
        assert_eq!(a, Advanced { sigma: 2.0, sigma_dot: 4.0, sigma_ddot: 4.0 });
    }

    #[test]
    fn exact_scheme_matches_constant_acceleration_kinematics() {
        // σ = 1 + 2·0.5 + 0.5·0.25·4 = 2.5, σ̇ = 2 + 0.5·4 = 4
        let a = advance(Integrator::ExactConstantAcceleration, 0.5, 1.0, 2.0, 4.0);
        assert_eq!(a, Advanced { sigma: 2.5, sigma_dot: 4.0, sigma_ddot: 4.0 });
    }

    #[test]
    fn a_stop_inside_the_period_lands_at_the_stopping_distance() {
        // σ̇ = 1, σ̈ = −4: rest after 0.25 s and 1²/(2·4) = 0.125
        let a = advance(Integrator::ExactConstantAcceleration, 0.5, 3.0, 1.0, -4.0);
        assert_eq!(a, Advanced { sigma: 3.125, sigma_dot: 0.0, sigma_ddot: -2.0 });
        let e = advance(Integrator::ForwardEuler, 0.5, 3.0, 1.0, -4.0);
        assert_eq!(e, Advanced { sigma: 3.5, sigma_dot: 0.0, sigma_ddot: -2.0 });
    }

    #[test]
    fn exact_gamma_decays_towards_the_target_without_overshoot() {
        // γ̂ = 0.5/1 = 0.5; k σ̇ h = 10·0.5·2 = 10 → γ = 0.5 + 0.5 e^{−10}
        let g = advance_gamma(Integrator::ExactConstantAcceleration, 2.0, 10.0, 1.0, 0.5, 1.0);
        assert!((g - (0.5 + 0.5 * libm::exp(-10.0))).abs() < 1e-15);
        // Euler overshoots with h σ̇ k > 1: 1 + 2·0.5·10·(0.5 − 1) = −4 → held at γ̂ = 0.5
        assert_eq!(advance_gamma(Integrator::ForwardEuler, 2.0, 10.0, 1.0, 0.5, 1.0), 0.5);
        // small steps: Euler γ = 1 + 0.004·(0.5·50·(0.5 − 1)) = 0.95
        let g = advance_gamma(Integrator::ForwardEuler, 0.004, 50.0, 1.0, 0.5, 1.0);
        assert!((g - 0.95).abs() < 1e-15);
    }

    #[test]
    fn a_target_rounded_just_above_gamma_holds_gamma_instead_of_panicking() {
        // the caller checked γ·v1 ≥ σ̇, yet σ̇/v1 may round above γ (seen in an IRB140 run)
        let gamma = 0.998_298_106_421_133_1;
        let sd = f64::from_bits((gamma * 0.3_f64).to_bits() + 1);
        for scheme in [Integrator::ForwardEuler, Integrator::ExactConstantAcceleration] {
            assert_eq!(advance_gamma(scheme, 0.004, 50.0, gamma, sd, 0.3), gamma);
            assert_eq!(advance_gamma(scheme, 0.004, 50.0, gamma, 0.5000000000000001, 0.5), gamma);
        }
    }
}
