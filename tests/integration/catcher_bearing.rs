//! Catcher-bearing survival figures of whole drops: the energy account closes, the nodes
//! heat as the friction they take in says, the averaged spin-down follows the full one.

use crate::common;

use std::f64::consts::PI;
use std::path::Path;

use common::measure::{crossing, paper, CONSERVATIVE};
use rotordrop::measure::simulate;

/// The balance error of a drop over what it dissipated, with the energy account printed.
fn closure(overrides: &[&str]) -> f64 {
    let m = simulate(&paper(overrides), false)
        .expect("drop runs")
        .metrics;
    let e = m.energy;
    eprintln!("{overrides:?}: {e:?}, dissipated {} J", e.dissipated_j());
    assert!(e.dissipated_j() > 0.0);
    (e.balance_error_j / e.dissipated_j()).abs()
}

#[test]
fn the_energy_balance_closes_to_within_1e_5_of_what_is_dissipated() {
    // Measured (balance error over dissipated): bundled drop 2.0e-7 (5.4e-6 J of 26.5 J),
    // Hertz CB 3.4e-7, no buffer 7.3e-8, full-slip regularised friction 3.0e-8: Simpson's
    // rule's error. The paper-linearised ball set once left the Hertz ball potential's turn
    // with the cage out of its unstored power, and the drop without buffer, whose race rolls
    // loaded, missed its balance by 3.2e-5.
    for overrides in [
        &[][..],
        &["model.catcher_bearing=\"hertz\""][..],
        &["model.buffer=\"none\"", "simulation.duration_s=0.05"][..],
        &[
            "model.friction=\"regularised\"",
            "model.slip=\"full\"",
            "simulation.duration_s=0.02",
        ][..],
    ] {
        let error = closure(overrides);
        assert!(error < 1e-5, "{overrides:?}: {error:e}");
    }
}

#[test]
fn the_balance_closes_to_parts_per_million_where_unbalance_and_whirl_do_work() {
    // Two drops where the smaller terms of the account matter: a light rotor with a large
    // unbalance (its spin changes fast, so the unbalance's tangential part does work) and
    // full slip kinematics (friction works on the whirl motion across the contact).
    // Measured: 4.5e-7 and 2.9e-7 of what each dissipates; the unbalance's tangential term
    // or the contact tangent with a sign wrong leaves 1.3e-4 or 2.3e-4 in the first.
    for overrides in [
        &[
            "rotor.polar_inertia_kg_m2=2e-4",
            "rotor.eccentricity_m=50e-6",
            "simulation.duration_s=0.05",
        ][..],
        &[
            "model.friction=\"regularised\"",
            "model.slip=\"full\"",
            "simulation.duration_s=0.02",
        ][..],
    ] {
        let error = closure(overrides);
        assert!(error < 3e-6, "{overrides:?}: {error:e}");
    }
}

#[test]
fn with_the_conservative_options_nothing_is_dissipated_and_the_balance_is_the_drift() {
    let mut overrides = CONSERVATIVE.to_vec();
    overrides.push("simulation.duration_s=0.03");
    let m = simulate(&paper(&overrides), false)
        .expect("drop runs")
        .metrics;
    let e = m.energy;
    eprintln!("{e:?}");
    // Every term's power is exactly zero along the run (no friction and no drag leave the
    // race at rest, so the cage never turns the loaded balls): the account adds nothing.
    for term in [
        e.friction_j,
        e.contact_damping_j,
        e.buffer_damping_j,
        e.drag_j,
        e.support_damping_j,
        e.unbalance_work_j,
        e.ball_set_work_j,
    ] {
        assert_eq!(term, 0.0, "{e:?}");
    }
    assert_eq!(e.balance_error_j, e.initial_j - e.final_j);
    // What is left is the integration's drift of the mechanical energy: measured 6.9e-8 J of
    // the 10966 J (nearly all spin) the drop holds.
    assert!(e.balance_error_j.abs() < 1e-6, "{e:?}");
}

