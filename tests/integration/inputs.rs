//! Inputs that are finite but meaningless, alone or together, are refused before any drop
//! with exit code 2 and a message naming the file, the key, the value and what is allowed;
//! `--set` refuses what it cannot apply; a result outside the model's validity carries a
//! warning; and one results file has one writer at a time.

use crate::common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{assert_input_failure, extending_paper, rotordrop_in};

/// Runs `simulate` on a problem extending paper.toml with `body`, and checks that it fails as
/// bad input naming the file, the line and every needle.
fn assert_simulate_rejected(body: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let problem = extending_paper(dir.path(), "bad.toml", body);
    let problem = problem.display().to_string();
    let out = rotordrop_in(dir.path(), &["simulate", &problem]);
    let stderr = assert_input_failure(&out, body, needles);
    assert!(
        stderr.contains(&format!("{problem}, line ")),
        "file and line not named: {stderr}"
    );
}

/// Every rule, each as (the value written into a problem extending paper.toml, the key blamed,
/// the value as printed, what the message says is allowed).
const RULES: &[(&str, &str, &str, &str)] = &[
    // Ranges: a physical bound on both sides.
    (
        "[rotor]\nmass_kg = 1e9",
        "rotor.mass_kg",
        "1e9",
        "(0, 100000] (kg)",
    ),
    (
        "[rotor]\nbrake_torque_n_m = -1.0",
        "rotor.brake_torque_n_m",
        "-1",
        "[0, 1000000] (N m)",
    ),
    (
        "[buffer]\nrotor_clearance_m = 10.0",
        "buffer.rotor_clearance_m",
        "10",
        "(0, 1] (m)",
    ),
    (
        "[contact]\nfriction_static = 50.0",
        "contact.friction_static",
        "50",
        "[0, 1.5]",
    ),
    (
        "[catcher_bearing]\nyoungs_modulus_pa = 1.0",
        "catcher_bearing.youngs_modulus_pa",
        "1",
        "[1e9, 1.2e12] (Pa",
    ),
    (
        "[catcher_bearing]\nconformity = 3.0",
        "catcher_bearing.conformity",
        "3",
        "(0.5, 1]",
    ),
    (
        "[simulation]\nduration_s = 1e-300",
        "simulation.duration_s",
        "1e-300",
        "[0.0001, 100] (s",
    ),
    // Angles: within one turn, never reduced from far beyond it.
    (
        "[amb]\ndrop_phase_deg = 1e300",
        "amb.drop_phase_deg",
        "1e300",
        "[-360, 360] (deg)",
    ),
    (
        "[catcher_bearing]\nball_offset_deg = nan",
        "catcher_bearing.ball_offset_deg",
        "NaN",
        "[-360, 360] (deg)",
    ),
    // The ball set against the pitch circle, the ring section and the width.
    (
        "[catcher_bearing]\nouter_diameter_m = 0.02",
        "catcher_bearing.outer_diameter_m",
        "0.02",
        "must exceed catcher_bearing.bore_diameter_m = 0.025 m",
    ),
    (
        "[catcher_bearing]\nball_count = 64",
        "catcher_bearing.ball_count",
        "64",
        "at most 22 such balls fit",
    ),
    (
        "[catcher_bearing]\nball_diameter_m = 0.01",
        "catcher_bearing.ball_diameter_m",
        "0.01",
        "d_m - D_b > d_i",
    ),
    (
        "[catcher_bearing]\npitch_diameter_m = 0.039",
        "catcher_bearing.pitch_diameter_m",
        "0.039",
        "d_m + D_b < d_e",
    ),
    (
        "[catcher_bearing]\nwidth_m = 0.004",
        "catcher_bearing.width_m",
        "0.004",
        "B >= D_b = 0.004762 m",
    ),
    (
        "[catcher_bearing]\nradial_clearance_m = 1e-3",
        "catcher_bearing.radial_clearance_m",
        "0.001",
        "5 % of the ball diameter",
    ),
    // Clearances against the radii and against each other.
    (
        "[sleeve]\nrace_clearance_m = 0.012",
        "sleeve.race_clearance_m",
        "0.012",
        "at most 0.1 of the bore radius d_i / 2 = 0.0125 m, i.e. 0.00125 m",
    ),
    (
        "[buffer]\nrotor_clearance_m = 2e-3",
        "buffer.rotor_clearance_m",
        "0.002",
        "at most 0.1 of the bore radius",
    ),
    (
        "[amb]\nair_gap_m = 1.0",
        "amb.air_gap_m",
        "1",
        "bore radius",
    ),
    (
        "[buffer]\nrotor_clearance_m = 0.4e-3",
        "buffer.rotor_clearance_m",
        "0.0004",
        "c + s = 0.000525 m",
    ),
    (
        "[model]\nbuffer = \"none\"\n[amb]\nair_gap_m = 0.1e-3",
        "amb.air_gap_m",
        "0.0001",
        "rotor's travel to the catcher bearing, c = 0.000125 m",
    ),
    (
        "[rotor]\neccentricity_m = 0.15e-3",
        "rotor.eccentricity_m",
        "0.00015",
        "smaller than every clearance",
    ),
    (
        "[contact]\npenetration_limit_m = 1e-3",
        "contact.penetration_limit_m",
        "0.001",
        "clearance sleeve.race_clearance_m = 0.000125 m",
    ),
    // Friction: mu_s >= mu_d, blaming the coefficient that was written.
    (
        "[contact]\nfriction_dynamic = 0.5",
        "contact.friction_dynamic",
        "0.5",
        "must be <= contact.friction_static = 0.3",
    ),
    (
        "[contact]\nfriction_static = 0.1",
        "contact.friction_static",
        "0.1",
        "must be >= contact.friction_dynamic = 0.2",
    ),
    // The run against the drop's length.
    (
        "[simulation]\noutput_interval_s = 1.0",
        "simulation.output_interval_s",
        "1",
        "at most simulation.duration_s = 0.1 s",
    ),
];

