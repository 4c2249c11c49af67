//! The bundled problems (`problems/*.toml`), compiled into the extension module so that the
//! wheel carries them without a copy: `rotordrop.examples` loads them by name.

use std::path::Path;

use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use toml::{Table, Value};

use super::{to_py, Doc};
use crate::problem::ProblemDoc;
use crate::{Error, Result};

/// Each bundled problem file, by name, with its text.
const FILES: [(&str, &str); 7] = [
    ("paper.toml", include_str!("../../problems/paper.toml")),
    (
        "paper-sweep.toml",
        include_str!("../../problems/paper-sweep.toml"),
    ),
    (
        "no-buffer.toml",
        include_str!("../../problems/no-buffer.toml"),
    ),
    (
        "two-plane.toml",
        include_str!("../../problems/two-plane.toml"),
    ),
    (
        "two-plane-paper.toml",
        include_str!("../../problems/two-plane-paper.toml"),
    ),
    (
        "flexible.toml",
        include_str!("../../problems/flexible.toml"),
    ),
    (
        "ross-rotor.toml",
        include_str!("../../problems/ross-rotor.toml"),
    ),
];

/// The files that bundled problems name (the ROSS rotor of `ross-rotor.toml`), by their path
/// from the repository root.
const NAMED: [(&str, &str); 1] = [(
    "problems/ross/rotor_example.toml",
    include_str!("../../problems/ross/rotor_example.toml"),
)];

/// The names of the bundled problem files.
#[pyfunction]
fn example_names() -> Vec<&'static str> {
    FILES.iter().map(|(name, _)| *name).collect()
}

/// The bundled problem file `name` (e.g. `paper.toml`), named `problems/<name>` in messages
/// and results files, as the command line names it from the repository root.
#[pyfunction]
fn example(py: Python<'_>, name: &str) -> PyResult<Doc> {
    if !FILES.iter().any(|(n, _)| *n == name) {
        return Err(PyKeyError::new_err(format!(
            "no bundled problem `{name}`; the bundled ones: {}",
            example_names().join(", ")
        )));
    }
    let origin = format!("problems/{name}");
    let table = merged(name, 0).map_err(|e| to_py(py, e))?;
    let doc = NAMED.iter().fold(
        ProblemDoc::from_text(&table.to_string(), &origin).map_err(|e| to_py(py, e))?,
        |doc, (path, text)| doc.with_attached(Path::new(path), text),
    );
    Ok(Doc { doc })
}

/// The table of bundled file `name` with the bundled files it `extends`, merged key by key as
/// a problem file's are.
fn merged(name: &str, depth: usize) -> Result<Table> {
    let origin = format!("problems/{name}");
    let text = FILES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
        .ok_or_else(|| {
            Error::internal(&origin, "extends", name, "the name of a bundled problem")
        })?;
    let mut table: Table = text.parse().map_err(|e: toml::de::Error| Error::Parse {
        origin: origin.clone(),
        message: e.message().to_string(),
    })?;
    let Some(Value::String(base)) = table.remove("extends") else {
        return Ok(table);
    };
    if depth >= FILES.len() {
        return Err(Error::internal(
            &origin,
            "extends",
            base,
            "bundled files that do not extend each other in a loop",
        ));
    }
    let mut merged = merged(&base, depth + 1)?;
    overlay(&mut merged, table);
    Ok(merged)
}

/// `top` written over `base`: tables merged key by key, any other value replaced.
fn overlay(base: &mut Table, top: Table) {
    for (key, value) in top {
        match (base.get_mut(&key), value) {
            (Some(Value::Table(b)), Value::Table(t)) => overlay(b, t),
            (_, value) => {
                base.insert(key, value);
            }
        }
    }
}

/// Adds this file's functions to the module `rotordrop._core`.
pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(example_names, m)?)?;
    m.add_function(wrap_pyfunction!(example, m)?)?;
    Ok(())
}
