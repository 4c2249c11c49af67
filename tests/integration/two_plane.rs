//! The two-plane rotor through the command line, against what is known without the code:
//! the symmetric rotor of `problems/two-plane-paper.toml` is the planar paper drop with half
//! the contact force on each of its two identical bearings (docs/model.md, "The planar model
//! as a special case"); the `bearings` list of `simulate --json` and the worst-over-bearings
//! top-level keys; the energy account of the overhung machine `problems/two-plane.toml`, and
//! its heavier-loaded bearing by the lever rule; the per-plane trace and sweep columns; and
//! the refusal of the combinations a two-plane rotor does not support.

use crate::common;

use std::collections::HashMap;
use std::path::Path;

use serde_json::Value;

/// A sweep results row: each cell by its column name.
type Row = HashMap<String, String>;

/// The repository, where the commands run so that `problems/...` paths resolve.
fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `rotordrop ARGS` in `cwd` and checks that it succeeds: its standard output.
fn succeeded(cwd: &Path, args: &[&str]) -> Vec<u8> {
    let out = common::rotordrop_in(cwd, args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// `rotordrop simulate PROBLEM --json` with `--set` for each of `sets`: its JSON object.
fn simulate(problem: &str, sets: &[&str]) -> Value {
    simulate_with(problem, sets, &[])
}

/// [`simulate`] with the further options `extra`.
fn simulate_with(problem: &str, sets: &[&str], extra: &[&str]) -> Value {
    let mut args = vec!["simulate", problem, "--json"];
    for set in sets {
        args.extend(["--set", set]);
    }
    args.extend_from_slice(extra);
    let stdout = succeeded(root(), &args);
    serde_json::from_slice(&stdout).expect("one JSON object")
}

/// The number under `key` of a JSON object.
fn num(json: &Value, key: &str) -> f64 {
    json[key]
        .as_f64()
        .unwrap_or_else(|| panic!("no number `{key}` in {json}"))
}

/// The `bearings` list of a drop's JSON.
fn bearings(json: &Value) -> &[Value] {
    json["bearings"]
        .as_array()
        .unwrap_or_else(|| panic!("no `bearings` list in {json}"))
}

/// The severity order of the whirl classes, as the machine suffers them (docs/model.md "Metrics and whirl classes" and the
/// paper's conclusion 3): backward whirl is the worst, then forward whirl, repeated impacts,
/// and rocking at the bottom.
fn severity(class: &Value) -> usize {
    let order = ["rocking", "bouncing", "forward_whirl", "backward_whirl"];
    order
        .iter()
        .position(|c| class.as_str() == Some(c))
        .unwrap_or_else(|| panic!("unknown whirl class {class}"))
}

#[test]
fn symmetric_rotor_carries_half_the_planar_peak_force_on_each_bearing_with_its_whirl() {
    // Measured (two-plane vs planar / 2): -7.44e-5 at 20000 rpm, +2.29e-5 at 30000 rpm, both
    // drops rocking at the bottom; bearings A and B agree to 4e-15. The requirement is 0.5 %; the
    // bound, tighter, is 4 times the larger measured error.
    for rpm in ["20000", "30000"] {
        let speed = format!("rotor.speed_rpm={rpm}");
        let two = simulate("problems/two-plane-paper.toml", &[&speed]);
        let planar = simulate("problems/paper.toml", &[&speed]);
        let half = num(&planar, "peak_contact_force_n") / 2.0;
        let [a, b] = bearings(&two) else {
            panic!("two bearings expected: {two}")
        };
        for bearing in [a, b] {
            let error = num(bearing, "peak_contact_force_n") / half - 1.0;
            assert!(error.abs() < 3e-4, "{rpm} rpm: {error:e} off half planar");
            assert_eq!(bearing["whirl_class"], planar["whirl_class"], "{rpm} rpm");
        }
        let mirror = num(a, "peak_contact_force_n") / num(b, "peak_contact_force_n") - 1.0;
        assert!(
            mirror.abs() < 1e-9,
            "{rpm} rpm: A and B differ by {mirror:e}"
        );
        assert_eq!(a["whirl_class"], b["whirl_class"]);
        assert_eq!(a["rotor_sleeve_collisions"], b["rotor_sleeve_collisions"]);
    }
}

#[test]
fn symmetric_rotor_whirls_backward_as_the_planar_one_on_a_soft_undamped_buffer() {
    // Fig. 5(a)'s K_f 5e4, C_f 0, halved per plane: the paper's backward whirl. Its peak comes
    // at 52.6 ms in chaotic bouncing (the planar run is flagged numerically uncertain), so
    // only the whirl is compared. Measured whirl ratio: -1.9187 on each bearing, -1.9218
    // planar (1.6e-3 apart).
    let two = simulate(
        "problems/two-plane-paper.toml",
        &[
            "buffer.stiffness_n_per_m=2.5e4",
            "buffer.damping_n_s_per_m=0",
        ],
    );
    let planar = simulate(
        "problems/paper.toml",
        &["buffer.stiffness_n_per_m=5e4", "buffer.damping_n_s_per_m=0"],
    );
    assert_eq!(planar["whirl_class"], "backward_whirl", "{planar}");
    for bearing in bearings(&two) {
        assert_eq!(bearing["whirl_class"], "backward_whirl", "{bearing}");
        let ratio = num(bearing, "whirl_ratio") / num(&planar, "whirl_ratio") - 1.0;
        assert!(ratio.abs() < 1e-2, "whirl ratios {ratio:e} apart");
    }
}

/// Checks a two-plane drop's JSON: planes `a` then `b`, each with the per-bearing keys, and
/// every top-level figure named below the worst over them.
fn assert_worst_over_two_bearings(json: &Value, context: &str) {
    let list = bearings(json);
    let planes: Vec<&Value> = list.iter().map(|b| &b["plane"]).collect();
    assert_eq!(planes, ["a", "b"], "{context}");
    for bearing in list {
        for key in [
            "peak_contact_force_n",
            "first_impact_peak_n",
            "rotor_sleeve_collisions",
            "min_rotor_sleeve_gap_m",
        ] {
            assert!(bearing[key].is_number(), "{context}: `{key}` in {bearing}");
        }
        assert!(bearing["whirl_class"].is_string(), "{context}: {bearing}");
    }
    let over = |key: &str, pick: fn(f64, f64) -> f64| {
        list.iter()
            .map(|b| num(b, key))
            .reduce(pick)
            .expect("two bearings")
    };
    for key in ["peak_contact_force_n", "first_impact_peak_n"] {
        assert_eq!(num(json, key), over(key, f64::max), "{context}: {key}");
    }
    assert_eq!(
        num(json, "rotor_sleeve_collisions"),
        over("rotor_sleeve_collisions", f64::max),
        "{context}"
    );
    assert_eq!(
        num(json, "min_rotor_sleeve_gap_m"),
        over("min_rotor_sleeve_gap_m", f64::min),
        "{context}"
    );
    let worst = list
        .iter()
        .map(|b| severity(&b["whirl_class"]))
        .max()
        .expect("two bearings");
    assert_eq!(severity(&json["whirl_class"]), worst, "{context}");
}

#[test]
fn bearings_list_has_planes_a_and_b_and_the_top_level_is_the_worst_of_them() {
    let sym = simulate(
        "problems/two-plane-paper.toml",
        &["simulation.duration_s=0.02"],
    );
    assert_worst_over_two_bearings(&sym, "two-plane-paper.toml");
    // The overhung machine's bearings differ: measured at 20000 rpm, peaks 751 N (A) and
    // 3290 N (B), collisions 1 and 4; at 30000 rpm over 0.05 s, A rocks and B bounces, so
    // the top-level class is B's.
    for rpm in ["20000", "30000"] {
        let json = overhung(rpm, "0", &[]);
        let context = format!("two-plane.toml at {rpm} rpm");
        assert_worst_over_two_bearings(&json, &context);
        let [a, b] = bearings(&json) else {
            panic!("{context}: two bearings expected")
        };
        assert_ne!(
            num(a, "peak_contact_force_n"),
            num(b, "peak_contact_force_n"),
            "{context}: the overhung bearings should differ"
        );
    }
}

#[test]
fn planar_drop_has_one_bearing_entry_planar_equal_to_the_top_level() {
    let json = simulate("problems/paper.toml", &["simulation.duration_s=0.02"]);
    let [entry] = bearings(&json) else {
        panic!("one bearing expected: {json}")
    };
    assert_eq!(entry["plane"], "planar");
    let entry = entry.as_object().expect("an object");
    let top = json.as_object().expect("an object");
    for (key, value) in entry {
        if key != "plane" {
            assert_eq!(Some(value), top.get(key), "`{key}`");
        }
    }
    for key in top.keys().filter(|k| *k != "bearings") {
        assert!(entry.contains_key(key), "`{key}` missing from the entry");
    }
}

/// The overhung machine of `problems/two-plane.toml` dropped for 0.05 s at `rpm` and drop
/// phase `phase` (deg), with the further options `extra`: its JSON.
fn overhung(rpm: &str, phase: &str, extra: &[&str]) -> Value {
    simulate_with(
        "problems/two-plane.toml",
        &[
            "simulation.duration_s=0.05",
            &format!("rotor.speed_rpm={rpm}"),
            &format!("amb.drop_phase_deg={phase}"),
        ],
        extra,
    )
}

#[test]
fn overhung_machine_energy_account_balances() {
    // Energy in = energy out over the whole drop: the two-plane friction, damping, drag and
    // unbalance powers integrated against the change of the mechanical energy. Measured at
    // 0.05 s over 10000-30000 rpm and four drop phases: |error| / initial at most 9.1e-10,
    // |error| / dissipated at most 4.1e-7.
    for (rpm, phase) in [("10000", "180"), ("20000", "0"), ("30000", "270")] {
        let json = overhung(rpm, phase, &[]);
        let energy = &json["energy"];
        let dissipated: f64 = [
            "friction_j",
            "contact_damping_j",
            "buffer_damping_j",
            "drag_j",
            "support_damping_j",
        ]
        .iter()
        .map(|k| num(energy, k))
        .sum();
        let error = num(energy, "balance_error_j");
        let initial = num(energy, "initial_j");
        // Measured at 20000 rpm: 149 J of the 1.0e5 J go into friction and drag in 50 ms.
        assert!(dissipated > 10.0, "{rpm} rpm: {energy}");
        assert!(
            (error / initial).abs() < 5e-9,
            "{rpm} rpm, {phase} deg: {energy}"
        );
        assert!(
            (error / dissipated).abs() < 2e-6,
            "{rpm} rpm, {phase} deg: {energy}"
        );
    }
}

/// A number from a TOML table by its dotted path.
fn toml_num(doc: &toml::Table, path: &str) -> f64 {
    let mut parts = path.split('.');
    let first = parts.next().expect("a key");
    let mut value = &doc[first];
    for part in parts {
        value = &value[part];
    }
    value
        .as_float()
        .unwrap_or_else(|| panic!("no number at `{path}`"))
}

/// The first time of a trace at which `column` is above zero.
fn first_positive(header: &[&str], rows: &[Vec<f64>], column: &str) -> f64 {
    let i = header.iter().position(|c| *c == column).expect(column);
    rows.iter()
        .find(|r| r[i] > 0.0)
        .map(|r| r[0])
        .unwrap_or_else(|| panic!("`{column}` never positive"))
}

/// A trace CSV: its header and its rows of numbers.
fn read_trace(path: &Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).expect("trace written");
    let mut lines = text.lines();
    let header = lines.next().expect("a header").to_string();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|c| c.parse().unwrap_or_else(|_| panic!("cell {c:?}")))
                .collect()
        })
        .collect();
    (header, rows)
}

