//! The levitated phase (paper eq. 1, docs/model.md "Levitated phase"): closed-form steady state, the drop
//! instant, and the pre-drop contact check.

use nalgebra::{Complex, SVector, Vector2};

use crate::problem::{BufferKind, Problem};

/// What the levitated orbit says about contacts before the drop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreDrop {
    /// The orbit reaches a contact.
    pub contact: bool,
    /// Smallest free fraction of a clearance.
    pub margin: f64,
}

/// The synchronous steady state of eq. 1: static sag plus a circular unbalance response.
///
/// Positions are `X + iY = static + Z e^(i omega t)` for rotor and sleeve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyState {
    /// Static sag of the rotor, along X (m).
    pub rotor_sag_m: f64,
    /// Static sag of the sleeve, along X (m).
    pub sleeve_sag_m: f64,
    /// Complex orbit amplitude of the rotor (m).
    pub rotor_orbit: Complex<f64>,
    /// Complex orbit amplitude of the sleeve (m).
    pub sleeve_orbit: Complex<f64>,
    /// Spin speed (rad/s).
    pub omega: f64,
}

/// Rotor and sleeve at the instant the AMBs are cut off.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DropInstant {
    /// Rotor centre (m).
    pub rotor_position: Vector2<f64>,
    /// Rotor centre velocity (m/s).
    pub rotor_velocity: Vector2<f64>,
    /// Sleeve centre (m).
    pub sleeve_position: Vector2<f64>,
    /// Sleeve centre velocity (m/s).
    pub sleeve_velocity: Vector2<f64>,
    /// Spin phase of the unbalance (rad), in `[-pi, pi]`.
    pub spin_angle: f64,
}

impl SteadyState {
    /// Solves eq. 1's steady state exactly: statics, then the 2x2 complex receptance at
    /// `omega` (isotropic, so X and Y combine into one complex coordinate).
    pub fn of(problem: &Problem) -> Self {
        let g = problem.model.gravity_m_per_s2;
        let (m_r, m_s) = (problem.rotor.mass_kg, problem.sleeve.mass_kg);
        let (k_mb, c_mb) = (problem.amb.stiffness_n_per_m, problem.amb.damping_n_s_per_m);
        let omega = problem.spin_speed_rad_per_s();
        let forcing = Complex::new(m_r * problem.rotor.eccentricity_m * omega * omega, 0.0);
        let i_omega = Complex::new(0.0, omega);
        match problem.model.buffer {
            BufferKind::Elastic => {
                let (k_f, c_f) = (
                    problem.buffer.stiffness_n_per_m,
                    problem.buffer.damping_n_s_per_m,
                );
                let rotor_sag = (m_r + m_s) * g / k_mb;
                let sleeve_sag = rotor_sag + m_s * g / k_f;
                // Dynamic stiffness matrix K - omega^2 M + i omega C.
                let coupling = -(Complex::from(k_f) + i_omega * c_f);
                let a11 = Complex::from(k_mb + k_f - omega * omega * m_r) + i_omega * (c_mb + c_f);
                let a22 = Complex::from(k_f - omega * omega * m_s) + i_omega * c_f;
                let det = a11 * a22 - coupling * coupling;
                SteadyState {
                    rotor_sag_m: rotor_sag,
                    sleeve_sag_m: sleeve_sag,
                    rotor_orbit: a22 * forcing / det,
                    sleeve_orbit: -coupling * forcing / det,
                    omega,
                }
            }
            BufferKind::None => {
                let m = m_r + m_s;
                let sag = m * g / k_mb;
                let orbit = forcing / (Complex::from(k_mb - omega * omega * m) + i_omega * c_mb);
                SteadyState {
                    rotor_sag_m: sag,
                    sleeve_sag_m: sag,
                    rotor_orbit: orbit,
                    sleeve_orbit: orbit,
                    omega,
                }
            }
        }
    }

