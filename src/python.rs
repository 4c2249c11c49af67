//! The extension module `rotordrop._core` of the Python package (`python/rotordrop/`), built by
//! maturin with the `python` feature. It sits beside the command line at the top of the flow
//! and calls the same library function per command as `main.rs`; results cross to Python as
//! the JSON the command line prints, so every number is the library's.
//!
//! Each run goes on a thread of its own with the GIL released, while the calling thread wakes
//! every [`POLL`] to let Python handle signals: Ctrl-C (or an exception raised by the progress
//! callback) stops the run at its next progress event, after the results already written,
//! which a later run resumes.

use std::any::Any;
use std::panic::{self, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Duration;

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde::Serialize;

use crate::command::{
    Front, MergeRequest, ModesRequest, OptimizeRequest, ProblemRequest, ReportRequest, Shorthands,
    SimulateRequest, SweepRequest, UncertaintyRequest,
};
use crate::problem::ProblemDoc;
use crate::progress::{Event, Observer};
use crate::study::OptimiseOverrides;
use crate::{Error, Result};

/// How often the calling thread wakes during a run to let Python handle signals.
const POLL: Duration = Duration::from_millis(50);

/// A problem as written, with its overrides: the parsed problem file the Python `Problem`
/// holds. Immutable: every change gives a new one.
#[pyclass(frozen, module = "rotordrop._core")]
struct Doc {
    doc: ProblemDoc,
}

#[pymethods]
impl Doc {
    /// Reads a problem file (and the files it extends).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Doc> {
        let doc = ProblemDoc::load(&path).map_err(|e| to_py(py, e))?;
        Ok(Doc { doc })
    }

    /// A copy with `--set key=value` overrides applied in order and the machine checked.
    fn overridden(
        &self,
        py: Python<'_>,
        assignments: Vec<(String, Bound<'_, PyAny>)>,
    ) -> PyResult<Doc> {
        let mut doc = self.doc.clone();
        for (key, value) in &assignments {
            let value = toml_value(key, value).map_err(|e| to_py(py, e))?;
            doc.set_text(key, &value.to_string())
                .map_err(|e| to_py(py, e))?;
        }
        doc.resolve().map_err(|e| to_py(py, e))?;
        Ok(Doc { doc })
    }

    /// The file (or text) the problem came from.
    #[getter]
    fn origin(&self) -> String {
        self.doc.origin().to_string()
    }
}

/// The problem of a command: `doc` and the shorthand options given as (keyword, value) pairs.
fn problem_of(doc: &Doc, options: &[(String, f64)]) -> PyResult<ProblemRequest> {
    let shorthands = Shorthands::from_keywords(options)
        .map_err(|name| PyTypeError::new_err(format!("unknown option `{name}`")))?;
    Ok(ProblemRequest {
        doc: doc.doc.clone(),
        shorthands,
    })
}

/// Simulates one drop (`simulate`), with the shorthand options `kf`, `cf`, `rpm` and
/// `duration` given as (keyword, value) pairs and the trace CSV written to `trace`; gives the
/// metrics as JSON.
#[pyfunction]
#[pyo3(signature = (doc, options, trace=None))]
fn simulate(
    py: Python<'_>,
    doc: &Doc,
    options: Vec<(String, f64)>,
    trace: Option<PathBuf>,
) -> PyResult<String> {
    let request = SimulateRequest {
        problem: problem_of(doc, &options)?,
        trace,
    };
    run(py, None, |_| request.run()).map(|r| to_json(&r))
}

/// Runs (or resumes) the sweep (`sweep`), or one shard of it; gives its outcome and every row
/// of its results file in case order as JSON: `{"outcome", "columns", "rows"}`.
#[pyfunction]
#[pyo3(signature = (doc, results, out=None, shard=None, shard_count=None, progress=None))]
fn sweep(
    py: Python<'_>,
    doc: &Doc,
    results: PathBuf,
    out: Option<PathBuf>,
    shard: Option<String>,
    shard_count: Option<Bound<'_, PyAny>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    let request = SweepRequest {
        problem: problem_of(doc, &[])?,
        results,
        out,
        shard,
        shard_count: whole(py, "shard_count", shard_count)?,
        table: true,
    };
    run(py, progress, |observer| request.run(observer)).map(|r| to_json(&r))
}