#[test]
fn overhung_machine_lands_first_on_its_heavier_loaded_bearing_and_collides_there_first() {
    let path = common::problem_path("two-plane.toml");
    let doc: toml::Table = std::fs::read_to_string(&path).unwrap().parse().unwrap();
    // The lever rule about the other catcher bearing: the rest share of each bearing.
    let centre = toml_num(&doc, "two_plane.mass_centre_m");
    let [a, b] = ["a", "b"].map(|p| toml_num(&doc, &format!("two_plane.{p}.cb_position_m")));
    let share_b = (centre - a) / (b - a);
    assert!(share_b > 0.5, "B carries {share_b} at rest");
    // Levitated, the AMBs carry the weight W by the same rule about their own positions, each
    // sagging by its load over its stiffness; the rigid rotor's sag is the line through the
    // two, and larger at B's catcher bearing. The rotor falls without turning (gravity acts
    // at the mass centre) onto the same clearance in both planes, so B lands first.
    let [amb_a, amb_b] =
        ["a", "b"].map(|p| toml_num(&doc, &format!("two_plane.{p}.amb_position_m")));
    let stiffness = |p: &str| {
        doc["two_plane"][p]
            .get("amb")
            .and_then(|amb| amb.get("stiffness_n_per_m"))
            .and_then(toml::Value::as_float)
            .unwrap_or_else(|| toml_num(&doc, "amb.stiffness_n_per_m"))
    };
    let amb_share_b = (centre - amb_a) / (amb_b - amb_a);
    let [sag_amb_a, sag_amb_b] = [
        (1.0 - amb_share_b) / stiffness("a"),
        amb_share_b / stiffness("b"),
    ];
    let sag = |x: f64| sag_amb_a + (sag_amb_b - sag_amb_a) * (x - amb_a) / (amb_b - amb_a);
    assert!(
        sag(b) > sag(a),
        "sags per newton of weight: {} at A, {} at B",
        sag(a),
        sag(b)
    );

    let dir = tempfile::tempdir().unwrap();
    let trace = dir.path().join("trace.csv");
    let trace_arg = trace.to_str().unwrap();
    // Statics alone put the rotor on its sleeve where K_f < share m g / s: 5.05e5 N/m at A,
    // 1.46e6 N/m at B. With K_f 1e6 N/m and C_f 4000 N s/m in both planes, between the two,
    // B's rotor reaches its sleeve and A's does not. Measured over 10000-30000 rpm: B collides
    // five times, 8-10 um into its stop, while A keeps 33-37 um of its 150 um clearance.
    let buffers: Vec<String> = ["a", "b"]
        .iter()
        .flat_map(|p| {
            [
                format!("two_plane.{p}.buffer.stiffness_n_per_m=1e6"),
                format!("two_plane.{p}.buffer.damping_n_s_per_m=4000"),
            ]
        })
        .flat_map(|set| ["--set".to_string(), set])
        .collect();
    for (rpm, phase) in [("10000", "0"), ("20000", "180"), ("30000", "90")] {
        let mut extra: Vec<&str> = buffers.iter().map(String::as_str).collect();
        extra.extend(["--trace", trace_arg]);
        let json = overhung(rpm, phase, &extra);
        let [pa, pb] = bearings(&json) else {
            panic!("two bearings expected")
        };
        assert_eq!(
            pa["rotor_sleeve_collisions"], 0,
            "{rpm} rpm, {phase} deg: {pa}"
        );
        assert!(
            pb["rotor_sleeve_collisions"].as_u64().unwrap() > 0,
            "{rpm} rpm, {phase} deg: {pb}"
        );
        // B, which sags more while levitated, touches its catcher bearing first.
        let (header, rows) = read_trace(&trace);
        let header: Vec<&str> = header.split(',').collect();
        let lands_a = first_positive(&header, &rows, "a_race_force_n");
        let lands_b = first_positive(&header, &rows, "b_race_force_n");
        assert!(
            lands_b < lands_a,
            "{rpm} rpm, {phase} deg: A lands at {lands_a} s, B at {lands_b} s"
        );
    }
}

