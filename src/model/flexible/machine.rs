//! The natural frequencies of a problem's flexible rotor (docs/model.md, "Flexible rotor",
//! "Modes"): the levitated rotor on its AMBs, and the same with each plane's sleeve hung on
//! its buffer.

use serde::Serialize;

use super::assembly::LinearSystem;
use super::levitated::{problem_sleeves, with_sleeves};
use super::modes::{lateral_deflection, shaped_modes, Mode};
use super::support::rotor_system;
use crate::problem::Problem;
use crate::{Error, Result};

/// The modes of a problem's rotor at one spin speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProblemModes {
    /// Spin speed (rpm).
    pub speed_rpm: f64,
    /// The levitated rotor on its AMBs, without sleeves and buffers, ascending.
    pub modes: Vec<Mode>,
    /// The same with each catcher-bearing plane's sleeve on its buffer (or, without a
    /// buffer, merged into the rotor at its node), ascending.
    pub system_modes: Vec<Mode>,
}

/// What `model.rotor` must be for `modes`, and where a rigid rotor's frequencies are instead.
pub const MODES_NEED_FLEXIBLE: &str = "\"flexible\": the modes are computed for the \
    finite-element rotor; the rigid rotors' whirl frequencies are in docs/model.md's closed forms";

/// The modes of `problem`'s flexible rotor at its `rotor.speed_rpm`.
pub fn problem_modes(problem: &Problem) -> Result<ProblemModes> {
    let Some(machine) = &problem.flexible else {
        return Err(Error::invalid(
            "the problem",
            "model.rotor",
            format!("{:?}", problem.model.rotor.name()),
            MODES_NEED_FLEXIBLE,
        ));
    };
    let spin = problem.spin_speed_rad_per_s();
    let levitated = rotor_system(&machine.rotor, spin);
    let system = with_sleeves(&levitated, &problem_sleeves(problem)?);
    let nodes = machine.rotor.node_count();
    let shaped = |system: &LinearSystem| -> Result<Vec<Mode>> {
        Ok(shaped_modes(system, spin)?
            .into_iter()
            .map(|(mode, shape)| Mode {
                shape: lateral_deflection(&shape, nodes),
                ..mode
            })
            .collect())
    };
    Ok(ProblemModes {
        speed_rpm: problem.rotor.speed_rpm,
        modes: shaped(&levitated)?,
        system_modes: shaped(&system)?,
    })
}

impl ProblemModes {
    /// The modes as a text table, one row per mode.
    pub fn table(&self) -> String {
        let mut out = format!("modes at {} rpm\n", self.speed_rpm);
        for (title, modes) in [
            ("rotor on its AMBs", &self.modes),
            ("with the sleeves on their buffers", &self.system_modes),
        ] {
            out.push_str(&format!(
                "\n{title}\n{:>4} {:>14} {:>14} {:>10}  whirl\n",
                "mode", "damped f (Hz)", "natural (Hz)", "damping ζ"
            ));
            for (i, mode) in modes.iter().enumerate() {
                out.push_str(&format!(
                    "{:>4} {:>14.4} {:>14.4} {:>10.4}  {}\n",
                    i + 1,
                    mode.frequency_hz,
                    mode.natural_frequency_hz,
                    // An undamped mode's ratio is rounding either side of 0: not "-0.0000".
                    if mode.damping_ratio.abs() < 5e-5 {
                        0.0
                    } else {
                        mode.damping_ratio
                    },
                    mode.whirl.name()
                ));
            }
        }
        out
    }
}
