//! What `simulate` reports: the per-period series kept for the plot ([`Series`], a sink the
//! recorder feeds), the text summary (T, T/T*, errors, time at limits, the PVC's reasons) and
//! the figure (thesis figures 4.13–4.16, 4.25).

use pvc_core::closed_loop::{Sink, StepRecord};
use pvc_log::{normalize, RunSummary};

use crate::plot::{unit_limit_lines, Figure, Panel, Series as Line, Stroke};
use crate::result::ResultFile;
use crate::solve_report::header_line;

/// What a run produced, for the reports.
pub struct Run {
    /// The run's figures (also the MCAP `summary`).
    pub summary: RunSummary,
    /// Per-period series for the figure.
    pub series: Series,
}

/// Per-period series kept for the figure.
#[derive(Default)]
pub struct Series {
    /// σ.
    pub sigma: Vec<f64>,
    /// σ̇ (1/s).
    pub sigma_dot: Vec<f64>,
    /// σ̈ (1/s²).
    pub sigma_ddot: Vec<f64>,
    /// γ.
    pub gamma: Vec<f64>,
    /// TCP error (mm).
    pub tcp_mm: Vec<[f64; 3]>,
    /// Inputs relative to their limits.
    pub tau_normalized: Vec<Vec<f64>>,
    /// Input limits, to normalise the inputs (set before the run).
    pub limits: (Vec<f64>, Vec<f64>),
    /// The 3D scene of a URDF robot's run (logged with `--mcap`).
    pub scene: Option<pvc_spec::simulate_scene::Scene>,
}

impl Sink for Series {
    fn record(&mut self, rec: &StepRecord) {
        let o = &rec.pvc;
        self.sigma.push(o.sigma);
        self.sigma_dot.push(o.sigma_dot);
        self.sigma_ddot.push(o.sigma_ddot);
        self.gamma.push(o.gamma);
        if let Some(mm) = rec.tcp_error_mm {
            self.tcp_mm.push(mm);
        }
        let (lo, hi) = &self.limits;
        let n = rec.dof.min(lo.len());
        self.tau_normalized.push((0..n).map(|j| normalize(rec.tau[j], lo[j], hi[j])).collect());
        if let Some(scene) = self.scene.as_mut() {
            scene.record(rec);
        }
    }
}

/// The text summary of a run.
pub fn summary_text(spec: &pvc_spec::Spec, run: &Run) -> String {
    let m = &run.summary;
    let mut out = header_line(spec);
    if !m.reached_end {
        out += &format!("did not reach the end: stopped at σ = {:.4} after {:.4} s\n", m.final_sigma, m.traversal_time);
    }
    out += &format!(
        "T = {:.4} s   T/T* = {:.4} (T* = {:.4} s time-optimal, nominal profile {:.4} s)   {} periods\n",
        m.traversal_time,
        m.traversal_time / m.optimal_traversal_time,
        m.optimal_traversal_time,
        m.nominal_traversal_time,
        m.steps
    );
    // the summary numbers the joint 1-based already
    out += &format!("max joint error {:.3e} rad (q{})", m.max_joint_error, m.max_joint_error_joint);
    if let Some(e) = m.max_tcp_error {
        out += &format!("   max TCP error {:.3} mm", e * 1e3);
    }
    out += "\n";
    out += &format!(
        "time at limits: {:.3} s ({:.1} % of the periods), final γ = {:.4}\n",
        m.time_at_limits,
        100.0 * m.limits_active_share,
        m.final_gamma
    );
    let mut reasons: Vec<(&String, &f64)> = m.reasons.iter().collect();
    reasons.sort_by(|a, b| b.1.total_cmp(a.1));
    let reasons: Vec<String> = reasons.iter().map(|(k, v)| format!("{k} {:.1} %", 100.0 * **v)).collect();
    out += &format!("why: {}\n", reasons.join(", "));
    let total: u64 = m.limiting_joint_periods.iter().sum();
    if total > 0 {
        let joints: Vec<String> = m
            .limiting_joint_periods
            .iter()
            .enumerate()
            .filter(|(_, c)| **c > 0)
            .map(|(j, c)| format!("q{} {:.0} %", j + 1, 100.0 * *c as f64 / total as f64))
            .collect();
        out += &format!("limiting joints (share of saturated periods): {}\n", joints.join(", "));
    }
    out
}

/// Figures 4.13–4.16, 4.25: nominal vs obtained `v1`, `v2`, TCP error, `γ`, inputs.
pub fn run_figure(r: &ResultFile, run: &Run) -> Figure {
    let s = &run.series;
    let sig = s.sigma.clone();
    let mut panels = vec![
        Panel {
            title: "Path velocity: nominal v1(σ) and obtained dσ/dt".into(),
            x_label: "σ [-]".into(),
            y_label: "dσ/dt [1/s]".into(),
            series: vec![
                Line::new("obtained dσ/dt", sig.clone(), s.sigma_dot.clone(), 0, Stroke::Solid),
                Line::new("nominal v1", r.s.clone(), r.v1.clone(), 7, Stroke::Dashed),
            ],
        },
        Panel {
            title: "Path acceleration: nominal v2(σ) and obtained d²σ/dt²".into(),
            x_label: "σ [-]".into(),
            y_label: "d²σ/dt² [1/s²]".into(),
            series: vec![
                Line::new("obtained d²σ/dt²", sig.clone(), s.sigma_ddot.clone(), 1, Stroke::Solid),
                Line::new("nominal v2", r.s.clone(), r.v2.clone(), 7, Stroke::Dashed),
            ],
        },
    ];
    if !s.tcp_mm.is_empty() {
        let axis = |i: usize| s.tcp_mm.iter().map(|e| e[i]).collect::<Vec<f64>>();
        panels.push(Panel {
            title: "Tool centre point error (measured − reference)".into(),
            x_label: "σ [-]".into(),
            y_label: "error [mm]".into(),
            series: vec![
                Line::new("x", sig.clone(), axis(0), 0, Stroke::Solid),
                Line::new("y", sig.clone(), axis(1), 1, Stroke::Solid),
                Line::new("z", sig.clone(), axis(2), 2, Stroke::Solid),
            ],
        });
    }
    panels.push(Panel {
        title: "Velocity profile scaling γ".into(),
        x_label: "σ [-]".into(),
        y_label: "γ [-]".into(),
        series: vec![Line::new("γ", sig.clone(), s.gamma.clone(), 4, Stroke::Solid)],
    });
    let n = s.tau_normalized.first().map_or(0, |v| v.len());
    let mut inputs: Vec<Line> = (0..n)
        .map(|j| {
            let y = s.tau_normalized.iter().map(|v| v[j]).collect();
            Line::new(format!("q{}", j + 1), sig.clone(), y, j, Stroke::Solid)
        })
        .collect();
    inputs.extend(unit_limit_lines(&sig));
    panels.push(Panel {
        title: "Inputs relative to their limits τ_i / τmax_i".into(),
        x_label: "σ [-]".into(),
        y_label: "τ / τmax [-]".into(),
        series: inputs,
    });
    Figure { panels }
}