#[test]
fn every_rule_names_file_line_key_value_and_what_is_allowed() {
    for (body, key, value, allowed) in RULES {
        assert_simulate_rejected(body, &[&format!("`{key}` = {value}:"), allowed]);
    }
}

/// Every numeric leaf of `table` under the dotted `prefix`.
fn numeric_keys(table: &toml::Table, prefix: &str, keys: &mut Vec<String>) {
    for (key, value) in table {
        let key = format!("{prefix}.{key}");
        match value {
            toml::Value::Table(inner) => numeric_keys(inner, &key, keys),
            v if v.is_float() || v.is_integer() => keys.push(key),
            _ => {}
        }
    }
}

#[test]
fn every_number_of_the_machine_and_the_run_is_bounded_on_both_sides() {
    // The planar paper's numbers, and the two-plane machine's (its [two_plane] section and
    // each plane's positions among them).
    for (file, least) in [("paper.toml", 50), ("two-plane.toml", 55)] {
        let doc = rotordrop::problem::ProblemDoc::load(&common::problem_path(file)).unwrap();
        let mut keys = Vec::new();
        for section in rotordrop::problem::MACHINE_SECTIONS {
            if let Some(table) = doc.table().get(section).and_then(|v| v.as_table()) {
                numeric_keys(table, section, &mut keys);
            }
        }
        assert!(keys.len() > least, "{file}: {keys:?}");
        assert_bounded(&doc, &keys);
    }
}

/// Setting each of `keys` of `doc` to +-1e300 is refused, naming the key and the value.
fn assert_bounded(doc: &rotordrop::problem::ProblemDoc, keys: &[String]) {
    for key in keys {
        for value in ["1e300", "-1e300"] {
            let mut doc = doc.clone();
            doc.set_assignment(&format!("{key}={value}")).unwrap();
            let err = doc
                .resolve()
                .expect_err(&format!("{key} = {value} accepted"));
            assert_eq!(err.exit_code(), 2);
            let message = err.to_string();
            assert!(
                message.contains(&format!("`{key}` = {value}")),
                "{key} = {value} not blamed: {message}"
            );
        }
    }
}

#[test]
fn the_paper_problems_pass_every_rule() {
    for name in [
        "paper.toml",
        "paper-sweep.toml",
        "no-buffer.toml",
        "two-plane-paper.toml",
        "two-plane.toml",
    ] {
        let doc = rotordrop::problem::ProblemDoc::load(&common::problem_path(name)).unwrap();
        doc.resolve().unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn set_blames_the_key_it_changed_with_a_compact_number() {
    let out = rotordrop_in(
        Path::new(env!("CARGO_MANIFEST_DIR")),
        &[
            "simulate",
            "problems/paper.toml",
            "--set",
            "contact.friction_dynamic=1e300",
        ],
    );
    let stderr = assert_input_failure(
        &out,
        "friction_dynamic=1e300",
        &["--set", "`contact.friction_dynamic` = 1e300:", "[0, 1.5]"],
    );
    assert!(!stderr.contains("friction_static"), "{stderr}");
    assert!(stderr.len() < 200, "message not compact: {stderr}");
}

#[test]
fn a_bad_value_in_an_extended_file_names_that_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let paper = std::fs::read_to_string(common::problem_path("paper.toml")).unwrap();
    let base = dir.path().join("base.toml");
    std::fs::write(&base, paper.replace("mass_kg = 5.0", "mass_kg = -5.0")).unwrap();
    let top = dir.path().join("top.toml");
    std::fs::write(&top, "extends = \"base.toml\"\n").unwrap();
    let out = rotordrop_in(dir.path(), &["simulate", top.to_str().unwrap()]);
    assert_input_failure(
        &out,
        "bad base",
        &[
            &format!("{}, line 6", base.display()),
            "`rotor.mass_kg` = -5:",
        ],
    );
}

#[test]
fn a_bad_value_written_as_a_dotted_key_or_inline_table_names_the_file_that_writes_it() {
    // The extended file writes the same key in plain form, in its `[rotor]` section: a search
    // line by line, header by header, found that line and blamed a file whose value is fine.
    let dir = tempfile::tempdir().unwrap();
    let base = common::problem_path("paper.toml").display().to_string();
    for (body, line) in [
        ("rotor.mass_kg = -5.0\n", 3),
        ("rotor = { mass_kg = -5.0 }\n", 3),
        ("[rotor]\n\"mass_kg\" = -5.0\n", 4),
        ("[amb]\n[rotor] # the shaft\nmass_kg = -5.0\n", 5),
    ] {
        let top = dir.path().join("top.toml");
        std::fs::write(&top, format!("extends = {base:?}\n# dotted\n{body}")).unwrap();
        let out = rotordrop_in(dir.path(), &["simulate", top.to_str().unwrap()]);
        let stderr = assert_input_failure(
            &out,
            body,
            &[
                &format!("{}, line {line}", top.display()),
                "`rotor.mass_kg` = -5:",
            ],
        );
        assert!(!stderr.contains("paper.toml"), "{body}: {stderr}");
    }
}

#[test]
fn extends_errors_name_the_file_that_refers() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("a-directory")).unwrap();
    for (target, needles) in [
        ("\"\"", vec!["`extends` = \"\":", "leave the key out"]),
        (
            "\"no-such.toml\"",
            vec![
                "`extends` = \"no-such.toml\":",
                "no-such.toml: No such file",
            ],
        ),
        (
            "\"a-directory\"",
            vec!["`extends` = \"a-directory\":", "a directory, not a file"],
        ),
    ] {
        let top = dir.path().join("top.toml");
        std::fs::write(&top, format!("# a comment\nextends = {target}\n")).unwrap();
        let out = rotordrop_in(dir.path(), &["simulate", top.to_str().unwrap()]);
        let stderr = assert_input_failure(&out, target, &needles);
        assert!(
            stderr.contains(&format!("{}, line 2", top.display())),
            "{stderr}"
        );
    }
}

