//! The design-study commands' command-line contract: every bad `[design]`, `[sweep]`,
//! `[scenarios]` and `[objective]` input exits with code 2 and a message naming the file, the
//! key, the value and what is allowed; `optimize --json` and a resumed `sweep` print what they
//! promise. Every run has a temp dir as current directory, so nothing lands in the repository.

use crate::common;

use common::{assert_input_failure, rotordrop_in};

fn paper() -> String {
    common::problem_path("paper.toml").display().to_string()
}

/// Checks that `command` on a problem extending paper.toml with `body` fails with exit code 2,
/// no panic, nothing on stdout, nothing written, and a message naming the file and containing
/// every `needle`.
fn assert_rejected(command: &str, body: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let problem = common::extending_paper(dir.path(), "bad.toml", body);
    let problem = problem.display().to_string();
    let out = rotordrop_in(dir.path(), &[command, &problem]);
    let stderr = assert_input_failure(&out, body, needles);
    assert!(stderr.contains(&problem), "file not named: {stderr}");
    assert!(
        !dir.path().join("results").exists(),
        "a rejected problem wrote results"
    );
}

/// Checks an option error: exit code 2, no panic, message containing every needle.
fn assert_option_rejected(args: &[&str], needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let out = rotordrop_in(dir.path(), args);
    assert_input_failure(&out, &format!("{args:?}"), needles);
}

const KF_VARIABLE: &str = "[[design.variable]]\nkey = \"buffer.stiffness_n_per_m\"\n";

#[test]
fn design_bounds_out_of_order_are_rejected() {
    assert_rejected(
        "optimize",
        &format!("[design]\n{KF_VARIABLE}min = 1e8\nmax = 1e4\n"),
        &["`design.variable[0].min` = 1e8 (max 10000)", "min < max"],
    );
}

#[test]
fn log_scale_design_variable_needs_a_positive_min() {
    // K_f is searched in log scale by default.
    assert_rejected(
        "optimize",
        &format!("[design]\n{KF_VARIABLE}min = 0.0\nmax = 1e8\n"),
        &["design.variable[0].min", "= 0", "log-scale", "min > 0"],
    );
}

#[test]
fn unknown_design_variable_field_is_named() {
    assert_rejected(
        "optimize",
        &format!("[design]\n{KF_VARIABLE}min = 1e4\nmax = 1e8\nstep = 3\n"),
        &[
            "design.variable[0].step",
            "unknown key",
            "key, min, max, scale",
        ],
    );
}

/// An unknown field of an array-of-tables entry is reported with the value written there.
#[test]
fn unknown_design_variable_field_names_its_value() {
    assert_rejected(
        "optimize",
        &format!("[design]\n{KF_VARIABLE}min = 1e4\nmax = 1e8\nstep = 3\n"),
        &["`design.variable[0].step` = 3"],
    );
}

#[test]
fn misspelt_design_key_is_named_with_a_suggestion() {
    assert_rejected(
        "optimize",
        "[design]\n[[design.variable]]\nkey = \"buffer.stiffnes_n_per_m\"\nmin = 1e4\nmax = 1e8\n",
        &[
            "design.variable[0].key",
            "buffer.stiffnes_n_per_m",
            "did you mean `stiffness_n_per_m`",
        ],
    );
}

#[test]
fn empty_design_space_is_rejected() {
    assert_rejected(
        "optimize",
        "[design]\nvariable = []\n",
        &["design.variable", "[]", "at least one [[design.variable]]"],
    );
}

const CF_AXIS: &str = "[sweep]\n[[sweep.axis]]\nkey = \"buffer.damping_n_s_per_m\"\npoints = 3\n";

#[test]
fn sweep_axis_bounds_out_of_order_are_rejected() {
    assert_rejected(
        "sweep",
        &format!("{CF_AXIS}min = 5000.0\nmax = 1000.0\n"),
        &["sweep.axis[0].min", "5000", "less than max = 1000"],
    );
}

