//! What a closed-loop run logs, once for both faces: [`Recorder`], a pvc-core [`Sink`] that
//! writes every period (`/pvc/state`, `/joints`, `/tcp_error`), the nominal profile
//! (`/profile/nominal`, interleaved in log-time order), the events on `/log` (start, reason
//! changes, first profile scaling, the end) and counts the limiting joints; and
//! [`RunSummary`], the run's figures — the `summary` metadata record and the CLI's JSON.

use std::collections::BTreeMap;
use std::io::{Seek, Write};

use pvc_core::closed_loop::{RunMetrics, Sink, StepRecord, REASONS};
use pvc_core::pvc::{PvcSettings, Reason};
use serde::Serialize;

use crate::record::{joints_message, reason_name, state_message, tcp_message};
use crate::topics::{Level, NominalPoint, RunLog};
use crate::writer::LogError;

/// Most reason changes logged as `/log` events; the important ones (stall, invalid input,
/// stopping, stopped) are always logged.
pub const MAX_TRANSITION_EVENTS: usize = 40;

/// The sink of a logged run; every record is also handed to `inner` (the caller's own
/// series, or pvc-core's `NullSink`).
pub struct Recorder<'a, W: Write + Seek, S: Sink> {
    log: Option<&'a mut RunLog<W>>,
    inner: S,
    error: Option<LogError>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    nominal: Vec<NominalPoint>,
    next_nominal: usize,
    last_reason: Reason,
    last_t: f64,
    transitions: usize,
    scaling_logged: bool,
    limiting: Vec<u64>,
}

impl<'a, W: Write + Seek, S: Sink> Recorder<'a, W, S> {
    /// A recorder into `log` (or into nothing but `inner`), with the nominal profile's
    /// points and the input limits `lo`, `hi` (one per joint).
    pub fn new(log: Option<&'a mut RunLog<W>>, nominal: Vec<NominalPoint>, lo: &[f64], hi: &[f64], inner: S) -> Self {
        Self {
            log,
            inner,
            error: None,
            lo: lo.to_vec(),
            hi: hi.to_vec(),
            nominal,
            next_nominal: 0,
            last_reason: Reason::Off,
            last_t: 0.0,
            transitions: 0,
            scaling_logged: false,
            limiting: vec![0; lo.len()],
        }
    }

    fn put(&mut self, f: impl FnOnce(&mut RunLog<W>) -> Result<(), LogError>) {
        if self.error.is_some() {
            return;
        }
        if let Some(log) = self.log.as_deref_mut() {
            if let Err(e) = f(log) {
                self.error = Some(e);
            }
        }
    }

    /// Logs an event at time `t` (s).
    pub fn event(&mut self, t: f64, level: Level, text: &str) {
        self.put(|log| log.event(t, level, text));
    }

    /// The "started" event: the nominal profile's `T`, `T*` and the PVC's settings.
    pub fn started(&mut self, nominal_time: f64, t_star: f64, pvc: &PvcSettings) {
        let text = format!(
            "started: nominal T = {nominal_time:.4} s (T* = {t_star:.4} s), h = {} s, α = {}, k = {}",
            pvc.h, pvc.alpha, pvc.k
        );
        self.event(0.0, Level::Info, &text);
    }

    fn flush_nominal(&mut self, t: f64) {
        while let Some(p) = self.nominal.get(self.next_nominal).cloned() {
            if p.t > t {
                return;
            }
            self.put(|log| log.nominal(&p));
            self.next_nominal += 1;
        }
    }

