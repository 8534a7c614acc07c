//! The wire layout between the robot controller and the driver, shaped like ABB's Externally
//! Guided Motion (a state in, a joint reference out, every period) but fixed-size binary,
//! little-endian, documented here and in `examples/driver/README.md`.
//!
//! State (robot → driver), `24 + 16 n` bytes:
//!
//! | offset | type | field |
//! |---|---|---|
//! | 0 | `[u8; 4]` | magic `PVS1` |
//! | 4 | `u32` | sequence number (robot's, +1 per period) |
//! | 8 | `f64` | timestamp (s, robot clock since its start) |
//! | 16 | `u8` | number of joints `n` (1..=12) |
//! | 17 | `[u8; 7]` | zero |
//! | 24 | `[f64; n]` | joint positions `q` (rad) |
//! | 24 + 8n | `[f64; n]` | joint velocities `q̇` (rad/s) |
//!
//! Command (driver → robot), `32 + 16 n` bytes:
//!
//! | offset | type | field |
//! |---|---|---|
//! | 0 | `[u8; 4]` | magic `PVC1` |
//! | 4 | `u32` | sequence number (driver's, +1 per period) |
//! | 8 | `u32` | sequence number of the last state the driver used (0: none yet) |
//! | 12 | `u8` | flags: bit 0 hello (no reference yet), bit 1 finished (the robot may stop) |
//! | 13 | `u8` | number of joints `n` |
//! | 14 | `[u8; 2]` | zero |
//! | 16 | `f64` | timestamp (s, driver clock since its start) |
//! | 24 | `[u8; 8]` | zero |
//! | 32 | `[f64; n]` | joint position reference `q_ref` (rad) |
//! | 32 + 8n | `[f64; n]` | joint velocity reference `q̇_ref` (rad/s) |

use pvc_core::MAX_DOF;

/// Largest message (a command with 12 joints), bytes.
pub const MAX_MESSAGE: usize = 32 + 16 * MAX_DOF;

/// The robot's state in one period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateMessage {
    /// Sequence number.
    pub seq: u32,
    /// Robot time (s).
    pub time: f64,
    /// Number of joints.
    pub dof: usize,
    /// Positions (rad).
    pub q: [f64; MAX_DOF],
    /// Velocities (rad/s).
    pub qd: [f64; MAX_DOF],
}

/// The driver's reference in one period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CommandMessage {
    /// Sequence number.
    pub seq: u32,
    /// The last state's sequence number the driver used.
    pub ack: u32,
    /// No reference yet: the driver asks the robot to start streaming.
    pub hello: bool,
    /// The motion is over: the robot may stop.
    pub finished: bool,
    /// Driver time (s).
    pub time: f64,
    /// Number of joints.
    pub dof: usize,
    /// Position reference (rad).
    pub q_ref: [f64; MAX_DOF],
    /// Velocity reference (rad/s).
    pub qd_ref: [f64; MAX_DOF],
}

fn f64_at(b: &[u8], at: usize) -> f64 {
    let mut x = [0u8; 8];
    x.copy_from_slice(&b[at..at + 8]);
    f64::from_le_bytes(x)
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    let mut x = [0u8; 4];
    x.copy_from_slice(&b[at..at + 4]);
    u32::from_le_bytes(x)
}

fn joints(b: &[u8], at: usize, n: usize, out: &mut [f64; MAX_DOF]) {
    for (j, x) in out.iter_mut().enumerate().take(n) {
        *x = f64_at(b, at + 8 * j);
    }
}

fn dof_ok(n: usize, len: usize, header: usize) -> bool {
    (1..=MAX_DOF).contains(&n) && len == header + 16 * n
}

impl StateMessage {
    /// Writes the message into `buf` and returns its length.
    pub fn encode(&self, buf: &mut [u8; MAX_MESSAGE]) -> usize {
        let n = self.dof;
        buf[..24].fill(0);
        buf[0..4].copy_from_slice(b"PVS1");
        buf[4..8].copy_from_slice(&self.seq.to_le_bytes());
        buf[8..16].copy_from_slice(&self.time.to_le_bytes());
        buf[16] = n as u8;
        for j in 0..n {
            buf[24 + 8 * j..32 + 8 * j].copy_from_slice(&self.q[j].to_le_bytes());
            buf[24 + 8 * (n + j)..32 + 8 * (n + j)].copy_from_slice(&self.qd[j].to_le_bytes());
        }
        24 + 16 * n
    }