#[test]
fn log_sweep_axis_needs_positive_bounds() {
    assert_rejected(
        "sweep",
        "[sweep]\n[[sweep.axis]]\nkey = \"buffer.stiffness_n_per_m\"\nmin = -1e4\nmax = 1e8\n\
         points = 3\nscale = \"log\"\n",
        &[
            "sweep.axis[0].min",
            "-10000",
            "positive number on a log axis",
        ],
    );
}

#[test]
fn unknown_sweep_axis_field_is_named() {
    assert_rejected(
        "sweep",
        &format!("{CF_AXIS}min = 0.0\nmax = 1000.0\nspacing = 2\n"),
        &[
            "sweep.axis[0].spacing",
            "unknown key",
            "key, min, max, points, scale",
        ],
    );
}

#[test]
fn empty_sweep_is_rejected() {
    assert_rejected(
        "sweep",
        "[sweep]\naxis = []\n",
        &["sweep.axis", "[]", "at least one [[sweep.axis]]"],
    );
}

#[test]
fn empty_scenario_list_is_rejected() {
    assert_rejected(
        "optimize",
        "[scenarios.vary]\n\"rotor.speed_rpm\" = []\n",
        &["scenarios.vary.rotor.speed_rpm", "[]", "non-empty list"],
    );
}

#[test]
fn unknown_scenarios_field_gets_a_suggestion() {
    assert_rejected(
        "optimize",
        "[scenarios]\ncombin = \"zip\"\n",
        &["scenarios.combin", "\"zip\"", "did you mean `combine`"],
    );
}

/// A scenario value invalid for its key is blamed on the file's `[scenarios.vary]`.
#[test]
fn invalid_scenario_value_names_the_file() {
    assert_rejected(
        "optimize",
        "[scenarios.vary]\n\"rotor.eccentricity_m\" = [-1e-6]\n",
        &["scenarios.vary", "rotor.eccentricity_m", "-1e-6", "in [0, "],
    );
}

