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
            caption: "Where the numbers come from.".into(),
            header: vec!["item".into(), "value".into()],
            rows: vec![
                vec!["problem file".into(), study.doc.origin().into()],
                vec![
                    "sweep results (hash)".into(),
                    format!("{} ({})", sweep.display(), study.sweep_hash()),
                ],
                vec![
                    "optimisation log (hash)".into(),
                    format!("{} ({})", log.display(), study.design_hash()),
                ],
                vec!["rotordrop".into(), env!("CARGO_PKG_VERSION").into()],
            ],
        }],
        figures: vec![],
        warnings: vec![],
    }
}
