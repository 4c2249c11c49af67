//! The uncertainty verification of a design: its table of failure probabilities, intervals and
//! force quantiles (for the page and the command line), and the bar chart of its Sobol indices.

use crate::problem::label;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};

use crate::report::figures::chart::{chart, draw_title, Mesh, TITLE_H};
use crate::report::figures::colour::series_colour;
use crate::report::figures::draw::{
    broken, draw_legend, legend_height, svg, Axis, AxisMap, LegendEntry, Swatch, FONT, LABEL_SIZE,
};
use crate::report::{format_number, Figure, Section, Table};
use crate::study::{Distribution, SobolIndices, UncertaintySummary};

/// Width of the sensitivity chart (px).
const BAR_WIDTH: u32 = 760;
/// Height given to each input's pair of bars (px).
const ROW_H: u32 = 64;

/// Sobol indices to draw as bars: per input, its first-order and total index with intervals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensitivityBars {
    /// Figure title.
    pub title: String,
    /// The output the indices are of, for the axis, e.g. "peak CB contact force".
    pub output: String,
    /// One row per input.
    pub rows: Vec<SensitivityBar>,
}

/// One input's indices.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensitivityBar {
    /// The input's name.
    pub label: String,
    /// First-order index and its interval `[low, high]`.
    pub first_order: (f64, [f64; 2]),
    /// Total index and its interval `[low, high]`.
    pub total: (f64, [f64; 2]),
}

/// The widest 95 % interval of an index that still tells the inputs apart: wider, the sample
/// count is too small for the interval to rank them.
pub const WIDEST_RESOLVED_INTERVAL: f64 = 0.3;

/// Whether any index of `rows` has an interval wider than [`WIDEST_RESOLVED_INTERVAL`].
fn unresolved(rows: &[SensitivityBar]) -> bool {
    rows.iter()
        .flat_map(|r| [r.first_order.1, r.total.1])
        // A NaN interval resolves nothing either.
        .any(|[lo, hi]| (hi - lo).is_nan() || hi - lo > WIDEST_RESOLVED_INTERVAL)
}

/// Width of the input names' column left of the bars (px).
const NAME_W: u32 = 230;

