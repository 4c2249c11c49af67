//! A problem's keys as Python reads them: the value of a key, every machine key with the
//! symbol and unit of the key table (`problem::keys`) and the range the problem's validation
//! allows, and each scenario's values by label. Units and ranges come from the library alone,
//! so that Python never types one again.

use pyo3::prelude::*;
use serde_json::json;
use toml::{Table, Value};

use super::{to_json, to_py, Doc};
use crate::problem::keys::key_info;
use crate::problem::{ProblemDoc, MACHINE_SECTIONS};
use crate::study::Study;
use crate::{Error, Result};

/// The value of `key` (`section.key`) as JSON: as written (the file, the files it extends,
/// the overrides), else as the machine resolves it (a default the file leaves out); `None`
/// for a key the problem does not hold.
#[pyfunction]
fn value(py: Python<'_>, doc: &Doc, key: &str) -> PyResult<Option<String>> {
    if let Some(written) = lookup(doc.doc.table(), key) {
        return Ok(Some(to_json(written)));
    }
    let machine = machine_table(&doc.doc).map_err(|e| to_py(py, e))?;
    Ok(lookup(&machine, key).map(to_json))
}

/// Every numeric machine key of the problem, in the order of its sections, as the JSON list
/// `[{"key", "value", "symbol", "name", "unit", "allowed"}]`: `allowed` is what validation
/// says of a value it refuses (`None` where it names no range), `unit` the key table's.
#[pyfunction]
fn keys(py: Python<'_>, doc: &Doc) -> PyResult<String> {
    let machine = machine_table(&doc.doc).map_err(|e| to_py(py, e))?;
    let mut leaves = Vec::new();
    for section in MACHINE_SECTIONS {
        // `[two_plane]` as written: resolved, it is the rotor and planes built from it.
        let table = if section == "two_plane" {
            doc.doc.table()
        } else {
            &machine
        };
        if let Some(Value::Table(t)) = table.get(section) {
            numeric_leaves(section, t, &mut leaves);
        }
    }
    let listed: Vec<serde_json::Value> = leaves
        .into_iter()
        .filter_map(|(key, value)| {
            let (info, _) = key_info(&key)?;
            let whole = matches!(value, Value::Integer(_));
            Some(json!({
                "key": key,
                "value": value.as_float().or(value.as_integer().map(|i| i as f64)),
                "symbol": info.symbol,
                "name": info.name,
                "unit": info.unit.symbol,
                "allowed": allowed(&doc.doc, &key, whole),
            }))
        })
        .collect();
    Ok(to_json(&listed))
}

/// The study's listed scenarios as JSON, `{label: {key: value}}`: the values a results row
/// names only by its `scenario` label.
#[pyfunction]
fn scenarios(py: Python<'_>, doc: &Doc) -> PyResult<String> {
    let study = Study::from_doc(doc.doc.clone()).map_err(|e| to_py(py, e))?;
    let labelled: serde_json::Map<String, serde_json::Value> = study
        .scenarios
        .iter()
        .map(|s| {
            let values: serde_json::Map<String, serde_json::Value> = s
                .overrides
                .iter()
                .map(|(k, v)| (k.clone(), json!(v)))
                .collect();
            (s.label.clone(), values.into())
        })
        .collect();
    Ok(to_json(&labelled))
}

/// The resolved machine sections as a TOML table.
fn machine_table(doc: &ProblemDoc) -> Result<Table> {
    let problem = doc.resolve()?;
    match Value::try_from(&problem) {
        Ok(Value::Table(table)) => Ok(table),
        _ => Err(Error::internal(
            doc.origin(),
            "problem",
            "(not a table)",
            "a resolved problem serialises to a TOML table",
        )),
    }
}

/// The value at dotted `key` in `table`.
fn lookup<'t>(table: &'t Table, key: &str) -> Option<&'t Value> {
    let (sections, last) = match key.rsplit_once('.') {
        Some((sections, last)) => (Some(sections), last),
        None => (None, key),
    };
    let mut table = table;
    for part in sections.into_iter().flat_map(|s| s.split('.')) {
        match table.get(part) {
            Some(Value::Table(t)) => table = t,
            _ => return None,
        }
    }
    table.get(last)
}

/// The numeric leaves of `table`, dotted under `prefix`, with their values.
fn numeric_leaves<'t>(prefix: &str, table: &'t Table, out: &mut Vec<(String, &'t Value)>) {
    for (k, v) in table {
        let key = format!("{prefix}.{k}");
        match v {
            Value::Table(t) => numeric_leaves(&key, t, out),
            Value::Integer(_) | Value::Float(_) => out.push((key, v)),
            _ => {}
        }
    }
}

/// What validation allows for `key`, as it says when it refuses a value: a NaN, which every
/// range refuses, or for a `whole`-number key (an integer of the schema) zero, which every
/// count of the schema refuses.
fn allowed(doc: &ProblemDoc, key: &str, whole: bool) -> Option<String> {
    let probe = if whole { "0" } else { "nan" };
    let mut probed = doc.clone();
    probed.set_text(key, probe).ok()?;
    match probed.resolve() {
        Err(Error::Invalid {
            key: refused,
            allowed,
            ..
        }) if refused == key => Some(allowed),
        _ => None,
    }
}

/// Adds this file's functions to the module `rotordrop._core`.
pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(value, m)?)?;
    m.add_function(wrap_pyfunction!(keys, m)?)?;
    m.add_function(wrap_pyfunction!(scenarios, m)?)?;
    Ok(())
}
