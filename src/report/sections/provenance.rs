//! The Provenance section: the inputs and results files the report was made from.

use std::path::Path;

use crate::report::{Section, Table};
use crate::study::Study;

pub(in crate::report) fn provenance_section(study: &Study, sweep: &Path, log: &Path) -> Section {
    Section {
        heading: "Provenance".into(),
        paragraphs: vec![],
        tables: vec![Table {
            full: None,
            caption: "Where the numbers come from. The study hash covers the machine, the \
                      scenarios, the objective and the design space: each log's name follows \
                      from it and from what the log holds, and a log of another study is \
                      refused."
                .into(),
            header: vec!["item".into(), "value".into()],
            rows: vec![
                vec!["problem file".into(), study.doc.origin().into()],
                vec!["sweep results".into(), sweep.display().to_string()],
                vec!["optimisation log".into(), log_text(study, log)],
                vec!["study hash".into(), study.design_hash()],
                vec!["rotordrop".into(), env!("CARGO_PKG_VERSION").into()],
            ],
        }],
        figures: vec![],
        warnings: vec![],
    }
}

/// The optimisation's log `log` as the report names it: a robust study's is its first round's,
/// the others beside it.
fn log_text(study: &Study, log: &Path) -> String {
    if study.is_robust() {
        format!(
            "{} (the first round of scenario generation; the later rounds', the screens' and \
             the verifications' logs are in the same directory)",
            log.display()
        )
    } else {
        log.display().to_string()
    }
}
