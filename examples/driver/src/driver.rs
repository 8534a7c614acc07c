//! The driver side: the pvc-core [`Follower`] on a fixed-period loop that sleeps to absolute
//! deadlines. Each period: take the newest state message (older or duplicate ones are late
//! and dropped; sequence gaps count as lost), step the follower with that measurement and its
//! age (a lost packet leaves the last measurement, older: within
//! [`FollowerSettings::max_measurement_age`] the setpoint goes on without a jump, beyond it
//! the follower fault-stops along the path), send the reference, log the period.

use std::io;
use std::time::Duration;

use pvc_core::follower::{Follower, FollowerSettings, FollowerState, Measurement};
use pvc_core::plan::PlanView;
use pvc_core::MAX_DOF;
use serde::Serialize;

use crate::clock::Ticker;
use crate::message::{CommandMessage, StateMessage, MAX_MESSAGE};
use crate::runlog::{DriverLog, PeriodRecord};
use crate::transport::Transport;

/// How the driver runs.
#[derive(Clone, Copy, Debug)]
pub struct DriverOptions {
    /// The follower's settings (its PVC's `h` is the loop's period).
    pub follower: FollowerSettings,
    /// Give up after this long (s).
    pub max_time: f64,
    /// Stop this long (s) after a fault stop came to rest.
    pub fault_hold: f64,
    /// Give up if no robot answers the hello within this long (s).
    pub hello_timeout: f64,
    /// The speed override `κ`.
    pub speed_override: f64,
}

impl Default for DriverOptions {
    fn default() -> Self {
        let follower = FollowerSettings { max_measurement_age: 0.02, ..FollowerSettings::default() };
        Self { follower, max_time: 60.0, fault_hold: 0.3, hello_timeout: 5.0, speed_override: 1.0 }
    }
}

/// What the run did (printed as JSON by `pvc-driver drive`).
#[derive(Clone, Debug, Default, Serialize)]
pub struct DriverSummary {
    /// `reached_end`, `fault_stop`, `time_limit` or `no_robot`.
    pub outcome: String,
    /// Control periods run.
    pub periods: u64,
    /// Time from the first state to the end (s).
    pub duration: f64,
    /// State packets lost (sequence gaps).
    pub lost_packets: u64,
    /// State packets that arrived after a newer one (dropped).
    pub late_packets: u64,
    /// Periods whose work ended after the next deadline.
    pub deadline_misses: u64,
    /// Deadlines skipped after waking more than a period late.
    pub skipped_deadlines: u64,
    /// Wake-up lateness against the deadline: median, 99th percentile, largest (µs).
    pub jitter_p50_us: f64,
    /// See [`jitter_p50_us`](Self::jitter_p50_us).
    pub jitter_p99_us: f64,
    /// See [`jitter_p50_us`](Self::jitter_p50_us).
    pub jitter_max_us: f64,
    /// Largest `|q_ref − q_meas|` over joints and periods (rad).
    pub max_tracking_error: f64,
    /// Largest excess of the feed-forward input over its limits (input unit; 0: within).
    pub max_input_excess: f64,
    /// Largest `|Δq_ref − h (q̇_ref,k + q̇_ref,k+1)/2|` between periods (rad): a setpoint jump
    /// would show here.
    pub max_setpoint_step_error: f64,
    /// Periods with a refused measurement.
    pub fault_periods: u64,
    /// σ at the end.
    pub final_sigma: f64,
    /// The follower's state at the end.
    pub final_state: String,
}

/// Latest state received and when.
struct Latest {
    msg: StateMessage,
    received: f64,
}

