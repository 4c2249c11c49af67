//! The design report built from a real study: every figure the report promises, numbers that
//! come from the results files, reuse of those files, and a page Chromium draws cleanly.

use crate::common;

use std::path::{Path, PathBuf};

use common::browser::{
    assert_drawn, chromium, chromium_run, console_lines, layout_findings, CHROMIUM, LAYOUT_PROBE,
};
use rotordrop::problem::{label, ProblemDoc};
use rotordrop::progress::Quiet;
use rotordrop::report::build_report;
use rotordrop::study::Study;

/// Height of one panel of a line figure and of its title strip (px), as the report draws them.
const PANEL_H: u32 = 300;
const TITLE_H: u32 = 44;

/// A shortened paper study (0.05 s drops, a 5 x 3 grid, 12 optimiser evaluations, 32
/// uncertainty samples) with its results under `dir`.
fn small_study(dir: &Path) -> Study {
    let text = format!(
        r#"extends = "{}"
[simulation]
duration_s = 0.05
# The catcher-bearing section spins the recommended design down: to 19000 rpm, not to rest,
# so that the report stays a test of the page rather than of a 300 s spin-down.
rest_speed_rpm = 19000.0
[optimise]
max_evals = 12
[uncertainty]
samples = 32
sensitivity_samples = 16
bootstrap = 200
[sweep]
[[sweep.axis]]
key = "buffer.stiffness_n_per_m"
min = 1.0e4
max = 1.0e8
points = 5
scale = "log"
[[sweep.axis]]
key = "buffer.damping_n_s_per_m"
min = 0.0
max = 10000.0
points = 3
"#,
        common::two_speed_paper(dir).display()
    );
    let path = dir.join("small.toml");
    std::fs::write(&path, text).unwrap();
    let mut study = Study::from_doc(ProblemDoc::load(&path).unwrap()).unwrap();
    study.results_dir = dir.join("results");
    study
}

const FIGURES: [&str; 14] = [
    "force-map-1",
    "force-map-2",
    "collision-map-1",
    "collision-map-2",
    "orbit-1",
    "orbit-2",
    "orbit-3",
    "orbit-4",
    "time-1",
    "time-2",
    "convergence",
    "cb-spin-down",
    "cb-energy",
    "uncertainty-sensitivity",
];

#[test]
fn report_holds_every_figure_and_the_recommendation_and_reuses_results() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_study(dir.path());
    let out = dir.path().join("report");
    let first = build_report(&study, &out, &Quiet).unwrap();
    assert!(first.sweep_simulated > 0 && first.designs_simulated > 0);

    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    for id in FIGURES {
        assert!(
            out.join("figures").join(format!("{id}.svg")).exists(),
            "{id}.svg missing"
        );
        assert!(
            md.contains(&format!("figures/{id}.svg")),
            "{id} not in report.md"
        );
        assert!(html.contains(id), "{id} not in index.html");
    }
    // The recommendation is the optimiser's best, as its log holds it, in its unit.
    for (key, value) in &first.recommended {
        assert!(
            md.contains(&label::value_of(key, *value)),
            "{key} = {value} not in the report as {}",
            label::value_of(key, *value)
        );
    }
    for heading in [
        "Recommendation",
        "Design window",
        "Sensitivity",
        "Comparison with the paper",
        "Numerical convergence",
        "Catcher bearing",
        "Robustness: uncertainty",
    ] {
        assert!(md.contains(heading), "no {heading} section");
    }
    // The catcher-bearing compliance table lists every criterion with a verdict.
    for criterion in [
        "| peak load per bearing against C\\_0 |",
        "| contact stress of the most loaded ball |",
        "| temperature rise (race or sleeve) |",
        "| internal clearance after thermal growth |",
        "| rotor orbit inside the AMB gap |",
        "| no whirl over the spin-down |",
        "| drops survived (fatigue, L10) |",
    ] {
        assert!(md.contains(criterion), "no `{criterion}` row: {md}");
    }
    // Every margin is a finite fraction, the clearances' of their cold values.
    assert!(!md.contains("inf %") && !md.contains("NaN"), "{md}");
    // The bundled bearing is rated, so its fatigue life is estimated, against 10 drops.
    let drops = md
        .lines()
        .find(|l| l.starts_with("| drops survived (fatigue, L10)"))
        .expect("the compliance table's drops row");
    assert!(
        !drops.contains("not estimated") && drops.contains("| &gt; 10 |"),
        "{drops}"
    );
    // Without a buffer the catcher bearing takes some 8 x its static rating at 30000 rpm
    // (33.6 kN against C_0 = 4.3 kN measured): a drop outside the elastic ball law's validity,
    // listed beside its orbit.
    assert!(
        md.contains(
            "no buffer at 30000 rpm: outside the model's validity (cb\\_overloaded): load per \
             bearing"
        ),
        "no validity warning for the shown drops: {md}"
    );
    for legend in ["Fig. 5(a)", "Fig. 5(b)", "no buffer", "recommended"] {
        assert!(html.contains(legend), "{legend} not drawn");
    }

    recommendation_names_every_failing_row(&md);

    // A second report simulates no sweep case and no optimiser design again. It runs on one
    // thread, its analyses one after another rather than side by side, and says the same.
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let second = one_thread
        .install(|| build_report(&study, &out, &Quiet))
        .unwrap();
    assert_eq!((second.sweep_simulated, second.designs_simulated), (0, 0));
    assert_eq!(second.recommended, first.recommended);
    let again = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        again == md,
        "the report on one thread differs from the one on all"
    );
}

