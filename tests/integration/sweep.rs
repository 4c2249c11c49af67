//! End-to-end behaviour of the sweep machinery with a cheap synthetic evaluation: resume,
//! sharding plus merge, and independence from the thread count.

use std::fs;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use rotordrop::problem::Scenario;
use rotordrop::progress::Quiet;
use rotordrop::sweep::{
    load, merge, run_sweep, Case, Row, Shard, Store, StoredRow, SweepSpec, TableHeader,
};
use rotordrop::Error;

const PROBLEM: &str = r#"
    [sweep]
    [[sweep.axis]]
    key = "buffer.stiffness_n_per_m"
    min = 1e4
    max = 1e8
    points = 5
    scale = "log"
    [[sweep.axis]]
    key = "buffer.damping_n_s_per_m"
    min = 0.0
    max = 3000.0
    points = 4
"#;

fn cases() -> Vec<Case> {
    let spec = SweepSpec::from_toml(PROBLEM, "p.toml").unwrap();
    let scenarios = [
        Scenario::nominal(),
        Scenario {
            label: "heavy".to_string(),
            overrides: vec![("rotor.mass_kg".to_string(), 80.0)],
        },
    ];
    spec.cases("p.toml", &scenarios).unwrap()
}

fn header(problem_hash: &str) -> TableHeader {
    let keys = vec![
        "buffer.stiffness_n_per_m".to_string(),
        "buffer.damping_n_s_per_m".to_string(),
    ];
    let columns = vec!["peak_force_n".to_string(), "regime".to_string()];
    TableHeader::new(problem_hash, "p.toml", keys, columns).unwrap()
}

/// Stands in for a drop simulation: a pure function of the case's settings.
fn evaluate(case: &Case) -> Row {
    let stiffness = case.value("buffer.stiffness_n_per_m").unwrap();
    let damping = case.value("buffer.damping_n_s_per_m").unwrap();
    let mass: f64 = case
        .assignments()
        .find(|(key, _)| *key == "rotor.mass_kg")
        .map_or(50.0, |(_, v)| v);
    let force = (stiffness * mass).sqrt() * 9.81 + damping / 7.0;
    let regime = if damping > stiffness.sqrt() {
        "overdamped, \"sticky\""
    } else {
        "bouncing"
    };
    vec![force.to_string(), regime.to_string()]
}

fn sweep_into(path: &Path, shard: Shard, eval: impl Fn(&Case) -> Row + Sync) -> usize {
    let store = Store::open(path, header("abc123"), None, None).unwrap();
    run_sweep(&cases(), shard, &store, eval, &Quiet)
        .unwrap()
        .evaluated
}

fn rows(path: &Path) -> Vec<StoredRow> {
    load(path).unwrap().rows
}

/// The rows of an uninterrupted, unsharded sweep.
fn reference(dir: &Path) -> Vec<StoredRow> {
    let path = dir.join("reference.csv");
    sweep_into(&path, Shard::ALL, evaluate);
    rows(&path)
}

fn results_error(error: Error) -> (String, String) {
    match error {
        Error::Results { origin, message } => (origin, message),
        other => panic!("expected Error::Results, got {other:?}"),
    }
}

#[test]
fn a_sweep_stores_every_case_once_in_loadable_order() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.csv");
    let all = cases();
    let store = Store::open(&path, header("abc123"), None, None).unwrap();
    let summary = run_sweep(&all, Shard::ALL, &store, evaluate, &Quiet).unwrap();
    assert_eq!(
        (summary.shard_cases, summary.skipped, summary.evaluated),
        (40, 0, 40)
    );
    let table = load(&path).unwrap();
    assert_eq!(table.header, header("abc123"));
    assert_eq!(table.rows.len(), all.len());
    for (row, case) in table.rows.iter().zip(&all) {
        assert_eq!(row.case_id, case.id);
        assert_eq!(row.values, [case.values[0].1, case.values[1].1]);
        assert_eq!(row.scenario, case.scenario);
        assert_eq!(row.cells, evaluate(case));
    }
    let text = fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("# rotordrop sweep format=1 problem_hash=abc123 problem=p.toml\n"));
    assert_eq!(
        text.lines().nth(1).unwrap(),
        "case_id,buffer.stiffness_n_per_m,buffer.damping_n_s_per_m,scenario,peak_force_n,regime"
    );
}

