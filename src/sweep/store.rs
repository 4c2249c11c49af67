//! The results file of a sweep: a CSV that grows one flushed row per finished case and that a
//! re-run of the same command resumes.
//!
//! Layout: a comment line `# rotordrop sweep format=1 problem_hash=<hash> problem=<label>`, a CSV
//! header `case_id,<axis keys>,scenario,<columns>`, then one row per case in completion order.

use std::collections::{HashMap, HashSet};
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::grid::{check_label, Case, RESERVED_COLUMNS};
use crate::{files, Error, Result};

/// What the caller computed for one case: one cell per column, in column order.
///
/// Numbers should be written with `f64`'s `Display`, which reads back to the same value.
pub type Row = Vec<String>;

/// The caller's check of a stored row's cells against its columns, run on every row read back
/// on resume and merge: `Err` says what is wrong (which column, which value).
pub type CellCheck = fn(columns: &[String], cells: &[String]) -> std::result::Result<(), String>;

const MAGIC: &str = "# rotordrop sweep format=1 ";

/// The identity and columns of a results file; files agreeing on all but `problem` can be merged.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TableHeader {
    /// Hash of the problem the results belong to, as given by the caller.
    pub problem_hash: String,
    /// Where the problem came from (informative only: paths differ between machines).
    pub problem: String,
    /// The swept keys, in axis order.
    pub axis_keys: Vec<String>,
    /// The caller's result columns, in order.
    pub columns: Vec<String>,
}

impl TableHeader {
    /// A checked header: one-line names, a hash without blanks, no column named twice.
    pub fn new(
        problem_hash: &str,
        problem: &str,
        axis_keys: Vec<String>,
        columns: Vec<String>,
    ) -> Result<TableHeader> {
        if problem_hash.is_empty() || problem_hash.contains(char::is_whitespace) {
            return Err(Error::invalid(
                problem,
                "problem_hash",
                format!("{problem_hash:?}"),
                "a non-empty string without blanks",
            ));
        }
        if problem.contains(['\n', '\r']) {
            return Err(Error::invalid(
                "results header",
                "problem",
                format!("{problem:?}"),
                "a name on one line",
            ));
        }
        let mut seen: HashSet<&str> = RESERVED_COLUMNS.into_iter().collect();
        for name in axis_keys.iter().chain(&columns) {
            check_label(problem, "results column", name)?;
            if !seen.insert(name) {
                return Err(Error::invalid(
                    problem,
                    "results column",
                    name,
                    "a name not already used by case_id, scenario, an axis key or another column",
                ));
            }
        }
        Ok(TableHeader {
            problem_hash: problem_hash.to_string(),
            problem: problem.to_string(),
            axis_keys,
            columns,
        })
    }

    fn comment_line(&self) -> String {
        format!(
            "{MAGIC}problem_hash={} problem={}\n",
            self.problem_hash, self.problem
        )
    }

    fn csv_fields(&self) -> Vec<&str> {
        let mut fields = vec!["case_id"];
        fields.extend(self.axis_keys.iter().map(String::as_str));
        fields.push("scenario");
        fields.extend(self.columns.iter().map(String::as_str));
        fields
    }

    /// Why rows of `other` cannot stand beside rows of `self`, if they cannot, naming each by
    /// the given words.
    pub(crate) fn mismatch(
        &self,
        name: &str,
        other: &TableHeader,
        other_name: &str,
    ) -> Option<String> {
        if self.problem_hash != other.problem_hash {
            return Some(format!(
                "problem hash {} of {name} differs from problem hash {} of {other_name}",
                self.problem_hash, other.problem_hash
            ));
        }
        let (mine, theirs) = (self.csv_fields(), other.csv_fields());
        if mine != theirs {
            return Some(format!(
                "the columns of {name} differ from those of {other_name}: {} (a file written by \
                 another version of rotordrop, or for another problem)",
                column_difference(&mine, &theirs, name, other_name)
            ));
        }
        None
    }
}

