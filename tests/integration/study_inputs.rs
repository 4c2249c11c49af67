//! The study sections checked as a whole before anything runs: every sweep case against the
//! problem's rules, size limits before any allocation, design / scenario / sweep clashes, study
//! keys where they cannot act, duplicate scenarios, the optimiser's start in the user's units
//! and one writer per merged file. Each bad input exits with code 2 and a message naming the
//! file, the key, the value and what is allowed, and writes nothing.

use crate::common;

use common::{assert_input_failure, rotordrop_in};

/// Runs `args` (the problem path appended after the command) on a problem extending
/// paper.toml with `body`; checks exit code 2, a message naming the file and every `needle`,
/// and that no results were written.
fn assert_refused(args: &[&str], body: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let problem = common::extending_paper(dir.path(), "bad.toml", body);
    let problem = problem.display().to_string();
    let mut full = vec![args[0], problem.as_str()];
    full.extend(&args[1..]);
    let out = rotordrop_in(dir.path(), &full);
    let stderr = assert_input_failure(&out, &format!("{args:?} with {body}"), needles);
    assert!(stderr.contains(&problem), "file not named: {stderr}");
    for written in ["results", "report"] {
        assert!(
            !dir.path().join(written).exists(),
            "{args:?}: a refused problem wrote {written}/"
        );
    }
}

fn axis(key: &str, min: &str, max: &str, points: usize) -> String {
    format!(
        "[sweep]\n[[sweep.axis]]\nkey = \"{key}\"\nmin = {min}\nmax = {max}\npoints = {points}\n"
    )
}

#[test]
fn sweep_axis_max_is_checked_like_its_min() {
    // Conformity is allowed in (0.5, 1]: the axis starts inside and ends far outside.
    assert_refused(
        &["sweep"],
        &axis("catcher_bearing.conformity", "0.52", "3.0", 3),
        &[
            "sweep.axis[0].key",
            "catcher_bearing.conformity",
            "= 3",
            "(0.5, 1]",
        ],
    );
}

#[test]
fn sweep_case_outside_the_rules_is_refused_naming_its_values_and_scenario() {
    // Every axis value and every scenario is valid alone; the eccentricity 50 um exceeds the
    // 50 um race clearance of the second scenario only together.
    let body = format!(
        "[scenarios.vary]\n\"sleeve.race_clearance_m\" = [0.125e-3, 0.05e-3]\n{}",
        axis("rotor.eccentricity_m", "0.0", "1e-4", 3)
    );
    for command in [&["sweep"][..], &["report", "--out", "report"]] {
        assert_refused(
            command,
            &body,
            &[
                "[sweep] case 5-",
                "rotor.eccentricity_m = 0.00005",
                "scenario rotor.speed_rpm=20000 sleeve.race_clearance_m=0.00005",
                "`rotor.eccentricity_m` = 0.00005",
                "smaller than every clearance",
            ],
        );
    }
}

#[test]
fn large_sweep_is_checked_on_its_corners_and_axis_values() {
    // 400 x 200 points x 4 scenarios = 320000 cases, beyond the exhaustive check: the bad
    // eccentricities are still found, on the damping axis's ends.
    let body = format!(
        "[scenarios.vary]\n\"sleeve.race_clearance_m\" = [0.125e-3, 0.05e-3]\n{}\
         [[sweep.axis]]\nkey = \"buffer.damping_n_s_per_m\"\nmin = 0.0\nmax = 1e4\n\
         points = 200\n",
        axis("rotor.eccentricity_m", "0.0", "1e-4", 400)
    );
    assert_refused(
        &["sweep"],
        &body,
        &[
            "[sweep] case 160001-",
            "buffer.damping_n_s_per_m = 0, scenario rotor.speed_rpm=20000 \
             sleeve.race_clearance_m=0.00005",
            "smaller than every clearance",
        ],
    );
}

#[test]
fn design_corner_outside_the_rules_under_a_scenario_is_refused_naming_it() {
    // Both bounds are valid alone; the upper one exceeds the second scenario's clearance.
    assert_refused(
        &["optimize"],
        "[scenarios.vary]\n\"sleeve.race_clearance_m\" = [0.125e-3, 0.05e-3]\n\
         [[design.variable]]\nkey = \"rotor.eccentricity_m\"\nmin = 0.0\nmax = 1e-4\n",
        &[
            "design corner (rotor.eccentricity_m = 0.0001, scenario \
             rotor.speed_rpm=20000 sleeve.race_clearance_m=0.00005)",
            "`rotor.eccentricity_m` = 0.0001",
            "smaller than every clearance",
            "narrow the [design] bounds",
        ],
    );
}

