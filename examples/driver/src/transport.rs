//! How messages travel: [`Transport`] is all the loops see, so UDP is one file (`udp.rs`) and
//! an EGM (protobuf over UDP) or RTDE (TCP) adapter would be another. [`Lossy`] drops a
//! seeded fraction of the packets it sends, to test loss handling on a perfect loopback.

use std::io;

use pvc_core::rng::Rng;

/// A datagram link to the other side.
pub trait Transport {
    /// Sends one message.
    fn send(&mut self, message: &[u8]) -> io::Result<()>;
    /// Receives one message into `buf` if one is waiting (never blocks); its length.
    fn try_recv(&mut self, buf: &mut [u8]) -> io::Result<Option<usize>>;
}

/// Drops each sent message with probability `drop` (seeded), counting the drops.
pub struct Lossy<T> {
    inner: T,
    drop: f64,
    rng: Rng,
    /// Messages dropped so far.
    pub dropped: u64,
}

impl<T: Transport> Lossy<T> {
    /// Wraps `inner`; `drop` in `[0, 1]`.
    pub fn new(inner: T, drop: f64, seed: u64) -> Self {
        Self { inner, drop, rng: Rng::seed(seed), dropped: 0 }
    }
}

impl<T: Transport> Transport for Lossy<T> {
    fn send(&mut self, message: &[u8]) -> io::Result<()> {
        if self.drop > 0.0 && self.rng.uniform() < self.drop {
            self.dropped += 1;
            return Ok(());
        }
        self.inner.send(message)
    }

    fn try_recv(&mut self, buf: &mut [u8]) -> io::Result<Option<usize>> {
        self.inner.try_recv(buf)
    }
}