/// The cells of a Markdown table row.
fn cells(row: &str) -> Vec<&str> {
    row.trim_matches('|').split(" | ").map(str::trim).collect()
}

/// The Recommendation of report page `md` gives one verdict: it never claims every requirement
/// met, and it names each failing row of the compliance table, the input that decides it and
/// the value of that input that passes, as the table gives them.
fn recommendation_names_every_failing_row(md: &str) {
    let start = md.find("## Recommendation").expect("a Recommendation");
    let end = md[start + 3..]
        .find("\n## ")
        .map_or(md.len(), |e| start + 3 + e);
    let recommendation = &md[start..end];
    assert!(
        !recommendation.contains("meets every requirement"),
        "{recommendation}"
    );
    for sentence in ["Checked against: ", "Over: the drop window", "Result: "] {
        assert!(
            recommendation.contains(sentence),
            "no `{sentence}`: {recommendation}"
        );
    }
    let header = md
        .lines()
        .find(|l| l.starts_with("| criterion | value | limit |"))
        .expect("the compliance table");
    let columns = cells(header);
    let column = |name: &str| columns.iter().position(|c| *c == name).expect(name);
    let (verdict, to_pass) = (column("verdict"), column("what it takes to pass"));
    let failing: Vec<Vec<&str>> = md
        .lines()
        .map(cells)
        .filter(|c| c.len() == columns.len() && c[verdict] == "FAIL")
        .collect();
    // Measured on this study: the spin-down from 30000 to 19000 rpm heats the race by
    // some 100 K, past the 80 K limit, and closes the 2.5 um internal clearance.
    assert!(
        failing
            .iter()
            .any(|c| c[0] == "temperature rise (race or sleeve)"),
        "{md}"
    );
    for row in &failing {
        assert!(
            recommendation.contains(&format!("FAIL: {}: {}", row[0], row[1])),
            "`{}` failing, not in the Recommendation: {recommendation}",
            row[0]
        );
        if row[0].contains("thermal growth") || row[0].starts_with("temperature") {
            for input in [
                "thermal.race\\_conductance\\_w\\_per\\_k",
                "catcher\\_bearing.radial\\_clearance\\_m",
                "rotor.brake\\_torque\\_n\\_m",
            ] {
                assert!(row[to_pass].contains(input), "{input} not in {row:?}");
            }
            assert!(row[to_pass].contains("passes from"), "{row:?}");
            assert!(
                recommendation.contains(row[to_pass]),
                "{row:?}: {recommendation}"
            );
        }
    }
}

