//! The natural frequencies of a flexible rotor (`modes`) for Python, where a Campbell diagram
//! is drawn from them speed by speed.

use pyo3::prelude::*;

use super::{run, to_json, Doc};
use crate::model::flexible;
use crate::study;

/// The damped modes at the problem's spin speed (`modes --json`), as JSON.
#[pyfunction]
fn modes(py: Python<'_>, doc: &Doc) -> PyResult<String> {
    let modes = run(py, None, |_| {
        study::refuse_overrides_modes_ignores(&doc.doc)?;
        let problem = doc.doc.resolve()?;
        if problem.flexible.is_none() {
            return Err(doc
                .doc
                .invalid("model.rotor", flexible::MODES_NEED_FLEXIBLE));
        }
        flexible::problem_modes(&problem)
    })?;
    Ok(to_json(&modes))
}

/// Adds this file's function to the module `rotordrop._core`.
pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(modes, m)?)
}
