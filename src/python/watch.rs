//! Running a core call from Python: a Rust panic becomes `InternalError` ([`guarded`]), and a
//! long call runs with the interpreter lock released while the calling thread watches for
//! Ctrl-C ([`watched`]). Shared by `solve`, `sweep_chunk` and the analyses.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread;
use std::time::Duration;

use pyo3::prelude::*;

pyo3::import_exception!(stickslip.errors, InternalError);

/// How often a running call looks for Ctrl-C (Python's signal handlers): well inside the
/// second within which the brief asks a run to stop.
pub(super) const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Runs `f`, turning a Rust panic into `stickslip.errors.InternalError` so that no panic
/// (pyo3's `PanicException`, a `BaseException`) ever reaches Python code.
pub(super) fn guarded<T>(what: &str, f: impl FnOnce() -> T) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|payload| {
        let detail = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        InternalError::new_err(format!(
            "internal error in {what}: {detail} (please report this)"
        ))
    })
}

/// Runs `f` (given the cancel flag) on a helper thread while this thread watches for Ctrl-C:
/// Python's signal handlers run only on the main thread. A signal sets the flag, which the core
/// polls; the signal's exception is returned beside the result.
pub(super) fn watched<T: Send>(
    py: Python<'_>,
    what: &str,
    f: impl FnOnce(&AtomicBool) -> T + Send,
) -> (PyResult<T>, Option<PyErr>) {
    py.detach(|| {
        let cancel = AtomicBool::new(false);
        let watcher = thread::current();
        thread::scope(|s| {
            let worker = s.spawn(|| {
                let r = guarded(what, || f(&cancel));
                watcher.unpark();
                r
            });
            let mut signal = None;
            while !worker.is_finished() {
                thread::park_timeout(SIGNAL_POLL);
                if signal.is_none() && !worker.is_finished() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        signal = Some(e);
                        cancel.store(true, Ordering::Relaxed);
                    }
                }
            }
            let r = worker.join().unwrap_or_else(|_| {
                Err(pyo3::exceptions::PyRuntimeError::new_err(
                    "internal error: the analysis thread panicked",
                ))
            });
            (r, signal)
        })
    })
}
