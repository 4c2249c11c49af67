//! The TOML side of a problem file: reading it and the files it extends, merging them,
//! locating a key in the text, and the words messages use for keys and types.

use std::path::{Path, PathBuf};

use toml::{Table, Value};

use crate::{Error, Result};

/// A number as short as it can be written: its shortest round-trip form to at most 12
/// significant digits (so that a computed bound prints as `0.00125`, not
/// `0.0012500000000000002`), plain for everyday magnitudes and with an exponent otherwise, so
/// that a message never carries 300 digits.
pub fn compact_number(v: f64) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    let rounded: f64 = format!("{v:.11e}").parse().unwrap_or(v);
    let plain = rounded.to_string();
    let exponent = format!("{rounded:e}");
    if plain.len() <= exponent.len().max(8) {
        plain
    } else {
        exponent
    }
}

/// Sections whose `vary` table is keyed by dotted problem keys.
pub(super) const VARY_SECTIONS: [&str; 2] = ["scenarios", "uncertainty"];

/// Longest chain of `extends` followed before the files are taken to loop.
pub(super) const MAX_EXTENDS_DEPTH: usize = 8;

/// A type or value error of the deserialiser in the words of a problem file: `invalid type:
/// string "fast", expected f64` becomes `must be a number, not a string`, and `invalid value:
/// integer `-3`, expected usize` becomes `must be a whole number, 0 or more` (the value itself
/// is shown beside the key).
pub(super) fn plain_type_error(message: &str) -> String {
    // The deserialiser repeats an unknown name in full, however long: it is shown (shortened)
    // beside the key already.
    if let Some((_, expected)) = message
        .strip_prefix("unknown variant `")
        .and_then(|rest| rest.rsplit_once("`, expected "))
    {
        return format!("an unknown name; expected {expected}");
    }
    let (rest, value_error) = match (
        message.strip_prefix("invalid type: "),
        message.strip_prefix("invalid value: "),
    ) {
        (Some(rest), _) => (rest, false),
        (None, Some(rest)) => (rest, true),
        (None, None) => return message.to_string(),
    };
    let (found, expected) = rest.split_once(", expected ").unwrap_or((rest, ""));
    let found = match found.split_whitespace().next().unwrap_or(found) {
        // The value was of the right kind but out of the type's range: it is shown beside
        // the key, so naming its kind again says nothing.
        _ if value_error => "",
        "string" => "a string",
        "integer" => "a number",
        // `2.0` and `1e6` are whole but written as floats.
        "floating" => "a number written with a point or an exponent",
        "boolean" => "a boolean",
        "sequence" => "an array",
        "map" => "a table",
        // An enum read from anything but a string reports itself as a unit variant: the value
        // itself is shown beside the key.
        "unit" => "",
        _ => found,
    };
    let expected = match expected {
        "f64" | "f32" => "must be a number, in the key's unit".to_string(),
        "u64" | "u32" | "usize" | "u8" | "u16" => "must be a whole number, 0 or more".to_string(),
        "i64" | "i32" => "must be a whole number".to_string(),
        "a boolean" => "must be true or false".to_string(),
        "string only" => "must be one of its names, as a quoted string".to_string(),
        // The type's name means nothing in the file: a struct is a section or inline table,
        // the one internally tagged enum of a problem file a distribution.
        other if other.starts_with("struct ") => {
            "must be a table of keys (a [section] or { key = value, ... })".to_string()
        }
        "internally tagged enum Distribution" => "must be a distribution, e.g. { distribution \
                                                  = \"normal\", mean = 0.5, sd = 0.05 }"
            .to_string(),
        other => format!("must be {other}"),
    };
    if found.is_empty() {
        expected
    } else {
        format!("{expected}, not {found}")
    }
}

/// Most dotted parts of a key that `set` accepts: the deepest schema key
/// (`two_plane.b.buffer.stiffness_n_per_m`) has four; a longer key can only be a mistake, and a
/// table nested that deep would exhaust the stack of everything that walks it.
pub(super) const MAX_KEY_PARTS: usize = 8;

/// Most nested arrays and inline tables in a `--set` value: deeper than any value of the schema
/// (a list of tables of lists), far shallower than what would exhaust the stack.
pub(super) const MAX_VALUE_NESTING: usize = 8;

/// A key cut to a length a message can show.
pub(super) fn shortened(key: &str) -> String {
    const SHOWN: usize = 80;
    match key.char_indices().nth(SHOWN) {
        Some((cut, _)) => format!("{}...", &key[..cut]),
        None => key.to_string(),
    }
}

