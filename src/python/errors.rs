//! Library errors as Python exceptions, and results as the JSON text they cross to Python in.

use pyo3::prelude::*;
use serde::Serialize;

use crate::command::Front;
use crate::Error;

/// `value` as the JSON text the command line would print (compact).
pub(super) fn to_json(value: &impl Serialize) -> String {
    serde_json::to_string(value).expect("results serialise to JSON")
}

/// The Python exception of a library error, its parameters named as Python spells them:
/// `MissingFileError` (an `InputError` and a `FileNotFoundError`) for a file that does not
/// exist, `InputError` for the command line's other exit-2 errors, `SimulationError` with the
/// stop cause for a failed drop, `RotordropError` else.
pub(super) fn to_py(py: Python<'_>, error: Error) -> PyErr {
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