/// The columns one header lacks against another, in words: what a reader needs to see in a
/// header of some 70 columns.
fn column_difference(mine: &[&str], theirs: &[&str], name: &str, other_name: &str) -> String {
    let missing: Vec<&str> = theirs
        .iter()
        .filter(|c| !mine.contains(c))
        .copied()
        .collect();
    let extra: Vec<&str> = mine
        .iter()
        .filter(|c| !theirs.contains(c))
        .copied()
        .collect();
    let list = |cs: &[&str]| format!("`{}`", cs.join("`, `"));
    match (missing.is_empty(), extra.is_empty()) {
        (true, true) => format!("the same {} columns in another order", mine.len()),
        (false, true) => format!("{name} lacks {}", list(&missing)),
        (true, false) => format!("{name} has {} that {other_name} lacks", list(&extra)),
        (false, false) => format!(
            "{name} lacks {} and has {} that {other_name} lacks",
            list(&missing),
            list(&extra)
        ),
    }
}

/// One row of a results file.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredRow {
    /// The case's index in the full case list.
    pub index: usize,
    /// The case's stable id.
    pub case_id: String,
    /// The grid values, in axis order.
    pub values: Vec<f64>,
    /// The scenario label.
    pub scenario: String,
    /// The caller's cells, in column order.
    pub cells: Row,
}

impl StoredRow {
    fn record(&self) -> Vec<String> {
        let mut record = Vec::with_capacity(self.values.len() + self.cells.len() + 2);
        record.push(self.case_id.clone());
        record.extend(self.values.iter().map(f64::to_string));
        record.push(self.scenario.clone());
        record.extend(self.cells.iter().cloned());
        record
    }
}

/// A whole results file, rows sorted by case index.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    /// The file's identity and columns.
    pub header: TableHeader,
    /// Its rows, sorted by case index (the file holds them in completion order).
    pub rows: Vec<StoredRow>,
}

/// Reads a results file; a final line cut short by an interrupted write is left out.
pub fn load(path: &Path) -> Result<SweepTable> {
    load_checked(path, None, None)
}

/// Reads a results file like [`load`], checking every row's cells with `check` and, with
/// `cases`, that each row is of one of them (its id, axis values and scenario); a bad row
/// (or a case stored twice) is a parse error naming the file and the line.
pub fn load_checked(
    path: &Path,
    check: Option<CellCheck>,
    cases: Option<&[Case]>,
) -> Result<SweepTable> {
    let parsed = read_parsed(path, check)?;
    if let Some(cases) = cases {
        parsed.check_cases(path, cases)?;
    }
    Ok(parsed.into_sorted())
}

/// Reads and parses a results file, every row's cells checked with `check`.
pub(crate) fn read_parsed(path: &Path, check: Option<CellCheck>) -> Result<Parsed> {
    let bytes = files::read(path, files::RESULTS_LIMIT_BYTES)?;
    parse(path, &bytes, check)
}

/// A results file as read, rows in file order.
pub(crate) struct Parsed {
    pub(crate) table: SweepTable,
    /// The line of each row, in the order of `table.rows`.
    lines: Vec<u64>,
    /// Length of the part of the file made of whole lines.
    complete_len: usize,
    /// Whether the file ends in a row cut short (by a run killed mid-write), left out above.
    pub(crate) cut_short: bool,
}

impl Parsed {
    /// Refuses a row that is not of one of `cases`, or whose axis values or scenario
    /// contradict its case, naming its line in `path`.
    pub(crate) fn check_cases(&self, path: &Path, cases: &[Case]) -> Result<()> {
        let by_id: HashMap<&str, &Case> = cases.iter().map(|c| (c.id.as_str(), c)).collect();
        let axis_keys = &self.table.header.axis_keys;
        for (row, line) in self.table.rows.iter().zip(&self.lines) {
            let bad = |what: String| bad_row(path, *line, &format!("case {} {what}", row.case_id));
            let Some(case) = by_id.get(row.case_id.as_str()) else {
                return Err(bad(format!(
                    "is not one of the {} cases of this sweep",
                    cases.len()
                )));
            };
            if let Some(what) = contradiction(case, axis_keys, row) {
                return Err(bad(what));
            }
        }
        Ok(())
    }

