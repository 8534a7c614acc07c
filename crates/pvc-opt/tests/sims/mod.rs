//! The thesis's simulations (§4.6) on our IRB140 example path, shared by
//! `tests/thesis_simulations.rs` (which asserts the qualitative results) and
//! `examples/simulate_irb140.rs` (which prints the table of `docs/simulations.md`).
//!
//! Pipeline: `examples/irb140_path.csv` (4 ms lead-through recording, rad) → smoothing spline
//! (`CubicSpline::fit_recording`, 1 mrad) → time-optimal profile for the thesis's joint models
//! and ±5 % input limits (`pvc_opt::solve`, optionally the 2 % smoothing stage of §4.3) →
//! closed loop PVC → thesis controller → thesis plant (`pvc_core::irb140::standard_loop`),
//! with the optimiser's own `K, T` in controller and plant, so that only the listed model
//! error differs from the optimisation.
#![allow(dead_code)]

use std::sync::Arc;

use pvc_core::closed_loop::{LoopSettings, Outcome, RunMetrics, Sink, StepRecord, REASONS};
use pvc_core::irb140::{self, Irb140Options};
use pvc_core::pvc::{BoundsPolicy, Integrator, Interpolation, PvcSettings};
use pvc_opt::models::JointModels;
use pvc_opt::path::{CubicSpline, FitOptions};
use pvc_opt::{solve_on_grid, Problem, SmoothingSettings, Solution, SolveSettings};

/// The recording, row-major `n × 6` (rad).
pub fn read_recording() -> Vec<f64> {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/irb140_path.csv");
    let text = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    let mut out = Vec::new();
    for (line, row) in text.lines().enumerate().skip(1) {
        for v in row.split(',') {
            let x = v.trim().parse::<f64>().unwrap_or_else(|e| panic!("{}:{}: {e}", file.display(), line + 1));
            out.push(x);
        }
    }
    out
}

/// The fitted path and optimal profiles (time-optimal and smoothed) for the thesis's models.
pub struct Setup {
    pub path: CubicSpline,
    pub optimal: Solution,
    pub smooth: Solution,
    pub models: JointModels,
}

/// Fits the recording and solves both profiles from the uniform grid of `intervals` intervals
/// (refined by the dense check; the simulations were calibrated on these profiles).
pub fn setup(intervals: usize) -> Setup {
    let samples = read_recording();
    let (path, _report) = CubicSpline::fit_recording(&samples, 6, &FitOptions::with_tolerance(1e-3)).expect("fit");
    let models = JointModels::irb140();
    let problem = Problem::new(Arc::new(path.clone())).with(models.clone());
    let base = SolveSettings { intervals, ..SolveSettings::default() };
    let uniform = pvc_opt::grid::uniform(0.0, 1.0, intervals);
    let optimal = solve_on_grid(&problem, &uniform, &base).expect("time-optimal solve");
    let smooth_settings = SolveSettings { smoothing: Some(SmoothingSettings::default()), ..base };
    let smooth = solve_on_grid(&problem, &uniform, &smooth_settings).expect("smoothed solve");
    Setup { path, optimal, smooth, models }
}

/// One simulation: a name, the profile it follows, PVC settings and model error.
#[derive(Clone, Debug)]
pub struct Case {
    pub name: String,
    pub smooth_profile: bool,
    pub pvc: PvcSettings,
    pub gain_factors: [f64; 6],
    /// Measurement noise (rad, rad/s) and its seed; the thesis's runs had none.
    pub noise: (f64, f64),
    pub seed: u64,
}

impl Case {
    pub fn new(name: impl Into<String>, pvc: PvcSettings, gain_factors: [f64; 6]) -> Self {
        Self { name: name.into(), smooth_profile: true, pvc, gain_factors, noise: (0.0, 0.0), seed: 0 }
    }
}

