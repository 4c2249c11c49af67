//! Rolling-contact fatigue of a catcher bearing over a drop: the Lundberg-Palmgren life of its
//! most loaded ball contact, summed over the drop by the Palmgren-Miner rule (docs/model.md,
//! "Drops survived").

use nalgebra::Vector2;

use super::bearing::BallSet;
use crate::problem::{BearingForm, CatcherBearing};

/// Revolutions of the basic rating life at the dynamic load rating (ISO 281: one million).
pub const RATING_REVOLUTIONS: f64 = 1e6;

/// The fatigue life of one bearing's most loaded ball contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FatigueLife {
    /// `Q_C` (N): the most loaded ball's load when the bearing carries its dynamic load
    /// rating `C` straight towards one ball.
    rated_ball_load_n: f64,
}

impl FatigueLife {
    /// The life of `cb`'s ball contacts, or none when the problem gives no dynamic load rating.
    pub fn of(cb: &CatcherBearing) -> Option<Self> {
        cb.dynamic_load_rating_n.map(|c| FatigueLife {
            rated_ball_load_n: rated_ball_load(cb, c),
        })
    }

    /// `Q_C` (N), the ball load whose contact lasts `RATING_REVOLUTIONS` at 90 % survival.
    pub fn rated_ball_load_n(&self) -> f64 {
        self.rated_ball_load_n
    }

    /// The fraction of the L10 life that one race revolution with load `q` (N) on the most
    /// loaded ball uses: `(q / Q_C)^3 / 10^6`, since a ball contact's life goes as `Q^-3`
    /// (Lundberg and Palmgren; ISO 281's `L10 = (C / P)^3` for ball bearings).
    pub fn damage_per_revolution(&self, q: f64) -> f64 {
        (q / self.rated_ball_load_n).powi(3) / RATING_REVOLUTIONS
    }
}

/// Cage positions, over half a ball pitch, that the rated ball load averages over: the most
/// loaded ball's share changes by a few per cent between a ball under the load and two balls
/// straddling it, and the half pitch repeats mirrored.
const PITCH_POSITIONS: usize = 16;

/// The rated ball load (N) of `cb` at the bearing's radial load `radial_load_n`: the cube mean,
/// over the cage positions a rolling race passes through, of the load on the most loaded
/// ball, under the Hertz law with the bearing's internal clearance. The cube mean makes a
/// steady load `P` use `(P / C)^3` of the life per revolution, as ISO 281 has it, whatever the
/// clearance does to the load zone.
fn rated_ball_load(cb: &CatcherBearing, radial_load_n: f64) -> f64 {
    let half_pitch = 180.0 / f64::from(cb.ball_count);
    let cube_mean = (0..PITCH_POSITIONS)
        .map(|k| {
            let offset = half_pitch * (k as f64 + 0.5) / PITCH_POSITIONS as f64;
            most_loaded_ball(cb, offset, radial_load_n).powi(3)
        })
        .sum::<f64>()
        / PITCH_POSITIONS as f64;
    cube_mean.cbrt()
}

/// The load (N) on the most loaded ball when one bearing of `cb`, its first ball `offset_deg`
/// from the bottom, is pushed straight down until it carries `radial_load_n` downwards (off a
/// symmetric position the balls also push a little sideways).
fn most_loaded_ball(cb: &CatcherBearing, offset_deg: f64, radial_load_n: f64) -> f64 {
    let balls = BallSet::new(
        &CatcherBearing {
            ball_offset_deg: offset_deg,
            ..cb.clone()
        },
        BearingForm::Hertz,
    );
    let bearings = f64::from(cb.count);
    let down = Vector2::new(1.0, 0.0);
    let reaction = |x: f64| balls.reaction(Vector2::new(x, 0.0), down, 0.0).force;
    let clearance = cb.radial_clearance_m;
    // The load grows as the deflection beyond the clearance to the power 3/2: bracket it by
    // doubling, then bisect to a part in 1e12 of the deflection.
    let mut reach = 1e-7;
    while reaction(clearance + reach).x / bearings < radial_load_n {
        reach *= 2.0;
    }
    let (mut lo, mut hi) = (0.0, reach);
    while hi - lo > 1e-12 * hi {
        let mid = 0.5 * (lo + hi);
        if reaction(clearance + mid).x / bearings < radial_load_n {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let p_b = Vector2::new(clearance + hi, 0.0);
    balls.max_ball_load(p_b, down, 0.0, reaction(p_b.x))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bundled() -> CatcherBearing {
        crate::problem::bundled(&[]).catcher_bearing
    }

    #[test]
    fn without_clearance_the_most_loaded_ball_carries_stribecks_share() {
        // Zero clearance: the loads go as cos^(3/2) of each ball's angle from the load, so the
        // most loaded ball carries F_r / sum(cos^(5/2)) over the balls within 90 degrees.
        let cb = CatcherBearing {
            radial_clearance_m: 0.0,
            ..bundled()
        };
        for offset in [0.0f64, 7.5, 15.0] {
            let (mut sum, mut largest) = (0.0, 0.0f64);
            for i in 0..cb.ball_count {
                let angle = (offset + 360.0 * f64::from(i) / f64::from(cb.ball_count)).to_radians();
                let c = angle.cos().max(0.0);
                sum += c.powf(2.5);
                largest = largest.max(c.powf(1.5));
            }
            let expected = 7020.0 * largest / sum;
            let q = most_loaded_ball(&cb, offset, 7020.0);
            // Measured: 2e-12 (the bisection's stopping width, to the power 3/2).
            assert!(
                (q / expected - 1.0).abs() < 1e-10,
                "{offset} deg: {q} N against {expected} N"
            );
        }
    }

    #[test]
    fn clearance_concentrates_the_rated_load_on_fewer_balls() {
        // With clearance fewer balls share the load, so the bottom one carries more than
        // Stribeck's share, and less than the whole load.
        let tight = FatigueLife::of(&CatcherBearing {
            radial_clearance_m: 0.0,
            dynamic_load_rating_n: Some(7020.0),
            ..bundled()
        })
        .expect("a rating");
        let loose = FatigueLife::of(&CatcherBearing {
            radial_clearance_m: 20e-6,
            dynamic_load_rating_n: Some(7020.0),
            ..bundled()
        })
        .expect("a rating");
        assert!(loose.rated_ball_load_n() > 1.05 * tight.rated_ball_load_n());
        assert!(loose.rated_ball_load_n() < 7020.0);
    }

    #[test]
    fn the_rating_lasts_a_million_revolutions_and_half_the_load_eight_times_longer() {
        let cb = CatcherBearing {
            dynamic_load_rating_n: Some(7020.0),
            ..bundled()
        };
        let life = FatigueLife::of(&cb).expect("a rating");
        let q_c = life.rated_ball_load_n();
        assert!((life.damage_per_revolution(q_c) * RATING_REVOLUTIONS - 1.0).abs() < 1e-15);
        assert!(
            (life.damage_per_revolution(0.5 * q_c) * 8.0 * RATING_REVOLUTIONS - 1.0).abs() < 1e-15
        );
        assert_eq!(life.damage_per_revolution(0.0), 0.0);
        assert!(FatigueLife::of(&CatcherBearing {
            dynamic_load_rating_n: None,
            ..cb
        })
        .is_none());
    }
}