/// Sets `column` of the first `count` rows of `scenario` in the sweep file to `value`.
fn edit_sweep(path: &Path, scenario: &str, column: &str, value: &str, count: usize) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let header: Vec<&str> = lines[1].split(',').collect();
    let c = header.iter().position(|h| *h == column).unwrap();
    let s = header.iter().position(|h| *h == "scenario").unwrap();
    let rows: Vec<usize> = (2..lines.len())
        .filter(|&i| lines[i].split(',').nth(s) == Some(scenario))
        .take(count)
        .collect();
    assert!(!rows.is_empty(), "no row of {scenario}");
    for row in rows {
        let mut cells: Vec<String> = lines[row].split(',').map(String::from).collect();
        cells[c] = value.to_string();
        lines[row] = cells.join(",");
    }
    std::fs::write(path, lines.join("\n") + "\n").unwrap();
}

#[test]
fn report_numbers_come_from_the_results_files() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_study(dir.path());
    let out = dir.path().join("report");
    let outcome = build_report(&study, &out, &Quiet).unwrap();
    let map = || std::fs::read_to_string(out.join("figures/force-map-1.svg")).unwrap();
    assert!(!map().contains("7.77×10⁷"));
    edit_sweep(
        &outcome.sweep,
        "rotor.speed_rpm=20000",
        "peak_contact_force_n",
        "77700000",
        1,
    );
    // Every drop of the first map is marked with two validity warnings.
    edit_sweep(
        &outcome.sweep,
        "rotor.speed_rpm=20000",
        "warnings",
        "no_impact;cb_overloaded",
        usize::MAX,
    );
    build_report(&study, &out, &Quiet).unwrap();
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains(
            "Validity warnings among its 15 drops (kind in how many): cb\\_overloaded in 15, \
             no\\_impact in 15."
        ),
        "the first map's caption does not count the edited warnings: {md}"
    );
    // The recommendation's table lists each scenario's validity warnings.
    assert!(md.contains("| validity warnings |"), "{md}");
    assert!(
        map().contains("max 7.77×10⁷"),
        "the map does not show the edited peak"
    );
    // The other speed's map is untouched.
    assert!(
        !std::fs::read_to_string(out.join("figures/force-map-2.svg"))
            .unwrap()
            .contains("7.77×10⁷")
    );
}

#[test]
fn chromium_draws_the_design_report_cleanly() {
    assert!(
        Path::new(CHROMIUM).exists(),
        "{CHROMIUM} is missing: install it with `apt-get update && apt-get install -y chromium` (CI's .ci/run does this)"
    );
    let dir = tempfile::tempdir().unwrap();
    let study = small_study(dir.path());
    let out: PathBuf = dir.path().join("report");
    build_report(&study, &out, &Quiet).unwrap();
    let index = out.join("index.html");
    let log = chromium(&index, &["--dump-dom".into()]);
    assert!(
        console_lines(&log).is_empty(),
        "console: {}",
        console_lines(&log).join("\n")
    );
    let shot = dir.path().join("shot.png");
    chromium(&index, &[format!("--screenshot={}", shot.display())]);
    assert_drawn(&shot, 5_000);
    layout_fits_a_1400_px_window(&out);
}

/// The page laid out in a 1400 x 900 window: no table or figure wider than the window, no
/// SVG text outside its figure, and the recommended design's contact force filling a tenth
/// of its panel at least, as the browser measures them.
fn layout_fits_a_1400_px_window(out: &Path) {
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    let probe = LAYOUT_PROBE
        .replace("PANEL_H", &PANEL_H.to_string())
        .replace("TITLE_H", &TITLE_H.to_string());
    let probed = out.join("probed.html");
    std::fs::write(&probed, page.replace("</body>", &format!("{probe}</body>"))).unwrap();
    let (_, dom) = chromium_run(&probed, (1400, 900), &["--dump-dom".into()]);
    let findings = layout_findings(&dom);
    let (traces, faults): (Vec<&String>, Vec<&String>) =
        findings.iter().partition(|f| f.starts_with("trace "));
    assert!(
        faults.is_empty(),
        "layout at 1400 x 900:\n{}",
        faults
            .iter()
            .map(|f| f.as_str())
            .collect::<Vec<_>>()
            .join("\n")
    );
    let [trace] = traces[..] else {
        panic!("no recommended trace measured: {findings:?}");
    };
    let parts: Vec<&str> = trace.split(' ').collect();
    let (height, panel): (f64, f64) = (parts[2].parse().unwrap(), parts[3].parse().unwrap());
    assert!(
        height >= 0.1 * panel,
        "the recommended design's force trace spans {height} of its panel's {panel}: {trace}"
    );
}