/// Renders the indices as horizontal bars on a 0–1 axis, first-order above total for each
/// input, each with its interval as a whisker (an end beyond the axis is drawn at the axis
/// with an arrow head); the input names stand in a column of their own left of the bars,
/// and a note under the title says when the intervals are too wide to rank the inputs.
pub fn render_sensitivity_bars(fig: &SensitivityBars) -> crate::Result<String> {
    let values = || {
        fig.rows.iter().flat_map(|r| {
            [r.first_order, r.total]
                .into_iter()
                .flat_map(|(v, [lo, hi])| [v, lo, hi])
        })
    };
    if fig.rows.is_empty() || !values().any(f64::is_finite) {
        return Err(broken(
            &fig.title,
            "rows",
            "no finite index",
            "at least one input with a finite index",
        ));
    }
    let x = Axis::new(AxisMap::Linear, 0.0, 1.0);
    let n = fig.rows.len() as f64;
    let y = Axis::new(AxisMap::Linear, 0.0, n);
    let legend = vec![
        LegendEntry {
            swatch: Swatch::Fill(series_colour(0)),
            label: "first-order index S_i".into(),
        },
        LegendEntry {
            swatch: Swatch::Fill(series_colour(1)),
            label: "total index S_Ti".into(),
        },
        LegendEntry {
            swatch: Swatch::Line(BLACK),
            label: "95 % bootstrap interval".into(),
        },
    ];
    let note = unresolved(&fig.rows).then(|| {
        format!(
            "Intervals wider than {}: too few samples to rank the inputs",
            format_number(WIDEST_RESOLVED_INTERVAL)
        )
    });
    let note_h = if note.is_some() { 26 } else { 0 };
    let legend_h = legend_height(&legend, BAR_WIDTH);
    let panel_h = ROW_H * fig.rows.len() as u32 + 80;
    svg(
        &fig.title,
        (BAR_WIDTH, TITLE_H + note_h + panel_h + legend_h),
        |root| {
            draw_title(root, &fig.title, BAR_WIDTH)?;
            let (_, rest) = root.split_vertically(TITLE_H);
            let (note_area, rest) = rest.split_vertically(note_h);
            if let Some(note) = &note {
                note_area.draw(&Text::new(
                    note.clone(),
                    (BAR_WIDTH as i32 / 2, 2),
                    (FONT, LABEL_SIZE)
                        .into_font()
                        .color(&RGBColor(0xb0, 0x40, 0x00))
                        .pos(Pos::new(HPos::Center, VPos::Top)),
                ))?;
            }
            let (chart_area, legend_area) = rest.split_vertically(panel_h);
            let (names_area, bars_area) = chart_area.split_horizontally(NAME_W);
            let x_desc = format!("Sobol index of the {}", fig.output);
            let mut chart = chart(&bars_area, (&x, &y), (&x_desc, ""), Mesh::Bars)?;
            let (_, (top_px, bottom_px)) = {
                let (px, py) = chart.plotting_area().get_pixel_range();
                ((px.start, px.end), (py.start, py.end))
            };
            let (_, names_top) = names_area.get_base_pixel();
            for (i, row) in fig.rows.iter().enumerate() {
                // The first input at the top.
                let top = n - i as f64;
                for (j, (value, [low, high])) in [row.first_order, row.total].iter().enumerate() {
                    let (y0, y1) = (top - 0.45 - 0.25 * j as f64, top - 0.25 - 0.25 * j as f64);
                    if value.is_finite() {
                        chart.draw_series(std::iter::once(Rectangle::new(
                            [(0.0, y0), (value.clamp(0.0, 1.0), y1)],
                            series_colour(j).filled(),
                        )))?;
                    }
                    if low.is_finite() && high.is_finite() {
                        let mid = 0.5 * (y0 + y1);
                        let (a, b) = (low.clamp(0.0, 1.0), high.clamp(0.0, 1.0));
                        chart.draw_series(std::iter::once(PathElement::new(
                            vec![(a, mid), (b, mid)],
                            BLACK.stroke_width(2),
                        )))?;
                        for (end, beyond, dir) in [(a, *low < 0.0, 1.0), (b, *high > 1.0, -1.0)] {
                            if beyond {
                                let head = 0.015 * dir;
                                chart.draw_series(std::iter::once(PathElement::new(
                                    vec![
                                        (end + head, mid + 0.08),
                                        (end, mid),
                                        (end + head, mid - 0.08),
                                    ],
                                    BLACK.stroke_width(2),
                                )))?;
                            }
                        }
                    }
                }
                // The name, in its own column, level with the input's pair of bars.
                let centre = top - 0.475;
                let py = top_px + ((n - centre) / n * f64::from(bottom_px - top_px)).round() as i32
                    - names_top;
                names_area.draw(&Text::new(
                    row.label.clone(),
                    (NAME_W as i32 - 8, py),
                    (FONT, LABEL_SIZE)
                        .into_font()
                        .color(&BLACK)
                        .pos(Pos::new(HPos::Right, VPos::Center)),
                ))?;
            }
            draw_legend(&legend_area, &legend)
        },
    )
}

/// A distribution as one line: `uniform 0.15 to 0.25`, `normal 1 ± 0.1 (sd)`, ...
fn distribution_text(key: &str, d: &Distribution) -> String {
    // Values in the key's unit; sigma of ln is a pure number.
    let f = |v: f64| label::value_of(key, v);
    match *d {
        Distribution::Uniform { min, max } => format!("uniform {} to {}", f(min), f(max)),
        Distribution::Normal { mean, sd } => format!("normal, mean {}, sd {}", f(mean), f(sd)),
        Distribution::TruncatedNormal { mean, sd, min, max } => format!(
            "normal, mean {}, sd {}, cut to {} .. {}",
            f(mean),
            f(sd),
            f(min),
            f(max)
        ),
        Distribution::Lognormal { median, sigma_log } => {
            format!(
                "lognormal, median {}, sigma of ln {}",
                f(median),
                format_number(sigma_log)
            )
        }
    }
}

/// Percent with enough digits for small probabilities.
fn percent(p: f64) -> String {
    if p.is_finite() {
        format!("{:.2} %", p * 100.0)
    } else {
        "-".into()
    }
}

