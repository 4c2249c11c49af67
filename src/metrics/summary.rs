//! The command line's summary of a drop's metrics, one aligned table per bearing plane.

use super::{fatigue_drops_text, Metrics};
use crate::problem::keys::{BUFFER_DAMPING, BUFFER_STIFFNESS};
use crate::problem::{label, Problem};
use crate::table::{self, Layout};

/// A short human-readable table of a drop's metrics, with units.
pub fn summary_table(problem: &Problem, m: &Metrics) -> String {
    let (Some(planes), Some(layout)) = (problem.plane_problems(), problem.plane_layout()) else {
        return table(problem, m, "drop");
    };
    if m.bearings.len() != 2 {
        return table(problem, m, "drop");
    }
    let mut out = table(problem, m, "worst over the bearings of the drop");
    for ((b, plane), (position, _)) in m.bearings.iter().zip(planes).zip(layout) {
        out.push_str(&table(
            &plane,
            &b.metrics,
            &format!(
                "bearing {} (catcher bearing at {} m), drop",
                b.plane.to_uppercase(),
                crate::problem::compact_number(position)
            ),
        ));
    }
    out
}

/// A row of the table: what it shows and its value with units.
type Row = (String, String);

/// One summary table of figures `m` of a drop of the planar machine `problem` (or, with its
/// `two_plane`, of the worst over its bearings), under the heading `title`.
fn table(problem: &Problem, m: &Metrics, title: &str) -> String {
    let mut rows: Vec<Vec<String>> = setting_rows(problem)
        .into_iter()
        .chain(load_rows(problem, m))
        .chain(motion_rows(m))
        .chain(energy_rows(m))
        .chain(shaft_rows(m))
        .chain([integration_row(m)])
        .map(|(k, v)| vec![k, v])
        .collect();
    if m.warnings.is_empty() {
        rows.push(vec!["validity warnings".into(), "none".into()]);
    }
    let mut out = format!("{title} of {:.3} s\n", m.duration_s);
    out.push_str(&table::aligned(
        &rows,
        Layout {
            indent: "  ",
            gap: "  ",
            min_width: 0,
        },
    ));
    for w in &m.warnings {
        out.push_str(&format!("  WARNING: {}\n", w.message));
    }
    out
}

/// The design and the speed the drop is run at.
fn setting_rows(problem: &Problem) -> Vec<Row> {
    let buffer = match problem.on_two_planes() {
        true => "per bearing below".into(),
        false => match problem.model.buffer {
            crate::problem::BufferKind::Elastic => format!(
                "{} / {}",
                label::value_of(BUFFER_STIFFNESS, problem.buffer.stiffness_n_per_m),
                label::value_of(BUFFER_DAMPING, problem.buffer.damping_n_s_per_m)
            ),
            crate::problem::BufferKind::None => "no buffer".into(),
        },
    };
    vec![
        ("buffer K_f / C_f".into(), buffer),
        (
            "initial speed".into(),
            format!("{:.0} rpm", problem.rotor.speed_rpm),
        ),
    ]
}

/// The loads on the catcher bearing: the contact force, the balls' loads and stresses and
/// the race's fatigue.
fn load_rows(problem: &Problem, m: &Metrics) -> Vec<Row> {
    vec![
        (
            "peak CB contact force".into(),
            format!(
                "{:.1} N at {:.2} ms",
                m.peak_contact_force_n,
                m.peak_contact_force_time_s * 1e3
            ),
        ),
        (
            "first-impact peak".into(),
            format!("{:.1} N", m.first_impact_peak_n),
        ),
        (
            "peak load per bearing".into(),
            format!(
                "{:.1} N (C_0 {:.0} N, overloaded: {})",
                m.peak_load_per_bearing_n,
                problem.catcher_bearing.static_load_rating_n,
                yes_no(m.cb_overloaded)
            ),
        ),
        (
            "most loaded ball, contact stress".into(),
            format!(
                "{:.1} N, {:.2} GPa inner / {:.2} GPa outer race",
                m.max_ball_load_n,
                m.max_inner_race_stress_pa * 1e-9,
                m.max_outer_race_stress_pa * 1e-9
            ),
        ),
        (
            "race fatigue (ISO 281 L10, Miner)".into(),
            match (m.fatigue_damage, m.drops_to_failure) {
                (Some(d), Some(n)) => format!(
                    "{:.0} race revolutions, {d:.3e} of the life, {}; wear, heat and whirl \
                     limit touch-down bearings first",
                    m.race_revolutions,
                    fatigue_drops_text(n)
                ),
                (Some(_), None) => format!("{:.0} race revolutions, no damage", m.race_revolutions),
                (None, _) => format!(
                    "{:.0} race revolutions; not estimated without \
                     catcher_bearing.dynamic_load_rating_n",
                    m.race_revolutions
                ),
            },
        ),
    ]
}

