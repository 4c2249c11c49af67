//! The damped modes of a linear rotor system at a spin speed (docs/model.md, "Flexible
//! rotor", "Modes"): the eigenvalues of its first-order form, each mode's shape by inverse
//! iteration, and its whirl from the rotation sense of its orbits.

use nalgebra::{Complex, DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::assembly::{LinearSystem, NODE_DOF};
use crate::{Error, Result};

/// The sense in which a mode's orbits turn, measured against the spin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Whirl {
    /// Every orbit turns with the spin.
    Forward,
    /// Every orbit turns against the spin.
    Backward,
    /// Some orbits turn with the spin and some against it.
    Mixed,
    /// Every orbit is a straight line (a planar mode of a rotor on unequal supports at rest):
    /// no sense of rotation.
    Linear,
}

impl Whirl {
    /// The name written in JSON and tables.
    pub fn name(self) -> &'static str {
        match self {
            Whirl::Forward => "forward",
            Whirl::Backward => "backward",
            Whirl::Mixed => "mixed",
            Whirl::Linear => "linear",
        }
    }
}

/// One damped mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mode {
    /// Damped natural frequency `Im(lambda) / 2 pi` (Hz).
    pub frequency_hz: f64,
    /// Undamped-equivalent natural frequency `|lambda| / 2 pi` (Hz), ROSS's `wn`.
    pub natural_frequency_hz: f64,
    /// Damping ratio `-Re(lambda) / |lambda|`.
    pub damping_ratio: f64,
    /// Whirl sense.
    pub whirl: Whirl,
    /// The mode's lateral shape at each rotor node, as [`lateral_deflection`] gives it (largest
    /// 1); empty where only the frequencies are computed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub shape: Vec<f64>,
}

/// Two eigenvalues closer than this, relative to their size, are one repeated eigenvalue: an
/// isotropic rotor's forward and backward modes at rest, whose shapes are then chosen as the
/// two circular whirls of the eigenspace.
const REPEATED: f64 = 1e-7;

/// An orbit whose two circular components differ by less than this share of their sum is a
/// straight line.
const LINEAR: f64 = 1e-6;

/// An orbit smaller than this share of the mode's largest one has no say in its whirl.
const NEGLIGIBLE: f64 = 1e-6;

/// A complex eigenvalue with a larger damping ratio is not an oscillation: its orbit shrinks
/// by `exp(-2 pi zeta / sqrt(1 - zeta^2))`, more than `e^-44`, in one period. Spin gives an
/// overdamped motion (a sleeve on a stiffly damped buffer) a small imaginary part, a slow
/// turning of its decaying orbit (0.03 Hz beside a 92 Hz decay rate); such roots are left
/// out with the real ones.
pub const OSCILLATING_DAMPING_RATIO: f64 = 0.99;

/// The oscillating modes of `system` spinning at `spin_rad_per_s`, in ascending damped
/// frequency; overdamped eigenvalues (real, or with a damping ratio above
/// [`OSCILLATING_DAMPING_RATIO`]) are left out.
pub fn damped_modes(system: &LinearSystem, spin_rad_per_s: f64) -> Result<Vec<Mode>> {
    Ok(shaped_modes(system, spin_rad_per_s)?
        .into_iter()
        .map(|(mode, _)| mode)
        .collect())
}

