//! The flexible rotor read from problem files and from ROSS's saved rotors: its natural
//! frequencies against ROSS's own `run_modal`, the inline and the ROSS-file rotor alike, and
//! the refusals of what it does not model.

use std::path::Path;

use nalgebra::Complex;

use crate::common::flexible_drop::{
    cutoff_convergence, data, energy_account, modes_at, resolved, ross_comparison, ross_whirl,
    stiff_shaft_limit, RossRotor, ROSS_COMPRESSOR, ROSS_ISOTROPIC, ROSS_OWN_AMBS, ROSS_SEALS,
    ROSS_SEALS_FIXED, ROSS_UNEQUAL, STIFF_SPEEDS_RPM,
};
use rotordrop::metrics::WhirlClass;
use rotordrop::model::flexible::{
    damped_modes, problem_modes, rotor_system, LevitatedFlexible, Mode, Whirl,
};
use rotordrop::model::idx;
use rotordrop::problem::ProblemDoc;
use rotordrop::Error;

#[test]
fn ross_rotor_example_on_unequal_bearings_has_ross_frequencies_and_whirls() {
    for at in ross_comparison(&ROSS_UNEQUAL) {
        let (speed, ours, ross) = (at.speed, &at.ours, &at.ross);
        assert!(
            at.error < 1e-4,
            "{speed} rad/s: {:.2e}\n{ours:#?}\n{ross:?}",
            at.error
        );
        for ((wn, _, whirl), mode) in ross.iter().zip(ours) {
            // Undamped bearings: no damping at all, the solver's rounding (1e-16 either side)
            // not passed on as a negative, unstable-looking, ratio.
            assert_eq!(mode.damping_ratio, 0.0, "{speed} rad/s, {wn} Hz: {mode:?}");
            if speed == 0.0 {
                // Undamped on kxx != kyy at rest, every mode moves in X or in Y alone: a line
                // has no whirl sense, and ROSS's label of it is its rounding's.
                assert_eq!(mode.whirl, Whirl::Linear, "{wn} Hz");
            } else if whirl == "Mixed" {
                // ROSS's `Mixed` here comes from the midspan node of the antisymmetric modes,
                // which does not move (1e-15 of the ends): its orbit is rounding. Every
                // node that moves turns one way.
                assert_ne!(mode.whirl, Whirl::Mixed, "{speed} rad/s, {wn} Hz: {mode:?}");
            } else {
                assert_eq!(
                    mode.whirl,
                    ross_whirl(whirl),
                    "{speed} rad/s, {wn} Hz: {mode:?}"
                );
            }
        }
    }
}

#[test]
fn ross_rotor_example_on_isotropic_damped_bearings_has_ross_frequencies_and_whirls() {
    isotropic_like_ross(&ROSS_ISOTROPIC);
}

#[test]
fn amb_listed_in_the_problem_replace_the_bearings_of_a_ross_file() {
    // rotor_example.toml's own bearings are unequal and undamped; the problem lists ROSS's
    // isotropic damped ones instead, and the modes are those ROSS computed on them.
    isotropic_like_ross(&ROSS_OWN_AMBS);
}

