//! Reading problem files, applying overrides by dotted key, and turning parser errors into
//! messages that name the file, the line, the key and what is allowed.

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use toml::{Table, Value};

use super::Problem;
use crate::{Error, Result};

/// Top-level sections that describe a study (objective, design space, scenarios, sweep grid,
/// optimiser, report, uncertainty) rather than the machine: read by their own modules.
pub const STUDY_SECTIONS: [&str; 7] = [
    "objective",
    "design",
    "scenarios",
    "sweep",
    "optimise",
    "report",
    "uncertainty",
];

/// Top-level sections that describe the machine and the run: the only ones `simulate` reads.
pub const MACHINE_SECTIONS: [&str; 12] = [
    "rotor",
    "sleeve",
    "buffer",
    "amb",
    "catcher_bearing",
    "contact",
    "model",
    "simulation",
    "metrics",
    "thermal",
    "two_plane",
    "flexible",
];

/// Whether `key` (`section.key`) belongs to the machine or the run, i.e. can change a drop.
pub fn is_machine_key(key: &str) -> bool {
    key.split_once('.')
        .is_some_and(|(section, _)| MACHINE_SECTIONS.contains(&section))
}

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
const VARY_SECTIONS: [&str; 2] = ["scenarios", "uncertainty"];

/// Longest chain of `extends` followed before the files are taken to loop.
const MAX_EXTENDS_DEPTH: usize = 8;

/// A problem as written: the merged TOML table, where it came from, and the overrides applied.
#[derive(Debug, Clone)]
pub struct ProblemDoc {
    origin: String,
    /// Every file read, as (path, text): the named file first, then the files it extends.
    sources: Vec<(String, String)>,
    table: Table,
    overrides: Vec<(String, String)>,
    /// Keys as the checks name them, and the keys they were written under: a bearing plane's
    /// own values (`two_plane.a.buffer.stiffness_n_per_m`) checked as its `buffer` section.
    aliases: Vec<(String, String)>,
}

impl ProblemDoc {
    /// Reads a problem file (and the files it `extends`).
    pub fn load(path: &Path) -> Result<Self> {
        let mut sources = Vec::new();
        let table = read_table(path, &mut sources)?;
        Ok(ProblemDoc {
            origin: path.display().to_string(),
            sources,
            table,
            overrides: Vec::new(),
            aliases: Vec::new(),
        })
    }

    /// Builds a problem from TOML text; `origin` names it in messages. `extends` is not
    /// followed (there is no directory to resolve it against).
    pub fn from_text(text: &str, origin: &str) -> Result<Self> {
        let table = parse_table(text, origin)?;
        Ok(ProblemDoc {
            origin: origin.to_string(),
            sources: vec![(origin.to_string(), text.to_string())],
            table,
            overrides: Vec::new(),
            aliases: Vec::new(),
        })
    }

    /// Where the problem came from (its path), for messages.
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// The merged table, overrides included.
    pub fn table(&self) -> &Table {
        &self.table
    }

    /// Sets `section.key` (any depth) to `value`; `origin` (e.g. `--set`) is named in any error
    /// the value later causes. The key must exist in the schema: that is checked by [`resolve`].
    ///
    /// [`resolve`]: ProblemDoc::resolve
    pub fn set(&mut self, key: &str, value: Value, origin: &str) -> Result<()> {
        let parts = key_parts(key);
        if parts.len() > MAX_KEY_PARTS {
            return Err(Error::invalid(
                origin,
                shortened(key),
                format_value(&value),
                format!(
                    "a key of {} dotted parts; no problem key has more than {MAX_KEY_PARTS}",
                    parts.len()
                ),
            ));
        }
        if parts.iter().any(|p| p.is_empty()) {
            return Err(Error::invalid(
                origin,
                key,
                format_value(&value),
                "a key is written `section.key`, e.g. `buffer.stiffness_n_per_m`",
            ));
        }
        let (last, sections) = parts.split_last().expect("split yields one part at least");
        let mut table = &mut self.table;
        for section in sections {
            let entry = table
                .entry(section.to_string())
                .or_insert_with(|| Value::Table(Table::new()));
            table = match entry {
                Value::Table(t) => t,
                other => {
                    return Err(Error::invalid(
                        origin,
                        key,
                        format_value(other),
                        format!("`{section}` is a value, not a section"),
                    ))
                }
            };
        }
        table.insert(last.to_string(), value);
        self.overrides.retain(|(k, _)| k != key);
        self.overrides.push((key.to_string(), origin.to_string()));
        Ok(())
    }

