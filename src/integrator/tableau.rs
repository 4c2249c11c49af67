//! Dormand-Prince 5(4) coefficients (Dormand & Prince 1980; Hairer, Norsett & Wanner,
//! "Solving ODEs I", table II.5.2) and the order-4 continuous extension of Hairer's DOPRI5.

/// Stage times `c_i`.
pub const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Stage coefficients `a_ij` (row `i` uses the first `i` entries).
pub const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    // Row 7 equals the fifth-order weights: the last stage is the next step's first (FSAL).
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// Fifth-order solution weights `b_i` (the propagated solution). The integrator takes the
/// solution as the last stage's argument, row 7 of `A` (FSAL), which the tests hold to these.
#[cfg(test)]
pub const B: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];

/// Error weights `b_i - b*_i` (fifth minus fourth order).
pub const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Dense-output weights `d_i` of Hairer's DOPRI5 continuous extension.
pub const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_sum_to_stage_times() {
        for (row, c) in A.iter().zip(C) {
            let sum: f64 = row.iter().sum();
            assert!((sum - c).abs() < 1e-14, "row sum {sum} vs c {c}");
        }
    }

    #[test]
    fn the_last_stage_is_the_propagated_solution() {
        // Bit for bit, with the same zero entries: the last stage's argument is then the new
        // solution exactly, and its derivative the next step's first stage.
        assert_eq!(A[6][..], B[..6]);
        assert_eq!(B[6], 0.0);
    }

    #[test]
    fn weights_are_consistent() {
        assert!((B.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!(E.iter().sum::<f64>().abs() < 1e-14);
        // Fifth-order condition sum b_i c_i^4 = 1/5.
        let m4: f64 = B.iter().zip(C).map(|(b, c)| b * c.powi(4)).sum();
        assert!((m4 - 0.2).abs() < 1e-14);
    }
}
