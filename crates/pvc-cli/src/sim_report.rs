//! What `simulate` reports: the text and JSON summaries (T, T/T*, errors, time at limits,
//! the PVC's reasons) and the figure (thesis figures 4.13–4.16, 4.25).

use std::collections::BTreeMap;

use pvc_core::closed_loop::{RunMetrics, REASONS};
use pvc_core::pvc::Reason;
use pvc_log::reason_name;

use crate::plot::{unit_limit_lines, Figure, Panel, Series, Stroke};
use crate::result::ResultFile;
use crate::simulate::Run;
use crate::solve::{header_line, Prepared};

fn reason_shares(m: &RunMetrics) -> Vec<(&'static str, f64)> {
    let moving: u64 = REASONS.iter().filter(|r| !matches!(r, Reason::Stopped | Reason::Off)).map(|r| m.count(*r)).sum();
    let mut v: Vec<(&'static str, f64)> = REASONS
        .iter()
        .filter(|r| !matches!(r, Reason::Stopped | Reason::Off))
        .map(|r| (reason_name(*r), m.count(*r) as f64 / moving.max(1) as f64))
        .filter(|(_, x)| *x > 0.0)
        .collect();
    v.sort_by(|a, b| b.1.total_cmp(&a.1));
    v
}

pub fn summary_json(prep: &Prepared, run: &Run) -> serde_json::Value {
    let m = &run.metrics;
    let reasons: serde_json::Map<String, serde_json::Value> =
        reason_shares(m).into_iter().map(|(k, v)| (k.to_string(), serde_json::json!(v))).collect();
    serde_json::json!({
        "problem_file": prep.loaded.file.display().to_string(),
        "reached_end": m.reached_end(),
        "traversal_time": m.traversal_time,
        "optimal_traversal_time": run.t_star,
        "nominal_traversal_time": run.nominal_time,
        "time_ratio": m.reached_end().then_some(m.traversal_time / run.t_star),
        "steps": m.steps,
        "max_joint_error": m.max_joint_error,
        "max_joint_error_joint": m.max_joint_error_joint + 1,
        "max_tcp_error": m.max_tcp_error_mm.map(|x| x * 1e-3),
        "limits_active_share": m.limits_active_share,
        "time_at_limits": m.limits_active_share * m.traversal_time,
        "final_gamma": m.final_gamma,
        "final_sigma": m.final_sigma,
        "reasons": reasons,
        "limiting_joint_periods": run.limiting,
        "failure": run.failure,
        "units": {"traversal_time": "s", "optimal_traversal_time": "s", "nominal_traversal_time": "s", "max_joint_error": "rad",
                  "max_tcp_error": "m", "time_at_limits": "s", "limits_active_share": "1", "reasons": "share of moving periods"},
    })
}

pub fn summary_entries(v: &serde_json::Value) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    if let Some(map) = v.as_object() {
        for (k, x) in map {
            let text = match x {
                serde_json::Value::String(s) => s.clone(),
                other => other.to_string(),
            };
            out.insert(k.clone(), text);
        }
    }
    out
}

pub fn summary_text(prep: &Prepared, run: &Run) -> String {
    let m = &run.metrics;
    let mut out = header_line(prep);
    if !m.reached_end() {
        out += &format!("did not reach the end: stopped at σ = {:.4} after {:.4} s\n", m.final_sigma, m.traversal_time);
    }
    out += &format!(
        "T = {:.4} s   T/T* = {:.4} (T* = {:.4} s time-optimal, nominal profile {:.4} s)   {} periods\n",
        m.traversal_time,
        m.traversal_time / run.t_star,
        run.t_star,
        run.nominal_time,
        m.steps
    );
    out += &format!("max joint error {:.3e} rad (joint {})", m.max_joint_error, m.max_joint_error_joint + 1);
    if let Some(e) = m.max_tcp_error_mm {
        out += &format!("   max TCP error {e:.3} mm");
    }
    out += "\n";
    out += &format!(
        "time at limits: {:.3} s ({:.1} % of the periods), final γ = {:.4}\n",
        m.limits_active_share * m.traversal_time,
        100.0 * m.limits_active_share,
        m.final_gamma
    );
    let reasons: Vec<String> = reason_shares(m).iter().map(|(k, v)| format!("{k} {:.1} %", 100.0 * v)).collect();
    out += &format!("why: {}\n", reasons.join(", "));
    let total: u64 = run.limiting.iter().sum();
    if total > 0 {
        let joints: Vec<String> = run
            .limiting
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
                Series::new("obtained dσ/dt", sig.clone(), s.sigma_dot.clone(), 0, Stroke::Solid),
                Series::new("nominal v1", r.s.clone(), r.v1.clone(), 7, Stroke::Dashed),
            ],
        },
        Panel {
            title: "Path acceleration: nominal v2(σ) and obtained d²σ/dt²".into(),
            x_label: "σ [-]".into(),
            y_label: "d²σ/dt² [1/s²]".into(),
            series: vec![
                Series::new("obtained d²σ/dt²", sig.clone(), s.sigma_ddot.clone(), 1, Stroke::Solid),
                Series::new("nominal v2", r.s.clone(), r.v2.clone(), 7, Stroke::Dashed),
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
                Series::new("x", sig.clone(), axis(0), 0, Stroke::Solid),
                Series::new("y", sig.clone(), axis(1), 1, Stroke::Solid),
                Series::new("z", sig.clone(), axis(2), 2, Stroke::Solid),
            ],
        });
    }
    panels.push(Panel {
        title: "Velocity profile scaling γ".into(),
        x_label: "σ [-]".into(),
        y_label: "γ [-]".into(),
        series: vec![Series::new("γ", sig.clone(), s.gamma.clone(), 4, Stroke::Solid)],
    });
    let n = s.tau_normalized.first().map_or(0, |v| v.len());
    let mut inputs: Vec<Series> = (0..n)
        .map(|j| {
            Series::new(
                format!("q{}", j + 1),
                sig.clone(),
                s.tau_normalized.iter().map(|v| v[j]).collect(),
                j,
                Stroke::Solid,
            )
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
