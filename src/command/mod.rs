//! What the command line and the Python binding share, so that the two front-ends cannot
//! drift apart: the shorthand options and how they apply to a problem, and the design a
//! verifying command is given.

use crate::problem::keys::{BUFFER_DAMPING, BUFFER_STIFFNESS, ROTOR_SPEED, SIMULATION_DURATION};
use crate::problem::ProblemDoc;
use crate::Result;

/// The shorthand options: Python keyword, problem key, and the command-line option named in
/// errors.
pub const SHORTHANDS: [(&str, &str, &str); 4] = [
    ("kf", BUFFER_STIFFNESS, "--kf"),
    ("cf", BUFFER_DAMPING, "--cf"),
    ("rpm", ROTOR_SPEED, "--rpm"),
    ("duration", SIMULATION_DURATION, "--duration"),
];

/// The shorthand values given, in the order of [`SHORTHANDS`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Shorthands {
    /// `--kf`: buffer stiffness (N/m).
    pub kf: Option<f64>,
    /// `--cf`: buffer damping (N s/m).
    pub cf: Option<f64>,
    /// `--rpm`: spin speed at the drop (rpm).
    pub rpm: Option<f64>,
    /// `--duration`: simulated time after the drop (s).
    pub duration: Option<f64>,
}

impl Shorthands {
    /// Sets each given value's key in `doc`, errors naming its option.
    pub fn apply(&self, doc: &mut ProblemDoc) -> Result<()> {
        let values = [self.kf, self.cf, self.rpm, self.duration];
        for (value, (_, key, option)) in values.into_iter().zip(SHORTHANDS) {
            if let Some(v) = value {
                doc.set_f64(key, v, option)?;
            }
        }
        Ok(())
    }

    /// The design a verifying command (`uncertainty`) is given: `--kf` and `--cf` name the
    /// design to verify, not overrides of the study's design variables.
    pub fn design(&self) -> [(&'static str, Option<f64>); 2] {
        [(BUFFER_STIFFNESS, self.kf), (BUFFER_DAMPING, self.cf)]
    }
}