    /// State at the drop instant of docs/model.md "Levitated phase": the lowest point of the rotor's orbit
    /// (largest `X_r`, `Y_r = 0`, spin phase `-arg Z_r`), or `phase_offset` (rad) further
    /// along the orbit in the spin sense.
    pub fn drop_instant(&self, phase_offset: f64) -> DropInstant {
        let along = phase_offset * self.omega.signum();
        let phase = if self.rotor_orbit.norm() > 0.0 {
            along - self.rotor_orbit.arg()
        } else {
            along
        };
        let rotation = Complex::from_polar(1.0, phase);
        let at = |sag: f64, orbit: Complex<f64>| {
            let w = orbit * rotation;
            let v = Complex::new(0.0, self.omega) * w;
            (Vector2::new(sag + w.re, w.im), Vector2::new(v.re, v.im))
        };
        let (rotor_position, rotor_velocity) = at(self.rotor_sag_m, self.rotor_orbit);
        let (sleeve_position, sleeve_velocity) = at(self.sleeve_sag_m, self.sleeve_orbit);
        DropInstant {
            rotor_position,
            rotor_velocity,
            sleeve_position,
            sleeve_velocity,
            // Wrapped by an odd function, so that the mirror image of a drop (spin reversed)
            // starts at exactly -spin_angle: rem_euclid would give 2 pi - spin_angle, whose
            // rounding differs and seeds a different step sequence.
            spin_angle: phase - std::f64::consts::TAU * (phase / std::f64::consts::TAU).round(),
        }
    }

    /// Largest distance of the sleeve centre from the race centre over the orbit (m).
    pub fn sleeve_reach_m(&self) -> f64 {
        self.sleeve_sag_m.abs() + self.sleeve_orbit.norm()
    }

    /// Largest rotor-sleeve centre distance over the orbit (m).
    pub fn rotor_sleeve_reach_m(&self) -> f64 {
        (self.rotor_sag_m - self.sleeve_sag_m).abs() + (self.rotor_orbit - self.sleeve_orbit).norm()
    }

    /// Whether the levitated orbit already reaches a contact (docs/model.md "Levitated phase"): the sleeve beyond
    /// the CB clearance, or the rotor beyond the buffer's hard stop; and by how much it
    /// misses them.
    pub fn pre_drop(&self, problem: &Problem) -> PreDrop {
        let sleeve = 1.0 - self.sleeve_reach_m() / problem.sleeve.race_clearance_m;
        let buffer = match problem.model.buffer {
            BufferKind::Elastic => {
                1.0 - self.rotor_sleeve_reach_m() / problem.buffer.rotor_clearance_m
            }
            BufferKind::None => f64::INFINITY,
        };
        let margin = sleeve.min(buffer);
        PreDrop {
            contact: margin <= 0.0,
            margin,
        }
    }
}

/// Eq. 1 as a first-order system, state `(X_r, Y_r, X_s, Y_s, X_r', Y_r', X_s', Y_s')`: the
/// transient the closed form skips, for checking it.
pub struct LevitatedSystem {
    m_r: f64,
    m_s: f64,
    k_mb: f64,
    c_mb: f64,
    k_f: f64,
    c_f: f64,
    g: f64,
    unbalance: f64,
    omega: f64,
}

impl LevitatedSystem {
    /// Eq. 1 for a problem with a buffer.
    pub fn new(problem: &Problem) -> Self {
        let omega = problem.spin_speed_rad_per_s();
        LevitatedSystem {
            m_r: problem.rotor.mass_kg,
            m_s: problem.sleeve.mass_kg,
            k_mb: problem.amb.stiffness_n_per_m,
            c_mb: problem.amb.damping_n_s_per_m,
            k_f: problem.buffer.stiffness_n_per_m,
            c_f: problem.buffer.damping_n_s_per_m,
            g: problem.model.gravity_m_per_s2,
            unbalance: problem.rotor.mass_kg * problem.rotor.eccentricity_m * omega * omega,
            omega,
        }
    }

