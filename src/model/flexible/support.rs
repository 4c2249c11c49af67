//! The flexible rotor's supports that depend on the spin, its seals and the AMBs read from
//! ROSS's cross-coupled or speed-dependent bearings (docs/model.md, "Seals and speed-dependent
//! bearings"): each coefficient a cubic spline of the spin speed through the values given,
//! held at its end values beyond them (the cross-coupled ones falling to none at rest below
//! the lowest speed), and mirrored for a negative spin.

use nalgebra::{DMatrix, DVector, Matrix2};

use super::assembly::{Assembly, LinearSystem, NODE_DOF};
use crate::problem::{FlexibleRotor, LinearSupport};

/// One coefficient as a function of spin speed: the not-a-knot cubic spline through its
/// points (FITPACK's interpolating spline; ROSS's `UnivariateSpline` smooths the same points
/// by about one unit each), a parabola through three, a line through two, a constant for one.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    x: Vec<f64>,
    y: Vec<f64>,
    /// The spline's second derivative at each point.
    second: Vec<f64>,
}

impl Curve {
    /// The curve through `(x[i], y[i])`, `x` strictly increasing (the problem checks it).
    pub fn new(x: &[f64], y: &[f64]) -> Curve {
        let n = x.len();
        let second = if n < 3 {
            vec![0.0; n]
        } else {
            let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
            let mut a = DMatrix::zeros(n, n);
            let mut b = DVector::zeros(n);
            for i in 1..n - 1 {
                a[(i, i - 1)] = h[i - 1];
                a[(i, i)] = 2.0 * (h[i - 1] + h[i]);
                a[(i, i + 1)] = h[i];
                b[i] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
            }
            if n == 3 {
                // One parabola: the same second derivative at every point.
                a[(0, 0)] = 1.0;
                a[(0, 1)] = -1.0;
                a[(2, 1)] = 1.0;
                a[(2, 2)] = -1.0;
            } else {
                // Not-a-knot: the third derivative is continuous across the second point and
                // the last but one, so the first two pieces are one cubic, as are the last two.
                a[(0, 0)] = h[1];
                a[(0, 1)] = -(h[0] + h[1]);
                a[(0, 2)] = h[0];
                let m = n - 1;
                a[(m, m - 2)] = h[m - 1];
                a[(m, m - 1)] = -(h[m - 2] + h[m - 1]);
                a[(m, m)] = h[m - 2];
            }
            let solved = a.lu().solve(&b).unwrap_or_else(|| DVector::zeros(n));
            solved.iter().copied().collect()
        };
        Curve {
            x: x.to_vec(),
            y: y.to_vec(),
            second,
        }
    }

    /// The value at `at`, the end value beyond either end.
    pub fn value(&self, at: f64) -> f64 {
        let n = self.x.len();
        if n == 1 || at <= self.x[0] {
            return self.y[0];
        }
        if at >= self.x[n - 1] {
            return self.y[n - 1];
        }
        let i = self.x.partition_point(|&x| x <= at).clamp(1, n - 1) - 1;
        let h = self.x[i + 1] - self.x[i];
        let t = at - self.x[i];
        let (m0, m1) = (self.second[i], self.second[i + 1]);
        let slope = (self.y[i + 1] - self.y[i]) / h - h * (2.0 * m0 + m1) / 6.0;
        self.y[i] + t * (slope + t * (0.5 * m0 + t * (m1 - m0) / (6.0 * h)))
    }
}

/// A seal or AMB ready to evaluate: its node and its eight coefficient curves.
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    /// The node it acts at.
    pub node: usize,
    /// `k_xx`, `k_xy`, `k_yx`, `k_yy`, then `c_xx`, `c_xy`, `c_yx`, `c_yy`.
    curves: [Curve; 8],
}

impl Support {
    /// The curves of `support`.
    pub fn new(support: &LinearSupport) -> Support {
        let x = &support.frequency_rad_per_s;
        let curve = |i: usize| {
            let values = if i < 4 {
                &support.stiffness_n_per_m[i]
            } else {
                &support.damping_n_s_per_m[i - 4]
            };
            Curve::new(x, values)
        };
        Support {
            node: support.node,
            curves: std::array::from_fn(curve),
        }
    }

    /// Stiffness `K` (N/m) and damping `C` (N s/m) at spin `spin_rad_per_s`. A negative spin
    /// is the mirror image (`Y` to `-Y`) of the positive one the coefficients are given for,
    /// which turns the cross-coupled terms' signs.
    pub fn at(&self, spin_rad_per_s: f64) -> (Matrix2<f64>, Matrix2<f64>) {
        let speed = spin_rad_per_s.abs();
        // Below the lowest speed given the cross-coupled terms fall in proportion to the
        // speed, to none at rest: they come from the fluid's swirl, which the spin drives.
        let lowest = self.curves[0].x[0];
        let swirl = if speed < lowest { speed / lowest } else { 1.0 };
        let cross = if spin_rad_per_s < 0.0 { -swirl } else { swirl };
        let matrix = |first: usize| {
            let v = |j: usize| self.curves[first + j].value(speed);
            Matrix2::new(v(0), cross * v(1), cross * v(2), v(3))
        };
        (matrix(0), matrix(4))
    }
}

