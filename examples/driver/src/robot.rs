//! The robot-controller side: the plan's joint models as the simulated robot (pvc-core's
//! `JointPlant`, exact zero-order hold, input limits, Gaussian measurement noise), a servo
//! `u = q̇_ref / K + k_p (q_ref − q_meas)` on the latest reference, one state message out
//! every period at absolute deadlines. A lost command is bridged by extrapolating the last
//! reference at its velocity, so the robot never sees a jump.

use std::io;
use std::time::Duration;

use pvc_core::path::PathEval;
use pvc_core::plan::{PlanModel, PlanView};
use pvc_core::plant::{JointPlant, Plant};
use pvc_core::MAX_DOF;
use serde::Serialize;

use crate::clock::Ticker;
use crate::message::{CommandMessage, StateMessage, MAX_MESSAGE};
use crate::transport::Transport;

/// How the simulated robot behaves.
#[derive(Clone, Copy, Debug)]
pub struct RobotOptions {
    /// Control period (s).
    pub h: f64,
    /// Measurement noise standard deviations: positions (rad), velocities (rad/s).
    pub noise_std: (f64, f64),
    /// Seed of the noise.
    pub seed: u64,
    /// Servo position gain `k_p` (1/s).
    pub kp: f64,
    /// Stop after this long without a command (s).
    pub idle_timeout: f64,
}

impl Default for RobotOptions {
    fn default() -> Self {
        Self { h: 0.004, noise_std: (1e-5, 1e-4), seed: 1, kp: 20.0, idle_timeout: 1.0 }
    }
}

/// What the robot saw.
#[derive(Clone, Debug, Default, Serialize)]
pub struct RobotReport {
    /// Periods run.
    pub periods: u64,
    /// Commands received.
    pub commands: u64,
    /// Periods bridged by extrapolation (no new command).
    pub extrapolated: u64,
    /// Why it stopped: `finished` or `idle`.
    pub ended: String,
}

/// Why the robot could not start.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// The plan's model is not the joint models this robot simulates.
    #[error("the simulated robot needs a plan with joint models (K, T, input limits)")]
    Model,
    /// The plant refused the plan's model.
    #[error("simulated robot: {0}")]
    Plant(pvc_core::plant::PlantError),
    /// The transport failed.
    #[error("robot transport: {0}")]
    Io(#[from] io::Error),
}

/// Runs the robot until the driver says finished or goes quiet.
pub fn run_robot<T: Transport>(mut link: T, view: &PlanView<'_>, o: &RobotOptions) -> Result<RobotReport, RobotError> {
    let PlanModel::JointModels { k, t, u_min, u_max } = view.model else {
        return Err(RobotError::Model);
    };
    let n = k.len();
    let (mut q0, mut dq, mut ddq) = ([0.0; MAX_DOF], [0.0; MAX_DOF], [0.0; MAX_DOF]);
    let (s0, _) = view.path.s_range();
    view.path.eval(s0, &mut q0[..n], &mut dq[..n], &mut ddq[..n]);
    let mut plant = JointPlant::new(k, t, &q0[..n])
        .and_then(|p| p.with_input_limits(u_min, u_max))
        .and_then(|p| p.with_noise(&[o.noise_std.0; MAX_DOF][..n], &[o.noise_std.1; MAX_DOF][..n], o.seed))
        .map_err(RobotError::Plant)?;
    let mut ticker = Ticker::new(Duration::from_secs_f64(o.h));
    let (mut q_ref, mut qd_ref) = (q0, [0.0; MAX_DOF]);
    let (mut q, mut qd) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
    let mut report = RobotReport::default();
    let (mut last_seq, mut last_command_time, mut streaming) = (None::<u32>, 0.0, false);
    let mut buf = [0u8; MAX_MESSAGE];
    loop {
        let tick = ticker.wait();
        let mut fresh = false;
        while let Some(len) = link.try_recv(&mut buf)? {
            let Some(c) = CommandMessage::decode(&buf[..len]) else { continue };
            report.commands += 1;
            last_command_time = tick.now;
            streaming = true;
            if c.finished {
                report.ended = "finished".into();
                return Ok(report);
            }
            if c.hello || c.dof != n || last_seq.is_some_and(|s| c.seq <= s) {
                continue; // a hello, a foreign layout, or a late (reordered) command
            }
            last_seq = Some(c.seq);
            q_ref[..n].copy_from_slice(&c.q_ref[..n]);
            qd_ref[..n].copy_from_slice(&c.qd_ref[..n]);
            fresh = true;
        }
        if streaming && tick.now - last_command_time > o.idle_timeout {
            report.ended = "idle".into();
            return Ok(report);
        }
        if !fresh && last_seq.is_some() {
            report.extrapolated += 1;
            for j in 0..n {
                q_ref[j] += qd_ref[j] * o.h;
            }
        }
        plant.measure(&mut q[..n], &mut qd[..n]);
        let mut u = [0.0; MAX_DOF];
        for j in 0..n {
            u[j] = qd_ref[j] / k[j] + o.kp * (q_ref[j] - q[j]);
        }
        if streaming {
            let msg = StateMessage { seq: report.periods as u32, time: tick.now, dof: n, q, qd };
            let len = msg.encode(&mut buf);
            link.send(&buf[..len])?;
        }
        plant.step(&u[..n], o.h);
        report.periods += 1;
    }
}
