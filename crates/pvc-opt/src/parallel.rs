//! The loops over a grid's intervals split over the cores.
//!
//! The first order's rows between the nodes (the chord samples), the dense check and the
//! a-priori estimate of the grid are independent per interval: the intervals are cut into
//! chunks of [`CHUNK`] (fixed boundaries, whatever the number of cores), each chunk is
//! computed from scratch with its own buffers, the chunks are shared out over scoped
//! threads, and the results are put together in order. So a solve gives the same answer, bit
//! for bit, on any number of cores, and where no thread can be made, when the chunks run on
//! the calling thread instead.
//!
//! Helper threads take only cores that nothing of pvc holds ([`reserve`]): not the caller's,
//! not another solve's (a solve counts its thread from start to end, [`occupy`]), not
//! another helper's (the error estimate's coarse solve holds one while it runs). More
//! runnable threads than cores would make a chunk wait for the scheduler's next time slice,
//! milliseconds, in a solve of a few. Not chunked: the second order's polytopes (megabytes
//! per solve, which helper threads allocate from memory of their own: the page faults cost
//! more than the split saves, benches/README.md) and the sweep (sequential by nature).

use std::cell::Cell;
use std::ops::Range;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::OnceLock;

/// Intervals per chunk: small enough to share the intervals out evenly.
const CHUNK: usize = 64;

/// Fewest intervals worth a thread of their own. A thread costs tens of microseconds to
/// start; the dense check spends about 1 µs on an interval (6 joints, 9 points), the chord
/// samples about 0.6 µs.
const PER_THREAD: usize = 256;

/// `f` on the chunks `0..CHUNK`, `CHUNK..2·CHUNK`, … of `0..n` (one chunk `0..0` where `n =
/// 0`), the results in the chunks' order. Runs of consecutive chunks go to this thread and
/// to at most one helper per free core ([`reserve`]) and per [`PER_THREAD`] intervals; a run
/// whose thread cannot be made is computed here too. A panic in a chunk is resumed here.
pub(crate) fn chunks<T: Send>(n: usize, f: impl Fn(Range<usize>) -> T + Sync) -> Vec<T> {
    let count = n.div_ceil(CHUNK).max(1);
    let chunk = |i: usize| i * CHUNK..((i + 1) * CHUNK).min(n);
    let _me = occupy();
    let helpers = reserve((n / PER_THREAD).saturating_sub(1));
    let threads = 1 + helpers.count();
    let run = |t: usize| -> Vec<T> { (t * count / threads..(t + 1) * count / threads).map(|i| f(chunk(i))).collect() };
    if threads == 1 {
        return run(0);
    }
    let run = &run;
    std::thread::scope(|scope| {
        let spawned: Vec<_> = (1..threads)
            .map(|t| {
                let thread = std::thread::Builder::new().name("pvc-chunks".into());
                let work = move || {
                    Helpers::adopt();
                    run(t)
                };
                (t, thread.spawn_scoped(scope, work).ok())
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

/// Threads of pvc at work in this process: the callers of a solve or of [`chunks`]
/// ([`occupy`]) and the helpers they hold ([`Helpers`]).
static BUSY: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// This thread is counted in [`BUSY`] (as a caller, or as the helper it was made for).
    static COUNTED: Cell<bool> = const { Cell::new(false) };
}

/// Counts this thread in [`BUSY`] until the guard drops (nothing where it is counted
/// already). A solve holds it from start to end, so that solves running at once on several
/// threads leave each other the cores instead of adding helpers to them.
pub(crate) fn occupy() -> Occupied {
    if COUNTED.get() {
        return Occupied(false);
    }
    COUNTED.set(true);
    BUSY.fetch_add(1, Ordering::AcqRel);
    Occupied(true)
}

/// This thread counted by [`occupy`], until dropped.
pub(crate) struct Occupied(bool);

impl Drop for Occupied {
    fn drop(&mut self) {
        if self.0 {
            COUNTED.set(false);
            BUSY.fetch_sub(1, Ordering::AcqRel);
        }
    }
}

/// Up to `want` helper threads: as many as there are cores not busy ([`BUSY`]: this caller,
/// other solves, the helpers already running; none on one core). Held until the [`Helpers`]
/// is dropped; each helper thread starts by [`Helpers::adopt`].
pub(crate) fn reserve(want: usize) -> Helpers {
    let _me = occupy();
    let mut busy = BUSY.load(Ordering::Relaxed);
    loop {
        let take = want.min(cores().saturating_sub(busy));
        if take == 0 {
            return Helpers(0);
        }
        match BUSY.compare_exchange_weak(busy, busy + take, Ordering::AcqRel, Ordering::Relaxed) {
            Ok(_) => return Helpers(take),
            Err(now) => busy = now,
        }
    }
}

/// Cores held for helper threads ([`reserve`]), given back when dropped.
pub(crate) struct Helpers(usize);

impl Helpers {
    /// How many.
    pub(crate) fn count(&self) -> usize {
        self.0
    }

    /// Marks the calling helper thread as counted already (its core is among these), so
    /// that the [`chunks`] it calls do not count it again.
    pub(crate) fn adopt() {
        COUNTED.set(true);
    }
}

impl Drop for Helpers {
    fn drop(&mut self) {
        BUSY.fetch_sub(self.0, Ordering::AcqRel);
    }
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
    fn a_solve_with_no_core_free_gives_the_same_answer_to_the_last_bit() {
        use crate::models::{AccelerationLimits, VelocityLimits};
        let flat = [0.0, 0.0, 1.0, -0.5, 0.3, 0.8, 1.5, 0.2];
        let path = crate::path::CubicSpline::through_waypoints(&flat, 2, &Default::default()).expect("a spline");
        let problem = crate::Problem::new(std::sync::Arc::new(path))
            .with(VelocityLimits::new(vec![1.0, 1.5]).expect("limits"))
            .with(AccelerationLimits::symmetric(vec![2.0, 3.0]).expect("limits"));
        let st = crate::SolveSettings { intervals: 1000, ..Default::default() };
        let free = crate::solve(&problem, &st).expect("solves");
        // every core taken (by other tests' solves too, where they run beside this one): the
        // chunks and the estimate's coarse solve then run on this thread, one after the other
        let held = reserve(usize::MAX);
        let busy = crate::solve(&problem, &st).expect("solves");
        drop(held);
        assert_eq!((free.b, free.t_error_estimate), (busy.b, busy.t_error_estimate));
        assert_eq!(free.check.dense_max, busy.check.dense_max);
    }

    #[test]
    fn solves_at_once_leave_each_other_the_cores() {
        // this thread and one beside it count as busy: at most the other cores are free
        // (other tests running at once can only take more)
        let _me = occupy();
        let (tx, rx) = std::sync::mpsc::channel();
        let (done_tx, done_rx) = std::sync::mpsc::channel::<()>();
        let other = std::thread::spawn(move || {
            let _it = occupy();
            tx.send(()).expect("main waits");
            done_rx.recv().ok();
        });
        rx.recv().expect("the other thread is counted");
        assert!(reserve(usize::MAX).count() <= cores().saturating_sub(2));
        done_tx.send(()).expect("the other thread waits");
        other.join().expect("no panic");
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
