//! Joining the results files of the shards of one sweep into one file.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::grid::Case;
use super::store::{begin_table, read_parsed, write_table, CellCheck, StoredRow};
use crate::{files, Error, Result};

/// What a merge found.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeSummary {
    /// Rows written to the output.
    pub rows: usize,
    /// Rows dropped because an earlier input already held their case id with the same cells.
    pub duplicates: usize,
    /// Expected cases no input holds, in case order (empty when no case list was given).
    pub missing: Vec<Case>,
    /// Inputs whose last row was cut short (by a run killed mid-write) and left out.
    pub cut_short: Vec<PathBuf>,
}

impl std::fmt::Display for MergeSummary {
    /// `N rows (M duplicates dropped)`, and the inputs that ended in a row cut short.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} rows ({} duplicates dropped)",
            self.rows, self.duplicates
        )?;
        if !self.cut_short.is_empty() {
            let names: Vec<String> = self
                .cut_short
                .iter()
                .map(|p| p.display().to_string())
                .collect();
            write!(
                f,
                "; the last row of {} was cut short (a run killed while writing it) and is \
                 left out: resume that run to compute it",
                names.join(", ")
            )?;
        }
        Ok(())
    }
}

/// Cases named in a message about conflicting rows, at most.
const LISTED: usize = 10;

/// Merges shard files into `output`, rows sorted by case index.
///
/// All inputs must share problem hash and columns. With `expected_cases`, rows that are not of a
/// case in that list are refused and the cases without a row are reported; with `check`, every
/// row's cells are checked as they are read; a case stored twice in one input is refused, and
/// so are two inputs that hold one case with different numbers, or two case ids under one
/// case index (rows of different grids). The output may be one of the inputs: it is replaced in
/// one step after every input has been read. The output's results lock is held throughout,
/// so that no other merge or sweep writes it meanwhile.
pub fn merge<P: AsRef<Path>>(
    inputs: &[P],
    output: &Path,
    expected_cases: Option<&[Case]>,
    check: Option<CellCheck>,
) -> Result<MergeSummary> {
    // The output replaces what it names: were that an input, a merge that failed half-way
    // (or a hard link broken by the rename) would lose the input's rows.
    if let Some(input) = inputs
        .iter()
        .find(|input| files::same_file(input.as_ref(), output))
    {
        return Err(Error::Refused {
            path: output.to_path_buf(),
            reason: format!(
                "is the same file as the input `{}` (by name or through a link): merge into a \
                 new file, then rename it if it should take the input's place",
                input.as_ref().display()
            ),
        });
    }
    let output_file = begin_table(output)?;
    let tables = inputs
        .iter()
        .map(|input| read_parsed(input.as_ref(), check).map(|parsed| (input.as_ref(), parsed)))
        .collect::<Result<Vec<_>>>()?;
    let Some((first, first_table)) = tables.first() else {
        return Err(Error::Results {
            origin: output.display().to_string(),
            message: "no results files to merge".to_string(),
        });
    };
    let header = first_table.table.header.clone();

    let mut rows: Vec<StoredRow> = Vec::new();
    let mut position: HashMap<String, usize> = HashMap::new();
    let mut by_index: HashMap<usize, usize> = HashMap::new();
    let mut duplicates = 0;
    let mut conflicts = Vec::new();
    let mut cut_short = Vec::new();
    for (input, parsed) in &tables {
        let results = |message: String| Error::Results {
            origin: input.display().to_string(),
            message,
        };
        let (name, other_name) = (first.display().to_string(), input.display().to_string());
        if let Some(why) = header.mismatch(&name, &parsed.table.header, &other_name) {
            return Err(results(format!("cannot be merged: {why}")));
        }
        if let Some(cases) = expected_cases {
            parsed.check_cases(input, cases)?;
        }
        if parsed.cut_short {
            cut_short.push(input.to_path_buf());
        }
        for row in &parsed.table.rows {
            match position.get(&row.case_id) {
                Some(&kept) => {
                    duplicates += 1;
                    if rows[kept] != *row {
                        conflicts.push(format!("{} (in {})", row.case_id, input.display()));
                    }
                }
                None => {
                    if let Some(&other) = by_index.get(&row.index) {
                        return Err(results(format!(
                            "case index {} is case {} here but case {} in an earlier input: \
                             the files are of different grids",
                            row.index, row.case_id, rows[other].case_id
                        )));
                    }
                    by_index.insert(row.index, rows.len());
                    position.insert(row.case_id.clone(), rows.len());
                    rows.push(row.clone());
                }
            }
        }
    }
    if !conflicts.is_empty() {
        let more = conflicts.len().saturating_sub(LISTED);
        let listed = conflicts[..conflicts.len().min(LISTED)].join(", ");
        let more = if more > 0 {
            format!(" and {more} more")
        } else {
            String::new()
        };
        return Err(Error::Results {
            origin: output.display().to_string(),
            message: format!(
                "{} cases are stored with different numbers in two inputs, so the inputs \
                 disagree on them (one problem hash gives one row per case): {listed}{more}; \
                 nothing is written: find which run is wrong and leave its file out",
                conflicts.len()
            ),
        });
    }
    rows.sort_by_key(|row| row.index);
    write_table(output_file, &header, &rows)?;

    let missing = expected_cases
        .unwrap_or_default()
        .iter()
        .filter(|case| !position.contains_key(&case.id))
        .cloned()
        .collect();
    Ok(MergeSummary {
        rows: rows.len(),
        duplicates,
        missing,
        cut_short,
    })
}