/// The thesis's PVC (Simulink model of §4.4): forward Euler, pass-through of inverted bounds,
/// `v1`, `v2` both linear lookup tables; with `α`, `k`, `h`.
pub fn thesis_pvc(alpha: f64, k: f64, h: f64) -> PvcSettings {
    PvcSettings {
        alpha,
        k,
        h,
        integrator: Integrator::ForwardEuler,
        bounds_policy: BoundsPolicy::PassThrough,
        interpolation: Interpolation::Linear,
        ..PvcSettings::default()
    }
}

/// Our defaults (exact integration, `Decelerate`) with `α`, `k`, `h`.
pub fn our_pvc(alpha: f64, k: f64, h: f64) -> PvcSettings {
    PvcSettings { alpha, k, h, ..PvcSettings::default() }
}

pub const SIM4_ERROR: [f64; 6] = [0.8, 1.0, 1.0, 1.0, 1.0, 1.0];

/// Simulations 1–5 of §4.6 with the given PVC settings builder.
pub fn thesis_cases(pvc: fn(f64, f64, f64) -> PvcSettings) -> Vec<Case> {
    let nominal = [1.0; 6];
    vec![
        Case::new("Sim 1: α=0, k=0", pvc(0.0, 0.0, 0.004), nominal),
        Case::new("Sim 2: α=500, k=0", pvc(500.0, 0.0, 0.004), nominal),
        Case::new("Sim 3: α=500, k=50", pvc(500.0, 50.0, 0.004), nominal),
        Case::new("Sim 4: Sim 3 with K1×0.8", pvc(500.0, 50.0, 0.004), SIM4_ERROR),
        Case::new("Sim 5: α=500, k=0, h=0.5 ms", pvc(500.0, 0.0, 0.0005), nominal),
    ]
}

/// The integrator alone (everything else our defaults): Simulations 1, 2 and 5.
pub fn integrator_cases() -> Vec<Case> {
    let mut out = Vec::new();
    for (name, integrator) in
        [("forward Euler", Integrator::ForwardEuler), ("exact", Integrator::ExactConstantAcceleration)]
    {
        for (sim, alpha, h) in [("Sim 1", 0.0, 0.004), ("Sim 2", 500.0, 0.004), ("Sim 5", 500.0, 0.0005)] {
            out.push(Case::new(
                format!("{sim}, {name}"),
                PvcSettings { integrator, ..our_pvc(alpha, 0.0, h) },
                [1.0; 6],
            ));
        }
    }
    out
}

/// Measurement noise of the policy runs: σ_q (rad), σ_q̇ (rad/s) — far above the recording's
/// 1e-4 rad, so that noise inverts the bounds (thesis §4.7).
pub const NOISE: (f64, f64) = (5e-4, 0.08);

/// The bounds policies alone (everything else our defaults, `α = 500`, `k = 0`), where
/// inverted bounds occur (thesis §4.7): with heavy measurement noise, nominal and with
/// Simulation 4's model error, and the same with the `β` filter (τ = 10 ms) of §4.7.
pub fn policy_cases() -> Vec<Case> {
    let mut out = Vec::new();
    for (name, policy) in [
        ("PassThrough", BoundsPolicy::PassThrough),
        ("Decelerate", BoundsPolicy::Decelerate),
        ("HardestJoint", BoundsPolicy::HardestJoint),
    ] {
        let plain = PvcSettings { bounds_policy: policy, ..our_pvc(500.0, 0.0, 0.004) };
        let filtered = PvcSettings { beta_filter_time_constant: Some(0.01), ..plain };
        out.push(Case { noise: NOISE, seed: 7, ..Case::new(format!("Sim 2 + noise, {name}"), plain, [1.0; 6]) });
        out.push(Case {
            noise: NOISE,
            seed: 7,
            ..Case::new(format!("Sim 2 + noise, K1×0.8, {name}"), plain, SIM4_ERROR)
        });
        out.push(Case {
            noise: NOISE,
            seed: 7,
            ..Case::new(format!("Sim 2 + noise, β filter, {name}"), filtered, [1.0; 6])
        });
    }
    out
}