/// A section or a distribution written as a plain value is told what it must be in the file's
/// terms, not by the type the deserialiser names.
#[test]
fn a_section_or_distribution_written_as_a_number_says_what_it_must_be() {
    assert_simulate_rejected(
        "rotor = 5\n",
        &["`rotor` = 5", "must be a table of keys", "not a number"],
    );
    let dir = tempfile::tempdir().unwrap();
    let body = "[uncertainty.vary]\n\"sleeve.mass_kg\" = 5\n";
    let problem = extending_paper(dir.path(), "bad.toml", body);
    let out = rotordrop_in(dir.path(), &["uncertainty", &problem.display().to_string()]);
    let stderr = assert_input_failure(
        &out,
        body,
        &[
            "`uncertainty.vary.sleeve.mass_kg` = 5",
            "must be a distribution, e.g. { distribution = \"normal\"",
        ],
    );
    assert!(!stderr.contains("enum"), "{stderr}");
}

#[test]
fn set_refuses_keys_it_cannot_apply() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for (command, assignment, needles) in [
        (
            "simulate",
            "extends=other.toml",
            vec!["`extends`", "top-level keys"],
        ),
        (
            "simulate",
            "description=x",
            vec!["`description`", "top-level keys"],
        ),
        (
            "sweep",
            "bogus.key=1",
            vec!["`bogus.key`", "one of: rotor, sleeve"],
        ),
        (
            "simulate",
            "objective.force_metric=bogus",
            vec![
                "`objective.force_metric` = \"bogus\"",
                "`simulate` runs one drop",
            ],
        ),
        (
            "simulate",
            "sweep.axis=1",
            vec!["`sweep.axis`", "[sweep] is read by sweep, report"],
        ),
        (
            "simulate",
            "rotor.mass_kg.x=7",
            vec![
                "`rotor.mass_kg.x` = 7:",
                "`mass_kg` is a value (5), not a section",
            ],
        ),
        (
            "optimize",
            "scenarios.vary={\"rotor.speed_rpm\"={min=10000.0}}",
            vec![
                "--set: `scenarios.vary.rotor.speed_rpm.max` = (missing)",
                "add it to the table that --set gives",
            ],
        ),
        (
            "optimize",
            "scenarios.vary.\"rotor.speed_rpm\".max=2e4",
            vec![
                "joined by `.`",
                "set with its whole table",
                "--set 'scenarios.vary={\"rotor.speed_rpm\"={min=10000.0,max=30000.0}}'",
            ],
        ),
    ] {
        let out = rotordrop_in(root, &[command, "problems/paper.toml", "--set", assignment]);
        assert_input_failure(&out, assignment, &needles);
    }
}

#[test]
fn set_of_a_section_a_command_does_not_read_is_refused_naming_its_readers() {
    let dir = tempfile::tempdir().unwrap();
    let problem = extending_paper(dir.path(), "small.toml", common::SMALL_SWEEP);
    let problem = problem.to_str().unwrap();
    for (command, assignment, readers) in [
        (
            "sweep",
            "optimise.seed=3",
            "[optimise] is read by optimize, report",
        ),
        (
            "sweep",
            "uncertainty.samples=3",
            "[uncertainty] is read by uncertainty, report",
        ),
        (
            "sweep",
            "report.no_buffer=false",
            "[report] is read by report",
        ),
        (
            "sweep",
            "design.variable=[]",
            "[design] is read by optimize, uncertainty, report",
        ),
        (
            "optimize",
            "sweep.axis=[]",
            "[sweep] is read by sweep, report",
        ),
        (
            "optimize",
            "report.no_buffer=false",
            "[report] is read by report",
        ),
        (
            "optimize",
            "uncertainty.samples=3",
            "only with uncertainty.max_failure_probability",
        ),
        (
            "uncertainty",
            "optimise.seed=3",
            "[optimise] is read by optimize, report",
        ),
        (
            "uncertainty",
            "sweep.axis=[]",
            "[sweep] is read by sweep, report",
        ),
    ] {
        let out = rotordrop_in(dir.path(), &[command, problem, "--set", assignment]);
        let key = assignment.split('=').next().unwrap();
        let context = format!("{command} --set {assignment}");
        assert_input_failure(
            &out,
            &context,
            &[
                "--set",
                &format!("`{key}`"),
                &format!("`{command}` reads"),
                readers,
            ],
        );
        assert!(
            !dir.path().join("results").exists(),
            "{context}: wrote results"
        );
    }
}

