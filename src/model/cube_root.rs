//! A cube root for the drag torque, evaluated at every force evaluation of a drop.
//!
//! The `cbrt` this build links is the correctly rounded one (CORE-MATH's, through
//! `compiler_builtins`): about 30 ns a call, a tenth of a drop's time. The drag does not need
//! the last half-ulp; Evans's method (a bit estimate, a polynomial to 23 bits, one Newton step)
//! is within 0.667 ulp of the exact root at under half the cost.

/// `x^(1/3)`, within one ulp of the exact root for every `x`; zero, subnormal, infinite and
/// NaN inputs take the library's `cbrt`.
#[inline]
pub fn cube_root(x: f64) -> f64 {
    // 2^20 (1023 - 1023/3 - 0.03306235651): the exponent's third, biased, less the mean
    // error of the estimate below, in the high word's units.
    const BIAS: u32 = 715_094_163;
    // The minimax polynomial of the inverse cube root's correction, |error| < 2^-23.7.
    const P0: f64 = 1.875_951_824_271_77;
    const P1: f64 = -1.884_979_795_433_771_7;
    const P2: f64 = 1.621_429_720_105_354_5;
    const P3: f64 = -0.758_397_934_778_766;
    const P4: f64 = 0.145_996_192_886_612_45;

    let high = ((x.to_bits() >> 32) as u32) & 0x7fff_ffff;
    if !(0x0010_0000..0x7ff0_0000).contains(&high) {
        return x.cbrt();
    }
    // Dividing the exponent and mantissa bits by 3 gives the root to about 5 bits.
    let mut t = f64::from_bits(u64::from(high / 3 + BIAS) << 32).copysign(x);
    let r = (t * t) * (t / x);
    t *= (P0 + r * (P1 + r * P2)) + ((r * r) * r) * (P3 + r * P4);
    // Rounded away from zero to 23 bits, so that t * t below is exact.
    t = f64::from_bits((t.to_bits() + 0x8000_0000) & 0xffff_ffff_c000_0000);
    // One Newton step on t^3 = x, in the form whose rounding error stays below 0.667 ulp.
    let q = x / (t * t);
    t + t * ((q - t) / (t + t + q))
}

#[cfg(test)]
mod tests {
    use super::cube_root;

    /// Distance in ulps between two finite floats of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        a.to_bits().abs_diff(b.to_bits())
    }

    #[test]
    fn within_one_ulp_of_the_correctly_rounded_root_over_every_binade() {
        // Every binade from the smallest normal to the largest finite, 400 points in each,
        // both signs.
        let mut worst = 0;
        for e in -1022..1023 {
            for i in 0..400 {
                let x = (1.0 + f64::from(i) / 400.0) * 2f64.powi(e);
                for x in [x, -x] {
                    worst = worst.max(ulps(cube_root(x), x.cbrt()));
                }
            }
        }
        assert!(worst <= 1, "{worst} ulps");
    }

    #[test]
    fn exact_cubes_give_their_roots_and_the_edges_keep_the_library_values() {
        for k in [1.0, 2.0, 3.0, 10.0, 12.5, 0.25, 7e5] {
            assert_eq!(cube_root(k * k * k), k, "{k}");
            assert_eq!(cube_root(-k * k * k), -k, "{k}");
        }
        assert_eq!(cube_root(0.0), 0.0);
        assert_eq!(cube_root(f64::INFINITY), f64::INFINITY);
        assert!(cube_root(f64::NAN).is_nan());
        let tiny = f64::MIN_POSITIVE / 8.0;
        assert_eq!(cube_root(tiny), tiny.cbrt());
    }
}
