//! The loops over a grid's intervals split over the cores.
//!
//! The rows between the nodes, the dense check and the a-priori estimate of the grid are
//! independent per interval: the intervals are cut into chunks of [`CHUNK`] (fixed
//! boundaries, whatever the number of cores), each chunk is computed from scratch with its own
//! buffers (a loop that carries state from one interval to the next, as the second order's
//! projection warm-starts from the previous interval, starts cold at each chunk), the
//! chunks are shared out over scoped threads, and the results are put together in order. So
//! a solve gives the same answer, bit for bit, on any number of cores, and where no thread can
//! be made, when the chunks run on the calling thread instead.

use std::ops::Range;
use std::sync::OnceLock;

/// Intervals per chunk: small enough to share the intervals out evenly.
pub const CHUNK: usize = 64;

/// Fewest intervals worth a thread of their own. A thread costs tens of microseconds to
/// start; the dense check spends about 1 µs on an interval (6 joints, 9 points), the chord
/// samples about 0.6 µs.
const PER_THREAD: usize = 256;

/// `f` on the chunks `0..CHUNK`, `CHUNK..2·CHUNK`, … of `0..n` (one chunk `0..0` where `n =
/// 0`), the results in the chunks' order. Runs of consecutive chunks go to at most one thread
/// per core and per [`PER_THREAD`] intervals; the first run is computed on this thread, as is a run whose thread cannot be
/// made. A panic in a chunk is resumed here.
pub(crate) fn chunks<T: Send>(n: usize, f: impl Fn(Range<usize>) -> T + Sync) -> Vec<T> {
    let count = n.div_ceil(CHUNK).max(1);
    let chunk = |i: usize| i * CHUNK..((i + 1) * CHUNK).min(n);
    let threads = cores().min(n / PER_THREAD).max(1);
    let run = |t: usize| -> Vec<T> { (t * count / threads..(t + 1) * count / threads).map(|i| f(chunk(i))).collect() };
    if threads == 1 {
        return run(0);
    }
    let run = &run;
    std::thread::scope(|scope| {
        let spawned: Vec<_> = (1..threads)
            .map(|t| {
                let thread = std::thread::Builder::new().name("pvc-chunks".into());
                (t, thread.spawn_scoped(scope, move || run(t)).ok())
            })
            .collect();
        let mut out = run(0);
        for (t, handle) in spawned {
            out.extend(match handle {
                Some(h) => h.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
                None => run(t),
            });
        }
        out
    })
}

/// [`chunks`] for a `Vec` per chunk: one `Vec` in the order of the intervals.
pub(crate) fn concat<T: Send>(n: usize, f: impl Fn(Range<usize>) -> Vec<T> + Sync) -> Vec<T> {
    let parts = chunks(n, f);
    let mut out = Vec::with_capacity(parts.iter().map(Vec::len).sum());
    parts.into_iter().for_each(|p| out.extend(p));
    out
}

/// The cores this process may use (1 where that is unknown), asked once.
fn cores() -> usize {
    static CORES: OnceLock<usize> = OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_chunks_cover_every_index_once_in_order_at_fixed_boundaries() {
        for n in [0, 1, CHUNK - 1, CHUNK, CHUNK + 1, 7 * CHUNK + 3] {
            let ranges = chunks(n, |r| r);
            assert_eq!(ranges.len(), n.div_ceil(CHUNK).max(1), "{n}");
            for (i, r) in ranges.iter().enumerate() {
                assert_eq!(*r, i * CHUNK..((i + 1) * CHUNK).min(n), "{n}");
            }
            assert_eq!(concat(n, |r| r.collect()), (0..n).collect::<Vec<_>>(), "{n}");
        }
    }

    #[test]
    #[should_panic(expected = "the last chunk")]
    fn a_panic_in_a_chunk_reaches_the_caller() {
        // on two cores or more the last chunk runs on a thread of its own
        let n = 4 * PER_THREAD;
        chunks(n, |r| {
            if r.end == n {
                panic!("the last chunk")
            }
        });
    }
}