/// Runs `simulate PROBLEM` for 0.02 s with `--trace PATH`: the trace's header and rows.
fn traced(problem: &str, path: &Path) -> (String, Vec<Vec<f64>>) {
    simulate_with(
        problem,
        &["simulation.duration_s=0.02"],
        &["--trace", path.to_str().unwrap()],
    );
    read_trace(path)
}

#[test]
fn symmetric_trace_has_both_planes_columns_and_each_carries_half_the_planar_race_force() {
    let dir = tempfile::tempdir().unwrap();
    let (planar_header, planar) = traced("problems/paper.toml", &dir.path().join("planar.csv"));
    let (header, two) = traced("problems/two-plane-paper.toml", &dir.path().join("two.csv"));
    let columns: Vec<&str> = planar_header.split(',').collect();
    assert_eq!(columns[0], "t_s");
    let expected: Vec<String> = std::iter::once("t_s".to_string())
        .chain(
            ["a", "b"]
                .iter()
                .flat_map(|p| columns[1..].iter().map(move |c| format!("{p}_{c}"))),
        )
        .collect();
    let header: Vec<&str> = header.split(',').collect();
    assert_eq!(header, expected);
    // 0.02 s at the bundled 1e-5 s output interval, both ends included.
    assert_eq!(two.len(), 2001);
    assert_eq!(planar.len(), two.len());
    for row in &two {
        assert_eq!(row.len(), header.len(), "row at {} s", row[0]);
    }
    let at = |name: &str| header.iter().position(|c| *c == name).expect(name);
    let [a, b] = ["a_race_force_n", "b_race_force_n"].map(at);
    let force = columns.iter().position(|c| *c == "race_force_n").unwrap();
    let half_peak = planar.iter().map(|r| r[force]).fold(0.0, f64::max) / 2.0;
    let mut worst = 0.0_f64;
    for (row, planar_row) in two.iter().zip(&planar) {
        assert_eq!(row[0], planar_row[0], "sample times");
        // The trace prints 10 significant digits: A and B agree to that, or to 1e-9 of the
        // peak where the force is small (measured at most 1.9e-8 N, at 0.063 N as the sleeve
        // leaves the race: the planes' rounding differs in the last bits).
        assert!(
            (row[a] - row[b]).abs() <= 2e-9 * row[a].abs().max(half_peak),
            "at {} s: A {} N, B {} N",
            row[0],
            row[a],
            row[b]
        );
        worst = worst.max((row[a] - planar_row[force] / 2.0).abs());
    }
    // Each bearing carries half the planar force at every sample, not only at the peak:
    // measured at most 0.0095 N off, 4.5e-5 of the 208.6 N half peak.
    assert!(
        worst < 2e-4 * half_peak,
        "{worst} N off half the planar race force"
    );
}

