//! The report's rendering layer: figures as SVG text from plain data, and the page writer that
//! puts figures, tables and text into `index.html` and `report.md`.
//!
//! Everything here takes data the caller filled from simulation results and returns SVG strings
//! or files; nothing here runs a simulation. Fonts: see [`draw`]'s module comment (no font file
//! is needed; the viewer's browser lays out the text).

mod colour;
mod draw;
mod figures;
mod map;
mod page;

pub use colour::ColourScale;
pub use draw::format_number;
pub use figures::{
    render_convergence, render_orbit, render_time, ConvergenceFigure, ConvergenceTrace,
    OrbitFigure, OrbitSeries, TimeFigure, TimePanel, TimeSeries,
};
pub use map::{render_map, MapFigure, MapMarker, MapWindow};
pub use page::{render_html, render_markdown, write_report, Figure, Report, Section, Table};
