//! The `uncertainty` command: every bad `[uncertainty]` input exits with code 2 naming the
//! file, the key, the value and what is allowed; its JSON has the promised keys; its results
//! resume after an interruption, split into shards that merge, and do not depend on the
//! number of threads. Every run has a temp dir as current directory.

use crate::common;

use std::path::Path;
use std::process::{Command, Output};

use common::{assert_input_failure, rotordrop_in};

/// Short drops and few samples: 16 samples plus 4 x 8 for the indices, at paper.toml's two
/// speeds, 96 cheap drops. The distributions are paper.toml's own.
const SMALL: &str = "[simulation]\nduration_s = 0.02\n[uncertainty]\nsamples = 16\n\
                     sensitivity_samples = 8\nbootstrap = 200\n";

fn assert_rejected(body: &str, args: &[&str], needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let problem = common::extending_paper(dir.path(), "bad.toml", body);
    let problem = problem.display().to_string();
    let mut all = vec!["uncertainty", problem.as_str()];
    all.extend(args);
    let out = rotordrop_in(dir.path(), &all);
    let stderr = assert_input_failure(&out, body, needles);
    assert!(
        stderr.contains(&problem) || stderr.contains("--"),
        "origin not named: {stderr}"
    );
    assert!(
        !dir.path().join("results").exists(),
        "a rejected problem wrote results"
    );
}

#[test]
fn a_negative_standard_deviation_is_rejected() {
    assert_rejected(
        "[uncertainty.vary]\n\"sleeve.mass_kg\" = { distribution = \"normal\", mean = 0.5, sd = -0.05 }\n",
        &[],
        &["uncertainty.vary.sleeve.mass_kg.sd", "-0.05", "> 0"],
    );
}

#[test]
fn crossed_truncation_bounds_are_rejected() {
    assert_rejected(
        "[uncertainty.vary]\n\"sleeve.mass_kg\" = { distribution = \"truncated_normal\", mean = 0.5, sd = 0.05, min = 0.6, max = 0.4 }\n",
        &[],
        &["uncertainty.vary.sleeve.mass_kg.min", "0.6 (max 0.4)", "min < max"],
    );
}

#[test]
fn a_lognormal_of_a_key_that_can_be_negative_is_rejected() {
    assert_rejected(
        "[uncertainty.vary]\n\"catcher_bearing.ball_offset_deg\" = { distribution = \"lognormal\", median = 10.0, sigma_log = 0.2 }\n",
        &[],
        &[
            "uncertainty.vary.catcher_bearing.ball_offset_deg",
            "lognormal",
            "negative",
            "uniform, normal or truncated_normal",
        ],
    );
}

#[test]
fn a_key_that_does_not_exist_is_rejected() {
    assert_rejected(
        "[uncertainty.vary]\n\"rotor.mass_kgg\" = { distribution = \"uniform\", min = 4.0, max = 6.0 }\n",
        &[],
        &["rotor.mass_kgg", "rotor.mass_kg"],
    );
    assert_rejected(
        "[uncertainty.vary]\n\"objective.force_weight\" = { distribution = \"uniform\", min = 1.0, max = 2.0 }\n",
        &[],
        &["uncertainty.vary.objective.force_weight", "machine or the run"],
    );
}

#[test]
fn a_design_variable_cannot_be_uncertain() {
    assert_rejected(
        "[uncertainty.vary]\n\"buffer.damping_n_s_per_m\" = { distribution = \"uniform\", min = 1000.0, max = 2000.0 }\n",
        &[],
        &[
            "uncertainty.vary.buffer.damping_n_s_per_m",
            "design.variable[1]",
            "not a design variable",
        ],
    );
}

#[test]
fn a_normal_reaching_invalid_values_is_rejected() {
    // m_s 0.5 kg +- 6 x 0.1 kg reaches -0.1 kg.
    assert_rejected(
        "[uncertainty.vary]\n\"sleeve.mass_kg\" = { distribution = \"normal\", mean = 0.5, sd = 0.1 }\n",
        &[],
        &[
            "uncertainty.vary.sleeve.mass_kg",
            "reaches -0.1",
            "truncated_normal",
        ],
    );
}