/// `sweep` of `problem` in `dir` with each of `sets` as a `--set`; the run must succeed.
/// Returns its summary line.
fn sweep_with_sets(dir: &Path, problem: &Path, sets: &[&str]) -> String {
    let mut args = vec!["sweep", problem.to_str().unwrap()];
    for set in sets {
        args.extend(["--set", set]);
    }
    let out = rotordrop_in(dir, &args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{sets:?}: {stderr}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn set_of_a_section_a_command_reads_still_applies() {
    let dir = tempfile::tempdir().unwrap();
    let problem = extending_paper(dir.path(), "small.toml", common::SMALL_SWEEP);
    // Two K_f points under both speeds: four cases, not the file's twelve.
    let axis =
        "sweep.axis=[{key = \"buffer.stiffness_n_per_m\", min = 1e6, max = 2e6, points = 2}]";
    let first = sweep_with_sets(
        dir.path(),
        &problem,
        &[axis, "objective.required_margin=0.2"],
    );
    assert!(
        first.contains("4 of 4 cases in shard 1/1: 4 simulated"),
        "{first}"
    );
    // The objective scores every row: rows scored under another margin are not reused.
    let second = sweep_with_sets(dir.path(), &problem, &[axis]);
    assert!(
        second.contains("4 of 4 cases in shard 1/1: 4 simulated"),
        "{second}"
    );
}

#[test]
fn design_bounds_are_checked_against_the_other_keys_and_each_other() {
    let variable = |key: &str, min: &str, max: &str| {
        format!("[[design.variable]]\nkey = \"{key}\"\nmin = {min}\nmax = {max}\n")
    };
    for (body, needles) in [
        (
            variable("contact.friction_dynamic", "0.1", "0.5"),
            vec![
                "design.variable[0]",
                "`contact.friction_dynamic` = 0.5:",
                "contact.friction_static = 0.3",
            ],
        ),
        (
            variable("buffer.stiffness_n_per_m", "1e9", "1e8"),
            vec!["`design.variable[0].min` = 1e9 (max 1e8):", "min < max"],
        ),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let problem = extending_paper(dir.path(), "design.toml", &body);
        let out = rotordrop_in(dir.path(), &["optimize", problem.to_str().unwrap()]);
        let stderr = assert_input_failure(&out, &body, &needles);
        let line = format!("{}, line ", problem.display());
        assert!(
            stderr.contains(&line),
            "{body}: file and line not named: {stderr}"
        );
        assert!(!dir.path().join("results").exists());
    }
}

/// `simulate --json` of paper.toml with `args`, parsed.
fn simulate_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["simulate", "problems/paper.toml", "--json"];
    all.extend(args);
    let out = rotordrop_in(Path::new(env!("CARGO_MANIFEST_DIR")), &all);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn warning_kinds(json: &serde_json::Value) -> Vec<String> {
    json["warnings"]
        .as_array()
        .expect("warnings is a list")
        .iter()
        .map(|w| {
            assert!(w["message"].as_str().is_some_and(|m| !m.is_empty()), "{w}");
            w["kind"].as_str().unwrap().to_string()
        })
        .collect()
}

#[test]
fn warning_kinds_are_named_alike_in_json_and_as_text() {
    use rotordrop::metrics::WarningKind;
    for kind in WarningKind::ALL {
        assert_eq!(serde_json::to_value(kind).unwrap(), kind.as_str());
    }
}

#[test]
fn a_calm_drop_has_no_validity_warning() {
    let json = simulate_json(&["--duration", "0.03"]);
    assert_eq!(warning_kinds(&json), Vec::<String>::new());
    let out = rotordrop_in(
        Path::new(env!("CARGO_MANIFEST_DIR")),
        &["simulate", "problems/paper.toml", "--duration", "0.03"],
    );
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(
        table.contains("validity warnings") && table.contains("none"),
        "{table}"
    );
}

#[test]
fn a_drop_shorter_than_its_free_fall_warns_of_no_impact() {
    // Free fall through c = 0.125 mm takes sqrt(2 c / g) = 5.05 ms: 3 ms cannot reach the race.
    let json = simulate_json(&["--duration", "0.003"]);
    assert_eq!(json["impacts"].as_u64(), Some(0));
    assert_eq!(warning_kinds(&json), ["no_impact"]);
    let out = rotordrop_in(
        Path::new(env!("CARGO_MANIFEST_DIR")),
        &["simulate", "problems/paper.toml", "--duration", "0.003"],
    );
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(
        table.contains("WARNING: no sleeve - race contact in 3.00 ms") && table.contains("5.05 ms"),
        "{table}"
    );
}

#[test]
fn a_soft_contact_warns_of_its_range_and_of_an_orbit_beyond_the_air_gap() {
    // K_c 500 times softer than the paper's lets the sleeve sink ~0.1 mm into the race, which
    // carries the rotor past the 0.5 mm air gap (measured: 1.13 x the gap).
    let json = simulate_json(&[
        "--duration",
        "0.03",
        "--set",
        "contact.stiffness_n_per_m10_9=1e6",
        "--set",
        "contact.penetration_limit_m=1.25e-4",
    ]);
    let ratio = json["rotor_radius_over_air_gap"].as_f64().unwrap();
    assert!(ratio > 1.0, "{ratio}");
    let kinds = warning_kinds(&json);
    assert!(
        kinds.contains(&"orbit_beyond_air_gap".to_string()),
        "{kinds:?}"
    );
    assert!(
        kinds.contains(&"contact_out_of_range".to_string()),
        "{kinds:?}"
    );
    assert_eq!(json["contact_out_of_range"].as_bool(), Some(true));
}

#[test]
fn an_overloaded_bearing_is_flagged() {
    // Any drop loads a bearing beyond a 10 N rating: the paper's peak is a few hundred newtons.
    let json = simulate_json(&[
        "--duration",
        "0.02",
        "--set",
        "catcher_bearing.static_load_rating_n=10",
    ]);
    assert_eq!(json["cb_overloaded"].as_bool(), Some(true));
    assert!(warning_kinds(&json).contains(&"cb_overloaded".to_string()));
}

/// The shared small sweep on 0.05 s drops, 4 x 3 designs: long enough (about a quarter of a
/// second) for a second process to start while it runs.
fn slow_sweep() -> String {
    common::SMALL_SWEEP
        .replace("duration_s = 0.02", "duration_s = 0.05")
        .replace("points = 3", "points = 4")
        .replace("points = 2", "points = 3")
}

/// The rows of `problem`'s sweep run alone into `dir`, sorted: what concurrent runs must match.
fn reference_rows(dir: &Path, problem: &str) -> Vec<String> {
    let reference = dir.join("reference.csv");
    let run = rotordrop_in(
        dir,
        &["sweep", problem, "--out", reference.to_str().unwrap()],
    );
    assert!(run.status.success());
    sorted_rows(&reference)
}

/// Data rows of a sweep CSV (after the comment and header lines), sorted.
fn sorted_rows(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut rows: Vec<String> = text.lines().skip(2).map(str::to_string).collect();
    rows.sort();
    rows
}

/// Starts a sweep of `problem` into `out`, waits until it holds the lock, then runs a second
/// sweep on the same file and checks it is refused; returns after the first has finished.
fn second_writer_is_refused(dir: &Path, problem: &str, out: &Path) {
    second_writer_by_another_name_is_refused(dir, problem, out, out, None);
}

/// As [`second_writer_is_refused`], the second sweep writing through `other`, another name of
/// `out` (itself, a symbolic link or a hard link), made by `link` once the first holds `out`;
/// the second's message names the file in use (a link's target) and the holder.
fn second_writer_by_another_name_is_refused(
    dir: &Path,
    problem: &str,
    out: &Path,
    other: &Path,
    link: Option<&dyn Fn()>,
) {
    let lock = rotordrop::files::lock_path(out);
    let mut first = Command::new(env!("CARGO_BIN_EXE_rotordrop"))
        .args(["sweep", problem, "--out", out.to_str().unwrap()])
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    // A hard link needs the file itself, which the sweep makes just after its lock.
    while !std::fs::read_to_string(&lock).is_ok_and(|t| t.contains("pid"))
        || (link.is_some() && !out.exists())
    {
        assert!(start.elapsed() < Duration::from_secs(20), "no lock taken");
        std::thread::sleep(Duration::from_millis(2));
    }
    if let Some(link) = link {
        link();
    }
    let second = rotordrop_in(dir, &["sweep", problem, "--out", other.to_str().unwrap()]);
    assert!(first.wait().unwrap().success());
    let symlink = std::fs::symlink_metadata(other).is_ok_and(|m| m.file_type().is_symlink());
    let (named, holder) = if symlink || other == out {
        (out, format!("in use by rotordrop pid {}", first.id()))
    } else {
        (
            other,
            "in use by another process, through another name of this file".to_string(),
        )
    };
    assert_input_failure(
        &second,
        "second writer",
        &[&named.display().to_string(), &holder],
    );
    assert!(!lock.exists(), "the finished sweep left its lock file");
}

#[test]
fn two_sweeps_on_one_file_neither_double_nor_lose_a_row() {
    let dir = tempfile::tempdir().unwrap();
    let problem = extending_paper(dir.path(), "slow.toml", &slow_sweep());
    let problem = problem.to_str().unwrap();
    let expected = reference_rows(dir.path(), problem);
    assert_eq!(expected.len(), 24);

    // A new file: the second process must not clobber the first one's header.
    let fresh = dir.path().join("fresh.csv");
    second_writer_is_refused(dir.path(), problem, &fresh);
    assert_eq!(sorted_rows(&fresh), expected);

    // An existing, half-done file: the second process must not append the same rows.
    let resumed = dir.path().join("resumed.csv");
    let half = rotordrop_in(
        dir.path(),
        &[
            "sweep",
            problem,
            "--shard",
            "1/2",
            "--out",
            resumed.to_str().unwrap(),
        ],
    );
    assert!(half.status.success());
    second_writer_is_refused(dir.path(), problem, &resumed);
    assert_eq!(sorted_rows(&resumed), expected);
}

#[test]
fn a_second_sweep_through_a_link_or_a_hard_link_meets_the_first_ones_lock() {
    let dir = tempfile::tempdir().unwrap();
    let problem = extending_paper(dir.path(), "slow.toml", &slow_sweep());
    let problem = problem.to_str().unwrap();
    let expected = reference_rows(dir.path(), problem);

    let out = dir.path().join("by-link.csv");
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink(&out, &link).unwrap();
    second_writer_by_another_name_is_refused(dir.path(), problem, &out, &link, None);
    assert_eq!(sorted_rows(&out), expected);
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());

    // A hard link can only be made once the file exists: once the first sweep holds it.
    let out = dir.path().join("by-hard-link.csv");
    let hard = dir.path().join("hard.csv");
    let make = || std::fs::hard_link(&out, &hard).unwrap();
    second_writer_by_another_name_is_refused(dir.path(), problem, &out, &hard, Some(&make));
    assert_eq!(sorted_rows(&out), expected);
    assert_eq!(sorted_rows(&hard), expected, "one file under two names");
}

#[test]
fn a_buffer_key_on_a_machine_without_a_buffer_is_refused_as_doing_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let problem = extending_paper(dir.path(), "none.toml", "[model]\nbuffer = \"none\"\n");
    let problem = problem.to_str().unwrap();
    for option in [
        &["--kf", "1e6"][..],
        &["--cf", "100"],
        &["--set", "buffer.rotor_clearance_m=1e-4"],
    ] {
        let mut args = vec!["simulate", problem];
        args.extend_from_slice(option);
        let out = rotordrop_in(dir.path(), &args);
        assert_input_failure(&out, &format!("{option:?}"), &["model.buffer = \"none\""]);
    }
    // paper.toml's design variables and sweep axes are the buffer's: they would change nothing.
    for command in ["sweep", "optimize"] {
        let out = rotordrop_in(dir.path(), &[command, problem]);
        assert_input_failure(
            &out,
            command,
            &["buffer.stiffness_n_per_m", "changes nothing"],
        );
    }
    // With the design and the grid off the buffer, a buffer key among the uncertain inputs is
    // the one left that would change nothing.
    let varied = extending_paper(
        dir.path(),
        "none-uncertain.toml",
        "[model]\nbuffer = \"none\"\n\
         [[design.variable]]\nkey = \"amb.damping_n_s_per_m\"\nmin = 100.0\nmax = 1000.0\n\
         [[sweep.axis]]\nkey = \"amb.damping_n_s_per_m\"\nmin = 100.0\nmax = 1000.0\npoints = 2\n\
         [uncertainty.vary]\n\
         \"buffer.damping_n_s_per_m\" = { distribution = \"uniform\", min = 100.0, max = 200.0 }\n",
    );
    let out = rotordrop_in(
        dir.path(),
        &["uncertainty", varied.to_str().unwrap(), "--samples", "4"],
    );
    assert_input_failure(
        &out,
        "uncertainty",
        &[
            "uncertainty.vary.buffer.damping_n_s_per_m",
            "changes nothing",
        ],
    );
}