/// How deep arrays and inline tables nest in the TOML value `raw` (outside strings).
pub(super) fn nesting(raw: &str) -> usize {
    let (mut depth, mut deepest, mut quote) = (0usize, 0, None);
    let mut chars = raw.chars();
    while let Some(c) = chars.next() {
        match (quote, c) {
            (Some('"'), '\\') => {
                chars.next();
            }
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '[' | '{') => {
                depth += 1;
                deepest = deepest.max(depth);
            }
            (None, ']' | '}') => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    deepest
}

/// Reads `path` and the chain of files it extends, pushing each (path, text) on `sources`;
/// returns the merged table.
pub(super) fn read_table(path: &Path, sources: &mut Vec<(String, String)>) -> Result<Table> {
    let origin = path.display().to_string();
    let text = crate::files::read_text(path, crate::files::PROBLEM_LIMIT_BYTES)?;
    let mut table = parse_table(&text, &origin)?;
    let line = locate_key(&text, "extends").map_or(String::new(), |l| format!(", line {l}"));
    let depth = sources.len();
    sources.push((origin.clone(), text));
    let origin = format!("{origin}{line}");
    let Some(base) = table.remove("extends") else {
        return Ok(table);
    };
    let Value::String(base) = base else {
        return Err(Error::invalid(
            origin,
            "extends",
            format_value(&base),
            "a path (string) to the problem file this one extends",
        ));
    };
    if base.trim().is_empty() {
        return Err(Error::invalid(
            origin,
            "extends",
            format!("{base:?}"),
            "a path to the problem file this one extends, relative to this file; \
             leave the key out to extend nothing",
        ));
    }
    if depth >= MAX_EXTENDS_DEPTH {
        return Err(Error::invalid(
            origin,
            "extends",
            format!("{base:?}"),
            format!("at most {MAX_EXTENDS_DEPTH} files may extend each other (is there a loop?)"),
        ));
    }
    let base_path: PathBuf = path.parent().unwrap_or(Path::new(".")).join(&base);
    let found = match std::fs::metadata(&base_path) {
        Ok(meta) if meta.is_dir() => Err("a directory, not a file".to_string()),
        Ok(_) => Ok(()),
        Err(e) => Err(crate::error::os_text(&e)),
    };
    if let Err(why) = found {
        return Err(Error::invalid(
            origin,
            "extends",
            format!("{base:?}"),
            format!(
                "an existing problem file, relative to this file's directory; {}: {why}",
                base_path.display()
            ),
        ));
    }
    let mut merged = read_table(&base_path, sources)?;
    merge_into(&mut merged, table);
    Ok(merged)
}

/// Every leaf key of `table`, dotted, under `prefix`.
pub(super) fn collect_keys(table: &Table, prefix: &str, keys: &mut Vec<String>) {
    for (key, value) in table {
        let key = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        match value {
            Value::Table(t) => collect_keys(t, &key, keys),
            _ => keys.push(key),
        }
    }
}

pub(super) fn merge_into(base: &mut Table, top: Table) {
    for (key, value) in top {
        match (base.get_mut(&key), value) {
            (Some(Value::Table(b)), Value::Table(t)) => merge_into(b, t),
            (_, value) => {
                base.insert(key, value);
            }
        }
    }
}

pub(super) fn parse_table(text: &str, origin: &str) -> Result<Table> {
    text.parse::<Table>().map_err(|e| {
        let position = e
            .span()
            .map(|span| {
                let before = &text[..span.start.min(text.len())];
                let line = before.matches('\n').count() + 1;
                let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
                format!("line {line}, column {column}: ")
            })
            .unwrap_or_default();
        Error::Parse {
            origin: origin.to_string(),
            message: format!("TOML syntax error at {position}{}", e.message().trim()),
        }
    })
}

/// The 1-based line where `key` (dotted, `name[i]` for an entry of an array of tables) is
/// written in `text`, if it can be found: the line of its own `key = value` (a dotted or
/// quoted key under any header included), or the header naming it as a table, else the first
/// line that writes into it (a table made by dotted keys or sub-headers) or holds it (an
/// inline table or array). Entries of an array of tables, `[[a.b]]`, are found by counting
/// their headers.
pub(super) fn locate_key(text: &str, key: &str) -> Option<usize> {
    let inside = |inner: &str, outer: &str| {
        inner
            .strip_prefix(outer)
            .is_some_and(|rest| rest.starts_with(['.', '[']))
    };
    let related = |full: &str| inside(key, full) || inside(full, key);
    let mut table = String::new();
    let mut entries: Vec<(String, usize)> = Vec::new();
    let mut near = None;
    // The delimiter of a multi-line string the line is inside, whose lines are text.
    let mut string: Option<&str> = None;
    let odd = |line: &str, delimiter: &str| line.matches(delimiter).count() % 2 == 1;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if let Some(delimiter) = string {
            if odd(line, delimiter) {
                string = None;
            }
            continue;
        }
        string = ["\"\"\"", "'''"].into_iter().find(|d| odd(line, d));
        if let Some(header) = line.strip_prefix('[') {
            let array = header.starts_with('[');
            // A header may carry a comment after its closing bracket.
            let header = header
                .split_once('#')
                .map_or(header, |(name, _)| name)
                .trim();
            let name = dotted(header.trim_start_matches('[').trim_end_matches(']'));
            table = if array {
                let seen = match entries.iter_mut().find(|(n, _)| *n == name) {
                    Some((_, seen)) => seen,
                    None => {
                        entries.push((name.clone(), 0));
                        &mut entries.last_mut().expect("just pushed").1
                    }
                };
                *seen += 1;
                format!("{name}[{}]", *seen - 1)
            } else {
                name
            };
            if table == key {
                return Some(i + 1);
            }
            if near.is_none() && inside(&table, key) {
                near = Some(i + 1);
            }
            continue;
        }
        let Some((written, _)) = line.split_once('=') else {
            continue;
        };
        let written = dotted(written);
        let full = if table.is_empty() {
            written
        } else {
            format!("{table}.{written}")
        };
        if full == key {
            return Some(i + 1);
        }
        if near.is_none() && related(&full) {
            near = Some(i + 1);
        }
    }
    near
}

