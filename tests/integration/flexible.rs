//! The flexible rotor read from problem files and from ROSS's saved rotors: its natural
//! frequencies against ROSS's own `run_modal`, the inline and the ROSS-file rotor alike, and
//! the refusals of what it does not model.

use std::path::{Path, PathBuf};

use rotordrop::model::flexible::{problem_modes, FlexibleDropModel, Mode, Whirl};
use rotordrop::problem::{Problem, ProblemDoc};
use rotordrop::Error;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/ross")
        .join(name)
}

/// The modes of problem file `name` at `speed` (rad/s), with `sets` applied.
fn modes_at(name: &str, speed: f64, sets: &[&str]) -> rotordrop::Result<Vec<Mode>> {
    let mut doc = ProblemDoc::load(&data(name))?;
    doc.set_f64(
        "rotor.speed_rpm",
        speed * 30.0 / std::f64::consts::PI,
        "test",
    )?;
    for set in sets {
        doc.set_assignment(set)?;
    }
    Ok(problem_modes(&doc.resolve()?)?.modes)
}

/// ROSS's modes in `file` at `speed` as `(wn, wd, whirl)`, its axial and torsional modes
/// (`None`) left out, in ascending `wd`.
fn ross_modes(file: &str, rotor: Option<&str>, speed: &str) -> Vec<(f64, f64, String)> {
    let text = std::fs::read_to_string(data(file)).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let at = match rotor {
        Some(rotor) => &json[rotor][speed],
        None => &json[speed],
    };
    let mut modes: Vec<(f64, f64, String)> = at
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|row| {
            let row = row.as_array().unwrap();
            let whirl = row.last().unwrap().as_str().unwrap().to_string();
            let wn = row[0].as_f64().unwrap();
            let wd = if row.len() == 3 {
                row[1].as_f64().unwrap()
            } else {
                wn
            };
            (whirl != "None").then_some((wn, wd, whirl))
        })
        .collect();
    modes.sort_by(|p, q| p.1.total_cmp(&q.1));
    modes
}

fn ross_whirl(name: &str) -> Whirl {
    match name {
        "Forward" => Whirl::Forward,
        "Backward" => Whirl::Backward,
        _ => Whirl::Mixed,
    }
}

/// The largest relative error of `ours` against ROSS's modes taken in order, both their
/// `|lambda|` and their damped frequency.
fn largest_error(ours: &[Mode], ross: &[(f64, f64, String)]) -> f64 {
    ross.iter()
        .zip(ours)
        .flat_map(|((wn, wd, _), mode)| {
            [
                (mode.natural_frequency_hz - wn).abs() / wn,
                (mode.frequency_hz - wd).abs() / wd,
            ]
        })
        .fold(0.0, f64::max)
}

