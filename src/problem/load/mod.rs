//! Reading problem files, applying overrides by dotted key, and turning parser errors into
//! messages that name the file, the line, the key and what is allowed.

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use toml::{Table, Value};

mod toml_text;

use super::{ModelOptions, Problem, RotorKind};
use crate::{Error, Result};
pub use toml_text::compact_number;
use toml_text::{
    closest, collect_keys, format_value, key_parts, locate_key, lookup, merge_into, nesting,
    parse_table, plain_type_error, read_table, shortened, MAX_KEY_PARTS, MAX_VALUE_NESTING,
};

/// The rigid rotor's and planar AMB's keys that a flexible rotor does not read (its shaft,
/// discs, unbalances and AMBs are `[flexible]`'s), and so may leave out.
pub const UNREAD_BY_FLEXIBLE: [&str; 5] = [
    "rotor.mass_kg",
    "rotor.polar_inertia_kg_m2",
    "rotor.eccentricity_m",
    "amb.stiffness_n_per_m",
    "amb.damping_n_s_per_m",
];

/// Values that pass the planar checks, in the order of [`UNREAD_BY_FLEXIBLE`]: Table 1's.
const UNREAD_STAND_INS: [f64; 5] = [5.0, 0.005, 0.0, 2e6, 15e3];

/// Why `problem` ignores `key`, when it does: a buffer key of a machine without a buffer, or
/// a rigid rotor's key ([`UNREAD_BY_FLEXIBLE`]) of a flexible one. A change of such a key
/// changes nothing the problem computes, so an override, design variable, sweep axis or
/// scenario of it is refused with this reason.
pub fn ignored_by(problem: &Problem, key: &str) -> Option<&'static str> {
    if problem.model.buffer == super::BufferKind::None && is_buffer_key(key) {
        Some(NO_BUFFER_IGNORES)
    } else if problem.flexible.is_some() && UNREAD_BY_FLEXIBLE.contains(&key) {
        Some(FLEXIBLE_IGNORES)
    } else {
        None
    }
}

