//! Parallel loops in which no thread waits for one that comes late.
//!
//! A frame's stages split their work into items (set-up chunks, bands of tiles, …). Through
//! rayon's `par_iter` a sleeping worker that wakes late still takes half of what is left (the
//! oldest, largest split) and the stage then waits for it: on a machine whose idle cores take a
//! tenth of a millisecond to wake (a VM halts an idle vCPU), a small mesh's set-up and binning on
//! two threads took three times what they take on one (bench/NOTES.md). Here the items are handed
//! out one at a time through a shared counter instead, to this thread and to each of the pool's
//! other threads that comes for work: a thread that comes after the last item is taken runs none,
//! and nothing waits for it. Which thread runs an item never changes its result, so the frame
//! is the same on 1 or N threads.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Runs `participant` on this thread and on each other thread of the current rayon pool that
/// comes for work while this thread runs its own call, on `most` threads at most; returns once
/// every call that started has returned. `participant` takes its work from something shared (a
/// counter over the items) and returns when none is left, so a late caller returns at once; it
/// runs on this thread alone when the pool has one thread or `most` is 1 (one item: no other
/// thread is asked).
pub fn share_out(most: usize, participant: impl Fn() + Sync) {
    let helpers = helpers(most);
    if helpers == 0 {
        return participant();
    }
    let participant = &participant;
    // The helpers' calls wait in this thread's queue for a thread to take them; those still
    // there when this thread's own call returns it runs itself (rayon's scope does, before it
    // returns), and they find nothing left.
    rayon::scope(|s| {
        for _ in 0..helpers {
            s.spawn(move |_| participant());
        }
        participant();
    });
}

/// How many threads besides this one [`share_out`] asks for `most` items' work: none on a
/// one-thread pool or for one item.
fn helpers(most: usize) -> usize {
    rayon::current_num_threads().min(most).saturating_sub(1)
}

/// Runs `work(i)` once for every `i` in `0..items`, shared out as [`share_out`] says.
pub fn for_each_index(items: usize, work: impl Fn(usize) + Sync) {
    let next = AtomicUsize::new(0);
    share_out(items, || loop {
        let i = next.fetch_add(1, Ordering::Relaxed);
        if i >= items {
            return;
        }
        work(i);
    });
}

/// `f(i, part)` for each of `parts`, shared out as [`share_out`] says: the parts of a buffer
/// split beforehand (its chunks, zipped with what they read), each taken by the one thread that
/// takes its index.
pub fn for_each_part<P: Send>(parts: Vec<P>, f: impl Fn(usize, P) + Sync) {
    if helpers(parts.len()) == 0 {
        // This thread alone, in order: no slots to hand the parts out through (a scene of many
        // one-chunk draws calls this once per draw).
        parts.into_iter().enumerate().for_each(|(i, part)| f(i, part));
        return;
    }
    let slots: Vec<Mutex<Option<P>>> = parts.into_iter().map(|p| Mutex::new(Some(p))).collect();
    for_each_index(slots.len(), |i| {
        let part = take(&slots[i]).expect("each index is taken once");
        f(i, part);
    });
}

/// `f(i, part)` for each of `parts`, shared out as [`share_out`] says; the results in the parts'
/// order.
pub fn map_parts<P: Send, R: Send>(parts: Vec<P>, f: impl Fn(usize, P) -> R + Sync) -> Vec<R> {
    if helpers(parts.len()) == 0 {
        return parts.into_iter().enumerate().map(|(i, part)| f(i, part)).collect();
    }
    let results: Vec<Mutex<Option<R>>> = parts.iter().map(|_| Mutex::new(None)).collect();
    for_each_part(parts, |i, part| {
        let r = f(i, part);
        *results[i].lock().unwrap_or_else(|e| e.into_inner()) = Some(r);
    });
    results.into_iter().map(|m| m.into_inner().unwrap_or_else(|e| e.into_inner()).expect("every part ran")).collect()
}

/// The slot's value, taken out (a poisoned lock, from a panic elsewhere that is re-raised there,
/// is taken as is).
fn take<T>(slot: &Mutex<Option<T>>) -> Option<T> {
    slot.lock().unwrap_or_else(|e| e.into_inner()).take()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicU32;

    fn pool(threads: usize) -> rayon::ThreadPool {
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a pool")
    }

    #[test]
    fn every_index_runs_once_on_any_number_of_threads() {
        for threads in [1, 2, 3, 8] {
            for items in [0, 1, 2, 7, 100] {
                let runs: Vec<AtomicU32> = (0..items).map(|_| AtomicU32::new(0)).collect();
                pool(threads).install(|| {
                    for_each_index(items, |i| {
                        runs[i].fetch_add(1, Ordering::Relaxed);
                    })
                });
                assert!(runs.iter().all(|r| r.load(Ordering::Relaxed) == 1), "{threads} threads, {items} items");
            }
        }
    }

    #[test]
    fn parts_map_to_their_results_in_order() {
        for threads in [1, 2, 4] {
            let mut data: Vec<u32> = (0..1000).collect();
            let parts: Vec<&mut [u32]> = data.chunks_mut(64).collect();
            let sums = pool(threads).install(|| {
                map_parts(parts, |i, chunk| {
                    chunk.iter_mut().for_each(|v| *v *= 2);
                    (i, chunk.iter().map(|&v| v as u64).sum::<u64>())
                })
            });
            let expected: Vec<(usize, u64)> = (0..1000u64)
                .collect::<Vec<_>>()
                .chunks(64)
                .map(|c| c.iter().map(|v| 2 * v).sum())
                .enumerate()
                .collect();
            assert_eq!(sums, expected, "{threads} threads");
            assert!(data.iter().enumerate().all(|(i, &v)| v == 2 * i as u32), "{threads} threads");
        }
    }

    /// A thread of the pool that never comes for work (busy elsewhere the whole time) does not
    /// hold the loop up: this thread runs every item, and the helper's call it left queued.
    #[test]
    fn a_busy_thread_is_not_waited_for() {
        let p = pool(2);
        let release = std::sync::atomic::AtomicBool::new(false);
        p.in_place_scope(|s| {
            // Occupy one of the two workers until the loop below is done.
            s.spawn(|_| {
                while !release.load(Ordering::Acquire) {
                    std::hint::spin_loop();
                }
            });
            let ran = AtomicU32::new(0);
            p.install(|| {
                for_each_index(16, |_| {
                    ran.fetch_add(1, Ordering::Relaxed);
                })
            });
            assert_eq!(ran.load(Ordering::Relaxed), 16);
            release.store(true, Ordering::Release);
        });
    }
}
