//! Independent jobs on the machine's cores, with results in the jobs' order whatever the number
//! of threads: the sampled-data check's scenarios and the claims of `lipgen verify` are
//! independent, and their reports must read the same on one core as on many.
//!
//! Each worker is a scoped thread that takes the next job index from a shared counter, so a
//! long job does not hold back the others; whatever a job needs per thread (a z3 context is
//! one, and it is not `Send`) it creates on the thread that runs it.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

/// The number of worker threads: `requested` when it is not 0, else what the machine offers
/// (`std::thread::available_parallelism`, 1 when unknown); at most `jobs` and at least 1.
pub fn threads(requested: usize, jobs: usize) -> usize {
    let offered = if requested > 0 {
        requested
    } else {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    };
    offered.min(jobs).max(1)
}

/// `f(i, &items[i])` for every item on `threads` workers (0: [`threads`]'s default), with
/// `emit(i, result)` called on the calling thread in index order, each as soon as it and every
/// earlier one are done. On one thread (or one item) no thread is started.
pub fn for_each_ordered<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: impl Fn(usize, &T) -> R + Sync,
    mut emit: impl FnMut(usize, R),
) {
    let workers = self::threads(threads, items.len());
    if workers <= 1 {
        for (i, item) in items.iter().enumerate() {
            emit(i, f(i, item));
        }
        return;
    }
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<(usize, R)>();
    std::thread::scope(|s| {
        for _ in 0..workers {
            let tx = tx.clone();
            let (next, f) = (&next, &f);
            s.spawn(move || {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(item) = items.get(i) else { break };
                    if tx.send((i, f(i, item))).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        let mut pending: Vec<Option<R>> = (0..items.len()).map(|_| None).collect();
        let mut due = 0;
        for (i, r) in rx {
            pending[i] = Some(r);
            while let Some(r) = pending.get_mut(due).and_then(Option::take) {
                emit(due, r);
                due += 1;
            }
        }
    });
}

/// The results of `f` over `items` in index order up to and including the first that `stop`
/// picks (a failing scenario, an error), on `threads` workers (0: the default): what one
/// thread gives going through them in order and stopping there. The jobs after a stopping one
/// are not started, and those running are told to give up: `f(i, item, cancelled)` may return
/// `None` once `cancelled()` is true (its result would be dropped unseen). `emit(k)` is called
/// on the calling thread as each of the first k results is known.
pub fn until_first<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: impl Fn(usize, &T, &dyn Fn() -> bool) -> Option<R> + Sync,
    stop: impl Fn(&R) -> bool + Sync,
    mut emit: impl FnMut(usize),
) -> Vec<R> {
    // The smallest index whose result stops the sequence, found so far.
    let cut = AtomicUsize::new(usize::MAX);
    let mut out = Vec::new();
    let mut stopped = false;
    for_each_ordered(
        items,
        threads,
        |i, item| {
            if i > cut.load(Ordering::Relaxed) {
                return None;
            }
            let cancelled = || i > cut.load(Ordering::Relaxed);
            let r = f(i, item, &cancelled)?;
            if stop(&r) {
                cut.fetch_min(i, Ordering::Relaxed);
            }
            Some(r)
        },
        |_, r| {
            if stopped {
                return;
            }
            // Every job up to the first stop runs to its end: only later ones are cancelled.
            let Some(r) = r else {
                stopped = true;
                return;
            };
            stopped = stop(&r);
            out.push(r);
            emit(out.len());
        },
    );
    out
}

/// The results of `f` over `items` on `threads` workers (0: the default), in index order, when
/// `stop` picks none of them; else just one that it picks, the jobs not yet started dropped and
/// those running told to give up (`f(i, item, cancelled)` may return `None` once `cancelled()`
/// is true). Which one is returned, when several would be picked, depends on the timing: for
/// a caller that reads only whether any is (a period search's probe).
pub fn until_any<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: impl Fn(usize, &T, &dyn Fn() -> bool) -> Option<R> + Sync,
    stop: impl Fn(&R) -> bool + Sync,
) -> Vec<R> {
    let hit = AtomicBool::new(false);
    let (mut all, mut picked) = (Vec::new(), None);
    for_each_ordered(
        items,
        threads,
        |i, item| {
            let cancelled = || hit.load(Ordering::Relaxed);
            if cancelled() {
                return None;
            }
            let r = f(i, item, &cancelled)?;
            if stop(&r) {
                hit.store(true, Ordering::Relaxed);
            }
            Some(r)
        },
        |_, r| match r {
            Some(r) if picked.is_none() && stop(&r) => picked = Some(r),
            Some(r) => all.push(r),
            None => {}
        },
    );
    match picked {
        Some(r) => vec![r],
        None => all,
    }
}

/// `f(i, &items[i])` for every item on `threads` workers (0: the default), in index order.
pub fn map<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: impl Fn(usize, &T) -> R + Sync,
) -> Vec<R> {
    let mut out = Vec::with_capacity(items.len());
    for_each_ordered(items, threads, f, |_, r| out.push(r));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_in_the_items_order_on_any_number_of_threads() {
        let items: Vec<u64> = (0..37).collect();
        // Later items finish first: the slow ones are at the front.
        let slow = |_: usize, &x: &u64| {
            let mut acc = x;
            for k in 0..(40 - x) * 2000 {
                acc = acc.wrapping_mul(6364136223846793005).wrapping_add(k);
            }
            (x, acc)
        };
        let one = map(&items, 1, slow);
        for threads in [2, 3, 8] {
            let mut seen = Vec::new();
            for_each_ordered(&items, threads, slow, |i, r| seen.push((i, r)));
            let order: Vec<usize> = seen.iter().map(|(i, _)| *i).collect();
            assert_eq!(order, (0..37).collect::<Vec<_>>(), "{threads} threads");
            let got: Vec<(u64, u64)> = seen.into_iter().map(|(_, r)| r).collect();
            assert_eq!(got, one, "{threads} threads");
        }
    }

    #[test]
    fn until_first_stops_where_one_thread_stops_and_cancels_the_rest() {
        // Job 3 fails slowly, job 5 fast; 6 and later would take long unless cancelled.
        let items: Vec<u64> = (0..12).collect();
        let started = AtomicUsize::new(0);
        let job = |_: usize, &x: &u64, cancelled: &dyn Fn() -> bool| -> Option<(u64, bool)> {
            started.fetch_add(1, Ordering::Relaxed);
            let rounds = if x == 3 {
                200
            } else if x >= 6 {
                100_000
            } else {
                1
            };
            for _ in 0..rounds {
                if cancelled() {
                    return None;
                }
                std::thread::sleep(std::time::Duration::from_micros(50));
            }
            Some((x, x == 3 || x == 5))
        };
        for threads in [1, 2, 4] {
            let mut seen = Vec::new();
            let got = until_first(&items, threads, job, |r| r.1, |k| seen.push(k));
            assert_eq!(
                got,
                [(0, false), (1, false), (2, false), (3, true)],
                "{threads} threads"
            );
            assert_eq!(seen, [1, 2, 3, 4], "{threads} threads");
            if threads == 1 {
                assert_eq!(
                    started.load(Ordering::Relaxed),
                    4,
                    "nothing after job 3 starts"
                );
            }
            started.store(0, Ordering::Relaxed);
        }
        let none = until_first(&items[..3], 2, job, |r| r.1, |_| {});
        assert_eq!(none.len(), 3);
    }

    #[test]
    fn until_any_gives_every_result_or_one_that_stops() {
        let items: Vec<u64> = (0..9).collect();
        let job = |_: usize, &x: &u64, cancelled: &dyn Fn() -> bool| -> Option<u64> {
            // 7 fails at once; the others would take long unless cancelled.
            for _ in 0..if x == 7 { 0 } else { 400 } {
                if cancelled() {
                    return None;
                }
                std::thread::sleep(std::time::Duration::from_micros(50));
            }
            Some(x)
        };
        for threads in [1, 2, 4] {
            assert_eq!(
                until_any(&items, threads, job, |&x| x == 7),
                [7],
                "{threads}"
            );
            let none = until_any(&items[..3], threads, job, |&x| x == 7);
            assert_eq!(none, [0, 1, 2], "{threads} threads");
        }
        let odd = until_any(&items, 2, |_, &x, _| Some(x), |&x| x % 2 == 1);
        assert!(odd.len() == 1 && odd[0] % 2 == 1, "{odd:?}");
    }

    #[test]
    fn the_thread_count_is_what_was_asked_within_the_jobs() {
        assert_eq!(threads(3, 10), 3);
        assert_eq!(threads(3, 2), 2);
        assert_eq!(threads(5, 0), 1);
        assert!(threads(0, 1000) >= 1);
    }
}
