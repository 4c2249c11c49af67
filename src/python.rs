//! The extension module `rotordrop._core` of the Python package (`python/rotordrop/`), built by
//! maturin with the `python` feature. It sits beside the command line at the top of the flow
//! and maps keyword arguments onto the same request per command (`crate::command`) as
//! `main.rs` maps options onto; responses cross to Python as the JSON the command line
//! prints, so every number is the library's.
//!
//! Each run goes on a thread of its own with the GIL released (`run.rs`), while the calling
//! thread wakes often to let Python handle signals: Ctrl-C (or an exception raised by the
//! progress callback) stops the run at its next progress event, after the results already
//! written, which a later run resumes. `errors.rs` raises library errors as Python exceptions,
//! `value.rs` reads Python values as the TOML of overrides; other bindings go in files of
//! their own under `python/`, each a `mod` line here.

mod errors;
mod run;
mod value;

mod examples;
mod keys;
mod modes;

use std::path::PathBuf;

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyBool;

use crate::command::{
    MergeRequest, OptimizeRequest, ProblemRequest, ReportRequest, Shorthands, SimulateRequest,
    SweepRequest, UncertaintyRequest,
};
use crate::problem::ProblemDoc;
use crate::study::OptimiseOverrides;
use crate::Error;
use errors::{to_json, to_py};
use run::run;
use value::toml_value;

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

/// Runs (or resumes) one design under the `[uncertainty]` distributions (`uncertainty`), or one
/// shard of its drops, with the shorthand options `kf`, `cf`, `rpm` and `duration` given as
/// (keyword, value) pairs; gives the `uncertainty --json` object as JSON, or the shard's
/// progress while other shards' drops are missing.
#[pyfunction]
#[pyo3(signature = (doc, results, options, samples=None, out=None, shard=None, shard_count=None, progress=None))]
#[allow(clippy::too_many_arguments)]
fn uncertainty(
    py: Python<'_>,
    doc: &Doc,
    results: PathBuf,
    options: Vec<(String, f64)>,
    samples: Option<Bound<'_, PyAny>>,
    out: Option<PathBuf>,
    shard: Option<String>,
    shard_count: Option<Bound<'_, PyAny>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    let request = UncertaintyRequest {
        problem: problem_of(doc, &options)?,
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
    keys::register(m)?;
    examples::register(m)?;
    modes::register(m)?;
    Ok(())
}