/// The failure-probability table: each constraint and `any`, with failures counted.
fn probability_table(s: &UncertaintySummary) -> Table {
    let rows = s
        .failure_probability
        .iter()
        .map(|(name, p)| {
            let counted = name == "any" || s.counted_constraints.contains(name);
            vec![
                name.clone(),
                format!("{}", (p.estimate * s.samples as f64).round()),
                percent(p.estimate),
                format!("{} .. {}", percent(p.ci_low), percent(p.ci_high)),
                if counted { "yes" } else { "reported only" }.into(),
            ]
        })
        .collect();
    Table {
        full: None,
        caption: format!(
            "Probability that each requirement fails (margin below {}) over {} samples, with its {} interval; `any` is a sample failing any counted requirement or a drop that could not be finished.",
            format_number(s.required_margin),
            s.samples,
            s.interval
        ),
        header: vec![
            "requirement".into(),
            "failures".into(),
            "P(failure)".into(),
            "95 % interval".into(),
            "counted in any".into(),
        ],
        rows,
    }
}

/// The force quantiles and the distributions, as a table.
fn force_table(s: &UncertaintySummary) -> Table {
    let f = &s.peak_contact_force_n;
    Table {
        full: None,
        caption: "Peak CB contact force over the samples (N).".into(),
        header: ["mean", "P50", "P95", "P99", "max"]
            .map(String::from)
            .to_vec(),
        rows: vec![[f.mean, f.p50, f.p95, f.p99, f.max]
            .map(format_number)
            .to_vec()],
    }
}

/// Each input's indices, in key order.
fn bars(indices: &SobolIndices) -> Vec<SensitivityBar> {
    indices
        .first_order
        .keys()
        .map(|key| SensitivityBar {
            label: label::name(key),
            first_order: (indices.first_order[key], indices.first_order_interval[key]),
            total: (indices.total[key], indices.total_interval[key]),
        })
        .collect()
}

/// The tables of a summary: probabilities, force quantiles and (when computed) the indices.
fn summary_tables(s: &UncertaintySummary) -> Vec<Table> {
    let mut tables = vec![probability_table(s), force_table(s)];
    if let Some(indices) = &s.sensitivity {
        let index = |v: f64| format!("{v:.3}");
        tables.push(Table {
            full: None,
            caption: format!(
                "Sobol indices of the peak force (Saltelli 2010 first-order, Jansen 1999 total estimators, {} rows, 95 % percentile intervals from {} bootstrap resamples).",
                indices.samples, indices.bootstrap
            ),
            header: vec![
                "input".into(),
                "first-order S_i".into(),
                "interval".into(),
                "total S_Ti".into(),
                "interval".into(),
            ],
            rows: bars(indices)
                .iter()
                .map(|r| {
                    vec![
                        r.label.clone(),
                        index(r.first_order.0),
                        format!("{} .. {}", index(r.first_order.1[0]), index(r.first_order.1[1])),
                        index(r.total.0),
                        format!("{} .. {}", index(r.total.1[0]), index(r.total.1[1])),
                    ]
                })
                .collect(),
        });
    }
    tables
}