/// How the rotor moved: collisions, orbits, impacts, penetrations and whirl.
fn motion_rows(m: &Metrics) -> Vec<Row> {
    vec![
        (
            "rotor-sleeve collisions".into(),
            format!(
                "{} (peak {:.1} N)",
                m.rotor_sleeve_collisions, m.peak_rotor_sleeve_force_n
            ),
        ),
        (
            "max rotor / sleeve radius".into(),
            format!(
                "{:.1} / {:.1} µm",
                m.max_rotor_radius_m * 1e6,
                m.max_sleeve_radius_m * 1e6
            ),
        ),
        (
            "rotor radius / AMB gap".into(),
            format!("{:.3}", m.rotor_radius_over_air_gap),
        ),
        (
            "impacts, contact fraction".into(),
            format!("{}, {:.3}", m.impacts, m.contact_fraction),
        ),
        (
            "max penetration race / buffer".into(),
            format!(
                "{:.2} / {:.2} µm (out of range: {})",
                m.max_penetration_m * 1e6,
                m.max_rotor_sleeve_penetration_m * 1e6,
                yes_no(m.contact_out_of_range)
            ),
        ),
        (
            "whirl".into(),
            format!(
                "{} (ratio {:.3}, {:.2} rev)",
                m.whirl_class.words(),
                m.whirl_ratio,
                m.whirl_revolutions
            ),
        ),
        ("pre-drop contact".into(), yes_no(m.pre_drop_contact).into()),
    ]
}

/// Where the energy went: its balance, the heat, the spin-down and the final spins.
fn energy_rows(m: &Metrics) -> Vec<Row> {
    vec![
        (
            "energy at drop / end".into(),
            format!(
                "{:.2} / {:.2} J (balance error {} J)",
                m.energy.initial_j,
                m.energy.final_j,
                label::format_number(m.energy.balance_error_j)
            ),
        ),
        (
            "temperature rise race / sleeve".into(),
            format!(
                "{:.3} / {:.3} K (clearance left c {:.2} µm, internal {:.3} µm)",
                m.max_race_temperature_rise_k,
                m.max_sleeve_temperature_rise_k,
                m.min_race_clearance_m * 1e6,
                m.min_internal_clearance_m * 1e6
            ),
        ),
        (
            "spin-down to rest".into(),
            m.spin_down_time_s.map_or("not simulated".into(), |t| {
                format!(
                    "{t:.2} s, whirl onset {}",
                    m.whirl_onset_s
                        .map_or("none".into(), |w| format!("at {w:.3} s"))
                )
            }),
        ),
        (
            "dissipated".into(),
            format!(
                "friction {:.3} J, contact damping {:.3} J, buffer damping {:.3} J, drag \
                 {:.3} J, support damping {:.3} J, brake {:.3} J",
                m.energy.friction_j,
                m.energy.contact_damping_j,
                m.energy.buffer_damping_j,
                m.energy.drag_j,
                m.energy.support_damping_j,
                m.energy.brake_j
            ),
        ),
        (
            "final spin rotor / race".into(),
            format!(
                "{:.0} / {:.0} rpm",
                m.final_rotor_speed_rad_per_s * 30.0 / std::f64::consts::PI,
                m.final_race_speed_rad_per_s * 30.0 / std::f64::consts::PI
            ),
        ),
    ]
}

/// A flexible rotor's shaft: each disc's largest deflection and the largest bending stress;
/// none for a rigid rotor.
fn shaft_rows(m: &Metrics) -> Vec<Row> {
    let Some(shaft) = &m.shaft else {
        return Vec::new();
    };
    let discs = if shaft.discs.is_empty() {
        "no discs".to_string()
    } else {
        shaft
            .discs
            .iter()
            .map(|d| format!("node {} {:.1} µm", d.node, d.max_deflection_m * 1e6))
            .collect::<Vec<_>>()
            .join(", ")
    };
    vec![
        ("disc deflection from CB line".into(), discs),
        (
            "shaft bending stress".into(),
            format!(
                "{:.2} MPa at node {}",
                shaft.max_bending_stress_pa * 1e-6,
                shaft.max_bending_stress_node
            ),
        ),
    ]
}

/// What the integration cost.
fn integration_row(m: &Metrics) -> Row {
    (
        "integration".into(),
        format!(
            "{} accepted, {} rejected, {} RHS, {:.1} ms",
            m.steps_accepted,
            m.steps_rejected,
            m.rhs_evaluations,
            m.wall_time_s * 1e3
        ),
    )
}

/// A flag as the table shows it, a set one in capitals to stand out.
fn yes_no(b: bool) -> &'static str {
    if b {
        "YES"
    } else {
        "no"
    }
}
