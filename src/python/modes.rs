//! The natural frequencies of a flexible rotor (`modes`) for Python, where a Campbell diagram
//! is drawn from them speed by speed.

use pyo3::prelude::*;

use super::{problem_of, run, to_json, Doc};
use crate::command::ModesRequest;

/// The damped modes (`modes --json`) at the problem's spin speed, or at `rpm` given as an
/// ("rpm", value) pair in `options`, as JSON.
#[pyfunction]
fn modes(py: Python<'_>, doc: &Doc, options: Vec<(String, f64)>) -> PyResult<String> {
    let request = ModesRequest {
        problem: problem_of(doc, &options)?,
    };
    run(py, None, |_| request.run()).map(|r| to_json(&r))
}

/// Adds this file's function to the module `rotordrop._core`.
pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(modes, m)?)
}
