//! The flexible rotor against closed forms: beams free-free and pinned-pinned (Euler-Bernoulli
//! and Timoshenko), convergence with element count, and the gyroscopic splitting of a disc on
//! a massless shaft.

use nalgebra::DMatrix;

use super::assembly::bending_plane;
use super::*;
use crate::problem::{BeamEffects, Disc, FlexibleRotor, NodeAmb, ShaftElement};

const E: f64 = 211e9;
const G: f64 = 81.2e9;
const RHO: f64 = 7810.0;
const TAU: f64 = std::f64::consts::TAU;

/// A uniform solid steel shaft of `length` (m) and `diameter` (m) cut into `count` elements.
fn shaft(length: f64, diameter: f64, count: usize, effects: BeamEffects) -> Vec<ShaftElement> {
    let element = ShaftElement {
        length_m: length / count as f64,
        outer_diameter_m: diameter,
        inner_diameter_m: 0.0,
        youngs_modulus_pa: E,
        shear_modulus_pa: G,
        density_kg_per_m3: RHO,
        effects,
    };
    vec![element; count]
}

const EULER_BERNOULLI: BeamEffects = BeamEffects {
    shear: false,
    rotary_inertia: false,
    gyroscopic: false,
};

/// The undamped natural frequencies of `M q'' + K q = 0` (Hz), ascending.
fn undamped_frequencies_hz(mass: &DMatrix<f64>, stiffness: &DMatrix<f64>) -> Vec<f64> {
    let l_inverse = mass.clone().cholesky().unwrap().l().try_inverse().unwrap();
    let symmetric = &l_inverse * stiffness * l_inverse.transpose();
    let symmetric = (&symmetric + symmetric.transpose()) * 0.5;
    let mut frequencies: Vec<f64> = symmetric
        .symmetric_eigenvalues()
        .iter()
        .map(|w2| w2.max(0.0).sqrt() / TAU)
        .collect();
    frequencies.sort_by(f64::total_cmp);
    frequencies
}

/// The frequencies of one bending plane with the displacements of `pinned` nodes held.
fn plane_frequencies_hz(elements: &[ShaftElement], pinned: &[usize]) -> Vec<f64> {
    let (mass, stiffness) = bending_plane(elements);
    let held: Vec<usize> = pinned.iter().map(|node| 2 * node).collect();
    undamped_frequencies_hz(
        &mass.remove_rows_at(&held).remove_columns_at(&held),
        &stiffness.remove_rows_at(&held).remove_columns_at(&held),
    )
}

/// `sqrt(E I / (rho A))` of a solid circular section of `diameter` (m^2/s).
fn bending_wave_constant(diameter: f64) -> f64 {
    (E * diameter * diameter / 16.0 / RHO).sqrt()
}

fn relative(seen: f64, expected: f64) -> f64 {
    (seen - expected).abs() / expected
}

#[test]
fn slender_euler_bernoulli_beam_matches_its_pinned_and_free_frequencies() {
    let (length, diameter) = (1.0, 0.02);
    let c = bending_wave_constant(diameter);
    let elements = shaft(length, diameter, 80, EULER_BERNOULLI);
    let pinned = plane_frequencies_hz(&elements, &[0, 80]);
    for n in 1..=4 {
        let exact = (n as f64 * std::f64::consts::PI / length).powi(2) * c / TAU;
        let error = relative(pinned[n - 1], exact);
        assert!(
            error < 1e-6,
            "pinned-pinned mode {n}: {} Hz against {exact} Hz ({error:.1e})",
            pinned[n - 1]
        );
    }
    // Free-free: two rigid-body modes, then (beta_n L)^2 sqrt(E I / (rho A)) / L^2 with the
    // roots of cos(x) cosh(x) = 1 (Blevins, Formulas for Natural Frequency and Mode Shape,
    // table 8-1).
    let free = plane_frequencies_hz(&elements, &[]);
    assert!(free[0] < 1e-3 && free[1] < 1e-3, "{:?}", &free[..2]);
    for (n, beta_l) in [4.730_040_745, 7.853_204_624, 10.995_607_84, 14.137_165_49]
        .into_iter()
        .enumerate()
    {
        let exact = beta_l * beta_l / length.powi(2) * c / TAU;
        let error = relative(free[n + 2], exact);
        assert!(
            error < 1e-6,
            "free-free mode {}: {} Hz against {exact} Hz ({error:.1e})",
            n + 1,
            free[n + 2]
        );
    }
}

/// The lower root `omega` (rad/s) of the Timoshenko (1921) frequency equation of a simply
/// supported beam in mode `n`, `rho A rho I w^4 - (kappa G A k^2 rho I + rho A E I k^2 +
/// rho A kappa G A) w^2 + kappa G A E I k^4 = 0` with `k = n pi / L`.
fn timoshenko_pinned(element: &ShaftElement, length: f64, n: usize) -> f64 {
    let (a, i) = (element.area_m2(), element.second_moment_m4());
    let kga = element.shear_coefficient() * G * a;
    let k = n as f64 * std::f64::consts::PI / length;
    let quartic = RHO * a * RHO * i;
    let quadratic = kga * k * k * RHO * i + RHO * a * E * i * k * k + RHO * a * kga;
    let constant = kga * E * i * k.powi(4);
    let w2 =
        (quadratic - (quadratic * quadratic - 4.0 * quartic * constant).sqrt()) / (2.0 * quartic);
    w2.sqrt()
}

