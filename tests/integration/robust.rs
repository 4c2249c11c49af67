//! Robust evaluation on real drops: the worst over a speed range and over the drop phase
//! against dense scans, a tolerance box that fails where its centre holds, the same numbers
//! on one thread and two, and every bad range or tolerance refused with exit code 2.

use crate::common;

use std::path::Path;

use common::{assert_input_failure, extending_robust_paper, rotordrop_in};
use rotordrop::problem::ProblemDoc;
use rotordrop::study::{DesignEvaluation, Study};

const KF: &str = "buffer.stiffness_n_per_m";
const CF: &str = "buffer.damping_n_s_per_m";

/// The design docs/robustness.md measures: it loses its collision margin between the paper's
/// two speeds.
fn knife_edge() -> Vec<(String, f64)> {
    vec![(KF.to_string(), 5.1e5), (CF.to_string(), 1118.0)]
}

/// The design variables of paper.toml, with `tolerance` (TOML text, empty for none).
fn design(tolerance: &str) -> String {
    format!(
        "[design]\n[[design.variable]]\nkey = \"{KF}\"\nmin = 1.0e4\nmax = 1.0e8\n{tolerance}\n\
         [[design.variable]]\nkey = \"{CF}\"\nmin = 0.0\nmax = 10000.0\n{tolerance}\n"
    )
}

/// No margin asked beyond the physical limits: that design then holds everywhere, so
/// its evaluation is carried through the refinement (an infeasible design stops before it).
const FEASIBLE: &str = "[objective]\nrequired_margin = 0.0\n";

fn study(dir: &Path, body: &str) -> Study {
    let path = extending_robust_paper(dir, "robust.toml", body);
    let mut study = Study::from_doc(ProblemDoc::load(&path).unwrap()).unwrap();
    study.results_dir = dir.join("results");
    study
}

/// The worst peak force and smallest collision margin over every drop of `eval`'s value, as
/// the force term (per bearing over C_0) converted back to newtons.
fn worst(study: &Study, eval: &DesignEvaluation) -> (f64, f64) {
    let force = eval.value.components["force"];
    let per_bearing = force * study.base.catcher_bearing.static_load_rating_n;
    (
        per_bearing * f64::from(study.base.catcher_bearing.count),
        eval.value.constraints["collision"],
    )
}

/// The dense scan: `n` points over the range of the study's one range axis.
fn dense(study: &Study, design: &[(String, f64)], n: usize) -> (f64, f64) {
    use rayon::prelude::*;
    let axis = &study.ranges[0];
    let results: Vec<_> = (0..n)
        .into_par_iter()
        .map(|i| {
            let x = axis.min + (axis.max - axis.min) * i as f64 / (n - 1) as f64;
            let scenario = study.range_scenario(&study.scenarios[0], &[x]);
            study.cached_run(design, &scenario)
        })
        .collect();
    let peak = results
        .iter()
        .map(|r| r.metrics.as_ref().unwrap().peak_contact_force_n)
        .fold(f64::NEG_INFINITY, f64::max);
    let margin = results
        .iter()
        .map(|r| r.value.constraints["collision"])
        .fold(f64::INFINITY, f64::min);
    (peak, margin)
}

/// Checks that the worst peak force and collision margin of that design over the one
/// range of the study `body` makes lie within 1 % of a 201-point dense scan of that range (a
/// margin may also come out below it), in fewer drops than the scan.
fn assert_within_a_percent_of_a_dense_scan(body: &str, what: &str) {
    let dir = tempfile::tempdir().unwrap();
    let study = study(dir.path(), body);
    assert_eq!(study.ranges.len(), 1);
    let eval = study.evaluate(&knife_edge());
    let (peak, margin) = worst(&study, &eval);
    let (dense_peak, dense_margin) = dense(&study, &knife_edge(), 201);
    eprintln!(
        "{what}: worst peak {peak} N vs dense {dense_peak} N; collision margin {margin} vs \
         dense {dense_margin}; {} drops",
        eval.simulations
    );
    assert!(eval.simulations < 201, "{} drops", eval.simulations);
    assert!(peak >= 0.99 * dense_peak, "{peak} vs {dense_peak}");
    assert!(peak <= 1.01 * dense_peak, "{peak} vs {dense_peak}");
    assert!(
        (margin - dense_margin).abs() <= 0.01 * dense_margin.abs() || margin < dense_margin,
        "{margin} vs {dense_margin}"
    );
}

