//! The command line's contract: exit codes, messages that name the file, key and value, and
//! the `simulate` outputs.

use crate::common;

use std::path::Path;
use std::process::Output;

fn rotordrop(args: &[&str]) -> Output {
    common::rotordrop_in(Path::new(env!("CARGO_MANIFEST_DIR")), args)
}

/// Writes `problems/paper.toml` with `edit` applied to its text into a temp dir.
fn edited_paper(dir: &Path, edit: impl Fn(String) -> String) -> String {
    let text = std::fs::read_to_string(common::problem_path("paper.toml")).unwrap();
    let path = dir.join("edited.toml");
    std::fs::write(&path, edit(text)).unwrap();
    path.display().to_string()
}

/// Runs `simulate` and checks it fails as bad input, with a message containing every `needle`.
fn assert_input_error(args: &[&str], needles: &[&str]) {
    common::assert_input_failure(&rotordrop(args), &format!("{args:?}"), needles);
}

#[test]
fn modes_of_a_rigid_rotor_name_the_file_that_sets_it() {
    assert_input_error(
        &["modes", "problems/two-plane.toml"],
        &["two-plane.toml", "model.rotor", "flexible"],
    );
}

#[test]
fn missing_problem_file_is_named() {
    assert_input_error(
        &["simulate", "no/such/problem.toml"],
        &["no/such/problem.toml", "No such file"],
    );
}

#[test]
fn toml_syntax_error_gives_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let path = edited_paper(dir.path(), |t| {
        t.replace("mass_kg = 5.0", "mass_kg = = 5.0")
    });
    assert_input_error(&["simulate", &path], &[&path, "line 6, column", "syntax"]);
}

#[test]
fn wrong_type_names_the_key_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let path = edited_paper(dir.path(), |t| {
        t.replace("mass_kg = 5.0", "mass_kg = \"heavy\"")
    });
    assert_input_error(
        &["simulate", &path],
        &[
            &path,
            "line 6",
            "rotor.mass_kg",
            "\"heavy\"",
            "must be a number",
        ],
    );
    // In the words of a problem file, not of the deserialiser.
    let out = rotordrop(&["simulate", &path]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("f64"));
    let paper = common::problem_path("paper.toml");
    assert_input_error(
        &[
            "simulate",
            paper.to_str().unwrap(),
            "--set",
            "model.friction=5",
        ],
        &["model.friction", "must be one of its names"],
    );
    // An unknown name is shown once, shortened, however long it is.
    let long = format!("model.friction={}", "a".repeat(100_000));
    let out = rotordrop(&["simulate", paper.to_str().unwrap(), "--set", &long]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        &stderr[..stderr.len().min(400)]
    );
    assert!(stderr.len() < 1000, "{} bytes", stderr.len());
    assert!(
        stderr.contains("an unknown name; expected `stick_slip`"),
        "{stderr}"
    );
}

#[test]
fn a_count_that_is_negative_or_fractional_is_named_in_plain_words() {
    let dir = tempfile::tempdir().unwrap();
    let paper = common::problem_path("paper.toml");
    for (value, words) in [
        ("-3", "must be a whole number, 0 or more"),
        (
            "2.5",
            "must be a whole number, 0 or more, not a number written with a point or an exponent",
        ),
        ("2.0", "not a number written with a point or an exponent"),
    ] {
        let path = dir.path().join(format!("points{value}.toml"));
        std::fs::write(
            &path,
            format!(
                "extends = {:?}\n[[sweep.axis]]\nkey = \"buffer.stiffness_n_per_m\"\n\
                 min = 1e5\nmax = 1e7\npoints = {value}\n",
                paper.to_str().unwrap()
            ),
        )
        .unwrap();
        let path = path.to_str().unwrap();
        let out_dir = dir.path().join("out");
        let out = rotordrop(&["sweep", path, "--out", out_dir.to_str().unwrap()]);
        common::assert_input_failure(
            &out,
            path,
            &[path, "line 6", "sweep.axis[0].points", value, words],
        );
        // In the words of a problem file, not of the deserialiser.
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("usize"), "{stderr}");
    }
}

