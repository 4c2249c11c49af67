//! The study machine's bearing planes as a report shows them: each plane's catcher-bearing
//! clearance and AMB air gap, and the statics of its share of the rotor on the buffer.

use crate::study::Study;

/// One bearing plane of the study's machine.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneView {
    /// The plane's name ("A", "B") on a two-plane rotor; `None` for the planar model's one.
    pub name: Option<&'static str>,
    /// Catcher-bearing clearance `c` (m).
    pub race_clearance_m: f64,
    /// AMB air gap (m).
    pub air_gap_m: f64,
    /// Share of the rotor's weight the plane's catcher bearing carries at rest (1 for the
    /// planar model).
    pub rest_share: f64,
    /// The buffer stiffness below which statics alone bring the rotor onto the sleeve after
    /// the drop: `m g / s` of the plane's share of the rotor (N/m).
    pub statics_stiffness_n_per_m: f64,
}

/// The bearing planes of `study`'s machine, in the order of a drop's `metrics.bearings`.
pub fn planes(study: &Study) -> Vec<PlaneView> {
    let base = &study.base;
    let g = base.model.gravity_m_per_s2;
    match (base.plane_problems(), base.plane_layout()) {
        (Some(planes), Some(layout)) => planes
            .iter()
            .zip(layout)
            .enumerate()
            .map(|(k, (plane, (_, rest_share)))| PlaneView {
                name: Some(["A", "B"][k]),
                race_clearance_m: plane.sleeve.race_clearance_m,
                air_gap_m: plane.amb.air_gap_m,
                rest_share,
                statics_stiffness_n_per_m: plane.rotor.mass_kg * g / plane.buffer.rotor_clearance_m,
            })
            .collect(),
        _ => vec![PlaneView {
            name: None,
            race_clearance_m: base.sleeve.race_clearance_m,
            air_gap_m: base.amb.air_gap_m,
            rest_share: 1.0,
            statics_stiffness_n_per_m: base.rotor.mass_kg * g / base.buffer.rotor_clearance_m,
        }],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::ProblemDoc;

    fn study(file: &str) -> Study {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
        Study::from_doc(ProblemDoc::load(&path).unwrap()).unwrap()
    }

    #[test]
    fn two_plane_statics_share_the_rotor_weight_between_the_planes() {
        let planar = planes(&study("problems/paper.toml"));
        let two = planes(&study("problems/two-plane-paper.toml"));
        assert_eq!(planar.len(), 1);
        assert_eq!(two.len(), 2);
        // The lever rule: the two bearings carry the whole weight at rest.
        let shares: f64 = two.iter().map(|p| p.rest_share).sum();
        assert!((shares - 1.0).abs() < 1e-12, "{shares}");
        // m g / s of the whole rotor, as it is for a rotor on one plane.
        let p = &planar[0];
        let s = study("problems/paper.toml");
        let expected =
            s.base.rotor.mass_kg * s.base.model.gravity_m_per_s2 / s.base.buffer.rotor_clearance_m;
        assert_eq!(p.statics_stiffness_n_per_m, expected);
    }
}