/// What a robust evaluation must find: the worst over 10000-30000 rpm lies within 1 % of a 201-point
/// dense scan (every 100 rpm), for the peak force and for the collision margin. Measured:
/// 444.11 N against 444.00 N, margin 0.0908 against 0.0905, in 25 drops.
#[test]
fn the_worst_over_the_speed_range_is_within_a_percent_of_a_dense_scan() {
    let body = format!(
        "{}{FEASIBLE}[scenarios.vary]\n\"amb.drop_phase_deg\" = [0.0]\n",
        design("")
    );
    assert_within_a_percent_of_a_dense_scan(&body, "speed range");
}

/// The same over the drop phase, a periodic range, at 27000 rpm where that design is
/// worst. Measured: 441.5 N against 443.7 N, margin 0.0961 against 0.0958, in 14 drops.
#[test]
fn the_worst_over_the_drop_phase_is_within_a_percent_of_a_dense_scan() {
    let body = format!(
        "{}{FEASIBLE}[scenarios.vary]\n\"rotor.speed_rpm\" = [27000.0]\n",
        design("")
    );
    assert_within_a_percent_of_a_dense_scan(&body, "phase range");
}

/// The soft corner: K_f 5.1e5, C_f 1118 keeps clear of the sleeve at 27000 rpm built
/// exactly, but built 20 % soft on both it hits the sleeve. The box is infeasible, and the
/// collision that decides it is at that corner.
#[test]
fn a_design_that_holds_built_exactly_fails_when_built_twenty_percent_soft() {
    let dir = tempfile::tempdir().unwrap();
    let body = format!(
        "{}[objective]\nrequired_margin = 0.0\n[scenarios.vary]\n\
         \"rotor.speed_rpm\" = [27000.0]\n\"amb.drop_phase_deg\" = [0.0]\n",
        design("tolerance = 0.2")
    );
    let study = study(dir.path(), &body);
    assert!(study.ranges.is_empty());
    let exact = study.evaluate_listed(&knife_edge());
    assert!(exact.value.feasible, "{:?}", exact.value);
    let boxed = study.evaluate(&knife_edge());
    assert!(!boxed.value.feasible, "{:?}", boxed.value);
    assert!(boxed.value.constraints["collision"] < 0.0);
    let culprit = boxed
        .per_scenario
        .iter()
        .min_by(|a, b| {
            a.value.constraints["collision"].total_cmp(&b.value.constraints["collision"])
        })
        .unwrap();
    assert!(
        culprit.scenario.contains("buffer.stiffness_n_per_m=408000")
            && culprit.scenario.contains("buffer.damping_n_s_per_m=894.4"),
        "{}",
        culprit.scenario
    );
    assert!(culprit.metrics.as_ref().unwrap().rotor_sleeve_collisions > 0);
}

/// Robust evaluation runs its drops in parallel and caches them: the numbers do not depend on
/// the thread count.
#[test]
fn a_robust_evaluation_is_identical_on_one_and_two_threads() {
    let body = format!(
        "{}[simulation]\nduration_s = 0.02\n",
        design("tolerance = 0.2")
    );
    let run = |threads: usize| {
        let dir = tempfile::tempdir().unwrap();
        let study = study(dir.path(), &body);
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| study.evaluate(&knife_edge()))
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.value.objective.to_bits(), two.value.objective.to_bits());
    assert_eq!(one.value.constraints, two.value.constraints);
    assert_eq!(one.simulations, two.simulations);
    let labels = |e: &DesignEvaluation| -> Vec<String> {
        e.per_scenario.iter().map(|r| r.scenario.clone()).collect()
    };
    assert_eq!(labels(&one), labels(&two));
}

