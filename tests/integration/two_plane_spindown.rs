//! The spin-down to rest of a two-plane rotor (`simulation.until = "rest"`), against what is
//! known without the two-plane code: the symmetric rotor of `problems/two-plane-paper.toml`
//! spins down as the planar paper machine, each bearing with the planar race's heat (each
//! plane's race node has half the planar heat capacity); the energy account of the overhung
//! machine `problems/two-plane.toml` closes over its whole spin-down; and its averaged
//! spin-down follows the full dynamics of a shortened one.

use crate::common;

use common::measure::{crossing, problem, rel};
use rotordrop::measure::{simulate, DropResult};
use rotordrop::metrics::Metrics;

/// The run of `name` with `overrides`, the accuracy guard off so that one integration is
/// compared with another.
fn run(name: &str, overrides: &[&str]) -> DropResult {
    let mut all = vec!["simulation.accuracy_guard=\"off\""];
    all.extend_from_slice(overrides);
    simulate(&problem(name, &all), false).expect("run succeeds")
}

/// Each bearing plane's metrics of a two-plane run.
fn planes(m: &Metrics) -> [&Metrics; 2] {
    assert_eq!(m.bearings.len(), 2, "two bearings");
    [&m.bearings[0].metrics, &m.bearings[1].metrics]
}

/// The energy balance error over what was dissipated.
fn balance(m: &Metrics) -> f64 {
    let e = &m.energy;
    assert!(e.dissipated_j() > 0.0, "{e:?}");
    (e.balance_error_j / e.dissipated_j()).abs()
}

#[test]
fn the_symmetric_rotor_spins_down_as_the_planar_paper_machine() {
    let to_rest = [
        "simulation.until=\"rest\"",
        "simulation.rest_speed_rpm=19000",
    ];
    let planar = run("paper.toml", &to_rest);
    let two = run("two-plane-paper.toml", &to_rest);
    let p = &planar.metrics;
    let t = &two.metrics;
    let spin = two.spin_down.as_ref().expect("a spin-down");
    assert!(
        spin.averaged_time_s > 0.0,
        "the averaged model ran: {spin:?}"
    );
    assert!(spin.curve.iter().all(|point| point.races.len() == 2));
    let time = |m: &Metrics| m.spin_down_time_s.expect("a spin-down time");
    let mut worst: f64 = 0.0;
    let mut compare = |what: &str, two: f64, planar: f64| {
        let d = rel(two, planar);
        eprintln!("{what}: {two} two-plane, {planar} planar, {d:.2e} apart");
        worst = worst.max(d);
    };
    compare("spin-down time", time(t), time(p));
    compare(
        "dissipated",
        t.energy.dissipated_j(),
        p.energy.dissipated_j(),
    );
    for (k, b) in planes(t).into_iter().enumerate() {
        assert_eq!(b.spin_down_time_s, t.spin_down_time_s);
        compare(
            &format!("plane {k} race rise"),
            b.max_race_temperature_rise_k,
            p.max_race_temperature_rise_k,
        );
        compare(
            &format!("plane {k} sleeve rise"),
            b.max_sleeve_temperature_rise_k,
            p.max_sleeve_temperature_rise_k,
        );
        compare(
            &format!("plane {k} race revolutions"),
            b.race_revolutions,
            p.race_revolutions,
        );
        compare(
            &format!("plane {k} final race speed"),
            b.final_race_speed_rad_per_s,
            p.final_race_speed_rad_per_s,
        );
        // Measured 1.0e-5 from the planar damage; the 0.1 s drop alone already differs by
        // 3.0e-5 there (its race revolutions by 6e-7), so it is the drop's damage sum, not the
        // spin-down, that sets this figure apart from the others.
        let damage = |m: &Metrics| m.fatigue_damage.expect("a rating");
        let d = rel(damage(b), damage(p));
        eprintln!("plane {k} fatigue damage: {d:.2e} apart");
        assert!(d < 5e-5, "plane {k} fatigue damage {d:e} from the planar");
    }
    // Measured: 4.4757806 s against 4.4757786 s (4.4e-7), race rise 34.671022 K against
    // 34.671025 K (9.1e-8); at most 5.6e-7 apart in any of these (race revolutions): the two
    // planes integrate the planar equations twice over, with the steps the 30-entry state's
    // error norm picks, so they agree to the integration's relative tolerance, 1e-6, and no
    // closer (the last bits of a cube root moved this figure from 9e-8 to 5.6e-7).
    assert!(worst < 1e-6, "{worst:e}");
    assert_eq!(t.whirl_onset_s.is_some(), p.whirl_onset_s.is_some());
    assert!(balance(t) < 1e-6, "{:?}", t.energy);
}

