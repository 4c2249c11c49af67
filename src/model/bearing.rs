//! The catcher bearing: ball-race stiffness from Hertz theory, the ball force on the inner
//! race (paper eqs. 7-9, or the Hertz law they linearise) and Palmgren's drag torque (eqs.
//! 5-6). docs/model.md "Catcher bearing".

use std::f64::consts::PI;

use nalgebra::Vector2;

use super::cube_root::cube_root;
use super::hertz_stress::RaceContact;
use crate::problem::{BearingForm, CatcherBearing};

/// Most balls a bearing may have (the problem validation enforces it).
pub const MAX_BALLS: usize = 64;

/// `K_n` (N/m^1.5): inner and outer contacts in series, or the problem's override.
pub fn ball_stiffness(cb: &CatcherBearing) -> f64 {
    cb.ball_stiffness_n_per_m1_5.unwrap_or_else(|| {
        let k_i = RaceContact::of(cb, true).stiffness();
        let k_o = RaceContact::of(cb, false).stiffness();
        (k_i.powf(-2.0 / 3.0) + k_o.powf(-2.0 / 3.0)).powf(-1.5)
    })
}

/// The ball set's reaction on the inner race.
#[derive(Debug, Clone, Copy)]
pub struct BallReaction {
    /// Force the balls exert on the race is `-force` (N); `force` is what the race pushes
    /// into the balls.
    pub force: Vector2<f64>,
    /// Support stiffness along X and Y (N/m): eq. 7, or the tangent stiffness of the Hertz law.
    pub stiffness: Vector2<f64>,
}

/// The balls of the `n_cb` lumped bearings.
#[derive(Debug, Clone)]
pub struct BallSet {
    form: BearingForm,
    /// `n_cb K_n` (N/m^1.5).
    k_total: f64,
    /// `n_cb`.
    bearings: f64,
    clearance: f64,
    count: usize,
    sin_psi: [f64; MAX_BALLS],
    cos_psi: [f64; MAX_BALLS],
    /// Cage angle per race angle: `(1 - D_b / d_m) / 2` with the outer race fixed.
    cage_ratio: f64,
}

impl BallSet {
    /// The ball set of a problem's catcher bearing.
    pub fn new(cb: &CatcherBearing, form: BearingForm) -> Self {
        let count = cb.ball_count as usize;
        let mut sin_psi = [0.0; MAX_BALLS];
        let mut cos_psi = [0.0; MAX_BALLS];
        let offset = cb.ball_offset_deg.to_radians();
        for (i, k) in mirror_order(count).enumerate() {
            // eq. 9, plus the offset of the first ball. The ball opposite the first (even Z)
            // is its own mirror image, so its sine must be exactly -sin(offset): sin of the
            // rounded pi + offset is not (1.2e-16 for no offset).
            let (sin, cos) = if 2 * k.unsigned_abs() as usize == count {
                let (sin, cos) = offset.sin_cos();
                (-sin, -cos)
            } else {
                (2.0 * PI * k as f64 / count as f64 + offset).sin_cos()
            };
            sin_psi[i] = sin;
            cos_psi[i] = cos;
        }
        BallSet {
            form,
            k_total: f64::from(cb.count) * ball_stiffness(cb),
            bearings: f64::from(cb.count),
            clearance: cb.radial_clearance_m,
            count,
            sin_psi,
            cos_psi,
            cage_ratio: 0.5 * (1.0 - cb.ball_diameter_m / cb.pitch_diameter_m),
        }
    }

    /// The reaction at race displacement `p_b`, with `n` the sleeve's direction in the race
    /// (the paper's `phi`: `n = (sin phi, cos phi)`) and `theta_b` the race's spin angle.
    #[inline]
    pub fn reaction(&self, p_b: Vector2<f64>, n: Vector2<f64>, theta_b: f64) -> BallReaction {
        match self.form {
            BearingForm::PaperLinearised => self.paper_linearised(p_b, n),
            BearingForm::Hertz => self.hertz(p_b, theta_b),
        }
    }