/// Scenario generation bounds each round's designs by the best before their batch and ends
/// drops and designs that lost: the bound is fixed per batch and the cases run in fixed
/// groups, so the optimisation, its counts and its early stops do not depend on the thread
/// count; and the recommendation's verification has no drop ended early. The rounds' screens
/// (short drops) are the same on either count too, and the answer is a full verification's:
/// its drops run the whole duration. Over the speed range alone, built exactly, on 0.02 s
/// drops, to be quick.
#[test]
fn a_bounded_robust_optimisation_is_identical_on_one_and_two_threads() {
    let body = format!(
        "{}[simulation]\nduration_s = 0.02\n[optimise]\nmax_evals = 24\n\
         [scenarios.vary]\n\"amb.drop_phase_deg\" = [0.0]\n",
        design("")
    );
    let run = |threads: usize| {
        let dir = tempfile::tempdir().unwrap();
        let study = study(dir.path(), &body);
        let options = rotordrop::study::optimise_options(&study).unwrap();
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                rotordrop::study::optimize(&study, &options, None, &rotordrop::progress::Quiet)
                    .unwrap()
            })
    };
    let (one, two) = (run(1), run(2));
    eprintln!(
        "{} rounds, {} drops simulated, {} ended early, {} cases skipped",
        one.rounds, one.drops_simulated, one.drops_ended_early, one.cases_skipped
    );
    assert_eq!(one.best, two.best);
    assert_eq!(one.objective.to_bits(), two.objective.to_bits());
    assert_eq!(one.history, two.history);
    assert_eq!(
        (one.simulations, one.drops_ended_early, one.cases_skipped),
        (two.simulations, two.drops_ended_early, two.cases_skipped)
    );
    assert!(one.drops_ended_early > 0, "no drop was ended early");
    assert_eq!(
        (one.screen_simulations, one.verified_rounds),
        (two.screen_simulations, two.verified_rounds)
    );
    assert!(one.screen_simulations > 0, "no round was screened");
    assert!(one.verified_rounds >= 1);
    let dir = tempfile::tempdir().unwrap();
    assert_challenger_tried(&study(dir.path(), &body), &one);
    for r in &one.per_scenario {
        let m = r.metrics.as_ref().unwrap();
        assert_eq!(
            m.early_stop, None,
            "{}: the verification ended a drop",
            r.scenario
        );
        assert_eq!(m.duration_s, 0.02, "{}: not a whole drop", r.scenario);
    }
}

/// Checks `report`'s challenger against the study: its design is the nominal twin's optimum
/// (optimised here again), its objective and feasibility that design's robust evaluation, the
/// searched design's evaluation gives the searched objective, and the answer is the better of
/// the two feasible designs, the search's when the nominal optimum breaks a requirement.
fn assert_challenger_tried(study: &Study, report: &rotordrop::study::OptimiseReport) {
    let c = report
        .challenger
        .as_ref()
        .expect("a robust study's challenger");
    let twin = study.nominal();
    let options = rotordrop::study::optimise_options(&twin).unwrap();
    let nominal =
        rotordrop::study::optimize(&twin, &options, None, &rotordrop::progress::Quiet).unwrap();
    assert_eq!(c.design, nominal.best);
    let evaluate = |d: &std::collections::BTreeMap<String, f64>| {
        study.evaluate(&d.clone().into_iter().collect::<Vec<_>>())
    };
    let (challenger, searched) = (evaluate(&c.design), evaluate(&c.searched));
    assert_eq!(challenger.value.objective.to_bits(), c.objective.to_bits());
    assert_eq!(challenger.value.feasible, c.feasible);
    assert_eq!(
        searched.value.objective.to_bits(),
        c.searched_objective.to_bits()
    );
    let taken = c.feasible && c.objective < c.searched_objective;
    assert_eq!(c.taken, taken);
    let answer = if taken { &challenger } else { &searched };
    assert_eq!(report.best, answer.design);
    assert_eq!(report.objective.to_bits(), answer.value.objective.to_bits());
    assert_eq!(report.feasible, answer.value.feasible);
}

