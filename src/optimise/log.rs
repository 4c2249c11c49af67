//! The append-only evaluation log: one JSON object per line, so that an interrupted run can be
//! resumed from everything it had evaluated.
//!
//! Points and objectives are stored with their exact bit patterns next to the readable numbers:
//! serde_json's default float parser is not always correctly rounded, and a resumed run must see
//! bit-for-bit the values the interrupted one saw, or it would leave the original path.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::evaluation::Evaluation;
use crate::{Error, Result};

/// Format version written in the header, so that a later layout is refused instead of misread.
const VERSION: u32 = 1;

/// The first line of a log.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Header {
    rotordrop_evaluation_log: u32,
    identity: String,
}

/// One evaluated point, with the caller's record `R`.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Line<R> {
    /// The point's place in the order of requests (0 first), the same in a resumed run.
    seq: u64,
    x: Vec<f64>,
    x_bits: Vec<String>,
    objective: f64,
    objective_bits: String,
    failed: Option<String>,
    record: R,
}

/// An evaluation read back from a log.
#[derive(Debug)]
pub(crate) struct Logged<R> {
    /// Its line in the log (1 is the header).
    pub(crate) line: usize,
    pub(crate) x: Vec<f64>,
    pub(crate) evaluation: Evaluation<R>,
}

/// An open log, positioned for appending.
#[derive(Debug)]
pub(crate) struct EvaluationLog {
    path: PathBuf,
    file: File,
    _lock: crate::files::FileLock,
}

impl EvaluationLog {
    /// Opens the log at `path` (creating it with a header if it is new) and returns the
    /// evaluations it already holds.
    ///
    /// A last line without its newline is what a run killed mid-write leaves: it is dropped from
    /// the file so that the next append starts on a fresh line.
    pub(crate) fn open<R: DeserializeOwned>(
        path: &Path,
        identity: &str,
    ) -> Result<(Self, Vec<Logged<R>>)> {
        let mut output = crate::files::Exclusive::open(path)?;
        let io = |source| Error::Io {
            path: path.to_path_buf(),
            source,
        };
        let bytes = output.read_all(crate::files::RESULTS_LIMIT_BYTES)?;
        let (mut file, lock) = output.into_parts();
        let complete = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let header = header_line(identity);

        let logged = if complete == 0 {
            // Only a header cut short may be overwritten: anything else is somebody's file.
            if !header.as_bytes().starts_with(&bytes) {
                return Err(Error::Results {
                    origin: path.display().to_string(),
                    message: "not a rotordrop evaluation log (no header line); \
                              choose another log file"
                        .into(),
                });
            }
            file.set_len(0).map_err(io)?;
            file.write_all(header.as_bytes()).map_err(io)?;
            Vec::new()
        } else {
            let logged = parse(path, &bytes[..complete], identity)?;
            if complete < bytes.len() {
                file.set_len(complete as u64).map_err(io)?;
            }
            logged
        };
        let log = EvaluationLog {
            path: path.to_path_buf(),
            file,
            _lock: lock,
        };
        Ok((log, logged))
    }

    /// Appends one evaluation as a single write, so that a kill can only cut the last line.
    pub(crate) fn append<R: Serialize>(
        &mut self,
        seq: u64,
        x: &[f64],
        evaluation: &Evaluation<R>,
    ) -> Result<()> {
        let line = Line {
            seq,
            x: x.to_vec(),
            x_bits: x.iter().map(|v| bits_text(*v)).collect(),
            objective: evaluation.objective,
            objective_bits: bits_text(evaluation.objective),
            failed: evaluation.failed.clone(),
            record: &evaluation.record,
        };
        let mut text = serde_json::to_string(&line).map_err(|e| Error::Parse {
            origin: self.path.display().to_string(),
            message: format!("cannot write evaluation {seq}: {e}"),
        })?;
        text.push('\n');
        self.file
            .write_all(text.as_bytes())
            .and_then(|()| self.file.flush())
            .map_err(|source| Error::Io {
                path: self.path.clone(),
                source,
            })
    }
}

/// The header line, newline included.
fn header_line(identity: &str) -> String {
    let header = Header {
        rotordrop_evaluation_log: VERSION,
        identity: identity.to_string(),
    };
    // A struct of an integer and a string always serialises.
    let mut text = serde_json::to_string(&header).unwrap_or_default();
    text.push('\n');
    text
}