/// `supports` ready to evaluate.
pub fn supports_of(supports: &[LinearSupport]) -> Vec<Support> {
    supports.iter().map(Support::new).collect()
}

/// `system` with every support's stiffness and damping at spin `spin_rad_per_s` added at its
/// node's `(X, Y)`.
pub fn with_supports(
    system: &LinearSystem,
    supports: &[Support],
    spin_rad_per_s: f64,
) -> LinearSystem {
    let mut out = system.clone();
    for support in supports {
        let (k, c) = support.at(spin_rad_per_s);
        let d = NODE_DOF * support.node;
        for r in 0..2 {
            for s in 0..2 {
                out.stiffness[(d + r, d + s)] += k[(r, s)];
                out.damping[(d + r, d + s)] += c[(r, s)];
            }
        }
    }
    out
}

/// The linear system of `rotor` on its AMBs (those that depend on the spin too) and seals,
/// spinning at `spin_rad_per_s`.
pub fn rotor_system(rotor: &FlexibleRotor, spin_rad_per_s: f64) -> LinearSystem {
    let system = Assembly::new(rotor).system;
    if rotor.seals.is_empty() && rotor.coupled_ambs.is_empty() {
        return system;
    }
    with_supports(&system, &spin_supports(rotor), spin_rad_per_s)
}

/// Every support of `rotor` that depends on the spin: its coupled AMBs and its seals.
pub fn spin_supports(rotor: &FlexibleRotor) -> Vec<Support> {
    supports_of(&rotor.coupled_ambs)
        .into_iter()
        .chain(supports_of(&rotor.seals))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_curve_reproduces_a_cubic_and_holds_its_ends() {
        let cubic = |x: f64| 2.0 - 3.0 * x + 0.5 * x * x - 0.25 * x * x * x;
        let x = [0.0, 0.4, 1.5, 2.0, 3.1, 4.0];
        let y = x.map(cubic);
        let curve = Curve::new(&x, &y);
        for at in [0.0, 0.1, 0.9, 1.7, 2.5, 3.9, 4.0] {
            assert!((curve.value(at) - cubic(at)).abs() < 1e-12, "{at}");
        }
        assert_eq!(curve.value(-1.0), y[0]);
        assert_eq!(curve.value(9.0), y[5]);
    }

    #[test]
    fn three_points_give_their_parabola_two_a_line_one_a_constant() {
        let parabola = Curve::new(&[1.0, 2.0, 4.0], &[1.0, 4.0, 16.0]);
        assert!((parabola.value(3.0) - 9.0).abs() < 1e-12);
        let line = Curve::new(&[1.0, 3.0], &[10.0, 20.0]);
        assert!((line.value(2.5) - 17.5).abs() < 1e-12);
        assert_eq!(Curve::new(&[5.0], &[7.0]).value(100.0), 7.0);
    }

    #[test]
    fn a_negative_spin_mirrors_the_cross_coupled_terms_which_fall_to_none_at_rest() {
        let seal = Support::new(&LinearSupport {
            node: 0,
            frequency_rad_per_s: vec![100.0, 200.0],
            stiffness_n_per_m: [1.0, 2.0, -2.0, 1.0].map(|v| vec![v, 2.0 * v]),
            damping_n_s_per_m: [3.0, 0.5, -0.5, 3.0].map(|v| vec![v, v]),
        });
        let (k, c) = seal.at(150.0);
        let (k_back, c_back) = seal.at(-150.0);
        assert_eq!(k, Matrix2::new(1.5, 3.0, -3.0, 1.5));
        assert_eq!(k_back, Matrix2::new(1.5, -3.0, 3.0, 1.5));
        assert_eq!((c[(0, 1)], c_back[(0, 1)]), (0.5, -0.5));
        // Below 100 rad/s the direct terms hold and the cross-coupled ones fall to none.
        let (k_slow, c_slow) = seal.at(25.0);
        assert_eq!(k_slow, Matrix2::new(1.0, 0.5, -0.5, 1.0));
        assert_eq!((c_slow[(0, 0)], c_slow[(0, 1)]), (3.0, 0.125));
        assert_eq!(seal.at(0.0).0, Matrix2::new(1.0, 0.0, 0.0, 1.0));
    }
}
