//! Fault injection: `sweep` and `optimize` killed with SIGKILL at seeded random points, then
//! resumed by running the same command again, give exactly the uninterrupted result.
//!
//! A kill point is a number of finished results (rows or log lines) to wait for, at least one
//! and at most three quarters of the run, plus a random extra delay of up to 3 ms, so that
//! kills land between results and mid-write whatever the machine's speed, and always mid-run:
//! the quarter left takes tens of milliseconds (measured: the sweep's 48 cases take about 0.5
//! s, the optimisation's 30 designs about 0.4 s, each on two loaded cores).

use crate::common;

use std::os::unix::fs::{FileTypeExt, MetadataExt};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// Kill points per command.
const KILLS: usize = 14;

/// Kills that must land mid-run (the process still running, with some but not all of its
/// results written) for the test to check anything.
const MID_RUN: usize = 10;

/// The shared small sweep grown to 6 x 4 designs at two speeds, 48 cases of 0.05 s drops:
/// about half a second in all.
fn sweep_body() -> String {
    common::SMALL_SWEEP
        .replace("duration_s = 0.02", "duration_s = 0.05")
        .replace("points = 3", "points = 6")
        .replace("points = 2", "points = 4")
}
const SWEEP_CASES: usize = 48;

/// paper.toml's optimisation on 0.02 s drops, with a budget of `OPTIMIZE_EVALS` designs.
const OPTIMIZE: &str = "[simulation]\nduration_s = 0.02\n";
const OPTIMIZE_EVALS: usize = 30;

fn rotordrop(dir: &Path, args: &[&str]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_rotordrop"));
    command
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::null());
    command
}

/// Runs to the end and returns stdout; the run must succeed.
fn complete(dir: &Path, args: &[&str]) -> String {
    let out = rotordrop(dir, args).output().unwrap();
    assert!(out.status.success(), "{args:?} failed");
    String::from_utf8(out.stdout).unwrap()
}

/// Lines of `path` after the first `skip`, or none if it does not exist yet.
fn lines_after(path: &Path, skip: usize) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap_or_default()
        .lines()
        .skip(skip)
        .map(str::to_string)
        .collect()
}

/// Starts `args`, waits until `path` holds `results` complete lines after its first `skip`,
/// waits `extra` more and sends SIGKILL. Returns whether the kill landed mid-run: the run was
/// still going, and `path` held at least one but fewer than `total` results.
fn kill_at(
    dir: &Path,
    args: &[&str],
    path: &Path,
    skip: usize,
    (results, total): (usize, usize),
    extra: Duration,
) -> bool {
    let mut child = rotordrop(dir, args).stdout(Stdio::null()).spawn().unwrap();
    let start = Instant::now();
    while lines_after(path, skip).len() < results {
        if child.try_wait().unwrap().is_some() || start.elapsed() > Duration::from_secs(30) {
            break;
        }
        std::thread::sleep(Duration::from_micros(200));
    }
    std::thread::sleep(extra);
    let running = child.try_wait().unwrap().is_none();
    child.kill().unwrap();
    child.wait().unwrap();
    let written = lines_after(path, skip)
        .iter()
        .filter(|l| !l.is_empty())
        .count();
    running && (1..total).contains(&written)
}

/// A kill point: at least one result and at most three quarters of `total`, and up to 3 ms more.
fn kill_point(rng: &mut Xoshiro256PlusPlus, total: usize) -> (usize, Duration) {
    let results = rng.random_range(1..=total * 3 / 4);
    (results, Duration::from_micros(rng.random_range(0..3000)))
}

fn sorted(mut rows: Vec<String>) -> Vec<String> {
    rows.sort();
    rows
}

#[test]
fn sweeps_killed_at_random_points_resume_to_the_uninterrupted_rows() {
    let dir = tempfile::tempdir().unwrap();
    let problem = common::extending_paper(dir.path(), "sweep.toml", &sweep_body());
    let problem = problem.to_str().unwrap();
    let reference = dir.path().join("reference.csv");
    complete(
        dir.path(),
        &["sweep", problem, "--out", reference.to_str().unwrap()],
    );
    let expected = sorted(lines_after(&reference, 2));
    assert_eq!(expected.len(), SWEEP_CASES);

    let mut rng = Xoshiro256PlusPlus::seed_from_u64(13);
    let mut interrupted = 0;
    for trial in 0..KILLS {
        let out = dir.path().join(format!("killed-{trial}.csv"));
        let args = ["sweep", problem, "--out", out.to_str().unwrap()];
        let (rows, extra) = kill_point(&mut rng, SWEEP_CASES);
        if kill_at(dir.path(), &args, &out, 2, (rows, SWEEP_CASES), extra) {
            interrupted += 1;
        }
        complete(dir.path(), &args);
        assert_eq!(
            sorted(lines_after(&out, 2)),
            expected,
            "trial {trial}: killed after {rows} rows + {extra:?}"
        );
    }
    assert!(
        interrupted >= MID_RUN,
        "only {interrupted} of {KILLS} kills landed mid-run"
    );
}

