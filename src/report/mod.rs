//! The report renders only: figures as SVG text from plain data, sections laid out from the
//! results [`crate::study::gather`] computes, and the page writer that puts figures, tables
//! and text into `index.html` and `report.md`. Nothing here simulates or analyses.
//!
//! Fonts: no font file is needed. plotters is built without `ttf` and `ab_glyph`, labels are
//! SVG `<text>` elements naming `sans-serif`, and the browser that opens the report lays them
//! out (details in `draw.rs`).

mod build;
mod figures;
mod nan;
mod page;
mod sections;

pub use build::{build_report, ReportOutcome};
pub use figures::colour::ColourScale;
pub use figures::convergence::{render_convergence, ConvergenceFigure, ConvergenceTrace};
pub use figures::draw::format_number;
pub use figures::map::{render_map, MapAxis, MapFigure, MapMarker, MapWindow};
pub use figures::orbit::{render_orbit, OrbitFigure, OrbitSeries};
pub use figures::time::{render_time, TimeFigure, TimePanel, TimeSeries};
pub use page::{
    render_html, render_markdown, write_report, DataFile, Figure, Report, Section, Table,
};
pub use sections::uncertainty::{
    render_sensitivity_bars, uncertainty_table, SensitivityBar, SensitivityBars,
};