#[test]
fn stubby_timoshenko_beam_matches_the_timoshenko_frequency_equation() {
    let (length, diameter) = (0.5, 0.1);
    let elements = shaft(length, diameter, 160, BeamEffects::default());
    let pinned = plane_frequencies_hz(&elements, &[0, 160]);
    let c = bending_wave_constant(diameter);
    for n in 1..=3 {
        let exact = timoshenko_pinned(&elements[0], length, n) / TAU;
        let error = relative(pinned[n - 1], exact);
        // The element's shear strain is constant along it, so shear-dominated frequencies
        // converge at the second order (see the convergence test): 1.0e-6 for mode 1 here.
        assert!(
            error < 1.5e-6 * (n as f64).powi(4),
            "mode {n}: {} Hz against {exact} Hz ({error:.1e})",
            pinned[n - 1]
        );
        // Shear and rotary inertia matter here: Euler-Bernoulli is far off.
        let slender = (n as f64 * std::f64::consts::PI / length).powi(2) * c / TAU;
        assert!(
            relative(slender, exact) > 0.03 * n as f64,
            "mode {n}: {slender} {exact}"
        );
    }
}

#[test]
fn pinned_frequencies_converge_from_above_at_the_orders_of_the_element() {
    // Euler-Bernoulli: cubic displacements, fourth order; Timoshenko: the shear strain is
    // constant in each element, second order when shear counts (L / d = 5).
    for (length, diameter, effects, expected) in [
        (1.0, 0.02, EULER_BERNOULLI, 4.0),
        (0.5, 0.1, BeamEffects::default(), 2.0),
    ] {
        for n in 1..=2 {
            let elements = shaft(length, diameter, 1, effects);
            let exact = timoshenko_or_slender(&elements[0], effects, length, n);
            let errors: Vec<f64> = [4, 8, 16, 32]
                .iter()
                .map(|&count| {
                    let elements = shaft(length, diameter, count, effects);
                    let f = plane_frequencies_hz(&elements, &[0, count]);
                    (f[n - 1] - exact) / exact
                })
                .collect();
            for pair in errors.windows(2) {
                assert!(pair[0] > 0.0 && pair[1] > 0.0, "mode {n}: {errors:?}");
                let order = (pair[0] / pair[1]).log2();
                assert!(
                    (order - expected).abs() < 0.15,
                    "mode {n}: order {order} from {errors:?}"
                );
            }
        }
    }
}

/// The exact pinned-pinned frequency (Hz) of mode `n` of a beam of `element`'s section.
fn timoshenko_or_slender(
    element: &ShaftElement,
    effects: BeamEffects,
    length: f64,
    n: usize,
) -> f64 {
    if effects.shear {
        timoshenko_pinned(element, length, n) / TAU
    } else {
        (n as f64 * std::f64::consts::PI / length).powi(2)
            * bending_wave_constant(element.outer_diameter_m)
            / TAU
    }
}

#[test]
fn a_disc_on_a_massless_shaft_splits_into_the_gyroscopic_closed_form() {
    let (length, diameter, support) = (0.6, 0.03, 1e7);
    let mut elements = shaft(length, diameter, 2, EULER_BERNOULLI);
    for element in &mut elements {
        element.density_kg_per_m3 = RHO * 1e-9;
    }
    let (mass, transverse, polar) = (20.0, 0.1, 0.2);
    let amb = |node| NodeAmb {
        node,
        stiffness_xx_n_per_m: support,
        stiffness_yy_n_per_m: support,
        damping_xx_n_s_per_m: 0.0,
        damping_yy_n_s_per_m: 0.0,
    };
    let rotor = FlexibleRotor {
        elements,
        stacked: Vec::new(),
        discs: vec![Disc {
            node: 1,
            mass_kg: mass,
            diametral_inertia_kg_m2: transverse,
            polar_inertia_kg_m2: polar,
        }],
        ambs: vec![amb(0), amb(2)],
        unbalances: vec![],
        coupled_ambs: Vec::new(),
        seals: Vec::new(),
    };
    let system = Assembly::new(&rotor).system;
    // The disc midway: translation on the shaft's 48 E I / L^3 in series with both supports,
    // tilt on 12 E I / L in series with the supports' rocking stiffness k L^2 / 2.
    let ei = E * rotor.elements[0].second_moment_m4();
    let k = 1.0 / (length.powi(3) / (48.0 * ei) + 1.0 / (2.0 * support));
    let k_tilt = 1.0 / (length / (12.0 * ei) + 2.0 / (support * length * length));
    for spin in [0.0, 500.0, 2000.0, -2000.0] {
        let modes = damped_modes(&system, spin).unwrap();
        let gyro = polar * f64::abs(spin);
        let root = (gyro * gyro + 4.0 * transverse * k_tilt).sqrt();
        let backward = (root - gyro) / (2.0 * transverse) / TAU;
        let forward = (root + gyro) / (2.0 * transverse) / TAU;
        let cylindrical = (k / mass).sqrt() / TAU;
        let mut expected = [
            (cylindrical, Whirl::Backward),
            (cylindrical, Whirl::Forward),
            (backward, Whirl::Backward),
            (forward, Whirl::Forward),
        ];
        expected.sort_by(|p, q| p.0.total_cmp(&q.0));
        for (mode, (frequency, whirl)) in modes.iter().zip(expected) {
            let error = relative(mode.frequency_hz, frequency);
            assert!(
                error < 1e-6,
                "{spin} rad/s: {mode:?} against {frequency} Hz ({error:.1e})"
            );
            assert_eq!(mode.whirl, whirl, "{spin} rad/s: {mode:?}");
        }
    }
}

