//! `modes`: a flexible rotor's natural frequencies, on its AMBs and with its sleeves on their
//! buffers.

use serde::Serialize;

use super::problem::unread;
use super::{Plain, ProblemRequest};
use crate::model::flexible::{self, ProblemModes};
use crate::study;
use crate::Result;

/// Compute the modes of a problem's flexible rotor at its spin speed.
#[derive(Debug, Clone)]
pub struct ModesRequest {
    /// The problem and its shorthand options (`rpm` sets the spin speed).
    pub problem: ProblemRequest,
}

/// The modes; serialised as `modes --json` prints them (frequencies in Hz).
#[derive(Debug, Clone, Serialize)]
#[serde(transparent)]
pub struct ModesResponse {
    /// The modes at the spin speed.
    pub modes: ProblemModes,
}

impl ModesRequest {
    /// Computes the modes, refusing what `modes` would ignore: a drop's duration, and
    /// overrides of the sections it never reads.
    pub fn run(&self) -> Result<ModesResponse> {
        if let Some(duration) = self.problem.shorthands.duration {
            return Err(unread("modes", "--duration", duration, "simulates no drop"));
        }
        let doc = self.problem.resolved_doc()?;
        study::refuse_overrides_modes_ignores(&doc)?;
        let problem = doc.resolve()?;
        doc.refuse_idle_overrides(&problem)?;
        if problem.flexible.is_none() {
            // Named here, where the file that sets the rotor is known.
            return Err(doc.invalid("model.rotor", flexible::MODES_NEED_FLEXIBLE));
        }
        Ok(ModesResponse {
            modes: flexible::problem_modes(&problem)?,
        })
    }
}

impl Plain for ModesResponse {
    fn plain(&self) -> String {
        self.modes.table()
    }
}