/// Joins sweep shard files (`merge`) into `out`, checked against `doc` when given; gives
/// `{"out", "rows", "duplicates", "cut_short"}` as JSON.
#[pyfunction]
#[pyo3(signature = (files, out, doc=None))]
fn merge(py: Python<'_>, files: Vec<PathBuf>, out: PathBuf, doc: Option<&Doc>) -> PyResult<String> {
    let request = MergeRequest {
        files,
        out,
        problem: doc.map(|d| d.doc.clone()),
    };
    run(py, None, |_| request.run()).map(|r| to_json(&r))
}

/// Optimises the design (`optimize`); gives the `optimize --json` object as JSON.
#[pyfunction]
#[pyo3(signature = (doc, results, method=None, seed=None, max_evals=None, log=None, progress=None))]
#[allow(clippy::too_many_arguments)]
fn optimize(
    py: Python<'_>,
    doc: &Doc,
    results: PathBuf,
    method: Option<String>,
    seed: Option<Bound<'_, PyAny>>,
    max_evals: Option<Bound<'_, PyAny>>,
    log: Option<PathBuf>,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    let request = OptimizeRequest {
        problem: problem_of(doc, &[])?,
        results,
        overrides: OptimiseOverrides {
            method,
            seed: whole(py, "seed", seed)?,
            max_evals: whole(py, "max_evals", max_evals)?,
        },
        log,
    };
    run(py, progress, |observer| request.run(observer)).map(|r| to_json(&r))
}

/// Runs (or resumes) one design, `kf` and `cf`, under the `[uncertainty]` distributions
/// (`uncertainty`), or one shard of its drops; gives the `uncertainty --json` object as JSON,
/// or the shard's progress while other shards' drops are missing.
#[pyfunction]
#[pyo3(signature = (doc, results, kf=None, cf=None, samples=None, out=None, shard=None, shard_count=None, progress=None))]
#[allow(clippy::too_many_arguments)]
fn uncertainty(
    py: Python<'_>,
    doc: &Doc,
    results: PathBuf,
    kf: Option<f64>,
    cf: Option<f64>,
    samples: Option<Bound<'_, PyAny>>,
    out: Option<PathBuf>,
    shard: Option<String>,
    shard_count: Option<Bound<'_, PyAny>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    let request = UncertaintyRequest {
        problem: ProblemRequest {
            doc: doc.doc.clone(),
            shorthands: Shorthands {
                kf,
                cf,
                ..Shorthands::default()
            },
        },
        results,
        samples: whole(py, "samples", samples)?,
        out,
        shard,
        shard_count: whole(py, "shard_count", shard_count)?,
    };
    run(py, progress, |observer| request.run(observer)).map(|r| to_json(&r))
}

/// Writes the design report (`report`) into `out`; gives the paths and recommendation as JSON:
/// `{"html", "sweep", "log", "recommended", "warnings", ...}`.
#[pyfunction]
#[pyo3(signature = (doc, results, out, progress=None))]
fn report(
    py: Python<'_>,
    doc: &Doc,
    results: PathBuf,
    out: PathBuf,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    let request = ReportRequest {
        problem: problem_of(doc, &[])?,
        results,
        out,
    };
    run(py, progress, |observer| request.run(observer)).map(|r| to_json(&r))
}

/// A flexible rotor's natural frequencies (`modes`), with the shorthand `rpm` given as a
/// (keyword, value) pair; gives the `modes --json` object as JSON.
#[pyfunction]
fn modes(py: Python<'_>, doc: &Doc, options: Vec<(String, f64)>) -> PyResult<String> {
    let request = ModesRequest {
        problem: problem_of(doc, &options)?,
    };
    run(py, None, |_| request.run()).map(|r| to_json(&r))
}

/// A whole-number argument `name`: refused with an `InputError` (a `ValueError`) naming it
/// when it is not an integer from 0 to 2^64 - 1, rather than Python's `OverflowError`.
fn whole<T: TryFrom<u64>>(
    py: Python<'_>,
    name: &str,
    value: Option<Bound<'_, PyAny>>,
) -> PyResult<Option<T>> {
    let Some(value) = value else {
        return Ok(None);
    };
    let whole = (!value.is_instance_of::<PyBool>())
        .then(|| value.extract::<u64>().ok())
        .flatten()
        .and_then(|n| T::try_from(n).ok());
    whole.map(Some).ok_or_else(|| {
        let shown = value.repr().map_or_else(|_| "?".into(), |r| r.to_string());
        let allowed = format!("a whole number from 0 to {}", u64::MAX);
        to_py(py, Error::invalid(format!("{name}="), name, shown, allowed))
    })
}