/// The lines of an evaluation log, sorted, each without the drops' wall-clock times (the one
/// figure that differs between two runs of the same drop).
fn sorted_log(path: &Path) -> Vec<String> {
    fn without_wall_time(value: &mut serde_json::Value) {
        match value {
            serde_json::Value::Object(map) => {
                map.remove("wall_time_s");
                map.values_mut().for_each(without_wall_time);
            }
            serde_json::Value::Array(items) => items.iter_mut().for_each(without_wall_time),
            _ => {}
        }
    }
    let lines = lines_after(path, 0).into_iter().map(|line| {
        let mut value: serde_json::Value = serde_json::from_str(&line).unwrap();
        without_wall_time(&mut value);
        value.to_string()
    });
    sorted(lines.collect())
}

/// The parts of `optimize --json` that a resumed run must reproduce.
fn outcome(json: &str) -> (serde_json::Value, serde_json::Value, serde_json::Value) {
    let v: serde_json::Value = serde_json::from_str(json).unwrap();
    (
        v["best"].clone(),
        v["objective"].clone(),
        v["evaluations"].clone(),
    )
}

#[test]
fn optimisations_killed_at_random_points_resume_to_the_uninterrupted_best() {
    let dir = tempfile::tempdir().unwrap();
    let problem = common::extending_paper(dir.path(), "optimize.toml", OPTIMIZE);
    let problem = problem.to_str().unwrap();
    let evals = OPTIMIZE_EVALS.to_string();
    let run = |log: &Path| {
        [
            "optimize".to_string(),
            problem.to_string(),
            "--max-evals".to_string(),
            evals.clone(),
            "--log".to_string(),
            log.display().to_string(),
            "--json".to_string(),
        ]
    };
    let reference_log = dir.path().join("reference.jsonl");
    let reference_args = run(&reference_log);
    let reference_args: Vec<&str> = reference_args.iter().map(String::as_str).collect();
    let expected = outcome(&complete(dir.path(), &reference_args));
    assert!(
        expected.1.as_f64().is_some_and(f64::is_finite),
        "{expected:?}"
    );
    let expected_log = sorted_log(&reference_log);
    assert_eq!(
        expected_log.len(),
        1 + OPTIMIZE_EVALS,
        "header and one line a design"
    );

    let mut rng = Xoshiro256PlusPlus::seed_from_u64(31);
    let mut interrupted = 0;
    for trial in 0..KILLS {
        let log = dir.path().join(format!("killed-{trial}.jsonl"));
        let args = run(&log);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (lines, extra) = kill_point(&mut rng, OPTIMIZE_EVALS);
        if kill_at(dir.path(), &args, &log, 1, (lines, OPTIMIZE_EVALS), extra) {
            interrupted += 1;
        }
        let resumed = outcome(&complete(dir.path(), &args));
        let context = format!("trial {trial}: killed after {lines} evaluations + {extra:?}");
        assert_eq!(resumed, expected, "{context}");
        assert_eq!(sorted_log(&log), expected_log, "{context}: evaluation log");
    }
    assert!(
        interrupted >= MID_RUN,
        "only {interrupted} of {KILLS} kills landed mid-run"
    );
}