    fn events(&mut self, rec: &StepRecord) {
        let (t, o) = (rec.t, &rec.pvc);
        if o.reason != self.last_reason {
            let joint = o.limiting_joint.map(|j| format!(", joint {}", j + 1)).unwrap_or_default();
            let text = format!("{} at σ = {:.4}{joint}", reason_name(o.reason), rec.sigma);
            let level = match o.reason {
                Reason::Stalled | Reason::InvalidInput | Reason::BoundsInverted => Level::Warning,
                _ => Level::Info,
            };
            let important =
                matches!(o.reason, Reason::Stalled | Reason::InvalidInput | Reason::Stopped | Reason::Stopping);
            if important || self.transitions < MAX_TRANSITION_EVENTS {
                self.event(t, level, &text);
            } else if self.transitions == MAX_TRANSITION_EVENTS {
                self.event(t, Level::Info, "further reason changes are not logged (see /pvc/state.reason)");
            }
            self.transitions += 1;
            self.last_reason = o.reason;
        }
        if !self.scaling_logged && o.gamma < 1.0 - 1e-9 {
            self.scaling_logged = true;
            let text = format!("scaling engaged: γ = {:.4} at σ = {:.4}", o.gamma, rec.sigma);
            self.event(t, Level::Info, &text);
        }
    }

    /// The end of the run: its event (info when it reached `sf`, else an error naming why),
    /// at the run's traversal time (or its last period, if later), then the rest of the
    /// nominal profile. Returns why the run failed, if it did.
    pub fn end(&mut self, m: &RunMetrics, t_star: f64, sf: f64, t_max: f64) -> Option<String> {
        let t_end = self.last_t.max(m.traversal_time);
        self.flush_nominal(t_end);
        let failure = match m.outcome {
            _ if m.reached_end() => {
                let text =
                    format!("reached the end: T = {:.4} s, T/T* = {:.4}", m.traversal_time, m.traversal_time / t_star);
                self.event(t_end, Level::Info, &text);
                None
            }
            Some(pvc_core::closed_loop::Outcome::Stalled) => Some(format!(
                "stalled at σ = {:.4} of {sf:.4} after {t_end:.3} s: the PVC came to rest short of the end",
                m.final_sigma
            )),
            _ => Some(format!(
                "did not reach the end of the path within t_max = {t_max} s (σ = {:.4} of {sf:.4}, last reason {})",
                m.final_sigma,
                reason_name(self.last_reason)
            )),
        };
        if let Some(text) = &failure {
            self.event(t_end, Level::Error, text);
        }
        self.flush_nominal(f64::INFINITY);
        failure
    }

    /// The first logging error, if any (logging stops at it; the run need not).
    pub fn take_error(&mut self) -> Option<LogError> {
        self.error.take()
    }

    /// Saturated periods per limiting joint (0-based index).
    pub fn limiting_periods(&self) -> &[u64] {
        &self.limiting
    }

    /// The inner sink, the limiting-joint counts and the first logging error.
    pub fn into_parts(self) -> (S, Vec<u64>, Option<LogError>) {
        (self.inner, self.limiting, self.error)
    }
}

impl<W: Write + Seek, S: Sink> Sink for Recorder<'_, W, S> {
    fn record(&mut self, rec: &StepRecord) {
        self.last_t = rec.t;
        self.flush_nominal(rec.t);
        self.events(rec);
        let o = &rec.pvc;
        if let Some(j) = o.limiting_joint {
            if o.limits_active && j < self.limiting.len() {
                self.limiting[j] += 1;
            }
        }
        let state = state_message(rec);
        let joints = joints_message(rec, &self.lo, &self.hi);
        self.put(|log| log.state(&state));
        self.put(|log| log.joints(&joints));
        if let Some(tcp) = tcp_message(rec) {
            self.put(|log| log.tcp_error(&tcp));
        }
        self.inner.record(rec);
    }
}