    /// Reads a message; `None` for anything that is not a well-formed state.
    pub fn decode(b: &[u8]) -> Option<Self> {
        if b.len() < 24 || &b[0..4] != b"PVS1" {
            return None;
        }
        let n = usize::from(b[16]);
        if !dof_ok(n, b.len(), 24) {
            return None;
        }
        let mut m = Self { seq: u32_at(b, 4), time: f64_at(b, 8), dof: n, q: [0.0; MAX_DOF], qd: [0.0; MAX_DOF] };
        joints(b, 24, n, &mut m.q);
        joints(b, 24 + 8 * n, n, &mut m.qd);
        Some(m)
    }
}

impl CommandMessage {
    /// Writes the message into `buf` and returns its length.
    pub fn encode(&self, buf: &mut [u8; MAX_MESSAGE]) -> usize {
        let n = self.dof;
        buf[..32].fill(0);
        buf[0..4].copy_from_slice(b"PVC1");
        buf[4..8].copy_from_slice(&self.seq.to_le_bytes());
        buf[8..12].copy_from_slice(&self.ack.to_le_bytes());
        buf[12] = u8::from(self.hello) | u8::from(self.finished) << 1;
        buf[13] = n as u8;
        buf[16..24].copy_from_slice(&self.time.to_le_bytes());
        for j in 0..n {
            buf[32 + 8 * j..40 + 8 * j].copy_from_slice(&self.q_ref[j].to_le_bytes());
            buf[32 + 8 * (n + j)..40 + 8 * (n + j)].copy_from_slice(&self.qd_ref[j].to_le_bytes());
        }
        32 + 16 * n
    }

    /// Reads a message; `None` for anything that is not a well-formed command.
    pub fn decode(b: &[u8]) -> Option<Self> {
        if b.len() < 32 || &b[0..4] != b"PVC1" {
            return None;
        }
        let n = usize::from(b[13]);
        if !dof_ok(n, b.len(), 32) {
            return None;
        }
        let mut m = Self {
            seq: u32_at(b, 4),
            ack: u32_at(b, 8),
            hello: b[12] & 1 != 0,
            finished: b[12] & 2 != 0,
            time: f64_at(b, 16),
            dof: n,
            q_ref: [0.0; MAX_DOF],
            qd_ref: [0.0; MAX_DOF],
        };
        joints(b, 32, n, &mut m.q_ref);
        joints(b, 32 + 8 * n, n, &mut m.qd_ref);
        Some(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_round_trip_at_the_documented_offsets() {
        let mut s = StateMessage { seq: 7, time: 1.25, dof: 2, q: [0.0; MAX_DOF], qd: [0.0; MAX_DOF] };
        s.q[..2].copy_from_slice(&[0.5, -1.0]);
        s.qd[..2].copy_from_slice(&[2.0, 3.0]);
        let mut buf = [0u8; MAX_MESSAGE];
        let len = s.encode(&mut buf);
        assert_eq!(len, 24 + 32);
        assert_eq!(f64_at(&buf, 24 + 8), -1.0);
        assert_eq!(f64_at(&buf, 24 + 16), 2.0);
        assert_eq!(StateMessage::decode(&buf[..len]), Some(s));
        assert_eq!(StateMessage::decode(&buf[..len - 1]), None);
        let mut c = CommandMessage {
            seq: 9,
            ack: 7,
            hello: false,
            finished: true,
            time: 2.0,
            dof: 2,
            q_ref: s.q,
            qd_ref: s.qd,
        };
        c.q_ref[0] = 0.25;
        let len = c.encode(&mut buf);
        assert_eq!((len, buf[12], u32_at(&buf, 8)), (32 + 32, 2, 7));
        assert_eq!(f64_at(&buf, 32), 0.25);
        assert_eq!(CommandMessage::decode(&buf[..len]), Some(c));
        assert_eq!(StateMessage::decode(&buf[..len]), None);
    }
}