    /// The state derivative at time `t` (s) after the start of the transient.
    pub fn derivative(&self, t: f64, y: &SVector<f64, 8>) -> SVector<f64, 8> {
        let p_r = Vector2::new(y[0], y[1]);
        let p_s = Vector2::new(y[2], y[3]);
        let v_r = Vector2::new(y[4], y[5]);
        let v_s = Vector2::new(y[6], y[7]);
        let buffer = -(p_r - p_s) * self.k_f - (v_r - v_s) * self.c_f;
        let (sin, cos) = (self.omega * t).sin_cos();
        let a_r = (buffer - p_r * self.k_mb - v_r * self.c_mb
            + Vector2::new(
                self.m_r * self.g + self.unbalance * cos,
                self.unbalance * sin,
            ))
            / self.m_r;
        let a_s = (-buffer + Vector2::new(self.m_s * self.g, 0.0)) / self.m_s;
        SVector::<f64, 8>::from_column_slice(&[
            v_r.x, v_r.y, v_s.x, v_s.y, a_r.x, a_r.y, a_s.x, a_s.y,
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper(rpm: f64) -> Problem {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper.toml");
        let mut doc = crate::problem::ProblemDoc::load(&path).expect("bundled problem loads");
        doc.set_assignment(&format!("rotor.speed_rpm={rpm}"))
            .expect("speed override applies");
        doc.resolve().expect("bundled problem is valid")
    }

    #[test]
    fn drop_instants_of_opposite_spins_are_exact_mirror_images() {
        for phase_deg in [0.0f64, 37.0, 200.0] {
            let [forward, backward] = [20000.0, -20000.0]
                .map(|rpm| SteadyState::of(&paper(rpm)).drop_instant(phase_deg.to_radians()));
            let mirror = |v: Vector2<f64>| Vector2::new(v.x, -v.y);
            assert_eq!(backward.rotor_position, mirror(forward.rotor_position));
            assert_eq!(backward.rotor_velocity, mirror(forward.rotor_velocity));
            assert_eq!(backward.sleeve_position, mirror(forward.sleeve_position));
            assert_eq!(backward.sleeve_velocity, mirror(forward.sleeve_velocity));
            assert_eq!(backward.spin_angle, -forward.spin_angle);
            assert!(forward.spin_angle.abs() <= std::f64::consts::PI);
        }
    }

    #[test]
    fn the_rotor_sleeve_reach_is_the_largest_distance_over_the_orbit() {
        // Sampled over a revolution of the drop instant, the rotor - sleeve distance peaks at
        // the closed form's sag difference plus orbit difference (the orbits turn together).
        for rpm in [10000.0, 20000.0, 30000.0] {
            let steady = SteadyState::of(&paper(rpm));
            let sampled = (0..3600)
                .map(|k| {
                    let at = steady.drop_instant(std::f64::consts::TAU * f64::from(k) / 3600.0);
                    (at.rotor_position - at.sleeve_position).norm()
                })
                .fold(0.0, f64::max);
            let reach = steady.rotor_sleeve_reach_m();
            // Measured: below 1e-6 relative (the sampling's cos(pi / 3600) step).
            assert!(
                (sampled / reach - 1.0).abs() < 1e-6,
                "{rpm}: {sampled} against {reach}"
            );
            assert!(
                (steady.rotor_orbit - steady.sleeve_orbit).norm() > 1e-8,
                "{rpm}: the orbits differ"
            );
        }
    }

    #[test]
    fn a_soft_buffer_in_a_wide_race_touches_the_rotor_first() {
        // No unbalance: the sleeve hangs m_s g / K_f below the rotor, so the buffer's margin
        // is 1 - m_s g / (K_f s); with a 0.8 mm race clearance the race is far away.
        let problem = crate::problem::bundled(&[
            "rotor.eccentricity_m=0",
            "sleeve.race_clearance_m=0.8e-3",
            "amb.air_gap_m=1.2e-3",
            "buffer.stiffness_n_per_m=3e4",
        ]);
        let pre = SteadyState::of(&problem).pre_drop(&problem);
        let expected = 1.0
            - problem.sleeve.mass_kg * problem.model.gravity_m_per_s2
                / (problem.buffer.stiffness_n_per_m * problem.buffer.rotor_clearance_m);
        assert!(pre.margin < 0.5, "{pre:?}");
        assert!(
            (pre.margin - expected).abs() < 1e-12,
            "{pre:?} against {expected}"
        );
    }
}