#[test]
fn deep_set_keys_and_values_are_refused_without_a_crash() {
    let dir = tempfile::tempdir().unwrap();
    let paper = common::problem_path("paper.toml");
    let paper = paper.to_str().unwrap();
    let deep_key = format!("--set=rotor{}=1", ".x".repeat(50_000));
    let deep_value = format!(
        "--set=rotor.mass_kg={}1{}",
        "[".repeat(50_000),
        "]".repeat(50_000)
    );
    for (what, option, needle) in [
        ("key", deep_key.as_str(), "dotted parts"),
        ("value", deep_value.as_str(), "nested at most"),
        ("comment", "--set=rotor.mass_kg #=5", "a key is parts of"),
        (
            "huge",
            "--set=rotor.mass_kg=1e400",
            "too large for a 64-bit float",
        ),
    ] {
        let out = rotordrop_in(dir.path(), &["simulate", paper, option]);
        assert_input_failure(&out, what, &[needle]);
    }
}

#[test]
fn a_set_key_that_creates_a_table_is_blamed_on_the_option() {
    let dir = tempfile::tempdir().unwrap();
    let paper = common::problem_path("paper.toml");
    let out = rotordrop_in(
        dir.path(),
        &[
            "simulate",
            paper.to_str().unwrap(),
            "--set",
            "buffer.foo.bar=1",
        ],
    );
    let stderr = assert_input_failure(&out, "new table", &["--set", "buffer.foo"]);
    assert!(!stderr.contains("paper.toml"), "{stderr}");
}