    /// The load (N) on the most loaded ball of one bearing, when the ball set pushes back on
    /// the race with `force` (the reaction's `force`) at race displacement `p_b`.
    ///
    /// The loads follow the Hertz distribution `Q_i ~ zeta_i^(3/2)` of the deflections, scaled
    /// so that together they carry `force`: under the Hertz form that is `K_n zeta_max^(3/2)`
    /// itself; the paper-linearised form is stiffer than the Hertz law it linearises (its
    /// deflections are smaller), and the scaling restores equilibrium with the force it
    /// transmits (docs/model.md, "Ball contact stress").
    pub fn max_ball_load(
        &self,
        p_b: Vector2<f64>,
        n: Vector2<f64>,
        theta_b: f64,
        force: Vector2<f64>,
    ) -> f64 {
        let (sin_turn, cos_turn) = self.turn(n, theta_b);
        let mut shape = Vector2::zeros();
        let mut largest = 0.0f64;
        for i in 0..self.count {
            let (s, c) = self.direction(i, sin_turn, cos_turn);
            let zeta = p_b.x * s + p_b.y * c - self.clearance;
            if zeta > 0.0 {
                let w = zeta * zeta.sqrt();
                shape += Vector2::new(s, c) * w;
                largest = largest.max(w);
            }
        }
        let spread = shape.norm();
        if spread > 0.0 {
            largest * force.norm() / spread / self.bearings
        } else {
            0.0
        }
    }

    /// Sine and cosine of the angle the ball set is turned by: the sleeve's direction `n`
    /// for the paper-linearised form (eq. 9's `phi`), the cage angle for the Hertz form.
    fn turn(&self, n: Vector2<f64>, theta_b: f64) -> (f64, f64) {
        match self.form {
            BearingForm::PaperLinearised => (n.x, n.y),
            BearingForm::Hertz => self.cage_turn(theta_b),
        }
    }

    /// Sine and cosine of the angle the Hertz ball set is turned by at race spin angle
    /// `theta_b`: the cage angle, whatever the form, since the Hertz ball potential of the
    /// energy account turns with the cage under the paper-linearised form too.
    fn cage_turn(&self, theta_b: f64) -> (f64, f64) {
        // Ball 1 sits at the bottom (+X, beta = pi/2) before the race turns; a cage turn in
        // the spin sense (X towards Y) lowers beta. sin and cos of beta = pi/2 - cage angle
        // are taken as cos and sin of the cage angle: exactly odd in it, unlike the sine of
        // the rounded pi/2 - cage angle.
        let (sin_cage, cos_cage) = (self.cage_ratio * theta_b).sin_cos();
        (cos_cage, sin_cage)
    }

    /// `(sin, cos)` of ball `i`'s line, `psi_i` turned by `(sin_turn, cos_turn)`.
    #[inline]
    fn direction(&self, i: usize, sin_turn: f64, cos_turn: f64) -> (f64, f64) {
        (
            self.sin_psi[i] * cos_turn + self.cos_psi[i] * sin_turn,
            self.cos_psi[i] * cos_turn - self.sin_psi[i] * sin_turn,
        )
    }

    /// Sums `ball(sin, cos)` over the balls, where `(sin, cos)` are those of `psi_i` turned
    /// by the angle `(sin_turn, cos_turn)`. Each ball is added to its mirror partner before
    /// the running sum (see [`mirror_order`]): floating-point addition commutes but does not
    /// associate, so only this order gives a mirror image of a drop exactly mirrored forces.
    #[inline]
    fn sum_balls(
        &self,
        sin_turn: f64,
        cos_turn: f64,
        ball: impl Fn(f64, f64) -> [Vector2<f64>; 2],
    ) -> [Vector2<f64>; 2] {
        let at = |i: usize| {
            let (s, c) = self.direction(i, sin_turn, cos_turn);
            ball(s, c)
        };
        let mut sum = at(0);
        let mut i = 1;
        while i < self.count {
            let [a, b] = at(i);
            let [c, d] = if i + 1 < self.count {
                at(i + 1)
            } else {
                [Vector2::zeros(); 2]
            };
            sum[0] += a + c;
            sum[1] += b + d;
            i += 2;
        }
        sum
    }