/// Checks that `simulate` of `args` is refused as bad input naming every `needle`.
fn assert_refused(args: &[&str], needles: &[&str]) {
    common::assert_input_failure(
        &common::rotordrop_in(root(), args),
        &format!("{args:?}"),
        needles,
    );
}

#[test]
fn a_shared_key_both_planes_set_for_themselves_is_refused_rather_than_ignored() {
    // problems/two-plane.toml gives each plane its own K_f: `--kf` (the shared
    // buffer.stiffness_n_per_m) would change neither plane.
    assert_refused(
        &["simulate", "problems/two-plane.toml", "--kf", "5e6"],
        &[
            "--kf",
            "`buffer.stiffness_n_per_m` = 5000000",
            "two_plane.a.buffer.stiffness_n_per_m",
            "two_plane.b.buffer.stiffness_n_per_m",
        ],
    );
}

#[test]
fn two_plane_section_on_a_planar_rotor_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = common::extending_robust_paper(
        dir.path(),
        "planar-with-section.toml",
        "[two_plane]\n\
         transverse_inertia_kg_m2 = 0.0667\n\
         mass_centre_m = 0.0\n\
         [two_plane.a]\n\
         cb_position_m = -0.1\n\
         amb_position_m = -0.1\n\
         [two_plane.b]\n\
         cb_position_m = 0.1\n\
         amb_position_m = 0.1\n",
    );
    let path = path.to_str().unwrap();
    assert_refused(
        &["simulate", path],
        &[path, "`two_plane`", "model.rotor = \"two_plane\""],
    );
}