#[test]
fn a_machine_the_ambs_cannot_levitate_is_refused_naming_its_keys() {
    for body in ["[amb]\nstiffness_n_per_m = 1e4", "[rotor]\nmass_kg = 1e5"] {
        let dir = tempfile::tempdir().unwrap();
        let problem = extending_paper(dir.path(), "sag.toml", body);
        let out = rotordrop_in(dir.path(), &["simulate", problem.to_str().unwrap()]);
        assert_input_failure(
            &out,
            body,
            &["cannot levitate", "static sag", "amb.stiffness_n_per_m"],
        );
    }
}

#[test]
fn study_sections_given_by_set_are_blamed_on_set_with_compact_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let problem = extending_paper(dir.path(), "small.toml", common::SMALL_SWEEP);
    let problem = problem.to_str().unwrap();
    let kf = "key = \"buffer.stiffness_n_per_m\"";
    for (command, assignment, needles) in [
        (
            "optimize",
            format!("design.variable=[{{{kf}, min = 1e4, max = 1e13}}]"),
            vec!["--set (design.variable[0].key): `buffer.stiffness_n_per_m` = 1e13:"],
        ),
        (
            "optimize",
            format!("design.variable=[{{{kf}, min = 1e9, max = 1e8}}]"),
            vec!["--set: `design.variable[0].min` = 1e9 (max 1e8):"],
        ),
        (
            "sweep",
            format!("sweep.axis=[{{{kf}, min = 1e4, max = 1e13, points = 2}}]"),
            vec!["--set (sweep.axis[0].key): `buffer.stiffness_n_per_m` = 1e13:"],
        ),
        (
            "sweep",
            format!("sweep.axis=[{{{kf}, min = 1e4, max = 1e6, points = 1}}]"),
            vec!["--set: `sweep.axis[0].points` = 1:"],
        ),
        (
            "sweep",
            "scenarios.vary.rotor.speed_rpm=[1e9]".to_string(),
            vec!["--set (scenarios.vary.rotor.speed_rpm): `rotor.speed_rpm` = 1e9:"],
        ),
        (
            "sweep",
            "scenarios.vary.amb.drop_phase_deg=[90, -270]".to_string(),
            vec![
                "--set: `scenarios.vary.amb.drop_phase_deg` = [90, -270]:",
                "modulo 360",
            ],
        ),
    ] {
        let out = rotordrop_in(dir.path(), &[command, problem, "--set", &assignment]);
        let stderr = assert_input_failure(&out, &assignment, &needles);
        assert!(
            !stderr.contains(problem),
            "{assignment}: blames the file: {stderr}"
        );
    }
}

