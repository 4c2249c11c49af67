//! The typed row of a sweep's results file: one struct, written and read by serde, whose
//! fields are the file's columns after `case_id`, the axis values and `scenario`.
//!
//! The metric columns are built from [`Metrics`] field by field, so renaming a metric breaks
//! the build here, and renaming a column breaks the test that pins the columns: no column can
//! go silently empty.

use serde::{Deserialize, Serialize};

use super::evaluate::ScenarioResult;
use crate::metrics::{Metrics, WhirlClass};
use crate::objective::{CONSTRAINTS, DISC_CLEARANCE};

/// One sweep case's result: the drop's objective, its metrics (empty when the drop failed) and
/// each constraint's margin. The field order is the column order of the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepRow {
    /// The drop's objective (the failure penalty when it failed).
    pub objective: f64,
    /// Every hard constraint holds.
    pub feasible: bool,
    /// Why the drop failed, on one line; empty when it did not.
    pub failure: Option<String>,
    /// See [`Metrics::peak_contact_force_n`] (N).
    pub peak_contact_force_n: Option<f64>,
    /// See [`Metrics::peak_contact_force_time_s`] (s).
    pub peak_contact_force_time_s: Option<f64>,
    /// See [`Metrics::first_impact_peak_n`] (N).
    pub first_impact_peak_n: Option<f64>,
    /// See [`Metrics::peak_rotor_sleeve_force_n`] (N).
    pub peak_rotor_sleeve_force_n: Option<f64>,
    /// See [`Metrics::rotor_sleeve_collisions`].
    pub rotor_sleeve_collisions: Option<u32>,
    /// See [`Metrics::max_rotor_radius_m`] (m).
    pub max_rotor_radius_m: Option<f64>,
    /// See [`Metrics::max_sleeve_radius_m`] (m).
    pub max_sleeve_radius_m: Option<f64>,
    /// See [`Metrics::rotor_radius_over_air_gap`].
    pub rotor_radius_over_air_gap: Option<f64>,
    /// See [`Metrics::contact_fraction`].
    pub contact_fraction: Option<f64>,
    /// See [`Metrics::impacts`].
    pub impacts: Option<u32>,
    /// See [`Metrics::max_penetration_m`] (m).
    pub max_penetration_m: Option<f64>,
    /// See [`Metrics::min_rotor_sleeve_gap_m`] (m); empty without a buffer.
    pub min_rotor_sleeve_gap_m: Option<f64>,
    /// See [`Metrics::contact_out_of_range`].
    pub contact_out_of_range: Option<bool>,
    /// See [`Metrics::whirl_class`].
    pub whirl_class: Option<WhirlClass>,
    /// See [`Metrics::whirl_ratio`].
    pub whirl_ratio: Option<f64>,
    /// See [`Metrics::whirl_revolutions`].
    pub whirl_revolutions: Option<f64>,
    /// See [`Metrics::peak_load_per_bearing_n`] (N).
    pub peak_load_per_bearing_n: Option<f64>,
    /// See [`Metrics::cb_overloaded`].
    pub cb_overloaded: Option<bool>,
    /// See [`Metrics::pre_drop_contact`].
    pub pre_drop_contact: Option<bool>,
    /// See [`Metrics::steps_accepted`].
    pub steps_accepted: Option<u64>,
    /// See [`Metrics::steps_rejected`].
    pub steps_rejected: Option<u64>,
    /// See [`Metrics::rhs_evaluations`].
    pub rhs_evaluations: Option<u64>,
    /// See [`Metrics::numerically_uncertain`].
    pub numerically_uncertain: Option<bool>,
    /// Margin of the `collision` constraint.
    pub margin_collision: Option<f64>,
    /// Margin of the `orbit` constraint.
    pub margin_orbit: Option<f64>,
    /// Margin of the `backward_whirl` constraint.
    pub margin_backward_whirl: Option<f64>,
    /// Margin of the `pre_drop_contact` constraint.
    pub margin_pre_drop_contact: Option<f64>,
    /// Margin of the `contact_out_of_range` constraint.
    pub margin_contact_out_of_range: Option<f64>,
    /// Margin of the `cb_overload` constraint.
    pub margin_cb_overload: Option<f64>,
    /// See [`Metrics::max_ball_load_n`] (N).
    pub max_ball_load_n: Option<f64>,
    /// See [`Metrics::max_contact_stress_pa`] (Pa).
    pub max_contact_stress_pa: Option<f64>,
    /// Margin of the `contact_stress` constraint.
    pub margin_contact_stress: Option<f64>,
    /// See [`Metrics::max_race_temperature_rise_k`] (K).
    pub max_race_temperature_rise_k: Option<f64>,
    /// See [`Metrics::max_sleeve_temperature_rise_k`] (K).
    pub max_sleeve_temperature_rise_k: Option<f64>,
    /// See [`Metrics::min_race_clearance_m`] (m).
    pub min_race_clearance_m: Option<f64>,
    /// See [`Metrics::min_internal_clearance_m`] (m).
    pub min_internal_clearance_m: Option<f64>,
    /// Margin of the `temperature_rise` constraint.
    pub margin_temperature_rise: Option<f64>,
    /// See [`Metrics::race_revolutions`].
    pub race_revolutions: Option<f64>,
    /// See [`Metrics::fatigue_damage`]; empty when not estimated.
    pub fatigue_damage: Option<f64>,
    /// See [`Metrics::drops_to_failure`]; empty when not estimated.
    pub drops_to_failure: Option<f64>,
    /// Margin of the `drops_survived` constraint.
    pub margin_drops_survived: Option<f64>,
    /// See [`Metrics::spin_down_time_s`] (s); empty without a spin-down.
    pub spin_down_time_s: Option<f64>,
    /// See [`Metrics::whirl_onset_s`] (s); empty when the rotor never whirls.
    pub whirl_onset_s: Option<f64>,
    /// The kinds of [`Metrics::warnings`], joined by `;`; empty when the drop is within the
    /// model's validity or failed.
    pub warnings: Option<String>,
    /// [`Metrics::peak_contact_force_n`] (N) of bearing plane A; empty for a planar rotor.
    pub bearing_a_peak_contact_force_n: Option<f64>,
    /// [`Metrics::first_impact_peak_n`] (N) of bearing plane A; empty for a planar rotor.
    pub bearing_a_first_impact_peak_n: Option<f64>,
    /// [`Metrics::rotor_sleeve_collisions`] of bearing plane A; empty for a planar rotor.
    pub bearing_a_rotor_sleeve_collisions: Option<u32>,
    /// [`Metrics::min_rotor_sleeve_gap_m`] (m) of bearing plane A; empty for a planar rotor.
    pub bearing_a_min_rotor_sleeve_gap_m: Option<f64>,
    /// [`Metrics::max_rotor_radius_m`] (m) of bearing plane A; empty for a planar rotor.
    pub bearing_a_max_rotor_radius_m: Option<f64>,
    /// [`Metrics::whirl_class`] of bearing plane A; empty for a planar rotor.
    pub bearing_a_whirl_class: Option<WhirlClass>,
    /// [`Metrics::max_contact_stress_pa`] (Pa) of bearing plane A; empty for a planar rotor.
    pub bearing_a_max_contact_stress_pa: Option<f64>,
    /// [`Metrics::max_race_temperature_rise_k`] (K) of bearing plane A; empty for a planar rotor.
    pub bearing_a_max_race_temperature_rise_k: Option<f64>,
    /// [`Metrics::peak_contact_force_n`] (N) of bearing plane B; empty for a planar rotor.
    pub bearing_b_peak_contact_force_n: Option<f64>,
    /// [`Metrics::first_impact_peak_n`] (N) of bearing plane B; empty for a planar rotor.
    pub bearing_b_first_impact_peak_n: Option<f64>,
    /// [`Metrics::rotor_sleeve_collisions`] of bearing plane B; empty for a planar rotor.
    pub bearing_b_rotor_sleeve_collisions: Option<u32>,
    /// [`Metrics::min_rotor_sleeve_gap_m`] (m) of bearing plane B; empty for a planar rotor.
    pub bearing_b_min_rotor_sleeve_gap_m: Option<f64>,
    /// [`Metrics::max_rotor_radius_m`] (m) of bearing plane B; empty for a planar rotor.
    pub bearing_b_max_rotor_radius_m: Option<f64>,
    /// [`Metrics::whirl_class`] of bearing plane B; empty for a planar rotor.
    pub bearing_b_whirl_class: Option<WhirlClass>,
    /// [`Metrics::max_contact_stress_pa`] (Pa) of bearing plane B; empty for a planar rotor.
    pub bearing_b_max_contact_stress_pa: Option<f64>,
    /// [`Metrics::max_race_temperature_rise_k`] (K) of bearing plane B; empty for a planar rotor.
    pub bearing_b_max_race_temperature_rise_k: Option<f64>,
    /// Margin of the `internal_clearance` constraint (after the plane columns: files written
    /// before the constraint keep their column positions).
    pub margin_internal_clearance: Option<f64>,
    /// Margin of the `race_clearance` constraint.
    pub margin_race_clearance: Option<f64>,
    /// Largest deflection of a disc from the catcher-bearing line (m), the largest over the
    /// discs ([`Metrics::shaft`]); empty for a rigid rotor.
    pub max_disc_deflection_m: Option<f64>,
    /// Largest bending stress in the shaft (Pa, [`Metrics::shaft`]); empty for a rigid rotor.
    pub max_bending_stress_pa: Option<f64>,
    /// The disc-clearance constraint's margin; empty unless `objective.disc_clearance_m` is
    /// given for a flexible rotor.
    pub margin_disc_clearance: Option<f64>,
}

