//! First-order low-pass filter on `β1, β2` per joint (thesis §4.7 and ch. 5: the bounds of
//! eq. 3.4 are very sensitive to measurement noise, "some kind of filter could be a possible
//! way around this problem").
//!
//! `y_{k+1} = y_k + c (x_k − y_k)`, `c = 1 − exp(−h/T)`: the exact zero-order-hold
//! discretisation of `T ẏ = x − y`. The first sample after a reset initialises the state (no
//! start-up transient from zero). Fixed-size state, no allocation.

use crate::MAX_DOF;

/// Filter state for up to [`MAX_DOF`] joints, two channels (`β1`, `β2`).
#[derive(Clone, Copy, Debug)]
pub struct BetaFilter {
    coefficient: f64,
    beta1: [f64; MAX_DOF],
    beta2: [f64; MAX_DOF],
    primed: bool,
}

impl BetaFilter {
    /// A filter of time constant `time_constant` (s, > 0) sampled every `h` (s, > 0).
    /// Inputs are not checked here: [`PvcSettings::validate`](crate::pvc::PvcSettings::validate)
    /// does that.
    pub fn new(time_constant: f64, h: f64) -> Self {
        Self {
            coefficient: 1.0 - libm::exp(-h / time_constant),
            beta1: [0.0; MAX_DOF],
            beta2: [0.0; MAX_DOF],
            primed: false,
        }
    }

    /// The smoothing coefficient `c = 1 − exp(−h/T)` in `(0, 1]`.
    pub fn coefficient(&self) -> f64 {
        self.coefficient
    }

    /// Forgets the state; the next sample initialises it.
    pub fn reset(&mut self) {
        self.primed = false;
    }

    /// Feeds one sample of `n = beta1.len() ≤ MAX_DOF` joints (the caller checks lengths and
    /// finiteness) and returns the filtered `(β1, β2)` slices of length `n`.
    pub fn update(&mut self, beta1: &[f64], beta2: &[f64]) -> (&[f64], &[f64]) {
        let n = beta1.len().min(beta2.len()).min(MAX_DOF);
        let c = self.coefficient;
        for i in 0..n {
            if self.primed {
                self.beta1[i] += c * (beta1[i] - self.beta1[i]);
                self.beta2[i] += c * (beta2[i] - self.beta2[i]);
            } else {
                self.beta1[i] = beta1[i];
                self.beta2[i] = beta2[i];
            }
        }
        self.primed = true;
        (&self.beta1[..n], &self.beta2[..n])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_response_is_the_sampled_exponential() {
        let (t, h) = (0.02, 0.004);
        let mut f = BetaFilter::new(t, h);
        f.update(&[0.0], &[1.0]);
        let mut y = (0.0, 0.0);
        for k in 1..=10 {
            let (a, b) = f.update(&[1.0], &[0.0]);
            y = (a[0], b[0]);
            let expect = 1.0 - libm::exp(-(k as f64) * h / t);
            assert!((y.0 - expect).abs() < 1e-12, "k = {k}: {} vs {expect}", y.0);
        }
        assert!((y.1 - libm::exp(-10.0 * h / t)).abs() < 1e-12);
    }

    #[test]
    fn first_sample_after_reset_initialises_the_state() {
        let mut f = BetaFilter::new(0.1, 0.004);
        assert_eq!(f.update(&[3.0, -2.0], &[1.0, 5.0]), (&[3.0, -2.0][..], &[1.0, 5.0][..]));
        f.update(&[0.0, 0.0], &[0.0, 0.0]);
        f.reset();
        assert_eq!(f.update(&[7.0], &[8.0]), (&[7.0][..], &[8.0][..]));
    }
}
