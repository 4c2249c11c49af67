//! Hertz point contact of a ball on a race groove: the contact ellipse and its peak pressure
//! by the Hamrock-Brewe approximations (docs/model.md, "Ball contact stress").

use std::f64::consts::PI;

use crate::problem::CatcherBearing;

/// The curvature and elastic constants of one ball-race contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RaceContact {
    /// `R_x` (m): effective radius in the rolling direction.
    pub r_x: f64,
    /// `R_y` (m): effective radius across the groove.
    pub r_y: f64,
    /// `E' = E / (1 - nu^2)` (Pa), ball and race of one material.
    pub e_eff: f64,
}

/// The contact ellipse under one load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    /// Semi-axis across the groove (m), the longer one.
    pub a_m: f64,
    /// Semi-axis in the rolling direction (m).
    pub b_m: f64,
    /// Peak (central) pressure `3 Q / (2 pi a b)` (Pa).
    pub max_pressure_pa: f64,
}

impl RaceContact {
    /// The contact of a ball with the inner (`inner`) or the outer race of `cb`: `R_x =
    /// D_b (d_m -/+ D_b) / (2 d_m)`, `R_y = f D_b / (2 f - 1)` (docs/model.md "Catcher bearing").
    pub fn of(cb: &CatcherBearing, inner: bool) -> Self {
        let (d_b, d_m) = (cb.ball_diameter_m, cb.pitch_diameter_m);
        let sign = if inner { -1.0 } else { 1.0 };
        RaceContact {
            r_x: d_b * (d_m + sign * d_b) / (2.0 * d_m),
            r_y: cb.conformity * d_b / (2.0 * cb.conformity - 1.0),
            e_eff: cb.youngs_modulus_pa / (1.0 - cb.poisson_ratio * cb.poisson_ratio),
        }
    }

    /// Curvature sum radius `R = 1 / (1/R_x + 1/R_y)` (m).
    fn radius(&self) -> f64 {
        1.0 / (1.0 / self.r_x + 1.0 / self.r_y)
    }

    /// Hamrock-Brewe ellipticity `k = a / b`, elliptic integrals `E` and `F`.
    fn ellipticity(&self) -> (f64, f64, f64) {
        let ratio = self.r_y / self.r_x;
        (
            1.0339 * ratio.powf(0.636),
            1.0003 + 0.5968 / ratio,
            1.5277 + 0.6023 * ratio.ln(),
        )
    }

    /// Stiffness `K` (N/m^1.5) of `Q = K delta^1.5`.
    pub fn stiffness(&self) -> f64 {
        let (k, e_int, f_int) = self.ellipticity();
        PI * k * self.e_eff * (2.0 * e_int * self.radius() / (9.0 * f_int.powi(3))).sqrt()
    }

    /// The ellipse under ball load `q` (N): `a = (6 k^2 E Q R / (pi E'))^(1/3)`,
    /// `b = (6 E Q R / (pi k E'))^(1/3)`.
    pub fn ellipse(&self, q: f64) -> Ellipse {
        let q = q.max(0.0);
        let (k, e_int, _) = self.ellipticity();
        let base = 6.0 * e_int * q * self.radius() / (PI * self.e_eff);
        let a = (base * k * k).cbrt();
        let b = (base / k).cbrt();
        Ellipse {
            a_m: a,
            b_m: b,
            max_pressure_pa: if q > 0.0 { 1.5 * q / (PI * a * b) } else { 0.0 },
        }
    }