#[test]
fn a_scenario_key_given_by_set_is_one_dotted_key() {
    let dir = tempfile::tempdir().unwrap();
    let problem = extending_paper(dir.path(), "small.toml", common::SMALL_SWEEP);
    let stdout = sweep_with_sets(
        dir.path(),
        &problem,
        &["scenarios.vary.rotor.speed_rpm=[25000]"],
    );
    // The 3 x 2 grid under the one speed, not under paper.toml's two.
    assert!(stdout.contains("6 of 6 cases"), "{stdout}");
}

#[test]
fn an_optimiser_option_at_odds_with_the_file_blames_both() {
    let dir = tempfile::tempdir().unwrap();
    let problem = extending_paper(
        dir.path(),
        "start.toml",
        "[optimise]\nmethod = \"nelder-mead\"\nstart = [1e6, 2000.0]\n",
    );
    let problem = problem.display().to_string();
    for extra in [
        &["--method", "pso", "--max-evals", "2"][..],
        &["--method", "pso"],
    ] {
        let mut args = vec!["optimize", problem.as_str()];
        args.extend(extra);
        let out = rotordrop_in(dir.path(), &args);
        let stderr = assert_input_failure(
            &out,
            &format!("{extra:?}"),
            &[&format!("{problem}, line 4 and --method: `optimise.start`")],
        );
        assert!(!stderr.contains("--max-evals"), "{stderr}");
    }
}

#[test]
fn a_seed_for_the_deterministic_nelder_mead_is_refused_as_doing_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let problem = extending_paper(dir.path(), "small.toml", common::SMALL_SWEEP);
    let log = dir.path().join("log.jsonl");
    let out = rotordrop_in(
        dir.path(),
        &[
            "optimize",
            problem.to_str().unwrap(),
            "--method",
            "nelder-mead",
            "--seed",
            "7",
            "--log",
            log.to_str().unwrap(),
        ],
    );
    assert_input_failure(
        &out,
        "--seed with nelder-mead",
        &["--seed", "optimise.seed", "deterministic"],
    );
    assert!(!log.exists(), "nothing is run");
}