/// Drains the link: the newest state, counting lost and late ones.
fn drain<T: Transport>(link: &mut T, now: f64, latest: &mut Option<Latest>, s: &mut DriverSummary) -> io::Result<()> {
    let mut buf = [0u8; MAX_MESSAGE];
    while let Some(len) = link.try_recv(&mut buf)? {
        let Some(msg) = StateMessage::decode(&buf[..len]) else { continue };
        match latest.as_ref().map(|l| l.msg.seq) {
            Some(last) if msg.seq <= last => s.late_packets += 1,
            last => {
                s.lost_packets += last.map_or(0, |l| u64::from(msg.seq - l - 1));
                *latest = Some(Latest { msg, received: now });
            }
        }
    }
    Ok(())
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

/// Runs the driver on `link` until the end of the path, a fault stop at rest, or the time
/// limit; logs every period to `log` if given.
pub fn run_driver<T: Transport>(
    mut link: T,
    view: PlanView<'_>,
    o: &DriverOptions,
    mut log: Option<&mut DriverLog>,
) -> Result<DriverSummary, Box<dyn std::error::Error + Send + Sync>> {
    let h = o.follower.pvc.h;
    let (u_min, u_max) = view.model.input_limits();
    let mut follower = Follower::new(view, o.follower)?;
    follower.set_speed_override(o.speed_override);
    let n = follower.plan().summary.dof;
    let mut s = DriverSummary::default();
    let mut latest = None;
    let mut ticker = Ticker::new(Duration::from_secs_f64(h));
    let mut buf = [0u8; MAX_MESSAGE];
    let mut seq = 0u32;
    // hello until the robot streams
    while latest.is_none() {
        let tick = ticker.wait();
        if tick.now > o.hello_timeout {
            s.outcome = "no_robot".into();
            return Ok(s);
        }
        let hello = CommandMessage {
            seq,
            ack: 0,
            hello: true,
            finished: false,
            time: tick.now,
            dof: n,
            q_ref: [0.0; MAX_DOF],
            qd_ref: [0.0; MAX_DOF],
        };
        seq += 1;
        let len = hello.encode(&mut buf);
        link.send(&buf[..len])?;
        drain(&mut link, tick.now, &mut latest, &mut s)?;
    }
    s.lost_packets = 0;
    let start = ticker.elapsed();
    let mut lateness = Vec::with_capacity((o.max_time / h) as usize + 1);
    let mut prev: Option<([f64; MAX_DOF], [f64; MAX_DOF])> = None;
    let mut last_wake = start;
    let mut rest_since = None;
    loop {
        let tick = ticker.wait();
        s.skipped_deadlines += tick.skipped;
        lateness.push(tick.lateness);
        drain(&mut link, tick.now, &mut latest, &mut s)?;
        let l = latest.as_ref().expect("a state arrived in the hello phase");
        let age = tick.now - l.received;
        let sp = follower.step(&Measurement { q: &l.msg.q[..n], qd: &l.msg.qd[..n], age });
        let cmd = CommandMessage {
            seq,
            ack: l.msg.seq,
            hello: false,
            finished: sp.state == FollowerState::Finished,
            time: tick.now,
            dof: n,
            q_ref: sp.q_ref,
            qd_ref: sp.qd_ref,
        };
        seq = seq.wrapping_add(1);
        let len = cmd.encode(&mut buf);
        link.send(&buf[..len])?;
        // checks of the setpoint: input within limits, no jump between periods
        let mut tracking = 0.0f64;
        for j in 0..n {
            s.max_input_excess = s.max_input_excess.max(sp.input[j] - u_max[j]).max(u_min[j] - sp.input[j]);
            tracking = tracking.max((sp.q_ref[j] - l.msg.q[j]).abs());
            if let Some((q, qd)) = prev {
                let step = (sp.q_ref[j] - q[j]) - 0.5 * h * (sp.qd_ref[j] + qd[j]);
                s.max_setpoint_step_error = s.max_setpoint_step_error.max(step.abs());
            }
        }
        prev = Some((sp.q_ref, sp.qd_ref));
        s.max_tracking_error = s.max_tracking_error.max(tracking);
        s.fault_periods += u64::from(sp.issue.is_some());
        s.periods += 1;
        let miss = ticker.elapsed() > (tick.k + 1) as f64 * h;
        s.deadline_misses += u64::from(miss);
        if let Some(log) = log.as_deref_mut() {
            log.period(&PeriodRecord {
                t: tick.now,
                period: tick.now - last_wake,
                jitter: tick.lateness,
                deadline_miss: miss,
                lost_packets: s.lost_packets,
                measurement_age: age,
                sigma: sp.pvc.sigma,
                sigma_dot: sp.pvc.sigma_dot,
                speed_scale: sp.speed_scale,
                reason: sp.reason().as_str().into(),
                state: sp.state.as_str().into(),
                tracking_error: tracking,
                q_ref: sp.q_ref[..n].to_vec(),
                q_meas: l.msg.q[..n].to_vec(),
            })?;
        }
        last_wake = tick.now;
        let state = follower.state();
        if state == FollowerState::FaultStopped {
            let since = *rest_since.get_or_insert(tick.now);
            if tick.now - since >= o.fault_hold {
                s.outcome = "fault_stop".into();
                break;
            }
        }
        if state == FollowerState::Finished {
            s.outcome = "reached_end".into();
            for _ in 0..3 {
                link.send(&buf[..len])?;
            }
            break;
        }
        if tick.now - start > o.max_time {
            s.outcome = "time_limit".into();
            break;
        }
    }
    s.duration = ticker.elapsed() - start;
    lateness.sort_by(f64::total_cmp);
    s.jitter_p50_us = 1e6 * percentile(&lateness, 0.5);
    s.jitter_p99_us = 1e6 * percentile(&lateness, 0.99);
    s.jitter_max_us = 1e6 * lateness.last().copied().unwrap_or(0.0);
    s.final_sigma = follower.pvc().sigma();
    s.final_state = follower.state().as_str().into();
    Ok(s)
}