/// `value` as the JSON text the command line would print (compact).
fn to_json(value: &impl Serialize) -> String {
    serde_json::to_string(value).expect("results serialise to JSON")
}

/// A Python value as the TOML value `--set` would read: numbers, booleans, strings, lists
/// and dicts (inline tables, e.g. a `[[sweep.axis]]` list).
/// Most nested lists and dicts in an override's value: deeper than any value of the schema, far
/// shallower than what would exhaust the stack.
const MAX_VALUE_NESTING: usize = 8;

fn toml_value(key: &str, value: &Bound<'_, PyAny>) -> Result<toml::Value> {
    toml_value_at(key, value, 0)
}

fn toml_value_at(key: &str, value: &Bound<'_, PyAny>, depth: usize) -> Result<toml::Value> {
    if depth > MAX_VALUE_NESTING {
        return Err(Error::invalid(
            "--set",
            key,
            "(a deeply nested value)",
            format!("a value nested at most {MAX_VALUE_NESTING} deep in lists and dicts"),
        ));
    }
    let refuse = || {
        Error::invalid(
            "--set",
            key,
            value.repr().map_or_else(|_| "?".into(), |r| r.to_string()),
            "a number, bool, string, list or dict",
        )
    };
    if value.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(value.extract().map_err(|_| refuse())?));
    }
    if value.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(value.extract().map_err(|_| refuse())?));
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(value.extract().map_err(|_| refuse())?));
    }
    if value.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(value.extract().map_err(|_| refuse())?));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = value.extract().map_err(|_| refuse())?;
        return items
            .iter()
            .map(|item| toml_value_at(key, item, depth + 1))
            .collect::<Result<_>>()
            .map(toml::Value::Array);
    }
    if let Ok(dict) = value.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (name, item) in dict.iter() {
            let name: String = name.extract().map_err(|_| refuse())?;
            table.insert(name, toml_value_at(key, &item, depth + 1)?);
        }
        return Ok(toml::Value::Table(table));
    }
    // numpy scalars: integers have `__index__`, floats only `__float__`.
    if let Ok(integer) = value.extract::<i64>() {
        return Ok(toml::Value::Integer(integer));
    }
    value
        .extract::<f64>()
        .map(toml::Value::Float)
        .map_err(|_| refuse())
}

/// The Python exception of a library error, its parameters named as Python spells them:
/// `MissingFileError` (an `InputError` and a `FileNotFoundError`) for a file that does not
/// exist, `InputError` for the command line's other exit-2 errors, `SimulationError` with the
/// stop cause for a failed drop, `RotordropError` else.
fn to_py(py: Python<'_>, error: Error) -> PyErr {
    let error = Front::Python.speak(error);
    let raise = || -> PyResult<PyErr> {
        let errors = py.import("rotordrop._errors")?;
        let message = error.to_string();
        let exception = match &error {
            Error::Io { path, source } if source.kind() == std::io::ErrorKind::NotFound => {
                errors.getattr("MissingFileError")?.call1((message, path))?
            }
            Error::Simulation(cause) => {
                let time_s = cause.time_s();
                let cause = py
                    .import("json")?
                    .call_method1("loads", (to_json(cause),))?;
                errors
                    .getattr("SimulationError")?
                    .call1((message, cause, time_s))?
            }
            _ if error.exit_code() == 2 => errors.getattr("InputError")?.call1((message,))?,
            _ => errors.getattr("RotordropError")?.call1((message,))?,
        };
        Ok(PyErr::from_value(exception))
    };
    raise().unwrap_or_else(|e| e)
}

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
fn run<T: Send>(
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

/// The module `rotordrop._core`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<Doc>()?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(optimize, m)?)?;
    m.add_function(wrap_pyfunction!(uncertainty, m)?)?;
    m.add_function(wrap_pyfunction!(report, m)?)?;
    m.add_function(wrap_pyfunction!(merge, m)?)?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    Ok(())
}
