//! How each front-end names a request's parameters, so that an error names the parameter as
//! its user typed it: `--kf` on the command line, `kf=` in Python.

use crate::Error;

/// Each parameter of a request as the command line spells it and as Python does. The library
/// names the command line's spelling in its errors; [`Front::speak`] gives Python's.
pub const PARAMETERS: [(&str, &str); 16] = [
    ("--kf", "kf="),
    ("--cf", "cf="),
    ("--rpm", "rpm="),
    ("--duration", "duration="),
    // Python's overrides are the keys of `load`'s and `with_`'s mapping.
    ("--set", "overrides"),
    ("--results", "results="),
    ("--out", "out="),
    ("--trace", "trace="),
    ("--log", "log="),
    ("--shard-count", "shard_count="),
    ("--shard", "shard="),
    ("--samples", "samples="),
    ("--method", "method="),
    ("--seed", "seed="),
    ("--max-evals", "max_evals="),
    ("--threads", "threads="),
];

/// The front-end a request came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Front {
    /// The command line: options as `--kf`.
    Cli,
    /// The Python binding: keyword arguments as `kf=`.
    Python,
}

impl Front {
    /// `error` with every parameter named as this front-end spells it; the command line's
    /// messages are the library's, unchanged.
    pub fn speak(self, error: Error) -> Error {
        if self == Front::Cli {
            return error;
        }
        match error {
            Error::Invalid {
                origin,
                key,
                value,
                allowed,
            } => Error::Invalid {
                origin: respelt(&origin),
                key: respelt(&key),
                value,
                allowed: respelt(&allowed),
            },
            Error::Parse { origin, message } => Error::Parse {
                origin: respelt(&origin),
                message: respelt(&message),
            },
            Error::Results { origin, message } => Error::Results {
                origin: respelt(&origin),
                message: respelt(&message),
            },
            other => other,
        }
    }
}

/// `text` with each command-line option in it replaced by its Python spelling. An option is
/// matched whole: `--shard` is not the start of `--shard-count`.
fn respelt(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    'scan: while let Some(at) = rest.find("--") {
        out.push_str(&rest[..at]);
        rest = &rest[at..];
        for (cli, python) in PARAMETERS {
            let whole = rest.strip_prefix(cli).is_some_and(|after| {
                !after
                    .chars()
                    .next()
                    .is_some_and(|c| c.is_ascii_alphanumeric() || c == '-')
            });
            if whole {
                out.push_str(python);
                rest = &rest[cli.len()..];
                continue 'scan;
            }
        }
        out.push_str("--");
        rest = &rest[2..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn python_names_each_option_by_its_keyword_and_the_command_line_keeps_its_own() {
        let error = || {
            Error::invalid(
                "--shard",
                "--shard",
                "3/2",
                "give it as --shard I/N, or --shard-count N with --set-like --kf",
            )
        };
        assert_eq!(
            Front::Python.speak(error()).to_string(),
            "shard=: `shard=` = 3/2: give it as shard= I/N, or shard_count= N with --set-like kf="
        );
        assert_eq!(Front::Cli.speak(error()).to_string(), error().to_string());
    }

    #[test]
    fn every_option_has_one_python_spelling_without_dashes() {
        for (i, (cli, python)) in PARAMETERS.iter().enumerate() {
            assert!(cli.starts_with("--") && !python.contains("--"), "{cli}");
            assert!(PARAMETERS[..i].iter().all(|(c, _)| c != cli), "{cli} twice");
        }
    }
}