#[test]
fn a_listed_design_with_a_bad_key_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    let text = format!(
        "extends = \"{}\"\n[[report.design]]\nlabel = \"typo\"\n\"buffer.stifness_n_per_m\" = 1e6\n",
        common::two_speed_paper(dir.path()).display()
    );
    std::fs::write(&path, text).unwrap();
    let mut study = Study::from_doc(ProblemDoc::load(&path).unwrap()).unwrap();
    study.results_dir = dir.path().join("results");
    let err = build_report(&study, &dir.path().join("report"), &Quiet).unwrap_err();
    let message = err.to_string();
    assert_eq!(err.exit_code(), 2, "{message}");
    assert!(
        message.contains("buffer.stifness_n_per_m")
            && message.contains("did you mean `stiffness_n_per_m`"),
        "{message}"
    );
    assert!(
        !dir.path().join("results").exists(),
        "work was done before the check"
    );
}

#[test]
fn a_listed_design_with_a_bad_value_is_named_where_it_is_written() {
    // The design is written in a middle file of the chain; each bad value is named at that
    // file's line, not at the top file, and before any work.
    let dir = tempfile::tempdir().unwrap();
    let base = common::two_speed_paper(dir.path());
    for (entry, key, needles) in [
        (
            "\"buffer.stiffness_n_per_m\" = -5e4",
            "buffer.stiffness_n_per_m",
            vec!["= -50000", "(N/m)"],
        ),
        (
            "\"contact.friction_static\" = 0.1",
            "contact.friction_static",
            vec!["= 0.1", "mu_s >= mu_d"],
        ),
        (
            "\"amb.stiffness_n_per_m\" = 10.0",
            "amb.stiffness_n_per_m",
            vec!["= 10", "cannot levitate"],
        ),
    ] {
        let middle = dir.path().join("middle.toml");
        std::fs::write(
            &middle,
            format!(
                "extends = {:?}\n\n[[report.design]]\nlabel = \"listed\"\n{entry}\n",
                base.display().to_string()
            ),
        )
        .unwrap();
        let top = dir.path().join("top.toml");
        std::fs::write(&top, "extends = \"middle.toml\"\n").unwrap();
        let mut study = Study::from_doc(ProblemDoc::load(&top).unwrap()).unwrap();
        study.results_dir = dir.path().join("results");
        let err = build_report(&study, &dir.path().join("report"), &Quiet).unwrap_err();
        let message = err.to_string();
        assert_eq!(err.exit_code(), 2, "{message}");
        let place = format!("{}, line 5: `report.design[0].{key}`", middle.display());
        assert!(message.contains(&place), "{entry}: {message}");
        for needle in needles {
            assert!(message.contains(needle), "{entry}: {message}");
        }
        assert!(
            !dir.path().join("results").exists(),
            "work was done before the check"
        );
    }
}

