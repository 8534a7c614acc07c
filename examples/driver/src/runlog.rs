//! The driver's MCAP log, through pvc-log's public writer (the only file that uses it):
//! one `/driver/period` message per control period with timing, packet loss, the PVC's
//! state and reason, and the tracking error; a `/driver/summary` at the end.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use pvc_log::{Channel, LogError, LogFile, McapLog};
use serde::Serialize;
use serde_json::json;

/// One control period of the driver.
#[derive(Clone, Debug, Default, Serialize)]
pub struct PeriodRecord {
    /// Driver time at wake-up (s).
    pub t: f64,
    /// Time since the previous wake-up (s).
    pub period: f64,
    /// Wake-up minus deadline (s).
    pub jitter: f64,
    /// The work of this period ended after the next deadline.
    pub deadline_miss: bool,
    /// State packets lost so far (sequence gaps).
    pub lost_packets: u64,
    /// Age of the measurement used (s).
    pub measurement_age: f64,
    /// Path parameter σ.
    pub sigma: f64,
    /// σ̇ (1/s).
    pub sigma_dot: f64,
    /// Speed scale κ.
    pub speed_scale: f64,
    /// The PVC's reason.
    pub reason: String,
    /// The follower's state.
    pub state: String,
    /// `max_j |q_ref,j − q_meas,j|` (rad).
    pub tracking_error: f64,
    /// Position reference (rad).
    pub q_ref: Vec<f64>,
    /// Measured positions (rad).
    pub q_meas: Vec<f64>,
}

/// An open driver log.
pub struct DriverLog {
    log: McapLog<LogFile>,
    period: Channel,
    summary: Channel,
}

fn schema(title: &str) -> serde_json::Value {
    json!({ "type": "object", "title": title, "description": "units: s, rad, 1/s; see examples/driver/README.md" })
}

impl DriverLog {
    /// Creates the log at `path`.
    pub fn create(path: &Path) -> Result<Self, LogError> {
        let mut log = McapLog::new(LogFile::create(path)?, path)?;
        let none = BTreeMap::new();
        let period = log.add_channel("/driver/period", "pvc.DriverPeriod", &schema("driver period"), &none)?;
        let summary = log.add_channel("/driver/summary", "pvc.DriverSummary", &schema("driver summary"), &none)?;
        Ok(Self { log, period, summary })
    }

    /// Writes one period.
    pub fn period(&mut self, r: &PeriodRecord) -> Result<(), LogError> {
        self.log.write(self.period, r.t, r)
    }

    /// Writes the summary and finishes the file.
    pub fn finish<T: Serialize>(mut self, t: f64, summary: &T) -> Result<PathBuf, LogError> {
        self.log.write(self.summary, t, summary)?;
        self.log.finish()?.commit()
    }
}
