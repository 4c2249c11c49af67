//! The levitated two-plane rotor: its synchronous steady state in closed form (static sag
//! plus the forward circular response to static and couple unbalance), the drop instant, the
//! pre-drop contact check, and the whirl frequencies that pin the gyroscopic sign.

use nalgebra::{Complex, DMatrix, DVector, Vector2};

use super::{idx, State};
use crate::problem::{BufferKind, ModelOptions, TwoPlane};

/// The levitated system's complex coordinates `X + iY`: the rotor axis at the mass centre,
/// its slope, and (with a buffer) the two sleeves.
const CENTRE: usize = 0;
const SLOPE: usize = 1;
const SLEEVES: [usize; 2] = [2, 3];

/// The linear levitated two-plane system (AMBs, buffers, gyroscopics) of one problem.
#[derive(Debug, Clone)]
pub struct LevitatedTwoPlane {
    buffer: BufferKind,
    mass: f64,
    moment: f64,
    inertia: f64,
    i_p: f64,
    /// `(z, K, C)` of the AMBs, `z` from the mass centre.
    ambs: [(f64, f64, f64); 2],
    /// `(z, K_f, C_f, m_s)` of the buffers and sleeves.
    buffers: [(f64, f64, f64, f64); 2],
    gravity: f64,
    static_unbalance: Complex<f64>,
    couple_unbalance: Complex<f64>,
    omega: f64,
}

/// The synchronous steady state: every coordinate is `static + orbit e^(i omega t)`.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyTwoPlane {
    /// Static sag of each coordinate (m; the slope's in rad), along X.
    pub sag: Vec<f64>,
    /// Complex orbit amplitude of each coordinate.
    pub orbit: Vec<Complex<f64>>,
    /// Axial positions of the catcher bearings from the mass centre (m).
    pub planes: [f64; 2],
    /// Spin speed (rad/s).
    pub omega: f64,
    buffer: BufferKind,
}

impl LevitatedTwoPlane {
    /// The levitated system of a validated two-plane machine.
    pub fn new(machine: &TwoPlane, options: &ModelOptions) -> Self {
        let rotor = &machine.rotor;
        let z = |position: f64| position - rotor.mass_centre_m;
        let planes = machine.planes();
        let merged = |f: &dyn Fn(usize) -> f64| match options.buffer {
            BufferKind::Elastic => 0.0,
            BufferKind::None => f(0) + f(1),
        };
        let sleeve = |k: usize| planes[k].sleeve.mass_kg;
        let at = |k: usize| z(planes[k].cb_position_m);
        LevitatedTwoPlane {
            buffer: options.buffer,
            mass: rotor.mass_kg + merged(&sleeve),
            moment: merged(&|k| sleeve(k) * at(k)),
            inertia: rotor.transverse_inertia_kg_m2 + merged(&|k| sleeve(k) * at(k) * at(k)),
            i_p: rotor.polar_inertia_kg_m2,
            ambs: [0, 1].map(|k| {
                let amb = &planes[k].amb;
                (
                    z(amb.position_m),
                    amb.stiffness_n_per_m,
                    amb.damping_n_s_per_m,
                )
            }),
            buffers: [0, 1].map(|k| {
                let buffer = &planes[k].buffer;
                (
                    at(k),
                    buffer.stiffness_n_per_m,
                    buffer.damping_n_s_per_m,
                    sleeve(k),
                )
            }),
            gravity: options.gravity_m_per_s2,
            static_unbalance: Complex::from_polar(
                rotor.mass_kg * rotor.eccentricity_m,
                rotor.unbalance_angles_rad().0,
            ),
            couple_unbalance: Complex::from_polar(
                (rotor.transverse_inertia_kg_m2 - rotor.polar_inertia_kg_m2)
                    * rotor.couple_unbalance_rad,
                rotor.unbalance_angles_rad().1,
            ),
            omega: machine.spin_speed_rad_per_s(),
        }
    }

    fn size(&self) -> usize {
        match self.buffer {
            BufferKind::Elastic => 4,
            BufferKind::None => 2,
        }
    }

    /// The dynamic stiffness of a whirl `e^(i nu t)` at spin `omega` (both rad/s, `nu < 0`
    /// backward): `K + i nu C - nu^2 M + nu omega G`, the gyroscopic term from
    /// `I_t q'' - i I_p omega q' = moments` on the complex slope `q`.
    pub fn dynamic_stiffness(&self, nu: f64, omega: f64) -> DMatrix<Complex<f64>> {
        let n = self.size();
        let mut d = DMatrix::from_element(n, n, Complex::new(0.0, 0.0));
        let mut spring = |w: &[(usize, f64)], k: f64, c: f64| {
            let kc = Complex::new(k, nu * c);
            for &(i, wi) in w {
                for &(j, wj) in w {
                    d[(i, j)] += kc * (wi * wj);
                }
            }
        };
        for &(z, k, c) in &self.ambs {
            spring(&[(CENTRE, 1.0), (SLOPE, z)], k, c);
        }
        if self.buffer == BufferKind::Elastic {
            for (s, &(z, k, c, _)) in SLEEVES.iter().zip(&self.buffers) {
                spring(&[(CENTRE, 1.0), (SLOPE, z), (*s, -1.0)], k, c);
            }
        }
        let nu2 = nu * nu;
        d[(CENTRE, CENTRE)] -= Complex::from(nu2 * self.mass);
        d[(CENTRE, SLOPE)] -= Complex::from(nu2 * self.moment);
        d[(SLOPE, CENTRE)] -= Complex::from(nu2 * self.moment);
        d[(SLOPE, SLOPE)] += Complex::from(nu * omega * self.i_p - nu2 * self.inertia);
        if self.buffer == BufferKind::Elastic {
            for (s, &(_, _, _, m_s)) in SLEEVES.iter().zip(&self.buffers) {
                d[(*s, *s)] -= Complex::from(nu2 * m_s);
            }
        }
        d
    }

