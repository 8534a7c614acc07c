//! What `solve` reports: the text and JSON summaries (T, status, iterations, where the
//! constraints bind, the dense check), the MCAP summary entries, and the profile figure
//! (thesis figures 2.1–2.3 / 4.7–4.9); and the header line both commands print first.

use std::collections::BTreeMap;

use pvc_spec::Spec;

use crate::plot::{unit_limit_lines, Figure, Panel, Series, Stroke};
use crate::result::ResultFile;

/// The first summary line of both commands: the problem's name (or file), joints, the path.
pub fn header_line(spec: &Spec) -> String {
    format!("{}: {} joints, {}\n", spec.name(), spec.dof(), spec.path.note)
}

/// The solve's summary figures (MCAP `summary` metadata).
pub fn summary_entries(r: &ResultFile) -> BTreeMap<String, String> {
    let mut m = BTreeMap::new();
    m.insert("optimal_traversal_time".into(), format!("{}", r.time_optimal));
    m.insert("traversal_time".into(), format!("{}", r.traversal_time));
    m.insert("solve_status".into(), r.status.clone());
    m.insert("backend".into(), r.backend.clone());
    m.insert("intervals".into(), r.intervals.to_string());
    m.insert("dense_check_max".into(), format!("{}", r.check.dense_max));
    if let Some(e) = r.t_error_estimate {
        m.insert("t_error_estimate".into(), format!("{e}"));
    }
    if let Some(o) = &r.optimality {
        m.insert("optimality_certified".into(), o.certified.to_string());
        if let Some(gap) = o.gap_bound {
            m.insert("optimality_gap_bound".into(), format!("{gap}"));
        }
    }
    m
}

/// Figures 2.1–2.3 / 4.7–4.9: `v1(s)`, `v2(s)`, `τ_i/τmax_i`.
pub fn profile_figure(r: &ResultFile, input_unit: &str) -> Figure {
    let s = r.s.clone();
    let mut panels = vec![
        Panel {
            title: format!("Velocity profile v1(s), T = {:.3} s", r.traversal_time),
            x_label: "path parameter s [-]".into(),
            y_label: "v1 = ds/dt [1/s]".into(),
            series: vec![Series::new("v1", s.clone(), r.v1.clone(), 0, Stroke::Solid)],
        },
        Panel {
            title: "Acceleration profile v2(s)".into(),
            x_label: "path parameter s [-]".into(),
            y_label: "v2 = d²s/dt² [1/s²]".into(),
            series: vec![Series::new("v2", s.clone(), r.v2.clone(), 1, Stroke::Solid)],
        },
    ];
    if !r.tau_joints.is_empty() {
        let mut tau = Vec::new();
        for (c, j) in r.tau_joints.iter().enumerate() {
            let y = r.tau_normalized.iter().map(|row| row[c]).collect();
            tau.push(Series::new(format!("q{j}"), s.clone(), y, c, Stroke::Solid));
        }
        tau.extend(unit_limit_lines(&s));
        panels.push(Panel {
            title: format!("Normalised inputs τ_i / τmax_i (τ in {input_unit})"),
            x_label: "path parameter s [-]".into(),
            y_label: "τ / τmax [-]".into(),
            series: tau,
        });
    }
    Figure { panels }
}

/// Where each row binds: `(row, s_start, s_end, last node)` for consecutive grid points
/// with the same binding row.
fn binding_spans(r: &ResultFile) -> Vec<(String, f64, f64, usize)> {
    let mut spans: Vec<(String, f64, f64, usize)> = Vec::new();
    for (k, b) in r.binding.iter().enumerate() {
        let Some(name) = b else { continue };
        match spans.last_mut() {
            // stretches of one row with gaps of up to 3 grid points read as one
            Some(last) if &last.0 == name && k <= last.3 + 4 => {
                last.2 = r.s[k];
                last.3 = k;
            }
            _ => spans.push((name.clone(), r.s[k], r.s[k], k)),
        }
    }
    spans
}