/// A refusal in the second of two sweep axes is named at the line of its own key, not at the
/// first axis's header; a swept key the machine does not have is the axis's `key` at fault.
#[test]
fn a_bad_second_sweep_axis_is_named_at_its_own_line() {
    let dir = tempfile::tempdir().unwrap();
    let paper = common::problem_path("paper.toml");
    for (second, line, key, words) in [
        (
            "points = 0",
            "line 11",
            "sweep.axis[1].points",
            "at least 2",
        ),
        (
            "max = -5.0",
            "line 9",
            "sweep.axis[1].min",
            "less than max = -5",
        ),
        (
            "key = \"rotor.mass\"",
            "line 8",
            "sweep.axis[1].key",
            "did you mean `mass_kg`?",
        ),
    ] {
        let field = second.split(' ').next().unwrap();
        let axis: String = [
            "key = \"buffer.damping_n_s_per_m\"",
            "min = 0.0",
            "max = 1000.0",
            "points = 3",
        ]
        .iter()
        .map(|l| if l.starts_with(field) { second } else { l })
        .map(|l| format!("{l}\n"))
        .collect();
        let path = dir.path().join(format!("second-{field}.toml"));
        std::fs::write(
            &path,
            format!(
                "extends = {:?}\n[[sweep.axis]]\nkey = \"buffer.stiffness_n_per_m\"\n\
                 min = 1e5\nmax = 1e7\npoints = 3\n[[sweep.axis]]\n{axis}",
                paper.to_str().unwrap()
            ),
        )
        .unwrap();
        let path = path.to_str().unwrap();
        let out_dir = dir.path().join("out");
        let out = rotordrop(&["sweep", path, "--out", out_dir.to_str().unwrap()]);
        common::assert_input_failure(&out, path, &[&format!("{path}, {line}: `{key}`"), words]);
    }
}

#[test]
fn an_unknown_range_key_is_named_as_the_key_not_as_its_end() {
    let dir = tempfile::tempdir().unwrap();
    let path = edited_paper(dir.path(), |t| {
        t.replace("\"rotor.speed_rpm\" = { min", "\"rotor.speed\" = { min")
    });
    let out = rotordrop(&["optimize", &path]);
    common::assert_input_failure(
        &out,
        &path,
        &[
            "`scenarios.vary.rotor.speed` = rotor.speed: unknown key",
            "did you mean `speed_rpm`?",
        ],
    );
}

#[test]
fn out_of_range_value_says_what_is_allowed() {
    let dir = tempfile::tempdir().unwrap();
    let path = edited_paper(dir.path(), |t| t.replace("mass_kg = 0.5", "mass_kg = -0.5"));
    assert_input_error(
        &["simulate", &path],
        &["sleeve.mass_kg", "-0.5", "in (0, ", "kg"],
    );
}

#[test]
fn static_friction_below_dynamic_is_rejected() {
    assert_input_error(
        &[
            "simulate",
            "problems/paper.toml",
            "--set",
            "contact.friction_static=0.1",
        ],
        &["--set", "contact.friction_static", "0.1", "mu_s >= mu_d"],
    );
}

#[test]
fn unknown_key_gets_a_suggestion() {
    let dir = tempfile::tempdir().unwrap();
    let path = edited_paper(dir.path(), |t| {
        t.replace("stiffness_n_per_m = 1.0e6", "stifness_n_per_m = 1.0e6")
    });
    assert_input_error(
        &["simulate", &path],
        &[
            &path,
            "buffer.stifness_n_per_m",
            "did you mean `stiffness_n_per_m`",
        ],
    );
    assert_input_error(
        &["simulate", "problems/paper.toml", "--set", "rotor.speed=3"],
        &["--set", "rotor.speed", "did you mean `speed_rpm`"],
    );
}

#[test]
fn missing_key_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = edited_paper(dir.path(), |t| t.replace("ball_count = 12", ""));
    assert_input_error(
        &["simulate", &path],
        &["catcher_bearing.ball_count", "required"],
    );
}

#[test]
fn bad_enum_value_lists_the_variants() {
    assert_input_error(
        &[
            "simulate",
            "problems/paper.toml",
            "--set",
            "model.friction=sticky",
        ],
        &["model.friction", "sticky", "stick_slip", "regularised"],
    );
}

#[test]
fn bad_command_line_options_exit_with_code_2() {
    assert_input_error(
        &["simulate", "problems/paper.toml", "--kf", "-1e6"],
        &["--kf", "buffer.stiffness_n_per_m", "-1000000"],
    );
    assert_input_error(
        &["simulate", "problems/paper.toml", "--rpm", "fast"],
        &["--rpm", "fast"],
    );
    assert_input_error(
        &["simulate", "problems/paper.toml", "--duration", "0"],
        &["--duration", "simulation.duration_s"],
    );
    assert_input_error(
        &["simulate", "problems/paper.toml", "--set", "novalue"],
        &["--set", "section.key=value"],
    );
    assert_input_error(
        &["simulate", "problems/paper.toml", "--no-such-option"],
        &["--no-such-option"],
    );
}

