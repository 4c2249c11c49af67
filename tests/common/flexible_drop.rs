//! The measured figures of the flexible rotor's checks, computed in one place: the tests in
//! `tests/integration/flexible.rs` assert on them, and the validation document's `flexible`
//! block is generated from them, so a documented number and its test cannot come from
//! different code.
//!
//! It depends only on the `rotordrop` crate, its dependencies and std, so that it can be
//! included by path from outside `tests/`.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use rotordrop::metrics::{Metrics, WhirlClass};
use rotordrop::model::energy::Energy;
use rotordrop::model::flexible::{
    damped_modes, problem_modes, rotor_system, FlexibleDropModel, Mode, Whirl,
};
use rotordrop::problem::{Problem, ProblemDoc};

/// A file of `tests/data/ross`: ROSS's saved rotors, their modes by ROSS, and problems on them.
pub fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/ross")
        .join(name)
}

/// Problem file `name` (in `tests/data/ross`) resolved with `sets` applied.
pub fn resolved(name: &str, sets: &[&str]) -> Problem {
    let mut doc = ProblemDoc::load(&data(name)).unwrap();
    for set in sets {
        doc.set_assignment(set).unwrap();
    }
    doc.resolve().unwrap()
}

/// The modes of problem file `name` (in `tests/data/ross`) at `speed` (rad/s), with `sets`
/// applied: its rotor's on its AMBs and seals, `modes`'s first table (not the second, with the
/// sleeves, which these comparisons do not read).
pub fn modes_at(name: &str, speed: f64, sets: &[&str]) -> rotordrop::Result<Vec<Mode>> {
    let mut doc = ProblemDoc::load(&data(name))?;
    doc.set_f64(
        "rotor.speed_rpm",
        speed * 30.0 / std::f64::consts::PI,
        "test",
    )?;
    for set in sets {
        doc.set_assignment(set)?;
    }
    let problem = doc.resolve()?;
    let Some(machine) = &problem.flexible else {
        return Ok(problem_modes(&problem)?.modes);
    };
    let spin = problem.spin_speed_rad_per_s();
    damped_modes(&rotor_system(&machine.rotor, spin), spin)
}

/// One of ROSS's modes: `|lambda|` and the damped frequency (Hz), and ROSS's whirl label.
pub type RossMode = (f64, f64, String);