/// Reads the complete lines of a log: the header, checked against `identity`, then evaluations.
fn parse<R: DeserializeOwned>(path: &Path, bytes: &[u8], identity: &str) -> Result<Vec<Logged<R>>> {
    let origin = path.display().to_string();
    let text = std::str::from_utf8(bytes).map_err(|e| Error::Parse {
        origin: origin.clone(),
        message: format!("evaluation log is not UTF-8: {e}"),
    })?;
    let mut lines = text.lines();
    let header: Header = lines
        .next()
        .and_then(|line| serde_json::from_str(line).ok())
        .ok_or_else(|| Error::Results {
            origin: origin.clone(),
            message: "not a rotordrop evaluation log (first line is not its header); \
                      choose another log file"
                .into(),
        })?;
    if header.rotordrop_evaluation_log != VERSION {
        return Err(Error::Results {
            origin,
            message: format!(
                "evaluation log format {} is not the supported format {VERSION}",
                header.rotordrop_evaluation_log
            ),
        });
    }
    if header.identity != identity {
        return Err(Error::Results {
            origin,
            message: format!(
                "evaluation log was written for problem `{}`, not for this problem `{identity}`; \
                 use another log file or delete this one",
                header.identity
            ),
        });
    }
    let mut seen = std::collections::HashSet::new();
    lines
        .enumerate()
        .filter(|(_, line)| !line.trim().is_empty())
        .map(|(index, line)| {
            let at = || format!("{origin}:{}", index + 2);
            let parsed: Line<R> = serde_json::from_str(line).map_err(|e| Error::Parse {
                origin: at(),
                message: format!(
                    "{e}; this line was not written by this version of rotordrop: delete the \
                     log (or pass another --log) to evaluate its designs again"
                ),
            })?;
            let bad = |message: String| Error::Parse {
                origin: at(),
                message,
            };
            let x = parsed
                .x_bits
                .iter()
                .map(|text| bits_value(text).ok_or_else(|| bad(format!("bad x_bits `{text}`"))))
                .collect::<Result<Vec<_>>>()?;
            let objective = bits_value(&parsed.objective_bits)
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(format!("bad objective_bits `{}`", parsed.objective_bits)))?;
            // The readable numbers are written from the same values as the bits.
            let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
            if !same(parsed.objective, objective)
                || parsed.x.len() != x.len()
                || !parsed.x.iter().zip(&x).all(|(a, b)| same(*a, *b))
            {
                return Err(bad(
                    "its numbers differ from their bit patterns (`x` from `x_bits` or \
                     `objective` from `objective_bits`): the line was edited; delete the log \
                     (or pass another --log) to evaluate its designs again"
                        .into(),
                ));
            }
            if !seen.insert(parsed.seq) {
                return Err(bad(format!(
                    "sequence number {} is logged twice: two runs wrote this log; delete it \
                     (or pass another --log) to evaluate its designs again",
                    parsed.seq
                )));
            }
            Ok(Logged {
                line: index + 2,
                x,
                evaluation: Evaluation {
                    objective,
                    record: parsed.record,
                    failed: parsed.failed,
                },
            })
        })
        .collect()
}

/// The bit pattern of `value` as 16 hex digits.
fn bits_text(value: f64) -> String {
    format!("{:016x}", value.to_bits())
}

/// The inverse of [`bits_text`].
fn bits_value(text: &str) -> Option<f64> {
    u64::from_str_radix(text, 16).ok().map(f64::from_bits)
}

#[cfg(test)]
mod tests {
    use super::*;

    type Record = serde_json::Value;

    fn evaluation(objective: f64) -> Evaluation<Record> {
        Evaluation::success(objective, serde_json::json!({ "k": 0.30000000000000004 }))
    }

    #[test]
    fn appended_evaluations_read_back_bit_for_bit() -> Result<()> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("log.jsonl");
        let x = [0.1 + 0.2, -0.0, 1e-300];
        {
            let (mut log, logged) = EvaluationLog::open::<Record>(&path, "p")?;
            assert!(logged.is_empty());
            log.append(7, &x, &evaluation(1.0 / 3.0))?;
        }
        let (_, logged) = EvaluationLog::open::<Record>(&path, "p")?;
        assert_eq!(logged.len(), 1);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&logged[0].x), bits(&x));
        assert_eq!(
            logged[0].evaluation.objective.to_bits(),
            (1.0f64 / 3.0).to_bits()
        );
        Ok(())
    }

    #[test]
    fn truncated_last_line_is_dropped_and_overwritten() -> Result<()> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("log.jsonl");
        {
            let (mut log, _) = EvaluationLog::open::<Record>(&path, "p")?;
            log.append(0, &[1.0], &evaluation(1.0))?;
            log.append(1, &[2.0], &evaluation(2.0))?;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let cut = text.len() - 20;
        std::fs::write(&path, &text[..cut]).unwrap();
        {
            let (mut log, logged) = EvaluationLog::open::<Record>(&path, "p")?;
            assert_eq!(logged.len(), 1);
            log.append(1, &[3.0], &evaluation(3.0))?;
        }
        let (_, logged) = EvaluationLog::open::<Record>(&path, "p")?;
        let xs: Vec<f64> = logged.iter().map(|l| l.x[0]).collect();
        assert_eq!(xs, [1.0, 3.0]);
        Ok(())
    }

    #[test]
    fn log_of_another_problem_is_refused() -> Result<()> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("log.jsonl");
        EvaluationLog::open::<Record>(&path, "problem-a")?;
        let err = EvaluationLog::open::<Record>(&path, "problem-b").unwrap_err();
        let text = err.to_string();
        assert!(matches!(err, Error::Results { .. }), "{err:?}");
        assert!(text.contains("log.jsonl"), "{text}");
        assert!(
            text.contains("problem-a") && text.contains("problem-b"),
            "{text}"
        );
        Ok(())
    }

    #[test]
    fn foreign_file_is_refused_and_left_alone() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("notes.txt");
        std::fs::write(&path, "my notes\nmore notes").unwrap();
        let err = EvaluationLog::open::<Record>(&path, "p").unwrap_err();
        assert!(matches!(err, Error::Results { .. }), "{err:?}");
        std::fs::write(dir.path().join("one-line.txt"), "no newline").unwrap();
        let err = EvaluationLog::open::<Record>(&dir.path().join("one-line.txt"), "p").unwrap_err();
        assert!(matches!(err, Error::Results { .. }), "{err:?}");
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "my notes\nmore notes"
        );
    }

    #[test]
    fn corrupt_complete_line_is_a_parse_error_with_line_number() -> Result<()> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("log.jsonl");
        EvaluationLog::open::<Record>(&path, "p")?;
        let mut text = std::fs::read_to_string(&path).unwrap();
        text.push_str("{\"seq\": oops}\n");
        std::fs::write(&path, text).unwrap();
        let err = EvaluationLog::open::<Record>(&path, "p").unwrap_err();
        assert!(matches!(err, Error::Parse { .. }), "{err:?}");
        assert!(err.to_string().contains("log.jsonl:2"), "{err}");
        Ok(())
    }
}