#[test]
fn a_short_drop_heats_the_nodes_by_their_share_of_the_heat_over_their_capacity() {
    let problem = paper(&[]);
    let m = simulate(&problem, false).expect("drop runs").metrics;
    let (e, th) = (m.energy, &problem.thermal);
    let share = th.sleeve_heat_share;
    let race_adiabatic = ((1.0 - share) * e.friction_j + e.drag_j) / th.race_heat_capacity_j_per_k;
    let sleeve_adiabatic = share * e.friction_j / th.sleeve_heat_capacity_j_per_k;
    eprintln!(
        "race {} K (adiabatic {race_adiabatic} K), sleeve {} K (adiabatic {sleeve_adiabatic} K)",
        m.max_race_temperature_rise_k, m.max_sleeve_temperature_rise_k
    );
    // A 0.1 s drop against time constants C / G of 18.4 s and 460 s: the conduction can take
    // at most 0.1 / 18.4 = 0.54 % and 0.02 % of the heat away.
    for (rise, adiabatic, tau) in [
        (m.max_race_temperature_rise_k, race_adiabatic, 18.4),
        (m.max_sleeve_temperature_rise_k, sleeve_adiabatic, 460.0),
    ] {
        assert!(rise <= adiabatic * (1.0 + 1e-12), "{rise} vs {adiabatic}");
        assert!(
            rise >= adiabatic * (1.0 - 0.1 / tau),
            "{rise} vs {adiabatic}"
        );
    }
    // Measured: race 0.720 K, sleeve 0.057 K. The races, with a twelfth of the sleeve's heat
    // capacity for the same heat, warm faster: their bores grow away from the sleeve faster
    // than it grows, so c never closes; the inner raceway's growth takes the internal
    // clearance, alpha (d_m - D_b) / 2 per kelvin.
    assert_eq!(m.min_race_clearance_m, problem.sleeve.race_clearance_m);
    let cb = &problem.catcher_bearing;
    let raceway = (cb.pitch_diameter_m - cb.ball_diameter_m) / 2.0;
    let expected =
        cb.radial_clearance_m - th.expansion_per_k * raceway * m.max_race_temperature_rise_k;
    assert!(
        (m.min_internal_clearance_m - expected).abs() < 1e-18,
        "{m:?}"
    );
}

#[test]
fn a_bad_thermal_value_is_named_with_its_range() {
    let out = common::rotordrop_in(
        Path::new(env!("CARGO_MANIFEST_DIR")),
        &[
            "simulate",
            "problems/paper.toml",
            "--set",
            "thermal.sleeve_heat_share=1.5",
        ],
    );
    common::assert_input_failure(
        &out,
        "sleeve_heat_share=1.5",
        &["thermal.sleeve_heat_share", "1.5", "[0, 1]"],
    );
}

#[test]
fn a_bad_load_rating_or_a_drops_constraint_without_one_is_refused() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = common::rotordrop_in(
        root,
        &[
            "simulate",
            "problems/paper.toml",
            "--set",
            "catcher_bearing.dynamic_load_rating_n=-7020",
        ],
    );
    common::assert_input_failure(
        &out,
        "dynamic_load_rating_n=-7020",
        &["catcher_bearing.dynamic_load_rating_n", "-7020", "N"],
    );
    let dir = tempfile::tempdir().expect("temporary directory");
    let unrated = dir.path().join("unrated.toml");
    let text: String = std::fs::read_to_string(root.join("problems/paper.toml"))
        .expect("bundled problem reads")
        .lines()
        .filter(|l| !l.starts_with("dynamic_load_rating_n"))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&unrated, text).expect("problem writes");
    let unrated = unrated.to_str().expect("a UTF-8 path");
    for (set, expected) in [
        (
            "objective.drops_survived=\"hard\"",
            &[
                "objective.drops_survived",
                "catcher_bearing.dynamic_load_rating_n",
            ][..],
        ),
        (
            "objective.required_drops=0.5",
            &["objective.required_drops", "0.5", ">= 1"][..],
        ),
    ] {
        let out = common::rotordrop_in(root, &["optimize", unrated, "--set", set]);
        common::assert_input_failure(&out, set, expected);
    }
}

