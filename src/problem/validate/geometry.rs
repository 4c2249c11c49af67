//! The catcher bearing, the clearances and the unbalance against each other.

use super::{named, Checker, THIN_GAP};
use crate::problem::{compact_number, BufferKind, Problem};
use crate::Result;

const BORE: &str = "catcher_bearing.bore_diameter_m";
const OUTER: &str = "catcher_bearing.outer_diameter_m";
const PITCH: &str = "catcher_bearing.pitch_diameter_m";
const BALL: &str = "catcher_bearing.ball_diameter_m";
const WIDTH: &str = "catcher_bearing.width_m";
const BALL_COUNT: &str = "catcher_bearing.ball_count";
const RADIAL_CLEARANCE: &str = "catcher_bearing.radial_clearance_m";
const RACE_CLEARANCE: &str = "sleeve.race_clearance_m";
const ROTOR_CLEARANCE: &str = "buffer.rotor_clearance_m";
const AIR_GAP: &str = "amb.air_gap_m";
const PENETRATION_LIMIT: &str = "contact.penetration_limit_m";

impl Problem {
    /// The bearing, the clearances and the unbalance against each other.
    pub(super) fn check_geometry(&self, c: &Checker) -> Result<()> {
        self.check_rings(c)?;
        self.check_balls(c)?;
        self.check_thin_gaps(c)?;
        self.check_travel(c)?;
        self.check_friction(c)
    }

    /// The rings: the outer diameter above the bore, the ball set inside the ring section
    /// and the balls within the bearing's width.
    fn check_rings(&self, c: &Checker) -> Result<()> {
        let cb = &self.catcher_bearing;
        let (bore, outer, pitch, ball) = (
            cb.bore_diameter_m,
            cb.outer_diameter_m,
            cb.pitch_diameter_m,
            cb.ball_diameter_m,
        );
        c.consistent(&[OUTER, BORE], outer > bore, |key| {
            if key == OUTER {
                format!("must exceed {}", named(BORE, bore))
            } else {
                format!("must be smaller than {}", named(OUTER, outer))
            }
        })?;
        // The inner race's groove bottom lies at (d_m - D_b) / 2 and the outer's at
        // (d_m + D_b) / 2: both must leave ring material to the bore and outer diameters.
        let others = |key: &str, keys: &[(&str, f64)]| -> String {
            keys.iter()
                .filter(|(k, _)| *k != key)
                .map(|(k, v)| named(k, *v))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let section = [(BORE, bore), (PITCH, pitch), (BALL, ball)];
        c.consistent(&[PITCH, BALL, BORE], pitch - ball > bore, |key| {
            format!(
                "the ball set does not fit the ring section: the inner groove bottom, \
                 (d_m - D_b) / 2, must lie outside the bore, d_m - D_b > d_i (with {})",
                others(key, &section)
            )
        })?;
        let section = [(OUTER, outer), (PITCH, pitch), (BALL, ball)];
        c.consistent(&[PITCH, BALL, OUTER], pitch + ball < outer, |key| {
            format!(
                "the ball set does not fit the ring section: the outer groove bottom, \
                 (d_m + D_b) / 2, must lie inside the outer diameter, d_m + D_b < d_e (with {})",
                others(key, &section)
            )
        })?;
        c.consistent(&[BALL, WIDTH], ball <= cb.width_m, |key| {
            if key == BALL {
                format!(
                    "a ball must fit within the bearing's width, D_b <= B = {} m",
                    compact_number(cb.width_m)
                )
            } else {
                format!(
                    "the bearing must be as wide as its balls, B >= D_b = {} m",
                    compact_number(ball)
                )
            }
        })?;
        Ok(())
    }

    /// The balls: as many as fit the pitch circle, with an internal clearance a ball allows.
    fn check_balls(&self, c: &Checker) -> Result<()> {
        let cb = &self.catcher_bearing;
        let (pitch, ball) = (cb.pitch_diameter_m, cb.ball_diameter_m);
        // Neighbouring ball centres are a chord d_m sin(pi / Z) apart; the balls overlap when
        // it is shorter than D_b.
        let balls_fit = |z: u32| ball <= pitch * (std::f64::consts::PI / f64::from(z)).sin();
        let most = (3..=cb.ball_count).rev().find(|&z| balls_fit(z));
        c.consistent(&[BALL_COUNT, BALL, PITCH], balls_fit(cb.ball_count), |_| {
            format!(
                "{} balls of D_b = {} m overlap on a pitch circle of d_m = {} m: neighbours \
                     are d_m sin(pi / Z) apart, which must be >= D_b; {}",
                cb.ball_count,
                compact_number(ball),
                compact_number(pitch),
                match most {
                    Some(z) => format!("at most {z} such balls fit"),
                    None => "not even 3 such balls fit".to_string(),
                }
            )
        })?;
        c.consistent(
            &[RADIAL_CLEARANCE, BALL],
            cb.radial_clearance_m <= 0.05 * ball,
            |_| {
                format!(
                    "a radial internal clearance is a few micrometres to tens of micrometres, \
                     at most 5 % of the ball diameter D_b = {} m, i.e. {} m",
                    compact_number(ball),
                    compact_number(0.05 * ball)
                )
            },
        )?;
        Ok(())
    }

    /// Every gap thin against the bore radius, as the contact geometry assumes.
    fn check_thin_gaps(&self, c: &Checker) -> Result<()> {
        let bore = self.catcher_bearing.bore_diameter_m;
        let bore_radius = bore / 2.0;
        let thin = THIN_GAP * bore_radius;
        let gap = |key: &'static str, value: f64| -> Result<()> {
            c.consistent(&[key, BORE], value <= thin, |_| {
                format!(
                    "must be at most {} of the bore radius d_i / 2 = {} m, i.e. {} m: the \
                     contact geometry takes sleeve, rotor and race as nearly equal circles",
                    THIN_GAP,
                    compact_number(bore_radius),
                    compact_number(thin)
                )
            })
        };
        let (race, rotor) = (self.sleeve.race_clearance_m, self.buffer.rotor_clearance_m);
        gap(RACE_CLEARANCE, race)?;
        if self.model.buffer == BufferKind::Elastic {
            gap(ROTOR_CLEARANCE, rotor)?;
        }
        gap(AIR_GAP, self.amb.air_gap_m)?;
        Ok(())
    }

