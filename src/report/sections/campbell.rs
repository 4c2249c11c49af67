//! The Natural frequencies section of a flexible rotor: its Campbell diagram with the
//! critical speeds, and its first mode shapes.

use crate::model::flexible::Whirl;
use crate::report::figures::campbell::{render_campbell, render_mode_shapes};
use crate::report::{format_number, Figure, Section, Table};
use crate::study::Campbell;

/// A running speed this close to a critical speed, as a share of it, is warned of: the
/// levitated orbit grows towards resonance there, without bound for an undamped mode.
const SEPARATION: f64 = 0.05;

/// The warning for the critical speeds inside a drop-speed range from `min` to `max` (rpm),
/// sampled `spacing_rpm` apart, whose resonance is narrower than the spacing: its
/// half-power band, about `2 zeta` times the speed, fits between two samples, so the robust
/// check may not see its peak. `None` when there is none.
pub(in crate::report) fn sharp_critical_warning(
    c: &Campbell,
    (min, max): (f64, f64),
    spacing_rpm: f64,
) -> Option<String> {
    let sharp: Vec<String> = c
        .critical
        .iter()
        .enumerate()
        .filter(|(_, k)| (min..=max).contains(&k.speed_rpm))
        .filter(|(_, k)| 2.0 * k.damping_ratio * k.speed_rpm < spacing_rpm)
        .map(|(i, k)| {
            format!(
                "{} ({} rpm, {} mode {}, damping ratio {})",
                i + 1,
                format_number(k.speed_rpm),
                k.whirl.name(),
                k.mode,
                format_number(k.damping_ratio),
            )
        })
        .collect();
    let (speeds, lie, resonances, them, modes) = match sharp.len() {
        0 => return None,
        1 => ("speed", "lies", "a resonance", "it", "the mode"),
        _ => ("speeds", "lie", "resonances", "them", "the modes"),
    };
    Some(format!(
        "critical {speeds} {} {lie} inside the drop-speed range with {resonances} narrower than \
         the {} rpm between the speeds the design was checked at (a half-power band of 2 zeta \
         times the speed): drops near {them} may peak above what the check saw, without bound \
         where a mode is undamped. Damp {modes}, or keep the running range clear of {them} \
         (see Natural frequencies)",
        sharp.join(", "),
        format_number(spacing_rpm)
    ))
}