/// The realistic two-plane machine's study, shortened (0.04 s drops at its running speed, the
/// designs built exactly, a 3 x 2 grid of plane B's buffer, 16 optimiser evaluations, the
/// catcher-bearing check spun down to 19900 rpm rather than to rest).
fn small_two_plane_study(dir: &Path) -> Study {
    let text = format!(
        r#"extends = "{}"
[simulation]
duration_s = 0.04
rest_speed_rpm = 19900.0
[scenarios.vary]
"rotor.speed_rpm" = [20000.0]
"amb.drop_phase_deg" = [0.0]
[optimise]
max_evals = 16
[design]
[[design.variable]]
key = "two_plane.a.buffer.stiffness_n_per_m"
min = 1.0e5
max = 1.0e8
[[design.variable]]
key = "two_plane.a.buffer.damping_n_s_per_m"
min = 0.0
max = 10000.0
[[design.variable]]
key = "two_plane.b.buffer.stiffness_n_per_m"
min = 1.0e5
max = 1.0e8
[[design.variable]]
key = "two_plane.b.buffer.damping_n_s_per_m"
min = 0.0
max = 10000.0
[sweep]
[[sweep.axis]]
key = "two_plane.b.buffer.stiffness_n_per_m"
min = 1.0e6
max = 1.0e7
points = 3
scale = "log"
[[sweep.axis]]
key = "two_plane.b.buffer.damping_n_s_per_m"
min = 2000.0
max = 8000.0
points = 2
"#,
        common::problem_path("two-plane.toml").display()
    );
    let path = dir.join("small-two-plane.toml");
    std::fs::write(&path, text).unwrap();
    let mut study = Study::from_doc(ProblemDoc::load(&path).unwrap()).unwrap();
    study.results_dir = dir.join("results");
    study
}

#[test]
fn a_two_plane_report_recommends_a_buffer_for_each_plane_and_draws_both() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_two_plane_study(dir.path());
    let out = dir.path().join("report");
    let built = build_report(&study, &out, &Quiet).unwrap();
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    // A recommendation for each plane's K_f and C_f, inside its bounds.
    for plane in ["a", "b"] {
        for (key, max) in [("stiffness_n_per_m", 1e8), ("damping_n_s_per_m", 1e4)] {
            let key = format!("two_plane.{plane}.buffer.{key}");
            let value = built.recommended[&key];
            assert!((0.0..=max).contains(&value), "{key} = {value}");
            assert!(
                md.contains(&label::value_of(&key, value)),
                "{key} not in the report as {}",
                label::value_of(&key, value)
            );
        }
    }
    // Each plane's orbits, and each bearing's force in the time histories and the tables.
    for design in 1..=3 {
        for id in [format!("orbit-{design}"), format!("orbit-{design}-b")] {
            assert!(
                out.join("figures").join(format!("{id}.svg")).exists(),
                "{id}"
            );
        }
    }
    let time = std::fs::read_to_string(out.join("figures/time-1.svg")).unwrap();
    for legend in ["recommended, bearing A", "recommended, bearing B"] {
        assert!(time.contains(legend), "no `{legend}` force history");
    }
    for row in [
        "| bearing A: peak contact force (N) |",
        "| bearing B: peak contact force (N) |",
        "| bearing B: whirl class |",
        "| no whirl over the spin-down |",
    ] {
        assert!(md.contains(row), "no `{row}` row: {md}");
    }
    // Each compliance row names the bearing its worst value is of.
    let compliance = md
        .lines()
        .find(|l| l.starts_with("| peak load per bearing against C\\_0 |"))
        .expect("the C_0 row");
    assert!(
        compliance.contains("(bearing A)") || compliance.contains("(bearing B)"),
        "{compliance}"
    );
    // The spin-down figure draws each bearing's race.
    let spin = std::fs::read_to_string(out.join("figures/cb-spin-down.svg")).unwrap();
    for legend in [
        "rotor, ",
        "race A, ",
        "race B, ",
        "sleeve A, ",
        "sleeve B, ",
    ] {
        assert!(spin.contains(legend), "no `{legend}` spin-down curve");
    }
    // The static collision border of each plane, from its lever-rule share of the 30 kg rotor:
    // 25.75 % and 74.25 % of 294.3 N over s = 0.15 mm.
    for border in ["5.05×10⁵ N/m at bearing A", "1.46×10⁶ N/m at bearing B"] {
        assert!(md.contains(border), "no `{border}`: {md}");
    }
    assert!(!md.contains("NaN") && !md.contains("inf %"), "{md}");
}