#[test]
fn oversized_sweep_grid_is_refused_with_its_case_count() {
    // Ten million points would take 18 GB for the case list alone.
    assert_refused(
        &["sweep"],
        &axis("buffer.damping_n_s_per_m", "0.0", "1000.0", 10_000_000),
        &[
            "sweep.axis[0].points",
            "= 10000000",
            "10000000 points x 2 scenarios = 20000000 cases",
            "at most 1000000 cases",
        ],
    );
    // A product that overflows is refused the same way, counted exactly.
    let two = format!(
        "{}[[sweep.axis]]\nkey = \"buffer.stiffness_n_per_m\"\nmin = 1e4\nmax = 1e8\n\
         points = 10000000000000\n",
        axis("buffer.damping_n_s_per_m", "0.0", "1000.0", 10_000_000)
    );
    assert_refused(
        &["optimize"],
        &two,
        &["sweep.axis[1].points", "200000000000000000000 cases"],
    );
}

#[test]
fn oversized_scenario_product_is_refused_with_its_count() {
    let list = |scale: f64| {
        let values: Vec<String> = (1..=101).map(|i| format!("{}", i as f64 * scale)).collect();
        values.join(", ")
    };
    let body = format!(
        "[scenarios.vary]\n\"rotor.speed_rpm\" = [{}]\n\"contact.friction_dynamic\" = [{}]\n",
        list(100.0),
        list(0.001)
    );
    assert_refused(
        &["optimize"],
        &body,
        &[
            "scenarios.vary",
            "lists of 101, 101 values",
            "101 x 101 = 10201",
            "at most 10000 scenarios",
        ],
    );
}

#[test]
fn optimiser_budget_beyond_the_drop_limit_is_refused() {
    let needles = [
        "optimise.max_evals",
        "= 800000",
        "800000 x 2 = 1600000 drops",
        "at most 500000 designs",
    ];
    assert_refused(&["optimize"], "[optimise]\nmax_evals = 800000\n", &needles);
    let dir = tempfile::tempdir().unwrap();
    let paper = common::two_speed_paper(dir.path()).display().to_string();
    let out = rotordrop_in(dir.path(), &["optimize", &paper, "--max-evals", "800000"]);
    assert_input_failure(
        &out,
        "--max-evals 800000",
        &[&["--max-evals"][..], &needles[..]].concat(),
    );
    assert!(!dir.path().join("results").exists());
}

#[test]
fn swarm_larger_than_the_budget_is_refused() {
    assert_refused(
        &["optimize"],
        "[optimise]\nparticles = 1000000000\n",
        &[
            "optimise.particles",
            "= 1000000000",
            "from 2 to optimise.max_evals = 60",
        ],
    );
}

#[test]
fn scenario_key_set_by_a_design_variable_or_a_sweep_axis_is_refused_in_every_command() {
    let by_design = (
        "[scenarios.vary]\n\"buffer.damping_n_s_per_m\" = [1000.0, 2000.0]\n".to_string(),
        [
            "scenarios.vary.buffer.damping_n_s_per_m",
            "[1000, 2000]",
            "design.variable[1] sets `buffer.damping_n_s_per_m` too",
        ],
    );
    let by_axis = (
        format!(
            "[scenarios.vary]\n\"rotor.eccentricity_m\" = [1e-6, 2e-6]\n{}",
            axis("rotor.eccentricity_m", "0.0", "2e-5", 3)
        ),
        [
            "scenarios.vary.rotor.eccentricity_m",
            "[0.000001, 0.000002]",
            "sweep.axis[0] sets `rotor.eccentricity_m` too",
        ],
    );
    for (body, needles) in [by_design, by_axis] {
        for command in [
            &["optimize"][..],
            &["sweep"],
            &["report", "--out", "report"],
        ] {
            assert_refused(command, &body, &needles);
        }
    }
}

#[test]
fn study_keys_are_refused_where_they_change_no_drop() {
    assert_refused(
        &["optimize"],
        "[scenarios.vary]\n\"objective.required_margin\" = [0.1, 0.2]\n",
        &[
            "scenarios.vary.objective.required_margin",
            "[0.1, 0.2]",
            "a numeric key of the machine or the run",
        ],
    );
    assert_refused(
        &["sweep"],
        &axis("objective.required_margin", "0.1", "0.3", 3),
        &[
            "sweep.axis[0].key",
            "objective.required_margin",
            "a numeric key of the machine or the run",
        ],
    );
    assert_refused(
        &["optimize"],
        "[[design.variable]]\nkey = \"optimise.initial_step\"\nmin = 0.1\nmax = 0.3\n",
        &[
            "design.variable[0].key",
            "optimise.initial_step",
            "a numeric key of the machine or the run",
        ],
    );
}

