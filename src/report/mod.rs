//! The report renders only: figures as SVG text from plain data, sections laid out from the
//! results [`crate::study::gather`] computes, and the page writer that puts figures, tables
//! and text into `index.html` and `report.md`. Nothing here simulates or analyses.
//!
//! Fonts: no font file is needed. plotters is built without `ttf` and `ab_glyph`, labels are
//! SVG `<text>` elements naming `sans-serif`, and the browser that opens the report lays them
//! out (details in `draw.rs`).

mod build;
mod colour;
mod draw;
mod figures;
mod map;
mod nan;
mod page;
mod sections;

pub use build::{build_report, ReportOutcome};
pub use colour::ColourScale;
pub use draw::format_number;
pub use figures::{
    render_convergence, render_orbit, render_time, ConvergenceFigure, ConvergenceTrace,
    OrbitFigure, OrbitSeries, TimeFigure, TimePanel, TimeSeries,
};
pub use map::{render_map, MapFigure, MapMarker, MapWindow};
pub use page::{render_html, render_markdown, write_report, Figure, Report, Section, Table};