/// `rotor`'s modes against ROSS's `rotor_example()` on isotropic damped bearings.
fn isotropic_like_ross(rotor: &RossRotor) {
    for at in ross_comparison(rotor) {
        let (speed, ours, ross) = (at.speed, &at.ours, &at.ross);
        assert!(
            at.error < 1e-4,
            "{speed} rad/s: {:.2e}\n{ours:#?}\n{ross:?}",
            at.error
        );
        for (pair, (ross_pair, _)) in ours.chunks(2).zip(ross.chunks(2).zip(0..)) {
            if speed == 0.0 {
                // At rest each frequency is a forward and a backward circle at once; ROSS
                // labels whichever combination its solver returned.
                let mut whirls = [pair[0].whirl, pair[1].whirl];
                whirls.sort_by_key(|w| w.name());
                assert_eq!(whirls, [Whirl::Backward, Whirl::Forward], "{pair:?}");
                continue;
            }
            for ((wn, _, whirl), mode) in ross_pair.iter().zip(pair) {
                // An isotropic rotor's modes are circles at every node; ROSS calls some
                // `Mixed` from nodes that do not move, whose orbits are rounding.
                assert_ne!(mode.whirl, Whirl::Mixed, "{speed} rad/s, {wn} Hz: {mode:?}");
                if whirl != "Mixed" {
                    assert_eq!(
                        mode.whirl,
                        ross_whirl(whirl),
                        "{speed} rad/s, {wn} Hz: {mode:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn the_same_rotor_written_inline_has_the_modes_of_its_ross_file() {
    let inline = "flexible-inline.problem.toml";
    for speed in [0.0, 1000.0] {
        let ours = modes_at(inline, speed, &[]).unwrap();
        let ross = modes_at("rotor-example.problem.toml", speed, &[]).unwrap();
        assert_eq!(ours.len(), ross.len());
        for (p, q) in ours.iter().zip(&ross) {
            assert!(
                (p.frequency_hz - q.frequency_hz).abs() < 1e-9 * q.frequency_hz,
                "{p:?} {q:?}"
            );
            assert_eq!(p.whirl, q.whirl);
        }
    }
}

fn invalid(result: rotordrop::Result<Vec<Mode>>) -> (String, String, String, String) {
    match result {
        Err(Error::Invalid {
            origin,
            key,
            value,
            allowed,
        }) => (origin, key, value, allowed),
        other => panic!("expected an invalid-input error, got {other:?}"),
    }
}

/// The modes of `rotor` against ROSS's, in order, within `tolerance`, whirl for whirl.
fn like_ross(rotor: &RossRotor, tolerance: f64) {
    for at in ross_comparison(rotor) {
        let (speed, ours, ross) = (at.speed, &at.ours, &at.ross);
        eprintln!(
            "{speed} rad/s: {} modes to {:.1} Hz, largest error {:.1e}",
            at.compared(),
            ross[at.compared() - 1].1,
            at.error
        );
        assert!(at.compared() >= 16, "{speed} rad/s: {}", at.compared());
        assert!(
            at.error < tolerance,
            "{speed} rad/s: {:.2e}\n{ours:#?}\n{ross:?}",
            at.error
        );
        assert_eq!(at.same_whirl(), at.compared(), "{speed} rad/s");
    }
}

#[test]
fn a_ross_rotor_sags_on_the_bearing_stiffness_ross_gives_its_vertical() {
    // ROSS's gravity acts along its -y, rotordrop's along X: rotor_example() on its bearings
    // (ROSS's k_xx 1e6, k_yy 8e5 N/m) sags by each bearing's load (ROSS's `run_static`:
    // 432.3774 N) over k_yy, with the shaft's bending on top (`run_static`'s deformation:
    // 0.74597 mm midway), at ROSS's g = 9.8065 m/s^2 scaled to the problem's. None of it
    // goes sideways.
    let problem = resolved("rotor-example.problem.toml", &[]);
    let rotor = &problem.flexible.as_ref().unwrap().rotor;
    let g = problem.model.gravity_m_per_s2;
    let sag = LevitatedFlexible::new(rotor, &[], g, 0.0)
        .steady_state()
        .unwrap()
        .sag;
    let scale = g / 9.8065;
    let at_bearing = 432.377_430_544_314_4 * scale / 8e5;
    let midway = at_bearing + 7.459_727_467_682_585e-4 * scale;
    for (node, expected) in [(0, at_bearing), (3, midway), (6, at_bearing)] {
        let x = sag[4 * node];
        assert!(
            (x - expected).abs() < 1e-6 * expected,
            "node {node}: {x} m against {expected} m"
        );
        assert!(
            sag[4 * node + 1].abs() < 1e-12 * expected,
            "node {node}: {}",
            sag[4 * node + 1]
        );
    }
}

#[test]
fn seals_fixed_at_one_speed_give_ross_modes() {
    // The compressor's twelve seals, cross-coupled (k_xy = -k_yx up to 1.2e6 N/m) and one of
    // them 1.5e8 N/m stiff, with its hubs laid over the shaft as elements sharing a number:
    // the seventeen lateral modes ROSS gives (to 2330 Hz) agree to the eigensolvers' rounding.
    like_ross(&ROSS_SEALS_FIXED, 1e-8);
}

#[test]
fn seals_given_at_speeds_give_ross_modes_within_its_smoothing() {
    // ROSS fits each coefficient with FITPACK's smoothing spline (`UnivariateSpline`, residual
    // budget one unit per point), rotordrop interpolates the values given; at 500 and 1000
    // rad/s they part by about 1 N/m and 1 N s/m, and the modes by at most 3.7e-5.
    like_ross(&ROSS_SEALS, 5e-5);
}

#[test]
fn seals_given_at_speeds_are_the_not_a_knot_spline_through_their_values() {
    // The same seals, once as their tables and once fixed at the values scipy's not-a-knot
    // spline gives at 1000 rad/s (compressor_seals_fixed.toml, written by ROSS): at 1000 rad/s
    // the two rotors are one to rounding; any other interpolation between the table's points
    // (a line, ROSS's smoothing) moves the coefficients by a unit or more, and the modes with
    // them.
    let tables = modes_at(ROSS_SEALS.problem, 1000.0, &[]).unwrap();
    let fixed = modes_at(ROSS_SEALS_FIXED.problem, 1000.0, &[]).unwrap();
    assert_eq!(tables.len(), fixed.len());
    for (p, q) in tables.iter().zip(&fixed) {
        let error =
            (p.natural_frequency_hz - q.natural_frequency_hz).abs() / q.natural_frequency_hz;
        assert!(error < 1e-10, "{p:?} {q:?} ({error:.1e})");
        assert!(
            (p.damping_ratio - q.damping_ratio).abs() < 1e-10,
            "{p:?} {q:?}"
        );
    }
}

#[test]
fn ross_bearings_cross_coupled_and_given_at_speeds_give_ross_modes() {
    // compressor_example() on its own bearings (k_xx 1.1e8 to 2.2e8 N/m over 419-1152 rad/s,
    // k_xy and k_yx of their own), read as the AMBs, with its seals: at 1000 rad/s, inside
    // every table.
    like_ross(&ROSS_COMPRESSOR, 5e-5);
}

/// The disc, bearing and seal values of `seal_jeffcott.toml`: the disc's mass (kg), the
/// bearings' stiffness (N/m), the seal's direct stiffness, cross-coupled stiffness (N/m) and
/// damping (N s/m).
const JEFFCOTT: (f64, f64, f64, f64, f64) = (20.0, 1e6, 1e7, 2e6, 1e4);

/// The roots of `m s^2 + c s + k - i q = 0` (a rigid rotor's translation `z = X + i Y` on
/// isotropic supports `k`, `c` with cross-coupling `q = k_xy = -k_yx`), written as the modes
/// they are: `(damped frequency (Hz), damping ratio)` of the forward whirl (the root turning
/// from X to Y) and of the backward one.
fn cross_coupled_roots(m: f64, c: f64, k: f64, q: f64) -> [(f64, f64); 2] {
    let root = (Complex::new(c * c - 4.0 * m * k, 4.0 * m * q)).sqrt();
    let [s1, s2] = [(-c + root) / (2.0 * m), (-c - root) / (2.0 * m)];
    let (forward, backward) = if s1.im > 0.0 {
        (s1, s2.conj())
    } else {
        (s2, s1.conj())
    };
    [forward, backward].map(|s| (s.im / std::f64::consts::TAU, -s.re / s.norm()))
}

#[test]
fn a_cross_coupled_seal_moves_the_disc_modes_to_the_closed_form() {
    // The disc's translation on the seal and, through the massless shaft (bending
    // `L^3 / 48 E I` and Cowper's shear `L / 4 kappa G A` for a load midway), on both
    // bearings: forward whirl loses damping to the cross-coupling, backward whirl gains it.
    // Spun the other way, the seal is its mirror image and the same holds against the spin.
    let (m, k_b, k_s, q, c_s) = JEFFCOTT;
    let problem = resolved("seal-jeffcott.problem.toml", &[]);
    let rotor = &problem.flexible.as_ref().unwrap().rotor;
    let element = &rotor.elements[0];
    let (e, g) = (element.youngs_modulus_pa, element.shear_modulus_pa);
    let (length, nu) = (2.0 * element.length_m, e / (2.0 * g) - 1.0);
    let kappa = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu);
    let shaft = 1.0
        / (length.powi(3) / (48.0 * e * element.second_moment_m4())
            + length / (4.0 * kappa * g * element.area_m2()));
    let k = 1.0 / (1.0 / (2.0 * k_b) + 1.0 / shaft) + k_s;
    let [forward, backward] = cross_coupled_roots(m, c_s, k, q);
    assert!(forward.1 < backward.1, "{forward:?} {backward:?}");
    for spin in [300.0, -300.0] {
        let modes = damped_modes(&rotor_system(rotor, spin), spin).unwrap();
        for (whirl, (frequency_hz, ratio)) in
            [(Whirl::Forward, forward), (Whirl::Backward, backward)]
        {
            let mode = modes.iter().find(|mode| mode.whirl == whirl).unwrap();
            assert!(
                (mode.frequency_hz - frequency_hz).abs() < 1e-8 * frequency_hz,
                "{spin} rad/s: {mode:?} against {frequency_hz} Hz"
            );
            assert!(
                (mode.damping_ratio - ratio).abs() < 1e-8,
                "{spin} rad/s: {mode:?} against damping ratio {ratio}"
            );
        }
    }
}

#[test]
fn a_rotor_dropped_onto_a_cross_coupled_seal_comes_to_rest_beside_its_fall() {
    // AMBs cut and the catcher bearings out of reach, the rotor (seal_drop.toml: the disc on
    // a shaft a thousand times stiffer than steel) settles where the seal alone holds its
    // weight W, the disc's, the shaft's and the two sleeves' hanging on their buffers:
    // K (X, Y) = (W, 0), so X = W k / (k^2 + q^2) down and Y = W q / (k^2 + q^2) aside, at
    // the seal and, but for the shaft's bending under the sleeves (3e-5 of X), at its ends.
    // The seal's damping takes out what the fall brought, and its work closes the account.
    let (_, _, k, q, _) = JEFFCOTT;
    let problem = resolved("seal-drop.problem.toml", &[]);
    let rotor = &problem.flexible.as_ref().unwrap().rotor;
    let weight = (rotor.mass_kg() + 2.0 * problem.sleeve.mass_kg) * problem.model.gravity_m_per_s2;
    let down = weight * k / (k * k + q * q);
    let aside = weight * q / (k * k + q * q);
    assert!(down < 0.5 * problem.sleeve.race_clearance_m);
    let result = rotordrop::measure::simulate(&problem, true).unwrap();
    assert_eq!(result.metrics.impacts, 0, "{:?}", result.metrics);
    assert_eq!(result.traces.len(), 2);
    for trace in &result.traces {
        let end = trace.last().unwrap().y;
        let (x, y) = (end[idx::ROTOR], end[idx::ROTOR + 1]);
        assert!((x - down).abs() < 1e-4 * down, "{x} m against {down} m");
        assert!((y - aside).abs() < 1e-4 * down, "{y} m against {aside} m");
    }
    let energy = result.metrics.energy;
    assert!(energy.seal_work_j < 0.0, "{energy:?}");
    assert!(
        energy.balance_error_j.abs() < 1e-6 * energy.seal_work_j.abs(),
        "{energy:?}"
    );
}

#[test]
fn the_compressor_s_labyrinth_seals_feed_its_forward_whirl_in_the_drop() {
    // compressor_example() whole, its fluid-film bearings read as the AMBs, dropped from 1000
    // rad/s onto catcher bearings beside them: the seals' cross-coupling does work on the
    // shaft, the drop whirls forward, and the account closes with the seals' work in it.
    let problem = resolved(
        "compressor-example.problem.toml",
        &[
            "rotor.speed_rpm = 9549.296585513721",
            "flexible.a.node = 6",
            "flexible.b.node = 49",
        ],
    );
    let metrics = rotordrop::measure::simulate(&problem, false)
        .unwrap()
        .metrics;
    let energy = metrics.energy;
    eprintln!("{:?} {energy:?}", metrics.whirl_class);
    assert!(energy.seal_work_j > 1.0, "{energy:?}");
    assert_eq!(metrics.whirl_class, WhirlClass::ForwardWhirl);
    assert!(
        energy.balance_error_j.abs() < 1e-6 * energy.seal_work_j,
        "{energy:?}"
    );
}

#[test]
fn bad_seals_and_bearings_are_refused_naming_file_element_and_key() {
    let source = std::fs::read_to_string(data("compressor_example.toml")).unwrap();
    let cases = [
        (
            "frequency = [ 209.43951023931953, 418.87902047863906,",
            "frequency = [ 418.87902047863906, 209.43951023931953,",
            "SealElement_Seal 1.frequency",
            "increasing",
        ),
        (
            "mxx = [ 0, 0, 0, 0, 0, 0,]",
            "mxx = [ 1, 0, 0, 0, 0, 0,]",
            "SealElement_Seal 1.mxx",
            "added mass",
        ),
        (
            "kxx = [ 145300000.0, 145440000.0,",
            "kxx = [ 145300000.0,",
            "SealElement_Seal 1.kxx",
            "one entry per frequency",
        ),
        (
            "kxx = [ 114058356.52767764,",
            "kxx = [ -114058356.52767764,",
            "BearingElement_Bearing 0.kxx",
            ">= 0",
        ),
    ];
    for (from, to, key, allowed) in cases {
        assert!(source.contains(from), "{from}");
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("rotor.toml"), source.replacen(from, to, 1)).unwrap();
        let problem = dir.path().join("problem.toml");
        let extends = data("compressor-example.problem.toml");
        let body = format!(
            "extends = {:?}\n[flexible]\nross_file = \"rotor.toml\"\n",
            extends
        );
        std::fs::write(&problem, body).unwrap();
        match ProblemDoc::load(&problem).unwrap().resolve() {
            Err(Error::Invalid {
                origin,
                key: named,
                allowed: said,
                ..
            }) => {
                assert!(origin.ends_with("rotor.toml"), "{origin}");
                assert_eq!(named, key);
                assert!(said.contains(allowed), "{said}");
            }
            other => panic!("{key}: expected a refusal, got {other:?}"),
        }
    }
}

/// A problem file in a scratch directory that extends the test data's `base` with `text`.
fn extending(base: &str, text: &str) -> ProblemDoc {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("extended.toml");
    let body = format!("extends = {:?}\n{text}", data(base).display().to_string());
    std::fs::write(&path, body).unwrap();
    ProblemDoc::load(&path).unwrap()
}

/// The AMBs of `problem`'s flexible rotor as (node, k_xx, k_yy).
fn supports(problem: rotordrop::problem::Problem) -> Vec<(usize, f64, f64)> {
    let rotor = &problem.flexible.expect("a flexible rotor").rotor;
    rotor
        .ambs
        .iter()
        .map(|a| (a.node, a.stiffness_xx_n_per_m, a.stiffness_yy_n_per_m))
        .collect()
}

#[test]
fn a_ross_file_is_read_beside_the_file_that_names_it() {
    // A problem in another directory extending one that names a ROSS file by a relative
    // path: the path is the extended file's, and the rotor its ROSS file's.
    let problem = extending("rotor-example.problem.toml", "")
        .resolve()
        .expect("the extended file's ROSS rotor");
    // ROSS's kyy (its vertical, 8e5 N/m) is rotordrop's X, its kxx (1e6 N/m) rotordrop's Y.
    assert_eq!(supports(problem), [(0, 8e5, 1e6), (6, 8e5, 1e6)]);
    // The same through a middle file in a directory of its own, beside a ROSS file whose
    // bearings differ, however that file writes the key; the top file's directory holds a
    // decoy of the same name that must not be read.
    let dir = tempfile::tempdir().unwrap();
    let middle = dir.path().join("middle");
    std::fs::create_dir(&middle).unwrap();
    let ross = std::fs::read_to_string(data("rotor_example.toml")).unwrap();
    std::fs::write(
        middle.join("rotor.toml"),
        ross.replace("kyy = [ 800000.0,]", "kyy = [ 900000.0,]"),
    )
    .unwrap();
    std::fs::write(dir.path().join("rotor.toml"), &ross).unwrap();
    let base = data("rotor-example.problem.toml").display().to_string();
    for written in [
        "[flexible]   # the rotor beside this file\nross_file = \"rotor.toml\"",
        "flexible.ross_file = \"rotor.toml\"",
        "[ flexible ]\n\"ross_file\" = \"rotor.toml\"",
    ] {
        std::fs::write(
            middle.join("middle.toml"),
            format!("extends = {base:?}\n{written}\n"),
        )
        .unwrap();
        let top = dir.path().join("top.toml");
        std::fs::write(&top, "extends = \"middle/middle.toml\"\n").unwrap();
        let problem = ProblemDoc::load(&top).unwrap().resolve().expect(written);
        assert_eq!(
            supports(problem),
            [(0, 9e5, 1e6), (6, 9e5, 1e6)],
            "{written}"
        );
        // A file that is not there is blamed on the file that names it.
        let gone = format!("extends = {base:?}\n{written}\n").replace("rotor.toml", "gone.toml");
        std::fs::write(middle.join("missing.toml"), gone).unwrap();
        std::fs::write(&top, "extends = \"middle/missing.toml\"\n").unwrap();
        match ProblemDoc::load(&top).unwrap().resolve() {
            Err(Error::Invalid { origin, key, .. }) => {
                assert!(origin.contains("missing.toml"), "{written}: {origin}");
                assert_eq!(key, "flexible.ross_file");
            }
            other => panic!("{written}: expected the missing file refused, got {other:?}"),
        }
    }
}

#[test]
fn amb_of_the_problem_replace_any_of_ross_s_bearing_classes() {
    // ROSS saves each element under its class name: its fluid-film and other bearings are
    // left out with AMBs of the problem's own, and refused without them.
    let dir = tempfile::tempdir().unwrap();
    let ross = std::fs::read_to_string(data("rotor_example.toml")).unwrap();
    let base = data("rotor-example.problem.toml").display().to_string();
    let own = "[[flexible.amb]]\nnode = 1\nstiffness_xx_n_per_m = 2e6\ndamping_xx_n_s_per_m = 300.0\n\
               [[flexible.amb]]\nnode = 5\nstiffness_xx_n_per_m = 2e6\ndamping_xx_n_s_per_m = 300.0\n";
    for class in [
        "PlainJournal",
        "TiltingPad",
        "BearingFluidFlow",
        "MagneticBearingElement",
    ] {
        std::fs::write(
            dir.path().join("rotor.toml"),
            ross.replace("BearingElement_", &format!("{class}_")),
        )
        .unwrap();
        let path = dir.path().join("problem.toml");
        let head = format!("extends = {base:?}\n[flexible]\nross_file = \"rotor.toml\"\n");
        std::fs::write(&path, format!("{head}{own}")).unwrap();
        let problem = ProblemDoc::load(&path).unwrap().resolve().expect(class);
        assert_eq!(supports(problem), [(1, 2e6, 2e6), (5, 2e6, 2e6)], "{class}");
        std::fs::write(&path, head).unwrap();
        match ProblemDoc::load(&path).unwrap().resolve() {
            Err(Error::Invalid { key, .. }) => assert!(key.starts_with(class), "{key}"),
            other => panic!("{class}: expected the element refused, got {other:?}"),
        }
    }
}

#[test]
fn amb_replacing_a_ross_files_bearings_are_checked_with_their_keys() {
    let amb = |text: &str| match extending(
        "rotor-example.problem.toml",
        &format!("[[flexible.amb]]\n{text}\n"),
    )
    .resolve()
    {
        Err(Error::Invalid {
            origin, key, value, ..
        }) => (origin, key, value),
        other => panic!("expected an invalid-input error, got {other:?}"),
    };
    let (origin, key, value) =
        amb("node = 7\nstiffness_xx_n_per_m = 1e6\ndamping_xx_n_s_per_m = 200.0");
    assert!(origin.contains("extended.toml, line"), "{origin}");
    assert_eq!(
        (key.as_str(), value.as_str()),
        ("flexible.amb[0].node", "7")
    );
    let (_, key, value) =
        amb("node = 0\nstiffness_xx_n_per_m = -1e6\ndamping_xx_n_s_per_m = 200.0");
    assert_eq!(
        (key.as_str(), value.as_str()),
        ("flexible.amb[0].stiffness_xx_n_per_m", "-1000000")
    );
    // One AMB alone, or two at one node, cannot hold the rotor up: no levitated state.
    let (_, key, value) = amb("node = 3\nstiffness_xx_n_per_m = 1e6\ndamping_xx_n_s_per_m = 200.0");
    assert_eq!(key, "flexible.amb");
    assert!(value.contains("1 AMB"), "{value}");
    let (_, key, value) = amb(
        "node = 0\nstiffness_xx_n_per_m = 1e6\ndamping_xx_n_s_per_m = 0.0\n\
         [[flexible.amb]]\nnode = 0\nstiffness_xx_n_per_m = 1e6\ndamping_xx_n_s_per_m = 0.0",
    );
    assert_eq!(key, "flexible.amb");
    assert!(value.contains("node 0"), "{value}");
    let (_, key, value) = amb(
        "node = 0\nstiffness_xx_n_per_m = 1e6\nstiffness_yy_n_per_m = 0.0\n\
         damping_xx_n_s_per_m = 0.0\n[[flexible.amb]]\nnode = 6\nstiffness_xx_n_per_m = 1e6\n\
         damping_xx_n_s_per_m = 0.0",
    );
    assert_eq!(key, "flexible.amb");
    assert!(value.contains("in Y"), "{value}");
}

#[test]
fn bad_flexible_inputs_are_refused_with_their_keys() {
    let with = |set: &str| invalid(modes_at("flexible-inline.problem.toml", 0.0, &[set]));
    let (_, key, value, allowed) = with("flexible.b.node = 7");
    assert_eq!((key.as_str(), value.as_str()), ("flexible.b.node", "7"));
    assert!(allowed.contains("0 to 6"), "{allowed}");
    let (_, key, _, _) = with("flexible.b.node = 0");
    assert_eq!(key, "flexible.b.node");
    let (_, key, _, allowed) = with("flexible.material.poisson_ratio = 0.3");
    assert_eq!(key, "flexible.material.shear_modulus_pa");
    assert!(allowed.contains("exactly one"), "{allowed}");
    // Entries of the arrays of tables, written in a file that extends the inline rotor.
    let entry = |array: &str, text: &str| {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.toml");
        let base = data("flexible-inline.problem.toml");
        let body = format!(
            "extends = {:?}\n[[flexible.{array}]]\n{text}\n",
            base.display().to_string()
        );
        std::fs::write(&path, body).unwrap();
        let doc = ProblemDoc::load(&path).unwrap();
        match doc.resolve() {
            Err(Error::Invalid { key, value, .. }) => (key, value),
            other => panic!("expected an invalid-input error, got {other:?}"),
        }
    };
    let shaft = "outer_diameter_m = 0.05\nelements = 6";
    let (key, value) = entry("shaft", &format!("length_m = -1.5\n{shaft}"));
    assert_eq!(
        (key.as_str(), value.as_str()),
        ("flexible.shaft[0].length_m", "-1.5")
    );
    let (key, _) = entry(
        "shaft",
        &format!("length_m = 1.5\ninner_diameter_m = 0.06\n{shaft}"),
    );
    assert_eq!(key, "flexible.shaft[0].inner_diameter_m");
    let (key, _) = entry(
        "shaft",
        "length_m = 1.5\nouter_diameter_m = 0.05\nelements = 0",
    );
    assert_eq!(key, "flexible.shaft[0].elements");
    let (key, _) = entry(
        "amb",
        "node = 0\nstiffness_xx_n_per_m = 1e6\ndamping_xx_n_s_per_m = -5.0",
    );
    assert_eq!(key, "flexible.amb[0].damping_xx_n_s_per_m");
    let (key, _) = entry(
        "disc",
        "node = 9\nmass_kg = 1.0\ndiametral_inertia_kg_m2 = 0.1\npolar_inertia_kg_m2 = 0.2",
    );
    assert_eq!(key, "flexible.disc[0].node");
    let (_, key, _, allowed) = with("flexible.ross_file = \"rotor_example.toml\"");
    assert_eq!(key, "flexible.shaft");
    assert!(allowed.contains("ross_file"), "{allowed}");
    let (_, key, _, _) = with("model.rotor = \"planar\"");
    assert_eq!(key, "flexible");
}

#[test]
fn a_light_sleeve_on_a_soft_buffer_adds_its_own_oscillator_and_leaves_the_rotor_modes() {
    // 1e-6 kg on 1 N/m: sqrt(K_f / m_s) = 1000 rad/s at each plane, a forward and a
    // backward circle each, far too light and soft to move the 65 kg rotor on its AMBs.
    let sets = [
        "sleeve.mass_kg = 1e-6",
        "buffer.stiffness_n_per_m = 1.0",
        "buffer.damping_n_s_per_m = 0.0",
    ];
    let mut doc = ProblemDoc::load(&data("rotor-isotropic.problem.toml")).unwrap();
    for set in sets {
        doc.set_assignment(set).unwrap();
    }
    doc.set_f64("rotor.speed_rpm", 5000.0, "test").unwrap();
    let found = problem_modes(&doc.resolve().unwrap()).unwrap();
    let sleeve = 1000.0 / std::f64::consts::TAU;
    let (own, rotor): (Vec<&Mode>, Vec<&Mode>) = found
        .system_modes
        .iter()
        .partition(|m| (m.frequency_hz - sleeve).abs() < 1e-3 * sleeve);
    assert_eq!(own.len(), 4, "{own:?}");
    for mode in &own {
        assert!(
            (mode.frequency_hz - sleeve).abs() < 1e-5 * sleeve,
            "{mode:?}"
        );
    }
    assert_eq!(rotor.len(), found.modes.len());
    for (with, without) in rotor.iter().zip(&found.modes) {
        assert!((with.frequency_hz - without.frequency_hz).abs() < 1e-5 * without.frequency_hz);
        assert_eq!(with.whirl, without.whirl);
    }
}

#[test]
fn the_modes_command_prints_json_with_the_contracted_keys() {
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_rotordrop"))
        .args(["modes", "--rpm", "9549.296585513721", "--json"])
        .arg(data("rotor-example.problem.toml"))
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let modes = json["modes"].as_array().unwrap();
    assert!((modes[0]["frequency_hz"].as_f64().unwrap() - 14.472).abs() < 1e-3);
    assert_eq!(modes[0]["whirl"], "backward");
    assert_eq!(modes[1]["whirl"], "forward");
    // The paper's sleeve is overdamped on its buffer: it adds no oscillating mode.
    let system_modes = json["system_modes"].as_array().unwrap();
    assert_eq!(system_modes.len(), modes.len());
    assert!(system_modes[0]["damping_ratio"].as_f64().is_some());
    // ROSS's example is symmetric about its middle node (equal discs at nodes 2 and 4, equal
    // bearings at 0 and 6): each mode's shape at the seven nodes is symmetric or antisymmetric
    // about node 3, the lowest a bounce (symmetric), and its largest excursion 1.
    for mode in modes.iter().chain(system_modes) {
        let shape: Vec<f64> = mode["shape"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(shape.len(), 7, "{mode}");
        let largest = shape.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!((largest - 1.0).abs() < 1e-12, "{mode}");
        let mirrored = |sign: f64| (0..7).all(|i| (shape[i] - sign * shape[6 - i]).abs() < 1e-6);
        assert!(mirrored(1.0) || mirrored(-1.0), "{mode}");
    }
    let lowest = modes[0]["shape"].as_array().unwrap();
    assert!((lowest[1].as_f64().unwrap() - lowest[5].as_f64().unwrap()).abs() < 1e-6);
    // ROSS's 88 kg rotor sags 0.44 mm on its 1e6 N/m bearings, beyond the paper's 0.325 mm
    // of catcher-bearing travel: its drop is refused, naming the rotor's file.
    let refused = std::process::Command::new(env!("CARGO_BIN_EXE_rotordrop"))
        .args(["simulate"])
        .arg(data("rotor-example.problem.toml"))
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(2));
    let message = String::from_utf8_lossy(&refused.stderr);
    assert!(
        message.contains("flexible.ross_file") && message.contains("cannot levitate"),
        "{message}"
    );
}

/// The error of resolving a problem whose ROSS file is `rotor_example.toml` with `from`
/// replaced by `to`.
fn edited_ross_file(from: &str, to: &str) -> (String, String, String) {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(data("rotor_example.toml")).unwrap();
    assert!(text.contains(from), "{from}");
    std::fs::write(dir.path().join("rotor.toml"), text.replacen(from, to, 1)).unwrap();
    let problem = format!(
        "extends = {:?}\n[flexible]\nross_file = \"rotor.toml\"\n",
        data("rotor-example.problem.toml").display().to_string()
    );
    let path = dir.path().join("problem.toml");
    std::fs::write(&path, problem).unwrap();
    match ProblemDoc::load(&path).unwrap().resolve() {
        Err(Error::Invalid {
            origin,
            key,
            allowed,
            ..
        }) => {
            assert!(origin.ends_with("rotor.toml"), "{origin}");
            (origin, key, allowed)
        }
        other => panic!("expected an invalid-input error, got {other:?}"),
    }
}

#[test]
fn ross_elements_the_rotor_does_not_model_are_refused_naming_the_element_and_key() {
    let (_, key, allowed) = edited_ross_file("odr = 0.05\n", "odr = 0.06\n");
    assert_eq!(key, "ShaftElement_Shaft Element 0.idr");
    assert!(allowed.contains("tapered"), "{allowed}");
    let (_, key, allowed) = edited_ross_file("mxx = [ 0,]", "mxx = [ 2.0,]");
    assert_eq!(key, "BearingElement_Bearing 0.mxx");
    assert!(allowed.contains("added mass"), "{allowed}");
    let (_, key, allowed) =
        edited_ross_file("kxx = [ 1000000.0,]", "kxx = [ 1000000.0, 2000000.0,]");
    assert_eq!(key, "BearingElement_Bearing 0.kxx");
    assert!(allowed.contains("one entry per frequency"), "{allowed}");
    let (_, key, _) = edited_ross_file("[\"DiskElement_Disk 0\"]", "[\"PointMass_Disk 0\"]");
    assert_eq!(key, "PointMass_Disk 0");
    let (_, key, allowed) = edited_ross_file(
        "shear_method_calc = \"cowper\"",
        "shear_method_calc = \"hutchinson\"",
    );
    assert_eq!(key, "ShaftElement_Shaft Element 0.shear_method_calc");
    assert!(allowed.contains("cowper"), "{allowed}");
}

#[test]
fn an_overdamped_sleeve_on_its_buffer_adds_no_mode_at_any_speed() {
    // The paper's sleeve on its buffer: C_f / (2 sqrt(K_f m_s)) = 1.41, overdamped, so it
    // adds no oscillation to the rotor's modes; spin turns its decaying orbits slowly, which
    // is not a mode.
    let (m_s, k_f, c_f): (f64, f64, f64) = (0.5, 1.0e6, 2000.0);
    assert!(c_f / (2.0 * (k_f * m_s).sqrt()) > 1.0);
    for rpm in [5000.0, 20000.0, 60000.0] {
        let mut doc = ProblemDoc::load(&data("rotor-isotropic.problem.toml")).unwrap();
        for set in [
            format!("sleeve.mass_kg = {m_s:e}"),
            format!("buffer.stiffness_n_per_m = {k_f:e}"),
            format!("buffer.damping_n_s_per_m = {c_f:e}"),
        ] {
            doc.set_assignment(&set).unwrap();
        }
        doc.set_f64("rotor.speed_rpm", rpm, "test").unwrap();
        let found = problem_modes(&doc.resolve().unwrap()).unwrap();
        assert_eq!(
            found.system_modes.len(),
            found.modes.len(),
            "{rpm} rpm: {:?}",
            found.system_modes
        );
        for mode in &found.system_modes {
            assert!(mode.damping_ratio < 0.99, "{rpm} rpm: {mode:?}");
        }
    }
}

#[test]
fn a_stiff_flexible_rotor_drops_as_the_two_plane_rigid_rotor() {
    // No fixed-interface mode of the stiff shaft lies below the cutoff, so the reduced rotor
    // is its catcher-bearing nodes' static shapes: the rigid body, whose drop the two-plane
    // model integrates in closed form. Each bearing's peaks within 0.5 % and its whirl class
    // alike, at a speed where the drop whirls forward and at one where the rotor rubs.
    for rpm in STIFF_SPEEDS_RPM {
        let limit = stiff_shaft_limit(rpm);
        assert_eq!(limit.retained_modes, 0);
        assert_eq!(limit.planes.len(), 2);
        for plane in &limit.planes {
            for (name, a, b) in plane.peaks {
                eprintln!("{rpm} rpm, {}, {name}: {a} N against {b} N", plane.plane);
                assert!(
                    (a - b).abs() <= 5e-3 * b.max(1.0),
                    "{rpm} rpm, {name}: {a} N against {b} N"
                );
            }
            assert_eq!(plane.classes.0, plane.classes.1, "{rpm} rpm");
        }
    }
}

#[test]
fn a_flexible_drop_closes_its_energy_account() {
    // problems/two-plane.toml's rotor on a slender steel shaft, its bending modes retained:
    // energy in (the drop's mechanical energy, the unbalance's work) against energy out (the
    // end's mechanical energy, friction, damping, drag) over the drop.
    let account = energy_account();
    assert!(account.retained_modes >= 4, "{}", account.retained_modes);
    let (energy, dissipated) = (&account.energy, account.dissipated_j());
    eprintln!("{energy:?}");
    assert!(dissipated > 1.0, "{energy:?}");
    assert!(
        energy.balance_error_j.abs() < 1e-4 * dissipated,
        "{energy:?}"
    );
}

#[test]
fn flexible_drop_peaks_converge_with_the_retained_modes() {
    // problems/flexible.toml's first 20 ms (both planes' first impacts and rebounds) at
    // cutoffs from none (the rigid rotor of the same mass and inertias) to 4000 Hz: each
    // bearing's peak at the default cutoff within 3 % of the finest reduction's, and nearer
    // to it than the rigid rotor's.
    let rows = cutoff_convergence();
    for row in &rows {
        eprintln!("{row:?}");
    }
    assert_eq!(rows[0].retained_modes, 0);
    assert!(rows
        .windows(2)
        .all(|w| w[0].retained_modes <= w[1].retained_modes));
    let finest = &rows.last().unwrap().peaks;
    let at = |hz: f64| &rows.iter().find(|r| r.cutoff_hz == hz).unwrap().peaks;
    let (default, rigid) = (at(rotordrop::problem::DEFAULT_DROP_CUTOFF_HZ), at(0.0));
    for (k, reference) in finest.iter().enumerate() {
        let off = (default[k] - reference).abs();
        assert!(off < 0.03 * reference, "bearing {k}: {rows:?}");
        assert!(off < (rigid[k] - reference).abs(), "bearing {k}: {rows:?}");
    }
}

#[test]
fn the_disc_clearance_constraint_holds_above_the_measured_deflection_and_fails_below() {
    // problems/flexible.toml's first 20 ms: its discs bend away from the catcher-bearing line
    // and its shaft carries a bending stress; a clearance 10 % above the largest deflection
    // keeps the constraint, one 10 % below breaks it and makes the design infeasible.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/flexible.toml");
    let mut doc = ProblemDoc::load(&path).unwrap();
    doc.set_f64("simulation.duration_s", 0.02, "test").unwrap();
    let problem = doc.resolve().unwrap();
    let m = rotordrop::measure::simulate(&problem, false)
        .unwrap()
        .metrics;
    let shaft = m.shaft.as_ref().expect("a flexible drop has shaft figures");
    let nodes: Vec<usize> = shaft.discs.iter().map(|d| d.node).collect();
    assert_eq!(nodes, [4, 5, 6, 10]);
    let deflection = shaft.max_disc_deflection_m();
    assert!(deflection > 0.0 && deflection < 1e-3, "{shaft:?}");
    assert!(
        shaft.max_bending_stress_pa > 0.0 && shaft.max_bending_stress_pa < 1e9,
        "{shaft:?}"
    );
    assert!(m.bearings.iter().all(|b| b.metrics.shaft.is_none()));
    let judged = |clearance: f64| {
        let mut doc = ProblemDoc::load(&path).unwrap();
        doc.set_assignment("objective.disc_clearance = \"hard\"")
            .unwrap();
        doc.set_f64("objective.disc_clearance_m", clearance, "test")
            .unwrap();
        rotordrop::objective::ObjectiveSpec::from_doc(&doc)
            .unwrap()
            .evaluate(&problem, &m)
    };
    let off = rotordrop::objective::ObjectiveSpec::from_doc(&ProblemDoc::load(&path).unwrap())
        .unwrap()
        .evaluate(&problem, &m);
    assert!(!off.constraints.contains_key("disc_clearance"));
    let wide = judged(1.1 * deflection);
    let narrow = judged(0.9 * deflection);
    assert!((wide.constraints["disc_clearance"] - (1.0 - 1.0 / 1.1)).abs() < 1e-9);
    assert!(narrow.constraints["disc_clearance"] < 0.0);
    assert_eq!(wide.feasible, off.feasible);
    assert!(!narrow.feasible);
}

#[test]
fn a_disc_clearance_is_refused_on_a_rigid_rotor_and_without_its_length() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let refused = |file: &str, sets: &[&str]| {
        let mut doc = ProblemDoc::load(&root.join(file)).unwrap();
        for set in sets {
            doc.set_assignment(set).unwrap();
        }
        rotordrop::objective::ObjectiveSpec::from_doc(&doc)
            .unwrap_err()
            .to_string()
    };
    for file in ["problems/paper.toml", "problems/two-plane.toml"] {
        let message = refused(file, &["objective.disc_clearance_m = 1e-4"]);
        assert!(
            message.contains("objective.disc_clearance_m") && message.contains("flexible"),
            "{message}"
        );
    }
    let message = refused(
        "problems/flexible.toml",
        &["objective.disc_clearance = \"soft\""],
    );
    assert!(message.contains("objective.disc_clearance_m"), "{message}");
    let message = refused(
        "problems/flexible.toml",
        &["objective.disc_clearance_m = -1e-4"],
    );
    assert!(message.contains("> 0"), "{message}");
}

#[test]
fn a_spin_down_takes_the_shaft_figures_of_its_whole_motion() {
    // problems/flexible.toml dropped for 2 ms, then spun down with a rest speed between the
    // speeds at 2 ms and at 12 ms: the spin-down's first full-dynamics window (10 ms) ends at
    // rest. Its discs' deflections and shaft stress are those of one 12 ms drop (the windows
    // restart the step control, so within 1 %), not the 2 ms drop phase's, which the first
    // impact's bending has not reached.
    let drop = |duration_s: f64, rest_rpm: Option<f64>| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/flexible.toml");
        let mut doc = ProblemDoc::load(&path).unwrap();
        doc.set_f64("simulation.duration_s", duration_s, "test")
            .unwrap();
        if let Some(rpm) = rest_rpm {
            doc.set_assignment("simulation.until = \"rest\"").unwrap();
            doc.set_f64("simulation.rest_speed_rpm", rpm, "test")
                .unwrap();
        }
        rotordrop::measure::simulate(&doc.resolve().unwrap(), false).unwrap()
    };
    let (short, long) = (drop(0.002, None), drop(0.012, None));
    let rpm = |d: &rotordrop::measure::DropResult| {
        d.metrics.final_rotor_speed_rad_per_s * 30.0 / std::f64::consts::PI
    };
    assert!(rpm(&long) < rpm(&short), "{} {}", rpm(&long), rpm(&short));
    let spun = drop(0.002, Some(0.5 * (rpm(&short) + rpm(&long))));
    let time = spun.spin_down.as_ref().unwrap().spin_down_time_s;
    assert!((time - 0.012).abs() < 1e-9, "{time} s");
    let figures = |d: &rotordrop::measure::DropResult| d.metrics.shaft.clone().unwrap();
    let (short, long, spun) = (figures(&short), figures(&long), figures(&spun));
    eprintln!("2 ms {short:?}\n12 ms {long:?}\nspun down {spun:?}");
    assert!(short.max_disc_deflection_m() < 0.9 * long.max_disc_deflection_m());
    for (s, l) in spun.discs.iter().zip(&long.discs) {
        assert!(
            (s.max_deflection_m - l.max_deflection_m).abs() < 1e-2 * l.max_deflection_m,
            "{spun:?}\n{long:?}"
        );
    }
    assert!(
        (spun.max_bending_stress_pa - long.max_bending_stress_pa).abs()
            < 1e-2 * long.max_bending_stress_pa,
        "{spun:?}\n{long:?}"
    );
}

#[test]
fn a_flexible_rotor_reads_none_of_the_rigid_rotors_keys() {
    // problems/flexible.toml leaves them out; written at values far from its rotor's (a tenth
    // of its mass, ten times its inertia, an eccentricity beyond a clearance, which a rigid
    // rotor could not levitate with, a soft undamped planar AMB), they must change nothing of
    // the drop, nor be refused.
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/flexible.toml");
    let mut bundled = ProblemDoc::load(&base).unwrap();
    bundled
        .set_assignment("simulation.duration_s=0.01")
        .unwrap();
    let problem = bundled.resolve().unwrap();
    let flexible = problem.flexible.as_ref().unwrap();
    assert_eq!(problem.rotor.mass_kg, flexible.rotor.mass_kg());
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("written.toml");
    std::fs::write(
        &path,
        format!(
            "extends = {:?}\n[simulation]\nduration_s = 0.01\n[rotor]\nmass_kg = 5.6\n\
             polar_inertia_kg_m2 = 1.1\neccentricity_m = 2e-4\n\
             [amb]\nstiffness_n_per_m = 1e5\ndamping_n_s_per_m = 0.0\n",
            base.display().to_string()
        ),
    )
    .unwrap();
    let written = ProblemDoc::load(&path).unwrap().resolve().unwrap();
    let metrics = |p: &rotordrop::problem::Problem| {
        let mut value =
            serde_json::to_value(rotordrop::measure::simulate(p, false).unwrap().metrics).unwrap();
        // The clock is the one figure that may differ, in the whole and in each plane's.
        value.as_object_mut().unwrap().remove("wall_time_s");
        for plane in value["bearings"].as_array_mut().unwrap() {
            plane.as_object_mut().unwrap().remove("wall_time_s");
        }
        value
    };
    let left_out = metrics(&problem);
    assert!(left_out["peak_contact_force_n"].as_f64().unwrap() > 0.0);
    assert_eq!(left_out, metrics(&written));
    // Given on the command line or as a study's axis, such a key is refused, as it would
    // change nothing; by `modes` too.
    let mut doc = bundled;
    doc.set_assignment("rotor.eccentricity_m=1e-5").unwrap();
    let error = doc.refuse_idle_overrides(&problem).unwrap_err().to_string();
    assert!(
        error.contains("`rotor.eccentricity_m` = 0.00001: a key a flexible rotor does not read"),
        "{error}"
    );
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = crate::common::rotordrop_in(
        root,
        &[
            "modes",
            "problems/flexible.toml",
            "--set",
            "amb.stiffness_n_per_m=1e6",
        ],
    );
    crate::common::assert_input_failure(&out, "modes", &["a key a flexible rotor does not read"]);
    let axis = dir.path().join("axis.toml");
    std::fs::write(
        &axis,
        format!(
            "extends = {:?}\n[sweep]\n[[sweep.axis]]\nkey = \"rotor.eccentricity_m\"\n\
             min = 0.0\nmax = 1e-5\npoints = 2\n",
            base.display().to_string()
        ),
    )
    .unwrap();
    let out = crate::common::rotordrop_in(dir.path(), &["sweep", axis.to_str().unwrap()]);
    crate::common::assert_input_failure(
        &out,
        "sweep axis",
        &[
            &format!("{}, line 4: `sweep.axis[0].key`", axis.display()),
            "a key a flexible rotor does not read",
        ],
    );
    // A misspelt rotor model is named as such, not as a missing rigid rotor's key.
    let mut typo = ProblemDoc::load(&base).unwrap();
    typo.set_assignment("model.rotor=\"flexibel\"").unwrap();
    let error = typo.resolve().unwrap_err().to_string();
    assert!(
        error.contains("`model.rotor`") && error.contains("flexible"),
        "{error}"
    );
    assert!(!error.contains("missing"), "{error}");
}

#[test]
fn a_flexible_rotor_that_cannot_levitate_is_blamed_on_its_amb_not_on_rigid_keys() {
    // Before, a rigid rotor's key written in the same file was the one named.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("weak.toml");
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/flexible.toml");
    let weak = "{ node = NODE, stiffness_xx_n_per_m = 1e4, damping_xx_n_s_per_m = 10.0 }";
    std::fs::write(
        &path,
        format!(
            "extends = {:?}\n[rotor]\nmass_kg = 56.0\n[amb]\nstiffness_n_per_m = 1e7\n\
             [flexible]\namb = [{}, {}]\n",
            base.display().to_string(),
            weak.replace("NODE", "2"),
            weak.replace("NODE", "8"),
        ),
    )
    .unwrap();
    let doc = ProblemDoc::load(&path).unwrap();
    let problem = doc.resolve().unwrap();
    let error = rotordrop::measure::check_levitation(&problem, &doc)
        .unwrap_err()
        .to_string();
    assert!(error.contains("`flexible.amb` = "), "{error}");
    assert!(error.contains("cannot levitate the rotor"), "{error}");
    // Extended by a file that changes something else, the file that weakened them is named.
    let top = dir.path().join("top.toml");
    std::fs::write(
        &top,
        "extends = \"weak.toml\"\n[rotor]\nspeed_rpm = 20000.0\n",
    )
    .unwrap();
    let doc = ProblemDoc::load(&top).unwrap();
    let error = rotordrop::measure::check_levitation(&doc.resolve().unwrap(), &doc)
        .unwrap_err()
        .to_string();
    assert!(
        error.contains(&format!("{}, line 7: `flexible.amb` = ", path.display())),
        "{error}"
    );
    // An unbalance too large to levitate with is the flexible rotor's, not a rigid one's.
    let mut doc = ProblemDoc::load(&base).unwrap();
    doc.set_assignment("flexible.unbalance=[{node=5, magnitude_kg_m=0.1, phase_deg=0.0}]")
        .unwrap();
    let error = rotordrop::measure::check_levitation(&doc.resolve().unwrap(), &doc)
        .unwrap_err()
        .to_string();
    assert!(error.starts_with("--set: `flexible.unbalance`"), "{error}");
    assert!(
        error.contains("check flexible.unbalance, rotor.speed_rpm"),
        "{error}"
    );
    assert!(
        !error.contains("eccentricity") && !error.contains("(missing)"),
        "{error}"
    );
}

#[test]
fn flexible_inputs_beyond_any_rotor_are_refused_with_their_range() {
    // Only the sign was checked before: a section 1e-300 m long left the mass matrix
    // indefinite (an internal error of `modes`), a modulus of 1e300 Pa gave modes of 1e146 Hz.
    let dir = tempfile::tempdir().unwrap();
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/flexible.toml");
    let text = std::fs::read_to_string(&base).unwrap();
    for (written, bad, key, allowed) in [
        (
            "length_m = 0.2",
            "length_m = 1e-300",
            "flexible.shaft[0].length_m",
            "[0.00001, 100] (m)",
        ),
        (
            "youngs_modulus_pa = 205.0e9",
            "youngs_modulus_pa = 1e300",
            "flexible.material.youngs_modulus_pa",
            "[100000, 1e18] (Pa)",
        ),
        (
            "density_kg_per_m3 = 7850.0",
            "density_kg_per_m3 = 1e-300",
            "flexible.material.density_kg_per_m3",
            "[1e-9, 100000] (kg/m^3)",
        ),
    ] {
        assert!(text.contains(written), "{written}");
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, text.replacen(written, bad, 1)).unwrap();
        let error = ProblemDoc::load(&path).unwrap().resolve().unwrap_err();
        let message = error.to_string();
        assert_eq!(error.exit_code(), 2, "{message}");
        assert!(message.contains(&format!("`{key}` = ")), "{message}");
        assert!(message.contains(allowed), "{message}");
    }
    // The same ranges hold for a ROSS file's elements, named by file, element and key.
    let ross = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/ross/rotor_example.toml");
    let ross_text = std::fs::read_to_string(&ross).unwrap();
    let bad_ross = dir.path().join("rotor.toml");
    std::fs::write(&bad_ross, ross_text.replacen("L = 0.25", "L = 1e-300", 1)).unwrap();
    let mut doc =
        ProblemDoc::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/ross-rotor.toml"))
            .unwrap();
    doc.set(
        "flexible.ross_file",
        toml::Value::String(bad_ross.display().to_string()),
        "--set",
    )
    .unwrap();
    let message = doc.resolve().unwrap_err().to_string();
    assert!(
        message.contains("rotor.toml")
            && message.contains(".L` = 1e-300")
            && message.contains("[0.00001, 100] (m)"),
        "{message}"
    );
}