/// On ROSS's example rotor (`problems/ross-rotor.toml`, its whole drops) the scenario
/// generation's design after its rounds, near K_f 3.6 MN/m, C_f 0.86 kN s/m, still breaks a
/// requirement somewhere in the box and ranges (objective 12.1 measured), while the nominal
/// optimum, near K_f 2.5 MN/m, C_f 0.16 kN s/m, holds over all of them (0.0406): the answer is
/// the nominal optimum.
#[test]
fn a_nominal_optimum_that_holds_everywhere_and_scores_better_is_the_answer() {
    let dir = tempfile::tempdir().unwrap();
    let path = common::problem_path("ross-rotor.toml");
    let mut study = Study::from_doc(ProblemDoc::load(&path).unwrap()).unwrap();
    study.results_dir = dir.path().join("results");
    let options = rotordrop::study::optimise_options(&study).unwrap();
    let report =
        rotordrop::study::optimize(&study, &options, None, &rotordrop::progress::Quiet).unwrap();
    let c = report.challenger.as_ref().unwrap();
    eprintln!(
        "searched {:?}: {}; nominal optimum {:?}: {} (feasible {})",
        c.searched, c.searched_objective, c.design, c.objective, c.feasible
    );
    assert!(c.taken, "the nominal optimum was not taken");
    assert!(report.feasible);
    assert_challenger_tried(&study, &report);
}

/// Scenario generation on real drops: a robust optimisation whose last round's log is cut
/// short, as a kill leaves it, resumes to the same design, objective and rounds, replaying the
/// finished rounds and the verifications from their logs; once finished, it replays without
/// a drop.
#[test]
fn an_interrupted_robust_optimisation_resumes_to_the_same_design() {
    let body = format!(
        "{}[simulation]\nduration_s = 0.02\n[optimise]\nmax_evals = 10\n",
        design("tolerance = 0.2")
    );
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("run.jsonl");
    let run = || {
        let study = study(dir.path(), &body);
        let options = rotordrop::study::optimise_options(&study).unwrap();
        rotordrop::study::optimize(&study, &options, Some(&log), &rotordrop::progress::Quiet)
            .unwrap()
    };
    let first = run();
    eprintln!(
        "{} rounds, {} cases, {} designs, {} drops simulated, feasible {}",
        first.rounds, first.active_cases, first.evaluations, first.drops_simulated, first.feasible
    );
    let last = match first.rounds {
        1 => log.clone(),
        n => log.with_extension(format!("round{n}.jsonl")),
    };
    let text = std::fs::read_to_string(&last).unwrap();
    let kept: Vec<&str> = text.lines().take(3).collect();
    std::fs::write(&last, kept.join("\n") + "\n").unwrap();
    let resumed = run();
    assert_eq!(resumed.best, first.best);
    assert_eq!(resumed.objective.to_bits(), first.objective.to_bits());
    assert_eq!(resumed.constraints, first.constraints);
    assert_eq!(resumed.rounds, first.rounds);
    assert_eq!(resumed.evaluations, first.evaluations);
    assert!(
        resumed.fresh_evaluations < first.fresh_evaluations,
        "{} fresh on resume",
        resumed.fresh_evaluations
    );
    assert!(resumed.drops_simulated < first.drops_simulated);
    let replayed = run();
    assert_eq!(replayed.best, first.best);
    assert_eq!(
        (replayed.fresh_evaluations, replayed.drops_simulated),
        (0, 0)
    );
}