/// ROSS's modes in `file` at `speed` as `(wn, wd, whirl)`, its axial and torsional modes
/// (`None`) left out, in ascending `wd`.
pub fn ross_modes(file: &str, rotor: Option<&str>, speed: &str) -> Vec<RossMode> {
    let text = std::fs::read_to_string(data(file)).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let at = match rotor {
        Some(rotor) => &json[rotor][speed],
        None => &json[speed],
    };
    let mut modes: Vec<RossMode> = at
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

/// ROSS's whirl label as a [`Whirl`].
pub fn ross_whirl(name: &str) -> Whirl {
    match name {
        "Forward" => Whirl::Forward,
        "Backward" => Whirl::Backward,
        _ => Whirl::Mixed,
    }
}

/// The largest relative error of `ours` against ROSS's modes taken in order, both their
/// `|lambda|` and their damped frequency.
pub fn largest_error(ours: &[Mode], ross: &[RossMode]) -> f64 {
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

/// One of ROSS's example rotors on its bearings, as ROSS saved it and its modes.
pub struct RossRotor {
    /// ROSS's modes file in `tests/data/ross`.
    pub modes_file: &'static str,
    /// The rotor's entry in that file, when it holds more than one.
    pub entry: Option<&'static str>,
    /// The problem file that reads the rotor's ROSS file.
    pub problem: &'static str,
    /// The speeds ROSS computed its modes at (rad/s, as the file's keys).
    pub speeds: &'static [&'static str],
}

/// ROSS's `rotor_example()` on its unequal bearings (`k_xx` 1e6, `k_yy` 8e5 N/m).
pub const ROSS_UNEQUAL: RossRotor = RossRotor {
    modes_file: "modes.json",
    entry: Some("rotor_example"),
    problem: "rotor-example.problem.toml",
    speeds: &["0.0", "1000.0"],
};

/// ROSS's `rotor_example()` on isotropic damped bearings (1e6 N/m, 200 N s/m).
pub const ROSS_ISOTROPIC: RossRotor = RossRotor {
    modes_file: "isotropic_modes.json",
    entry: None,
    problem: "rotor-isotropic.problem.toml",
    speeds: &["0.0", "500.0", "1000.0", "2000.0"],
};

/// ROSS's `rotor_example()` file with its bearings replaced by the problem file's AMBs, those
/// of [`ROSS_ISOTROPIC`]: ROSS's modes of that rotor.
pub const ROSS_OWN_AMBS: RossRotor = RossRotor {
    problem: "rotor-example-own-ambs.problem.toml",
    ..ROSS_ISOTROPIC
};

/// ROSS's `compressor_example()` on isotropic damped bearings (1e8 N/m, 1e5 N s/m) with its
/// twelve seals, their coefficients given at speeds.
pub const ROSS_SEALS: RossRotor = RossRotor {
    modes_file: "compressor_seals_modes.json",
    entry: Some("seals"),
    problem: "compressor-seals.problem.toml",
    speeds: &["500.0", "1000.0"],
};

/// [`ROSS_SEALS`] with each seal's coefficients fixed at their 1000 rad/s values.
pub const ROSS_SEALS_FIXED: RossRotor = RossRotor {
    entry: Some("fixed"),
    problem: "compressor-seals-fixed.problem.toml",
    speeds: &["1000.0"],
    ..ROSS_SEALS
};

/// ROSS's `compressor_example()` on its own bearings, cross-coupled and given at speeds, with
/// its seals.
pub const ROSS_COMPRESSOR: RossRotor = RossRotor {
    entry: Some("own"),
    problem: "compressor-example.problem.toml",
    speeds: &["1000.0"],
    ..ROSS_SEALS
};

/// rotordrop's modes of a ROSS rotor at one speed beside ROSS's.
pub struct RossComparison {
    /// The speed (rad/s).
    pub speed: f64,
    /// rotordrop's modes, ascending.
    pub ours: Vec<Mode>,
    /// ROSS's lateral modes, ascending.
    pub ross: Vec<RossMode>,
    /// [`largest_error`] of the two.
    pub error: f64,
}

impl RossComparison {
    /// The modes compared: ROSS's lateral modes, each beside one of rotordrop's.
    pub fn compared(&self) -> usize {
        self.ross.len().min(self.ours.len())
    }

    /// How many of the compared modes rotordrop and ROSS give the same whirl label.
    pub fn same_whirl(&self) -> usize {
        self.ross
            .iter()
            .zip(&self.ours)
            .filter(|((_, _, whirl), mode)| ross_whirl(whirl) == mode.whirl)
            .count()
    }
}

/// rotordrop's modes of `rotor` against ROSS's at each of its speeds.
pub fn ross_comparison(rotor: &RossRotor) -> Vec<RossComparison> {
    rotor
        .speeds
        .iter()
        .map(|&speed| {
            let ross = ross_modes(rotor.modes_file, rotor.entry, speed);
            let speed: f64 = speed.parse().unwrap();
            let ours = modes_at(rotor.problem, speed, &[]).unwrap();
            let error = largest_error(&ours, &ross);
            RossComparison {
                speed,
                ours,
                ross,
                error,
            }
        })
        .collect()
}

/// A shaft of steel (211 GPa, 81.2 GPa, 7810 kg/m^3) with its moduli times `stiffer`, its
/// density times `lighter` and diameter `diameter_m`.
pub struct Shaft {
    pub stiffer: f64,
    pub lighter: f64,
    pub diameter_m: f64,
    pub elements: usize,
}

/// The shaft of [`two_plane_and_its_twin`] for the stiff-shaft limit.
pub const STIFF: Shaft = Shaft {
    stiffer: 1e6,
    lighter: 1e-12,
    diameter_m: 0.08,
    elements: 1,
};

/// The shaft of [`energy_account`]: slender steel, its bending modes retained.
pub const SLENDER: Shaft = Shaft {
    stiffer: 1.0,
    lighter: 1.0,
    diameter_m: 0.04,
    elements: 2,
};

/// `problems/two-plane.toml` with `sets`, and its rotor as a flexible one: a disc with the
/// rigid rotor's mass and inertias at its mass centre on `shaft`, each length between the
/// catcher bearings, the AMBs and the mass centre cut into `shaft.elements`, the static
/// unbalance at the disc (the couple unbalance, which a point unbalance does not make, set
/// to 0 in both).
pub fn two_plane_and_its_twin(sets: &[&str], shaft: &Shaft) -> (Problem, Problem) {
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

/// The speeds of the stiff-shaft limit (rpm): one where the drop whirls forward and one where
/// the rotor rubs.
pub const STIFF_SPEEDS_RPM: [f64; 2] = [20000.0, 8000.0];

/// The length of the stiff-shaft limit's drops (s).
pub const STIFF_DROP_S: f64 = 0.03;

/// One bearing plane of the stiff-shaft limit: the flexible rotor's figures beside the
/// two-plane rigid rotor's.
pub struct StiffPlane {
    /// The plane's name.
    pub plane: String,
    /// `(name, flexible, rigid)` for the peak, the first impact's peak and the rotor - sleeve
    /// peak (N).
    pub peaks: [(&'static str, f64, f64); 3],
    /// The whirl classes, flexible and rigid.
    pub classes: (WhirlClass, WhirlClass),
}

/// The stiff-shaft limit at one speed.
pub struct StiffLimit {
    /// The speed (rpm).
    pub rpm: f64,
    /// Fixed-interface modes the flexible drop retained.
    pub retained_modes: usize,
    /// Each plane, in the order of the drops' `bearings` (the rigid rotor's beside it).
    pub planes: Vec<StiffPlane>,
}

/// `problems/two-plane.toml` and its rotor on the [`STIFF`] shaft dropped at `rpm` for
/// [`STIFF_DROP_S`].
pub fn stiff_shaft_limit(rpm: f64) -> StiffLimit {
    let speed = format!("rotor.speed_rpm = {rpm}");
    let duration = format!("simulation.duration_s = {STIFF_DROP_S}");
    let (rigid, flexible) = two_plane_and_its_twin(&[&speed, &duration], &STIFF);
    let retained_modes = FlexibleDropModel::new(&flexible, flexible.flexible.as_ref().unwrap())
        .unwrap()
        .retained_modes();
    let ours = rotordrop::measure::simulate(&flexible, false)
        .unwrap()
        .metrics;
    let theirs = rotordrop::measure::simulate(&rigid, false).unwrap().metrics;
    assert_eq!(ours.bearings.len(), theirs.bearings.len());
    let planes = ours
        .bearings
        .iter()
        .zip(&theirs.bearings)
        .map(|(o, t)| {
            assert_eq!(o.plane, t.plane);
            let plane = o.plane.clone();
            let (o, t) = (&o.metrics, &t.metrics);
            StiffPlane {
                plane,
                peaks: [
                    ("peak", o.peak_contact_force_n, t.peak_contact_force_n),
                    ("first impact", o.first_impact_peak_n, t.first_impact_peak_n),
                    (
                        "rotor-sleeve",
                        o.peak_rotor_sleeve_force_n,
                        t.peak_rotor_sleeve_force_n,
                    ),
                ],
                classes: (o.whirl_class, t.whirl_class),
            }
        })
        .collect();
    StiffLimit {
        rpm,
        retained_modes,
        planes,
    }
}

/// The energy account of a flexible drop: the rotor and its bending modes.
pub struct FlexibleEnergy {
    /// Fixed-interface modes retained.
    pub retained_modes: usize,
    /// The drop's length (s).
    pub duration_s: f64,
    /// The account.
    pub energy: Energy,
}

impl FlexibleEnergy {
    /// Everything dissipated (J).
    pub fn dissipated_j(&self) -> f64 {
        let e = &self.energy;
        e.friction_j
            + e.contact_damping_j
            + e.buffer_damping_j
            + e.drag_j
            + e.support_damping_j
            + e.brake_j
    }
}

/// `problems/two-plane.toml`'s rotor on the [`SLENDER`] steel shaft dropped for 0.02 s, its
/// energy account.
pub fn energy_account() -> FlexibleEnergy {
    let duration_s = 0.02;
    let (_, problem) = two_plane_and_its_twin(
        &[&format!("simulation.duration_s = {duration_s}")],
        &SLENDER,
    );
    let model = FlexibleDropModel::new(&problem, problem.flexible.as_ref().unwrap()).unwrap();
    let metrics = rotordrop::measure::simulate(&problem, false)
        .unwrap()
        .metrics;
    FlexibleEnergy {
        retained_modes: model.retained_modes(),
        duration_s,
        energy: metrics.energy,
    }
}

/// The cutoffs of [`cutoff_convergence`] (Hz): none (the rigid rotor of the same mass and
/// inertias) to 4000 Hz.
pub const CUTOFFS_HZ: [f64; 6] = [0.0, 500.0, 1000.0, 2000.0, 3000.0, 4000.0];

/// The length of the convergence drops (s): both planes' first impacts and rebounds.
pub const CONVERGENCE_DROP_S: f64 = 0.02;

/// One reduction of `problems/flexible.toml`'s drop.
#[derive(Debug)]
pub struct CutoffRow {
    /// `flexible.drop_cutoff_hz` (Hz).
    pub cutoff_hz: f64,
    /// Fixed-interface modes retained.
    pub retained_modes: usize,
    /// Each bearing's peak contact force (N), in the order of `bearings`.
    pub peaks: Vec<f64>,
    /// Right-hand-side evaluations of the drop.
    pub rhs_evaluations: u64,
}

/// `problems/flexible.toml`'s first [`CONVERGENCE_DROP_S`] at each of [`CUTOFFS_HZ`].
pub fn cutoff_convergence() -> Vec<CutoffRow> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/flexible.toml");
    CUTOFFS_HZ
        .iter()
        .map(|&cutoff_hz| {
            let mut doc = ProblemDoc::load(&path).unwrap();
            doc.set_f64("simulation.duration_s", CONVERGENCE_DROP_S, "test")
                .unwrap();
            doc.set_f64("flexible.drop_cutoff_hz", cutoff_hz, "test")
                .unwrap();
            let problem = doc.resolve().unwrap();
            let machine = problem.flexible.as_ref().unwrap();
            let retained_modes = FlexibleDropModel::new(&problem, machine)
                .unwrap()
                .retained_modes();
            let m: Metrics = rotordrop::measure::simulate(&problem, false)
                .unwrap()
                .metrics;
            CutoffRow {
                cutoff_hz,
                retained_modes,
                peaks: m
                    .bearings
                    .iter()
                    .map(|b| b.metrics.peak_contact_force_n)
                    .collect(),
                rhs_evaluations: m.rhs_evaluations,
            }
        })
        .collect()
}