#[test]
fn the_averaged_spin_down_matches_the_full_dynamics_of_a_shortened_one() {
    let rest_rpm = 19000.0;
    let rest = format!("simulation.rest_speed_rpm={rest_rpm}");
    let averaged = simulate(
        &paper(&[
            "simulation.until=\"rest\"",
            &rest,
            "simulation.accuracy_guard=\"off\"",
        ]),
        false,
    )
    .expect("spin-down runs");
    let a = &averaged.metrics;
    let spin = averaged.spin_down.as_ref().expect("a spin-down");
    // The full dynamics all the way: where the speed crosses, then a run to exactly there.
    let long = paper(&[
        "simulation.duration_s=8",
        "simulation.output_interval_s=1e-3",
        "simulation.accuracy_guard=\"off\"",
    ]);
    let long_drop = simulate(&long, true).expect("long drop runs");
    let trace = long_drop.trace();
    let t_full = crossing(trace, rest_rpm * std::f64::consts::PI / 30.0);
    let to_rest = format!("simulation.duration_s={t_full}");
    let full = simulate(
        &paper(&[&to_rest, "simulation.accuracy_guard=\"off\""]),
        false,
    )
    .expect("drop to rest speed runs")
    .metrics;
    eprintln!(
        "averaged: {:?} s ({} s averaged), {} J, race {} K, sleeve {} K, whirl {:?}, {} steps, \
         {:.3} s wall",
        a.spin_down_time_s,
        spin.averaged_time_s,
        a.energy.dissipated_j(),
        a.max_race_temperature_rise_k,
        a.max_sleeve_temperature_rise_k,
        a.whirl_onset_s,
        a.steps_accepted,
        a.wall_time_s
    );
    eprintln!(
        "revolutions {} / {}, fatigue damage {:?} / {:?} (averaged / full)",
        a.race_revolutions, full.race_revolutions, a.fatigue_damage, full.fatigue_damage
    );
    eprintln!(
        "full: {t_full} s, {} J, race {} K, sleeve {} K, whirl {:?}, {} steps, {:.3} s wall",
        full.energy.dissipated_j(),
        full.max_race_temperature_rise_k,
        full.max_sleeve_temperature_rise_k,
        full.whirl_onset_s,
        full.steps_accepted,
        full.wall_time_s
    );
    // Measured: 4.476 s against 4.472 s (0.08 %), 875.9 J against 877.6 J (0.19 %), race
    // 34.67 K against 34.60 K (0.20 %), sleeve 0.710 K against 0.716 K (0.84 %), no whirl
    // in either; 3.15 s of the 4.38 s after the drop averaged, 28 % of the steps. Race
    // revolutions 1043.8 against 1037.9 (0.57 %), fatigue damage 9.78e-10 against 9.65e-10
    // (1.3 %).
    let t_avg = a.spin_down_time_s.expect("a spin-down time");
    for (what, x, y) in [
        ("spin-down time", t_avg, t_full),
        (
            "dissipated",
            a.energy.dissipated_j(),
            full.energy.dissipated_j(),
        ),
        (
            "race temperature",
            a.max_race_temperature_rise_k,
            full.max_race_temperature_rise_k,
        ),
        (
            "sleeve temperature",
            a.max_sleeve_temperature_rise_k,
            full.max_sleeve_temperature_rise_k,
        ),
        (
            "race revolutions",
            a.race_revolutions,
            full.race_revolutions,
        ),
        (
            "fatigue damage",
            a.fatigue_damage.expect("a rating"),
            full.fatigue_damage.expect("a rating"),
        ),
    ] {
        assert!((x / y - 1.0).abs() < 0.02, "{what}: {x} averaged, {y} full");
    }
    assert_eq!(a.whirl_onset_s.is_some(), full.whirl_onset_s.is_some());
    assert!(spin.averaged_time_s > 0.0, "{spin:?}");
    let e = &a.energy;
    assert!((e.balance_error_j / e.dissipated_j()).abs() < 1e-3, "{e:?}");
}

