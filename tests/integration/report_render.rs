//! The report's figures and pages, rendered from synthetic data: well-formed SVG that carries
//! the data's labels and numbers, pages that hold every figure and fetch nothing, and a real
//! browser that draws the page without complaint.

use crate::common;

use std::path::{Path, PathBuf};

use common::browser::{assert_drawn, chromium, console_lines, pixels, CHROMIUM};

use rotordrop::report::{
    format_number, render_convergence, render_html, render_map, render_markdown, render_orbit,
    render_time, write_report, ColourScale, ConvergenceFigure, ConvergenceTrace, Figure, MapAxis,
    MapFigure, MapMarker, MapWindow, OrbitFigure, OrbitSeries, Report, Section, Table, TimeFigure,
    TimePanel, TimeSeries,
};
use rotordrop::sweep::Scale;
use rotordrop::Error;

// ---------------------------------------------------------------- synthetic data

fn logspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 10f64.powf(a.log10() + (b / a).log10() * i as f64 / (n - 1) as f64))
        .collect()
}

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
        .collect()
}

/// A peak-force map with a valley near K_f 2×10⁶ N/m, C_f 4000 N s/m and two failed cases.
fn force_map() -> MapFigure {
    let k_f = logspace(1e5, 1e7, 21);
    let c_f = linspace(500.0, 10_000.0, 20);
    let mut values: Vec<Vec<f64>> = c_f
        .iter()
        .map(|c| {
            k_f.iter()
                .map(|k| {
                    let dk = k.log10() - 6.3;
                    3000.0
                        + 9000.0 * dk * dk
                        + 0.0004 * (c - 4000.0) * (c - 4000.0)
                        + 0.02 * (k * c).sqrt()
                })
                .collect()
        })
        .collect();
    values[3][17] = f64::NAN;
    values[12][2] = f64::NAN;
    let feasible = values
        .iter()
        .map(|r| r.iter().map(|v| *v < 9000.0).collect())
        .collect();
    MapFigure {
        title: "Peak catcher-bearing contact force".into(),
        speed_label: "20000 rpm".into(),
        x: MapAxis {
            label: "buffer stiffness K_f".into(),
            symbol: "K_f".into(),
            unit: "N/m".into(),
            scale: Scale::Log,
            values: k_f,
        },
        y: MapAxis {
            label: "buffer damping C_f".into(),
            symbol: "C_f".into(),
            unit: "N s/m".into(),
            scale: Scale::Linear,
            values: c_f,
        },
        values,
        scale: ColourScale::Log,
        colour_label: "peak CB contact force (N)".into(),
        zero_label: None,
        feasible: Some(feasible),
        optimum: Some(MapMarker {
            x: 2e6,
            y: 4000.0,
            label: "optimum".into(),
        }),
        reference: Some(MapWindow::paper()),
        tolerance_box: None,
    }
}

/// A rotor-sleeve collision map: no contact (0) over most of the grid.
fn collision_map() -> MapFigure {
    let mut m = force_map();
    m.title = "Peak rotor-sleeve collision force".into();
    m.colour_label = "peak rotor-sleeve force (N)".into();
    m.scale = ColourScale::Linear;
    m.zero_label = Some("0: no rotor-sleeve contact".into());
    m.feasible = None;
    for (j, row) in m.values.iter_mut().enumerate() {
        for (i, v) in row.iter_mut().enumerate() {
            if v.is_finite() {
                *v = (250.0 * (i as f64 - 12.0) + 90.0 * (6.0 - j as f64)).max(0.0);
            }
        }
    }
    m
}

/// A rotor falling from the centre, bouncing and settling into a backward whirl.
fn whirl(clearance: f64, decay: f64, n: usize) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| {
            let t = i as f64 / n as f64;
            let r = clearance * (1.0 - (-t * decay).exp()) * (1.0 + 0.05 * (60.0 * t).sin());
            let a = std::f64::consts::PI * (0.0 + 14.0 * t * t);
            [r * a.cos(), r * a.sin()]
        })
        .collect()
}

