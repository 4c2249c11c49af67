//! Unit tests of loading and of the TOML helpers.

use super::toml_text::*;
use super::*;

#[test]
fn numbers_are_compact_and_exact_to_twelve_digits() {
    assert_eq!(compact_number(1e300), "1e300");
    assert_eq!(compact_number(0.2), "0.2");
    assert_eq!(compact_number(-0.5), "-0.5");
    assert_eq!(compact_number(2e6), "2000000");
    assert_eq!(compact_number(207e9), "2.07e11");
    assert_eq!(compact_number(1.25e-5), "1.25e-5");
    assert_eq!(compact_number(0.1 * 0.0125), "0.00125");
    assert_eq!(compact_number(0.123456789012), "0.123456789012");
    assert_eq!(compact_number(f64::NAN), "NaN");
}

#[test]
fn edit_distance_counts_single_edits() {
    assert_eq!(edit_distance("kitten", "sitting"), 3);
    assert_eq!(edit_distance("", "abc"), 3);
    assert_eq!(edit_distance("same", "same"), 0);
}

#[test]
fn closest_suggests_a_near_key_only() {
    let keys = [
        "stiffness_n_per_m",
        "damping_n_s_per_m",
        "rotor_clearance_m",
    ];
    assert_eq!(
        closest("stifness_n_per_m", &keys),
        Some("stiffness_n_per_m")
    );
    assert_eq!(closest("stiffness", &keys), Some("stiffness_n_per_m"));
    assert_eq!(closest("zzzz", &keys), None);
}

#[test]
fn a_vary_table_is_keyed_by_dotted_problem_keys() {
    assert_eq!(
        key_parts("scenarios.vary.rotor.speed_rpm"),
        ["scenarios", "vary", "rotor.speed_rpm"]
    );
    assert_eq!(
        key_parts("uncertainty.vary.contact.friction_dynamic.min"),
        ["uncertainty", "vary", "contact.friction_dynamic", "min"]
    );
    assert_eq!(key_parts("rotor.speed_rpm"), ["rotor", "speed_rpm"]);
    let mut doc = ProblemDoc::from_text("[scenarios]\n", "t.toml").unwrap();
    doc.set_assignment("scenarios.vary.rotor.speed_rpm=[1, 2]")
        .unwrap();
    let vary = doc.table()["scenarios"]["vary"].as_table().unwrap();
    assert_eq!(vary.keys().collect::<Vec<_>>(), ["rotor.speed_rpm"]);
    assert_eq!(doc.value_text("scenarios.vary.rotor.speed_rpm"), "[1, 2]");
    assert_eq!(doc.origin_of("scenarios.vary.rotor.speed_rpm"), "--set");
}

#[test]
fn keys_are_located_in_their_section() {
    let text = "[a]\nx = 1\n[b]\ny = 2\nx = 3\n";
    assert_eq!(locate_key(text, "b.x"), Some(5));
    assert_eq!(locate_key(text, "a.x"), Some(2));
    assert_eq!(locate_key(text, "a.z"), None);
}

#[test]
fn dotted_quoted_and_inline_keys_are_located_where_written() {
    let text = "top.x = 1\n[a] # note\n\"q\" = 2\nb . c = 3\nd = { e = 4 }\n[f.g]\n";
    assert_eq!(locate_key(text, "top.x"), Some(1));
    assert_eq!(locate_key(text, "a.q"), Some(3));
    assert_eq!(locate_key(text, "a.b.c"), Some(4));
    assert_eq!(locate_key(text, "a.d.e"), Some(5));
    assert_eq!(locate_key(text, "a.d"), Some(5));
    assert_eq!(locate_key(text, "f.g"), Some(6));
    assert_eq!(locate_key(text, "a.b"), Some(4));
    assert_eq!(locate_key(text, "a.bc"), None);
    let vary = "[scenarios.vary]\n\"rotor.speed_rpm\" = [1, 2]\n";
    assert_eq!(locate_key(vary, "scenarios.vary.rotor.speed_rpm"), Some(2));
    let text = "d = \"\"\"\nx = 1\n[a]\n\"\"\"\nx = 2\n[b]\ns = '''\n'''\nx = 3\n";
    assert_eq!(
        locate_key(text, "x"),
        Some(5),
        "a multi-line string is text"
    );
    assert_eq!(locate_key(text, "b.x"), Some(9));
    assert_eq!(locate_key(text, "a.x"), None);
    let design = "[report]\ndesign = [\n  { label = \"a\" },\n]\n";
    assert_eq!(locate_key(design, "report.design[0].label"), Some(2));
}

#[test]
fn array_of_tables_entries_are_located_and_read() {
    let text = "[s]\n[[s.axis]]\nkey = \"a\"\n[[s.axis]]\nkey = \"b\"\nstep = 3\n";
    assert_eq!(locate_key(text, "s.axis[1].step"), Some(6));
    assert_eq!(locate_key(text, "s.axis[0].key"), Some(3));
    let doc = ProblemDoc::from_text(text, "t.toml").unwrap();
    assert_eq!(doc.value_text("s.axis[1].step"), "3");
    assert_eq!(doc.value_text("s.axis[0].key"), "\"a\"");
    assert_eq!(doc.value_text("s.axis[2].key"), "(missing)");
}