/// Runs `simulate` with `args` in `dir` with a deadline, so that a blocking open fails the
/// test instead of hanging it; returns the exit code and stderr.
fn simulate_within(dir: &Path, args: &[&str], deadline: Duration) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rotordrop"))
        .arg("simulate")
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > deadline {
            child.kill().unwrap();
            panic!("simulate {args:?} still running after {deadline:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A short drop of the paper's problem, cheap enough to run many times.
fn short_drop(dir: &Path) -> String {
    common::extending_paper(dir, "short.toml", "[simulation]\nduration_s = 0.01\n")
        .display()
        .to_string()
}

#[test]
fn a_fifo_or_a_never_ending_device_as_problem_file_is_refused_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("p.toml");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let extends = dir.path().join("extends-fifo.toml");
    std::fs::write(&extends, "extends = \"p.toml\"\n").unwrap();
    // A flexible rotor's ROSS file is read by the same rules.
    let flexible =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ross/rotor-example.problem.toml");
    let ross = |name: &str, file: &str| {
        let path = dir.path().join(name);
        std::fs::write(
            &path,
            format!(
                "extends = {:?}\n[flexible]\nross_file = {file:?}\n",
                flexible.display().to_string()
            ),
        )
        .unwrap();
        path.display().to_string()
    };
    let ross_fifo = ross("ross-fifo.toml", "p.toml");
    let ross_zero = ross("ross-zero.toml", "/dev/zero");
    for problem in [
        fifo.to_str().unwrap(),
        "/dev/zero",
        extends.to_str().unwrap(),
        &ross_fifo,
        &ross_zero,
    ] {
        let (code, stderr) = simulate_within(dir.path(), &[problem], Duration::from_secs(20));
        assert_eq!(code, Some(2), "{problem}: {stderr}");
        assert!(stderr.contains("not a regular file"), "{problem}: {stderr}");
    }
}

#[test]
fn a_trace_is_written_through_a_link_and_never_over_a_device_an_input_or_a_stranger() {
    let dir = tempfile::tempdir().unwrap();
    let problem = short_drop(dir.path());
    let run = |trace: &Path| {
        simulate_within(
            dir.path(),
            &[&problem, "--trace", trace.to_str().unwrap()],
            Duration::from_secs(60),
        )
    };

    // Through a symbolic link: the target is written, the link stays a link.
    let target = dir.path().join("target.csv");
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink("target.csv", &link).unwrap();
    assert_eq!(run(&link).0, Some(0));
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::read_to_string(&target)
        .unwrap()
        .starts_with("t_s,"));

    // An unrelated `.partial` beside the trace is neither used nor removed.
    let partial = dir.path().join("target.csv.partial");
    std::fs::write(&partial, "keep me").unwrap();
    assert_eq!(run(&target).0, Some(0));
    assert_eq!(std::fs::read_to_string(&partial).unwrap(), "keep me");

    // The problem file itself, and a file that is not a trace, are left as they were.
    let problem_text = std::fs::read_to_string(&problem).unwrap();
    let (code, stderr) = run(Path::new(&problem));
    assert_eq!(code, Some(2), "{stderr}");
    assert_eq!(std::fs::read_to_string(&problem).unwrap(), problem_text);
    let notes = dir.path().join("notes.csv");
    std::fs::write(&notes, "my notes\n").unwrap();
    let (code, stderr) = run(&notes);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(stderr.contains("not a rotordrop trace CSV"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&notes).unwrap(), "my notes\n");

    // A FIFO and, as root, a device node of its own (never the system's /dev/full).
    let fifo = dir.path().join("fifo.csv");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let (code, stderr) = run(&fifo);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
    let full = dir.path().join("full");
    let made = Command::new("mknod")
        .arg(&full)
        .args(["c", "1", "7"])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if made {
        let (code, stderr) = run(&full);
        assert_eq!(code, Some(2), "{stderr}");
        assert!(stderr.contains("character device"), "{stderr}");
        assert!(std::fs::symlink_metadata(&full)
            .unwrap()
            .file_type()
            .is_char_device());
    }
    let leftovers: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".partial") && n != "target.csv.partial")
        .collect();
    assert!(leftovers.is_empty(), "temporaries left: {leftovers:?}");
}

#[test]
fn two_simulations_tracing_one_file_leave_one_whole_trace() {
    let dir = tempfile::tempdir().unwrap();
    let problem = short_drop(dir.path());
    let trace = dir.path().join("t.csv");
    let spawn = |kf: &str| {
        Command::new(env!("CARGO_BIN_EXE_rotordrop"))
            .args([
                "simulate",
                &problem,
                "--kf",
                kf,
                "--trace",
                trace.to_str().unwrap(),
            ])
            .current_dir(dir.path())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    for _ in 0..5 {
        let (a, b) = (spawn("1e6"), spawn("2e6"));
        for child in [a, b] {
            let out = child.wait_with_output().unwrap();
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert!(
                out.status.success() || (out.status.code() == Some(2) && stderr.contains("in use")),
                "{stderr}"
            );
        }
        let text = std::fs::read_to_string(&trace).unwrap();
        let columns = text.lines().next().unwrap().split(',').count();
        assert!(text.ends_with('\n'));
        assert!(
            text.lines().all(|l| l.split(',').count() == columns),
            "a torn line"
        );
    }
}

#[test]
fn a_merge_onto_one_of_its_inputs_by_any_name_is_refused_before_reading() {
    let dir = tempfile::tempdir().unwrap();
    let problem = common::extending_paper(dir.path(), "small.toml", common::SMALL_SWEEP);
    let problem = problem.to_str().unwrap();
    let a = dir.path().join("a.csv");
    let b = dir.path().join("b.csv");
    complete(
        dir.path(),
        &["sweep", problem, "--shard", "1/2", "--out", "a.csv"],
    );
    complete(
        dir.path(),
        &["sweep", problem, "--shard", "2/2", "--out", "b.csv"],
    );
    std::os::unix::fs::symlink("a.csv", dir.path().join("link.csv")).unwrap();
    std::fs::hard_link(&a, dir.path().join("hard.csv")).unwrap();
    let before = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    for (inputs, out) in [
        (["a.csv", "b.csv"], "a.csv"),
        (["b.csv", "a.csv"], "link.csv"),
        (["link.csv", "b.csv"], "a.csv"),
        (["a.csv", "b.csv"], "hard.csv"),
    ] {
        let run = rotordrop(dir.path(), &["merge", inputs[0], inputs[1], "--out", out])
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{inputs:?} -> {out}: {stderr}");
        assert!(stderr.contains("is the same file as the input"), "{stderr}");
        assert_eq!(
            (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap()),
            before
        );
    }
    assert!(std::fs::symlink_metadata(dir.path().join("link.csv"))
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(
        std::fs::metadata(dir.path().join("hard.csv"))
            .unwrap()
            .nlink()
            == 2
    );
}