    /// Eqs. 7-8: `K_bx = n_cb 3/2 K_n sum zeta_i^(1/2) sin^2(psi_i + phi)`, likewise `K_by`
    /// with `cos^2`, and the force `(K_bx X_b, K_by Y_b)`.
    fn paper_linearised(&self, p_b: Vector2<f64>, n: Vector2<f64>) -> BallReaction {
        let [k, _] = self.sum_balls(n.x, n.y, |s, c| {
            let zeta = p_b.x * s + p_b.y * c - self.clearance;
            if zeta > 0.0 {
                let k_ball = 1.5 * self.k_total * zeta.sqrt();
                [
                    Vector2::new(k_ball * s * s, k_ball * c * c),
                    Vector2::zeros(),
                ]
            } else {
                [Vector2::zeros(); 2]
            }
        });
        BallReaction {
            force: p_b.component_mul(&k),
            stiffness: k,
        }
    }

    /// The Hertz law: ball `i`, on the line at angle `beta_i` from `Y` towards `X`, pushes
    /// with `n_cb K_n zeta_i^(3/2)`; the set turns with the cage.
    fn hertz(&self, p_b: Vector2<f64>, theta_b: f64) -> BallReaction {
        let (sin_turn, cos_turn) = self.cage_turn(theta_b);
        let [k, force] = self.sum_balls(sin_turn, cos_turn, |s, c| {
            let zeta = p_b.x * s + p_b.y * c - self.clearance;
            if zeta > 0.0 {
                let root = zeta.sqrt();
                let f = self.k_total * zeta * root;
                let k_ball = 1.5 * self.k_total * root;
                [
                    Vector2::new(k_ball * s * s, k_ball * c * c),
                    Vector2::new(f * s, f * c),
                ]
            } else {
                [Vector2::zeros(); 2]
            }
        });
        BallReaction {
            force,
            stiffness: k,
        }
    }

    /// Power (W) the ball set puts into the race beyond what the Hertz ball potential stores,
    /// at race displacement `p_b`, velocity `v_b`, spin angle `theta_b` and speed `omega_b`
    /// when it pushes back with `force`: `-(F_ball - F_hertz) . p_b'` (zero under the Hertz
    /// form) plus `-dV/dtheta_b theta_b'`, the cage turning the loaded set, with
    /// `dV/dtheta_b = -cage ratio (p_b x F_hertz)`.
    pub fn unstored_power(
        &self,
        p_b: Vector2<f64>,
        v_b: Vector2<f64>,
        theta_b: f64,
        omega_b: f64,
        force: Vector2<f64>,
    ) -> f64 {
        let hertz = self.hertz(p_b, theta_b).force;
        let excess = match self.form {
            BearingForm::Hertz => 0.0,
            BearingForm::PaperLinearised => -(force - hertz).dot(&v_b),
        };
        excess - self.cage_ratio * (p_b.x * hertz.y - p_b.y * hertz.x) * omega_b
    }

    /// Elastic energy in the balls (J) under the Hertz law; the paper-linearised force has no
    /// potential (docs/model.md "Catcher bearing").
    pub fn hertz_potential(&self, p_b: Vector2<f64>, theta_b: f64) -> f64 {
        let beta0 = PI / 2.0 - self.cage_ratio * theta_b;
        (0..self.count)
            .map(|i| {
                let beta_i = (self.sin_psi[i].atan2(self.cos_psi[i])) + beta0;
                let zeta = p_b.x * beta_i.sin() + p_b.y * beta_i.cos() - self.clearance;
                if zeta > 0.0 {
                    0.4 * self.k_total * zeta.powf(2.5)
                } else {
                    0.0
                }
            })
            .sum()
    }
}