/// The cells of one bearing plane's figures; all empty for a plane the drop does not have.
#[derive(Debug, Default)]
struct PlaneCells {
    peak_contact_force_n: Option<f64>,
    first_impact_peak_n: Option<f64>,
    rotor_sleeve_collisions: Option<u32>,
    min_rotor_sleeve_gap_m: Option<f64>,
    max_rotor_radius_m: Option<f64>,
    whirl_class: Option<WhirlClass>,
    max_contact_stress_pa: Option<f64>,
    max_race_temperature_rise_k: Option<f64>,
}

impl PlaneCells {
    fn of(m: Option<&Metrics>) -> Self {
        let Some(m) = m else {
            return PlaneCells::default();
        };
        PlaneCells {
            peak_contact_force_n: finite(m.peak_contact_force_n),
            first_impact_peak_n: finite(m.first_impact_peak_n),
            rotor_sleeve_collisions: Some(m.rotor_sleeve_collisions),
            min_rotor_sleeve_gap_m: m.min_rotor_sleeve_gap_m.and_then(finite),
            max_rotor_radius_m: finite(m.max_rotor_radius_m),
            whirl_class: Some(m.whirl_class),
            max_contact_stress_pa: finite(m.max_contact_stress_pa),
            max_race_temperature_rise_k: finite(m.max_race_temperature_rise_k),
        }
    }
}