#[test]
fn ross_rotor_example_on_unequal_bearings_has_ross_frequencies_and_whirls() {
    for speed in ["0.0", "1000.0"] {
        let ross = ross_modes("modes.json", Some("rotor_example"), speed);
        let ours = modes_at("rotor-example.problem.toml", speed.parse().unwrap(), &[]).unwrap();
        let error = largest_error(&ours, &ross);
        assert!(
            error < 1e-4,
            "{speed} rad/s: {error:.2e}\n{ours:#?}\n{ross:?}"
        );
        for ((wn, _, whirl), mode) in ross.iter().zip(&ours) {
            if speed == "0.0" {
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
    for speed in ["0.0", "500.0", "1000.0", "2000.0"] {
        let ross = ross_modes("isotropic_modes.json", None, speed);
        let ours = modes_at("rotor-isotropic.problem.toml", speed.parse().unwrap(), &[]).unwrap();
        let error = largest_error(&ours, &ross);
        assert!(
            error < 1e-4,
            "{speed} rad/s: {error:.2e}\n{ours:#?}\n{ross:?}"
        );
        for (pair, (ross_pair, _)) in ours.chunks(2).zip(ross.chunks(2).zip(0..)) {
            if speed == "0.0" {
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

#[test]
fn frequency_dependent_cross_coupled_bearings_and_seals_are_refused_naming_file_element_and_key() {
    let (origin, key, value, allowed) =
        invalid(modes_at("compressor-example.problem.toml", 0.0, &[]));
    assert!(origin.ends_with("compressor_example.toml"), "{origin}");
    assert!(key.starts_with("BearingElement_"), "{key}");
    assert!(value.contains("entries"), "{value}");
    assert!(allowed.contains("frequency"), "{allowed}");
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
    let (_, key, allowed) = edited_ross_file("kxy = [ 0,]", "kxy = [ 1000.0,]");
    assert_eq!(key, "BearingElement_Bearing 0.kxy");
    assert!(allowed.contains("cross-coupled"), "{allowed}");
    let (_, key, allowed) =
        edited_ross_file("kxx = [ 1000000.0,]", "kxx = [ 1000000.0, 2000000.0,]");
    assert_eq!(key, "BearingElement_Bearing 0.kxx");
    assert!(allowed.contains("frequency"), "{allowed}");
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

/// A shaft of steel (211 GPa, 81.2 GPa, 7810 kg/m^3) with its moduli times `stiffer`, its
/// density times `lighter` and diameter `diameter_m`.
struct Shaft {
    stiffer: f64,
    lighter: f64,
    diameter_m: f64,
    elements: usize,
}

/// The shaft of [`two_plane_and_its_twin`] for the stiff-shaft limit.
const STIFF: Shaft = Shaft {
    stiffer: 1e6,
    lighter: 1e-12,
    diameter_m: 0.08,
    elements: 1,
};

/// `problems/two-plane.toml` with `sets`, and its rotor as a flexible one: a disc with the
/// rigid rotor's mass and inertias at its mass centre on `shaft`, each length between the
/// catcher bearings, the AMBs and the mass centre cut into `shaft.elements`, the static
/// unbalance at the disc (the couple unbalance, which a point unbalance does not make, set
/// to 0 in both).
fn two_plane_and_its_twin(sets: &[&str], shaft: &Shaft) -> (Problem, Problem) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/two-plane.toml");
    let mut doc = ProblemDoc::load(&path).unwrap();
    doc.set_assignment("two_plane.couple_unbalance_rad = 0.0")
        .unwrap();
    for set in sets {
        doc.set_assignment(set).unwrap();
    }
    let rigid = doc.resolve().unwrap();
    let machine = rigid.two_plane.as_ref().unwrap();
    let rotor = &machine.rotor;
    let [a, b] = machine.planes();
    let z = [
        a.cb_position_m,
        a.amb.position_m,
        rotor.mass_centre_m,
        b.amb.position_m,
        b.cb_position_m,
    ];
    let mut table = doc.table().clone();
    for section in [
        "two_plane",
        "design",
        "sweep",
        "report",
        "scenarios",
        "optimise",
    ] {
        table.remove(section);
    }
    let mut text = toml::to_string(&table).unwrap();
    text = text.replace("rotor = \"two_plane\"", "rotor = \"flexible\"");
    text.push_str(&format!(
        "[flexible.material]\nyoungs_modulus_pa = {:e}\nshear_modulus_pa = {:e}\n\
         density_kg_per_m3 = {:e}\n",
        211e9 * shaft.stiffer,
        81.2e9 * shaft.stiffer,
        7810.0 * shaft.lighter
    ));
    for w in z.windows(2) {
        text.push_str(&format!(
            "[[flexible.shaft]]\nlength_m = {}\nouter_diameter_m = {}\nelements = {}\n",
            w[1] - w[0],
            shaft.diameter_m,
            shaft.elements
        ));
    }
    let node = |i: usize| i * shaft.elements;
    text.push_str(&format!(
        "[[flexible.disc]]\nnode = {}\nmass_kg = {}\ndiametral_inertia_kg_m2 = {}\n\
         polar_inertia_kg_m2 = {}\n",
        node(2),
        rotor.mass_kg,
        rotor.transverse_inertia_kg_m2,
        rotor.polar_inertia_kg_m2
    ));
    text.push_str(&format!(
        "[[flexible.unbalance]]\nnode = {}\nmagnitude_kg_m = {}\nphase_deg = {}\n",
        node(2),
        rotor.mass_kg * rotor.eccentricity_m,
        rotor.eccentricity_phase_deg
    ));
    for (i, plane) in [(1, a), (3, b)] {
        text.push_str(&format!(
            "[[flexible.amb]]\nnode = {}\nstiffness_xx_n_per_m = {}\n\
             damping_xx_n_s_per_m = {}\n",
            node(i),
            plane.amb.stiffness_n_per_m,
            plane.amb.damping_n_s_per_m
        ));
    }
    for (name, i, plane) in [("a", 0, a), ("b", 4, b)] {
        text.push_str(&format!(
            "[flexible.{name}]\nnode = {}\n[flexible.{name}.buffer]\n\
             stiffness_n_per_m = {}\ndamping_n_s_per_m = {}\n",
            node(i),
            plane.buffer.stiffness_n_per_m,
            plane.buffer.damping_n_s_per_m
        ));
    }
    let flexible = ProblemDoc::from_text(&text, "stiff twin")
        .unwrap()
        .resolve()
        .unwrap();
    (rigid, flexible)
}

#[test]
fn a_stiff_flexible_rotor_drops_as_the_two_plane_rigid_rotor() {
    // No fixed-interface mode of the stiff shaft lies below the cutoff, so the reduced rotor
    // is its catcher-bearing nodes' static shapes: the rigid body, whose drop the two-plane
    // model integrates in closed form. Each bearing's peaks within 0.5 % and its whirl class
    // alike, at a speed where the drop whirls forward and at one where the rotor rubs.
    for rpm in ["20000", "8000"] {
        let speed = format!("rotor.speed_rpm = {rpm}");
        let sets = [speed.as_str(), "simulation.duration_s = 0.03"];
        let (rigid, flexible) = two_plane_and_its_twin(&sets, &STIFF);
        let ours = rotordrop::measure::simulate(&flexible, false)
            .unwrap()
            .metrics;
        let theirs = rotordrop::measure::simulate(&rigid, false).unwrap().metrics;
        assert_eq!(ours.bearings.len(), 2);
        for (o, t) in ours.bearings.iter().zip(&theirs.bearings) {
            assert_eq!(o.plane, t.plane);
            let (o, t) = (&o.metrics, &t.metrics);
            for (name, a, b) in [
                ("peak", o.peak_contact_force_n, t.peak_contact_force_n),
                ("first impact", o.first_impact_peak_n, t.first_impact_peak_n),
                (
                    "rotor-sleeve",
                    o.peak_rotor_sleeve_force_n,
                    t.peak_rotor_sleeve_force_n,
                ),
            ] {
                eprintln!("{rpm} rpm, {name}: {a} N against {b} N");
                assert!(
                    (a - b).abs() <= 5e-3 * b.max(1.0),
                    "{rpm} rpm, {name}: {a} N against {b} N"
                );
            }
            assert_eq!(o.whirl_class, t.whirl_class, "{rpm} rpm");
        }
    }
}

#[test]
fn a_flexible_drop_closes_its_energy_account() {
    // problems/two-plane.toml's rotor on a slender steel shaft, its bending modes retained:
    // energy in (the drop's mechanical energy, the unbalance's work) against energy out (the
    // end's mechanical energy, friction, damping, drag) over the drop.
    let shaft = Shaft {
        stiffer: 1.0,
        lighter: 1.0,
        diameter_m: 0.04,
        elements: 2,
    };
    let (_, problem) = two_plane_and_its_twin(&["simulation.duration_s = 0.02"], &shaft);
    let model = FlexibleDropModel::new(&problem, problem.flexible.as_ref().unwrap()).unwrap();
    assert!(model.retained_modes() >= 4, "{}", model.retained_modes());
    let metrics = rotordrop::measure::simulate(&problem, false)
        .unwrap()
        .metrics;
    let energy = &metrics.energy;
    let dissipated = energy.friction_j
        + energy.contact_damping_j
        + energy.buffer_damping_j
        + energy.drag_j
        + energy.support_damping_j
        + energy.brake_j;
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
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/flexible.toml");
    let mut rows = Vec::new();
    for cutoff in [0.0, 500.0, 1000.0, 2000.0, 3000.0, 4000.0] {
        let mut doc = ProblemDoc::load(&path).unwrap();
        doc.set_f64("simulation.duration_s", 0.02, "test").unwrap();
        doc.set_f64("flexible.drop_cutoff_hz", cutoff, "test")
            .unwrap();
        let problem = doc.resolve().unwrap();
        let machine = problem.flexible.as_ref().unwrap();
        let retained = FlexibleDropModel::new(&problem, machine)
            .unwrap()
            .retained_modes();
        let m = rotordrop::measure::simulate(&problem, false)
            .unwrap()
            .metrics;
        let peaks: Vec<f64> = m
            .bearings
            .iter()
            .map(|b| b.metrics.peak_contact_force_n)
            .collect();
        eprintln!(
            "{cutoff} Hz, {retained} modes: peaks {peaks:.2?} N, {} RHS",
            m.rhs_evaluations
        );
        rows.push((cutoff, peaks));
    }
    let finest = &rows.last().unwrap().1;
    let at = |hz: f64| &rows.iter().find(|r| r.0 == hz).unwrap().1;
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