/// A simply supported uniform shaft sagging under its own weight `w = rho A g` on stiff
/// supports at its ends: midspan deflection `5 w L^4 / (384 E I) + w L^2 / (8 k G A)`
/// (bending plus Timoshenko shear) and midspan bending stress `M r / I`, `M = w L^2 / 8`;
/// a rigid shift and tilt of the whole shaft changes neither.
#[test]
fn sagging_simply_supported_shaft_matches_beam_deflection_and_bending_stress() {
    let (length, diameter, count) = (1.2, 0.08, 24);
    let effects = BeamEffects {
        shear: true,
        rotary_inertia: true,
        gyroscopic: true,
    };
    let elements = shaft(length, diameter, count, effects);
    let middle = count / 2;
    let stiff = |node| NodeAmb {
        node,
        stiffness_xx_n_per_m: 1e13,
        stiffness_yy_n_per_m: 1e13,
        damping_xx_n_s_per_m: 0.0,
        damping_yy_n_s_per_m: 0.0,
    };
    let rotor = FlexibleRotor {
        elements: elements.clone(),
        stacked: Vec::new(),
        discs: vec![Disc {
            node: middle,
            mass_kg: 0.0,
            diametral_inertia_kg_m2: 0.0,
            polar_inertia_kg_m2: 0.0,
        }],
        ambs: vec![stiff(0), stiff(count)],
        unbalances: Vec::new(),
        coupled_ambs: Vec::new(),
        seals: Vec::new(),
    };
    let system = Assembly::new(&rotor).system;
    let g = 9.81;
    let n = system.mass.nrows();
    let down = nalgebra::DVector::from_fn(n, |i, _| if i % 4 == 0 { g } else { 0.0 });
    let sag = system
        .stiffness
        .clone()
        .lu()
        .solve(&(&system.mass * down))
        .unwrap();
    let e = &elements[0];
    let w = RHO * e.area_m2() * g;
    let ei = E * e.second_moment_m4();
    let deflection = 5.0 * w * length.powi(4) / (384.0 * ei)
        + w * length.powi(2) / (8.0 * e.shear_coefficient() * G * e.area_m2());
    let stress = w * length.powi(2) / 8.0 * (diameter / 2.0) / e.second_moment_m4();

    let gauge = ShaftGauge::new(&rotor, [0, count]);
    let mut figures = gauge.start();
    gauge.take(sag.as_slice(), &mut figures);
    let seen = figures.discs[0].max_deflection_m;
    assert!(
        relative(seen, deflection) < 2e-3,
        "midspan deflection {seen:e} m against {deflection:e} m"
    );
    // Each element end's curvature carries the error `w l^2 / 12` of a cubic element under a
    // distributed load: 2 / (3 n^2) of the midspan moment.
    assert!(
        relative(figures.max_bending_stress_pa, stress)
            < 2.0 / (3.0 * (count * count) as f64) + 1e-3,
        "bending stress {} Pa against {stress} Pa",
        figures.max_bending_stress_pa
    );
    assert_eq!(figures.max_bending_stress_node, middle);

    let z = rotor.node_positions_m();
    let moved = nalgebra::DVector::from_fn(n, |i, _| {
        let node = i / 4;
        match i % 4 {
            0 => sag[i] + 1e-3 - 2e-3 * z[node],
            1 => sag[i] - 5e-4 + 1e-3 * z[node],
            2 => sag[i] - 2e-3,
            _ => sag[i] + 1e-3,
        }
    });
    let mut shifted = gauge.start();
    gauge.take(moved.as_slice(), &mut shifted);
    assert!(relative(shifted.discs[0].max_deflection_m, seen) < 1e-9);
    assert!(relative(shifted.max_bending_stress_pa, figures.max_bending_stress_pa) < 1e-9);
}