#[test]
fn the_overhung_rotor_spin_down_balances_its_energy_and_heats_each_race_by_its_own() {
    let two = run(
        "two-plane.toml",
        &[
            "simulation.until=\"rest\"",
            "simulation.rest_speed_rpm=2000",
        ],
    );
    let m = &two.metrics;
    let spin = two.spin_down.as_ref().expect("a spin-down");
    let e = &m.energy;
    eprintln!(
        "{:?} s ({} s averaged), {e:?}, balance {:.2e} of dissipated",
        m.spin_down_time_s,
        spin.averaged_time_s,
        balance(m)
    );
    // Measured: 2.2e-9 of the 1.0e5 J dissipated to rest (the drop's integration error; the
    // averaged intervals take exactly the spin energy they dissipate).
    assert!(balance(m) < 1e-6, "{e:?}");
    // The rotor ends at the rest speed, having lost its spin energy to the two bearings.
    let rest = 2000.0 * std::f64::consts::PI / 30.0;
    assert!((m.final_rotor_speed_rad_per_s.abs() - rest).abs() < 1e-6 * rest);
    let [a, b] = planes(m);
    for b in [a, b] {
        assert_eq!(b.spin_down_time_s, m.spin_down_time_s);
        assert_eq!(b.energy, m.energy);
    }
    // Each bearing heats by its own friction and drag; the top level is the worse of them.
    assert_ne!(a.max_race_temperature_rise_k, b.max_race_temperature_rise_k);
    assert_eq!(
        m.max_race_temperature_rise_k,
        a.max_race_temperature_rise_k
            .max(b.max_race_temperature_rise_k)
    );
    assert_eq!(
        m.race_revolutions,
        a.race_revolutions.max(b.race_revolutions)
    );
    let last = spin.curve.last().expect("a curve");
    for (k, plane) in [a, b].into_iter().enumerate() {
        assert!(
            last.races[k].race_rise_k <= plane.max_race_temperature_rise_k,
            "the curve carries plane {k}'s race"
        );
        assert_eq!(
            last.races[k].race_rad_per_s,
            plane.final_race_speed_rad_per_s
        );
    }
}

#[test]
fn the_averaged_two_plane_spin_down_matches_the_full_dynamics_of_a_shortened_one() {
    let rest_rpm = 19000.0;
    let rest = format!("simulation.rest_speed_rpm={rest_rpm}");
    let averaged = run("two-plane.toml", &["simulation.until=\"rest\"", &rest]);
    let a = &averaged.metrics;
    let spin = averaged.spin_down.as_ref().expect("a spin-down");
    // The full dynamics all the way: where the speed crosses, then a run to exactly there.
    let long = simulate(
        &problem(
            "two-plane.toml",
            &[
                "simulation.duration_s=6",
                "simulation.output_interval_s=1e-3",
                "simulation.accuracy_guard=\"off\"",
            ],
        ),
        true,
    )
    .expect("long drop runs");
    let t_full = crossing(&long.traces[0], rest_rpm * std::f64::consts::PI / 30.0);
    let full = run(
        "two-plane.toml",
        &[&format!("simulation.duration_s={t_full}")],
    )
    .metrics;
    let t_avg = a.spin_down_time_s.expect("a spin-down time");
    let mut checks = vec![
        ("spin-down time".to_string(), t_avg, t_full),
        (
            "dissipated".to_string(),
            a.energy.dissipated_j(),
            full.energy.dissipated_j(),
        ),
    ];
    for (k, (x, y)) in planes(a).into_iter().zip(planes(&full)).enumerate() {
        checks.extend([
            (
                format!("plane {k} race rise"),
                x.max_race_temperature_rise_k,
                y.max_race_temperature_rise_k,
            ),
            (
                format!("plane {k} sleeve rise"),
                x.max_sleeve_temperature_rise_k,
                y.max_sleeve_temperature_rise_k,
            ),
            (
                format!("plane {k} race revolutions"),
                x.race_revolutions,
                y.race_revolutions,
            ),
            (
                format!("plane {k} fatigue damage"),
                x.fatigue_damage.expect("a rating"),
                y.fatigue_damage.expect("a rating"),
            ),
        ]);
    }
    eprintln!(
        "{} s of {t_avg} s averaged, {} steps against {}",
        spin.averaged_time_s, a.steps_accepted, full.steps_accepted
    );
    for (what, x, y) in &checks {
        eprintln!("{what}: {x} averaged, {y} full, {:.2e} apart", rel(*x, *y));
    }
    // Measured: 4.4214 s against 4.4261 s (0.11 %), dissipated 0.04 %, race rises 0.42 %
    // (A) and 0.26 % (B), sleeve rises 0.53 % and 2e-10, race revolutions 4e-5 and 0.10 %,
    // fatigue damage 0.21 % and 1.1 %; 3.78 s of the 4.42 s averaged, 14 % of the steps. The
    // 2 % is the averaged model's contract (docs/model.md, "Spin-down").
    for (what, x, y) in &checks {
        assert!(rel(*x, *y) < 0.02, "{what}: {x} averaged, {y} full");
    }
    assert!(spin.averaged_time_s > 0.0, "{spin:?}");
    assert_eq!(a.whirl_onset_s.is_some(), full.whirl_onset_s.is_some());
    assert!(balance(a) < 1e-3, "{:?}", a.energy);
}