/// Every bad range or tolerance: exit code 2, the file, the key, the value and what is
/// allowed, and nothing written.
#[test]
fn bad_ranges_and_tolerances_are_refused_naming_file_key_value_and_rule() {
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            "[scenarios.vary]\n\"rotor.speed_rpm\" = { min = 30000.0, max = 10000.0 }\n".into(),
            vec!["scenarios.vary.rotor.speed_rpm.min", "30000 (max 10000)", "min < max"],
        ),
        (
            "[scenarios.vary]\n\"rotor.speed_rpm\" = { min = 10000.0, max = inf }\n".into(),
            vec!["scenarios.vary.rotor.speed_rpm.max", "10000 (max inf)", "finite ends"],
        ),
        (
            "[scenarios.vary]\n\"rotor.speed_rpm\" = { min = 10000.0, max = 30000.0, samples = 3 }\n"
                .into(),
            vec![
                "scenarios.vary.rotor.speed_rpm.samples",
                "3",
                "from 15 to 1000",
                "unbalance phase at impact",
            ],
        ),
        (
            "[scenarios.vary]\n\"amb.drop_phase_deg\" = { min = 0.0, max = 360.0, samples = 2 }\n"
                .into(),
            vec!["scenarios.vary.amb.drop_phase_deg.samples", "2", "4 per period"],
        ),
        (
            "[scenarios.vary]\n\"rotor.speed_rpm\" = { min = 10000.0, max = 30000.0, step = 5 }\n"
                .into(),
            vec![
                "scenarios.vary.rotor.speed_rpm.step",
                "allowed here: min, max, periodic, samples",
            ],
        ),
        (
            "[scenarios.vary]\n\"rotor.speed_rpm\" = \"fast\"\n".into(),
            vec!["scenarios.vary", "rotor.speed_rpm", "fast", "a list of values"],
        ),
        (
            "[scenarios.vary]\n\"rotor.eccentricity_m\" = { min = -1e-6, max = 1e-5 }\n".into(),
            vec!["rotor.eccentricity_m", "-1e-6", "scenarios.vary"],
        ),
        (
            "[scenarios.vary]\n\"optimise.seed\" = { min = 1.0, max = 2.0 }\n".into(),
            vec!["scenarios.vary.optimise.seed", "a numeric key of the machine"],
        ),
        (
            design("tolerance = 1.5"),
            vec!["design.variable[0].tolerance", "1.5", "(0, 1)"],
        ),
        (
            design("tolerance = -0.1"),
            vec!["design.variable[0].tolerance", "-0.1", "(0, 1)"],
        ),
        (
            "[scenarios]\naggregate = \"mean\"\n".into(),
            vec!["scenarios.aggregate", "\"worst\" when"],
        ),
        (
            design("tolerance = 0.2")
                .replacen("[design]\n", "[design]\ntolerance_points = \"edges\"\n", 1),
            vec!["design.tolerance_points", "edges"],
        ),
    ];
    for (body, needles) in cases {
        let dir = tempfile::tempdir().unwrap();
        let problem = extending_robust_paper(dir.path(), "bad.toml", &body);
        let problem = problem.display().to_string();
        let out = rotordrop_in(dir.path(), &["optimize", &problem]);
        let stderr = assert_input_failure(&out, &body, &needles);
        assert!(stderr.contains("bad.toml"), "file not named: {stderr}");
        assert!(
            !dir.path().join("results").exists(),
            "{body}: results written"
        );
    }
}

/// The "done when" check, run by hand after the README's first command (whose optimisation
/// log it replays; `cargo test --test integration robust:: -- --ignored --nocapture`): the robust optimum of
/// the bundled problem against the best robustly feasible point of a 7 x 6 grid around the
/// feasible region (K_f 4e5-2e6 log, C_f 500-3000), every grid point evaluated over its box
/// and both ranges as the optimiser verifies a design.
#[test]
#[ignore = "about 12000 drops: minutes on two cores"]
fn the_robust_optimum_is_close_to_the_best_robust_grid_point() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = ProblemDoc::load(&common::problem_path("paper.toml")).unwrap();
    let mut study = Study::from_doc(doc).unwrap();
    study.results_dir = root.join("results");
    let options = rotordrop::study::optimise_options(&study).unwrap();
    let report =
        rotordrop::study::optimize(&study, &options, None, &rotordrop::progress::Quiet).unwrap();
    assert!(report.feasible);
    let design: Vec<(String, f64)> = report.best.clone().into_iter().collect();
    let (peak, _) = worst(&study, &study.evaluate(&design));
    let mut best: Option<(f64, Vec<(String, f64)>)> = None;
    for i in 0..7 {
        for j in 0..6 {
            let kf = 4e5 * 5f64.powf(i as f64 / 6.0);
            let cf = 500.0 + 500.0 * j as f64;
            let point = vec![(KF.to_string(), kf), (CF.to_string(), cf)];
            let eval = study.evaluate(&point);
            let (grid_peak, _) = worst(&study, &eval);
            eprintln!(
                "grid K_f {kf:.4e} C_f {cf}: feasible {} worst peak {grid_peak:.1} N",
                eval.value.feasible
            );
            if eval.value.feasible && best.as_ref().is_none_or(|(b, _)| grid_peak < *b) {
                best = Some((grid_peak, point));
            }
        }
    }
    let (grid_peak, grid_design) = best.expect("a feasible grid point");
    eprintln!(
        "optimum {design:?}: worst peak {peak:.1} N; grid best {grid_design:?}: {grid_peak:.1} N"
    );
    assert!(peak <= 1.05 * grid_peak, "{peak} vs {grid_peak}");
}

