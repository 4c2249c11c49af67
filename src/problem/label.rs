//! How numbers and problem keys read to an engineer, for the report and the command line
//! alike: numbers to three significant figures, values with their unit (and an SI prefix
//! where the unit takes one), keys by their symbol, scenarios by short labels. Units and
//! symbols come from [`super::keys::KEYS`], never from a guess at a key's name.

use std::collections::BTreeMap;

use super::keys::{key_info, Unit, KEYS};

/// A number as a reader wants it beside a figure: three significant figures, plain decimals
/// from 0.01 to 99 999, and `m×10ⁿ` outside that (e.g. `1.23×10⁶`). NaN prints as `n/a`.
pub fn format_number(v: f64) -> String {
    if v.is_nan() {
        return "n/a".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "∞".into() } else { "-∞".into() };
    }
    if v == 0.0 {
        return "0".into();
    }
    let mut e = v.abs().log10().floor() as i32;
    if (-2..5).contains(&e) {
        let decimals = (2 - e).max(0) as usize;
        return trim_zeros(format!("{v:.decimals$}"));
    }
    let mut m = trim_zeros(format!("{:.2}", v / 10f64.powi(e)));
    // 9.996e6 rounds to a mantissa of 10: carry it into the exponent.
    if m == "10" || m == "-10" {
        m = m.replace("10", "1");
        e += 1;
    }
    format!("{m}×10{}", superscript(e))
}

fn trim_zeros(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn superscript(e: i32) -> String {
    e.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹']
                [d.to_digit(10).unwrap_or(0) as usize],
        })
        .collect()
}

/// The SI prefixes a value may be shown with, largest first.
const PREFIXES: [(f64, &str); 7] = [
    (1e9, "G"),
    (1e6, "M"),
    (1e3, "k"),
    (1.0, ""),
    (1e-3, "m"),
    (1e-6, "µ"),
    (1e-9, "n"),
];

/// The prefix a value of magnitude `v` reads best with: the largest that leaves at least 0.8
/// of it (`9.1×10⁵ N/m` is `0.91 MN/m`, 734 N s/m stays 734 N s/m).
fn prefix_for(v: f64) -> (f64, &'static str) {
    let v = v.abs();
    if v == 0.0 || !v.is_finite() {
        return (1.0, "");
    }
    PREFIXES
        .iter()
        .copied()
        .find(|(p, _)| v / p >= 0.8)
        .unwrap_or(PREFIXES[PREFIXES.len() - 1])
}

/// `v` in `unit`, scaled by `scale` (a prefix), with the unit's symbol after it.
fn in_unit(v: f64, unit: Unit, (scale, prefix): (f64, &str)) -> String {
    let number = format_number(v / scale);
    match unit.symbol {
        "" => number,
        "°" => format!("{number}°"),
        symbol => format!("{number} {prefix}{symbol}"),
    }
}

/// The scale and prefix the values of `unit` around `typical` are shown with.
fn scale_of(unit: Unit, typical: f64) -> (f64, &'static str) {
    if unit.prefixed {
        prefix_for(typical)
    } else {
        (1.0, "")
    }
}

/// A value with its unit: `0.912 MN/m`, `734 N s/m`, `30000 rpm`, `179°`.
pub fn quantity(v: f64, unit: Unit) -> String {
    in_unit(v, unit, scale_of(unit, v))
}

/// `v` as a value of `key`, with the key's unit (a bare number for a key without one).
pub fn value_of(key: &str, v: f64) -> String {
    match key_info(key) {
        Some((info, _)) => quantity(v, info.unit),
        None => format_number(v),
    }
}

/// The symbol of `key` (`K_f`, `C_f (A)` for bearing plane A), or its short name where it has
/// no symbol, or the key itself where [`super::keys::KEYS`] does not list it.
pub fn symbol(key: &str) -> String {
    match key_info(key) {
        Some((info, plane)) => {
            let s = if info.symbol.is_empty() {
                info.name
            } else {
                info.symbol
            };
            match plane {
                Some(p) => format!("{s} ({p})"),
                None => s.to_string(),
            }
        }
        None => key.to_string(),
    }
}