#[test]
fn a_brake_alone_stops_the_rotor_in_its_inertia_times_speed_over_torque() {
    // No friction, no drag, no unbalance: only the brake's constant torque T turns the rotor
    // down, so it falls from w0 to w1 in J_p (w0 - w1) / T and the brake takes
    // J_p (w0^2 - w1^2) / 2, across the drop, the full-dynamics checks and the averaged
    // intervals alike.
    let (torque, rpm0, rpm1) = (0.5, 20000.0, 10000.0);
    let brake = format!("rotor.brake_torque_n_m={torque}");
    let rest = format!("simulation.rest_speed_rpm={rpm1}");
    let p = paper(&[
        &brake,
        &rest,
        "simulation.until=\"rest\"",
        "simulation.accuracy_guard=\"off\"",
        "contact.friction_dynamic=0",
        "contact.friction_static=0",
        "catcher_bearing.palmgren_f_l=0",
        "catcher_bearing.palmgren_f_0=0",
        "rotor.eccentricity_m=0",
    ]);
    let drop = simulate(&p, false).expect("spin-down runs");
    let m = &drop.metrics;
    let (w0, w1) = (rpm0 * PI / 30.0, rpm1 * PI / 30.0);
    let j = p.rotor.polar_inertia_kg_m2;
    let t = m.spin_down_time_s.expect("a spin-down time");
    let spin = drop.spin_down.as_ref().expect("a spin-down");
    eprintln!(
        "{t} s ({} s averaged), brake {} J, {:?}",
        spin.averaged_time_s, m.energy.brake_j, m.energy
    );
    assert!(spin.averaged_time_s > 0.5 * t, "{spin:?}");
    let closed = j * (w0 - w1) / torque;
    // The run stops at the first check or interval end at or below the rest speed.
    assert!(
        t >= closed * (1.0 - 1e-6) && t < closed * 1.01,
        "{t} s against {closed} s"
    );
    let w_end = m.final_rotor_speed_rad_per_s;
    assert!(
        (w0 - w_end - torque * t / j).abs() < 1e-6 * w0,
        "{w_end} rad/s at {t} s"
    );
    let work = 0.5 * j * (w0 * w0 - w_end * w_end);
    assert!(
        (m.energy.brake_j / work - 1.0).abs() < 1e-6,
        "{:?}",
        m.energy
    );
    assert!(m.energy.friction_j.abs() < 1e-9 * work, "{:?}", m.energy);
}

#[test]
fn a_spin_down_replayed_at_another_conductance_or_brake_matches_its_run() {
    // The race node feeds nothing back into the motion, so a run's heat replayed at 4 W/K
    // is that run at 4 W/K (measured: 25.71970 K against 25.71972 K). A brake shortens each
    // stretch at the same heat power; while the race still slides up to speed the braked
    // rotor slips less, so the replay overestimates the heat (measured on this 4 s
    // spin-down: 13.8 K against 10.4 K at 0.2 N m): an estimate from above.
    let run = |extra: &[&str]| {
        let mut overrides = vec![
            "simulation.until=\"rest\"",
            "simulation.rest_speed_rpm=19000",
            "simulation.accuracy_guard=\"off\"",
        ];
        overrides.extend(extra);
        let p = paper(&overrides);
        let drop = simulate(&p, false).expect("spin-down runs");
        (p, drop.metrics, drop.spin_down.expect("a spin-down"))
    };
    let (p, m, spin) = run(&[]);
    let replay = |g: f64, brake: f64| {
        rotordrop::study::replay_plane(&p, &p, &m, &spin, 0, g, brake).expect("one plane")
    };
    // Replaying the run itself gives it back.
    let same = replay(1.0, 0.0);
    assert!(
        (same.max_race_temperature_rise_k / m.max_race_temperature_rise_k - 1.0).abs() < 1e-9,
        "{} K against {} K",
        same.max_race_temperature_rise_k,
        m.max_race_temperature_rise_k
    );
    for (extra, g, brake, within) in [
        (
            "thermal.race_conductance_w_per_k=4",
            4.0,
            0.0,
            0.999..=1.001,
        ),
        ("rotor.brake_torque_n_m=0.2", 1.0, 0.2, 1.0..=1.5),
    ] {
        let (_, run_m, _) = run(&[extra]);
        let replayed = replay(g, brake);
        eprintln!(
            "{extra}: race {} K replayed, {} K run; internal clearance {} um, {} um",
            replayed.max_race_temperature_rise_k,
            run_m.max_race_temperature_rise_k,
            replayed.min_internal_clearance_m * 1e6,
            run_m.min_internal_clearance_m * 1e6
        );
        let (a, b) = (
            replayed.max_race_temperature_rise_k,
            run_m.max_race_temperature_rise_k,
        );
        assert!(within.contains(&(a / b)), "{extra}: {a} K against {b} K");
    }
}