/// Largest speed left at the stopper: `σ̇` in the period in which `σ` was set to `sf`
/// (a rest-to-rest profile should arrive with `σ̇ ≈ 0`; a large value means an abrupt stop).
#[derive(Default)]
struct EndWatch {
    sigma_dot_at_stop: f64,
    stopped: bool,
    max_input_ratio: f64,
    limits: [f64; 6],
}

impl Sink for EndWatch {
    fn record(&mut self, r: &StepRecord) {
        // the period whose step set σ = sf is the last one before the settling phase
        if !r.settling {
            self.sigma_dot_at_stop = r.sigma_dot;
        }
        for j in 0..6 {
            self.max_input_ratio = self.max_input_ratio.max(r.tau[j].abs() / self.limits[j]);
        }
    }
}

/// The result of one case.
#[derive(Clone, Debug)]
pub struct Row {
    pub name: String,
    pub t_star: f64,
    pub metrics: RunMetrics,
    pub sigma_dot_at_stop: f64,
    /// `max |τ_j| / τmax_j` over the run (the plant saturates beyond 1).
    pub max_input_ratio: f64,
}

/// Runs one case on the setup (1 s of settling after `sf`, to see the end of the path).
pub fn run(setup: &Setup, case: &Case) -> Row {
    let sol = if case.smooth_profile { &setup.smooth } else { &setup.optimal };
    let t_star = sol.traversal_time;
    let path = setup.path.as_ref();
    let profile = sol.profile().expect("profile");
    let mut gain = [0.0; 6];
    let mut tc = [0.0; 6];
    gain.copy_from_slice(&setup.models.k);
    tc.copy_from_slice(&setup.models.t);
    let opts = Irb140Options {
        gain,
        time_constant: tc,
        gain_factors: case.gain_factors,
        noise_std: case.noise,
        seed: case.seed,
        loop_settings: LoopSettings {
            t_max: 4.0 * t_star,
            settle_time: 1.0,
            t_star: Some(t_star),
            stop_on_stall: true,
        },
        ..Irb140Options::default()
    };
    let mut lp = irb140::standard_loop(&path, profile, case.pvc, &opts).expect("loop setup");
    let mut watch = EndWatch { limits: irb140::input_limit(), ..EndWatch::default() };
    let metrics = lp.run(&mut watch);
    Row {
        name: case.name.clone(),
        t_star,
        metrics,
        sigma_dot_at_stop: watch.sigma_dot_at_stop,
        max_input_ratio: watch.max_input_ratio,
    }
}

/// A Markdown table of rows.
pub fn table(rows: &[Row]) -> String {
    let mut s = String::from(
        "| run | T (s) | T/T* | max TCP error (mm) | TCP error settling (mm) | limits active | max τ/τmax | final γ | σ̇ at sf (1/s) | end | reasons (periods) |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let m = &r.metrics;
        let end = match m.outcome {
            Some(Outcome::ReachedEnd) => "sf".to_string(),
            Some(Outcome::Stalled) => format!("stalled at σ={:.4}", m.final_sigma),
            Some(Outcome::TimeLimit) => format!("time limit at σ={:.4}", m.final_sigma),
            None => "running".to_string(),
        };
        let reasons: Vec<String> = REASONS
            .iter()
            .zip(m.reason_counts.iter())
            .filter(|(_, &c)| c > 0)
            .map(|(r, c)| format!("{r:?} {c}"))
            .collect();
        s += &format!(
            "| {} | {:.3} | {:.4} | {:.3} | {:.3} | {:.1} % | {:.3} | {:.3} | {:.4} | {} | {} |\n",
            r.name,
            m.traversal_time,
            m.time_ratio.unwrap_or(f64::NAN),
            m.max_tcp_error_mm.unwrap_or(f64::NAN),
            m.max_tcp_error_settling_mm.unwrap_or(f64::NAN),
            100.0 * m.limits_active_share,
            r.max_input_ratio,
            m.final_gamma,
            r.sigma_dot_at_stop,
            end,
            reasons.join(", ")
        );
    }
    s
}
