//! Which study sections each command reads: an override (`--set`, or a Python keyword) of a
//! section the command does not read would change nothing it computes, so it is refused
//! before anything runs, naming the commands that do read it.

use toml::Table;

use crate::problem::{ProblemDoc, STUDY_SECTIONS};
use crate::{Error, Result};

/// A command that reads a problem file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Command {
    /// One drop: the machine and the run only.
    Simulate,
    /// The `[sweep]` grid under every scenario, each case scored by the objective.
    Sweep,
    /// The search of the `[design]` space.
    Optimize,
    /// One design under the `[uncertainty]` distributions.
    Uncertainty,
    /// The design report: every analysis, so every section.
    Report,
}

impl Command {
    /// Every command, in the order messages list them.
    pub const ALL: [Command; 5] = [
        Command::Simulate,
        Command::Sweep,
        Command::Optimize,
        Command::Uncertainty,
        Command::Report,
    ];

    /// The command's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Command::Simulate => "simulate",
            Command::Sweep => "sweep",
            Command::Optimize => "optimize",
            Command::Uncertainty => "uncertainty",
            Command::Report => "report",
        }
    }

    /// The study sections this command reads from `table` (the problem with its overrides),
    /// beyond the machine's, which every command reads.
    ///
    /// A sweep scores its cases (objective) but never looks at the design space; an
    /// optimisation reads `[uncertainty]` only for a reliability bound
    /// (`uncertainty.max_failure_probability`); the uncertainty study takes the design
    /// variables' keys but no optimiser and no grid.
    pub fn reads(self, table: &Table) -> Vec<&'static str> {
        match self {
            Command::Simulate => vec![],
            Command::Sweep => vec!["objective", "scenarios", "sweep"],
            Command::Optimize => {
                let reliability = table
                    .get("uncertainty")
                    .and_then(|u| u.get("max_failure_probability"))
                    .is_some();
                let mut sections = vec!["objective", "design", "scenarios", "optimise"];
                sections.extend(reliability.then_some("uncertainty"));
                sections
            }
            Command::Uncertainty => vec!["objective", "design", "scenarios", "uncertainty"],
            Command::Report => STUDY_SECTIONS.to_vec(),
        }
    }
}

/// Refuses an override of a study key in a section `command` does not read in `doc`: the
/// value would be silently ignored. The message names the commands that read that section.
pub fn refuse_unread_overrides(doc: &ProblemDoc, command: Command) -> Result<()> {
    let reads = command.reads(doc.table());
    for (key, origin) in doc.overridden() {
        let section = key.split('.').next().unwrap_or(key);
        if !STUDY_SECTIONS.contains(&section) || reads.contains(&section) {
            continue;
        }
        let readers: Vec<&str> = Command::ALL
            .iter()
            .filter(|c| c.reads(doc.table()).contains(&section))
            .map(|c| c.name())
            .collect();
        let what = match command {
            Command::Simulate => "`simulate` runs one drop and reads no study section".to_string(),
            _ => format!(
                "`{}` reads the machine's sections and of the study's only {}",
                command.name(),
                reads.join(", ")
            ),
        };
        let conditional = match (command, section) {
            (Command::Optimize, "uncertainty") => {
                " (optimize reads it only with uncertainty.max_failure_probability)"
            }
            _ => "",
        };
        return Err(Error::invalid(
            origin,
            key,
            doc.value_text(key),
            format!(
                "{what}, so this value would be ignored; [{section}] is read by {}{conditional}",
                readers.join(", ")
            ),
        ));
    }
    Ok(())
}

/// Refuses an override that `modes` would ignore: it computes the natural frequencies of the
/// machine alone, so a study section or `[simulation]` changes nothing it prints.
pub fn refuse_overrides_modes_ignores(doc: &ProblemDoc) -> Result<()> {
    for (key, origin) in doc.overridden() {
        let section = key.split('.').next().unwrap_or(key);
        if STUDY_SECTIONS.contains(&section) || section == "simulation" {
            return Err(Error::invalid(
                origin,
                key,
                doc.value_text(key),
                format!(
                    "`modes` computes the natural frequencies of the machine alone and reads no \
                     [{section}], so this value would be ignored"
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_study_section_is_read_by_some_command_and_simulate_reads_none() {
        let table = Table::new();
        assert!(Command::Simulate.reads(&table).is_empty());
        for section in STUDY_SECTIONS {
            assert!(
                Command::ALL
                    .iter()
                    .any(|c| c.reads(&table).contains(&section)),
                "{section}"
            );
        }
    }

    #[test]
    fn optimize_reads_uncertainty_only_for_a_reliability_bound() {
        let plain: Table = "[uncertainty]\nsamples = 8\n".parse().unwrap();
        assert!(!Command::Optimize.reads(&plain).contains(&"uncertainty"));
        let bounded: Table = "[uncertainty]\nmax_failure_probability = 0.01\n"
            .parse()
            .unwrap();
        assert!(Command::Optimize.reads(&bounded).contains(&"uncertainty"));
    }
}