fn orbit() -> OrbitFigure {
    let c = 250e-6;
    OrbitFigure {
        title: "Rotor orbits at the drive-end catcher bearing".into(),
        series: vec![
            OrbitSeries {
                label: "recommended K_f 2×10⁶ N/m, C_f 4000 N s/m".into(),
                rotor_m: whirl(c * 0.9, 6.0, 20_000),
                sleeve_m: whirl(c * 0.3, 6.0, 20_000),
            },
            OrbitSeries {
                label: "listed K_f 5×10⁶ N/m, C_f 8000 N s/m".into(),
                rotor_m: whirl(c * 0.8, 9.0, 20_000),
                sleeve_m: whirl(c * 0.2, 9.0, 20_000),
            },
            OrbitSeries {
                label: "no buffer".into(),
                rotor_m: whirl(c, 3.0, 20_000),
                sleeve_m: vec![],
            },
        ],
        clearance_m: c,
        air_gap_m: 500e-6,
    }
}

fn time_figure() -> TimeFigure {
    let t: Vec<f64> = linspace(0.0, 0.2, 40_000);
    let force = |scale: f64| -> Vec<f64> {
        t.iter()
            .map(|t| scale * ((t * 90.0).sin().powi(40) * 8000.0 + 400.0 * (t * 20.0).min(1.0)))
            .collect()
    };
    let angle = |rate: f64| -> Vec<f64> { t.iter().map(|t| -rate * t * t * 100.0).collect() };
    let series = |label: &str, y: Vec<f64>| TimeSeries {
        label: label.into(),
        t_s: t.clone(),
        y,
    };
    TimeFigure {
        title: "Contact force and whirl after the drop".into(),
        panels: vec![
            TimePanel {
                y_label: "CB contact force (N)".into(),
                series: vec![
                    series("recommended", force(0.6)),
                    series("no buffer", force(1.0)),
                ],
            },
            TimePanel {
                y_label: "whirl angle (rev)".into(),
                series: vec![
                    series("recommended", angle(0.5)),
                    series("no buffer", angle(1.0)),
                ],
            },
        ],
    }
}

fn convergence() -> ConvergenceFigure {
    let trace = |label: &str, rate: f64, stage: Vec<usize>| ConvergenceTrace {
        label: label.into(),
        best: (0..200)
            .map(|i| {
                if i < 3 {
                    f64::NAN
                } else {
                    4000.0 + 20_000.0 * (-rate * i as f64).exp()
                }
            })
            .collect(),
        stage_starts: stage,
    };
    ConvergenceFigure {
        title: "Optimiser convergence".into(),
        y_label: "best peak CB force (N)".into(),
        traces: vec![
            trace("differential evolution", 0.03, vec![120]),
            trace("Nelder–Mead", 0.08, vec![]),
        ],
        stage_label: String::new(),
    }
}

fn report(table_value: &str) -> Report {
    let fig = |id: &str, caption: &str, svg: String| Figure {
        id: id.into(),
        caption: caption.into(),
        svg,
    };
    Report {
        title: "Buffer design review: rotor drop at 20000 rpm".into(),
        sections: vec![
            Section {
                heading: "Design maps".into(),
                paragraphs: vec!["Peak forces over the buffer design space; the star marks the optimum & the dashed box <the paper's window>.".into()],
                tables: vec![Table {
                    full: None,
                    caption: "Optimum".into(),
                    header: vec!["quantity".into(), "value".into(), "unit".into()],
                    rows: vec![
                        vec!["K_f".into(), format_number(2e6), "N/m".into()],
                        vec!["C_f".into(), "4000".into(), "N s/m".into()],
                        vec!["peak CB force".into(), table_value.into(), "N".into()],
                    ],
                }],
                figures: vec![
                    fig("force-map", "Peak CB contact force", render_map(&force_map()).unwrap()),
                    fig("collision-map", "Peak rotor-sleeve force", render_map(&collision_map()).unwrap()),
                ],
                warnings: vec!["2 of 420 cases did not finish (hatched).".into()],
            },
            Section {
                heading: "Orbits and time histories".into(),
                paragraphs: vec!["Recommended design against the no-buffer case.".into()],
                tables: vec![],
                figures: vec![
                    fig("orbits", "Rotor and sleeve orbits", render_orbit(&orbit()).unwrap()),
                    fig("time", "Contact force and whirl angle", render_time(&time_figure()).unwrap()),
                ],
                warnings: vec![],
            },
            Section {
                heading: "Optimisation".into(),
                paragraphs: vec![],
                tables: vec![],
                figures: vec![fig("convergence", "Best objective per evaluation", render_convergence(&convergence()).unwrap())],
                warnings: vec![],
            },
        ],
    }
}

// ---------------------------------------------------------------- checks

