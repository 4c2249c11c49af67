//! Python values as the TOML values of a problem's overrides.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::{Error, Result};

/// Most nested lists and dicts in an override's value: deeper than any value of the schema, far
/// shallower than what would exhaust the stack.
const MAX_VALUE_NESTING: usize = 8;

/// A Python value as the TOML value `--set` would read: numbers, booleans, strings, lists
/// and dicts (inline tables, e.g. a `[[sweep.axis]]` list).
pub(super) fn toml_value(key: &str, value: &Bound<'_, PyAny>) -> Result<toml::Value> {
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