    /// Solves the static sag and the synchronous response exactly.
    pub fn steady_state(&self) -> SteadyTwoPlane {
        let n = self.size();
        let solve = |d: DMatrix<Complex<f64>>, f: DVector<Complex<f64>>| {
            d.lu()
                .solve(&f)
                .expect("a validated levitated system is not singular")
        };
        let mut weight = DVector::from_element(n, Complex::new(0.0, 0.0));
        weight[CENTRE] = Complex::from(self.mass * self.gravity);
        weight[SLOPE] = Complex::from(self.moment * self.gravity);
        if self.buffer == BufferKind::Elastic {
            for (s, b) in SLEEVES.iter().zip(&self.buffers) {
                weight[*s] = Complex::from(b.3 * self.gravity);
            }
        }
        let sag = solve(self.dynamic_stiffness(0.0, 0.0), weight);
        let mut unbalance = DVector::from_element(n, Complex::new(0.0, 0.0));
        let w2 = self.omega * self.omega;
        unbalance[CENTRE] = self.static_unbalance * w2;
        unbalance[SLOPE] = self.couple_unbalance * w2;
        let orbit = solve(self.dynamic_stiffness(self.omega, self.omega), unbalance);
        SteadyTwoPlane {
            sag: sag.iter().map(|z| z.re).collect(),
            orbit: orbit.iter().copied().collect(),
            planes: [self.buffers[0].0, self.buffers[1].0],
            omega: self.omega,
            buffer: self.buffer,
        }
    }
}

impl SteadyTwoPlane {
    /// Static sag and orbit of the rotor axis at catcher-bearing plane `k`.
    pub fn rotor_at(&self, k: usize) -> (f64, Complex<f64>) {
        let z = self.planes[k];
        (
            self.sag[CENTRE] + z * self.sag[SLOPE],
            self.orbit[CENTRE] + self.orbit[SLOPE] * z,
        )
    }

    /// Static sag and orbit of sleeve `k`.
    pub fn sleeve_at(&self, k: usize) -> (f64, Complex<f64>) {
        match self.buffer {
            BufferKind::Elastic => (self.sag[SLEEVES[k]], self.orbit[SLEEVES[k]]),
            BufferKind::None => self.rotor_at(k),
        }
    }

    /// The drop's initial state: the AMBs cut when the rotor axis at the mass centre is at
    /// the lowest point of its orbit (the planar rule), or `phase_offset` (rad) further along
    /// it in the spin sense; the races at rest at their centres.
    pub fn initial_state(&self, phase_offset: f64) -> State {
        let along = phase_offset * self.omega.signum();
        let centre = self.orbit[CENTRE];
        let phase = if centre.norm() > 0.0 {
            along - centre.arg()
        } else {
            along
        };
        let rotation = Complex::from_polar(1.0, phase);
        let mut y = State::zeros();
        let mut put = |i: usize, (sag, orbit): (f64, Complex<f64>)| {
            let w = orbit * rotation;
            let v = Complex::new(0.0, self.omega) * w;
            let (p, v) = (Vector2::new(sag + w.re, w.im), Vector2::new(v.re, v.im));
            y[i] = p.x;
            y[i + 1] = p.y;
            y[i + idx::RATE] = v.x;
            y[i + idx::RATE + 1] = v.y;
        };
        for k in 0..2 {
            put(idx::ROTOR[k], self.rotor_at(k));
            put(idx::SLEEVE[k], self.sleeve_at(k));
        }
        y[idx::ROTOR_ANGLE] =
            phase - std::f64::consts::TAU * (phase / std::f64::consts::TAU).round();
        y[idx::ROTOR_SPIN] = self.omega;
        y
    }

    /// The smallest free fraction of each plane's clearances over the levitated orbit: the
    /// sleeve's in the race (`clearances[k].0`) and the rotor's in the sleeve
    /// (`clearances[k].1`). At or below 0 the orbit already touches (docs/model.md "Levitated phase").
    pub fn margins(&self, clearances: [(f64, f64); 2]) -> [f64; 2] {
        [0, 1].map(|k| {
            let (rotor_sag, rotor_orbit) = self.rotor_at(k);
            let (sleeve_sag, sleeve_orbit) = self.sleeve_at(k);
            let sleeve = 1.0 - (sleeve_sag.abs() + sleeve_orbit.norm()) / clearances[k].0;
            match self.buffer {
                BufferKind::Elastic => sleeve.min(
                    1.0 - ((rotor_sag - sleeve_sag).abs() + (rotor_orbit - sleeve_orbit).norm())
                        / clearances[k].1,
                ),
                BufferKind::None => sleeve,
            }
        })
    }
}
