//! The page writer: a small document model and its two renderings, a self-contained
//! `index.html` (inline SVG and CSS, no script, nothing fetched) and `report.md` with the figures
//! as SVG files beside it.

use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::{files, Error};

/// A whole report: a title and its sections, in reading order.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// Page title.
    pub title: String,
    /// Sections in order.
    pub sections: Vec<Section>,
}

/// One section: warnings first, then text, then figures with their tables beside them.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Section {
    /// Section heading.
    pub heading: String,
    /// Paragraphs of plain text (escaped in both the Markdown and the HTML).
    pub paragraphs: Vec<String>,
    /// Tables of numbers, shown beside the figures.
    pub tables: Vec<Table>,
    /// Figures, shown first.
    pub figures: Vec<Figure>,
    /// Things the reader must not miss (failed cases, results outside validity), shown on top.
    pub warnings: Vec<String>,
}

/// A table of already formatted cells.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Table {
    /// The whole set the table shows a part of, written as a CSV file beside the page and
    /// linked below the table.
    #[serde(default)]
    pub full: Option<DataFile>,
    /// Caption shown above the table.
    pub caption: String,
    /// Column headings, with units.
    pub header: Vec<String>,
    /// Rows, each with one cell per heading.
    pub rows: Vec<Vec<String>>,
}

/// A CSV file beside the page: the full set of scenarios a table shows only a part of, one a
/// row, its first column `scenario`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct DataFile {
    /// File name, unique in the report, of ASCII letters, digits, `-`, `_` and `.`, ending in
    /// `.csv`.
    pub name: String,
    /// What the file holds, for the link.
    pub description: String,
    /// Column names.
    pub header: Vec<String>,
    /// Rows of raw values, each with one cell per column.
    pub rows: Vec<Vec<String>>,
}

/// A figure: SVG text from one of the `render_*` functions.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Figure {
    /// Identifier, unique in the report, of ASCII letters, digits, `-` and `_`; names the file
    /// `figures/<id>.svg` and the HTML anchor `fig-<id>`.
    pub id: String,
    /// Caption shown below the figure.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

/// Checks that a report can be written into `dir` (a directory or nothing yet, its pages
/// missing or a report's own), so that one that could not be is refused before its study
/// runs; creates nothing.
pub fn check_report_dir(dir: &Path) -> crate::Result<()> {
    if !files::is_dir_or_missing(dir)? {
        return Ok(());
    }
    files::Replacement::begin(&dir.join("report.md"), MARKDOWN_KIND)?;
    files::Replacement::begin(&dir.join("index.html"), HTML_KIND).map(drop)
}

/// Writes `dir/index.html`, `dir/report.md` and `dir/figures/<id>.svg`, creating `dir` as
/// needed. Every file is written to a temporary name and renamed into place, and the pages come
/// last, so an interrupted run leaves either the previous page or the new one, never half of one.
pub fn write_report(report: &Report, dir: &Path) -> crate::Result<()> {
    validate(report)?;
    let figures_dir = dir.join("figures");
    files::create_dir(&figures_dir)?;
    for fig in report.sections.iter().flat_map(|s| &s.figures) {
        write_atomic(
            &figures_dir.join(format!("{}.svg", fig.id)),
            SVG_KIND,
            format!("<!-- rotordrop figure -->\n{}", svg_body(&fig.svg)).as_bytes(),
        )?;
    }
    for data in data_files(report) {
        write_atomic(&dir.join(&data.name), CSV_KIND, csv(data).as_bytes())?;
    }
    write_atomic(
        &dir.join("report.md"),
        MARKDOWN_KIND,
        render_markdown(report)?.as_bytes(),
    )?;
    write_atomic(
        &dir.join("index.html"),
        HTML_KIND,
        render_html(report)?.as_bytes(),
    )
}