/// A key's name and symbol for an axis or a table heading, e.g. `buffer stiffness K_f`.
pub fn name(key: &str) -> String {
    match key_info(key) {
        Some((info, plane)) => {
            let plane = plane.map_or(String::new(), |p| format!(", plane {p}"));
            match info.symbol {
                "" => format!("{}{plane}", info.name),
                s => format!("{} {s}{plane}", info.name),
            }
        }
        None => key.to_string(),
    }
}

/// The unit of `key` as written in a heading (`N/m`, `rpm`), without a prefix; `-` for a
/// pure number or a key that is not listed.
pub fn unit_of(key: &str) -> String {
    match key_info(key) {
        Some((info, _)) if !info.unit.symbol.is_empty() => info.unit.symbol.to_string(),
        _ => "-".into(),
    }
}

/// `K_f = 0.912 MN/m`; a key without a symbol reads as its value alone (`30000 rpm`).
pub fn assignment(key: &str, v: f64) -> String {
    match key_info(key) {
        Some((info, _)) if info.symbol.is_empty() => value_of(key, v),
        _ => format!("{} = {}", symbol(key), value_of(key, v)),
    }
}

/// Design values as their [`assignment`]s, joined: `K_f = 0.947 MN/m, C_f = 679 N s/m`.
pub fn assignments<'a>(values: impl IntoIterator<Item = (&'a String, &'a f64)>) -> String {
    values
        .into_iter()
        .map(|(k, v)| assignment(k, *v))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A design value with its tolerance and the range it spans, in one unit:
/// `K_f = 0.912 MN/m ± 20 % (0.73–1.09 MN/m)`.
pub fn toleranced(key: &str, v: f64, tolerance: f64) -> String {
    let Some((info, _)) = key_info(key) else {
        return format!(
            "{key} = {} ± {} % ({}–{})",
            format_number(v),
            format_number(tolerance * 100.0),
            format_number(v * (1.0 - tolerance)),
            format_number(v * (1.0 + tolerance))
        );
    };
    let scale = scale_of(info.unit, v);
    let bare = |x: f64| format_number(x / scale.0);
    let range = in_unit(v * (1.0 + tolerance), info.unit, scale);
    format!(
        "{} = {} ± {} % ({}–{range})",
        symbol(key),
        in_unit(v, info.unit, scale),
        format_number(tolerance * 100.0),
        bare(v * (1.0 - tolerance)),
    )
}

/// The `key=value` pairs of a scenario label, in order, with the box point's (after ` | `)
/// apart: the inverse of how the study labels its drops (`study::scenarios` and the robust
/// cases), for labels already stored in results files and logs.
fn label_parts(label: &str) -> (Pairs<'_>, Pairs<'_>) {
    match label.split_once(" | ") {
        Some((scenario, point)) => (pairs(scenario), pairs(point)),
        None => (pairs(label), Vec::new()),
    }
}

/// The `key=value` pairs of a label, in order.
type Pairs<'a> = Vec<(&'a str, f64)>;

fn pairs(text: &str) -> Pairs<'_> {
    text.split_whitespace()
        .filter_map(|t| t.split_once('='))
        .filter_map(|(k, v)| v.parse().ok().map(|v| (k, v)))
        .collect()
}

