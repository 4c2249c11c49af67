//! The rotor's brake after the drop: a constant torque against its spin (docs/model.md,
//! "Braking").

/// `T_br sgn(theta_r')`, the sign ramped as the Palmgren drag's is.
#[derive(Debug, Clone, Copy)]
pub struct Brake {
    torque: f64,
    sign_speed: f64,
}

impl Brake {
    /// A brake of `torque_n_m` (`rotor.brake_torque_n_m`, 0 for none) whose sign ramps over
    /// `sign_speed_rad_per_s` (`catcher_bearing.drag_sign_speed_rad_per_s`).
    pub fn new(torque_n_m: f64, sign_speed_rad_per_s: f64) -> Self {
        Brake {
            torque: torque_n_m,
            sign_speed: sign_speed_rad_per_s,
        }
    }

    /// The signed torque (N m) on a rotor spinning at `omega` (rad/s): it opposes the spin,
    /// ramped to zero over the sign speed so that it vanishes at rest.
    #[inline]
    pub fn torque(&self, omega: f64) -> f64 {
        self.torque * (omega / self.sign_speed).clamp(-1.0, 1.0)
    }
}