#[test]
fn a_logged_line_whose_record_or_point_the_run_cannot_have_written_is_refused_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let problem = extending_paper(dir.path(), "small.toml", common::SMALL_SWEEP);
    let log = dir.path().join("log.jsonl");
    let optimize = |log: &Path| {
        rotordrop_in(
            dir.path(),
            &[
                "optimize",
                problem.to_str().unwrap(),
                "--max-evals",
                "3",
                "--log",
                log.to_str().unwrap(),
            ],
        )
    };
    assert!(optimize(&log).status.success());
    let text = std::fs::read_to_string(&log).unwrap();
    let bits = |v: f64| format!("{:016x}", v.to_bits());
    type Edit = Box<dyn Fn(&mut serde_json::Value)>;
    let edits: [(&str, Edit); 3] = [
        (
            "its record's design differs",
            Box::new(|line| line["record"]["design"]["buffer.damping_n_s_per_m"] = 1.0.into()),
        ),
        (
            "its record's objective",
            Box::new(|line| line["record"]["value"]["objective"] = 0.5.into()),
        ),
        (
            "not in this design's space",
            Box::new(move |line| {
                line["x"][0] = 1.5.into();
                line["x_bits"][0] = bits(1.5).into();
            }),
        ),
    ];
    for (needle, edit) in edits {
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        let mut line: serde_json::Value = serde_json::from_str(&lines[1]).unwrap();
        edit(&mut line);
        lines[1] = line.to_string();
        let edited = dir.path().join("edited.jsonl");
        let body = lines.join("\n") + "\n";
        std::fs::write(&edited, &body).unwrap();
        let stderr = assert_input_failure(&optimize(&edited), needle, &[needle, "edited.jsonl:2"]);
        assert!(stderr.contains("cannot have been logged"), "{stderr}");
        assert_eq!(std::fs::read_to_string(&edited).unwrap(), body);
    }
}

#[test]
fn inconsistent_values_are_blamed_on_the_nearest_file_of_a_chain_that_writes_one() {
    // paper.toml writes both frictions; a middle file raises the dynamic one above the static,
    // and the top file changes something else.
    let dir = tempfile::tempdir().unwrap();
    let paper = common::problem_path("paper.toml").display().to_string();
    let middle = dir.path().join("middle.toml");
    std::fs::write(
        &middle,
        format!("extends = {paper:?}\n[contact]\nfriction_dynamic = 0.5\n"),
    )
    .unwrap();
    let top = dir.path().join("top.toml");
    std::fs::write(
        &top,
        "extends = \"middle.toml\"\n[rotor]\nspeed_rpm = 20000.0\n",
    )
    .unwrap();
    let out = rotordrop_in(dir.path(), &["simulate", top.to_str().unwrap()]);
    assert_input_failure(
        &out,
        "chain",
        &[&format!(
            "{}, line 3: `contact.friction_dynamic` = 0.5",
            middle.display()
        )],
    );
}

#[test]
fn a_bad_scenario_range_names_the_file_and_line_that_write_it() {
    let dir = tempfile::tempdir().unwrap();
    let paper = common::problem_path("paper.toml").display().to_string();
    let middle = dir.path().join("middle.toml");
    std::fs::write(
        &middle,
        format!(
            "extends = {paper:?}\n[scenarios.vary]\n\
             \"contact.friction_dynamic\" = {{ min = 0.1, max = 99.0 }}\n"
        ),
    )
    .unwrap();
    let top = dir.path().join("top.toml");
    std::fs::write(&top, "extends = \"middle.toml\"\n").unwrap();
    let out = rotordrop_in(dir.path(), &["sweep", top.to_str().unwrap()]);
    let stderr = assert_input_failure(
        &out,
        "range",
        &[
            &format!("{}, line 3", middle.display()),
            "contact.friction_dynamic",
        ],
    );
    assert!(!stderr.contains(top.to_str().unwrap()), "{stderr}");
}

#[test]
fn a_buffer_too_soft_for_its_sleeve_is_an_input_error_naming_the_buffer() {
    // The sleeve's weight sags it m_s g / K_f = 1.6 mm on a 3 kN/m buffer, 13 times the
    // 0.125 mm race clearance: the drop used to stop diverged at its first step (exit 1).
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for (problem, set, needles) in [
        (
            "problems/paper.toml",
            "buffer.stiffness_n_per_m=3000",
            vec![
                "`buffer.stiffness_n_per_m` = 3000:",
                "the buffer cannot carry the sleeve",
                "reaches 1.67 mm",
                "sleeve - race clearance, 0.125 mm",
            ],
        ),
        (
            "problems/two-plane.toml",
            "two_plane.a.buffer.stiffness_n_per_m=100",
            vec![
                "`two_plane.a.buffer.stiffness_n_per_m` = 100:",
                "bearing plane a: the buffer cannot carry the sleeve",
            ],
        ),
        (
            "problems/flexible.toml",
            "buffer.stiffness_n_per_m=100",
            vec![
                "`buffer.stiffness_n_per_m` = 100:",
                "cannot carry the sleeve",
            ],
        ),
        // Gravity holds the rotor down as its mass does, and is named when it changed.
        (
            "problems/paper.toml",
            "model.gravity_m_per_s2=1000",
            vec![
                "`model.gravity_m_per_s2` = 1000:",
                "cannot levitate the rotor",
            ],
        ),
    ] {
        let out = rotordrop_in(root, &["simulate", problem, "--set", set]);
        assert_input_failure(&out, set, &needles);
    }
    // A soft buffer whose sleeve only rests in its race is a design's fault, flagged by the
    // drop (pre-drop contact), not refused.
    let out = rotordrop_in(
        root,
        &[
            "simulate",
            "problems/paper.toml",
            "--set",
            "buffer.stiffness_n_per_m=1e4",
            "--duration",
            "0.002",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
