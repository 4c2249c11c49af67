//! Joining the results files of the shards of one sweep into one file.

use std::collections::HashMap;
use std::path::Path;

use super::grid::Case;
use super::store::{read_parsed, write_table, CellCheck, StoredRow};
use crate::lock::FileLock;
use crate::{Error, Result};

/// What a merge found.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeSummary {
    /// Rows written to the output.
    pub rows: usize,
    /// Rows dropped because an earlier input already held their case id.
    pub duplicates: usize,
    /// Of those, rows whose cells differed from the kept row (the first input wins).
    pub conflicts: usize,
    /// Expected cases no input holds, in case order (empty when no case list was given).
    pub missing: Vec<Case>,
}

/// Merges shard files into `output`, rows sorted by case index.
///
/// All inputs must share problem hash and columns. With `expected_cases`, rows that are not of a
/// case in that list are refused and the cases without a row are reported; with `check`, every
/// row's cells are checked as they are read; a case stored twice in one input is refused (in
/// two inputs, the first is kept). The output may be one of the inputs: it is replaced in
/// one step after every input has been read. The output's results lock is held throughout,
/// so that no other merge or sweep writes it meanwhile.
pub fn merge<P: AsRef<Path>>(
    inputs: &[P],
    output: &Path,
    expected_cases: Option<&[Case]>,
    check: Option<CellCheck>,
) -> Result<MergeSummary> {
    let _lock = FileLock::acquire(output)?;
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
    let (mut duplicates, mut conflicts) = (0, 0);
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
        for row in &parsed.table.rows {
            match position.get(&row.case_id) {
                Some(&kept) => {
                    duplicates += 1;
                    if rows[kept] != *row {
                        conflicts += 1;
                    }
                }
                None => {
                    position.insert(row.case_id.clone(), rows.len());
                    rows.push(row.clone());
                }
            }
        }
    }
    rows.sort_by_key(|row| row.index);
    write_table(output, &header, &rows)?;

    let missing = expected_cases
        .unwrap_or_default()
        .iter()
        .filter(|case| !position.contains_key(&case.id))
        .cloned()
        .collect();
    Ok(MergeSummary {
        rows: rows.len(),
        duplicates,
        conflicts,
        missing,
    })
}