/// [`damped_modes`] with each mode's complex shape, one entry per degree of freedom of
/// `system` (a repeated pair's shapes are its two circular whirls).
pub fn shaped_modes(
    system: &LinearSystem,
    spin_rad_per_s: f64,
) -> Result<Vec<(Mode, DVector<Complex<f64>>)>> {
    let n = system.mass.nrows();
    let internal = |key: &str, expected: &str| Error::Internal {
        origin: "flexible rotor modes".into(),
        key: key.into(),
        value: format!("{n} degrees of freedom"),
        expected: expected.into(),
    };
    let mass_inverse = system
        .mass
        .clone()
        .cholesky()
        .ok_or_else(|| internal("mass", "a positive definite mass matrix"))?
        .inverse();
    let rate = &system.damping + &system.gyroscopic * spin_rad_per_s;
    let stiffness = &mass_inverse * &system.stiffness;
    // Velocities scaled by the largest natural frequency's order keep both blocks of the
    // first-order matrix of one size, so the Schur form's rounding is relative to the
    // eigenvalues rather than to their squares.
    let scale = stiffness.abs().column_sum().max().sqrt().max(1.0);
    let mut first_order = DMatrix::zeros(2 * n, 2 * n);
    first_order.view_mut((0, n), (n, n)).fill_diagonal(scale);
    first_order
        .view_mut((n, 0), (n, n))
        .copy_from(&(-&stiffness / scale));
    first_order
        .view_mut((n, n), (n, n))
        .copy_from(&(-&mass_inverse * &rate));
    let schur = nalgebra::Schur::try_new(first_order, f64::EPSILON, 1000 * n)
        .ok_or_else(|| internal("eigenvalues", "a converged Schur decomposition"))?;
    let pencil = Pencil {
        system,
        rate: rate.map(Complex::from),
    };
    let mut eigenvalues: Vec<Complex<f64>> = schur
        .complex_eigenvalues()
        .iter()
        .filter(|lambda| lambda.im > 1e-9 * lambda.norm())
        .map(|&lambda| pencil.refined(lambda))
        .filter(|lambda| -lambda.re <= OSCILLATING_DAMPING_RATIO * lambda.norm())
        .collect();
    eigenvalues.sort_by(|p, q| p.im.total_cmp(&q.im));
    let mut modes = Vec::with_capacity(eigenvalues.len());
    let mut i = 0;
    while i < eigenvalues.len() {
        let lambda = eigenvalues[i];
        let repeated = eigenvalues
            .get(i + 1)
            .is_some_and(|next| (next - lambda).norm() <= REPEATED * lambda.norm());
        if repeated {
            let pair = [lambda, eigenvalues[i + 1]];
            for (lambda, whirl, shape) in pencil.circular_pair(pair, spin_rad_per_s) {
                modes.push((mode(lambda, whirl), shape));
            }
            i += 2;
        } else {
            let shape = pencil.shape(lambda, 0);
            let whirl = whirl(system, &shape, spin_rad_per_s);
            modes.push((mode(lambda, whirl), shape));
            i += 1;
        }
    }
    modes.sort_by(|p, q| p.0.frequency_hz.total_cmp(&q.0.frequency_hz));
    Ok(modes)
}

/// A damping ratio this small is the eigensolver's rounding of an undamped mode's (some
/// 1e-16 either side of zero on ROSS's undamped example), and is given as 0: a negative one
/// would read as an unstable mode.
const ROUNDING_ZETA: f64 = 1e-9;

fn mode(lambda: Complex<f64>, whirl: Whirl) -> Mode {
    let two_pi = std::f64::consts::TAU;
    let zeta = -lambda.re / lambda.norm();
    Mode {
        frequency_hz: lambda.im / two_pi,
        natural_frequency_hz: lambda.norm() / two_pi,
        damping_ratio: if zeta.abs() < ROUNDING_ZETA {
            0.0
        } else {
            zeta
        },
        whirl,
        shape: Vec::new(),
    }
}

/// The lateral deflection of `shape` at each of the first `nodes` nodes: the plane (X or Y)
/// that moves most, turned to the phase of its largest excursion, scaled to 1 there.
pub fn lateral_deflection(shape: &DVector<Complex<f64>>, nodes: usize) -> Vec<f64> {
    let plane = |offset: usize| -> Vec<Complex<f64>> {
        (0..nodes).map(|n| shape[NODE_DOF * n + offset]).collect()
    };
    let size = |v: &[Complex<f64>]| v.iter().map(|z| z.norm_sqr()).sum::<f64>();
    let (x, y) = (plane(0), plane(1));
    let moving = if size(&x) >= size(&y) { x } else { y };
    let largest = moving
        .iter()
        .copied()
        .max_by(|p, q| p.norm().total_cmp(&q.norm()))
        .unwrap_or(Complex::from(1.0));
    if largest.norm() == 0.0 {
        return vec![0.0; nodes];
    }
    moving.iter().map(|z| (z / largest).re).collect()
}