    /// The table, rows sorted by case index.
    pub(crate) fn into_sorted(mut self) -> SweepTable {
        self.table.rows.sort_by_key(|row| row.index);
        self.table
    }
}

/// The error of a bad row: bad input (exit code 2), naming the file and the line; the file is
/// not touched.
fn bad_row(path: &Path, line: u64, what: &str) -> Error {
    Error::Parse {
        origin: path.display().to_string(),
        message: format!(
            "line {line}: {what}; the file is left as it is: rerun the sweep into another file \
             (or remove this one) to regenerate its results"
        ),
    }
}

fn parse(path: &Path, bytes: &[u8], check: Option<CellCheck>) -> Result<Parsed> {
    let origin = path.display().to_string();
    let results = |message: String| Error::Results {
        origin: origin.clone(),
        message,
    };
    // Every cell is on one line (see `check_label` and `Store::append`), so whatever follows the
    // last newline can only be a row whose writing was interrupted.
    let complete_len = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let text = std::str::from_utf8(&bytes[..complete_len]).map_err(|e| Error::Parse {
        origin: origin.clone(),
        message: format!("not UTF-8 text: {e}"),
    })?;
    let (comment, body) = text.split_once('\n').unwrap_or((text, ""));
    let meta = comment.strip_prefix(MAGIC).ok_or_else(|| {
        results(format!(
            "not a rotordrop sweep results file (its first line is not `{}...`)",
            MAGIC.trim_end()
        ))
    })?;
    let (problem_hash, problem) = meta
        .strip_prefix("problem_hash=")
        .and_then(|m| m.split_once(" problem="))
        .ok_or_else(|| results(format!("unreadable first line `{comment}`")))?;

    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(body.as_bytes());
    let mut records = reader.records();
    let csv_error = |e: csv::Error| Error::Parse {
        origin: origin.clone(),
        message: e.to_string(),
    };
    let names = records
        .next()
        .ok_or_else(|| results("no CSV header after the first line".to_string()))?
        .map_err(csv_error)?;
    let names: Vec<&str> = names.iter().collect();
    let scenario_at = names.iter().position(|&n| n == "scenario");
    let (axis_keys, columns) = match (names.first(), scenario_at) {
        (Some(&"case_id"), Some(at)) => (&names[1..at], &names[at + 1..]),
        _ => {
            return Err(results(format!(
                "header `{}` is not `case_id,<axis keys>,scenario,<columns>`",
                names.join(",")
            )))
        }
    };
    let header = TableHeader {
        problem_hash: problem_hash.to_string(),
        problem: problem.to_string(),
        axis_keys: axis_keys.iter().map(|s| s.to_string()).collect(),
        columns: columns.iter().map(|s| s.to_string()).collect(),
    };

    let mut first_line: HashMap<String, u64> = HashMap::new();
    let mut rows = Vec::new();
    let mut lines = Vec::new();
    for record in records {
        let record = record.map_err(csv_error)?;
        // +1 for the comment line the CSV reader never saw.
        let line = record.position().map_or(0, |p| p.line() + 1);
        let bad = |what: String| bad_row(path, line, &what);
        if record.len() != names.len() {
            return Err(bad(format!(
                "{} fields where the header has {}",
                record.len(),
                names.len()
            )));
        }
        let case_id = &record[0];
        let index = case_id
            .split_once('-')
            .and_then(|(index, _)| index.parse().ok())
            .ok_or_else(|| bad(format!("case id `{case_id}` is not `<index>-<hash>`")))?;
        let values: Vec<f64> = (1..=axis_keys.len())
            .map(|i| {
                record[i]
                    .parse()
                    .map_err(|_| bad(format!("`{}` = `{}` is not a number", names[i], &record[i])))
            })
            .collect::<Result<_>>()?;
        let scenario = &record[axis_keys.len() + 1];
        if let Some(first) = first_line.insert(case_id.to_string(), line) {
            return Err(bad(format!(
                "case {case_id} is stored twice, first on line {first}"
            )));
        }
        let cells: Row = record
            .iter()
            .skip(axis_keys.len() + 2)
            .map(str::to_string)
            .collect();
        if let Some(check) = check {
            check(&header.columns, &cells).map_err(bad)?;
        }
        rows.push(StoredRow {
            index,
            case_id: case_id.to_string(),
            values,
            scenario: scenario.to_string(),
            cells,
        });
        lines.push(line);
    }
    Ok(Parsed {
        table: SweepTable { header, rows },
        lines,
        complete_len,
        cut_short: complete_len < bytes.len(),
    })
}