#[test]
fn duplicate_scenarios_are_refused() {
    assert_refused(
        &["optimize"],
        "[scenarios.vary]\n\"rotor.speed_rpm\" = [20000.0, 30000.0, 20000.0]\n",
        &[
            "scenarios.vary.rotor.speed_rpm",
            "[20000, 30000, 20000]",
            "entry 3 (20000) repeats an earlier one",
        ],
    );
    // Zipped lists may repeat a value; two whole scenarios may not be the same.
    assert_refused(
        &["optimize"],
        "[scenarios]\ncombine = \"zip\"\n[scenarios.vary]\n\
         \"rotor.speed_rpm\" = [20000.0, 30000.0, 20000.0]\n\
         \"contact.friction_dynamic\" = [0.1, 0.1, 0.1]\n",
        &[
            "scenarios.vary",
            "scenarios 1 and 3 both contact.friction_dynamic=0.1 rotor.speed_rpm=20000",
            "distinct scenarios",
        ],
    );
    // An angle and the same angle a turn away drop the rotor alike.
    for (list, repeat) in [
        (
            "[0.0, 360.0]",
            "entry 2 (360) repeats an earlier one, entry 1 (0)",
        ),
        (
            "[90.0, 45.0, -270.0]",
            "entry 3 (-270) repeats an earlier one, entry 1 (90)",
        ),
    ] {
        for command in ["optimize", "sweep"] {
            assert_refused(
                &[command],
                &format!("[scenarios.vary]\n\"amb.drop_phase_deg\" = {list}\n"),
                &["scenarios.vary.amb.drop_phase_deg", repeat, "modulo 360"],
            );
        }
    }
    assert_refused(
        &["optimize"],
        "[scenarios]\ncombine = \"zip\"\n[scenarios.vary]\n\
         \"rotor.speed_rpm\" = [20000.0, 30000.0, 20000.0]\n\
         \"amb.drop_phase_deg\" = [10.0, 10.0, 370.0]\n",
        &["scenarios 1 and 3 both", "distinct scenarios"],
    );
}

#[test]
fn optimiser_start_out_of_bounds_names_the_bounds_in_user_units() {
    assert_refused(
        &["optimize"],
        "[optimise]\nmethod = \"nelder-mead\"\nstart = [1e3, 2000.0]\n",
        &[
            "optimise.start",
            "[1000, 2000]",
            "one per design variable",
            "buffer.stiffness_n_per_m in [10000, 1e8]",
            "buffer.damping_n_s_per_m in [0, 10000]",
        ],
    );
    assert_refused(
        &["optimize"],
        "[optimise]\nmethod = \"nelder-mead\"\nstart = [1e6]\n",
        &["optimise.start", "2 values"],
    );
    // Only Nelder-Mead reads a start; the default global-local would ignore it.
    assert_refused(
        &["optimize"],
        "[optimise]\nstart = [1e6, 2000.0]\n",
        &[
            "optimise.start",
            "method = \"global-local\"",
            "only with method = \"nelder-mead\"",
        ],
    );
}

#[test]
fn merge_into_a_file_another_process_writes_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let shard = dir.path().join("shard.csv");
    common::results_file(&shard, None);
    let out = dir.path().join("merged.csv");
    let out_name = out.display().to_string();
    let args = ["merge", shard.to_str().unwrap(), "--out", &out_name];
    // flock conflicts between open file descriptions, so this process can stand in for the
    // other writer.
    let held = rotordrop::files::FileLock::acquire(&out).unwrap();
    let refused = rotordrop_in(dir.path(), &args);
    assert_input_failure(
        &refused,
        "merge into a locked file",
        &[&out_name, &format!("pid {}", std::process::id())],
    );
    assert!(!out.exists(), "a refused merge wrote its output");
    drop(held);
    let merged = rotordrop_in(dir.path(), &args);
    assert!(merged.status.success(), "{merged:?}");
    assert!(std::fs::read_to_string(&out).unwrap().contains("1-bb"));
    assert!(
        !rotordrop::files::lock_path(&out).exists(),
        "the merge left its lock file"
    );
}

#[test]
fn optimiser_start_in_user_units_is_the_first_design_evaluated() {
    let dir = tempfile::tempdir().unwrap();
    let problem = common::extending_paper(
        dir.path(),
        "start.toml",
        "[simulation]\nduration_s = 0.02\n\
         [optimise]\nmethod = \"nelder-mead\"\nmax_evals = 1\nstart = [1e6, 2000.0]\n",
    );
    let out = rotordrop_in(
        dir.path(),
        &["optimize", problem.to_str().unwrap(), "--json"],
    );
    assert!(out.status.success(), "{out:?}");
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let best = &report["best"];
    // Through the log-scale unit coordinate and back: exact for this decade value (measured),
    // a few ulps allowed for the rounding of log10 and powf.
    let kf = best["buffer.stiffness_n_per_m"].as_f64().unwrap();
    assert!((kf / 1e6 - 1.0).abs() < 1e-12, "{best}");
    assert_eq!(best["buffer.damping_n_s_per_m"].as_f64(), Some(2000.0));
    assert_eq!(report["options"]["start"], serde_json::json!([1e6, 2000.0]));
}