/// The figures of a run: the `summary` metadata of its log (every value as text) and the
/// CLI's `--json`; the same keys from both faces (docs/mcap-layout.md).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunSummary {
    /// How the run ended: `reached_end`, `time_limit`, `stalled` (or `running`).
    pub outcome: String,
    /// Whether σ reached sf.
    pub reached_end: bool,
    /// Traversal time `T` (s): when sf was reached, else the time simulated.
    pub traversal_time: f64,
    /// Time-optimal `T*` (s).
    pub optimal_traversal_time: f64,
    /// Traversal time of the nominal (possibly smoothed) profile (s).
    pub nominal_traversal_time: f64,
    /// `T / T*`, when sf was reached.
    pub time_ratio: Option<f64>,
    /// Control periods simulated.
    pub steps: u64,
    /// Largest `|q_ref − q|` (rad).
    pub max_joint_error: f64,
    /// Its joint (1-based).
    pub max_joint_error_joint: usize,
    /// Largest TCP error while moving (m), with kinematics.
    pub max_tcp_error: Option<f64>,
    /// Share of the periods with the PVC at a limit (dimensionless).
    pub limits_active_share: f64,
    /// Time at a limit (s).
    pub time_at_limits: f64,
    /// `γ` at the end.
    pub final_gamma: f64,
    /// `σ` at the end.
    pub final_sigma: f64,
    /// Per reason, the share of the moving periods (dimensionless); only reasons that occurred.
    pub reasons: BTreeMap<String, f64>,
    /// Saturated periods per limiting joint, `q1` first.
    pub limiting_joint_periods: Vec<u64>,
    /// Why the run failed, if it did.
    pub failure: Option<String>,
    /// Unit of the actuator inputs.
    pub input_unit: String,
    /// Unit of every figure.
    pub units: BTreeMap<String, String>,
}

impl RunSummary {
    /// From the loop's metrics and what the recorder counted.
    pub fn new(
        m: &RunMetrics,
        t_star: f64,
        nominal_time: f64,
        limiting: &[u64],
        failure: Option<String>,
        input_unit: &str,
    ) -> Self {
        let units = [
            ("traversal_time", "s"),
            ("optimal_traversal_time", "s"),
            ("nominal_traversal_time", "s"),
            ("max_joint_error", "rad"),
            ("max_tcp_error", "m"),
            ("time_at_limits", "s"),
            ("limits_active_share", "1"),
            ("reasons", "share of moving periods"),
        ];
        Self {
            outcome: m.outcome.map_or("running", |o| o.as_str()).to_string(),
            reached_end: m.reached_end(),
            traversal_time: m.traversal_time,
            optimal_traversal_time: t_star,
            nominal_traversal_time: nominal_time,
            time_ratio: m.reached_end().then_some(m.traversal_time / t_star),
            steps: m.steps,
            max_joint_error: m.max_joint_error,
            max_joint_error_joint: m.max_joint_error_joint + 1,
            max_tcp_error: m.max_tcp_error_mm.map(|x| x * 1e-3),
            limits_active_share: m.limits_active_share,
            time_at_limits: m.limits_active_share * m.traversal_time,
            final_gamma: m.final_gamma,
            final_sigma: m.final_sigma,
            reasons: reason_shares(m).into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
            limiting_joint_periods: limiting.to_vec(),
            failure,
            input_unit: input_unit.to_string(),
            units: units.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect(),
        }
    }

    /// The `summary` metadata entries: every field by name, numbers and maps as JSON text.
    pub fn entries(&self) -> BTreeMap<String, String> {
        let value = serde_json::to_value(self).unwrap_or_default();
        let mut out = BTreeMap::new();
        if let Some(map) = value.as_object() {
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
}

/// Per reason, the share of the moving periods (not stopped, not off), largest first.
pub fn reason_shares(m: &RunMetrics) -> Vec<(&'static str, f64)> {
    let moving = |r: &&Reason| !matches!(r, Reason::Stopped | Reason::Off);
    let total: u64 = REASONS.iter().filter(moving).map(|r| m.count(*r)).sum();
    let mut v: Vec<(&'static str, f64)> = REASONS
        .iter()
        .filter(moving)
        .map(|r| (reason_name(*r), m.count(*r) as f64 / total.max(1) as f64))
        .filter(|(_, x)| *x > 0.0)
        .collect();
    v.sort_by(|a, b| b.1.total_cmp(&a.1));
    v
}