/// A float cell: empty when not finite (JSON and CSV have no NaN a reader can rely on).
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl SweepRow {
    /// The row of one drop's result.
    pub fn new(result: &ScenarioResult) -> SweepRow {
        let m: Option<&Metrics> = result.metrics.as_ref();
        let f = |get: fn(&Metrics) -> f64| m.map(get).and_then(finite);
        let margin = |name: &str| result.value.constraints.get(name).copied().and_then(finite);
        let shaft = m.and_then(|m| m.shaft.as_ref());
        let planes = ["a", "b"].map(|name| {
            PlaneCells::of(
                m.and_then(|m| m.bearings.iter().find(|b| b.plane == name))
                    .map(|b| &b.metrics),
            )
        });
        SweepRow {
            objective: result.value.objective,
            feasible: result.value.feasible,
            failure: result
                .failure
                .as_ref()
                .map(|f| f.replace(['\n', '\r'], " ")),
            peak_contact_force_n: f(|m| m.peak_contact_force_n),
            peak_contact_force_time_s: f(|m| m.peak_contact_force_time_s),
            first_impact_peak_n: f(|m| m.first_impact_peak_n),
            peak_rotor_sleeve_force_n: f(|m| m.peak_rotor_sleeve_force_n),
            rotor_sleeve_collisions: m.map(|m| m.rotor_sleeve_collisions),
            max_rotor_radius_m: f(|m| m.max_rotor_radius_m),
            max_sleeve_radius_m: f(|m| m.max_sleeve_radius_m),
            rotor_radius_over_air_gap: f(|m| m.rotor_radius_over_air_gap),
            contact_fraction: f(|m| m.contact_fraction),
            impacts: m.map(|m| m.impacts),
            max_penetration_m: f(|m| m.max_penetration_m),
            min_rotor_sleeve_gap_m: m.and_then(|m| m.min_rotor_sleeve_gap_m).and_then(finite),
            contact_out_of_range: m.map(|m| m.contact_out_of_range),
            whirl_class: m.map(|m| m.whirl_class),
            whirl_ratio: f(|m| m.whirl_ratio),
            whirl_revolutions: f(|m| m.whirl_revolutions),
            peak_load_per_bearing_n: f(|m| m.peak_load_per_bearing_n),
            cb_overloaded: m.map(|m| m.cb_overloaded),
            pre_drop_contact: m.map(|m| m.pre_drop_contact),
            steps_accepted: m.map(|m| m.steps_accepted),
            steps_rejected: m.map(|m| m.steps_rejected),
            rhs_evaluations: m.map(|m| m.rhs_evaluations),
            numerically_uncertain: m.map(|m| m.numerically_uncertain),
            margin_collision: margin(CONSTRAINTS[0]),
            margin_orbit: margin(CONSTRAINTS[1]),
            margin_backward_whirl: margin(CONSTRAINTS[2]),
            margin_pre_drop_contact: margin(CONSTRAINTS[3]),
            margin_contact_out_of_range: margin(CONSTRAINTS[4]),
            margin_cb_overload: margin(CONSTRAINTS[5]),
            max_ball_load_n: f(|m| m.max_ball_load_n),
            max_contact_stress_pa: f(|m| m.max_contact_stress_pa),
            margin_contact_stress: margin(CONSTRAINTS[6]),
            max_race_temperature_rise_k: f(|m| m.max_race_temperature_rise_k),
            max_sleeve_temperature_rise_k: f(|m| m.max_sleeve_temperature_rise_k),
            min_race_clearance_m: f(|m| m.min_race_clearance_m),
            min_internal_clearance_m: f(|m| m.min_internal_clearance_m),
            margin_temperature_rise: margin(CONSTRAINTS[7]),
            race_revolutions: f(|m| m.race_revolutions),
            fatigue_damage: m.and_then(|m| m.fatigue_damage).and_then(finite),
            drops_to_failure: m.and_then(|m| m.drops_to_failure).and_then(finite),
            margin_drops_survived: margin(CONSTRAINTS[8]),
            spin_down_time_s: m.and_then(|m| m.spin_down_time_s).and_then(finite),
            whirl_onset_s: m.and_then(|m| m.whirl_onset_s).and_then(finite),
            warnings: m.map(|m| {
                m.warnings
                    .iter()
                    .map(|w| w.kind.as_str())
                    .collect::<Vec<_>>()
                    .join(";")
            }),
            bearing_a_peak_contact_force_n: planes[0].peak_contact_force_n,
            bearing_a_first_impact_peak_n: planes[0].first_impact_peak_n,
            bearing_a_rotor_sleeve_collisions: planes[0].rotor_sleeve_collisions,
            bearing_a_min_rotor_sleeve_gap_m: planes[0].min_rotor_sleeve_gap_m,
            bearing_a_max_rotor_radius_m: planes[0].max_rotor_radius_m,
            bearing_a_whirl_class: planes[0].whirl_class,
            bearing_a_max_contact_stress_pa: planes[0].max_contact_stress_pa,
            bearing_a_max_race_temperature_rise_k: planes[0].max_race_temperature_rise_k,
            bearing_b_peak_contact_force_n: planes[1].peak_contact_force_n,
            bearing_b_first_impact_peak_n: planes[1].first_impact_peak_n,
            bearing_b_rotor_sleeve_collisions: planes[1].rotor_sleeve_collisions,
            bearing_b_min_rotor_sleeve_gap_m: planes[1].min_rotor_sleeve_gap_m,
            bearing_b_max_rotor_radius_m: planes[1].max_rotor_radius_m,
            bearing_b_whirl_class: planes[1].whirl_class,
            bearing_b_max_contact_stress_pa: planes[1].max_contact_stress_pa,
            bearing_b_max_race_temperature_rise_k: planes[1].max_race_temperature_rise_k,
            margin_internal_clearance: margin(CONSTRAINTS[9]),
            margin_race_clearance: margin(CONSTRAINTS[10]),
            max_disc_deflection_m: shaft.map(|s| s.max_disc_deflection_m()).and_then(finite),
            max_bending_stress_pa: shaft.map(|s| s.max_bending_stress_pa).and_then(finite),
            margin_disc_clearance: margin(DISC_CLEARANCE),
        }
    }

    /// The column names, in order, as serde writes them.
    pub fn columns() -> Vec<String> {
        let mut writer = csv::Writer::from_writer(Vec::new());
        // A struct of plain fields always serialises; its header record is the field names.
        let _ = writer.serialize(SweepRow::new(&ScenarioResult::blank()));
        let text = writer.into_inner().unwrap_or_default();
        let mut reader = csv::ReaderBuilder::new().from_reader(text.as_slice());
        reader
            .headers()
            .map(|h| h.iter().map(str::to_string).collect())
            .unwrap_or_default()
    }

    /// The row's cells, in column order.
    pub fn cells(&self) -> Vec<String> {
        let mut writer = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(Vec::new());
        let _ = writer.serialize(self);
        let text = writer.into_inner().unwrap_or_default();
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(text.as_slice());
        reader
            .records()
            .next()
            .and_then(|r| r.ok())
            .map(|r| r.iter().map(str::to_string).collect())
            .unwrap_or_default()
    }

    /// Reads a row back from its cells under `columns` (the file's header), saying which column
    /// holds what unreadable value when it cannot.
    pub fn from_cells(columns: &[String], cells: &[String]) -> Result<SweepRow, String> {
        let at = |i: usize| {
            let name = columns.get(i).map_or("?", String::as_str);
            let value = cells.get(i).map_or("", String::as_str);
            format!("column `{name}` = `{value}`")
        };
        for (i, (name, cell)) in columns.iter().zip(cells).enumerate() {
            if name != "failure" && cell.parse::<f64>().is_ok_and(|v| !v.is_finite()) {
                return Err(format!("{}: not a finite number", at(i)));
            }
        }
        let headers = csv::StringRecord::from(columns.to_vec());
        let read = |cells: Vec<String>| {
            csv::StringRecord::from(cells).deserialize::<SweepRow>(Some(&headers))
        };
        let row = read(cells.to_vec()).map_err(|e| {
            let csv::ErrorKind::Deserialize { err, .. } = e.kind() else {
                return format!("{e}");
            };
            // serde does not say which field an unknown enum variant was in: the culprit is
            // the cell without which the row reads.
            let position = err.field().map(|f| f as usize).or_else(|| {
                (0..cells.len()).find(|&i| {
                    let mut blanked = cells.to_vec();
                    blanked[i].clear();
                    read(blanked).is_ok()
                })
            });
            match position {
                Some(i) => format!("{}: {}", at(i), err.kind()),
                None => err.kind().to_string(),
            }
        })?;
        match row.impossible() {
            Some((name, why)) => {
                let i = columns.iter().position(|c| c == name).unwrap_or(usize::MAX);
                Err(format!("{}: {why}", at(i)))
            }
            None => Ok(row),
        }
    }

    /// The first cell no drop can produce, with why: a negative force, stress, radius,
    /// depth or time, or a contact fraction outside [0, 1].
    fn impossible(&self) -> Option<(&'static str, &'static str)> {
        let magnitudes = [
            ("peak_contact_force_n", self.peak_contact_force_n),
            ("peak_contact_force_time_s", self.peak_contact_force_time_s),
            ("first_impact_peak_n", self.first_impact_peak_n),
            ("peak_rotor_sleeve_force_n", self.peak_rotor_sleeve_force_n),
            ("max_rotor_radius_m", self.max_rotor_radius_m),
            ("max_sleeve_radius_m", self.max_sleeve_radius_m),
            ("rotor_radius_over_air_gap", self.rotor_radius_over_air_gap),
            ("max_penetration_m", self.max_penetration_m),
            ("peak_load_per_bearing_n", self.peak_load_per_bearing_n),
            ("max_ball_load_n", self.max_ball_load_n),
            ("max_contact_stress_pa", self.max_contact_stress_pa),
            ("spin_down_time_s", self.spin_down_time_s),
            ("whirl_onset_s", self.whirl_onset_s),
            (
                "bearing_a_peak_contact_force_n",
                self.bearing_a_peak_contact_force_n,
            ),
            (
                "bearing_b_peak_contact_force_n",
                self.bearing_b_peak_contact_force_n,
            ),
            (
                "bearing_a_first_impact_peak_n",
                self.bearing_a_first_impact_peak_n,
            ),
            (
                "bearing_b_first_impact_peak_n",
                self.bearing_b_first_impact_peak_n,
            ),
            (
                "bearing_a_max_rotor_radius_m",
                self.bearing_a_max_rotor_radius_m,
            ),
            (
                "bearing_b_max_rotor_radius_m",
                self.bearing_b_max_rotor_radius_m,
            ),
            (
                "bearing_a_max_contact_stress_pa",
                self.bearing_a_max_contact_stress_pa,
            ),
            (
                "bearing_b_max_contact_stress_pa",
                self.bearing_b_max_contact_stress_pa,
            ),
        ];
        if let Some((name, _)) = magnitudes.iter().find(|(_, v)| v.is_some_and(|v| v < 0.0)) {
            return Some((name, "negative, and no drop makes this magnitude negative"));
        }
        self.contact_fraction
            .is_some_and(|f| !(0.0..=1.0).contains(&f))
            .then_some(("contact_fraction", "a fraction of the drop, within [0, 1]"))
    }

    /// The [`crate::sweep::CellCheck`] of sweep files: every row must read as a [`SweepRow`].
    pub fn check(columns: &[String], cells: &[String]) -> Result<(), String> {
        SweepRow::from_cells(columns, cells).map(|_| ())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The columns of today's results files, after the case id, axis values and scenario: a
    /// contract with every file already written and every script that reads them.
    const COLUMNS: &str = "objective,feasible,failure,peak_contact_force_n,\
        peak_contact_force_time_s,first_impact_peak_n,peak_rotor_sleeve_force_n,\
        rotor_sleeve_collisions,max_rotor_radius_m,max_sleeve_radius_m,rotor_radius_over_air_gap,\
        contact_fraction,impacts,max_penetration_m,min_rotor_sleeve_gap_m,contact_out_of_range,\
        whirl_class,whirl_ratio,whirl_revolutions,peak_load_per_bearing_n,cb_overloaded,\
        pre_drop_contact,steps_accepted,steps_rejected,rhs_evaluations,numerically_uncertain,\
        margin_collision,\
        margin_orbit,margin_backward_whirl,margin_pre_drop_contact,margin_contact_out_of_range,\
        margin_cb_overload,max_ball_load_n,max_contact_stress_pa,margin_contact_stress,\
        max_race_temperature_rise_k,max_sleeve_temperature_rise_k,min_race_clearance_m,\
        min_internal_clearance_m,margin_temperature_rise,race_revolutions,fatigue_damage,\
        drops_to_failure,margin_drops_survived,spin_down_time_s,whirl_onset_s,warnings,\
        bearing_a_peak_contact_force_n,bearing_a_first_impact_peak_n,\
        bearing_a_rotor_sleeve_collisions,bearing_a_min_rotor_sleeve_gap_m,\
        bearing_a_max_rotor_radius_m,bearing_a_whirl_class,\
        bearing_a_max_contact_stress_pa,bearing_a_max_race_temperature_rise_k,\
        bearing_b_peak_contact_force_n,bearing_b_first_impact_peak_n,\
        bearing_b_rotor_sleeve_collisions,bearing_b_min_rotor_sleeve_gap_m,\
        bearing_b_max_rotor_radius_m,bearing_b_whirl_class,\
        bearing_b_max_contact_stress_pa,bearing_b_max_race_temperature_rise_k,\
        margin_internal_clearance,margin_race_clearance,\
        max_disc_deflection_m,max_bending_stress_pa,margin_disc_clearance";

    /// Metrics a sweep file leaves out: the penetrations and margins behind flags and
    /// constraints it has, speeds and counts that describe the run rather than the design,
    /// the per-race stresses behind `max_contact_stress_pa`, the energy account (an object),
    /// and the bearing planes' list, whose main figures are the `bearing_a_`/`bearing_b_`
    /// columns.
    // `early_stop` too: a sweep runs every drop whole.
    const NOT_COLUMNS: [&str; 12] = [
        "early_stop",
        "energy",
        "bearings",
        "max_inner_race_stress_pa",
        "max_outer_race_stress_pa",
        "max_rotor_sleeve_penetration_m",
        "whirl_window_contact_fraction",
        "pre_drop_clearance_margin",
        "final_rotor_speed_rad_per_s",
        "final_race_speed_rad_per_s",
        "duration_s",
        "wall_time_s",
    ];

    #[test]
    fn every_metric_is_a_column_or_left_out_by_name() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/problems/paper.toml");
        let mut doc = crate::problem::ProblemDoc::load(std::path::Path::new(path)).unwrap();
        doc.set_f64("simulation.duration_s", 0.01, "test").unwrap();
        let m = crate::measure::simulate(&doc.resolve().unwrap(), false)
            .expect("drop runs")
            .metrics;
        let json = serde_json::to_value(&m).expect("metrics serialise");
        let columns = SweepRow::columns();
        for key in json.as_object().expect("an object").keys() {
            assert!(
                columns.contains(key) || NOT_COLUMNS.contains(&key.as_str()),
                "metric `{key}` is neither a sweep column nor listed in NOT_COLUMNS"
            );
        }
    }

    #[test]
    fn columns_are_the_files_columns_and_name_every_constraint() {
        assert_eq!(SweepRow::columns().join(","), COLUMNS);
        for name in CONSTRAINTS.into_iter().chain([DISC_CLEARANCE]) {
            assert!(
                SweepRow::columns().contains(&format!("margin_{name}")),
                "{name}"
            );
        }
    }

    fn columns() -> Vec<String> {
        SweepRow::columns()
    }

    fn failed_row() -> SweepRow {
        SweepRow {
            failure: Some("simulation stopped".into()),
            ..SweepRow::new(&ScenarioResult::blank())
        }
    }

    #[test]
    fn a_row_reads_back_from_its_cells() {
        let mut row = failed_row();
        row.whirl_class = Some(WhirlClass::BackwardWhirl);
        row.peak_contact_force_n = Some(0.1 + 0.2);
        row.impacts = Some(3);
        let cells = row.cells();
        assert_eq!(cells.len(), columns().len());
        assert_eq!(SweepRow::from_cells(&columns(), &cells), Ok(row));
    }

    #[test]
    fn a_cell_written_by_an_older_version_still_reads() {
        // Earlier versions wrote numbers with Display and serde_json: `1000000` and `1e-7`.
        let mut cells = failed_row().cells();
        cells[0] = "1000000".into();
        cells[3] = "1e-7".into();
        cells[1] = "true".into();
        let row = SweepRow::from_cells(&columns(), &cells).unwrap();
        assert_eq!((row.objective, row.peak_contact_force_n), (1e6, Some(1e-7)));
        assert!(row.feasible);
    }

    #[test]
    fn unreadable_cells_are_named_with_their_column() {
        let bad = |i: usize, value: &str| {
            let mut cells = failed_row().cells();
            cells[i] = value.into();
            SweepRow::from_cells(&columns(), &cells).unwrap_err()
        };
        let garbage = bad(3, "garbage");
        assert!(
            garbage.contains("peak_contact_force_n") && garbage.contains("garbage"),
            "{garbage}"
        );
        let maybe = bad(1, "maybe");
        assert!(
            maybe.contains("feasible") && maybe.contains("maybe"),
            "{maybe}"
        );
        let huge = bad(0, "1e999");
        assert!(
            huge.contains("objective") && huge.contains("finite"),
            "{huge}"
        );
        let class = bad(16, "sideways");
        assert!(class.contains("whirl_class"), "{class}");
    }
}