/// The quadratic pencil `lambda^2 M + lambda (C + omega G) + K` of a system.
struct Pencil<'a> {
    system: &'a LinearSystem,
    rate: DMatrix<Complex<f64>>,
}

/// Inverse-iteration steps for a mode shape, and refinements of an eigenvalue.
const STEPS: usize = 3;

impl Pencil<'_> {
    fn dynamic(&self, lambda: Complex<f64>) -> DMatrix<Complex<f64>> {
        let complex = |m: &DMatrix<f64>| m.map(Complex::from);
        complex(&self.system.mass) * (lambda * lambda)
            + &self.rate * lambda
            + complex(&self.system.stiffness)
    }

    /// The right (or, `left`, the left) null vector of the pencil at `lambda` by inverse
    /// iteration from start vector `start` (0, 1, ...: independent starts span a repeated
    /// eigenvalue's space).
    fn null_vector(&self, lambda: Complex<f64>, start: usize, left: bool) -> DVector<Complex<f64>> {
        let dynamic = self.dynamic(lambda);
        let lu = if left { dynamic.adjoint() } else { dynamic }.lu();
        // A start that no mode is orthogonal to: entries spread over phase and size.
        let mut x = DVector::from_fn(self.system.mass.nrows(), |k, _| {
            let t = (k * (2 * start + 1)) as f64 * 0.618_033_988_749;
            Complex::new(1.0 + t.sin(), (t * 1.7).cos())
        });
        for _ in 0..STEPS {
            x = lu.solve(&x).unwrap_or_else(|| x.clone());
            let largest = x.iter().map(|z| z.norm()).fold(0.0, f64::max);
            if largest > 0.0 && largest.is_finite() {
                x /= Complex::from(largest);
            }
        }
        x
    }

    /// The mode shape of eigenvalue `lambda` from start vector `start`.
    fn shape(&self, lambda: Complex<f64>, start: usize) -> DVector<Complex<f64>> {
        self.null_vector(lambda, start, false)
    }

    /// `lambda` refined by the two-sided Rayleigh quotient of the pencil: the root nearest
    /// it of `y^H (lambda^2 M + lambda (C + omega G) + K) x = 0`, with `x` and `y` its right
    /// and left shapes. The Schur form's eigenvalues carry rounding of the order of the
    /// largest eigenvalue, which a rotor with light nodes beside heavy discs makes large
    /// against the lowest; the quotient's error is the square of the shapes'.
    fn refined(&self, mut lambda: Complex<f64>) -> Complex<f64> {
        let complex = |m: &DMatrix<f64>| m.map(Complex::from);
        let (mass, stiffness) = (complex(&self.system.mass), complex(&self.system.stiffness));
        for _ in 0..STEPS {
            let x = self.shape(lambda, 0);
            let y = self.null_vector(lambda, 0, true);
            let form = |m: &DMatrix<Complex<f64>>| y.dotc(&(m * &x));
            let (a, b, c) = (form(&mass), form(&self.rate), form(&stiffness));
            if a.norm() == 0.0 {
                break;
            }
            let root = (b * b - a * c * 4.0).sqrt();
            let candidates = [(-b + root) / (a * 2.0), (-b - root) / (a * 2.0)];
            let nearest = if (candidates[0] - lambda).norm() <= (candidates[1] - lambda).norm() {
                candidates[0]
            } else {
                candidates[1]
            };
            if !(nearest.re.is_finite() && nearest.im.is_finite()) {
                break;
            }
            lambda = nearest;
        }
        lambda
    }

    /// The two modes of a repeated eigenvalue pair as the forward and the backward circular
    /// whirl of their eigenspace, the higher eigenvalue given to the whirl the gyroscopic
    /// moments stiffen (forward for either spin sense; at rest both are equal).
    fn circular_pair(
        &self,
        pair: [Complex<f64>; 2],
        spin_rad_per_s: f64,
    ) -> [(Complex<f64>, Whirl, DVector<Complex<f64>>); 2] {
        let mean = (pair[0] + pair[1]) * 0.5;
        let shapes = [self.shape(mean, 0), self.shape(mean, 1)];
        let points = &self.system.orbit_points;
        // The circular components `X + i sense Y` (forward, sense the spin's sign) and
        // `X - i sense Y` (backward) of every orbit, as columns over the two shapes: the
        // combination with no backward part whirls forward.
        let sense = if spin_rad_per_s < 0.0 { -1.0 } else { 1.0 };
        let component = |sign: f64| {
            DMatrix::from_fn(points.len(), 2, |p, s| {
                let (x, y) = points[p];
                shapes[s][x] + Complex::new(0.0, sign * sense) * shapes[s][y]
            })
        };
        let forward_free = component(-1.0);
        let backward_free = component(1.0);
        let shaped = |lambda: Complex<f64>, free: &DMatrix<Complex<f64>>| {
            let combination = smallest_singular_vector(free);
            let shape = &shapes[0] * combination[0] + &shapes[1] * combination[1];
            (lambda, whirl(self.system, &shape, spin_rad_per_s), shape)
        };
        [
            shaped(pair[0], &backward_free),
            shaped(pair[1], &forward_free),
        ]
    }
}