    /// Sets a numeric key: the form design variables, sweeps and scenarios use.
    pub fn set_f64(&mut self, key: &str, value: f64, origin: &str) -> Result<()> {
        self.set(key, Value::Float(value), origin)
    }

    /// Applies one `--set section.key=value` option; the value is read as a TOML value, or as
    /// a string when it is not one (so `--set model.friction=regularised` works unquoted).
    /// Only keys inside a known section can be set: a top-level key such as `extends` is read
    /// before any option applies.
    pub fn set_assignment(&mut self, assignment: &str) -> Result<()> {
        let Some((key, raw)) = assignment.split_once('=') else {
            return Err(Error::invalid(
                "--set",
                assignment,
                "(no `=`)",
                "write `--set section.key=value`, e.g. `--set buffer.damping_n_s_per_m=3000`",
            ));
        };
        self.set_text(key, raw)
    }

    /// Applies `--set key=value` given as its two parts: `key` is taken whole, so that a key
    /// holding `=` or `#` is refused rather than split or read as a comment.
    pub fn set_text(&mut self, key: &str, raw: &str) -> Result<()> {
        let key = key.trim();
        let raw = raw.trim();
        let bare = |part: &str| {
            part.chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-'))
        };
        if !key.split('.').all(bare) {
            return Err(Error::invalid(
                "--set",
                shortened(key),
                shortened(raw),
                "a key is parts of letters, digits, `_` and `-` joined by `.`, e.g. \
                 `buffer.damping_n_s_per_m`",
            ));
        }
        if nesting(raw) > MAX_VALUE_NESTING {
            return Err(Error::invalid(
                "--set",
                shortened(key),
                shortened(raw),
                format!(
                    "a value nested at most {MAX_VALUE_NESTING} deep in arrays and tables; \
                     no problem key holds a deeper one"
                ),
            ));
        }
        // TOML reads a number beyond f64 as no number at all, and the value would become text.
        if raw.parse::<f64>().is_ok_and(f64::is_infinite) && !raw.to_lowercase().contains("inf") {
            return Err(Error::invalid(
                "--set",
                key,
                raw,
                format!(
                    "a number too large for a 64-bit float (magnitude at most {:e})",
                    f64::MAX
                ),
            ));
        }
        let value = format!("v = {raw}")
            .parse::<Table>()
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| Value::String(raw.to_string()));
        let section = key.split_once('.').map(|(section, _)| section);
        if !section.is_some_and(|s| MACHINE_SECTIONS.contains(&s) || STUDY_SECTIONS.contains(&s)) {
            let sections: Vec<&str> = MACHINE_SECTIONS.into_iter().chain(STUDY_SECTIONS).collect();
            return Err(Error::invalid(
                "--set",
                key,
                format_value(&value),
                format!(
                    "`--set` changes a key inside a section (`section.key`), one of: {}; \
                     top-level keys such as `extends` can only be written in the file",
                    sections.join(", ")
                ),
            ));
        }
        self.set(key, value, "--set")
    }

    /// Refuses an override that the resolved `problem` would ignore: a buffer key of a machine
    /// without a buffer, which would change nothing it computes.
    pub fn refuse_idle_overrides(&self, problem: &Problem) -> Result<()> {
        if problem.model.buffer != super::BufferKind::None {
            return Ok(());
        }
        match self.overrides.iter().find(|(key, _)| is_buffer_key(key)) {
            Some((key, origin)) => Err(Error::invalid(
                origin.clone(),
                key,
                self.value_text(key),
                NO_BUFFER_IGNORES,
            )),
            None => Ok(()),
        }
    }

    /// Every key overridden since loading (by `--set` or an option), with the option's name.
    pub fn overridden(&self) -> impl Iterator<Item = (&str, &str)> {
        self.overrides.iter().map(|(k, o)| (k.as_str(), o.as_str()))
    }

    /// Of `keys`, the one to blame when they are inconsistent with each other: the one
    /// changed last, i.e. overridden last, else a bearing plane's own value, else written in
    /// the file that extends the others, else the first.
    pub fn blame<'k>(&self, keys: &[&'k str]) -> &'k str {
        let overridden = self
            .overrides
            .iter()
            .rev()
            .find_map(|(overridden, _)| keys.iter().find(|k| **k == overridden));
        let own_value = || {
            keys.iter()
                .find(|k| self.aliases.iter().any(|(checked, _)| checked == *k))
        };
        let in_top_file = || match self.sources.as_slice() {
            [(_, top), _, ..] => keys.iter().find(|k| locate_key(top, k).is_some()),
            _ => None,
        };
        overridden
            .or_else(own_value)
            .or_else(in_top_file)
            .copied()
            .unwrap_or(keys[0])
    }

    /// The typed problem (the machine and the run, without the study sections), every value
    /// validated.
    pub fn resolve(&self) -> Result<Problem> {
        let mut problem = self.resolve_planar()?;
        problem.two_plane = self.resolve_two_plane(&problem)?;
        problem.flexible = self.resolve_flexible(&problem)?;
        Ok(problem)
    }

    /// The problem without its `[two_plane]` section, every value validated.
    pub(super) fn resolve_planar(&self) -> Result<Problem> {
        let mut machine = self.table.clone();
        for section in STUDY_SECTIONS {
            machine.remove(section);
        }
        machine.remove(super::two_plane::SECTION);
        machine.remove(super::flexible::SECTION);
        let problem: Problem = self.deserialize_value(Value::Table(machine), None)?;
        problem.validate(self)?;
        Ok(problem)
    }

    /// This problem with `sections` merged over its own (key by key), the keys written in
    /// them named as `prefix.section.key` in messages: the machine one bearing plane sees.
    pub(super) fn with_sections(&self, sections: &Table, prefix: &str) -> ProblemDoc {
        let mut doc = self.clone();
        let mut aliases = Vec::new();
        collect_keys(sections, "", &mut aliases);
        doc.aliases = aliases
            .into_iter()
            .map(|key| (key.clone(), format!("{prefix}.{key}")))
            .collect();
        merge_into(&mut doc.table, sections.clone());
        doc
    }

    /// Deserialises one top-level section (or the whole table when `section` is `None`) into
    /// `T`, with errors that name file, key and value. Other modules use it for the sections
    /// they own.
    pub fn deserialize_part<T: DeserializeOwned>(&self, section: &str) -> Result<T> {
        let value = self
            .table
            .get(section)
            .cloned()
            .unwrap_or_else(|| Value::Table(Table::new()));
        self.deserialize_value(value, Some(section))
    }

    fn deserialize_value<T: DeserializeOwned>(
        &self,
        value: Value,
        section: Option<&str>,
    ) -> Result<T> {
        serde_path_to_error::deserialize(value).map_err(|e| {
            let path = e.path().to_string();
            let key = match section {
                Some(s) if path == "." => s.to_string(),
                Some(s) => format!("{s}.{path}"),
                None => path,
            };
            // The parser appends its own `in <key>` line; the key is named already.
            let message = e.inner().to_string();
            let message: Vec<&str> = message.lines().filter(|l| !l.starts_with("in `")).collect();
            self.schema_error(&key, &message.join(" "))
        })
    }

    /// The origin to name for `key`: the option that overrode it (or a section or list it is
    /// in, as `--set sweep.axis=[...]` overrides `sweep.axis[0].min`), or the file and line.
    pub fn origin_of(&self, key: &str) -> String {
        let covers = |k: &str| {
            key.strip_prefix(k)
                .is_some_and(|rest| rest.is_empty() || rest.starts_with(['.', '[']))
        };
        if let Some((_, origin)) = self.overrides.iter().rev().find(|(k, _)| covers(k)) {
            return origin.clone();
        }
        let written = self.sources.iter().find_map(|(origin, text)| {
            locate_key(text, key).map(|line| format!("{origin}, line {line}"))
        });
        // A key no file writes, inside an override's key, is a table that override created.
        let created = || {
            self.overrides.iter().rev().find_map(|(k, origin)| {
                k.strip_prefix(key)
                    .is_some_and(|rest| rest.starts_with('.'))
                    .then(|| origin.clone())
            })
        };
        written
            .or_else(created)
            .unwrap_or_else(|| self.origin.clone())
    }

    /// The value at `key` as written, for messages (`(missing)` when absent).
    pub fn value_text(&self, key: &str) -> String {
        let mut current: Option<&Value> = None;
        let mut table = Some(&self.table);
        for part in key_parts(key) {
            let (name, index) = split_index(part);
            current = table.and_then(|t| t.get(name));
            if let Some(i) = index {
                current = current.and_then(Value::as_array).and_then(|a| a.get(i));
            }
            table = current.and_then(Value::as_table);
        }
        current.map_or_else(|| "(missing)".to_string(), format_value)
    }

    /// The directory of the problem file, against which the files it names are read.
    pub(super) fn directory(&self) -> PathBuf {
        Path::new(&self.origin)
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default()
    }

    /// An [`Error::Invalid`] for `key`, naming where it came from and its value.
    pub fn invalid(&self, key: &str, allowed: impl Into<String>) -> Error {
        let written = self
            .aliases
            .iter()
            .find(|(checked, _)| checked == key)
            .map_or(key, |(_, written)| written.as_str());
        Error::invalid(
            self.origin_of(written),
            written,
            self.value_text(key),
            allowed,
        )
    }

    fn schema_error(&self, key: &str, message: &str) -> Error {
        if let Some(rest) = message.strip_prefix("unknown field `") {
            let (field, expected) = rest.split_once('`').unwrap_or((rest, ""));
            let mut allowed: Vec<&str> = expected
                .split('`')
                .skip(1)
                .step_by(2)
                .filter(|s| !s.is_empty())
                .collect();
            if key == field {
                allowed.extend(STUDY_SECTIONS);
            }
            let full_key = if key.ends_with(field) {
                key.to_string()
            } else {
                format!("{key}.{field}")
            };
            let hint = match closest(field, &allowed) {
                Some(best) => format!("unknown key; did you mean `{best}`?"),
                None => "unknown key".to_string(),
            };
            return self.invalid(
                &full_key,
                format!("{hint} (allowed here: {})", allowed.join(", ")),
            );
        }
        if let Some(rest) = message.strip_prefix("missing field `") {
            let field = rest.split('`').next().unwrap_or(rest);
            let full_key = if key.is_empty() || key == "." {
                field.to_string()
            } else {
                format!("{key}.{field}")
            };
            return Error::invalid(
                self.origin.clone(),
                &full_key,
                "(missing)",
                "this key is required: add it to the problem file",
            );
        }
        self.invalid(key, plain_type_error(message.trim()))
    }
}