/// Checks that tags nest and close properly (every `<a>` has its `</a>`, in order), which is
/// what a browser or an XML parser needs to place every element where it was meant.
fn assert_well_formed(svg: &str) {
    assert!(
        svg.trim_start().starts_with("<svg"),
        "not an SVG document: {}",
        &svg[..svg.len().min(80)]
    );
    let mut stack: Vec<&str> = Vec::new();
    let mut rest = svg;
    while let Some(open) = rest.find('<') {
        let close = open + rest[open..].find('>').expect("unterminated tag");
        let tag = &rest[open + 1..close];
        rest = &rest[close + 1..];
        if tag.starts_with('?') || tag.starts_with('!') || tag.ends_with('/') {
            continue;
        }
        let name = tag
            .trim_start_matches('/')
            .split_whitespace()
            .next()
            .unwrap_or("");
        if tag.starts_with('/') {
            assert_eq!(stack.pop(), Some(name), "mismatched closing tag </{name}>");
        } else {
            stack.push(name);
        }
    }
    assert!(stack.is_empty(), "unclosed tags: {stack:?}");
}

/// Texts of the SVG's `<text>` elements (unescaped enough for the labels used here).
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            t.split_once('>')
                .and_then(|(_, body)| body.split_once("</text>"))
                .map(|(s, _)| s.trim().to_string())
        })
        .map(|s| {
            s.replace("&amp;", "&")
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&apos;", "'")
                .replace("&#39;", "'")
        })
        .collect()
}

fn assert_has_texts(svg: &str, wanted: &[&str]) {
    let all = texts(svg);
    for w in wanted {
        assert!(all.iter().any(|t| t == w), "no text {w:?} in {all:?}");
    }
}

#[test]
fn map_renders_axes_colour_bar_and_legend() {
    let svg = render_map(&force_map()).unwrap();
    assert_well_formed(&svg);
    assert_has_texts(
        &svg,
        &[
            "Peak catcher-bearing contact force — 20000 rpm",
            "buffer stiffness K_f (N/m, log scale)",
            "buffer damping C_f (N s/m)",
            "peak CB contact force (N)",
            "no result",
            "feasible-region boundary",
            "infeasible design",
            "optimum: K_f 2×10⁶ N/m, C_f 4000 N s/m",
            &MapWindow::paper().label,
            "1×10⁶",
            "2×10⁶",
        ],
    );
}

#[test]
fn map_colour_bar_ends_follow_the_data() {
    let mut m = force_map();
    m.values[5][5] = 123_456.0;
    m.values[6][6] = 1234.0;
    let svg = render_map(&m).unwrap();
    assert_has_texts(&svg, &["max 1.23×10⁵", "min 1234"]);
    m.values[5][5] = 234_567.0;
    assert_has_texts(
        &render_map(&m).unwrap(),
        &[&format!("max {}", format_number(234_567.0))],
    );
}

#[test]
fn collision_map_gives_zero_its_own_colour() {
    let m = collision_map();
    let svg = render_map(&m).unwrap();
    assert_well_formed(&svg);
    let positive = m.values.iter().flatten().copied().filter(|v| *v > 0.0);
    let min = format!(
        "min {}",
        format_number(positive.fold(f64::INFINITY, f64::min))
    );
    assert_has_texts(
        &svg,
        &[
            "0: no rotor-sleeve contact",
            "peak rotor-sleeve force (N)",
            &min,
        ],
    );
    // The zero colour is used for cells and is not a colour of the bar's scale.
    assert!(svg.contains("#FAFAFA"), "zero colour missing");
}

#[test]
fn map_with_optimum_outside_says_so() {
    let mut m = force_map();
    m.optimum = Some(MapMarker {
        x: 5e7,
        y: 4000.0,
        label: "optimum".into(),
    });
    assert_has_texts(
        &render_map(&m).unwrap(),
        &["optimum: K_f 5×10⁷ N/m, C_f 4000 N s/m (outside the map)"],
    );
}

#[test]
fn bad_map_data_is_refused_with_the_key() {
    let mut m = force_map();
    m.x.values.swap(0, 1);
    let err = render_map(&m).unwrap_err();
    assert!(
        matches!(&err, Error::Internal { key, .. } if key == "x.values"),
        "{err}"
    );
    // Figure data comes from the study, never straight from input: a broken figure is a
    // fault of rotordrop, exit code 1, not "bad input".
    assert_eq!(err.exit_code(), 1, "{err}");
    let mut m = force_map();
    m.values.pop();
    assert!(matches!(render_map(&m).unwrap_err(), Error::Internal { key, .. } if key == "values"));
}