/// The unit vector `v` minimising `|A v|` for an `m x 2` matrix `A`: the eigenvector of the
/// Hermitian `A^H A` with the smaller eigenvalue, in closed form.
fn smallest_singular_vector(a: &DMatrix<Complex<f64>>) -> [Complex<f64>; 2] {
    let h = a.adjoint() * a;
    let (p, q, r) = (h[(0, 0)].re, h[(0, 1)], h[(1, 1)].re);
    let small = 0.5 * (p + r) - (0.25 * (p - r).powi(2) + q.norm_sqr()).sqrt();
    // (h - small) v = 0: v = (q, small - p), or (r - small, -conj q) when that is larger.
    let first = [q, Complex::from(small - p)];
    let second = [Complex::from(r - small), -q.conj()];
    let size = |v: &[Complex<f64>; 2]| (v[0].norm_sqr() + v[1].norm_sqr()).sqrt();
    let v = if size(&first) >= size(&second) {
        first
    } else {
        second
    };
    let s = size(&v);
    if s == 0.0 {
        [Complex::from(1.0), Complex::from(0.0)]
    } else {
        [v[0] / s, v[1] / s]
    }
}

/// The whirl of a mode shape: each orbit's sense from its forward (`|X + iY|`) and backward
/// (`|X - iY|`) circular components, positive spin turning from X to Y.
fn whirl(system: &LinearSystem, shape: &DVector<Complex<f64>>, spin_rad_per_s: f64) -> Whirl {
    let i = Complex::new(0.0, 1.0);
    let components: Vec<(f64, f64)> = system
        .orbit_points
        .iter()
        .map(|&(x, y)| {
            let forward = (shape[x] + i * shape[y]).norm();
            let backward = (shape[x] - i * shape[y]).norm();
            if spin_rad_per_s < 0.0 {
                (backward, forward)
            } else {
                (forward, backward)
            }
        })
        .collect();
    let largest = components.iter().map(|(f, b)| f + b).fold(0.0, f64::max);
    let (mut forward, mut backward) = (false, false);
    for (f, b) in components {
        if f + b <= NEGLIGIBLE * largest || (f - b).abs() <= LINEAR * (f + b) {
            continue;
        }
        if f > b {
            forward = true;
        } else {
            backward = true;
        }
    }
    match (forward, backward) {
        (true, false) => Whirl::Forward,
        (false, true) => Whirl::Backward,
        (true, true) => Whirl::Mixed,
        (false, false) => Whirl::Linear,
    }
}
