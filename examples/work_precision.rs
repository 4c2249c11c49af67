//! Work-precision of the drop integration: peak CB force error against cost (right-hand-side
//! evaluations and wall time) for the accuracy guard off and on, over tolerances from 10x
//! looser to 30x tighter than the bundled ones, on four fixed designs. The reference is the
//! same drop 1000x tighter, guard off.
//!
//! Run with `cargo run --release --example work_precision [-- FIGURE.svg]`; prints the
//! Markdown table of docs/accuracy.md and writes the figure (default
//! `docs/images/work_precision.svg`).

use std::fmt::Write as _;
use std::path::Path;

use rayon::prelude::*;
use rotordrop::measure::simulate;
use rotordrop::metrics::Metrics;
use rotordrop::problem::ProblemDoc;

/// Tolerance multipliers of the bundled `[simulation]` tolerances.
const SCALES: [f64; 6] = [10.0, 3.0, 1.0, 0.3, 0.1, 0.03];
/// The reference's multiplier.
const REFERENCE: f64 = 1e-3;
/// The guard settings compared.
const GUARDS: [&str; 2] = ["off", "rerun"];
/// Errors below this are drawn at it (the log axis has no zero).
const ERROR_FLOOR: f64 = 1e-7;

/// A fixed design: its name and its overrides of the bundled problem.
struct Design {
    name: &'static str,
    sets: &'static [&'static str],
}

const DESIGNS: [Design; 4] = [
    Design {
        name: "regular (bundled: K_f 1e6, C_f 2000, 20000 rpm)",
        sets: &[],
    },
    Design {
        name: "collision (K_f 1e5, C_f 10000, 30000 rpm)",
        sets: &[
            "buffer.stiffness_n_per_m=1e5",
            "buffer.damping_n_s_per_m=10000.0",
            "rotor.speed_rpm=30000.0",
        ],
    },
    Design {
        name: "whirl-borderline (K_f 4.64e7, C_f 7500, 20000 rpm)",
        sets: &[
            "buffer.stiffness_n_per_m=46415888.33612773",
            "buffer.damping_n_s_per_m=7500.0",
        ],
    },
    Design {
        name: "no buffer (20000 rpm)",
        sets: &["model.buffer=\"none\""],
    },
];

/// The drop of `design` with the bundled tolerances and step floor times `scale`.
fn run(design: &Design, guard: &str, scale: f64) -> Metrics {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper.toml");
    let mut doc = ProblemDoc::load(&path).expect("bundled problem loads");
    for s in design.sets {
        doc.set_assignment(s).expect("valid override");
    }
    doc.set_assignment(&format!("simulation.accuracy_guard={guard}"))
        .expect("valid guard");
    let mut problem = doc.resolve().expect("valid problem");
    problem.simulation = problem.simulation.scaled(scale);
    simulate(&problem, false)
        .unwrap_or_else(|e| panic!("{}: {e}", design.name))
        .metrics
}

/// One point of the figure.
struct Point {
    design: usize,
    guard: usize,
    scale: f64,
    error: f64,
    rhs: u64,
    wall: f64,
    uncertain: bool,
}

/// One panel's cost axis: its label, its decades (log10 range) and the cost of a point.
struct CostAxis {
    label: &'static str,
    decades: (f64, f64),
    cost: fn(&Point) -> f64,
}

/// The panels: error against RHS evaluations, and against wall time.
const AXES: [CostAxis; 2] = [
    CostAxis {
        label: "right-hand-side evaluations",
        decades: (4.0, 7.0),
        cost: |p| p.rhs as f64,
    },
    CostAxis {
        label: "wall time (s), runs sharing two cores",
        decades: (-3.0, 0.0),
        cost: |p| p.wall,
    },
];

