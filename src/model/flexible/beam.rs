//! The Timoshenko beam element of a spinning shaft (docs/model.md, "Flexible rotor"): the
//! shear-deformable element of Przemieniecki (1968) with the consistent translational and
//! rotary mass matrices and the gyroscopic matrix of Nelson (1980), in one bending plane.

use nalgebra::SMatrix;

use crate::problem::ShaftElement;

/// A 4 x 4 matrix on one bending plane's element degrees of freedom
/// `(w_1, psi_1, w_2, psi_2)`: displacement and section rotation at either end.
pub type PlaneMatrix = SMatrix<f64, 4, 4>;

/// One element's matrices in one bending plane; both planes share them, and the gyroscopic
/// one couples them (docs/model.md, "Flexible rotor").
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneMatrices {
    /// Bending and shear stiffness (N/m, N, N m).
    pub stiffness: PlaneMatrix,
    /// Translational plus rotary consistent mass (kg, kg m, kg m^2).
    pub mass: PlaneMatrix,
    /// Gyroscopic matrix per unit spin speed, `rho J int N_psi^T N_psi dz` (kg m^2 per
    /// rad): twice the rotary mass of a circular section, since `J = 2 I`.
    pub gyroscopic: PlaneMatrix,
}

impl ShaftElement {
    /// Cross-section area (m^2).
    pub fn area_m2(&self) -> f64 {
        std::f64::consts::FRAC_PI_4
            * (self.outer_diameter_m.powi(2) - self.inner_diameter_m.powi(2))
    }

    /// Second moment of area about a diameter (m^4).
    pub fn second_moment_m4(&self) -> f64 {
        std::f64::consts::PI / 64.0
            * (self.outer_diameter_m.powi(4) - self.inner_diameter_m.powi(4))
    }

    /// Element mass (kg).
    pub fn mass_kg(&self) -> f64 {
        self.density_kg_per_m3 * self.area_m2() * self.length_m
    }

    /// Poisson's ratio of an isotropic material, `E / (2 G) - 1`.
    pub fn poisson_ratio(&self) -> f64 {
        self.youngs_modulus_pa / (2.0 * self.shear_modulus_pa) - 1.0
    }

    /// Cowper's (1966) shear coefficient of a hollow circular section,
    /// `6 (1 + nu) (1 + r^2)^2 / ((7 + 6 nu) (1 + r^2)^2 + (20 + 12 nu) r^2)` with `r` the
    /// ratio of inner to outer diameter.
    pub fn shear_coefficient(&self) -> f64 {
        let nu = self.poisson_ratio();
        let r2 = (self.inner_diameter_m / self.outer_diameter_m).powi(2);
        let s = (1.0 + r2).powi(2);
        6.0 * (1.0 + nu) * s / ((7.0 + 6.0 * nu) * s + (20.0 + 12.0 * nu) * r2)
    }

    /// `Phi = 12 E I / (kappa G A L^2)`, the ratio of shear to bending flexibility; 0 without
    /// shear deformation (Euler-Bernoulli).
    pub fn shear_parameter(&self) -> f64 {
        if !self.effects.shear {
            return 0.0;
        }
        12.0 * self.youngs_modulus_pa * self.second_moment_m4()
            / (self.shear_coefficient()
                * self.shear_modulus_pa
                * self.area_m2()
                * self.length_m.powi(2))
    }