#[test]
fn orbit_renders_circles_series_and_axes_in_micrometres() {
    let svg = render_orbit(&orbit()).unwrap();
    assert_well_formed(&svg);
    assert_has_texts(
        &svg,
        &[
            "Y, horizontal (µm)",
            "X, downward (µm)",
            "CB clearance (r = 250 µm)",
            "AMB air gap (r = 500 µm)",
            "recommended K_f 2×10⁶ N/m, C_f 4000 N s/m: rotor",
            "recommended K_f 2×10⁶ N/m, C_f 4000 N s/m: sleeve",
            "no buffer: rotor",
        ],
    );
    assert!(
        !texts(&svg).iter().any(|t| t == "no buffer: sleeve"),
        "an empty sleeve path has no legend entry"
    );
    // 60 000 simulated points thin down to what the screen shows.
    assert!(svg.len() < 1_500_000, "SVG of {} bytes", svg.len());
}

#[test]
fn orbit_plots_positive_x_downward() {
    let fig = OrbitFigure {
        title: "one point".into(),
        series: vec![OrbitSeries {
            label: "s".into(),
            rotor_m: vec![[0.0, 0.0], [200e-6, 0.0]],
            sleeve_m: vec![],
        }],
        clearance_m: 250e-6,
        air_gap_m: 400e-6,
    };
    let svg = render_orbit(&fig).unwrap();
    // Tick labels along the vertical axis read from top to bottom in increasing X.
    let ys: Vec<(i32, f64)> = svg
        .split("<text")
        .filter(|t| t.contains("text-anchor=\"end\""))
        .filter_map(|t| {
            let y = t.split("y=\"").nth(1)?.split('"').next()?.parse().ok()?;
            let v = t
                .split_once('>')?
                .1
                .split("</text>")
                .next()?
                .trim()
                .parse()
                .ok()?;
            Some((y, v))
        })
        .collect();
    assert!(ys.len() >= 3, "{ys:?}");
    assert!(
        ys.windows(2)
            .all(|w| (w[1].0 > w[0].0) == (w[1].1 > w[0].1)),
        "{ys:?}"
    );
}

#[test]
fn time_figure_renders_both_panels_with_labels() {
    let svg = render_time(&time_figure()).unwrap();
    assert_well_formed(&svg);
    assert_has_texts(
        &svg,
        &[
            "CB contact force (N)",
            "whirl angle (rev)",
            "time (ms)",
            "recommended",
            "no buffer",
            "200",
        ],
    );
    let mut bad = time_figure();
    bad.panels[0].series[0].y.pop();
    assert!(matches!(
        render_time(&bad).unwrap_err(),
        Error::Internal { .. }
    ));
}

#[test]
fn convergence_uses_a_log_axis_for_positive_objectives() {
    let svg = render_convergence(&convergence()).unwrap();
    assert_well_formed(&svg);
    assert_has_texts(
        &svg,
        &[
            "evaluation",
            "best peak CB force (N)",
            "differential evolution",
            "differential evolution: stage boundary",
            "Nelder–Mead",
            "5000",
            "10000",
        ],
    );
    assert!(!svg.contains("none feasible"), "every stage has a value");
    // A last stage in which no design was feasible says so across its span: left blank,
    // it would read as a stage not run.
    let mut blank = convergence();
    blank.traces[0].best[119..]
        .iter_mut()
        .for_each(|v| *v = f64::NAN);
    let svg = render_convergence(&blank).unwrap();
    assert_well_formed(&svg);
    assert_eq!(svg.matches("none feasible").count(), 1, "one blank stage");
    let mut none = convergence();
    none.traces
        .iter_mut()
        .for_each(|t| t.best.iter_mut().for_each(|v| *v = f64::NAN));
    assert!(render_convergence(&none).is_err());
}

#[test]
fn figure_data_round_trips_through_json() {
    let m = collision_map();
    let json = serde_json::to_string(&m).unwrap();
    assert!(json.contains("null"), "missing results are written as null");
    let back: MapFigure = serde_json::from_str(&json).unwrap();
    assert!(back.values[3][17].is_nan() && back.values[12][2].is_nan());
    // serde_json may lose the last bit of a float; the figure cannot show it anyway.
    assert!((back.x.values[7] / m.x.values[7] - 1.0).abs() < 1e-12);
    assert_eq!(back.scale, ColourScale::Linear);
    assert_eq!(back.zero_label, m.zero_label);
    let c = convergence();
    let back: ConvergenceFigure =
        serde_json::from_str(&serde_json::to_string(&c).unwrap()).unwrap();
    assert!(back.traces[0].best[0].is_nan());
    assert_eq!(back.traces[0].best.len(), c.traces[0].best.len());
}