/// Log-log SVG panels of error against each cost, one line per design and guard, with the
/// legend on the right.
fn svg(points: &[Point]) -> String {
    let (panel_w, h, left, gap, legend, top, bottom) =
        (520.0, 560.0, 80.0, 70.0, 330.0, 40.0, 60.0);
    let w = left + AXES.len() as f64 * panel_w + (AXES.len() - 1) as f64 * gap + legend;
    let (y0, y1) = (-7.0, 0.0); // log10 relative error
    let py = |y: f64| top + (y1 - y.max(ERROR_FLOOR).log10()) / (y1 - y0) * (h - top - bottom);
    let colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"];
    let mut out = String::new();
    let _ = write!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
         font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"{w}\" height=\"{h}\" \
         fill=\"white\"/>\n<text x=\"{}\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">\
         Peak CB force error against cost (reference: 1000x tighter)</text>\n",
        (w - legend + left) / 2.0
    );
    let _ = writeln!(
        out,
        "<text x=\"20\" y=\"{}\" text-anchor=\"middle\" transform=\"rotate(-90 20 {})\">\
         relative peak force error</text>",
        (h - bottom + top) / 2.0,
        (h - bottom + top) / 2.0
    );
    for (a, axis) in AXES.iter().enumerate() {
        let x_left = left + a as f64 * (panel_w + gap);
        let x_right = x_left + panel_w;
        let (x0, x1) = axis.decades;
        let px = |x: f64| x_left + (x.log10() - x0) / (x1 - x0) * panel_w;
        for e in (x0 as i32)..=(x1 as i32) {
            let x = px(10f64.powi(e));
            let _ = writeln!(
                out,
                "<line x1=\"{x}\" y1=\"{top}\" x2=\"{x}\" y2=\"{}\" stroke=\"#ddd\"/>\
                 <text x=\"{x}\" y=\"{}\" text-anchor=\"middle\">1e{e}</text>",
                h - bottom,
                h - bottom + 16.0
            );
        }
        for e in (y0 as i32)..=(y1 as i32) {
            let y = py(10f64.powi(e));
            let _ = writeln!(
                out,
                "<line x1=\"{x_left}\" y1=\"{y}\" x2=\"{x_right}\" y2=\"{y}\" stroke=\"#ddd\"/>\
                 <text x=\"{}\" y=\"{}\" text-anchor=\"end\">1e{e}</text>",
                x_left - 6.0,
                y + 4.0
            );
        }
        let _ = writeln!(
            out,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
            (x_left + x_right) / 2.0,
            h - 14.0,
            axis.label
        );
        let y_target = py(1e-2);
        let _ = writeln!(
            out,
            "<line x1=\"{x_left}\" y1=\"{y_target}\" x2=\"{x_right}\" y2=\"{y_target}\" \
             stroke=\"black\" stroke-dasharray=\"4 3\"/><text x=\"{}\" y=\"{}\">1 %</text>",
            x_left + 4.0,
            y_target - 4.0
        );
        for (d, colour) in colours.iter().enumerate().take(DESIGNS.len()) {
            for g in 0..GUARDS.len() {
                let line: Vec<&Point> = points
                    .iter()
                    .filter(|p| p.design == d && p.guard == g)
                    .collect();
                let path: Vec<String> = line
                    .iter()
                    .map(|p| format!("{:.1},{:.1}", px((axis.cost)(p)), py(p.error)))
                    .collect();
                let dash = if g == 0 { "5 4" } else { "none" };
                let _ = writeln!(
                    out,
                    "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.8\" \
                     stroke-dasharray=\"{dash}\"/>",
                    path.join(" "),
                    colour
                );
                for p in &line {
                    let _ = writeln!(
                        out,
                        "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{}\" fill=\"{}\"/>",
                        px((axis.cost)(p)),
                        py(p.error),
                        if p.scale == 1.0 { 5.0 } else { 3.0 },
                        colour
                    );
                }
            }
        }
    }
    let lx = w - legend + 16.0;
    for (d, design) in DESIGNS.iter().enumerate() {
        for (g, guard) in GUARDS.iter().enumerate() {
            let dash = if g == 0 { "5 4" } else { "none" };
            let ly = top + 20.0 + (d * 2 + g) as f64 * 20.0;
            let _ = writeln!(
                out,
                "<line x1=\"{lx}\" y1=\"{ly}\" x2=\"{}\" y2=\"{ly}\" stroke=\"{}\" \
                 stroke-width=\"1.8\" stroke-dasharray=\"{dash}\"/><text x=\"{}\" y=\"{}\" \
                 font-size=\"11\">{}, guard {guard}</text>",
                lx + 24.0,
                colours[d],
                lx + 30.0,
                ly + 4.0,
                design.name.split(" (").next().unwrap_or(design.name)
            );
        }
    }
    let _ = writeln!(
        out,
        "<text x=\"{lx}\" y=\"{}\" font-size=\"11\">large dots: bundled tolerances</text>\n</svg>",
        top + 20.0 + 8.0 * 20.0 + 10.0
    );
    out
}

fn main() {
    let figure = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/docs/images/work_precision.svg"
        )
        .to_string()
    });
    let references: Vec<Metrics> = DESIGNS
        .par_iter()
        .map(|d| run(d, "off", REFERENCE))
        .collect();
    let jobs: Vec<(usize, usize, f64)> = (0..DESIGNS.len())
        .flat_map(|d| (0..GUARDS.len()).flat_map(move |g| SCALES.map(|s| (d, g, s))))
        .collect();
    let points: Vec<Point> = jobs
        .par_iter()
        .map(|&(design, guard, scale)| {
            let m = run(&DESIGNS[design], GUARDS[guard], scale);
            let reference = references[design].peak_contact_force_n;
            Point {
                design,
                guard,
                scale,
                error: (m.peak_contact_force_n - reference).abs() / reference,
                rhs: m.rhs_evaluations,
                wall: m.wall_time_s,
                uncertain: m.numerically_uncertain,
            }
        })
        .collect();
    println!("| design | reference peak (N) | guard | tolerance x | peak error | RHS evaluations | wall time (ms) |");
    println!("| --- | --- | --- | --- | --- | --- | --- |");
    for p in &points {
        println!(
            "| {} | {:.2} | {} | {} | {:.2e}{} | {} | {:.1} |",
            DESIGNS[p.design].name,
            references[p.design].peak_contact_force_n,
            GUARDS[p.guard],
            p.scale,
            p.error,
            if p.uncertain { " (uncertain)" } else { "" },
            p.rhs,
            p.wall * 1e3
        );
    }
    std::fs::write(&figure, svg(&points)).expect("figure written");
    eprintln!("figure: {figure}");
}