/// The report as Markdown, with figures referenced as `figures/<id>.svg`.
pub fn render_markdown(report: &Report) -> crate::Result<String> {
    validate(report)?;
    let mut md = format!(
        "{}# {}\n",
        MARKDOWN_KIND.begins_with,
        md_line(&report.title)
    );
    let mut n = 0;
    for s in &report.sections {
        let _ = write!(md, "\n## {}\n", md_line(&s.heading));
        for w in &s.warnings {
            let _ = write!(md, "\n> **Warning:** {}\n", md_line(w));
        }
        for p in &s.paragraphs {
            let _ = write!(md, "\n{}\n", md_escape(p.trim()));
        }
        for f in &s.figures {
            n += 1;
            let caption = md_line(&f.caption);
            let _ = write!(
                md,
                "\n![{caption}](figures/{}.svg)\n\n*Figure {n}.* {caption}\n",
                f.id
            );
        }
        for t in &s.tables {
            let cells = |row: &[String]| {
                row.iter()
                    .map(|c| md_cell(c))
                    .collect::<Vec<_>>()
                    .join(" | ")
            };
            let _ = write!(
                md,
                "\n**{}**\n\n| {} |\n|",
                md_line(&t.caption),
                cells(&t.header)
            );
            md.push_str(&t.header.iter().map(|_| " --- |").collect::<String>());
            md.push('\n');
            for r in &t.rows {
                let _ = writeln!(md, "| {} |", cells(r));
            }
            if let Some(data) = &t.full {
                let _ = write!(
                    md,
                    "\n{}: [{}]({})\n",
                    md_line(&data.description),
                    md_escape(&data.name),
                    data.name
                );
            }
        }
    }
    Ok(md)
}

/// The report as one self-contained HTML page: inline CSS and SVG, no script, no external
/// resource, so it opens offline and can be mailed as a single file.
pub fn render_html(report: &Report) -> crate::Result<String> {
    validate(report)?;
    let title = escape(&report.title);
    let mut h = format!(
        "{}<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{title}</title>\n<style>{CSS}</style>\n</head>\n<body>\n<h1>{title}</h1>\n",
        HTML_KIND.begins_with
    );
    if report.sections.len() > 1 {
        h.push_str("<nav><ol>");
        for (i, s) in report.sections.iter().enumerate() {
            let _ = write!(
                h,
                "<li><a href=\"#section-{}\">{}</a></li>",
                i + 1,
                escape(&s.heading)
            );
        }
        h.push_str("</ol></nav>\n");
    }
    let mut n = 0;
    for (i, s) in report.sections.iter().enumerate() {
        let _ = write!(
            h,
            "<section id=\"section-{}\">\n<h2>{}</h2>\n",
            i + 1,
            escape(&s.heading)
        );
        for w in &s.warnings {
            let _ = writeln!(
                h,
                "<p class=\"warning\" role=\"note\"><strong>Warning:</strong> {}</p>",
                escape(w)
            );
        }
        for p in &s.paragraphs {
            let _ = writeln!(h, "<p>{}</p>", escape(p.trim()));
        }
        h.push_str("<div class=\"content\">\n");
        if !s.figures.is_empty() {
            h.push_str("<div class=\"figures\">\n");
            for f in &s.figures {
                n += 1;
                let _ = write!(
                    h,
                    "<figure id=\"fig-{id}\">\n{svg}\n<figcaption><strong>Figure {n}.</strong> {caption}</figcaption>\n</figure>\n",
                    id = f.id,
                    svg = inline_svg(&f.svg),
                    caption = escape(&f.caption)
                );
            }
            h.push_str("</div>\n");
        }
        if !s.tables.is_empty() {
            h.push_str("<div class=\"tables\">\n");
            for t in &s.tables {
                html_table(&mut h, t);
            }
            h.push_str("</div>\n");
        }
        h.push_str("</div>\n</section>\n");
    }
    h.push_str("</body>\n</html>\n");
    Ok(h)
}