#[test]
fn unknown_distributions_parameters_and_counts_are_rejected() {
    assert_rejected(
        "[uncertainty.vary]\n\"sleeve.mass_kg\" = { distribution = \"beta\", min = 0.4, max = 0.6 }\n",
        &[],
        &["uncertainty.vary", "beta", "uniform"],
    );
    assert_rejected(
        "[uncertainty.vary]\n\"sleeve.mass_kg\" = { distribution = \"normal\", mean = 0.5, sigma = 0.01 }\n",
        &[],
        &["uncertainty.vary", "sigma"],
    );
    assert_rejected(
        "[uncertainty]\nsensitivity_samples = 512\n",
        &[],
        &["uncertainty.sensitivity_samples", "512", "samples (256)"],
    );
    assert_rejected(
        "",
        &["--samples", "1"],
        &["--samples", "uncertainty.samples", "from 2 to 65536"],
    );
}

#[test]
fn an_option_setting_an_uncertain_key_is_rejected() {
    assert_rejected(
        "",
        &["--set", "rotor.eccentricity_m=1e-5"],
        &["--set", "rotor.eccentricity_m", "ignored"],
    );
}

#[test]
fn a_problem_without_uncertainty_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(common::problem_path("paper.toml")).unwrap();
    let cut = text
        .find("\n[uncertainty]")
        .expect("paper.toml has [uncertainty]");
    let path = dir.path().join("plain.toml");
    std::fs::write(&path, &text[..cut]).unwrap();
    let out = rotordrop_in(dir.path(), &["uncertainty", &path.display().to_string()]);
    assert_input_failure(
        &out,
        "no section",
        &["plain.toml", "uncertainty", "[uncertainty.vary]"],
    );
}

