//! Python bindings of mtran: the native module `mtran._mtran` of the `mtran` wheel.
//!
//! Every class is a thin wrapper `PyXxx` around the Rust type. Heavy calls (settling,
//! rollouts, planning) copy their inputs into owned Rust values, release the GIL, run on a
//! helper thread and look for Ctrl-C every 50 ms, so they stop with `KeyboardInterrupt`
//! promptly. The planner always builds a rayon pool of its own, never the global one, so
//! planning keeps working in a child process after `os.fork`.

mod bench;
mod core;
mod errors;
mod generate;
mod learn;
mod oscillators;
mod plan;
mod reshape;
mod sim;
mod state;

use pyo3::prelude::*;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// Runs `f` without the GIL on a helper thread; while it runs, checks for Python signals
/// every 50 ms. On a signal (Ctrl-C) it sets `cancel`, waits for `f` to return, and returns
/// the signal's exception (`KeyboardInterrupt`).
pub(crate) fn interruptible<T: Send>(
    py: Python<'_>,
    cancel: &Arc<AtomicBool>,
    f: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    let (value, signal) = py.detach(|| {
        std::thread::scope(|scope| {
            let handle = scope.spawn(f);
            let mut signal = None;
            while !handle.is_finished() {
                std::thread::sleep(Duration::from_millis(50));
                if signal.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        cancel.store(true, Ordering::Relaxed);
                        signal = Some(e);
                    }
                }
            }
            (handle.join(), signal)
        })
    });
    if let Some(e) = signal {
        return Err(e);
    }
    value.map_err(|_| pyo3::exceptions::PyRuntimeError::new_err("mtran: a worker thread panicked"))
}

/// The native module.
#[pymodule]
fn _mtran(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    core::register(m)?;
    sim::register(m)?;
    oscillators::register(m)?;
    plan::register(m)?;
    learn::register(m)?;
    bench::register(m)?;
    generate::register(m)?;
    // The plumbing `mtran.bench` calls (names starting with `_`) is not exported.
    let all: Vec<String> = m.index()?.extract()?;
    let public: Vec<String> = all.into_iter().filter(|n| !n.starts_with('_') || n.starts_with("__")).collect();
    m.setattr("__all__", public)?;
    Ok(())
}