/// A written key or header name as the dotted key it stands for: its parts trimmed and
/// unquoted.
fn dotted(written: &str) -> String {
    written
        .split('.')
        .map(|part| part.trim().trim_matches('"').trim_matches('\''))
        .collect::<Vec<_>>()
        .join(".")
}

/// The value at `key` (dotted, `name[i]` for an array entry) in `table`, if it holds one.
pub(super) fn lookup<'t>(table: &'t Table, key: &str) -> Option<&'t Value> {
    let mut current: Option<&Value> = None;
    let mut at = Some(table);
    for part in key_parts(key) {
        let (name, index) = split_index(part);
        current = at.and_then(|t| t.get(name));
        if let Some(i) = index {
            current = current.and_then(Value::as_array).and_then(|a| a.get(i));
        }
        at = current.and_then(Value::as_table);
    }
    current
}

/// The tables and key that `key` names, outermost first. A `vary` table is keyed by dotted
/// problem keys, so `scenarios.vary.rotor.speed_rpm` is the entry `rotor.speed_rpm` of
/// `[scenarios.vary]`, and `uncertainty.vary.contact.friction_dynamic.min` its `min`; so is a
/// listed design, so `report.design[0].buffer.stiffness_n_per_m` is an entry of the first
/// `[[report.design]]`.
pub(super) fn key_parts(key: &str) -> Vec<&str> {
    let parts: Vec<&str> = key.split('.').collect();
    match parts[..] {
        [section, "vary", _, _, ..] if VARY_SECTIONS.contains(&section) => {
            let entry = &key[section.len() + ".vary.".len()..];
            // A distribution's field follows the dotted key: `min`, `max`, ...
            match entry.rsplit_once('.') {
                Some((problem_key, field)) if problem_key.contains('.') => {
                    vec![section, "vary", problem_key, field]
                }
                _ => vec![section, "vary", entry],
            }
        }
        // A listed design's values are keyed by dotted problem keys too.
        ["report", design, _, _, ..] if design.starts_with("design[") => {
            let entry = &key["report.".len() + design.len() + 1..];
            vec!["report", design, entry]
        }
        _ => parts,
    }
}

/// `name[3]` -> (`name`, `Some(3)`); a plain name has no index.
pub(super) fn split_index(part: &str) -> (&str, Option<usize>) {
    match part.strip_suffix(']').and_then(|p| p.split_once('[')) {
        Some((name, index)) => match index.parse() {
            Ok(i) => (name, Some(i)),
            Err(_) => (part, None),
        },
        None => (part, None),
    }
}

pub(super) fn format_value(value: &Value) -> String {
    match value {
        Value::String(s) => format!("{s:?}"),
        Value::Table(_) => "(a table)".to_string(),
        Value::Float(v) => compact_number(*v),
        Value::Array(items) => {
            let items: Vec<String> = items.iter().map(format_value).collect();
            format!("[{}]", items.join(", "))
        }
        other => other.to_string(),
    }
}

/// The candidate nearest to `word` by edit distance, when it is near enough to be a typo.
pub(super) fn closest<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    candidates
        .iter()
        .map(|c| (edit_distance(word, c), *c))
        .filter(|(d, c)| *d <= (c.len().max(word.len()) / 2).max(2) || c.contains(word))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

pub(super) fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitution = diagonal + usize::from(ca != *cb);
            diagonal = row[j + 1];
            row[j + 1] = substitution.min(row[j] + 1).min(diagonal + 1);
        }
    }
    row[b.len()]
}
