//! The one error type of rotordrop: every failure a user can meet, with the data needed to act on it.

use std::path::PathBuf;

/// Every way a rotordrop command can fail.
///
/// Input errors (files, keys, options) exit with code 2; a simulation or result-store failure
/// exits with code 1.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// A file is not valid TOML, CSV or JSON, or a value has the wrong type.
    #[error("{origin}: {message}")]
    Parse {
        /// The file (or option) the text came from.
        origin: String,
        /// The parser's message, with line and column where known.
        message: String,
    },
    /// A key holds a value outside what is allowed, or is not a known key.
    #[error("{origin}: `{key}` = {value}: {allowed}")]
    Invalid {
        /// The file (or option) the value came from.
        origin: String,
        /// The key, as `section.key`.
        key: String,
        /// The offending value as written.
        value: String,
        /// What is allowed instead.
        allowed: String,
    },
    /// A drop simulation could not be carried to its end.
    #[error("simulation stopped at t = {time_s:.6e} s: {cause}")]
    Simulation {
        /// Simulated time at which the integration stopped (s).
        time_s: f64,
        /// Why it stopped.
        cause: String,
    },
    /// A results file is being written by another process.
    #[error(
        "{}: in use by {holder}; two processes must not write one results file: wait for it \
         to finish, or give this run another output file",
        path.display()
    )]
    Locked {
        /// The results file.
        path: PathBuf,
        /// Who holds it, as the holder wrote it (PID and host).
        holder: String,
    },
    /// Stored results cannot be used as asked (other problem, missing cases, bad rows).
    #[error("{origin}: {message}")]
    Results {
        /// The results file concerned.
        origin: String,
        /// What is wrong with it.
        message: String,
    },
}

impl Error {
    /// Process exit code for this error: 2 for bad input (files, keys, options), 1 for a run
    /// that failed or results that cannot be used.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Io { .. }
            | Error::Parse { .. }
            | Error::Invalid { .. }
            | Error::Locked { .. } => 2,
            Error::Simulation { .. } | Error::Results { .. } => 1,
        }
    }

    /// Shorthand for an [`Error::Invalid`].
    pub fn invalid(
        origin: impl Into<String>,
        key: impl Into<String>,
        value: impl std::fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        Error::Invalid {
            origin: origin.into(),
            key: key.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// Result with rotordrop's error type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