/// How a row's axis values (under `axis_keys`) or scenario contradict its case, if they do.
fn contradiction(case: &Case, axis_keys: &[String], row: &StoredRow) -> Option<String> {
    if !case.values.iter().map(|(key, _)| key).eq(axis_keys) {
        return Some(format!(
            "sweeps other keys than the file's columns {axis_keys:?}"
        ));
    }
    let differs = case
        .values
        .iter()
        .zip(&row.values)
        .find(|((_, v), w)| v != *w);
    if let Some(((key, v), w)) = differs {
        return Some(format!("has `{key}` = {v}, but the row says {w}"));
    }
    if case.scenario != row.scenario {
        return Some(format!(
            "is of scenario `{}`, but the row says `{}`",
            case.scenario, row.scenario
        ));
    }
    None
}

/// What every results file begins with, so that only a results file is ever replaced by one.
const RESULTS_KIND: files::Kind = files::Kind {
    name: "a rotordrop sweep results file",
    begins_with: MAGIC,
};

/// Begins replacing the results file `path`: refused unless it is missing, empty or a results
/// file; its lock is held until [`write_table`] is done.
pub(crate) fn begin_table(path: &Path) -> Result<files::Replacement> {
    files::Replacement::begin(path, RESULTS_KIND)
}

/// Writes a complete results file in one step: readers see the old file or the new one, never
/// a part.
pub(crate) fn write_table(
    output: files::Replacement,
    header: &TableHeader,
    rows: &[StoredRow],
) -> Result<()> {
    output.commit(|out| {
        out.write_all(header.comment_line().as_bytes())?;
        let mut writer = csv_writer(out);
        writer.write_record(header.csv_fields())?;
        for row in rows {
            writer.write_record(row.record())?;
        }
        writer.flush()
    })
}

fn csv_writer<W: Write>(file: W) -> csv::Writer<W> {
    csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(file)
}

