//! The shorthand options (`--kf`, `--cf`, `--rpm`, `--duration`) and how they apply to a
//! problem, and the design a verifying command is given.

use crate::problem::keys::{BUFFER_DAMPING, BUFFER_STIFFNESS, ROTOR_SPEED, SIMULATION_DURATION};
use crate::problem::{compact_number, ProblemDoc};
use crate::{Error, Result};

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
    /// The shorthands given by their Python keywords (`kf`, ...); the keyword that is not one
    /// as the error.
    pub fn from_keywords(given: &[(String, f64)]) -> std::result::Result<Shorthands, String> {
        let mut values = [None; SHORTHANDS.len()];
        for (name, value) in given {
            let i = SHORTHANDS
                .iter()
                .position(|(n, ..)| n == name)
                .ok_or_else(|| name.clone())?;
            values[i] = Some(*value);
        }
        let [kf, cf, rpm, duration] = values;
        Ok(Shorthands {
            kf,
            cf,
            rpm,
            duration,
        })
    }

    /// Sets each given value's key in `doc`, errors naming its option. `doc`'s overrides
    /// (`--set`, Python's `load` and `with_`) come first: a shorthand for a key one of them
    /// already set is refused (exit 2) rather than either value silently winning, so that the
    /// command line and Python cannot disagree on which one a drop used.
    pub fn apply(&self, doc: &mut ProblemDoc) -> Result<()> {
        let values = [self.kf, self.cf, self.rpm, self.duration];
        for (value, (_, key, option)) in values.into_iter().zip(SHORTHANDS) {
            let Some(v) = value else { continue };
            if let Some((_, origin)) = doc.overridden().find(|(k, _)| *k == key) {
                return Err(Error::invalid(
                    option,
                    key,
                    compact_number(v),
                    format!(
                        "one value per key: {key} is already overridden (by {origin}); give \
                         it either as {option} or as an override, not both"
                    ),
                ));
            }
            doc.set_f64(key, v, option)?;
        }
        Ok(())
    }

    /// The design a verifying command (`uncertainty`) is given: `--kf` and `--cf` name the
    /// design to verify, not overrides of the study's design variables.
    pub fn design(&self) -> [(&'static str, Option<f64>); 2] {
        [(BUFFER_STIFFNESS, self.kf), (BUFFER_DAMPING, self.cf)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> ProblemDoc {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper.toml");
        ProblemDoc::load(&path).unwrap()
    }

    #[test]
    fn a_shorthand_of_an_overridden_key_is_refused_and_of_another_key_applies() {
        let kf = Shorthands {
            kf: Some(2e6),
            ..Shorthands::default()
        };
        let mut doc = paper();
        doc.set_assignment("buffer.stiffness_n_per_m=3e6").unwrap();
        let err = kf.apply(&mut doc).unwrap_err();
        assert_eq!(err.exit_code(), 2, "{err}");
        let mut doc = paper();
        doc.set_assignment("buffer.damping_n_s_per_m=3000").unwrap();
        kf.apply(&mut doc).unwrap();
        let p = doc.resolve().unwrap();
        assert_eq!(p.buffer.stiffness_n_per_m, 2e6);
        assert_eq!(p.buffer.damping_n_s_per_m, 3000.0);
    }

    #[test]
    fn python_keywords_map_onto_the_shorthands() {
        let given = [("cf".to_string(), 5.0), ("rpm".to_string(), 100.0)];
        let s = Shorthands::from_keywords(&given).unwrap();
        assert_eq!((s.kf, s.cf, s.rpm), (None, Some(5.0), Some(100.0)));
        let bad = [("speed".to_string(), 1.0)];
        assert_eq!(Shorthands::from_keywords(&bad), Err("speed".to_string()));
    }
}