#[test]
fn option_of_a_key_the_study_sets_itself_is_refused() {
    let paper = common::problem_path("paper.toml").display().to_string();
    for (args, needles) in [
        (
            vec!["optimize", &paper, "--kf", "1e6"],
            vec![
                "--kf",
                "`buffer.stiffness_n_per_m` = 1000000",
                "design.variable[0]",
                "would be ignored",
            ],
        ),
        (
            vec!["sweep", &paper, "--set", "rotor.speed_rpm=25000"],
            vec![
                "--set",
                "`rotor.speed_rpm` = 25000",
                "scenarios.vary.rotor.speed_rpm",
                "would be ignored",
            ],
        ),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let out = rotordrop_in(dir.path(), &args);
        assert_input_failure(&out, &format!("{args:?}"), &needles);
        assert!(!dir.path().join("results").exists());
    }
}

#[test]
fn a_periodic_range_that_is_not_a_whole_turn_is_refused() {
    for range in [
        "\"rotor.speed_rpm\" = { min = 10000.0, max = 30000.0, periodic = true }",
        "\"amb.drop_phase_deg\" = { min = 0.0, max = 180.0, periodic = true }",
    ] {
        assert_refused(
            &["optimize"],
            &format!("[scenarios.vary]\n{range}\n"),
            &["periodic", "one whole turn"],
        );
    }
}

/// A count (a key that takes whole numbers alone, such as `catcher_bearing.ball_count`) takes
/// whole values alone: listed in `[scenarios.vary]` it is tried at each, and a sweep axis, a
/// range, a design variable or a distribution that would set it between whole numbers is
/// refused, naming what to write instead.
#[test]
fn a_count_is_varied_by_whole_numbers_alone() {
    const BALLS: &str = "catcher_bearing.ball_count";
    let dir = tempfile::tempdir().unwrap();
    let listed = common::extending_paper(
        dir.path(),
        "listed.toml",
        &format!("[scenarios.vary]\n\"{BALLS}\" = [8, 12]\n"),
    );
    let doc = rotordrop::problem::ProblemDoc::load(&listed).unwrap();
    let study = rotordrop::study::Study::from_doc(doc).unwrap();
    let counts: Vec<u32> = study
        .scenarios
        .iter()
        .map(|s| study.problem(&[], s).unwrap().catcher_bearing.ball_count)
        .collect();
    // Each count at each of the two listed speeds, the count varying slowest.
    let labels: Vec<&str> = study.scenarios.iter().map(|s| s.label.as_str()).collect();
    assert_eq!(counts, [8, 8, 12, 12], "{labels:?}");

    // A quantity written without a point is no count: its range stands.
    let written_whole = common::extending_paper(
        dir.path(),
        "whole.toml",
        "[rotor]\nspeed_rpm = 20000\n[scenarios]\naggregate = \"worst\"\n[scenarios.vary]\n\
         \"rotor.speed_rpm\" = { min = 10000, max = 30000 }\n",
    );
    let doc = rotordrop::problem::ProblemDoc::load(&written_whole).unwrap();
    let study = rotordrop::study::Study::from_doc(doc).unwrap();
    assert_eq!(study.ranges.len(), 1);

    let advice = format!("list the counts to try in [scenarios.vary] instead, e.g. \"{BALLS}\"");
    assert_refused(
        &["sweep"],
        &axis(BALLS, "8", "13", 3),
        &[
            "sweep.axis[0].points",
            "= 3",
            "at 8, 10.5, 13",
            "is a count",
        ],
    );
    assert_refused(
        &["optimize"],
        &format!("[[design.variable]]\nkey = \"{BALLS}\"\nmin = 8\nmax = 12\n"),
        &[
            "design.variable[0].key",
            "a design variable would set",
            &advice,
        ],
    );
    assert_refused(
        &["optimize"],
        &format!("[scenarios.vary]\n\"{BALLS}\" = {{ min = 8, max = 12 }}\n"),
        &[
            &format!("scenarios.vary.{BALLS}"),
            "a range would set",
            &advice,
        ],
    );
    assert_refused(
        &["uncertainty"],
        &format!(
            "[uncertainty.vary]\n\"{BALLS}\" = {{ distribution = \"uniform\", min = 8.0, max = 12.0 }}\n"
        ),
        &[BALLS, "a distribution would set", &advice],
    );
}