/// A drop's label as an engineer reads it: `30000 rpm, 179°, K_f +20 %, C_f +20 %`. The
/// scenario's values come with their units; a tolerance-box point is said relative to
/// `design` (the box centre), or as values where the design does not have the key. A label
/// that names no value (`nominal`, `centre`) is kept as it is.
pub fn scenario(label: &str, design: &BTreeMap<String, f64>) -> String {
    let (mut values, point) = label_parts(label);
    if values.is_empty() && point.is_empty() {
        return label.to_string();
    }
    // The speed first, then the rest in the order of the key table, as an engineer names a
    // drop ("30000 rpm, 179°"), whatever order the label keeps its keys in.
    let rank = |key: &str| KEYS.iter().position(|i| i.key == key).unwrap_or(KEYS.len());
    values.sort_by_key(|(k, _)| rank(k));
    let mut parts: Vec<String> = values.iter().map(|(k, v)| assignment(k, *v)).collect();
    parts.extend(point.iter().map(|(k, v)| match design.get(*k) {
        Some(centre) if *centre != 0.0 => {
            let percent = (v / centre - 1.0) * 100.0;
            format!(
                "{} {}{}\u{a0}%",
                symbol(k),
                if percent >= 0.0 { "+" } else { "−" },
                format_number(percent.abs())
            )
        }
        _ => assignment(k, *v),
    }));
    parts.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::keys::{BUFFER_DAMPING, BUFFER_STIFFNESS, DROP_PHASE, ROTOR_SPEED};

    #[test]
    fn numbers_read_as_written() {
        assert_eq!(format_number(12345.0), "12345");
        assert_eq!(format_number(123.44), "123");
        assert_eq!(format_number(1.234), "1.23");
        assert_eq!(format_number(0.0123), "0.0123");
        assert_eq!(format_number(2000.0), "2000");
        assert_eq!(format_number(7e5), "7×10⁵");
        assert_eq!(format_number(1.23456e6), "1.23×10⁶");
        assert_eq!(format_number(9.996e6), "1×10⁷");
        assert_eq!(format_number(-3.5e-4), "-3.5×10⁻⁴");
        assert_eq!(format_number(0.0), "0");
        assert_eq!(format_number(f64::NAN), "n/a");
    }

    #[test]
    fn values_take_their_unit_and_prefix_from_the_key() {
        assert_eq!(value_of(BUFFER_STIFFNESS, 9.12e5), "0.912 MN/m");
        assert_eq!(value_of(BUFFER_DAMPING, 734.0), "734 N s/m");
        assert_eq!(value_of(ROTOR_SPEED, 30000.0), "30000 rpm");
        assert_eq!(value_of(DROP_PHASE, 179.1), "179°");
        assert_eq!(value_of("sleeve.race_clearance_m", 125e-6), "125 µm");
        assert_eq!(
            value_of("catcher_bearing.static_load_rating_n", 4300.0),
            "4.3 kN"
        );
        assert_eq!(value_of("no.such_key_m", 2.0), "2");
        assert_eq!(unit_of("two_plane.a.buffer.damping_n_s_per_m"), "N s/m");
        assert_eq!(symbol("two_plane.b.buffer.stiffness_n_per_m"), "K_f (B)");
        assert_eq!(name(BUFFER_STIFFNESS), "buffer stiffness K_f");
        assert_eq!(unit_of("no.such_key_m"), "-");
    }

    #[test]
    fn a_toleranced_design_value_reads_with_its_range() {
        assert_eq!(
            toleranced(BUFFER_STIFFNESS, 9.12e5, 0.2),
            "K_f = 0.912 MN/m ± 20 % (0.73–1.09 MN/m)"
        );
    }

    #[test]
    fn drops_read_by_their_values_and_box_point() {
        let design = BTreeMap::from([
            (BUFFER_STIFFNESS.to_string(), 9.12e5),
            (BUFFER_DAMPING.to_string(), 734.0),
        ]);
        let label = "amb.drop_phase_deg=179.1 rotor.speed_rpm=30000 | \
                     buffer.stiffness_n_per_m=1094400 buffer.damping_n_s_per_m=880.8";
        assert_eq!(
            scenario(label, &design),
            "30000 rpm, 179°, K_f +20\u{a0}%, C_f +20\u{a0}%"
        );
        assert_eq!(
            scenario("rotor.speed_rpm=20000 | centre", &design),
            "20000 rpm"
        );
        assert_eq!(scenario("nominal", &design), "nominal");
        assert_eq!(
            scenario("buffer.stiffness_n_per_m=2e6", &BTreeMap::new()),
            "K_f = 2 MN/m"
        );
    }
}