/// A type error of the deserialiser in the words of a problem file: `invalid type: string
/// "fast", expected f64` becomes `must be a number, not a string`.
fn plain_type_error(message: &str) -> String {
    let Some(rest) = message.strip_prefix("invalid type: ") else {
        return message.to_string();
    };
    let (found, expected) = rest.split_once(", expected ").unwrap_or((rest, ""));
    let found = match found.split_whitespace().next().unwrap_or(found) {
        "string" => "a string",
        "integer" | "floating" => "a number",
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
        "u64" | "u32" | "usize" | "u8" | "u16" | "i64" | "i32" => {
            "must be a whole number".to_string()
        }
        "a boolean" => "must be true or false".to_string(),
        "string only" => "must be one of its names, as a quoted string".to_string(),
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
const MAX_KEY_PARTS: usize = 8;

/// Most nested arrays and inline tables in a `--set` value: deeper than any value of the schema
/// (a list of tables of lists), far shallower than what would exhaust the stack.
const MAX_VALUE_NESTING: usize = 8;

/// A key cut to a length a message can show.
fn shortened(key: &str) -> String {
    const SHOWN: usize = 80;
    match key.char_indices().nth(SHOWN) {
        Some((cut, _)) => format!("{}...", &key[..cut]),
        None => key.to_string(),
    }
}

/// How deep arrays and inline tables nest in the TOML value `raw` (outside strings).
fn nesting(raw: &str) -> usize {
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

/// Why a buffer key is refused on a machine without a buffer.
pub const NO_BUFFER_IGNORES: &str = "changes nothing: with model.buffer = \"none\" the machine \
     has no buffer; remove it, or set model.buffer = \"elastic\"";

/// Whether `key` is a key of a buffer: `buffer.*`, or a bearing plane's
/// `two_plane.<p>.buffer.*` or `flexible.<p>.buffer.*`.
pub fn is_buffer_key(key: &str) -> bool {
    let parts = key_parts(key);
    parts.first() == Some(&"buffer")
        || (parts.len() > 2
            && (parts[0] == "two_plane" || parts[0] == "flexible")
            && parts[2] == "buffer")
}

/// Reads `path` and the chain of files it extends, pushing each (path, text) on `sources`;
/// returns the merged table.
fn read_table(path: &Path, sources: &mut Vec<(String, String)>) -> Result<Table> {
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
fn collect_keys(table: &Table, prefix: &str, keys: &mut Vec<String>) {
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

fn merge_into(base: &mut Table, top: Table) {
    for (key, value) in top {
        match (base.get_mut(&key), value) {
            (Some(Value::Table(b)), Value::Table(t)) => merge_into(b, t),
            (_, value) => {
                base.insert(key, value);
            }
        }
    }
}

fn parse_table(text: &str, origin: &str) -> Result<Table> {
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

/// The 1-based line where `section.key` is written in `text`, if it can be found.
/// Entries of an array of tables, `[[a.b]]`, are found by counting their headers.
fn locate_key(text: &str, key: &str) -> Option<usize> {
    let (section, field) = key.rsplit_once('.').unwrap_or(("", key));
    let (section, entry) = split_index(section);
    let mut in_section = section.is_empty();
    let mut seen = 0;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if let Some(header) = line.strip_prefix('[') {
            let array = header.starts_with('[');
            let name = header.trim_start_matches('[').trim_end_matches(']').trim();
            in_section = name == section && array == entry.is_some();
            if in_section && array {
                in_section = Some(seen) == entry;
                seen += 1;
            }
            continue;
        }
        if in_section
            && line
                .split_once('=')
                .is_some_and(|(k, _)| k.trim().trim_matches('"') == field)
        {
            return Some(i + 1);
        }
    }
    None
}

/// The tables and key that `key` names, outermost first. A `vary` table is keyed by dotted
/// problem keys, so `scenarios.vary.rotor.speed_rpm` is the entry `rotor.speed_rpm` of
/// `[scenarios.vary]`, and `uncertainty.vary.contact.friction_dynamic.min` its `min`.
fn key_parts(key: &str) -> Vec<&str> {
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
        _ => parts,
    }
}

/// `name[3]` -> (`name`, `Some(3)`); a plain name has no index.
fn split_index(part: &str) -> (&str, Option<usize>) {
    match part.strip_suffix(']').and_then(|p| p.split_once('[')) {
        Some((name, index)) => match index.parse() {
            Ok(i) => (name, Some(i)),
            Err(_) => (part, None),
        },
        None => (part, None),
    }
}

fn format_value(value: &Value) -> String {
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
fn closest<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    candidates
        .iter()
        .map(|c| (edit_distance(word, c), *c))
        .filter(|(d, c)| *d <= (c.len().max(word.len()) / 2).max(2) || c.contains(word))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

fn edit_distance(a: &str, b: &str) -> usize {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_compact_and_exact_to_twelve_digits() {
        assert_eq!(compact_number(1e300), "1e300");
        assert_eq!(compact_number(0.2), "0.2");
        assert_eq!(compact_number(-0.5), "-0.5");
        assert_eq!(compact_number(2e6), "2000000");
        assert_eq!(compact_number(207e9), "2.07e11");
        assert_eq!(compact_number(1.25e-5), "1.25e-5");
        assert_eq!(compact_number(0.1 * 0.0125), "0.00125");
        assert_eq!(compact_number(0.123456789012), "0.123456789012");
        assert_eq!(compact_number(f64::NAN), "NaN");
    }

    #[test]
    fn edit_distance_counts_single_edits() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("same", "same"), 0);
    }

    #[test]
    fn closest_suggests_a_near_key_only() {
        let keys = [
            "stiffness_n_per_m",
            "damping_n_s_per_m",
            "rotor_clearance_m",
        ];
        assert_eq!(
            closest("stifness_n_per_m", &keys),
            Some("stiffness_n_per_m")
        );
        assert_eq!(closest("stiffness", &keys), Some("stiffness_n_per_m"));
        assert_eq!(closest("zzzz", &keys), None);
    }

    #[test]
    fn a_vary_table_is_keyed_by_dotted_problem_keys() {
        assert_eq!(
            key_parts("scenarios.vary.rotor.speed_rpm"),
            ["scenarios", "vary", "rotor.speed_rpm"]
        );
        assert_eq!(
            key_parts("uncertainty.vary.contact.friction_dynamic.min"),
            ["uncertainty", "vary", "contact.friction_dynamic", "min"]
        );
        assert_eq!(key_parts("rotor.speed_rpm"), ["rotor", "speed_rpm"]);
        let mut doc = ProblemDoc::from_text("[scenarios]\n", "t.toml").unwrap();
        doc.set_assignment("scenarios.vary.rotor.speed_rpm=[1, 2]")
            .unwrap();
        let vary = doc.table()["scenarios"]["vary"].as_table().unwrap();
        assert_eq!(vary.keys().collect::<Vec<_>>(), ["rotor.speed_rpm"]);
        assert_eq!(doc.value_text("scenarios.vary.rotor.speed_rpm"), "[1, 2]");
        assert_eq!(doc.origin_of("scenarios.vary.rotor.speed_rpm"), "--set");
    }

    #[test]
    fn keys_are_located_in_their_section() {
        let text = "[a]\nx = 1\n[b]\ny = 2\nx = 3\n";
        assert_eq!(locate_key(text, "b.x"), Some(5));
        assert_eq!(locate_key(text, "a.x"), Some(2));
        assert_eq!(locate_key(text, "a.z"), None);
    }

    #[test]
    fn array_of_tables_entries_are_located_and_read() {
        let text = "[s]\n[[s.axis]]\nkey = \"a\"\n[[s.axis]]\nkey = \"b\"\nstep = 3\n";
        assert_eq!(locate_key(text, "s.axis[1].step"), Some(6));
        assert_eq!(locate_key(text, "s.axis[0].key"), Some(3));
        let doc = ProblemDoc::from_text(text, "t.toml").unwrap();
        assert_eq!(doc.value_text("s.axis[1].step"), "3");
        assert_eq!(doc.value_text("s.axis[0].key"), "\"a\"");
        assert_eq!(doc.value_text("s.axis[2].key"), "(missing)");
    }
}