#[test]
fn invalid_scenario_value_names_the_key_value_and_limit() {
    let dir = tempfile::tempdir().unwrap();
    let problem = common::extending_paper(
        dir.path(),
        "bad.toml",
        "[scenarios.vary]\n\"rotor.eccentricity_m\" = [-1e-6]\n",
    );
    let out = rotordrop_in(dir.path(), &["optimize", problem.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for needle in [
        "`rotor.eccentricity_m`",
        "-1e-6",
        "must be a finite number in [0, ",
    ] {
        assert!(stderr.contains(needle), "`{needle}` not in: {stderr}");
    }
}

#[test]
fn zip_lists_of_different_lengths_are_rejected() {
    // The extended file's two speeds against three friction values: the list named is the
    // speeds', so the message names the file and line that write them.
    let dir = tempfile::tempdir().unwrap();
    let body = "[scenarios]\ncombine = \"zip\"\n[scenarios.vary]\n\
                \"contact.friction_dynamic\" = [0.1, 0.2, 0.3]\n";
    let problem = common::extending_paper(dir.path(), "bad.toml", body);
    let out = rotordrop_in(dir.path(), &["optimize", problem.to_str().unwrap()]);
    let base = dir.path().join("two-speeds.toml");
    let base_text = std::fs::read_to_string(&base).unwrap();
    let line = 1 + base_text
        .lines()
        .position(|l| l.trim_start().starts_with("\"rotor.speed_rpm\""))
        .expect("the extended file lists the speeds");
    assert_input_failure(
        &out,
        body,
        &[
            &format!("{}, line {line}:", base.display()),
            "`scenarios.vary.rotor.speed_rpm` = 2 values",
            "3 values, as many as the other lists",
        ],
    );
    assert!(!dir.path().join("results").exists());
}

#[test]
fn weighted_aggregate_needs_weights() {
    assert_rejected(
        "optimize",
        "[scenarios]\naggregate = \"weighted\"\n",
        &[
            "scenarios.weights",
            "(missing)",
            "needs a weight per scenario",
        ],
    );
}

#[test]
fn weights_are_relative_even_where_their_sum_would_overflow() {
    // Two weights of 1e308 summed to infinity, and every normalised weight came out 0: a
    // weighted study then scored every design 0 and called it feasible.
    let dir = tempfile::tempdir().unwrap();
    let base = common::two_speed_paper(dir.path());
    for (weights, expected) in [("[1e308, 1e308]", [0.5, 0.5]), ("[1.0, 3.0]", [0.25, 0.75])] {
        let path = dir.path().join("weighted.toml");
        std::fs::write(
            &path,
            format!(
                "extends = {:?}\n[scenarios]\naggregate = \"weighted\"\nweights = {weights}\n",
                base.display().to_string()
            ),
        )
        .unwrap();
        let doc = rotordrop::problem::ProblemDoc::load(&path).unwrap();
        let study = rotordrop::study::Study::from_doc(doc).unwrap();
        assert_eq!(study.weights, expected, "{weights}");
    }
}

#[test]
fn unknown_constraint_mode_lists_the_modes() {
    assert_rejected(
        "optimize",
        "[objective]\ncollision = \"sometimes\"\n",
        &[
            "objective.collision",
            "\"sometimes\"",
            "`hard`, `soft`, `off`",
        ],
    );
}

#[test]
fn required_margin_must_be_a_fraction() {
    assert_rejected(
        "optimize",
        "[objective]\nrequired_margin = 2\n",
        &["objective.required_margin", "= 2", "[0, 1)"],
    );
}

#[test]
fn unknown_method_and_bad_shard_exit_with_code_2() {
    assert_option_rejected(
        &["optimize", &paper(), "--method", "annealing"],
        &[
            "--method",
            "annealing",
            "pso",
            "nelder-mead",
            "global-local",
        ],
    );
    assert_option_rejected(
        &["sweep", &paper(), "--shard", "5/4"],
        &["--shard", "5/4", "1 <= I <= N"],
    );
}

#[test]
fn optimize_json_prints_the_report() {
    let dir = tempfile::tempdir().unwrap();
    let paper = common::two_speed_paper(dir.path()).display().to_string();
    let args = [
        "optimize",
        &paper,
        "--duration",
        "0.02",
        "--max-evals",
        "6",
        "--json",
    ];
    let out = rotordrop_in(dir.path(), &args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let report = json.as_object().expect("an object");
    for key in [
        "best",
        "objective",
        "components",
        "constraints",
        "feasible",
        "per_scenario",
        "evaluations",
        "simulations",
        "history",
    ] {
        assert!(report.contains_key(key), "missing `{key}` in {json}");
    }
    for key in ["buffer.stiffness_n_per_m", "buffer.damping_n_s_per_m"] {
        assert!(json["best"][key].is_f64(), "best.{key} in {}", json["best"]);
    }
    assert!(json["objective"].as_f64().unwrap().is_finite());
    assert!(json["feasible"].is_boolean());
    assert_eq!(json["per_scenario"].as_array().unwrap().len(), 2);
    let evaluations = json["evaluations"].as_u64().unwrap();
    assert_eq!(evaluations, 6);
    assert_eq!(json["simulations"].as_u64(), Some(2 * evaluations));
    let history: Vec<f64> = json["history"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(history.len() as u64, evaluations);
    assert!(
        history.windows(2).all(|w| w[1] <= w[0]),
        "history increases: {history:?}"
    );
    assert_eq!(history.last().copied(), json["objective"].as_f64());
    // The default log lands under the current directory's results/, named after the problem
    // file (`two-speeds.toml`).
    let logs: Vec<_> = std::fs::read_dir(dir.path().join("results"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        logs.len() == 1 && logs[0].starts_with("two-speeds-") && logs[0].ends_with(".evals.jsonl"),
        "{logs:?}"
    );
}

#[test]
fn second_sweep_resumes_and_simulates_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let problem = common::extending_paper(dir.path(), "small.toml", common::SMALL_SWEEP);
    let problem = problem.to_str().unwrap();
    let run = || {
        let out = rotordrop_in(dir.path(), &["sweep", problem]);
        let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        assert!(out.status.success(), "{stderr}");
        (stdout, stderr)
    };
    let (first, progress) = run();
    assert!(
        first.contains("12 of 12 cases in shard 1/1: 12 simulated, 0 already done"),
        "{first}"
    );
    // Off a terminal, where no bar is drawn, the sweep says how far it is in plain lines.
    assert!(
        progress
            .lines()
            .any(|l| l.starts_with("progress: ") && l.contains("/12 cases")),
        "{progress}"
    );
    let (second, _) = run();
    assert!(second.contains("0 simulated, 12 already done"), "{second}");
    let path = first.split(": ").next().unwrap();
    assert!(
        path.starts_with("results/small-") && path.ends_with(".sweep.csv"),
        "{path}"
    );
    let text = std::fs::read_to_string(dir.path().join(path)).unwrap();
    let first_line = text.lines().next().unwrap();
    assert!(first_line.contains("problem_hash="), "{first_line}");
    assert_eq!(
        text.lines().count(),
        2 + 12,
        "comment, header, one row per case"
    );
}

#[test]
fn zero_shard_count_is_refused() {
    assert_option_rejected(
        &["sweep", &paper(), "--shard-count", "0"],
        &["--shard-count", "0", "at least 1"],
    );
}

/// A results file with one row whose field count is right but whose `column` holds `value`.
fn results_with_bad_cell(dir: &std::path::Path, column: &str, value: &str) -> std::path::PathBuf {
    let path = dir.join("results.csv");
    common::results_file(&path, Some((column, value)));
    path
}

#[test]
fn unreadable_rows_are_refused_on_resume_and_merge_with_their_line() {
    for (column, value) in [
        ("peak_contact_force_n", "garbage"),
        ("feasible", "maybe"),
        ("objective", "1e999"),
        // Numbers no drop can give.
        ("peak_contact_force_n", "-3"),
        ("max_rotor_radius_m", "-1e-4"),
        ("peak_contact_force_time_s", "-0.01"),
        ("contact_fraction", "1.5"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let path = results_with_bad_cell(dir.path(), column, value);
        let before = std::fs::read(&path).unwrap();
        let file = path.display().to_string();
        let context = format!("{column} = {value}");

        let out = rotordrop_in(dir.path(), &["sweep", &paper(), "--out", &file]);
        assert_input_failure(&out, &context, &[&file, "line 4", column, value]);
        assert_eq!(
            std::fs::read(&path).unwrap(),
            before,
            "{context}: file changed"
        );

        let merged = dir.path().join("merged.csv");
        let merged_name = merged.display().to_string();
        let out = rotordrop_in(dir.path(), &["merge", &file, "--out", &merged_name]);
        assert_input_failure(&out, &context, &[&file, "line 4", column, value]);
        assert!(!merged.exists(), "{context}: merge wrote its output");
        assert_eq!(
            std::fs::read(&path).unwrap(),
            before,
            "{context}: file changed"
        );
    }
}

/// `text` with line `line` (1-based) replaced by `edit` of it.
fn edit_line(text: &str, line: usize, edit: impl Fn(&str) -> String) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            if i + 1 == line {
                edit(l)
            } else {
                l.to_string()
            }
        })
        .map(|l| l + "\n")
        .collect()
}

/// `row` (a CSV line without quoted fields) with field `at` replaced by `value`.
fn with_field(row: &str, at: usize, value: &str) -> String {
    let mut fields: Vec<&str> = row.split(',').collect();
    fields[at] = value;
    fields.join(",")
}

#[test]
fn rows_that_are_not_the_sweeps_own_are_refused_on_resume_and_merge_with_their_line() {
    let dir = tempfile::tempdir().unwrap();
    let problem = common::extending_paper(dir.path(), "small.toml", common::SMALL_SWEEP);
    let problem = problem.display().to_string();
    let done = dir.path().join("done.csv");
    let done_name = done.display().to_string();
    let out = rotordrop_in(dir.path(), &["sweep", &problem, "--out", &done_name]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&done).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    // Line 5 is the third row; its fields: case_id, K_f, C_f, scenario, objective, ...
    let row: Vec<&str> = lines[4].split(',').collect();
    let other_scenario = lines[2..]
        .iter()
        .map(|l| l.split(',').nth(3).unwrap())
        .find(|s| *s != row[3])
        .unwrap();
    let id = row[0].to_string();
    let force_at = lines[1]
        .split(',')
        .position(|c| c == "peak_contact_force_n")
        .unwrap();
    let cases: Vec<(&str, String, Vec<String>)> = vec![
        (
            "a missing field",
            edit_line(&text, 5, |l| l.rsplit_once(',').unwrap().0.to_string()),
            vec!["line 5".into(), "fields where the header has".into()],
        ),
        (
            "an unknown case",
            edit_line(&text, 5, |l| with_field(l, 0, "99-00ff00ff00ff00ff")),
            vec![
                "line 5".into(),
                "99-00ff00ff00ff00ff".into(),
                "not one of the 12 cases".into(),
            ],
        ),
        (
            "an axis value",
            edit_line(&text, 5, |l| with_field(l, 1, "123456")),
            vec![
                "line 5".into(),
                id.clone(),
                "`buffer.stiffness_n_per_m`".into(),
                "123456".into(),
            ],
        ),
        (
            "a scenario",
            edit_line(&text, 5, |l| with_field(l, 3, other_scenario)),
            vec![
                "line 5".into(),
                id.clone(),
                format!("the row says `{other_scenario}`"),
            ],
        ),
        (
            "a negative force",
            edit_line(&text, 5, |l| with_field(l, force_at, "-1")),
            vec![
                "line 5".into(),
                "peak_contact_force_n".into(),
                "negative".into(),
            ],
        ),
        (
            "a row twice",
            format!("{text}{}\n", lines[4]),
            vec![
                "line 15".into(),
                id.clone(),
                "stored twice, first on line 5".into(),
            ],
        ),
    ];
    for (what, corrupt, needles) in cases {
        let needles: Vec<&str> = needles.iter().map(String::as_str).collect();
        let path = dir.path().join("corrupt.csv");
        std::fs::write(&path, &corrupt).unwrap();
        let file = path.display().to_string();
        let out = rotordrop_in(dir.path(), &["sweep", &problem, "--out", &file]);
        let stderr = assert_input_failure(&out, &format!("resume with {what}"), &needles);
        assert!(stderr.contains(&file), "{what}: file not named: {stderr}");
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            corrupt,
            "{what}: file changed"
        );

        let merged = dir.path().join("merged.csv");
        let merged_name = merged.display().to_string();
        let out = rotordrop_in(
            dir.path(),
            &[
                "merge",
                &done_name,
                &file,
                "--out",
                &merged_name,
                "--problem",
                &problem,
            ],
        );
        assert_input_failure(&out, &format!("merge with {what}"), &needles);
        assert!(!merged.exists(), "{what}: merge wrote its output");
    }
}

#[test]
fn a_sweep_on_one_thread_or_two_stores_the_same_rows_and_short_flags_are_the_long_ones() {
    let dir = tempfile::tempdir().unwrap();
    let problem = common::extending_paper(dir.path(), "small.toml", common::SMALL_SWEEP);
    let problem = problem.to_str().unwrap();
    let rows = |args: &[&str], file: &str| {
        let mut all = vec!["sweep", problem];
        all.extend(args);
        let out = rotordrop_in(dir.path(), &all);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = std::fs::read_to_string(dir.path().join(file)).unwrap();
        // Rows are stored as their cases finish, so their order is the threads'.
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        lines[2..].sort();
        lines
    };
    let one = rows(&["--threads", "1", "--out", "one.csv"], "one.csv");
    let two = rows(&["-j", "2", "-o", "two.csv"], "two.csv");
    assert_eq!(one.len(), 2 + 12);
    assert_eq!(one, two);
    let zero = rotordrop_in(dir.path(), &["-j", "0", "sweep", problem]);
    assert_eq!(zero.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&zero.stderr).contains("at least 1"));
    // Thousands of threads took seconds to start before any drop.
    let many = rotordrop_in(dir.path(), &["-j", "5000", "sweep", problem]);
    assert_eq!(many.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&many.stderr).contains("at most 1024"));
}