#[test]
fn rerun_after_a_crash_evaluates_only_the_missing_cases() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.csv");
    let calls = AtomicUsize::new(0);
    let crashed = catch_unwind(AssertUnwindSafe(|| {
        sweep_into(&path, Shard::ALL, |case| {
            if calls.fetch_add(1, Ordering::SeqCst) >= 12 {
                panic!("simulated kill");
            }
            evaluate(case)
        })
    }));
    assert!(crashed.is_err());
    let stored = rows(&path).len();
    assert!((1..40).contains(&stored), "{stored} rows survived");

    let calls = AtomicUsize::new(0);
    let evaluated = sweep_into(&path, Shard::ALL, |case| {
        calls.fetch_add(1, Ordering::SeqCst);
        evaluate(case)
    });
    assert_eq!(evaluated, 40 - stored);
    assert_eq!(calls.into_inner(), 40 - stored);
    assert_eq!(rows(&path), reference(dir.path()));
    assert_eq!(
        sweep_into(&path, Shard::ALL, |_| panic!("nothing left to do")),
        0
    );
}

#[test]
fn a_line_cut_by_a_kill_is_dropped_and_recomputed() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.csv");
    sweep_into(&path, Shard::ALL, evaluate);
    let text = fs::read_to_string(&path).unwrap();
    // Comment, header, 7 whole rows, then half of the 8th.
    let kept: usize = text.split_inclusive('\n').take(9).map(str::len).sum();
    let eighth = text[kept..].split_inclusive('\n').next().unwrap();
    fs::write(&path, &text[..kept + eighth.len() / 2]).unwrap();
    assert_eq!(rows(&path).len(), 7, "the torn line is not a row");

    let calls = AtomicUsize::new(0);
    sweep_into(&path, Shard::ALL, |case| {
        calls.fetch_add(1, Ordering::SeqCst);
        evaluate(case)
    });
    assert_eq!(calls.into_inner(), 33);
    assert_eq!(rows(&path), reference(dir.path()));
    let repaired = fs::read_to_string(&path).unwrap();
    assert_eq!(
        repaired.lines().count(),
        42,
        "comment + header + 40 rows, no fragment"
    );
}

#[test]
fn one_shard_then_the_whole_sweep_runs_the_rest() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.csv");
    assert_eq!(
        sweep_into(&path, Shard::parse("1/3", "t").unwrap(), evaluate),
        14
    );
    assert_eq!(sweep_into(&path, Shard::ALL, evaluate), 26);
    assert_eq!(rows(&path), reference(dir.path()));
}

#[test]
fn resume_refuses_the_file_of_another_problem() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.csv");
    sweep_into(&path, Shard::ALL, evaluate);
    let error = Store::open(&path, header("fff999"), None, None)
        .err()
        .unwrap();
    let (origin, message) = results_error(error);
    assert_eq!(origin, path.display().to_string());
    assert!(
        message.contains("abc123") && message.contains("fff999"),
        "{message}"
    );

    let other_columns = TableHeader {
        columns: vec!["peak_force_n".to_string()],
        ..header("abc123")
    };
    let (_, message) = results_error(Store::open(&path, other_columns, None, None).err().unwrap());
    assert!(message.contains("columns"), "{message}");
}

#[test]
fn resume_refuses_a_file_that_is_not_a_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("data.csv");
    fs::write(&path, "a,b\n1,2\n").unwrap();
    let (_, message) = results_error(
        Store::open(&path, header("abc123"), None, None)
            .err()
            .unwrap(),
    );
    assert!(message.contains("not a rotordrop sweep"), "{message}");
    assert_eq!(
        fs::read_to_string(&path).unwrap(),
        "a,b\n1,2\n",
        "left untouched"
    );
}

