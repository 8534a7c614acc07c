//! Writes a simulated run to MCAP with `pvc_log::RunLog` — the one writer the CLI uses too —
//! in the CLI's topic layout (`/pvc/state`, `/joints`, `/tcp_error`, `/profile/nominal`,
//! `/log`; see `docs/mcap-layout.md`), messages in log-time order, each made by `pvc_log`'s
//! mapping from a `StepRecord` (the CLI's too).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use pvc_core::closed_loop::{Outcome, RunMetrics, StepRecord};
use pvc_core::pvc::{PvcSettings, Reason};
use pvc_log::{Level, NominalPoint, RunInfo, RunLog};
use pvc_opt::solution::Solution;
use pvc_opt::trajectory::TimeLaw;
use pyo3::PyResult;

use crate::errors::LogError;
use crate::pvc::reason_name;

/// What `Run.write_mcap` hands over.
pub struct RunData<'a> {
    pub records: &'a [StepRecord],
    pub metrics: &'a RunMetrics,
    pub solution: &'a Solution,
    pub u_min: &'a [f64],
    pub u_max: &'a [f64],
    pub pvc: &'a PvcSettings,
    pub command: &'a str,
}

/// Most reason changes logged as `/log` events (as the CLI).
const MAX_TRANSITION_EVENTS: usize = 40;

fn log_err(e: pvc_log::LogError) -> pyo3::PyErr {
    LogError::new_err(e.to_string())
}

fn nominal_points(sol: &Solution) -> Vec<NominalPoint> {
    let times = TimeLaw::new(&sol.s, &sol.b).map(|l| l.node_times().to_vec()).unwrap_or_default();
    let nj = sol.tau_joints.len();
    (0..sol.s.len().min(times.len()))
        .map(|k| NominalPoint {
            t: times[k],
            s: sol.s[k],
            v1: sol.v1[k],
            v2: sol.v2[k],
            tau: sol.tau.get(k * nj..(k + 1) * nj).map(<[f64]>::to_vec).unwrap_or_default(),
            tau_normalized: sol.tau_normalized.get(k * nj..(k + 1) * nj).map(<[f64]>::to_vec).unwrap_or_default(),
        })
        .collect()
}

/// Reason changes and the first profile scaling, as the CLI logs them.
struct Events {
    last_reason: Reason,
    transitions: usize,
    scaling_logged: bool,
}

impl Events {
    fn put(&mut self, log: &mut RunLog, r: &StepRecord) -> PyResult<()> {
        let o = &r.pvc;
        if o.reason != self.last_reason {
            let joint = o.limiting_joint.map(|j| format!(", joint {}", j + 1)).unwrap_or_default();
            let text = format!("{} at σ = {:.4}{joint}", reason_name(o.reason), r.sigma);
            let level = match o.reason {
                Reason::Stalled | Reason::InvalidInput | Reason::BoundsInverted => Level::Warning,
                _ => Level::Info,
            };
            let important =
                matches!(o.reason, Reason::Stalled | Reason::InvalidInput | Reason::Stopped | Reason::Stopping);
            if important || self.transitions < MAX_TRANSITION_EVENTS {
                log.event(r.t, level, &text).map_err(log_err)?;
            } else if self.transitions == MAX_TRANSITION_EVENTS {
                log.event(r.t, Level::Info, "further reason changes are not logged (see /pvc/state.reason)")
                    .map_err(log_err)?;
            }
            self.transitions += 1;
            self.last_reason = o.reason;
        }
        if !self.scaling_logged && o.gamma < 1.0 - 1e-9 {
            self.scaling_logged = true;
            let text = format!("scaling engaged: γ = {:.4} at σ = {:.4}", o.gamma, r.sigma);
            log.event(r.t, Level::Info, &text).map_err(log_err)?;
        }
        Ok(())
    }
}

fn end_event(d: &RunData<'_>, t_end: f64) -> (Level, String) {
    let m = d.metrics;
    let t_star = d.solution.time_optimal;
    let sf = d.solution.s.last().copied().unwrap_or(1.0);
    match m.outcome {
        Some(Outcome::ReachedEnd) => (
            Level::Info,
            format!("reached the end: T = {:.4} s, T/T* = {:.4}", m.traversal_time, m.traversal_time / t_star),
        ),
        Some(Outcome::Stalled) => (
            Level::Error,
            format!(
                "stalled at σ = {:.4} of {sf:.4} after {t_end:.3} s: the PVC came to rest short of the end",
                m.final_sigma
            ),
        ),
        _ => (Level::Error, format!("did not reach the end of the path (σ = {:.4} of {sf:.4})", m.final_sigma)),
    }
}

fn summary(d: &RunData<'_>) -> BTreeMap<String, String> {
    let m = d.metrics;
    let mut e = BTreeMap::new();
    e.insert("traversal_time".into(), m.traversal_time.to_string());
    e.insert("time_optimal".into(), d.solution.time_optimal.to_string());
    e.insert("time_ratio".into(), m.time_ratio.map(|r| r.to_string()).unwrap_or_default());
    e.insert("reached_end".into(), m.reached_end().to_string());
    e.insert("steps".into(), m.steps.to_string());
    e.insert("max_joint_error".into(), m.max_joint_error.to_string());
    e.insert("max_tcp_error_mm".into(), m.max_tcp_error_mm.map(|x| x.to_string()).unwrap_or_default());
    e.insert("limits_active_share".into(), m.limits_active_share.to_string());
    e.insert("final_gamma".into(), m.final_gamma.to_string());
    e
}

/// Writes the run; the file appears only when complete (pvc_log writes to a temporary file
/// and renames it), and a failure half way still leaves a valid MCAP.
pub fn write(path: &Path, d: &RunData<'_>) -> PyResult<PathBuf> {
    let n = d.solution.dof;
    let mut extra = BTreeMap::new();
    extra.insert("source".into(), "python".into());
    let p = d.pvc;
    let info =
        RunInfo { command: d.command.to_string(), joints: n, input_unit: "rad/s".into(), extra, ..RunInfo::default() };
    let mut log = RunLog::create(path, &info).map_err(log_err)?;
    let text = format!(
        "started: nominal T = {:.4} s (T* = {:.4} s), h = {} s, α = {}, k = {}",
        d.solution.traversal_time, d.solution.time_optimal, p.h, p.alpha, p.k
    );
    log.event(0.0, Level::Info, &text).map_err(log_err)?;
    let mut nominal = nominal_points(d.solution).into_iter().peekable();
    let mut events = Events { last_reason: Reason::Off, transitions: 0, scaling_logged: false };
    for r in d.records {
        while let Some(pt) = nominal.next_if(|pt| pt.t <= r.t) {
            log.nominal(&pt).map_err(log_err)?;
        }
        events.put(&mut log, r)?;
        log.state(&pvc_log::state_message(r)).map_err(log_err)?;
        log.joints(&pvc_log::joints_message(r, d.u_min, d.u_max)).map_err(log_err)?;
        if let Some(tcp) = pvc_log::tcp_message(r) {
            log.tcp_error(&tcp).map_err(log_err)?;
        }
    }
    let t_end = d.records.last().map_or(0.0, |r| r.t);
    for pt in nominal.by_ref() {
        if pt.t > t_end {
            break;
        }
        log.nominal(&pt).map_err(log_err)?;
    }
    let (level, text) = end_event(d, t_end);
    log.event(t_end, level, &text).map_err(log_err)?;
    for pt in nominal {
        log.nominal(&pt).map_err(log_err)?;
    }
    log.summary(summary(d)).map_err(log_err)?;
    log.finish().map_err(log_err)
}