fn binding_text(r: &ResultFile) -> String {
    let spans = binding_spans(r);
    if spans.is_empty() {
        return "  nothing binds (the profile is limited by the boundary speeds only)\n".into();
    }
    let mut out = String::new();
    for (name, a, b, _) in spans.iter().take(12) {
        out += &format!("  {name:<16} s ∈ [{a:.3}, {b:.3}]\n");
    }
    if spans.len() > 12 {
        out += &format!("  … and {} more stretches\n", spans.len() - 12);
    }
    out
}

/// The text summary of a solve.
pub fn summary_text(spec: &Spec, r: &ResultFile) -> String {
    let mut out = header_line(spec);
    out += &format!(
        "T = {:.4} s (time-optimal {:.4} s)   grid N = {}{}   status {} ({})\n",
        r.traversal_time,
        r.time_optimal,
        r.intervals,
        if r.discretisation == pvc_opt::Discretisation::SecondOrder { " (second order)" } else { "" },
        r.status,
        r.backend
    );
    if let Some(e) = r.t_error_estimate {
        out += &format!("discretisation error of T* ≈ {e:+.2e} s (nested grid with every other node removed)\n");
    }
    out += &optimality_text(r);
    out += &format!(
        "iterations: {} convex solves ({} smoothing), {} interior-point   solve time {:.3} s\n",
        r.scp_iterations, r.smoothing_iterations, r.interior_point_iterations, r.solve_time
    );
    out += "binding constraints:\n";
    out += &binding_text(r);
    let worst = match (&r.check.worst_row, r.check.worst_s) {
        (Some(row), Some(s)) => format!(" ({row} at s = {s:.4})"),
        _ => String::new(),
    };
    out += &format!(
        "dense check ({}× grid): max violation {:.2e} of the bound{worst}; at collocation points {:.2e}\n",
        r.check.dense_factor, r.check.dense_max, r.check.collocation_max
    );
    let tabulated = interpolated_rows(spec);
    if !tabulated.is_empty() {
        out += &format!(
            "  {}: checked as interpolated from the CSV's grid, not against the model it was sampled from\n",
            tabulated.join(", ")
        );
    }
    out
}

/// What is proven about `T*` in the discrete problem, where it is not the exact optimum: the
/// sweep's gap bound, or that SCP ends at a stationary point. Empty when certified.
fn optimality_text(r: &ResultFile) -> String {
    match &r.optimality {
        Some(o) if !o.certified => match (o.gap_bound, o.time_lower_bound) {
            (Some(gap), Some(lower)) => format!(
                "optimality: T* within {gap:.2e} s of the discrete optimum (the sweep's lower bound {lower:.4} s)\n"
            ),
            _ => "optimality: a stationary point of SCP (velocity-linear rows), its distance to the discrete \
                  optimum not bounded\n"
                .into(),
        },
        _ => String::new(),
    }
}

/// The `constraint[i]` keys of the user rows: the dense check evaluates them by linear
/// interpolation of their table, not the user's model.
fn interpolated_rows(spec: &Spec) -> Vec<String> {
    let kinds = spec.tables.constraints.iter().map(|c| c.kind());
    kinds.enumerate().filter(|(_, k)| *k == "user_rows").map(|(i, _)| format!("constraint[{}]", i + 1)).collect()
}

/// The JSON summary of a solve (`--json`).
pub fn summary_json(spec: &Spec, r: &ResultFile) -> serde_json::Value {
    let binding: Vec<serde_json::Value> = binding_spans(r)
        .iter()
        .map(|(row, a, b, _)| serde_json::json!({"row": row, "s_start": a, "s_end": b}))
        .collect();
    serde_json::json!({
        "problem_file": spec.file.display().to_string(),
        "dof": spec.dof(),
        "path": spec.path.note,
        "traversal_time": r.traversal_time,
        "time_optimal": r.time_optimal,
        "t_error_estimate": r.t_error_estimate,
        "optimality": r.optimality,
        "intervals": r.intervals,
        "discretisation": r.discretisation,
        "status": r.status,
        "backend": r.backend,
        "scp_iterations": r.scp_iterations,
        "smoothing_iterations": r.smoothing_iterations,
        "interior_point_iterations": r.interior_point_iterations,
        "solve_time": r.solve_time,
        "check": r.check,
        "check_interpolated_rows": interpolated_rows(spec),
        "binding": binding,
    })
}