#[test]
fn append_refuses_rows_that_would_break_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.csv");
    let store = Store::open(&path, header("abc123"), None, None).unwrap();
    let case = &cases()[0];
    let short = vec!["1".to_string()];
    assert!(matches!(
        store.append(case, short),
        Err(Error::Results { .. })
    ));
    let multiline = vec!["1".to_string(), "two\nlines".to_string()];
    assert!(matches!(
        store.append(case, multiline),
        Err(Error::Results { .. })
    ));
    store.append(case, evaluate(case)).unwrap();
    assert!(matches!(
        store.append(case, evaluate(case)),
        Err(Error::Results { .. })
    ));
    assert_eq!(store.done_count().unwrap(), 1);
    assert_eq!(rows(&path).len(), 1);
}

fn shard_files(dir: &Path, count: usize) -> Vec<PathBuf> {
    (1..=count)
        .map(|index| {
            let path = dir.join(format!("shard-{index}.csv"));
            sweep_into(&path, Shard::new(index, count, "t").unwrap(), evaluate);
            path
        })
        .collect()
}

#[test]
fn merged_shards_equal_the_unsharded_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let shards = shard_files(dir.path(), 3);
    let out = dir.path().join("sweep.csv");
    let all = cases();
    let summary = merge(&shards, &out, Some(&all), None).unwrap();
    assert_eq!((summary.rows, summary.duplicates), (40, 0));
    assert!(summary.cut_short.is_empty());
    assert!(summary.missing.is_empty());
    assert_eq!(load(&out).unwrap().header, header("abc123"));
    assert_eq!(rows(&out), reference(dir.path()));
    let text = fs::read_to_string(&out).unwrap();
    let ids: Vec<&str> = text
        .lines()
        .skip(2)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    let expected: Vec<&str> = all.iter().map(|c| c.id.as_str()).collect();
    assert_eq!(ids, expected, "rows in case order in the file itself");
}

#[test]
fn merge_drops_duplicates_and_reports_missing_cases() {
    let dir = tempfile::tempdir().unwrap();
    let shards = shard_files(dir.path(), 3);
    let inputs = [shards[0].clone(), shards[1].clone(), shards[0].clone()];
    let out = dir.path().join("sweep.csv");
    let all = cases();
    let summary = merge(&inputs, &out, Some(&all), None).unwrap();
    let third = Shard::new(3, 3, "t").unwrap();
    assert_eq!(summary.duplicates, 14);
    assert_eq!(summary.rows, 40 - third.select(&all).len());
    let missing: Vec<&Case> = summary.missing.iter().collect();
    assert_eq!(missing, third.select(&all));
    assert_eq!(rows(&out).len(), summary.rows);
}

#[test]
fn merge_refuses_files_of_different_problems() {
    let dir = tempfile::tempdir().unwrap();
    let mine = dir.path().join("mine.csv");
    sweep_into(&mine, Shard::ALL, evaluate);
    let theirs = dir.path().join("theirs.csv");
    let store = Store::open(&theirs, header("0ther"), None, None).unwrap();
    run_sweep(&cases(), Shard::ALL, &store, evaluate, &Quiet).unwrap();
    let out = dir.path().join("sweep.csv");
    let (origin, message) = results_error(merge(&[&mine, &theirs], &out, None, None).unwrap_err());
    assert_eq!(origin, theirs.display().to_string());
    assert!(message.contains(&mine.display().to_string()), "{message}");
    assert!(
        message.contains("abc123") && message.contains("0ther"),
        "{message}"
    );
    assert!(!out.exists(), "nothing written");
}