#[test]
fn pages_hold_every_figure_and_table_and_fetch_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let r = report("5210");
    write_report(&r, dir.path()).unwrap();
    let html = std::fs::read_to_string(dir.path().join("index.html")).unwrap();
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "the page names a network resource"
    );
    assert!(!html.to_ascii_lowercase().contains("<script"));
    for f in r.sections.iter().flat_map(|s| &s.figures) {
        assert!(
            html.contains(&format!("id=\"fig-{}\"", f.id)),
            "figure {} not in index.html",
            f.id
        );
        assert!(
            md.contains(&format!("![{}](figures/{}.svg)", f.caption, f.id)),
            "figure {} not in report.md",
            f.id
        );
        let file =
            std::fs::read_to_string(dir.path().join("figures").join(format!("{}.svg", f.id)))
                .unwrap();
        let body = file
            .strip_prefix("<!-- rotordrop figure -->\n")
            .unwrap_or_else(|| panic!("figure {} does not begin with rotordrop's mark", f.id));
        assert_well_formed(body);
    }
    assert!(html.contains("<td class=\"num\">5210</td>"));
    assert!(md.contains("| peak CB force | 5210 | N |"));
    assert!(md.contains("| quantity | value | unit |\n| --- | --- | --- |"));
    // Text is escaped in HTML, not interpreted.
    assert!(html.contains("optimum &amp; the dashed box &lt;the paper&#39;s window&gt;"));
    assert!(html.contains("<strong>Warning:</strong> 2 of 420 cases"));
    assert!(md.contains("> **Warning:** 2 of 420 cases"));

    // A changed number changes both pages.
    let other = report("6120");
    assert_ne!(render_html(&other).unwrap(), html);
    assert!(render_markdown(&other)
        .unwrap()
        .contains("| peak CB force | 6120 | N |"));
}

#[test]
fn writing_leaves_no_temporary_files_even_when_it_fails() {
    let dir = tempfile::tempdir().unwrap();
    write_report(&report("1"), dir.path()).unwrap();
    write_report(&report("2"), dir.path()).unwrap();
    let names = |d: &Path| -> Vec<String> {
        let mut n: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        n.sort();
        n
    };
    assert_eq!(names(dir.path()), ["figures", "index.html", "report.md"]);
    assert!(std::fs::read_to_string(dir.path().join("report.md"))
        .unwrap()
        .contains("| peak CB force | 2 | N |"));

    // index.html cannot replace a directory: the write is refused naming the path, and the
    // previous report.md is replaced whole, with nothing half-written beside it.
    let blocked = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(blocked.path().join("index.html").join("x")).unwrap();
    let err = write_report(&report("3"), blocked.path()).unwrap_err();
    assert!(
        matches!(&err, Error::Refused { path, .. } if path.ends_with("index.html")),
        "{err}"
    );
    assert_eq!(
        names(blocked.path()),
        ["figures", "index.html", "report.md"]
    );
}

#[test]
fn a_report_never_replaces_a_users_page_notes_or_drawing_of_the_same_name() {
    // Each a file a user may well keep under a report's names: each must be left as it was.
    for (name, text) in [
        ("report.md", "# My own notes\n"),
        (
            "index.html",
            "<!DOCTYPE html>\n<html lang=\"en\"><p>mine</p></html>\n",
        ),
        (
            "figures/force-map.svg",
            "<svg xmlns=\"http://www.w3.org/2000/svg\"></svg>\n",
        ),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let mine = dir.path().join(name);
        std::fs::create_dir_all(mine.parent().unwrap()).unwrap();
        std::fs::write(&mine, text).unwrap();
        let err = write_report(&report("1"), dir.path()).unwrap_err();
        assert!(
            matches!(&err, Error::Refused { path, .. } if path.ends_with(name)),
            "{name}: {err}"
        );
        assert_eq!(std::fs::read_to_string(&mine).unwrap(), text, "{name}");
    }
    // A report's own files are replaced by the next report.
    let own = tempfile::tempdir().unwrap();
    write_report(&report("1"), own.path()).unwrap();
    write_report(&report("2"), own.path()).unwrap();
}