/// Ball indices `k` (ball `i` sits at `psi = 2 pi k / Z`) in the order 0, 1, -1, 2, -2, ...
/// (and Z/2 last for even Z), so that each ball's mirror image about X follows it, with angles
/// computed from `k` and `-k` so that they are exact negatives.
fn mirror_order(count: usize) -> impl Iterator<Item = i64> {
    let count = count as i64;
    (0..count).map(move |i| if i % 2 == 1 { i / 2 + 1 } else { -(i / 2) })
}

/// Palmgren's drag torque of the `n_cb` bearings (eqs. 5-6, corrected as in docs/model.md "Catcher bearing").
#[derive(Debug, Clone, Copy)]
pub struct Drag {
    f_l_d_m: f64,
    /// Viscous torque coefficient (N m) before the speed factor: `n_cb 1e-7 f_0 d_m^3 / 1000`.
    viscous: f64,
    nu0: f64,
    sign_speed: f64,
}

/// `nu_0 n` (cSt rpm) below which the viscous torque takes its floor value.
const VISCOUS_FLOOR_PRODUCT: f64 = 2000.0;

impl Drag {
    /// The drag of a problem's catcher bearings.
    pub fn new(cb: &CatcherBearing) -> Self {
        let d_m_mm = cb.pitch_diameter_m * 1e3;
        Drag {
            f_l_d_m: cb.palmgren_f_l * cb.pitch_diameter_m,
            viscous: f64::from(cb.count) * 1e-7 * cb.palmgren_f_0 * d_m_mm.powi(3) / 1000.0,
            nu0: cb.oil_viscosity_cst,
            sign_speed: cb.drag_sign_speed_rad_per_s,
        }
    }

    /// Magnitude of `T_b` (N m) at normal force `f_n` (N, all bearings) and race speed
    /// `omega_b` (rad/s).
    #[inline]
    pub fn magnitude(&self, f_n: f64, omega_b: f64) -> f64 {
        // T_l = n_cb f_l (F_n / n_cb) d_m: the bearing count cancels.
        let load = self.f_l_d_m * f_n;
        let product = self.nu0 * omega_b.abs() * 30.0 / PI;
        let viscous = if product >= VISCOUS_FLOOR_PRODUCT {
            // (nu_0 n)^(2/3) by a cube root: cheaper than powf and as exact.
            let c = cube_root(product);
            self.viscous * c * c
        } else {
            // 160e-7 = 1e-7 x 160 (docs/model.md "Catcher bearing"; the paper's 320e-7 already holds n_cb = 2).
            self.viscous * 160.0
        };
        load + viscous
    }