/// Branch and bound ends a drop once its objective is proven above the bound it is given (the
/// best design so far). Runs every design of `stiffness` x `damping` (N/m, N s/m) of the
/// paper's grid (`problems/paper-sweep.toml`, at 20000 and 30000 rpm) bounded by the force
/// term of about 460 N on the two bearings of C_0 2300 N (the robust recommendation's worst
/// case) and whole. A drop that ends early must be above the bound run whole too, its verdict
/// (feasibility, the figure that stopped it) the whole drop's and its peak no more than the
/// whole drop's, within the accuracy guard's 0.2 %; a drop that is not ended must be the whole
/// drop exactly. Returns how many
/// ended early and how many ran whole.
fn assert_bounded_drops_keep_their_verdicts(stiffness: &[f64], damping: &[f64]) -> (usize, usize) {
    use rayon::prelude::*;
    use rotordrop::metrics::LossFigure;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper-sweep.toml");
    let study = Study::from_doc(ProblemDoc::load(&path).unwrap()).unwrap();
    let bound = 0.1;
    let cases: Vec<(Vec<(String, f64)>, usize)> = stiffness
        .iter()
        .flat_map(|&k| damping.iter().map(move |&c| (k, c)))
        .flat_map(|(k, c)| {
            (0..study.scenarios.len())
                .map(move |s| (vec![(KF.to_string(), k), (CF.to_string(), c)], s))
        })
        .collect();
    let runs: Vec<_> = cases
        .par_iter()
        .map(|(design, s)| {
            let scenario = &study.scenarios[*s];
            (
                study.run(design, scenario),
                study.run_within(design, scenario, Some(bound)),
            )
        })
        .collect();
    let (mut ended, mut whole) = (0, 0);
    for ((design, s), (full, bounded)) in cases.iter().zip(&runs) {
        let what = format!("{design:?} at {}", study.scenarios[*s].label);
        let (Some(fm), Some(bm)) = (&full.metrics, &bounded.metrics) else {
            assert_eq!(full.failure.is_some(), bounded.failure.is_some(), "{what}");
            continue;
        };
        let Some(stop) = bm.early_stop else {
            whole += 1;
            // What the drop cost may differ, nothing it found: a bounded first run that ended
            // within the accuracy guard's noise of its bound is re-run tighter by the guard,
            // which then runs whole, and the cost adds both runs' steps.
            let cost_free = |m: &rotordrop::metrics::Metrics| {
                let mut m = m.clone();
                let free = |m: &mut rotordrop::metrics::Metrics| {
                    m.wall_time_s = 0.0;
                    m.steps_accepted = 0;
                    m.steps_rejected = 0;
                    m.rhs_evaluations = 0;
                };
                free(&mut m);
                for b in &mut m.bearings {
                    free(&mut b.metrics);
                }
                m
            };
            assert_eq!(
                cost_free(bm),
                cost_free(fm),
                "{what}: not ended, yet changed"
            );
            assert_eq!(bounded.value, full.value, "{what}");
            continue;
        };
        ended += 1;
        assert!(stop.t_s < fm.duration_s, "{what}: {stop:?}");
        assert!(
            bounded.value.objective > bound,
            "{what}: {:?}",
            bounded.value
        );
        assert!(
            full.value.objective > bound,
            "{what}: whole {:?}",
            full.value
        );
        // The whole drop may be the accuracy guard's tighter re-run, which agrees with the
        // bundled tolerances' run to 0.2 % (docs/accuracy.md).
        assert!(
            bm.peak_contact_force_n <= fm.peak_contact_force_n * (1.0 + 2e-3),
            "{what}: {} N ended, {} N whole",
            bm.peak_contact_force_n,
            fm.peak_contact_force_n
        );
        if stop.figure != LossFigure::RaceForce {
            assert!(
                !full.value.feasible,
                "{what}: stopped by {stop:?}, feasible whole"
            );
            assert!(!bounded.value.feasible, "{what}");
        }
    }
    eprintln!("{ended} drops ended early, {whole} run whole");
    (ended, whole)
}

