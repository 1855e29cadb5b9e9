//! The thread pools a sweep runs on: rayon's global pool (one thread per core, or
//! `RAYON_NUM_THREADS`) by default, or a pool of a chosen size, built once per size and kept, so
//! that a sweep run chunk by chunk does not start threads for every chunk.

use std::sync::{Arc, Mutex, OnceLock};

use rayon::{ThreadPool, ThreadPoolBuilder};

use super::error::SweepError;

type Pools = Mutex<Vec<(usize, Arc<ThreadPool>)>>;

fn pools() -> &'static Pools {
    static POOLS: OnceLock<Pools> = OnceLock::new();
    POOLS.get_or_init(|| Mutex::new(Vec::new()))
}

/// The kept pool of `threads` threads, built on first use.
fn pool(threads: usize) -> Result<Arc<ThreadPool>, SweepError> {
    // A poisoned lock only means another thread panicked while holding it; the list is still
    // consistent (entries are pushed whole), so go on with it.
    let mut list = pools().lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, p)) = list.iter().find(|(k, _)| *k == threads) {
        return Ok(Arc::clone(p));
    }
    let p = ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("stickslip-sweep-{i}"))
        .build()
        .map_err(|e| SweepError::Threads {
            threads,
            message: e.to_string(),
        })?;
    let p = Arc::new(p);
    list.push((threads, Arc::clone(&p)));
    Ok(p)
}

/// Runs `f` on the pool of `threads` threads (`None`: rayon's global pool), so that its
/// parallel iterators use those threads.
///
/// # Errors
///
/// [`SweepError::Threads`] if `threads` is zero or the pool cannot be built.
pub fn with_threads<R: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> R + Send,
) -> Result<R, SweepError> {
    match threads {
        None => Ok(f()),
        Some(0) => Err(SweepError::invalid("threads", "must be at least 1")),
        Some(k) => Ok(pool(k)?.install(f)),
    }
}