fn run(dir: &Path, args: &[&str], threads: &str) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_rotordrop"))
        .arg("uncertainty")
        .args(args)
        .current_dir(dir)
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .expect("binary runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The printed JSON without what says where and how much was run now.
fn summary(out: &Output) -> serde_json::Value {
    let mut json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let object = json.as_object_mut().expect("an object");
    object.remove("results");
    object.remove("simulated");
    json
}

fn small_problem(dir: &Path) -> String {
    common::extending_paper(dir, "small.toml", SMALL)
        .display()
        .to_string()
}

#[test]
fn json_has_the_promised_keys_for_every_constraint() {
    let dir = tempfile::tempdir().unwrap();
    let problem = small_problem(dir.path());
    let out = run(
        dir.path(),
        &[&problem, "--kf", "5.1e5", "--cf", "1118", "--json"],
        "2",
    );
    let json = summary(&out);
    assert_eq!(json["samples"], 16);
    let probabilities = json["failure_probability"].as_object().unwrap();
    for name in rotordrop::objective::CONSTRAINTS.iter().chain(&["any"]) {
        let p = &probabilities[*name];
        let (estimate, low, high) = (
            p["estimate"].as_f64().unwrap(),
            p["ci_low"].as_f64().unwrap(),
            p["ci_high"].as_f64().unwrap(),
        );
        assert!(low <= estimate && estimate <= high, "{name}: {p}");
        // 0 of 16 has the closed-form upper end 1 - 0.025^(1/16) = 0.2059.
        if estimate == 0.0 {
            assert!((high - 0.205_91).abs() < 1e-4, "{name}: {p}");
        }
    }
    let force = &json["peak_contact_force_n"];
    let q = |k: &str| force[k].as_f64().unwrap();
    assert!(q("p50") <= q("p95") && q("p95") <= q("p99") && q("p99") <= q("max"));
    assert!(q("mean") > 0.0 && q("mean") <= q("max"));
    for kind in ["first_order", "total"] {
        let indices = json["sensitivity"][kind].as_object().unwrap();
        let keys: Vec<&String> = indices.keys().collect();
        assert_eq!(
            keys,
            [
                "amb.drop_phase_deg",
                "contact.friction_dynamic",
                "rotor.eccentricity_m"
            ]
        );
    }
    assert_eq!(json["design"]["buffer.stiffness_n_per_m"], 5.1e5);
    assert_eq!(json["drops"], 96);
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let one = tempfile::tempdir().unwrap();
    let two = tempfile::tempdir().unwrap();
    let a = run(one.path(), &[&small_problem(one.path()), "--json"], "1");
    let b = run(two.path(), &[&small_problem(two.path()), "--json"], "2");
    assert_eq!(summary(&a), summary(&b));
}

#[test]
fn an_interrupted_run_resumes_and_shards_merge_to_the_same_summary() {
    let dir = tempfile::tempdir().unwrap();
    let problem = small_problem(dir.path());
    let whole = run(dir.path(), &[&problem, "--out", "whole.csv", "--json"], "2");
    let again = run(dir.path(), &[&problem, "--out", "whole.csv", "--json"], "2");
    let json: serde_json::Value = serde_json::from_slice(&again.stdout).unwrap();
    assert_eq!(json["simulated"], 0, "a complete file is reused");
    assert_eq!(summary(&whole), summary(&again));

    // Cut the file as an interrupted run leaves it: half its rows, the last one cut short.
    let path = dir.path().join("whole.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let kept = lines[..lines.len() / 2].join("\n") + "\n" + &lines[lines.len() / 2][..10];
    std::fs::write(&path, kept).unwrap();
    let resumed = run(dir.path(), &[&problem, "--out", "whole.csv", "--json"], "2");
    let json: serde_json::Value = serde_json::from_slice(&resumed.stdout).unwrap();
    let simulated = json["simulated"].as_u64().unwrap();
    assert!(simulated > 0 && simulated < 96, "{simulated}");
    assert_eq!(summary(&whole), summary(&resumed));

    for shard in ["1/2", "2/2"] {
        let out = run(
            dir.path(),
            &[
                &problem,
                "--shard",
                shard,
                "--out",
                &format!("part{}.csv", &shard[..1]),
            ],
            "2",
        );
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.contains("48 of 96 drops"), "{text}");
    }
    let merge = rotordrop_in(
        dir.path(),
        &["merge", "part1.csv", "part2.csv", "--out", "merged.csv"],
    );
    assert!(
        merge.status.success(),
        "{}",
        String::from_utf8_lossy(&merge.stderr)
    );
    let merged = run(
        dir.path(),
        &[&problem, "--out", "merged.csv", "--json"],
        "2",
    );
    assert_eq!(summary(&whole), summary(&merged));
}

#[test]
fn reliability_based_optimisation_scores_designs_by_their_p95_and_failure_bound() {
    let dir = tempfile::tempdir().unwrap();
    let body = format!(
        "{SMALL}max_failure_probability = 0.5\n[optimise]\nmethod = \"pso\"\nmax_evals = 4\n"
    );
    let problem = common::extending_paper(dir.path(), "rbdo.toml", &body);
    let out = rotordrop_in(
        dir.path(),
        &["optimize", &problem.display().to_string(), "--json"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let margin = json["constraints"]["failure_probability"].as_f64().unwrap();
    assert_eq!(json["feasible"], margin >= 0.0, "{json}");
    assert!(json["components"]["force_p95"].as_f64().unwrap() > 0.0);
    // 4 designs, each dropped at 2 speeds alone and at 16 samples x 2 speeds.
    assert_eq!(json["simulations"], 4 * (2 + 32));
}

#[test]
fn a_missing_parameter_is_named_at_the_line_of_its_distribution() {
    assert_rejected(
        "[uncertainty.vary]\n\"sleeve.mass_kg\" = { distribution = \"normal\", mean = 0.5 }\n",
        &[],
        &[
            "bad.toml, line 3:",
            "`uncertainty.vary.sleeve.mass_kg.sd` = (missing)",
            "this key is required",
        ],
    );
}

#[test]
fn a_failure_bound_that_is_no_probability_is_rejected_as_such() {
    for p in ["nan", "0.0", "1.0", "-0.5"] {
        assert_rejected(
            &format!("[uncertainty]\nmax_failure_probability = {p}\n"),
            &[],
            &[
                "uncertainty.max_failure_probability",
                "a probability above 0 and below 1",
            ],
        );
    }
}

#[test]
fn a_failure_bound_too_small_for_the_samples_is_rejected() {
    // No failure in 256 samples still leaves an upper bound of 1.43 %.
    assert_rejected(
        "[uncertainty]\nmax_failure_probability = 0.01\n",
        &[],
        &[
            "uncertainty.max_failure_probability",
            "0.01",
            "at least 368 samples",
        ],
    );
}