#[test]
fn two_plane_rotor_without_its_section_is_refused() {
    assert_refused(
        &[
            "simulate",
            "problems/paper.toml",
            "--set",
            "model.rotor=\"two_plane\"",
        ],
        &["model.rotor", "\"two_plane\"", "[two_plane]"],
    );
}

/// Runs `sweep` on a problem extending `base` (a bundled file) with one scenario (20000 rpm,
/// phase 0), exact designs, 0.02 s drops and a two-point K_f axis from `kf_min` to `kf_max`
/// (N/m): its rows, each column by name, in K_f order.
fn tiny_sweep(base: &str, kf_min: f64, kf_max: f64) -> Vec<Row> {
    let dir = tempfile::tempdir().unwrap();
    let base = common::problem_path(base).display().to_string();
    let problem = dir.path().join("tiny.toml");
    let body = format!(
        "extends = {base:?}\n\
         [simulation]\n\
         duration_s = 0.02\n\
         [design]\n\
         [[design.variable]]\n\
         key = \"buffer.stiffness_n_per_m\"\n\
         min = 1.0e4\n\
         max = 1.0e8\n\
         [scenarios.vary]\n\
         \"rotor.speed_rpm\" = [20000.0]\n\
         \"amb.drop_phase_deg\" = [0.0]\n\
         [sweep]\n\
         [[sweep.axis]]\n\
         key = \"buffer.stiffness_n_per_m\"\n\
         min = {kf_min:e}\n\
         max = {kf_max:e}\n\
         points = 2\n\
         scale = \"log\"\n"
    );
    std::fs::write(&problem, body).unwrap();
    let out_file = dir.path().join("tiny.sweep.csv");
    succeeded(
        dir.path(),
        &[
            "sweep",
            problem.to_str().unwrap(),
            "--out",
            out_file.to_str().unwrap(),
        ],
    );
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(&out_file)
        .expect("sweep results written");
    let header = reader.headers().unwrap().clone();
    let mut rows: Vec<Row> = reader
        .records()
        .map(|r| {
            header
                .iter()
                .map(String::from)
                .zip(r.unwrap().iter().map(String::from))
                .collect()
        })
        .collect();
    let kf = |row: &Row| -> f64 { row["buffer.stiffness_n_per_m"].parse().unwrap() };
    rows.sort_by(|a, b| kf(a).total_cmp(&kf(b)));
    assert_eq!(rows.len(), 2, "{rows:?}");
    rows
}