fn io_error(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn csv_write_error(path: &Path, error: csv::Error) -> Error {
    match error.into_kind() {
        csv::ErrorKind::Io(source) => io_error(path, source),
        other => io_error(path, std::io::Error::other(format!("{other:?}"))),
    }
}

/// An open results file that rows are appended to, safe to share between threads.
pub struct Store {
    path: PathBuf,
    header: TableHeader,
    inner: Mutex<Appender>,
    _lock: files::FileLock,
}

struct Appender {
    writer: csv::Writer<File>,
    done: HashSet<String>,
}

impl Store {
    /// Opens `path` to resume it if it holds results of the same problem, or creates it.
    ///
    /// Refuses a file of another problem hash or other columns, with a row that `check`
    /// refuses, with a row that is not one of `cases` (when given) or with a case stored
    /// twice; drops an interrupted last row.
    pub fn open(
        path: &Path,
        header: TableHeader,
        check: Option<CellCheck>,
        cases: Option<&[Case]>,
    ) -> Result<Store> {
        let mut output = files::Exclusive::open(path)?;
        let existing = output.read_all(files::RESULTS_LIMIT_BYTES)?;
        let io = |source| io_error(path, source);
        let done = if existing.is_empty() {
            // Written in place, not renamed over: the lock is on this very file.
            output
                .file()
                .write_all(header.comment_line().as_bytes())
                .map_err(io)?;
            let mut writer = csv_writer(output.file());
            writer
                .write_record(header.csv_fields())
                .and_then(|()| writer.flush().map_err(csv::Error::from))
                .map_err(|e| csv_write_error(path, e))?;
            HashSet::new()
        } else {
            let parsed = parse(path, &existing, check)?;
            if let Some(why) =
                parsed
                    .table
                    .header
                    .mismatch("this file", &header, "the problem being run")
            {
                return Err(Error::Results {
                    origin: path.display().to_string(),
                    message: format!(
                        "holds other results: {why}; choose another output file or remove this one"
                    ),
                });
            }
            if let Some(cases) = cases {
                parsed.check_cases(path, cases)?;
            }
            if parsed.complete_len < existing.len() {
                output
                    .file()
                    .set_len(parsed.complete_len as u64)
                    .map_err(io)?;
            }
            parsed
                .table
                .rows
                .into_iter()
                .map(|row| row.case_id)
                .collect()
        };
        let (file, lock) = output.into_parts();
        Ok(Store {
            path: path.to_path_buf(),
            header,
            inner: Mutex::new(Appender {
                writer: csv_writer(file),
                done,
            }),
            _lock: lock,
        })
    }

    /// The file this store writes.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The header rows are checked against.
    pub fn header(&self) -> &TableHeader {
        &self.header
    }

    /// Whether a row for the case `case_id` is already in the file.
    pub fn is_done(&self, case_id: &str) -> Result<bool> {
        Ok(self.lock()?.done.contains(case_id))
    }

    /// Number of rows in the file.
    pub fn done_count(&self) -> Result<usize> {
        Ok(self.lock()?.done.len())
    }

    /// Appends the row of `case` and flushes it to the file.
    pub fn append(&self, case: &Case, cells: Row) -> Result<()> {
        let results = |message: String| Error::Results {
            origin: self.path.display().to_string(),
            message,
        };
        if !case
            .values
            .iter()
            .map(|(key, _)| key)
            .eq(&self.header.axis_keys)
        {
            return Err(results(format!(
                "{case} does not sweep the file's keys {:?}",
                self.header.axis_keys
            )));
        }
        if cells.len() != self.header.columns.len() {
            return Err(results(format!(
                "{case} has {} cells for {} columns",
                cells.len(),
                self.header.columns.len()
            )));
        }
        if let Some(cell) = cells.iter().find(|c| c.contains(['\n', '\r'])) {
            return Err(results(format!(
                "{case} has a cell with a line break: {cell:?}"
            )));
        }
        let row = StoredRow {
            index: case.index,
            case_id: case.id.clone(),
            values: case.values.iter().map(|&(_, v)| v).collect(),
            scenario: case.scenario.clone(),
            cells,
        };
        let mut appender = self.lock()?;
        if !appender.done.insert(row.case_id.clone()) {
            return Err(results(format!("{case} is already stored")));
        }
        appender
            .writer
            .write_record(row.record())
            .and_then(|()| appender.writer.flush().map_err(csv::Error::from))
            .map_err(|e| csv_write_error(&self.path, e))
    }

    fn lock(&self) -> Result<std::sync::MutexGuard<'_, Appender>> {
        // Poisoned only if a write panicked half-way; appending after it could break the CSV.
        self.inner.lock().map_err(|_| Error::Results {
            origin: self.path.display().to_string(),
            message: "an earlier write to this file failed; re-run to resume".to_string(),
        })
    }
}