/// Why a key of [`UNREAD_BY_FLEXIBLE`] is refused.
const FLEXIBLE_IGNORES: &str = "a key a flexible rotor does not read: its shaft, discs, \
     unbalances and AMBs are [flexible]'s (docs/model.md, \"Flexible rotor\")";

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
    /// Files the problem names (a ROSS rotor) given with it as (path, text), read instead of
    /// the disk: a bundled problem carries its own.
    attached: Vec<(PathBuf, String)>,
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
            attached: Vec::new(),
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
            attached: Vec::new(),
        })
    }

    /// This problem with `text` as the file at `path` (e.g. `problems/ross/rotor.toml`), read
    /// in place of the disk when the problem names that file.
    pub fn with_attached(mut self, path: &Path, text: &str) -> Self {
        self.attached.push((path.to_path_buf(), text.to_string()));
        self
    }

    /// The text of the file at `path` that the problem names: an attached one, or the disk's.
    pub(super) fn named_file(&self, path: &Path) -> Result<String> {
        match self.attached.iter().find(|(p, _)| p == path) {
            Some((_, text)) => Ok(text.clone()),
            None => crate::files::read_text(path, crate::files::PROBLEM_LIMIT_BYTES),
        }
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
                        format_value(&value),
                        format!(
                            "`{section}` is a value ({}), not a section",
                            format_value(other)
                        ),
                    ))
                }
            };
        }
        table.insert(last.to_string(), value);
        self.overrides.retain(|(k, _)| k != key);
        self.overrides.push((key.to_string(), origin.to_string()));
        Ok(())
    }

    /// Sets a numeric key: the form design variables, sweeps and scenarios use. A whole
    /// number is written as one where the key is a count ([`ProblemDoc::is_count`]), so that
    /// a listed scenario or a sweep can try `catcher_bearing.ball_count` at 8 and 12.
    pub fn set_f64(&mut self, key: &str, value: f64, origin: &str) -> Result<()> {
        let whole = value.fract() == 0.0 && value.abs() < 2f64.powi(53);
        // A key written as a number with a point takes one; only a key the file leaves to its
        // default needs the schema asked.
        let count = whole
            && match lookup(&self.table, key) {
                Some(Value::Integer(_)) => true,
                Some(_) => false,
                None => self.is_count(key),
            };
        let value = if count {
            Value::Integer(value as i64)
        } else {
            Value::Float(value)
        };
        self.set(key, value, origin)
    }

    /// Whether `key` takes whole numbers alone (a count, such as
    /// `catcher_bearing.ball_count`): the problem's schema refuses a fraction for it.
    pub fn is_count(&self, key: &str) -> bool {
        let mut probe = self.clone();
        if probe.set(key, Value::Float(0.5), "").is_err() {
            return false;
        }
        matches!(
            probe.resolve(),
            Err(Error::Invalid { key: named, allowed, .. })
                if named == key && allowed.starts_with("must be a whole number")
        )
    }

    /// Refuses `key`, given by `field` (as `value`), when it is a count ([`ProblemDoc::is_count`]):
    /// `what` (a range, a design variable, a distribution) would set it between whole numbers.
    pub fn check_continuous(&self, field: &str, value: &str, key: &str, what: &str) -> Result<()> {
        if !self.is_count(key) {
            return Ok(());
        }
        Err(Error::invalid(
            self.origin_of(field),
            field,
            value,
            format!(
                "a key with a continuous value: `{key}` is a count (whole numbers alone), \
                 which {what} would set between whole numbers; list the counts to try in \
                 [scenarios.vary] instead, e.g. \"{key}\" = [8, 12]"
            ),
        ))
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
            let quoted = if key.contains('"') {
                "; an entry whose name holds dots (of [scenarios.vary] or [uncertainty.vary]) \
                 is set with its whole table, e.g. \
                 `--set 'scenarios.vary={\"rotor.speed_rpm\"={min=10000.0,max=30000.0}}'`"
            } else {
                ""
            };
            return Err(Error::invalid(
                "--set",
                shortened(key),
                shortened(raw),
                format!(
                    "a key is parts of letters, digits, `_` and `-` joined by `.`, e.g. \
                     `buffer.damping_n_s_per_m`{quoted}"
                ),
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

    /// Refuses an override that the resolved `problem` would ignore, which would change
    /// nothing it computes: a buffer key of a machine without a buffer, or a rigid rotor's
    /// key ([`UNREAD_BY_FLEXIBLE`]) of a flexible one.
    pub fn refuse_idle_overrides(&self, problem: &Problem) -> Result<()> {
        match self
            .overrides
            .iter()
            .find_map(|(key, origin)| ignored_by(problem, key).map(|why| (key, origin, why)))
        {
            Some((key, origin, why)) => Err(Error::invalid(
                origin.clone(),
                key,
                self.value_text(key),
                why,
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
    /// the nearest file to the top of a chain of extending files, else the first.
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
        // In a chain of files, the nearest to the top that writes one of them: the files it
        // extends are the baseline it changes.
        let nearest_file = || match self.sources.as_slice() {
            [_, _, ..] => self.sources.iter().find_map(|(origin, text)| {
                let table = parse_table(text, origin).ok()?;
                keys.iter().find(|k| lookup(&table, k).is_some())
            }),
            _ => None,
        };
        overridden
            .or_else(own_value)
            .or_else(nearest_file)
            .copied()
            .unwrap_or(keys[0])
    }

    /// The typed problem (the machine and the run, without the study sections), every value
    /// validated.
    pub fn resolve(&self) -> Result<Problem> {
        let mut problem = self.resolve_planar()?;
        problem.two_plane = self.resolve_two_plane(&problem)?;
        problem.flexible = self.resolve_flexible(&problem)?;
        if let Some(machine) = &problem.flexible {
            // The rigid rotor's keys, which a flexible rotor does not read, are left
            // undefined, so that a reading of one would show as NaN rather than as a
            // plausible number; its mass is the shaft's and discs'.
            for value in [
                &mut problem.rotor.polar_inertia_kg_m2,
                &mut problem.rotor.eccentricity_m,
                &mut problem.amb.stiffness_n_per_m,
                &mut problem.amb.damping_n_s_per_m,
            ] {
                *value = f64::NAN;
            }
            problem.rotor.mass_kg = machine.rotor.mass_kg();
        }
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
        let model: ModelOptions = self.deserialize_part("model")?;
        if model.rotor == RotorKind::Flexible {
            // Stand-ins that pass the planar checks for the keys a flexible rotor does not
            // read, written or not (a rigid rotor's eccentricity may exceed a clearance of
            // the flexible machine's): [`ProblemDoc::resolve`] replaces them.
            for (key, stand_in) in UNREAD_BY_FLEXIBLE.iter().zip(UNREAD_STAND_INS) {
                let (section, field) = key.split_once('.').expect("a sectioned key");
                if let Some(Value::Table(table)) = machine.get_mut(section) {
                    table.insert(field.to_string(), Value::Float(stand_in));
                }
            }
        }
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

    /// `error` from setting `key` (written at `field`) to a trial value, reworded when it says
    /// the machine has no such key: then `field`'s value is at fault, not the number tried
    /// with it, and the error names `field` and `key`.
    pub fn key_at_fault(&self, error: Error, field: &str, key: &str) -> Error {
        match error {
            Error::Invalid {
                key: named,
                allowed,
                ..
            } if named == key && allowed.starts_with("unknown key") => {
                Error::invalid(self.origin_of(field), field, key, allowed)
            }
            other => other,
        }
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
        let written = self
            .writer_of(key)
            .map(|(origin, text)| match locate_key(text, key) {
                Some(line) => format!("{origin}, line {line}"),
                None => origin.clone(),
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

    /// Whether a file or an override gives `key`.
    pub fn is_given(&self, key: &str) -> bool {
        lookup(&self.table, key).is_some()
    }

    /// The value at `key` as written, for messages (`(missing)` when absent).
    pub fn value_text(&self, key: &str) -> String {
        lookup(&self.table, key).map_or_else(|| "(missing)".to_string(), format_value)
    }

    /// The directory of the problem file, against which the files it names are read.
    pub(super) fn directory(&self) -> PathBuf {
        Path::new(&self.origin)
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default()
    }

    /// The file (origin, text) whose value of `key` the problem takes: the first of the named
    /// file and the files it extends that writes it, found by parsing rather than line by
    /// line, so that a header with a comment or a dotted key still names its file. `None` for
    /// a key no file writes.
    fn writer_of(&self, key: &str) -> Option<&(String, String)> {
        self.sources.iter().find(|(origin, text)| {
            parse_table(text, origin).is_ok_and(|table| lookup(&table, key).is_some())
        })
    }

    /// The directory a path written at `key` is relative to: that of the file that writes
    /// it, which may be one the problem extends (so that a problem extending
    /// `problems/ross-rotor.toml` from elsewhere finds its ROSS file), or the problem's own
    /// for a path given as an override.
    pub(super) fn directory_of(&self, key: &str) -> PathBuf {
        let overridden = self.overrides.iter().any(|(k, _)| k == key);
        match self.writer_of(key) {
            Some((origin, _)) if !overridden => Path::new(origin)
                .parent()
                .map(Path::to_path_buf)
                .unwrap_or_default(),
            _ => self.directory(),
        }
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
            // Named where its table is written: a line of a file, or the `--set` that gave it.
            let origin = if key.is_empty() || key == "." {
                self.origin.clone()
            } else {
                self.origin_of(key)
            };
            let allowed = if origin.starts_with("--") {
                format!("this key is required: add it to the table that {origin} gives")
            } else {
                "this key is required: add it to the problem file".to_string()
            };
            return Error::invalid(origin, &full_key, "(missing)", allowed);
        }
        self.invalid(key, plain_type_error(message.trim()))
    }
}

/// Why a buffer key is refused on a machine without a buffer.
const NO_BUFFER_IGNORES: &str = "changes nothing: with model.buffer = \"none\" the machine \
     has no buffer; remove it, or set model.buffer = \"elastic\"";

/// Whether `key` is a key of a buffer: `buffer.*`, or a bearing plane's
/// `two_plane.<p>.buffer.*` or `flexible.<p>.buffer.*`.
fn is_buffer_key(key: &str) -> bool {
    let parts = key_parts(key);
    parts.first() == Some(&"buffer")
        || (parts.len() > 2
            && (parts[0] == "two_plane" || parts[0] == "flexible")
            && parts[2] == "buffer")
}

#[cfg(test)]
mod tests;
