//! The one way long core work is called: the GIL released, Ctrl-C and the
//! user's progress callback honoured between chunks, errors mapped; and the
//! way short work is, the GIL held.

use crate::errors::to_py;
use pyo3::prelude::*;
use stragen_core::Result;

/// Runs `work` with the GIL released. `work` receives the core's progress
/// callback: between chunks it re-takes the GIL, checks for Ctrl-C
/// (`KeyboardInterrupt`) and calls `progress(done, total)` when given. A
/// Python error raised there (Ctrl-C, or an exception from the callback)
/// stops the work and is re-raised as it was; a core error is mapped by
/// [`to_py`].
pub fn long_call<T, F>(py: Python<'_>, progress: Option<&Py<PyAny>>, work: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce(&mut dyn FnMut(usize, usize) -> bool) -> Result<T> + Send,
{
    let mut pending: Option<PyErr> = None;
    let result = py.detach(|| {
        let mut report = |done: usize, total: usize| -> bool {
            Python::attach(|py| {
                let outcome = py.check_signals().and_then(|()| match progress {
                    Some(cb) => cb.call1(py, (done, total)).map(drop),
                    None => Ok(()),
                });
                match outcome {
                    Ok(()) => true,
                    Err(e) => {
                        pending = Some(e);
                        false
                    }
                }
            })
        };
        work(&mut report)
    });
    outcome(result, pending)
}

/// Runs `work` holding the GIL, checking for Ctrl-C wherever `work`
/// reports: for work shorter than releasing and re-taking the GIL (a plan
/// on a small map costs a few microseconds, and the release 0.4 of them).
pub fn short_call<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    F: FnOnce(&mut dyn FnMut(usize, usize) -> bool) -> Result<T>,
{
    let mut pending: Option<PyErr> = None;
    let result = work(&mut |_, _| match py.check_signals() {
        Ok(()) => true,
        Err(e) => {
            pending = Some(e);
            false
        }
    });
    outcome(result, pending)
}

/// The call's value, the Python error raised while it reported, or the
/// core's error mapped.
fn outcome<T>(result: Result<T>, pending: Option<PyErr>) -> PyResult<T> {
    match (result, pending) {
        (_, Some(e)) => Err(e),
        (Ok(v), None) => Ok(v),
        (Err(e), None) => Err(to_py(e)),
    }
}
