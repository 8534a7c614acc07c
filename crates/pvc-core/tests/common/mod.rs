//! A hand-made six-joint problem for the closed-loop tests: a smooth joint path as a cubic
//! Hermite spline and the rest-to-rest profile `s(t) = (1 − cos(π t / T))/2`, i.e.
//! `v1(s) = (π/T) √(s(1 − s))`, `v2(s) = (π²/2T²)(1 − 2s)`, tabulated on a grid.
#![allow(dead_code)]

use pvc_core::path::CubicSplineRef;
use pvc_core::profile::Profile;

/// Joint amplitudes (rad): with `T = 5 s` the joint speeds stay near half the thesis limits.
pub const AMPLITUDE: [f64; 6] = [0.09, 0.07, 0.07, 0.08, 0.07, 0.08];

/// `f_j(s), f'_j(s), f''_j(s)`.
pub fn joint(j: usize, s: f64) -> (f64, f64, f64) {
    let (a, w, p) = (AMPLITUDE[j], 1.0 + 0.3 * j as f64, 0.2 * j as f64);
    let x = std::f64::consts::PI * w;
    (a * (x * s + p).sin(), a * x * (x * s + p).cos(), -a * x * x * (x * s + p).sin())
}

pub struct Fixture {
    pub breaks: Vec<f64>,
    pub coeffs: Vec<f64>,
    pub s: Vec<f64>,
    pub v1: Vec<f64>,
    pub v2: Vec<f64>,
}

impl Fixture {
    /// Path with `segments` Hermite pieces, profile of duration `t` on `points` grid points.
    pub fn new(segments: usize, points: usize, t: f64) -> Self {
        let breaks: Vec<f64> = (0..=segments).map(|i| i as f64 / segments as f64).collect();
        let mut coeffs = Vec::with_capacity(segments * 6 * 4);
        for i in 0..segments {
            let (s0, s1) = (breaks[i], breaks[i + 1]);
            let d = s1 - s0;
            for j in 0..6 {
                let ((f0, d0, _), (f1, d1, _)) = (joint(j, s0), joint(j, s1));
                let c2 = (3.0 * (f1 - f0) / d - 2.0 * d0 - d1) / d;
                let c3 = (2.0 * (f0 - f1) / d + d0 + d1) / (d * d);
                coeffs.extend_from_slice(&[f0, d0, c2, c3]);
            }
        }
        let pi = std::f64::consts::PI;
        let s: Vec<f64> = (0..points).map(|i| i as f64 / (points - 1) as f64).collect();
        let v1 = s.iter().map(|&x| pi / t * (x * (1.0 - x)).max(0.0).sqrt()).collect();
        let v2 = s.iter().map(|&x| pi * pi / (2.0 * t * t) * (1.0 - 2.0 * x)).collect();
        Self { breaks, coeffs, s, v1, v2 }
    }

    pub fn path(&self) -> CubicSplineRef<'_> {
        CubicSplineRef::new(&self.breaks, &self.coeffs, 6).unwrap()
    }

    pub fn profile(&self) -> Profile<'_> {
        Profile::new(&self.s, &self.v1, &self.v2).unwrap()
    }

    /// Traversal time of the tabulated profile with `v1²` linear on each interval (the
    /// optimiser's model): `Σ 2Δs / (v1_k + v1_{k+1})`.
    pub fn t_star(&self) -> f64 {
        (0..self.s.len() - 1).map(|k| 2.0 * (self.s[k + 1] - self.s[k]) / (self.v1[k] + self.v1[k + 1])).sum()
    }
}