#[test]
fn a_shorthand_and_a_set_of_the_same_key_are_refused_whatever_their_order() {
    for args in [
        ["--set", "buffer.stiffness_n_per_m=3e6", "--kf", "2e6"],
        ["--kf", "2e6", "--set", "buffer.stiffness_n_per_m=3e6"],
    ] {
        let mut all = vec!["simulate", "problems/paper.toml"];
        all.extend(args);
        assert_input_error(
            &all,
            &[
                "--kf",
                "buffer.stiffness_n_per_m",
                "2000000",
                "already overridden",
            ],
        );
    }
}

#[test]
fn step_budget_exceeded_is_an_error_naming_max_steps() {
    let out = rotordrop(&[
        "simulate",
        "problems/paper.toml",
        "--set",
        "simulation.max_steps=50",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("simulation stopped at t = ") && stderr.contains("simulation.max_steps"),
        "{stderr}"
    );
    assert!(!stderr.contains("collapsed"), "{stderr}");
    assert!(out.stdout.is_empty());
}

/// The time in "simulation stopped at t = <time> s".
fn stopped_at(stderr: &str) -> f64 {
    let rest = stderr
        .split("simulation stopped at t = ")
        .nth(1)
        .unwrap_or_else(|| panic!("no stop time in: {stderr}"));
    rest.split(' ')
        .next()
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("no stop time in: {stderr}"))
}