    /// The ball load (N) at which the peak pressure reaches `pressure` (Pa): the inverse of
    /// [`RaceContact::ellipse`], since the pressure grows as `Q^(1/3)`.
    pub fn load_at_pressure(&self, pressure: f64) -> f64 {
        let at_one_newton = self.ellipse(1.0).max_pressure_pa;
        (pressure / at_one_newton).powi(3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two equal steel spheres of radius `r` pressed together: the Hertz circular case, in
    /// closed form `a^3 = 3 Q R* / (4 E*)`, `p0 = 3 Q / (2 pi a^2)` with `1/R* = 2/r` and
    /// `E* = E' / 2`.
    #[test]
    fn equal_spheres_match_the_closed_form_circle() {
        let r = 5e-3;
        let e_eff = 207e9 / (1.0 - 0.09);
        // Each direction's curvature sum is 2 / r.
        let contact = RaceContact {
            r_x: r / 2.0,
            r_y: r / 2.0,
            e_eff,
        };
        let q = 100.0;
        let a_exact = (3.0 * q * (r / 2.0) / (4.0 * e_eff / 2.0)).cbrt();
        let p_exact = 1.5 * q / (PI * a_exact * a_exact);
        let e = contact.ellipse(q);
        // Hamrock-Brewe put k = 1.0339 and E = 1.5971 at R_y = R_x where the exact values are
        // 1 and pi/2: a 2.8 % long and b 0.6 % short, the pressure 2.2 % low (measured).
        assert!((e.a_m / a_exact - 1.0).abs() < 0.035, "{e:?} vs {a_exact}");
        assert!((e.b_m / a_exact - 1.0).abs() < 0.01, "{e:?} vs {a_exact}");
        assert!(
            (e.max_pressure_pa / p_exact - 1.0).abs() < 0.025,
            "{e:?} vs {p_exact}"
        );
    }

    /// The exact Hertz ellipse, from the complete elliptic integrals `K(m)` and `E(m)` solved
    /// independently of the approximations (Johnson, Contact Mechanics, 1985, section 4.2):
    /// the eccentricity `m = 1 - 1/k^2` satisfies `R_y / R_x = (E / (1 - m) - K) / (K - E)`,
    /// and the semi-axes take the exact `k` and `E` in the formulas above.
    #[test]
    fn bearing_groove_ellipse_matches_the_exact_elliptic_solution() {
        // Complete elliptic integrals by the arithmetic-geometric mean.
        fn integrals(m: f64) -> (f64, f64) {
            let (mut a, mut b) = (1.0f64, (1.0 - m).sqrt());
            let mut c_sum = m / 2.0;
            let mut power = 0.5;
            for _ in 0..30 {
                let (a1, b1) = ((a + b) / 2.0, (a * b).sqrt());
                let c = (a - b) / 2.0;
                power *= 2.0;
                c_sum += power * c * c;
                a = a1;
                b = b1;
            }
            let k = PI / (2.0 * a);
            (k, k * (1.0 - c_sum))
        }
        // The inner contact of the bundled 61905 bearing: D_b 4.762 mm, d_m 33.5 mm, f 0.52.
        let (d_b, d_m, f) = (4.762e-3, 33.5e-3, 0.52);
        let contact = RaceContact {
            r_x: d_b * (d_m - d_b) / (2.0 * d_m),
            r_y: f * d_b / (2.0 * f - 1.0),
            e_eff: 207e9 / 0.91,
        };
        let target = contact.r_y / contact.r_x;
        // Bisection on m = e^2 for the curvature ratio.
        let ratio_of = |m: f64| {
            let (k, e) = integrals(m);
            (e / (1.0 - m) - k) / (k - e)
        };
        let (mut lo, mut hi) = (1e-6, 1.0 - 1e-12);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if ratio_of(mid) < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let m = 0.5 * (lo + hi);
        let (_, e_exact) = integrals(m);
        let k_exact = 1.0 / (1.0 - m).sqrt();
        let q = 200.0;
        let base =
            6.0 * e_exact * q / (PI * contact.e_eff) / (1.0 / contact.r_x + 1.0 / contact.r_y);
        let a_exact = (base * k_exact * k_exact).cbrt();
        let b_exact = (base / k_exact).cbrt();
        let p_exact = 1.5 * q / (PI * a_exact * b_exact);
        let e = contact.ellipse(q);
        // Hamrock and Brewe (1983) give their formulas as within 3 %; here measured: k 1.4 % high,
        // pressure 0.5 % low.
        assert!(
            (e.a_m / e.b_m / k_exact - 1.0).abs() < 0.03,
            "k {} vs {k_exact}",
            e.a_m / e.b_m
        );
        assert!(
            (e.max_pressure_pa / p_exact - 1.0).abs() < 0.01,
            "{e:?} vs {p_exact}"
        );
    }

    #[test]
    fn the_load_at_a_pressure_inverts_the_pressure() {
        let cb_like = RaceContact {
            r_x: 2.04e-3,
            r_y: 61.9e-3,
            e_eff: 227e9,
        };
        let q = cb_like.load_at_pressure(4.2e9);
        assert!((cb_like.ellipse(q).max_pressure_pa / 4.2e9 - 1.0).abs() < 1e-12);
    }
}