    /// The rotor's way to the catcher bearing: shorter than the AMB air gap, wider than the
    /// unbalance, deeper than the contact law's range.
    fn check_travel(&self, c: &Checker) -> Result<()> {
        let race = self.sleeve.race_clearance_m;
        let rotor = self.buffer.rotor_clearance_m;
        let elastic = self.model.buffer == BufferKind::Elastic;
        // The clearances in the rotor's way: c to the race and, with a buffer, s to its stop.
        let (clearance_keys, clearances) = if elastic {
            (vec![RACE_CLEARANCE, ROTOR_CLEARANCE], vec![race, rotor])
        } else {
            (vec![RACE_CLEARANCE], vec![race])
        };
        let clearances_text = clearance_keys
            .iter()
            .zip(&clearances)
            .map(|(k, v)| named(k, *v))
            .collect::<Vec<_>>()
            .join(", ");
        let with = |first: &'static str| -> Vec<&str> {
            std::iter::once(first)
                .chain(clearance_keys.iter().copied())
                .collect()
        };

        // The catcher bearing must stop the rotor before it reaches the AMB stator.
        let travel: f64 = clearances.iter().sum();
        let air_gap = self.amb.air_gap_m;
        c.consistent(&with(AIR_GAP), air_gap > travel, |_| {
            format!(
                "the AMB air gap must exceed the rotor's travel to the catcher bearing, {} = {} m \
                 ({clearances_text}), or the rotor would touch the AMB stator first",
                if elastic { "c + s" } else { "c" },
                compact_number(travel),
            )
        })?;

        let smallest = clearances.iter().copied().fold(f64::INFINITY, f64::min);
        c.consistent(
            &with("rotor.eccentricity_m"),
            self.rotor.eccentricity_m < smallest,
            |_| {
                format!(
                    "the mass-centre offset must be smaller than every clearance \
                     ({clearances_text}): a rotor that far out of balance cannot be levitated \
                     inside them"
                )
            },
        )?;

        c.consistent(
            &[PENETRATION_LIMIT, RACE_CLEARANCE],
            self.contact.penetration_limit_m <= race,
            |_| {
                format!(
                    "the contact law's range ends well before a penetration as deep as the \
                     clearance {}",
                    named(RACE_CLEARANCE, race)
                )
            },
        )?;
        Ok(())
    }

    /// Static friction at least the dynamic one.
    fn check_friction(&self, c: &Checker) -> Result<()> {
        let k = &self.contact;
        let mu_s = "contact.friction_static";
        let mu_d = "contact.friction_dynamic";
        c.consistent(
            &[mu_s, mu_d],
            k.friction_static >= k.friction_dynamic,
            |key| {
                if key == mu_s {
                    format!(
                        "must be >= {} (mu_s >= mu_d: sticking holds at least what sliding does)",
                        named(mu_d, k.friction_dynamic)
                    )
                } else {
                    format!(
                        "must be <= {} (mu_s >= mu_d: sticking holds at least what sliding does)",
                        named(mu_s, k.friction_static)
                    )
                }
            },
        )
    }
}