#[test]
fn unsafe_figure_ids_and_ragged_tables_are_refused() {
    let mut r = report("1");
    r.sections[0].figures[0].id = "../escape".into();
    assert!(matches!(
        write_report(&r, Path::new("/nonexistent")).unwrap_err(),
        Error::Internal { .. }
    ));
    let mut r = report("1");
    r.sections[1].figures[0].id = "force-map".into();
    assert!(render_html(&r).is_err(), "duplicate id accepted");
    let mut r = report("1");
    r.sections[0].tables[0].rows[0].pop();
    assert!(render_markdown(&r).is_err(), "ragged table accepted");
    let mut r = report("1");
    r.sections[0].figures[0].svg = "<svg><script>alert(1)</script></svg>".into();
    assert!(render_html(&r).is_err(), "script accepted");
}

// ---------------------------------------------------------------- a real browser

#[test]
fn chromium_draws_the_report_without_console_errors() {
    assert!(
        Path::new(CHROMIUM).exists(),
        "{CHROMIUM} is missing: install it with `apt-get update && apt-get install -y chromium` (CI's .ci/run does this)"
    );
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("report_render");
    let _ = std::fs::remove_dir_all(&out);
    write_report(&report("5210"), &out).unwrap();
    let index = out.join("index.html");

    // The console check is only worth something if Chromium does report console messages with
    // these flags: a page with a broken script must be caught.
    let broken = out.join("broken.html");
    std::fs::write(
        &broken,
        "<!DOCTYPE html><title>x</title><script>undefinedFunction();</script>",
    )
    .unwrap();
    let control = chromium(&broken, &["--dump-dom".into()]);
    assert!(
        !console_lines(&control).is_empty(),
        "Chromium reported no console error for a broken script:\n{control}"
    );

    let dom_log = chromium(&index, &["--dump-dom".into()]);
    assert!(
        console_lines(&dom_log).is_empty(),
        "console messages:\n{}",
        console_lines(&dom_log).join("\n")
    );

    let shot = out.join("screenshot.png");
    let shot_log = chromium(&index, &[format!("--screenshot={}", shot.display())]);
    assert!(
        console_lines(&shot_log).is_empty(),
        "console messages:\n{}",
        console_lines(&shot_log).join("\n")
    );
    let (w, h, _) = pixels(&shot);
    assert_eq!((w, h), (1280, 2000));
    assert_drawn(&shot, 20_000);
}

/// A map over spin speed (linear) and damping (log) is drawn under its own axes: their labels,
/// units and scales, nothing of the stiffness map's.
#[test]
fn speed_by_damping_map_is_drawn_with_its_own_axes() {
    let speeds = linspace(10_000.0, 30_000.0, 5);
    let damping = logspace(100.0, 1e4, 5);
    let values = damping
        .iter()
        .map(|c| speeds.iter().map(|n| n * 0.1 + c * 0.01).collect())
        .collect();
    let m = MapFigure {
        title: "Peak catcher-bearing contact force".into(),
        speed_label: "K_f 2×10⁶ N/m".into(),
        x: MapAxis {
            label: "spin speed".into(),
            symbol: "speed".into(),
            unit: "rpm".into(),
            scale: Scale::Linear,
            values: speeds,
        },
        y: MapAxis {
            label: "buffer damping C_f".into(),
            symbol: "C_f".into(),
            unit: "N s/m".into(),
            scale: Scale::Log,
            values: damping,
        },
        values,
        scale: ColourScale::Linear,
        colour_label: "peak CB contact force (N)".into(),
        zero_label: None,
        feasible: None,
        optimum: Some(MapMarker {
            x: 20_000.0,
            y: 1000.0,
            label: "design".into(),
        }),
        reference: None,
        tolerance_box: None,
    };
    let svg = render_map(&m).unwrap();
    assert_well_formed(&svg);
    assert_has_texts(
        &svg,
        &[
            "spin speed (rpm)",
            "buffer damping C_f (N s/m, log scale)",
            "design: speed 20000 rpm, C_f 1000 N s/m",
            "20000",
            "1000",
        ],
    );
    assert!(
        !svg.contains("stiffness"),
        "stiffness labels on a speed map"
    );
    // A speed axis holds no positivity requirement, a log damping axis does.
    let mut bad = m.clone();
    bad.y.values[0] = 0.0;
    assert!(
        matches!(render_map(&bad).unwrap_err(), Error::Internal { key, .. } if key == "y.values")
    );
}