/// The cases of the grid with its damping axis stretched to 4000 N s/m, under the nominal
/// scenario alone: most of them differ from the file's.
fn edited_grid_cases() -> Vec<Case> {
    let edited = SweepSpec::from_toml(&PROBLEM.replace("3000.0", "4000.0"), "p.toml").unwrap();
    edited.cases("p.toml", &[Scenario::nominal()]).unwrap()
}

#[test]
fn merge_refuses_rows_of_another_grid() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.csv");
    sweep_into(&path, Shard::ALL, evaluate);
    let out = dir.path().join("sweep.csv");
    let error = merge(&[&path], &out, Some(&edited_grid_cases()), None).unwrap_err();
    assert_eq!(error.exit_code(), 2, "{error}");
    let message = error.to_string();
    assert!(
        message.contains("line ") && message.contains("is not one of the 20 cases"),
        "{message}"
    );
    assert!(!out.exists(), "nothing written");
}

#[test]
fn resume_refuses_rows_of_another_grid_with_their_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.csv");
    sweep_into(&path, Shard::ALL, evaluate);
    let before = fs::read(&path).unwrap();
    let error = Store::open(&path, header("abc123"), None, Some(&edited_grid_cases()))
        .err()
        .unwrap();
    assert_eq!(error.exit_code(), 2, "{error}");
    assert!(error.to_string().contains("line "), "{error}");
    assert_eq!(fs::read(&path).unwrap(), before, "file untouched");
}

#[test]
fn thread_count_does_not_change_the_results() {
    let dir = tempfile::tempdir().unwrap();
    let by_threads = |threads: usize| {
        let path = dir.path().join(format!("threads-{threads}.csv"));
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| sweep_into(&path, Shard::ALL, evaluate));
        rows(&path)
    };
    assert_eq!(by_threads(1), by_threads(2));
}

#[test]
fn merge_refuses_inputs_that_disagree_and_names_a_cut_short_row() {
    let dir = tempfile::tempdir().unwrap();
    let mine = dir.path().join("mine.csv");
    sweep_into(&mine, Shard::ALL, evaluate);
    let text = fs::read_to_string(&mine).unwrap();
    let out = dir.path().join("out.csv");

    // The same cases with other numbers: a conflict, counted and named, and nothing written.
    let other = dir.path().join("other.csv");
    let changed = |force: &str| {
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        for line in lines.iter_mut().skip(2).take(3) {
            // case_id, the two axis values, scenario, then the peak force.
            let mut fields: Vec<&str> = line.splitn(6, ',').collect();
            fields[4] = force;
            *line = fields.join(",");
        }
        lines.join("\n") + "\n"
    };
    fs::write(&other, changed("12345")).unwrap();
    let (_, message) = results_error(merge(&[&mine, &other], &out, None, None).unwrap_err());
    assert!(
        message.contains("3 cases are stored with different numbers"),
        "{message}"
    );
    let first_id = text.lines().nth(2).unwrap().split(',').next().unwrap();
    assert!(message.contains(first_id), "{message}");
    assert!(!out.exists());

    // One case index under two ids: files of different grids.
    let renamed = dir.path().join("renamed.csv");
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let (id, rest) = lines[2].split_once(',').unwrap();
    let (index, _) = id.split_once('-').unwrap();
    lines[2] = format!("{index}-deadbeefdeadbeef,{rest}");
    let kept: Vec<String> = lines[..3].to_vec();
    fs::write(&renamed, kept.join("\n") + "\n").unwrap();
    let (_, message) = results_error(merge(&[&mine, &renamed], &out, None, None).unwrap_err());
    assert!(message.contains("different grids"), "{message}");

    // A last row cut short is left out and said, even without the case list.
    let cut = dir.path().join("cut.csv");
    fs::write(&cut, format!("{text}{}", &lines[3][..10])).unwrap();
    let summary = merge(&[&cut], &out, None, None).unwrap();
    assert_eq!(summary.cut_short, vec![cut.clone()]);
    assert!(summary.to_string().contains("cut short"), "{summary}");
}
