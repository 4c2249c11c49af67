//! Colours: the perceptual map for scalar fields, the series palette, and the colour scale.

use plotters::style::RGBColor;
use serde::{Deserialize, Serialize};

/// How map values are turned into positions along the colour bar.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ColourScale {
    /// Position proportional to the value.
    Linear,
    /// Position proportional to log10 of the value; only positive values get a colour.
    Log,
}

impl ColourScale {
    /// Position of `v` in `[0, 1]` between `lo` and `hi` (clamped); `None` when the scale cannot
    /// place it (a non-positive value on a log scale, or a non-finite value).
    pub fn position(self, v: f64, lo: f64, hi: f64) -> Option<f64> {
        if !v.is_finite() {
            return None;
        }
        let (v, lo, hi) = match self {
            ColourScale::Linear => (v, lo, hi),
            ColourScale::Log if v > 0.0 => (v.log10(), lo.log10(), hi.log10()),
            ColourScale::Log => return None,
        };
        // A constant field would divide by zero; it sits mid-scale instead.
        if hi <= lo {
            return Some(0.5);
        }
        Some(((v - lo) / (hi - lo)).clamp(0.0, 1.0))
    }
}

/// Viridis sampled at ten equal steps (the values matplotlib and R publish). Linear
/// interpolation between neighbours stays close to the original's perceptual uniformity, and the
/// map reads correctly in greyscale and for the common colour-vision deficiencies.
const VIRIDIS: [(u8, u8, u8); 10] = [
    (0x44, 0x01, 0x54),
    (0x48, 0x28, 0x78),
    (0x3e, 0x4a, 0x89),
    (0x31, 0x68, 0x8e),
    (0x26, 0x82, 0x8e),
    (0x1f, 0x9e, 0x89),
    (0x35, 0xb7, 0x79),
    (0x6d, 0xcd, 0x59),
    (0xb4, 0xde, 0x2c),
    (0xfd, 0xe7, 0x25),
];

/// Viridis colour at position `t` in `[0, 1]` (clamped): dark purple at 0, yellow at 1.
pub fn viridis(t: f64) -> RGBColor {
    let x = t.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |p: u8, q: u8| (f64::from(p) + f * (f64::from(q) - f64::from(p))).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Cells whose value is exactly zero (e.g. no rotor-sleeve contact): near-white, far from both
/// ends of viridis and from the grey of missing data.
pub const ZERO_COLOUR: RGBColor = RGBColor(250, 250, 250);
/// Background of cells with no value (NaN); hatched with [`MISSING_HATCH`].
pub const MISSING_COLOUR: RGBColor = RGBColor(190, 190, 190);
/// Hatch lines over missing cells, so they read as "no data" even when printed in greyscale.
pub const MISSING_HATCH: RGBColor = RGBColor(105, 105, 105);

/// Okabe–Ito palette (without its yellow, too pale on white): distinguishable for the common
/// colour-vision deficiencies and in print.
const SERIES: [RGBColor; 7] = [
    RGBColor(0x00, 0x72, 0xb2),
    RGBColor(0xd5, 0x5e, 0x00),
    RGBColor(0x00, 0x9e, 0x73),
    RGBColor(0xcc, 0x79, 0xa7),
    RGBColor(0xe6, 0x9f, 0x00),
    RGBColor(0x56, 0xb4, 0xe9),
    RGBColor(0x00, 0x00, 0x00),
];

/// Colour of the `i`-th series of a figure (cycling after seven).
pub fn series_colour(i: usize) -> RGBColor {
    SERIES[i % SERIES.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_ends_and_clamping() {
        assert_eq!(viridis(0.0), RGBColor(0x44, 0x01, 0x54));
        assert_eq!(viridis(1.0), RGBColor(0xfd, 0xe7, 0x25));
        assert_eq!(viridis(-3.0), viridis(0.0));
        assert_eq!(viridis(7.0), viridis(1.0));
    }

    #[test]
    fn viridis_gets_lighter_along_the_scale() {
        // Perceptual maps rise monotonically in lightness; a rough luma is enough to check it.
        let luma = |c: RGBColor| 0.299 * c.0 as f64 + 0.587 * c.1 as f64 + 0.114 * c.2 as f64;
        let l: Vec<f64> = (0..=50).map(|i| luma(viridis(i as f64 / 50.0))).collect();
        assert!(l.windows(2).all(|w| w[1] >= w[0] - 0.5), "{l:?}");
    }

    #[test]
    fn log_position_is_by_decades() {
        let s = ColourScale::Log;
        assert_eq!(s.position(10.0, 1.0, 100.0), Some(0.5));
        assert_eq!(s.position(0.0, 1.0, 100.0), None);
        assert_eq!(s.position(f64::NAN, 1.0, 100.0), None);
        assert_eq!(ColourScale::Linear.position(25.0, 0.0, 100.0), Some(0.25));
        assert_eq!(ColourScale::Linear.position(5.0, 5.0, 5.0), Some(0.5));
    }
}