    /// Signed `T_b sgn(theta_b')` (N m), the sign ramped over `drag_sign_speed` so the torque
    /// vanishes at rest.
    #[inline]
    pub fn torque(&self, f_n: f64, omega_b: f64) -> f64 {
        self.magnitude(f_n, omega_b) * (omega_b / self.sign_speed).clamp(-1.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bundled() -> CatcherBearing {
        crate::problem::bundled(&[]).catcher_bearing
    }

    #[test]
    fn the_most_loaded_ball_carries_stribecks_share_of_a_radial_load() {
        // Zero clearance, 12 balls, one at the bottom, the race pushed straight down: the
        // loads go as cos^(3/2) of each ball's deflection, cos psi^(3/2 + 1) projected, so the
        // bottom ball carries F_r / (1 + 2 cos^(5/2) 30 deg + 2 cos^(5/2) 60 deg) per bearing
        // (Stribeck; Z / that sum = 4.365, his 4.37).
        let cb = CatcherBearing {
            radial_clearance_m: 0.0,
            ..bundled()
        };
        let share = 1.0
            + 2.0 * 30f64.to_radians().cos().powf(2.5)
            + 2.0 * 60f64.to_radians().cos().powf(2.5);
        let down = Vector2::new(1.0, 0.0);
        for form in [BearingForm::Hertz, BearingForm::PaperLinearised] {
            let balls = BallSet::new(&cb, form);
            let p_b = Vector2::new(3e-6, 0.0);
            let reaction = balls.reaction(p_b, down, 0.0);
            let per_bearing = reaction.force.norm() / f64::from(cb.count);
            let q = balls.max_ball_load(p_b, down, 0.0, reaction.force);
            assert!(
                (q / (per_bearing / share) - 1.0).abs() < 1e-12,
                "{form:?}: {q} N of {per_bearing} N"
            );
        }
    }

    #[test]
    fn under_the_hertz_law_the_most_loaded_ball_carries_k_n_zeta_to_the_three_halves() {
        let cb = bundled();
        let balls = BallSet::new(&cb, BearingForm::Hertz);
        let p_b = Vector2::new(4e-6, 1e-6);
        let reaction = balls.reaction(p_b, Vector2::new(1.0, 0.0), 0.3);
        let q = balls.max_ball_load(p_b, Vector2::new(1.0, 0.0), 0.3, reaction.force);
        let beta0 = PI / 2.0 - balls.cage_ratio * 0.3;
        let largest = (0..balls.count)
            .map(|i| {
                let beta = balls.sin_psi[i].atan2(balls.cos_psi[i]) + beta0;
                (p_b.x * beta.sin() + p_b.y * beta.cos() - cb.radial_clearance_m).max(0.0)
            })
            .fold(0.0, f64::max);
        let expected = ball_stiffness(&cb) * largest.powf(1.5);
        assert!((q / expected - 1.0).abs() < 1e-12, "{q} vs {expected}");
    }

    #[test]
    fn the_unstored_power_is_held_to_the_hertz_potential_under_either_form() {
        // The energy account counts the Hertz ball potential V(p_b, theta_b) whatever the
        // form, so the ball set's unstored power must be what is left once V's own rate is
        // taken out: with F the reaction (pushing the race back, so the race gains -F . v_b),
        // `P + F . v_b = dV/dt` along (v_b, omega_b), taken here by central differences.
        let cb = bundled();
        let (p_b, v_b) = (Vector2::new(3e-6, -1.2e-6), Vector2::new(0.02, 0.05));
        let (theta_b, omega_b) = (0.37, 150.0);
        for form in [BearingForm::PaperLinearised, BearingForm::Hertz] {
            let balls = BallSet::new(&cb, form);
            let force = balls.reaction(p_b, Vector2::new(0.6, 0.8), theta_b).force;
            let v = |p: Vector2<f64>, theta: f64| balls.hertz_potential(p, theta);
            let dt = 1e-9;
            let rate = (v(p_b + v_b * dt, theta_b + omega_b * dt)
                - v(p_b - v_b * dt, theta_b - omega_b * dt))
                / (2.0 * dt);
            let power = balls.unstored_power(p_b, v_b, theta_b, omega_b, force) + force.dot(&v_b);
            assert!(
                rate.abs() > 1e-3,
                "{form:?}: the race must load the balls: {rate}"
            );
            assert!(
                (power - rate).abs() < 1e-5 * rate.abs(),
                "{form:?}: P + F.v = {power} W against dV/dt = {rate} W"
            );
        }
    }

    #[test]
    fn balls_are_ordered_next_to_their_mirror_partners() {
        let order = |count| mirror_order(count).collect::<Vec<_>>();
        assert_eq!(order(12), [0, 1, -1, 2, -2, 3, -3, 4, -4, 5, -5, 6]);
        assert_eq!(order(11), [0, 1, -1, 2, -2, 3, -3, 4, -4, 5, -5]);
        assert_eq!(order(1), [0]);
    }
}
