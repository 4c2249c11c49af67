//! The natural frequencies of a flexible rotor (`modes`) for Python, where a Campbell diagram
//! is drawn from them speed by speed.

use pyo3::prelude::*;

use super::{run, to_json, Doc};
use crate::command::{ModesRequest, ProblemRequest, Shorthands};

/// The damped modes at the problem's spin speed (`modes --json`), as JSON.
#[pyfunction]
fn modes(py: Python<'_>, doc: &Doc) -> PyResult<String> {
    let request = ModesRequest {
        problem: ProblemRequest {
            doc: doc.doc.clone(),
            shorthands: Shorthands::default(),
        },
    };
    run(py, None, |_| request.run()).map(|r| to_json(&r))
}

/// Adds this file's function to the module `rotordrop._core`.
pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(modes, m)?)
}