#[test]
fn symmetric_sweep_gives_each_bearing_half_the_planar_force_and_the_planar_objective() {
    // The planar grid at K_f 6e5 and 2e6 N/m (C_f 2000), the symmetric rotor's at half of
    // each per plane (C_f 1000). The planar rows leave the per-bearing columns empty.
    let planar = tiny_sweep("paper.toml", 6.0e5, 2.0e6);
    let two = tiny_sweep("two-plane-paper.toml", 3.0e5, 1.0e6);
    let columns = ["peak_contact_force_n", "first_impact_peak_n", "whirl_class"];
    for row in &planar {
        for plane in ["a", "b"] {
            for column in columns {
                let key = format!("bearing_{plane}_{column}");
                assert_eq!(row[&key], "", "planar row fills `{key}`");
            }
        }
    }
    for (row, planar_row) in two.iter().zip(&planar) {
        let cell = |key: &str| -> f64 {
            row[key]
                .parse()
                .unwrap_or_else(|_| panic!("`{key}` = {:?}", row[key]))
        };
        let [a, b] = ["a", "b"].map(|p| cell(&format!("bearing_{p}_peak_contact_force_n")));
        assert!((a / b - 1.0).abs() < 1e-9, "A {a} N, B {b} N");
        assert_eq!(row["bearing_a_whirl_class"], row["bearing_b_whirl_class"]);
        assert_eq!(row["bearing_a_whirl_class"], planar_row["whirl_class"]);
        let half: f64 = planar_row["peak_contact_force_n"].parse::<f64>().unwrap() / 2.0;
        let error = a / half - 1.0;
        // Measured: -1.72e-4 at 3e5 N/m per plane, +3.0e-5 at 1e6 N/m.
        assert!(error.abs() < 6e-4, "{error:e} off half the planar peak");
        assert_eq!(cell("peak_contact_force_n"), a.max(b));
        // The same machine, so the same design figures: the load per bearing over its C_0,
        // and every constraint's margin. Measured: objectives 1.7e-4 and 3.0e-5 apart
        // (relative), margins at most 4.0e-4 apart (contact_out_of_range's).
        let planar_cell = |key: &str| -> f64 { planar_row[key].parse().unwrap() };
        let objective = cell("objective") / planar_cell("objective") - 1.0;
        assert!(objective.abs() < 6e-4, "objectives {objective:e} apart");
        assert_eq!(row["feasible"], planar_row["feasible"]);
        for key in row.keys().filter(|k| k.starts_with("margin_")) {
            if row[key] == planar_row[key] {
                continue;
            }
            let gap = cell(key) - planar_cell(key);
            assert!(gap.abs() < 1.5e-3, "`{key}`: {gap:e} off the planar margin");
        }
    }
}