#[test]
fn rolling_under_a_steady_load_uses_the_life_iso_281_gives_that_load() {
    // No unbalance and no internal clearance: once the race rolls, each bearing carries the
    // weight of rotor and sleeve, (m_r + m_s) g / n_cb, and the most loaded ball its share.
    // ISO 281: L10 = (C / P)^3 million revolutions, so each revolution uses (P / C)^3 / 1e6.
    let overrides = [
        "rotor.eccentricity_m=0",
        "catcher_bearing.radial_clearance_m=0",
        "model.catcher_bearing=\"hertz\"",
        "simulation.accuracy_guard=\"off\"",
    ];
    let run = |duration: f64| {
        let d = format!("simulation.duration_s={duration}");
        let mut all = overrides.to_vec();
        all.push(&d);
        simulate(&paper(&all), false).expect("drop runs").metrics
    };
    let (early, late) = (run(1.0), run(1.5));
    let problem = paper(&overrides);
    let cb = &problem.catcher_bearing;
    let load = (problem.rotor.mass_kg + problem.sleeve.mass_kg) * problem.model.gravity_m_per_s2
        / f64::from(cb.count);
    let rating = cb
        .dynamic_load_rating_n
        .expect("the bundled problem rates its bearing");
    let per_revolution = (load / rating).powi(3) / 1e6;
    let revolutions = late.race_revolutions - early.race_revolutions;
    let damage = late.fatigue_damage.expect("a rating") - early.fatigue_damage.expect("a rating");
    eprintln!(
        "{revolutions} revolutions from 1 s to 1.5 s, {damage:e} damage, ISO 281 {:e}",
        revolutions * per_revolution
    );
    assert!(
        revolutions > 10.0,
        "the race rolls: {revolutions} revolutions"
    );
    let error = (damage / (revolutions * per_revolution) - 1.0).abs();
    // Measured: 1.9e-3 (the rated load's cube mean samples 16 cage positions).
    assert!(error < 5e-3, "{error:e}");
    let drops = late.drops_to_failure.expect("a rating");
    assert!((drops * late.fatigue_damage.expect("a rating") - 1.0).abs() < 1e-12);
}

#[test]
fn a_spin_down_constraint_runs_to_rest_and_scores_the_spin_down_s_clearance() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // Over the drop window alone a clearance after the spin-down's growth is not known.
    for constraint in ["internal_clearance", "race_clearance"] {
        let set = format!("objective.{constraint}=\"hard\"");
        let out = common::rotordrop_in(root, &["optimize", "problems/paper.toml", "--set", &set]);
        common::assert_input_failure(
            &out,
            &set,
            &[
                &format!("objective.{constraint}"),
                "simulation.until",
                "rest",
            ],
        );
    }
    // A short spin-down (30000 to 19000 rpm) judged by both constraints.
    let mut doc = rotordrop::problem::ProblemDoc::load(&root.join("problems/paper.toml"))
        .expect("bundled problem reads");
    for set in [
        "simulation.until=\"rest\"",
        "simulation.rest_speed_rpm=19000",
        "objective.internal_clearance=\"soft\"",
        "objective.race_clearance=\"hard\"",
    ] {
        doc.set_assignment(set).expect("override applies");
    }
    let spec = rotordrop::objective::ObjectiveSpec::from_doc(&doc).expect("objective reads");
    let p = doc.resolve().expect("problem resolves");
    let m = simulate(&p, false).expect("spin-down runs").metrics;
    assert!(m.spin_down_time_s.is_some_and(|t| t > 0.0), "{m:?}");
    let v = spec.evaluate(&p, &m);
    let internal = m.min_internal_clearance_m / 2.5e-6;
    let race = m.min_race_clearance_m / 0.125e-3;
    eprintln!("internal clearance margin {internal}, sleeve - race {race}: {v:?}");
    assert_eq!(v.constraints["internal_clearance"], internal);
    assert_eq!(v.constraints["race_clearance"], race);
    // The sleeve - race clearance holds; the bearing's internal clearance closes, a soft
    // violation by how far it falls short of the required margin.
    assert!(
        race > spec.required_margin && internal < 0.0,
        "{internal}, {race}"
    );
    assert!(v.feasible);
    let violation = spec.required_margin - internal;
    assert!((v.components["internal_clearance"] - violation).abs() < 1e-12);
}
