//! The Natural frequencies section of a flexible rotor: its Campbell diagram with the
//! critical speeds, and its first mode shapes.

use crate::report::figures::campbell::{render_campbell, render_mode_shapes};
use crate::report::{format_number, Figure, Section, Table};
use crate::study::Campbell;

pub(in crate::report) fn campbell_section(c: &Campbell) -> crate::Result<Section> {
    let (lo, hi) = c.drop_rpm;
    let drops = if lo == hi {
        format!("{} rpm", format_number(lo))
    } else {
        format!("{} to {} rpm", format_number(lo), format_number(hi))
    };
    let table = Table {
        full: None,
        caption: "Critical speeds: where the spin frequency (1x) equals a forward mode's \
                  damped natural frequency, the rotor on its AMBs."
            .into(),
        header: vec![
            "critical speed".into(),
            "forward mode".into(),
            "speed (rpm)".into(),
            "frequency (Hz)".into(),
            "crossed by the spin-down".into(),
        ],
        rows: c
            .critical
            .iter()
            .enumerate()
            .map(|(i, critical)| {
                vec![
                    format!("{}", i + 1),
                    format!("{}", critical.forward_mode),
                    format_number(critical.speed_rpm),
                    format_number(critical.speed_rpm / 60.0),
                    if critical.speed_rpm < hi { "yes" } else { "no" }.into(),
                ]
            })
            .collect(),
    };
    Ok(Section {
        heading: "Natural frequencies".into(),
        paragraphs: vec![format!(
            "The damped natural frequencies of the levitated rotor on its AMBs, without the \
             sleeves and buffers (the `modes` of the modes command), from rest to {} rpm; the \
             running speed is {} rpm and the study drops from {drops}. {}",
            format_number(c.speeds_rpm.last().copied().unwrap_or(0.0)),
            format_number(c.running_rpm),
            match c.critical.len() {
                0 => "The spin frequency crosses no forward mode in this range.".to_string(),
                n => format!(
                    "The spin frequency crosses {n} forward mode{} in this range.",
                    if n == 1 { "" } else { "s" }
                ),
            }
        )],
        tables: vec![table],
        figures: vec![
            Figure {
                id: "campbell".into(),
                caption: "Campbell diagram of the rotor on its AMBs: each mode's damped natural \
                          frequency against spin speed, forward whirl solid and backward dashed, \
                          the spin frequency (1x), the running speed and the speeds dropped \
                          from; a star marks each critical speed."
                    .into(),
                svg: render_campbell(c)?,
            },
            Figure {
                id: "mode-shapes".into(),
                caption: format!(
                    "The lowest {} modes of the rotor on its AMBs at the running speed: lateral \
                     deflection at each node in the plane that moves most, at its largest \
                     excursion, scaled to 1; the catcher bearings, AMBs and discs marked.",
                    c.shapes.len()
                ),
                svg: render_mode_shapes(c)?,
            },
        ],
        warnings: vec![],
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
                forward_mode: 1,
                speed_rpm: 60.0 * f,
            }],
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
        assert_eq!(section.tables[0].rows[0][4], "yes");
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
}