pub(in crate::report) fn campbell_section(c: &Campbell) -> crate::Result<Section> {
    let (lo, hi) = c.drop_rpm;
    let drops = if lo == hi {
        format!("{} rpm", format_number(lo))
    } else {
        format!("{} to {} rpm", format_number(lo), format_number(hi))
    };
    let driven = if c.unequal_supports {
        "a forward or a backward mode's damped natural frequency (the AMBs' stiffness or \
         damping differs between X and Y, so the unbalance drives backward whirl too)"
    } else {
        "a forward mode's damped natural frequency (on equal supports the unbalance drives \
         forward whirl alone)"
    };
    let table = Table {
        full: None,
        caption: format!(
            "Critical speeds: where the spin frequency (1x) equals {driven}, the rotor on its \
             AMBs."
        ),
        header: vec![
            "critical speed".into(),
            "mode crossed".into(),
            "speed (rpm)".into(),
            "frequency (Hz)".into(),
            "damping ratio".into(),
            "crossed by the spin-down".into(),
        ],
        rows: c
            .critical
            .iter()
            .enumerate()
            .map(|(i, critical)| {
                vec![
                    format!("{}", i + 1),
                    format!("{} {}", critical.whirl.name(), critical.mode),
                    format_number(critical.speed_rpm),
                    format_number(critical.speed_rpm / 60.0),
                    format_number(critical.damping_ratio),
                    if critical.speed_rpm < hi { "yes" } else { "no" }.into(),
                ]
            })
            .collect(),
    };
    let count = |whirl: Whirl| c.critical.iter().filter(|k| k.whirl == whirl).count();
    let modes = |n: usize, whirl: Whirl| {
        format!("{n} {} mode{}", whirl.name(), if n == 1 { "" } else { "s" })
    };
    let parts: Vec<String> = [Whirl::Forward, Whirl::Backward]
        .into_iter()
        .filter(|&w| count(w) > 0)
        .map(|w| modes(count(w), w))
        .collect();
    let crossed = if parts.is_empty() {
        "The spin frequency crosses no mode the unbalance drives in this range.".to_string()
    } else {
        format!(
            "The spin frequency crosses {} in this range.",
            parts.join(" and ")
        )
    };
    let warnings = c
        .critical
        .iter()
        .enumerate()
        .filter(|(_, k)| (c.running_rpm - k.speed_rpm).abs() < SEPARATION * k.speed_rpm)
        .map(|(i, k)| {
            format!(
                "the running speed, {} rpm, is within {} % of critical speed {} ({} rpm, {} \
                 mode {}): the levitated orbit grows towards resonance there, without bound \
                 where the mode is undamped; run the machine further from it, or damp the mode",
                format_number(c.running_rpm),
                format_number(100.0 * (c.running_rpm - k.speed_rpm).abs() / k.speed_rpm),
                i + 1,
                format_number(k.speed_rpm),
                k.whirl.name(),
                k.mode
            )
        })
        .collect();
    Ok(Section {
        heading: "Natural frequencies".into(),
        paragraphs: vec![format!(
            "The damped natural frequencies of the levitated rotor on its AMBs, without the \
             sleeves and buffers (the `modes` of the modes command), from rest to {} rpm; the \
             running speed is {} rpm and the study drops from {drops}. {crossed}",
            format_number(c.speeds_rpm.last().copied().unwrap_or(0.0)),
            format_number(c.running_rpm),
        )],
        tables: vec![table],
        figures: vec![
            Figure {
                id: "campbell".into(),
                caption: "Campbell diagram of the rotor on its AMBs (and seals, where it has \
                          them): each mode's damped natural frequency against spin speed, \
                          forward whirl solid and backward dashed, the spin frequency (1x), the \
                          running speed and the speeds dropped from; a star marks each critical \
                          speed."
                    .into(),
                svg: render_campbell(c)?,
            },
            Figure {
                id: "mode-shapes".into(),
                caption: format!(
                    "The lowest {} modes of the rotor on its AMBs at the running speed: lateral \
                     deflection at each node in the plane that moves most, at its largest \
                     excursion, scaled to 1; the catcher bearings, AMBs, discs and seals \
                     marked.",
                    c.shapes.len()
                ),
                svg: render_mode_shapes(c)?,
            },
        ],
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::{CriticalSpeed, ModeShape, Station, StationKind};

    /// A disc on a massless shaft without gyroscopic moments: one forward and one backward
    /// mode at `f` Hz at every speed, so 1x crosses the forward mode at `60 f` rpm.
    fn disc_rotor(f: f64) -> Campbell {
        let speeds_rpm: Vec<f64> = (0..=10).map(|i| 1000.0 * i as f64).collect();
        Campbell {
            forward_hz: vec![vec![f; speeds_rpm.len()]],
            backward_hz: vec![vec![f; speeds_rpm.len()]],
            speeds_rpm,
            other: vec![],
            top_frequency_hz: 250.0,
            critical: vec![CriticalSpeed {
                whirl: Whirl::Forward,
                mode: 1,
                speed_rpm: 60.0 * f,
                damping_ratio: 0.1,
            }],
            unequal_supports: false,
            running_rpm: 8000.0,
            drop_rpm: (6000.0, 8000.0),
            positions_m: vec![0.0, 0.5, 1.0],
            stations: vec![
                Station {
                    position_m: 0.0,
                    kind: StationKind::CatcherBearing,
                },
                Station {
                    position_m: 0.5,
                    kind: StationKind::Disc,
                },
            ],
            shapes: vec![ModeShape {
                number: 1,
                frequency_hz: f,
                whirl: "forward",
                deflection: vec![0.0, 1.0, 0.0],
            }],
        }
    }

    #[test]
    fn the_section_lists_and_draws_the_critical_speeds() {
        let section = campbell_section(&disc_rotor(100.0)).expect("section");
        assert_eq!(section.tables[0].rows[0][2], "6000");
        assert_eq!(section.tables[0].rows[0][5], "yes");
        let campbell = &section.figures[0].svg;
        for label in [
            "forward whirl",
            "backward whirl",
            "1x: spin frequency",
            "running speed",
            "drop speeds",
            "critical speed",
            "spin speed (rpm)",
        ] {
            assert!(campbell.contains(label), "{label}");
        }
        assert!(!campbell.contains("planar or mixed"));
        // The star: a ten-point polygon.
        assert!(campbell.contains("<polygon"));
        let shapes = &section.figures[1].svg;
        for label in ["mode 1: 100 Hz, forward", "catcher bearing", "disc"] {
            assert!(shapes.contains(label), "{label}");
        }
        assert!(!shapes.lines().any(|line| line.trim() == "AMB"));
    }

    #[test]
    fn a_backward_critical_speed_near_the_running_speed_is_listed_and_warned_of() {
        let mut c = disc_rotor(100.0);
        c.unequal_supports = true;
        c.critical.push(CriticalSpeed {
            whirl: Whirl::Backward,
            mode: 1,
            speed_rpm: 8100.0,
            damping_ratio: 0.0,
        });
        let section = campbell_section(&c).expect("section");
        let rows = &section.tables[0].rows;
        assert_eq!(rows[0][1], "forward 1");
        assert_eq!(rows[1][1], "backward 1");
        assert!(section.tables[0].caption.contains("backward whirl too"));
        assert!(section.paragraphs[0].contains("1 forward mode and 1 backward mode"));
        // 8000 rpm is 1.2 % below the backward critical speed and 33 % above the forward one.
        assert_eq!(section.warnings.len(), 1, "{:?}", section.warnings);
        assert!(section.warnings[0]
            .contains("within 1.23 % of critical speed 2 (8100 rpm, backward mode 1)"));
        // Dropped from 6000 to 8000 rpm, 500 rpm apart: the forward critical at 6000 rpm is
        // 1200 rpm wide and the check resolves it; the undamped backward one at 8100 rpm is
        // outside the range.
        assert_eq!(sharp_critical_warning(&c, (6000.0, 8000.0), 500.0), None);
        let wider = sharp_critical_warning(&c, (6000.0, 9000.0), 500.0).expect("a warning");
        assert!(
            wider.starts_with(
                "critical speed 2 (8100 rpm, backward mode 1, damping ratio 0) lies inside \
                 the drop-speed range with a resonance narrower than the 500 rpm"
            ),
            "{wider}"
        );
        let both = sharp_critical_warning(&c, (5000.0, 9000.0), 1500.0).expect("a warning");
        assert!(
            both.starts_with(
                "critical speeds 1 (6000 rpm, forward mode 1, damping ratio 0.1), 2 (8100 \
                 rpm, backward mode 1, damping ratio 0) lie inside"
            ),
            "{both}"
        );
    }
}
