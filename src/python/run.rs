//! A run on a thread of its own with the GIL released, its progress told to a Python
//! callback, and Ctrl-C or a raising callback stopping it at its next progress event.

use std::any::Any;
use std::panic::{self, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Duration;

use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::errors::to_py;
use crate::progress::{Event, Observer};
use crate::Result;

/// How often the calling thread wakes during a run to let Python handle signals.
const POLL: Duration = Duration::from_millis(50);

/// The panic payload that unwinds a run stopped from Python.
struct Stopped;

/// Tells the Python progress callback of each event and unwinds the run once Python asked it
/// to stop.
struct Relay {
    callback: Option<Py<PyAny>>,
    stop: AtomicBool,
    /// The exception the callback raised, to be raised again once the run has stopped.
    failure: Mutex<Option<PyErr>>,
}

impl Relay {
    fn unwind_if_stopped(&self) {
        if self.stop.load(Ordering::SeqCst) {
            panic::resume_unwind(Box::new(Stopped));
        }
    }
}

impl Observer for Relay {
    fn observe(&self, event: &Event<'_>) {
        self.unwind_if_stopped();
        let Some(callback) = &self.callback else {
            return;
        };
        Python::attach(|py| {
            let told = event_dict(py, event).and_then(|e| callback.call1(py, (e,)));
            if let Err(e) = told {
                self.failure
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .get_or_insert(e);
                self.stop.store(true, Ordering::SeqCst);
            }
        });
        self.unwind_if_stopped();
    }

    fn should_stop(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }
}

/// An event as the dict the Python callback takes, `{"kind": ..., ...}`.
fn event_dict<'py>(py: Python<'py>, event: &Event<'_>) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    match *event {
        Event::Stage(name) => {
            dict.set_item("kind", "stage")?;
            dict.set_item("name", name)?;
        }
        Event::Cases { done, total } => {
            dict.set_item("kind", "cases")?;
            dict.set_item("done", done)?;
            dict.set_item("total", total)?;
        }
        Event::Evaluations {
            requested,
            budget,
            best,
            round,
        } => {
            dict.set_item("kind", "evaluations")?;
            dict.set_item("round", round)?;
            dict.set_item("requested", requested)?;
            dict.set_item("budget", budget)?;
            dict.set_item("best", best)?;
        }
        Event::Finished => dict.set_item("kind", "finished")?,
    }
    Ok(dict)
}

/// Runs `work` on a thread of its own with the GIL released, relaying its progress to
/// `callback`; the calling thread checks for signals every [`POLL`] meanwhile. A panic becomes
/// a `RotordropError`, never a crash.
pub(super) fn run<T: Send>(
    py: Python<'_>,
    callback: Option<Py<PyAny>>,
    work: impl FnOnce(&dyn Observer) -> Result<T> + Send,
) -> PyResult<T> {
    let relay = Relay {
        callback,
        stop: AtomicBool::new(false),
        failure: Mutex::new(None),
    };
    let done = AtomicBool::new(false);
    let caller = std::thread::current();
    let mut interrupt = None;
    let outcome = std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            let outcome = panic::catch_unwind(AssertUnwindSafe(|| work(&relay)));
            done.store(true, Ordering::SeqCst);
            caller.unpark();
            outcome
        });
        while !done.load(Ordering::SeqCst) {
            py.detach(|| std::thread::park_timeout(POLL));
            if interrupt.is_none() {
                if let Err(e) = py.check_signals() {
                    relay.stop.store(true, Ordering::SeqCst);
                    interrupt = Some(e);
                }
            }
        }
        py.detach(|| worker.join()).unwrap_or_else(Err)
    });
    if let Some(e) = interrupt {
        return Err(e);
    }
    if let Some(e) = relay
        .failure
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
    {
        return Err(e);
    }
    match outcome {
        Ok(result) => result.map_err(|e| to_py(py, e)),
        Err(payload) => Err(panicked(py, payload)),
    }
}

/// A `RotordropError` saying what a panic said: a bug in rotordrop, reported, not a crash.
fn panicked(py: Python<'_>, payload: Box<dyn Any + Send>) -> PyErr {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without message".to_string());
    let message = format!("internal error, please report it: {what}");
    py.import("rotordrop._errors")
        .and_then(|errors| errors.getattr("RotordropError")?.call1((message,)))
        .map_or_else(|e| e, PyErr::from_value)
}
