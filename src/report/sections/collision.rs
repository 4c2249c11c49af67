//! The rotor-sleeve collision section: its maps and the statics that bound it.

use super::maps::maps;

use crate::report::{format_number, Section};
use crate::study::{planes, OptimiseReport, Study, SweepGrid};
use crate::Result;

pub(in crate::report) fn collision_section(
    study: &Study,
    optimum: &OptimiseReport,
    grid: Option<&SweepGrid>,
    paper: bool,
) -> Result<Section> {
    let figures = match grid {
        Some(g) => maps(
            study,
            optimum,
            g,
            |r| r.peak_rotor_sleeve_force_n,
            "Rotor-sleeve collision force",
            "peak rotor-sleeve force F_nr (N)",
            Some("0: no rotor-sleeve contact"),
            "collision-map",
            paper,
        )?,
        None => vec![],
    };
    Ok(Section {
        heading: "Rotor-sleeve collisions".into(),
        paragraphs: vec![collision_statics(study)],
        tables: vec![],
        figures,
        warnings: vec![],
    })
}

/// The buffer stiffness below which statics alone bring the rotor onto the sleeve after the
/// drop, of each bearing plane's share of the rotor.
fn collision_statics(study: &Study) -> String {
    let least = match planes(study).as_slice() {
        [one] if one.name.is_none() => format!(
            "K_f < m_r g / s = {} N/m",
            format_number(one.statics_stiffness_n_per_m)
        ),
        several => several
            .iter()
            .map(|plane| {
                format!(
                    "K_f < m_r g / s = {} N/m at bearing {} (it carries {} % of the rotor at rest)",
                    format_number(plane.statics_stiffness_n_per_m),
                    plane.name.unwrap_or_default(),
                    format_number(100.0 * plane.rest_share)
                )
            })
            .collect::<Vec<_>>()
            .join(", and "),
    };
    format!(
        "Statics alone bring the rotor onto the sleeve after the drop when {least}; light \
         damping adds the dynamic overshoot."
    )
}