#[test]
fn json_output_has_the_contract_keys() {
    let out = rotordrop(&[
        "simulate",
        "problems/paper.toml",
        "--duration",
        "0.02",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    for key in [
        "peak_contact_force_n",
        "peak_contact_force_time_s",
        "first_impact_peak_n",
        "peak_rotor_sleeve_force_n",
        "rotor_sleeve_collisions",
        "max_rotor_radius_m",
        "max_sleeve_radius_m",
        "contact_fraction",
        "impacts",
        "max_penetration_m",
        "whirl_class",
        "whirl_ratio",
        "whirl_revolutions",
        "cb_overloaded",
        "pre_drop_contact",
        "contact_out_of_range",
        "steps_accepted",
        "steps_rejected",
        "rhs_evaluations",
        "wall_time_s",
        "max_ball_load_n",
        "max_contact_stress_pa",
        "max_race_temperature_rise_k",
        "max_sleeve_temperature_rise_k",
        "spin_down_time_s",
    ] {
        assert!(json.get(key).is_some(), "missing `{key}` in {json}");
    }
    assert!(json["peak_contact_force_n"].as_f64().unwrap() > 0.0);
    for key in [
        "initial_j",
        "final_j",
        "friction_j",
        "contact_damping_j",
        "buffer_damping_j",
        "drag_j",
        "support_damping_j",
        "balance_error_j",
    ] {
        assert!(
            json["energy"][key].as_f64().is_some(),
            "missing `energy.{key}` in {json}"
        );
    }
}

#[test]
fn trace_is_sampled_at_the_output_interval_with_units_in_the_header() {
    let dir = tempfile::tempdir().unwrap();
    // Into directories not made yet, as a results file's are made.
    let trace = dir.path().join("traces/run 1/trace.csv");
    let out = rotordrop(&[
        "simulate",
        "problems/paper.toml",
        "--duration",
        "0.01",
        "--set",
        "simulation.output_interval_s=1e-4",
        "--trace",
        trace.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&trace).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    for column in [
        "t_s",
        "rotor_x_m",
        "race_spin_rad_per_s",
        "race_force_n",
        "friction_force_n",
        "slip_velocity_m_per_s",
        "stick",
        "cb_stiffness_x_n_per_m",
    ] {
        assert!(
            header.split(',').any(|c| c == column),
            "{column} not in {header}"
        );
    }
    let times: Vec<f64> = lines
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(times.len(), 101);
    for (i, t) in times.iter().enumerate() {
        assert!((t - i as f64 * 1e-4).abs() < 1e-12, "sample {i} at {t}");
    }
    let human = rotordrop(&["simulate", "problems/paper.toml", "--duration", "0.01"]);
    let table = String::from_utf8_lossy(&human.stdout);
    assert!(
        table.contains("peak CB contact force") && table.contains(" N at "),
        "{table}"
    );
}

#[test]
fn divergence_stops_with_time_and_cause() {
    // A contact a billion times too soft: the sleeve sinks through the race.
    let out = rotordrop(&[
        "simulate",
        "problems/paper.toml",
        "--duration",
        "0.5",
        "--set",
        "contact.stiffness_n_per_m10_9=1",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("simulation stopped at t = ") && stderr.contains("diverged"),
        "{stderr}"
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn step_floor_above_what_the_first_impact_needs_is_a_step_collapse() {
    // The free fall takes steps of max_step_s = 1e-4 s; the stiff contact needs far smaller
    // ones, so with min_step_s = 5e-5 s the rejected steps at the first impact must shrink
    // below the floor.
    let out = rotordrop(&[
        "simulate",
        "problems/paper.toml",
        "--set",
        "simulation.min_step_s=5e-5",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("step size collapsed") && stderr.contains("simulation.min_step_s"),
        "{stderr}"
    );
    assert!(!stderr.contains("max_steps"), "{stderr}");
    // Measured: it stops at 6.09 ms, as the sleeve reaches the race; the normal drop's first
    // peak comes at 6.36 ms.
    let peak = common::measure::fig5b().metrics.peak_contact_force_time_s;
    let t = stopped_at(&stderr);
    assert!(
        (peak - 1e-3..peak).contains(&t),
        "collapsed at {t} s, peak at {peak} s"
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn a_reader_closing_the_pipe_early_is_not_a_crash() {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_rotordrop"))
        .args([
            "simulate",
            "problems/paper.toml",
            "--duration",
            "0.01",
            "--json",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(writer)
        .stderr(std::process::Stdio::piped())
        .output()
        .expect("rotordrop runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{:?}: {stderr}", output.status);
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn an_error_on_a_closed_stderr_exits_with_its_code_and_no_panic() {
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_rotordrop"))
        .args(["simulate", "no/such/problem.toml"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Closing the read end makes every write to stderr fail with a broken pipe.
    drop(child.stderr.take());
    assert_eq!(child.wait().unwrap().code(), Some(2));
}

#[test]
fn negative_counts_are_named_as_not_whole_numbers() {
    let paper = common::problem_path("paper.toml");
    let paper = paper.to_str().unwrap();
    for (command, option) in [
        ("optimize", "--seed"),
        ("optimize", "--max-evals"),
        ("sweep", "--shard-count"),
        ("uncertainty", "--samples"),
    ] {
        assert_input_error(
            &[command, paper, option, "-1"],
            &[option, "`-1` is not a whole number"],
        );
    }
    // A shard index is I/N, so a negative one is a shard out of range, not another option.
    assert_input_error(
        &["sweep", paper, "--shard", "-1/2"],
        &["--shard", "1 <= I <= N"],
    );
}

#[test]
fn outputs_under_a_file_or_onto_a_file_are_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("f");
    std::fs::write(&file, "mine").unwrap();
    let paper = common::problem_path("paper.toml");
    let paper = paper.to_str().unwrap();
    let under = file.join("x.csv");
    assert_input_error(
        &["simulate", paper, "--trace", under.to_str().unwrap()],
        &["is a file, not a directory"],
    );
    // The report's directory is a file: refused at once, not after the whole study.
    let start = std::time::Instant::now();
    assert_input_error(
        &["report", paper, "--out", file.to_str().unwrap()],
        &["is a file, not a directory"],
    );
    assert!(start.elapsed() < std::time::Duration::from_secs(20));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "mine");
}

#[test]
fn results_files_that_cannot_be_used_are_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let empty = dir.path().join("empty.csv");
    std::fs::write(&empty, "").unwrap();
    let notes = dir.path().join("notes.txt");
    std::fs::write(&notes, "my notes\n").unwrap();
    let out = dir.path().join("out.csv");
    for input in [&notes, &empty] {
        assert_input_error(
            &[
                "merge",
                input.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
            &[&input.display().to_string()],
        );
    }
    // A results file may not replace a file that is not one.
    let small = common::extending_paper(dir.path(), "small.toml", common::SMALL_SWEEP);
    let shard = dir.path().join("shard.csv");
    let run = rotordrop(&[
        "sweep",
        small.to_str().unwrap(),
        "--out",
        shard.to_str().unwrap(),
    ]);
    assert!(run.status.success());
    assert_input_error(
        &[
            "merge",
            shard.to_str().unwrap(),
            "--out",
            notes.to_str().unwrap(),
        ],
        &["not a rotordrop sweep results file"],
    );
    assert_eq!(std::fs::read_to_string(&notes).unwrap(), "my notes\n");
    // A results file of an older version, one column short: the message names that column,
    // not two headers of some 70 columns, and the file is left as it was.
    let text = std::fs::read_to_string(&shard).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let at = lines[1]
        .split(',')
        .position(|c| c == "rhs_evaluations")
        .unwrap();
    for line in &mut lines[1..] {
        let mut cells: Vec<&str> = line.split(',').collect();
        cells.remove(at);
        *line = cells.join(",");
    }
    let old = lines.join("\n") + "\n";
    std::fs::write(&shard, &old).unwrap();
    let stderr = common::assert_input_failure(
        &rotordrop(&[
            "sweep",
            small.to_str().unwrap(),
            "--out",
            shard.to_str().unwrap(),
        ]),
        "a results file one column short",
        &["lacks `rhs_evaluations`", "another version of rotordrop"],
    );
    assert!(stderr.len() < 600, "{stderr}");
    assert_eq!(std::fs::read_to_string(&shard).unwrap(), old);
}

#[test]
fn messages_name_models_as_files_write_them_without_os_numbers_or_megabytes() {
    let two_plane = common::problem_path("two-plane.toml");
    assert_input_error(
        &["modes", two_plane.to_str().unwrap()],
        &["`model.rotor` = \"two_plane\""],
    );
    let dir = tempfile::tempdir().unwrap();
    let problem = dir.path().join("a.toml");
    std::fs::write(&problem, "extends = \"missing.toml\"\n").unwrap();
    let stderr = common::assert_input_failure(
        &rotordrop(&["simulate", problem.to_str().unwrap()]),
        "extends a missing file",
        &["missing.toml", "No such file or directory"],
    );
    assert!(!stderr.contains("os error"), "{stderr}");
    // A key of 100 000 characters is echoed by its beginning and its length.
    let key = format!("rotor.{}=1", "k".repeat(100_000));
    let paper = common::problem_path("paper.toml");
    let stderr = common::assert_input_failure(
        &rotordrop(&["simulate", paper.to_str().unwrap(), "--set", &key]),
        "a huge --set key",
        &["100006 characters"],
    );
    assert!(stderr.len() < 2000, "{} bytes of message", stderr.len());
}

#[test]
fn options_a_command_would_ignore_are_refused() {
    let paper = common::problem_path("paper.toml");
    assert_input_error(
        &[
            "simulate",
            paper.to_str().unwrap(),
            "--results",
            "elsewhere",
        ],
        &["--results", "`simulate` keeps no results files"],
    );
    let flexible =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ross/rotor-example.problem.toml");
    assert_input_error(
        &["modes", flexible.to_str().unwrap(), "--duration", "5"],
        &["--duration", "`modes` simulates no drop"],
    );
    assert_input_error(
        &[
            "modes",
            flexible.to_str().unwrap(),
            "--set",
            "simulation.duration_s=5",
        ],
        &["simulation.duration_s", "reads no [simulation]"],
    );
}

#[test]
fn every_commands_help_shows_examples_of_it() {
    for command in [
        "simulate",
        "sweep",
        "merge",
        "optimize",
        "report",
        "uncertainty",
        "modes",
    ] {
        let out = rotordrop(&[command, "--help"]);
        assert!(out.status.success(), "{command}");
        let help = String::from_utf8_lossy(&out.stdout);
        let examples = help.split("Examples").nth(1).unwrap_or_default();
        assert!(
            examples.contains(&format!("rotordrop {command} ")),
            "{command}: {help}"
        );
    }
}

#[test]
fn short_flags_are_their_long_options() {
    let dir = tempfile::tempdir().unwrap();
    let trace = |name: &str| dir.path().join(name).display().to_string();
    let (long, short) = (trace("long.csv"), trace("short.csv"));
    let run = |args: &[&str]| {
        let out = rotordrop(args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let paper = "problems/paper.toml";
    let duration = "simulation.duration_s=0.005";
    let by_long = run(&[
        "simulate", paper, "--set", duration, "--trace", &long, "--json",
    ]);
    let by_short = run(&["simulate", paper, "-s", duration, "-t", &short, "--json"]);
    // Every figure but the wall time, the drop's and each bearing plane's.
    let metrics = |text: &str| -> Vec<String> {
        let lines = text.lines().filter(|l| !l.contains("\"wall_time_s\""));
        lines.map(str::to_string).collect()
    };
    assert_eq!(metrics(&by_long), metrics(&by_short));
    assert_eq!(
        std::fs::read_to_string(&long).unwrap(),
        std::fs::read_to_string(&short).unwrap()
    );
    let refused = rotordrop(&["simulate", paper, "-r", "elsewhere"]);
    common::assert_input_failure(&refused, "-r", &["--results", "keeps no results files"]);
}