fn html_table(h: &mut String, t: &Table) {
    let _ = write!(
        h,
        "<table>\n<caption>{}</caption>\n<thead><tr>",
        escape(&t.caption)
    );
    for c in &t.header {
        let _ = write!(h, "<th scope=\"col\">{}</th>", escape(c));
    }
    h.push_str("</tr></thead>\n<tbody>\n");
    for r in &t.rows {
        h.push_str("<tr>");
        for c in r {
            // Numbers line up on the right, as in a spreadsheet.
            let numeric = c
                .trim_start_matches('-')
                .starts_with(|ch: char| ch.is_ascii_digit());
            let _ = write!(
                h,
                "<td{}>{}</td>",
                if numeric { " class=\"num\"" } else { "" },
                escape(c)
            );
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</tbody>\n</table>\n");
    if let Some(data) = &t.full {
        let _ = writeln!(
            h,
            "<p class=\"data\">{}: <a href=\"{name}\">{name}</a></p>",
            escape(&data.description),
            name = escape(&data.name)
        );
    }
}

/// The data files of a report's tables, in page order.
fn data_files(report: &Report) -> impl Iterator<Item = &DataFile> {
    report
        .sections
        .iter()
        .flat_map(|s| &s.tables)
        .filter_map(|t| t.full.as_ref())
}

/// A data file as CSV: a cell with a comma, a quote or a line break is quoted.
fn csv(data: &DataFile) -> String {
    let line = |cells: &[String]| {
        cells
            .iter()
            .map(|c| {
                if c.contains([',', '"', '\n', '\r']) {
                    format!("\"{}\"", c.replace('"', "\"\""))
                } else {
                    c.clone()
                }
            })
            .collect::<Vec<_>>()
            .join(",")
            + "\n"
    };
    std::iter::once(line(&data.header))
        .chain(data.rows.iter().map(|r| line(r)))
        .collect()
}

/// Figures keep their drawn size (shrinking only to fit the window, so labels stay legible) and
/// the tables take the rest of the row beside them, or go below on a narrow window.
const CSS: &str = "
body { font-family: system-ui, 'Segoe UI', 'DejaVu Sans', 'Liberation Sans', Arial, sans-serif;
  margin: 0 auto; padding: 1.5rem 2rem; max-width: 1600px; color: #1a1a1a; line-height: 1.45; }
h1 { font-size: 1.7rem; margin: 0 0 0.8rem; }
h2 { font-size: 1.3rem; border-bottom: 1px solid #ccc; padding-bottom: 0.2rem; margin-top: 2rem; }
nav ol { margin: 0; padding-left: 1.4rem; }
p { max-width: 75ch; }
.warning { background: #fff4e0; border-left: 5px solid #d97a00; padding: 0.5rem 0.8rem; max-width: none; }
.content { display: flex; flex-wrap: wrap; gap: 1.5rem; align-items: flex-start; }
.figures { flex: 0 1 auto; min-width: 0; }
.tables { flex: 1 1 300px; min-width: 0; }
figure { margin: 0 0 1.5rem; }
figure svg { display: block; max-width: 100%; height: auto; }
figcaption { font-size: 0.95rem; margin-top: 0.3rem; }\n.data { margin: -1rem 0 1.5rem; font-size: 0.95rem; }
table { border-collapse: collapse; margin: 0 0 1.5rem; font-size: 0.95rem; }
caption { text-align: left; font-weight: bold; padding-bottom: 0.3rem; }
th, td { border: 1px solid #ccc; padding: 0.25rem 0.6rem; text-align: left; }
th { background: #f0f0f0; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
tbody tr:nth-child(even) { background: #fafafa; }
@media print { figure, table { break-inside: avoid; } }
";

/// The SVG element itself, without any XML declaration or doctype before it, so that it can be
/// placed inline in HTML.
fn svg_body(svg: &str) -> &str {
    svg.find("<svg").map_or(svg, |i| &svg[i..]).trim_end()
}

/// An SVG for inline use: HTML places an inline `<svg>` in the SVG namespace by itself, so the
/// namespace declaration is dropped and the page names no `http` address at all, which keeps
/// "fetches nothing" easy to check.
fn inline_svg(svg: &str) -> String {
    svg_body(svg).replacen(" xmlns=\"http://www.w3.org/2000/svg\"", "", 1)
}

fn validate(report: &Report) -> crate::Result<()> {
    let mut ids: Vec<&str> = Vec::new();
    for s in &report.sections {
        for f in &s.figures {
            let ok = !f.id.is_empty()
                && f.id
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
            if !ok {
                return Err(Error::internal(
                    "report",
                    "figure.id",
                    &f.id,
                    "ASCII letters, digits, '-' and '_'",
                ));
            }
            if ids.contains(&f.id.as_str()) {
                return Err(Error::internal(
                    "report",
                    "figure.id",
                    &f.id,
                    "an id not used by another figure",
                ));
            }
            ids.push(&f.id);
            // The page promises no script: a figure that carries one is refused, not silently run.
            let lower = f.svg.to_ascii_lowercase();
            if !svg_body(&f.svg).starts_with("<svg")
                || lower.contains("<script")
                || lower.contains("<foreignobject")
            {
                return Err(Error::internal(
                    "report",
                    format!("figure `{}`.svg", f.id),
                    "(document)",
                    "an SVG document without script",
                ));
            }
        }
        for t in &s.tables {
            if let Some(data) = &t.full {
                let ok = data.name.ends_with(".csv")
                    && data
                        .name
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
                let shaped = data.header.first().is_some_and(|c| c == "scenario")
                    && data.rows.iter().all(|r| r.len() == data.header.len());
                if !ok || !shaped {
                    return Err(Error::internal(
                        "report",
                        format!("data file of table `{}`", t.caption),
                        &data.name,
                        "a name of ASCII letters, digits, '-', '_' and '.' ending in .csv, \
                         its first column `scenario`, as many cells per row as columns",
                    ));
                }
            }
            if let Some(r) = t.rows.iter().find(|r| r.len() != t.header.len()) {
                let value = format!("a row of {} cells", r.len());
                let allowed = format!("{} cells per row, as in the header", t.header.len());
                return Err(Error::internal(
                    "report",
                    format!("table `{}`", t.caption),
                    value,
                    &allowed,
                ));
            }
        }
    }
    Ok(())
}

/// HTML-escapes text for element content and attribute values.
pub(super) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Headings, captions and cells must stay on one line in Markdown.
fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Text as Markdown shows it literally: markup characters backslash-escaped, and `<`, `>`
/// and `&` as entities, so that a `<script>` in a label or description stays inert text.
fn md_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '\\' | '`' | '*' | '_' | '[' | ']' | '#' | '|' | '~' => {
                out.push('\\');
                out.push(c);
            }
            c => out.push(c),
        }
    }
    out
}

/// [`md_escape`] on one line, for headings, captions and warnings.
fn md_line(s: &str) -> String {
    md_escape(&one_line(s))
}

/// A table cell: one escaped line (so `|` cannot open a column).
fn md_cell(s: &str) -> String {
    md_line(s)
}

/// The files of a report, each by what every such file begins with: only a report's own file
/// is replaced by a report (`crate::files`).
/// The page and its figures begin with a comment for the same reason: any HTML page or SVG
/// drawing of the same name would otherwise pass for a report's own.
const HTML_KIND: files::Kind = files::Kind {
    name: "a rotordrop report page",
    begins_with: "<!DOCTYPE html>\n<!-- rotordrop report -->\n",
};
/// A report in Markdown begins with a comment that renderers hide: a title line alone (`# `)
/// would let a report replace any Markdown notes of the same name.
const MARKDOWN_KIND: files::Kind = files::Kind {
    name: "a rotordrop report in Markdown",
    begins_with: "<!-- rotordrop report -->\n",
};
const CSV_KIND: files::Kind = files::Kind {
    name: "a rotordrop report's table of scenarios",
    begins_with: "scenario,label,",
};
const SVG_KIND: files::Kind = files::Kind {
    name: "a rotordrop figure",
    begins_with: "<!-- rotordrop figure -->\n<svg",
};

/// Writes through a temporary file beside `path` and renames it into place, so readers never
/// see a partial file.
fn write_atomic(path: &Path, kind: files::Kind, bytes: &[u8]) -> crate::Result<()> {
    files::replace(path, kind, |out| out.write_all(bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_covers_markup_characters() {
        assert_eq!(
            escape("a<b & \"c\" 'd'>"),
            "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;"
        );
    }

    #[test]
    fn markdown_cells_stay_in_their_column() {
        assert_eq!(md_cell("a | b\nc"), "a \\| b c");
    }

    #[test]
    fn user_text_in_markdown_is_inert() {
        let evil = "<script>alert('x')</script> [link](http://x) *bold* `code` a_b";
        let report = Report {
            title: evil.into(),
            sections: vec![Section {
                heading: evil.into(),
                paragraphs: vec![evil.into()],
                tables: vec![Table {
                    full: None,
                    caption: evil.into(),
                    header: vec![evil.into()],
                    rows: vec![vec![evil.into()]],
                }],
                figures: vec![],
                warnings: vec![evil.into()],
            }],
        };
        let md = render_markdown(&report).unwrap();
        assert!(!md.contains("<script"), "{md}");
        assert!(!md.contains("[link]("), "{md}");
        assert!(!md.contains("*bold*") && !md.contains("`code`"), "{md}");
        assert_eq!(md.matches("&lt;script&gt;").count(), 7, "{md}");
        assert!(md.contains("a\\_b"), "{md}");
    }

    #[test]
    fn prolog_is_dropped_for_inline_svg() {
        assert_eq!(
            svg_body("<?xml version=\"1.0\"?>\n<svg></svg>\n"),
            "<svg></svg>"
        );
    }
}