/// The section of the report: what was drawn, the tables and the sensitivity chart.
pub(in crate::report) fn uncertainty_section(s: &UncertaintySummary) -> crate::Result<Section> {
    let drawn: Vec<String> = s
        .distributions
        .iter()
        .map(|(key, d)| format!("{}: {}", label::name(key), distribution_text(key, d)))
        .collect();
    let design = label::assignments(&s.design);
    let mut paragraphs = vec![
        format!(
            "The recommended design ({}) dropped {} times with its uncertain inputs drawn on scrambled Sobol points: {}. Each sample is dropped under every scenario point ({}) and takes their {} aggregate.",
            design,
            s.samples,
            drawn.join("; "),
            s.scenarios.join(", "),
            format!("{:?}", s.aggregate).to_lowercase()
        ),
        format!(
            "The peak force's maximum here may exceed the Recommendation's worst case: these \
             samples draw {} at random and all at once from the distributions above, where the \
             design check holds each at the problem file's value or samples its range on a \
             grid (its tolerance box, ranges and scenarios), so they are other drops than the \
             check's. Every margin here is over the drop window alone, like the design \
             check's; the spin-down criteria to rest are the compliance table's (Catcher \
             bearing).",
            s.distributions
                .keys()
                .map(|key| label::name(key))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        format!(
            "Probability that any requirement fails: {} (95 % interval {} to {}).",
            percent(s.failure_probability["any"].estimate),
            percent(s.failure_probability["any"].ci_low),
            percent(s.failure_probability["any"].ci_high)
        ),
    ];
    let mut warnings = Vec::new();
    let any = s.failure_probability["any"];
    if any.estimate > 0.0 {
        warnings.push(format!(
            "Under these uncertainties the recommended design misses a requirement in {} of its samples ({} to {} at 95 %): it is not robust to them.",
            percent(any.estimate),
            percent(any.ci_low),
            percent(any.ci_high)
        ));
    }
    if s.failed_samples + s.uncertain_samples > 0 {
        warnings.push(format!(
            "{} samples had a drop that could not be finished and {} a drop the accuracy guard could not settle; both count as failures.",
            s.failed_samples, s.uncertain_samples
        ));
    }
    let mut figures = Vec::new();
    if let Some(indices) = &s.sensitivity {
        let fig = SensitivityBars {
            title: "Which uncertainty drives the peak force".into(),
            output: "peak CB contact force".into(),
            rows: bars(indices),
        };
        if unresolved(&fig.rows) {
            warnings.push(format!(
                "The Sobol indices rest on {} rows: some 95 % intervals are wider than {}, too \
                 wide to rank the inputs. Raise uncertainty.sensitivity_samples for a ranking.",
                indices.samples,
                format_number(WIDEST_RESOLVED_INTERVAL)
            ));
        }
        match render_sensitivity_bars(&fig) {
            Ok(svg) => figures.push(Figure {
                id: "uncertainty-sensitivity".into(),
                caption: "First-order and total Sobol indices of the peak CB contact force under the [uncertainty] distributions, with their 95 % bootstrap intervals. A total index well above the first-order one means the input acts through interactions.".into(),
                svg,
            }),
            Err(_) => paragraphs.push(
                "The Sobol indices could not be estimated (a drop behind them failed or the force did not vary).".into(),
            ),
        }
    }
    Ok(Section {
        heading: "Robustness: uncertainty".into(),
        paragraphs,
        tables: summary_tables(s),
        figures,
        warnings,
    })
}

/// The summary as plain text for the command line: the probability and force tables and the
/// indices.
pub fn uncertainty_table(s: &UncertaintySummary) -> String {
    let mut out = String::new();
    for table in summary_tables(s) {
        out.push_str(&format!("{}\n", table.caption));
        let lines: Vec<Vec<String>> = std::iter::once(table.header).chain(table.rows).collect();
        out.push_str(&crate::table::aligned(
            &lines,
            crate::table::Layout {
                indent: "",
                gap: " ",
                min_width: 22,
            },
        ));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bars(first: f64) -> SensitivityBars {
        SensitivityBars {
            title: "indices".into(),
            output: "peak force".into(),
            rows: vec![
                SensitivityBar {
                    label: "amb.drop_phase_deg".into(),
                    first_order: (first, [first - 0.1, first + 0.1]),
                    total: (0.9, [0.8, 1.05]),
                },
                SensitivityBar {
                    label: "contact.friction_dynamic".into(),
                    first_order: (0.01, [-0.02, 0.04]),
                    total: (0.02, [0.0, 0.05]),
                },
            ],
        }
    }

    #[test]
    fn bars_name_every_input_and_draw_one_bar_per_index() {
        let svg = render_sensitivity_bars(&bars(0.7)).unwrap();
        assert!(svg.contains("amb.drop_phase_deg") && svg.contains("contact.friction_dynamic"));
        // Four index bars and the legend's swatches are rectangles; the background is one too.
        assert!(svg.matches("<rect").count() >= 5, "{svg}");
    }

    #[test]
    fn bars_without_a_finite_index_are_refused() {
        let mut fig = bars(f64::NAN);
        for row in &mut fig.rows {
            row.first_order = (f64::NAN, [f64::NAN, f64::NAN]);
            row.total = (f64::NAN, [f64::NAN, f64::NAN]);
        }
        assert!(render_sensitivity_bars(&fig).is_err());
    }
}
