//! A fixed-period loop that sleeps to absolute deadlines `t0 + k h` (never `sleep(h)` after
//! the work, which drifts by the work's duration every period).

use std::time::{Duration, Instant};

/// Deadlines `start + k · period`.
pub struct Ticker {
    start: Instant,
    period: Duration,
    k: u64,
}

/// When one period began, against its deadline.
#[derive(Clone, Copy, Debug)]
pub struct Tick {
    /// Period index `k`.
    pub k: u64,
    /// Time since the start (s) at wake-up.
    pub now: f64,
    /// Wake-up minus deadline (s, ≥ 0 up to the clock's resolution).
    pub lateness: f64,
    /// Deadlines skipped because the loop woke up more than a period late.
    pub skipped: u64,
}

impl Ticker {
    /// A ticker of `period` starting now.
    pub fn new(period: Duration) -> Self {
        Self { start: Instant::now(), period, k: 0 }
    }

    /// Seconds since the start.
    pub fn elapsed(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    /// Sleeps to the next deadline and returns it. A loop more than a period late skips the
    /// deadlines it missed (counted) instead of running them back to back.
    pub fn wait(&mut self) -> Tick {
        let deadline = self.start + self.period * self.k as u32;
        let now = Instant::now();
        if deadline > now {
            std::thread::sleep(deadline - now);
        }
        let woke = Instant::now();
        let lateness = woke.saturating_duration_since(deadline);
        let skipped = (lateness.as_nanos() / self.period.as_nanos().max(1)) as u64;
        let tick =
            Tick { k: self.k, now: (woke - self.start).as_secs_f64(), lateness: lateness.as_secs_f64(), skipped };
        self.k += 1 + skipped;
        tick
    }
}
