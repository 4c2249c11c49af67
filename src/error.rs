//! The one error type of rotordrop: every failure a user can meet, with the data needed to act on it.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

/// Every way a rotordrop command can fail.
///
/// Input errors (files, keys, options, unusable results files) exit with code 2; a
/// simulation or optimiser failure, or a broken check of rotordrop's own making, exits with
/// code 1.
/// [`Error::Invalid`] means bad input only, [`Error::Internal`] a fault of rotordrop.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    #[error("{}: {}", path.display(), os_text(source))]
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
    #[error("{origin}: `{}` = {}: {allowed}", shortened(key), shortened(value))]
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
    #[error("simulation stopped at t = {time:.6e} s: {0}", time = .0.time_s())]
    Simulation(StopCause),
    /// An optimiser stopped for a reason of its own, not for the budget or an input.
    #[error("the {method} optimiser stopped: {message}")]
    Optimiser {
        /// The method that stopped.
        method: String,
        /// What it said.
        message: String,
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
    /// A file rotordrop was asked to read or write is one it must not touch: not a regular
    /// file, too large, or a file that rotordrop did not write.
    #[error("{}: {reason}", path.display())]
    Refused {
        /// The file as it was named.
        path: PathBuf,
        /// Why it is refused, and what to do instead.
        reason: String,
    },
    /// The caller asked a run to stop (Ctrl-C in Python, a progress callback that raised);
    /// what was finished is stored, and running again resumes.
    #[error("stopped on request; the finished cases are stored, and running again resumes")]
    Stopped,
    /// A check of what rotordrop itself built failed (a figure's data, a page's ids or
    /// tables): a fault of rotordrop, never of its input.
    #[error(
        "internal error (a fault of rotordrop, not of its input): {origin}: `{key}` = \
         {value}: {expected}"
    )]
    Internal {
        /// The part that was built wrong.
        origin: String,
        /// The field that failed its check.
        key: String,
        /// The value it held.
        value: String,
        /// What it should have held.
        expected: String,
    },
    /// Stored results cannot be used as asked (other problem, missing cases, bad rows): the
    /// results file is an input of the command, so this is bad input.
    #[error("{origin}: {message}")]
    Results {
        /// The results file concerned.
        origin: String,
        /// What is wrong with it.
        message: String,
    },
}

/// What the operating system said, without its error number: "No such file or directory",
/// not "No such file or directory (os error 2)".
pub(crate) fn os_text(source: &std::io::Error) -> String {
    let text = source.to_string();
    match (source.raw_os_error(), text.rfind(" (os error ")) {
        (Some(_), Some(at)) if text.ends_with(')') => text[..at].to_string(),
        _ => text,
    }
}

/// Longest key or value echoed whole in a message, in characters.
const ECHO_CHARS: usize = 120;

/// `text` as a message echoes it: whole if short, else its beginning and its length, so that a
/// key or value of a megabyte cannot make a megabyte of message.
fn shortened(text: &str) -> String {
    let count = text.chars().count();
    if count <= ECHO_CHARS {
        return text.to_string();
    }
    let head: String = text.chars().take(ECHO_CHARS / 2).collect();
    format!("{head}... ({count} characters)")
}

impl Error {
    /// Process exit code for this error: 2 for bad input (files, keys, options, and results
    /// files or logs given to a command that cannot use them, which are inputs too), 1 for a
    /// run that failed or an internal fault.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Io { .. }
            | Error::Parse { .. }
            | Error::Invalid { .. }
            | Error::Locked { .. }
            | Error::Refused { .. }
            | Error::Results { .. } => 2,
            Error::Simulation(_)
            | Error::Optimiser { .. }
            | Error::Internal { .. }
            | Error::Stopped => 1,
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

    /// This error with an [`Error::Invalid`]'s origin, key and allowed values amended by
    /// `amend`, in place; any other error as it is.
    pub fn amend_invalid(
        mut self,
        amend: impl FnOnce(&mut String, &mut String, &mut String),
    ) -> Self {
        if let Error::Invalid {
            origin,
            key,
            allowed,
            ..
        } = &mut self
        {
            amend(origin, key, allowed);
        }
        self
    }

    /// Shorthand for an [`Error::Internal`].
    pub fn internal(
        origin: impl Into<String>,
        key: impl Into<String>,
        value: impl std::fmt::Display,
        expected: impl Into<String>,
    ) -> Self {
        Error::Internal {
            origin: origin.into(),
            key: key.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }
}

/// Why a drop simulation stopped before its end, with the numbers that say so. Raised by the
/// integrator (step control) and the simulation (divergence); never an input error.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum StopCause {
    /// A rejected step had to shrink below the step floor.
    #[error(
        "step size collapsed to {h:.3e} s, below simulation.min_step_s = {h_min:.3e} s \
         (error norm {error_norm:.3e})"
    )]
    StepCollapsed {
        /// Time reached (s).
        t: f64,
        /// The step the controller asked for (s).
        h: f64,
        /// The step floor, `simulation.min_step_s` (s).
        h_min: f64,
        /// Scaled error norm of the rejected step (1 = at tolerance).
        error_norm: f64,
    },
    /// A contact penetrated so deep that the run has left any physical meaning.
    #[error(
        "diverged: contact penetration {penetration_m:.3e} m exceeds the limit {limit_m:.3e} m"
    )]
    Diverged {
        /// Time reached (s).
        t: f64,
        /// The penetration (m).
        penetration_m: f64,
        /// The deepest penetration allowed (m).
        limit_m: f64,
    },
    /// The step budget ran out before the end of the drop.
    #[error(
        "step budget of {max_steps} steps exceeded (simulation.max_steps); last step {h:.3e} s"
    )]
    StepBudget {
        /// Time reached (s).
        t: f64,
        /// Accepted plus rejected steps allowed, `simulation.max_steps`.
        max_steps: u64,
        /// The last step size (s).
        h: f64,
    },
    /// The state became NaN or infinite, and no smaller step could cure it.
    #[error(
        "the state became non-finite (NaN or infinity) and the step size collapsed to {h:.3e} s"
    )]
    NonFinite {
        /// Time reached (s).
        t: f64,
        /// The step size it collapsed to (s).
        h: f64,
    },
    /// A spin-down to rest (`simulation.until = "rest"`) ran out of time still turning.
    #[error(
        "the rotor still turns at {speed_rpm:.0} rpm, above simulation.rest_speed_rpm, after \
         the longest spin-down allowed"
    )]
    NoRest {
        /// Time reached (s).
        t: f64,
        /// The rotor speed then (rpm).
        speed_rpm: f64,
    },
}

impl StopCause {
    /// Simulated time at which the run stopped (s).
    pub fn time_s(&self) -> f64 {
        match *self {
            StopCause::StepCollapsed { t, .. }
            | StopCause::Diverged { t, .. }
            | StopCause::StepBudget { t, .. }
            | StopCause::NonFinite { t, .. }
            | StopCause::NoRest { t, .. } => t,
        }
    }
}

/// Result with rotordrop's error type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
