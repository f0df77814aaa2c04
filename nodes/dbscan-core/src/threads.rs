//! DBSCAN on several threads, for large clouds: [`dbscan_threads`] and [`DbscanPool`].
//!
//! Only the grid path runs in parallel (its per-cell phases; module `grid::parallel`),
//! and only from [`THREADS_FROM`] points on: below, the threaded call is the
//! single-threaded [`dbscan`]. Labels, core flags and cluster numbers are identical to
//! [`dbscan`]'s at every thread count (tested).

use crate::dbscan::{Clustering, DbscanParams, dbscan, dbscan_parallel};
use rayon::{ThreadPool, ThreadPoolBuilder};
use std::sync::{Arc, Mutex};

/// Most threads a pool may have (the `dbscan` node's `threads` key has the same bound).
pub const MAX_THREADS: usize = 256;

/// Below this many points threads are not used: handing the phases to a pool costs
/// tens of µs and the sequential parts (sort, numbering) stay. Measured on the idle
/// 2-core machine (`threads_crossover`): 2 threads lose at 5 000 points, break even on
/// blobs at 20 000 and win on both scenes from 50 000 (nodes/clustering/README.md,
/// "Threads").
pub const THREADS_FROM: usize = 50_000;

/// A thread pool for [`DbscanPool::dbscan`]: build it once (spawning the threads costs
/// far more than a small frame's clustering) and reuse it for every call.
pub struct DbscanPool {
    /// `None` for one thread: [`dbscan`] itself, no pool.
    pool: Option<ThreadPool>,
}

impl DbscanPool {
    /// `threads`: 0 = one per core (`std::thread::available_parallelism`), 1 = no
    /// threads at all, at most [`MAX_THREADS`].
    pub fn new(threads: usize) -> Result<DbscanPool, String> {
        let threads = resolve(threads)?;
        if threads == 1 {
            return Ok(DbscanPool { pool: None });
        }
        let pool = ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|k| format!("dbscan-{k}"))
            .build()
            .map_err(|e| format!("config.threads: cannot start {threads} threads: {e}"))?;
        Ok(DbscanPool { pool: Some(pool) })
    }

    /// How many threads this pool clusters with.
    pub fn threads(&self) -> usize {
        self.pool
            .as_ref()
            .map_or(1, ThreadPool::current_num_threads)
    }

    /// [`dbscan`] on this pool's threads (from [`THREADS_FROM`] points on).
    pub fn dbscan(&self, points: &[[f32; 3]], params: &DbscanParams) -> Result<Clustering, String> {
        match &self.pool {
            Some(pool) if points.len() >= THREADS_FROM => {
                pool.install(|| dbscan_parallel(points, params))
            }
            _ => dbscan(points, params),
        }
    }
}

/// [`dbscan`] on `threads` threads (0 = one per core, 1 = [`dbscan`] itself, at most
/// [`MAX_THREADS`]). The pools are built on first use, one per thread count, and kept
/// for the life of the process (idle threads sleep); a caller that clusters on its own
/// schedule can hold a [`DbscanPool`] instead.
pub fn dbscan_threads(
    points: &[[f32; 3]],
    params: &DbscanParams,
    threads: usize,
) -> Result<Clustering, String> {
    let threads = resolve(threads)?;
    if threads == 1 || points.len() < THREADS_FROM {
        return dbscan(points, params);
    }
    shared_pool(threads)?.dbscan(points, params)
}

/// The thread count `threads` stands for (0: one per core), checked.
fn resolve(threads: usize) -> Result<usize, String> {
    match threads {
        0 => Ok(std::thread::available_parallelism().map_or(1, |n| n.get().min(MAX_THREADS))),
        1..=MAX_THREADS => Ok(threads),
        _ => Err(format!(
            "config.threads: at most {MAX_THREADS} (got {threads}); 0 = one per core"
        )),
    }
}

/// The process-wide pool of `threads` threads (≥ 2), built on first use.
fn shared_pool(threads: usize) -> Result<Arc<DbscanPool>, String> {
    static POOLS: Mutex<Vec<Arc<DbscanPool>>> = Mutex::new(Vec::new());
    // A panic while the lock was held left the list as it was: keep using it.
    let mut pools = POOLS
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some(pool) = pools.iter().find(|p| p.threads() == threads) {
        return Ok(Arc::clone(pool));
    }
    let pool = Arc::new(DbscanPool::new(threads)?);
    pools.push(Arc::clone(&pool));
    Ok(pool)
}