    /// The element's matrices in one bending plane (docs/model.md, "Flexible rotor").
    pub fn plane_matrices(&self) -> PlaneMatrices {
        let l = self.length_m;
        let phi = self.shear_parameter();
        let ei = self.youngs_modulus_pa * self.second_moment_m4();
        let k = ei / (l.powi(3) * (1.0 + phi));
        let stiffness = PlaneMatrix::from_row_slice(&[
            12.0 * k,
            6.0 * l * k,
            -12.0 * k,
            6.0 * l * k,
            6.0 * l * k,
            (4.0 + phi) * l * l * k,
            -6.0 * l * k,
            (2.0 - phi) * l * l * k,
            -12.0 * k,
            -6.0 * l * k,
            12.0 * k,
            -6.0 * l * k,
            6.0 * l * k,
            (2.0 - phi) * l * l * k,
            -6.0 * l * k,
            (4.0 + phi) * l * l * k,
        ]);
        let p2 = phi * phi;
        let m1 = 13.0 / 35.0 + 7.0 / 10.0 * phi + p2 / 3.0;
        let m2 = (11.0 / 210.0 + 11.0 / 120.0 * phi + p2 / 24.0) * l;
        let m3 = 9.0 / 70.0 + 3.0 / 10.0 * phi + p2 / 6.0;
        let m4 = (13.0 / 420.0 + 3.0 / 40.0 * phi + p2 / 24.0) * l;
        let m5 = (1.0 / 105.0 + phi / 60.0 + p2 / 120.0) * l * l;
        let m6 = (1.0 / 140.0 + phi / 60.0 + p2 / 120.0) * l * l;
        let translational = PlaneMatrix::from_row_slice(&[
            m1, m2, m3, -m4, //
            m2, m5, m4, -m6, //
            m3, m4, m1, -m2, //
            -m4, -m6, -m2, m5,
        ]) * (self.density_kg_per_m3 * self.area_m2() * l
            / (1.0 + phi).powi(2));
        let r7 = 6.0 / 5.0;
        let r8 = (1.0 / 10.0 - phi / 2.0) * l;
        let r9 = (2.0 / 15.0 + phi / 6.0 + p2 / 3.0) * l * l;
        let r10 = (-1.0 / 30.0 - phi / 6.0 + p2 / 6.0) * l * l;
        let rotary_shape = PlaneMatrix::from_row_slice(&[
            r7, r8, -r7, r8, //
            r8, r9, -r8, r10, //
            -r7, -r8, r7, -r8, //
            r8, r10, -r8, r9,
        ]) * (self.density_kg_per_m3 * self.second_moment_m4()
            / (l * (1.0 + phi).powi(2)));
        let rotary = if self.effects.rotary_inertia {
            rotary_shape
        } else {
            PlaneMatrix::zeros()
        };
        let gyroscopic = if self.effects.gyroscopic {
            2.0 * rotary_shape
        } else {
            PlaneMatrix::zeros()
        };
        PlaneMatrices {
            stiffness,
            mass: translational + rotary,
            gyroscopic,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::BeamEffects;

    fn steel(length_m: f64, outer: f64, inner: f64) -> ShaftElement {
        ShaftElement {
            length_m,
            outer_diameter_m: outer,
            inner_diameter_m: inner,
            youngs_modulus_pa: 211e9,
            shear_modulus_pa: 81.2e9,
            density_kg_per_m3: 7810.0,
            effects: BeamEffects::default(),
        }
    }

    #[test]
    fn the_mass_matrix_carries_the_element_mass_in_rigid_translation() {
        // A rigid translation w = 1 (psi = 0) has kinetic energy m / 2: u^T M u = m, whatever
        // the shear parameter.
        for (length, outer) in [(0.25, 0.05), (0.05, 0.1)] {
            let element = steel(length, outer, 0.3 * outer);
            let u = nalgebra::Vector4::new(1.0, 0.0, 1.0, 0.0);
            let m = element.plane_matrices();
            let seen = (u.transpose() * m.mass * u)[0];
            assert!((seen / element.mass_kg() - 1.0).abs() < 1e-12);
            // Rigid rotation psi = 1, w = z - L/2 about the middle: rotary inertia rho I L.
            let r = nalgebra::Vector4::new(-length / 2.0, 1.0, length / 2.0, 1.0);
            let rotary = (r.transpose() * (m.gyroscopic / 2.0) * r)[0];
            let expected = element.density_kg_per_m3 * element.second_moment_m4() * length;
            assert!(
                (rotary / expected - 1.0).abs() < 1e-12,
                "{rotary} {expected}"
            );
        }
    }

    #[test]
    fn rigid_body_motions_are_free_of_strain() {
        let element = steel(0.1, 0.08, 0.0);
        let k = element.plane_matrices().stiffness;
        for u in [
            nalgebra::Vector4::new(1.0, 0.0, 1.0, 0.0),
            nalgebra::Vector4::new(0.0, 1.0, 0.1, 1.0),
        ] {
            assert!((k * u).norm() < 1e-6 * k.norm(), "{}", k * u);
        }
    }

    #[test]
    fn cowper_coefficient_of_a_solid_and_a_thin_tube() {
        // Cowper (1966), Table 1: solid circle 6 (1 + nu) / (7 + 6 nu); thin-walled tube
        // 2 (1 + nu) / (4 + 3 nu).
        let nu = steel(1.0, 0.1, 0.0).poisson_ratio();
        let solid = steel(1.0, 0.1, 0.0).shear_coefficient();
        assert!((solid - 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu)).abs() < 1e-15);
        let thin = steel(1.0, 0.1, 0.1 * (1.0 - 1e-7)).shear_coefficient();
        assert!((thin - 2.0 * (1.0 + nu) / (4.0 + 3.0 * nu)).abs() < 1e-6);
    }
}