/// A 6 x 3 subgrid of the paper's grid: K_f every decade from 1e4 to 1e8 N/m but 1e7, with
/// 10^5.5 and 10^6.5 around the optimum; C_f 0, 1000 and 5000 N s/m.
#[test]
fn a_drop_ended_once_it_has_lost_keeps_every_verdict_of_the_whole_drop() {
    let stiffness = [4.0, 5.0, 5.5, 6.0, 6.5, 8.0].map(|e| 10f64.powf(e));
    let (ended, whole) =
        assert_bounded_drops_keep_their_verdicts(&stiffness, &[0.0, 1000.0, 5000.0]);
    // Measured: 27 ended early, 9 run whole.
    assert!(ended >= 10 && whole >= 4, "{ended} ended, {whole} whole");
}

/// The whole grid of `problems/paper-sweep.toml` (25 x 21 designs, 1050 drops), for
/// docs/robustness.md.
#[test]
#[ignore = "2100 drops: minutes on two cores"]
fn every_drop_of_the_paper_grid_ended_once_lost_keeps_its_verdict() {
    let stiffness: Vec<f64> = (0..25)
        .map(|i| 10f64.powf(4.0 + 4.0 * i as f64 / 24.0))
        .collect();
    let damping: Vec<f64> = (0..21).map(|i| 500.0 * i as f64).collect();
    assert_bounded_drops_keep_their_verdicts(&stiffness, &damping);
}

/// The robust study of [`study`] without tolerances, on 0.01 s drops and with no margin
/// asked: quick drops for the tests of the drop cache.
fn quick_study(dir: &Path) -> Study {
    let body = format!("{}[simulation]\nduration_s = 0.01\n{FEASIBLE}", design(""));
    study(dir, &body)
}

/// A design's speed curve passes through the design check's coarse samples: after the design's
/// robust evaluation only the curve's speeds between them are dropped, the coarse ones read
/// from the drop cache, and every coarse speed is on the curve to the bit. On 0.01 s drops,
/// to be quick.
#[test]
fn a_speed_curve_reads_the_robust_evaluations_coarse_drops_from_the_cache() {
    let dir = tempfile::tempdir().unwrap();
    let study = quick_study(dir.path());
    let design = knife_edge();
    study.evaluate(&design);
    let before = study.drops.simulated();
    let curve = rotordrop::study::speed_curve(&study, "design", &design).unwrap();
    let speed_key = "rotor.speed_rpm";
    let speed = study.ranges.iter().find(|a| a.key == speed_key).unwrap();
    let others: usize = study
        .ranges
        .iter()
        .filter(|a| a.key != speed_key)
        .map(|a| a.samples)
        .product();
    let coarse = speed.coarse();
    for v in &coarse {
        assert!(
            curve.speeds_rpm.iter().any(|s| s.to_bits() == v.to_bits()),
            "coarse speed {v} not on the curve {:?}",
            curve.speeds_rpm
        );
    }
    assert!(curve.speeds_rpm.len() >= rotordrop::study::DENSE_SPEEDS);
    assert!(curve.speeds_rpm.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(
        study.drops.simulated() - before,
        (curve.speeds_rpm.len() - coarse.len()) * others
    );
}

/// A drop that two threads ask for at the same moment (two stages side by side: the nominal
/// twin's optimisation and the scenario generation, or the report's analyses) is simulated
/// once, the other thread waiting for it, and every caller is given the same drop. On 0.01 s
/// drops, to be quick.
#[test]
fn a_drop_asked_for_by_threads_at_once_is_simulated_once() {
    use rayon::prelude::*;
    let dir = tempfile::tempdir().unwrap();
    let study = quick_study(dir.path());
    let design = knife_edge();
    let scenario = &study.scenarios[0];
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .unwrap();
    let peaks: Vec<u64> = pool.install(|| {
        (0..8)
            .into_par_iter()
            .map(|_| {
                let result = study.cached_run(&design, scenario);
                result.metrics.unwrap().peak_contact_force_n.to_bits()
            })
            .collect()
    });
    assert_eq!(study.drops.simulated(), 1, "one drop, asked for 8 times");
    assert!(peaks.iter().all(|p| *p == peaks[0]), "{peaks:?}");
}
