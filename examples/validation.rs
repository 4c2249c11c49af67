//! Prints the generated figures of `docs/validation.md`, or writes them into it.
//!
//! ```sh
//! cargo run --release --example validation                                   # print
//! cargo run --release --example validation -- --write docs/validation.md     # regenerate
//! cargo run --release --example validation -- --timing --write docs/validation.md
//! cargo run --release --example validation -- --check docs/validation.md     # compare
//! ```
//!
//! `--timing` also measures the speed figures (wall times on this machine, never checked by
//! the tests). `tests/integration/validation_doc.rs` checks the committed document against the same code.

#[path = "../tests/common/flexible_drop.rs"]
mod flexible_drop;
#[path = "../tests/common/measure.rs"]
mod measure;
#[path = "../tests/common/validation_figures.rs"]
mod validation_figures;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

use validation_figures::doc_blocks::{self, Block, Tol};
use validation_figures::{root, Rotordrop};

/// The `rotordrop` binary beside this example's build, built first in the same profile.
fn binary() -> PathBuf {
    let exe = std::env::current_exe().expect("own path");
    let profile_dir = exe
        .parent()
        .and_then(Path::parent)
        .expect("target/<profile>/examples/validation");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut build = Command::new(cargo);
    build
        .args(["build", "--quiet", "--bin", "rotordrop"])
        .current_dir(root());
    if profile_dir.file_name().is_some_and(|n| n == "release") {
        build.arg("--release");
    }
    let status = build.status().expect("cargo runs");
    assert!(status.success(), "building rotordrop failed");
    profile_dir.join("rotordrop")
}

/// The one-minute load average (Linux), or 0 where it cannot be read.
fn load_average() -> f64 {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse().ok())
        .unwrap_or(0.0)
}

/// Median, smallest and largest of `samples` (s), in milliseconds, as a table cell.
fn spread_ms(b: &Block, samples: &[f64]) -> String {
    let ms = |s: f64| b.fixed(s * 1e3, 1, Tol::Exact);
    let (low, high) = samples
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &s| {
            (lo.min(s), hi.max(s))
        });
    format!(
        "median {} ms (from {} to {} ms)",
        ms(median(samples)),
        ms(low),
        ms(high)
    )
}

/// CPU time this thread has run (s), from `/proc/thread-self/schedstat` (Linux): unlike wall
/// time it does not count the time other work holds the cores.
fn thread_cpu_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = stat.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// CPU time of the waited-for child processes so far (s), from `/proc/self/stat` (Linux,
/// user and system time in ticks of 1/100 s).
fn children_cpu_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    // After the command name: state is field 3, cutime field 16 and cstime field 17.
    let ticks = |k: usize| fields.get(k - 3)?.parse::<f64>().ok();
    Some((ticks(16)? + ticks(17)?) / 100.0)
}

/// The middle of `samples`.
fn median(samples: &[f64]) -> f64 {
    let mut sorted = samples.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted[sorted.len() / 2]
}

/// `runs` drops of one problem file in this process: wall and CPU times (s) and the
/// right-hand-side evaluations of one drop.
struct DropTimes {
    wall: Vec<f64>,
    cpu: Vec<f64>,
    rhs_evaluations: u64,
}

fn drop_times(path: &Path, runs: usize) -> DropTimes {
    let problem = rotordrop::problem::ProblemDoc::load(path)
        .and_then(|d| d.resolve())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut rhs_evaluations = 0;
    // simulate runs on the calling thread, so this thread's CPU time is the drop's.
    let (wall, cpu) = (0..runs)
        .map(|_| {
            let (started, cpu0) = (Instant::now(), thread_cpu_s());
            let drop = rotordrop::measure::simulate(&problem, false)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let cpu = thread_cpu_s()
                .zip(cpu0)
                .map_or(f64::NAN, |(c1, c0)| c1 - c0);
            rhs_evaluations = drop.metrics.rhs_evaluations;
            (started.elapsed().as_secs_f64(), cpu)
        })
        .unzip();
    DropTimes {
        wall,
        cpu,
        rhs_evaluations,
    }
}

/// Wall and CPU times of this machine: one drop in this process and in fresh processes, and
/// the study's throughput. Measured figures: the tests never compare them.
fn speed_block(bin: &Rotordrop, exe: &Path) -> Block {
    const RUNS: usize = 51;
    let b = Block::measured("speed");
    let shown = Tol::Exact;
    let paper = root().join("problems/paper.toml");
    let planar = drop_times(&paper, RUNS);
    let two_plane = drop_times(&root().join("problems/two-plane-paper.toml"), RUNS);
    let children0 = children_cpu_s();
    let fresh: Vec<f64> = (0..RUNS)
        .map(|_| {
            let started = Instant::now();
            let out = Command::new(exe)
                .arg("simulate")
                .arg(&paper)
                .output()
                .expect("rotordrop runs");
            assert!(out.status.success());
            started.elapsed().as_secs_f64()
        })
        .collect();
    let fresh_cpu = children_cpu_s()
        .zip(children0)
        .map_or(f64::NAN, |(c1, c0)| (c1 - c0) / RUNS as f64);
    let sweep = root().join("problems/paper-sweep.toml");
    let started = Instant::now();
    let drops = bin.sweep(&sweep).drops();
    let study = started.elapsed().as_secs_f64();
    let started = Instant::now();
    bin.run(&[
        "optimize",
        &paper.display().to_string(),
        "--log",
        &bin.scratch("timed-optimise.jsonl").display().to_string(),
    ]);
    let optimise = started.elapsed().as_secs_f64();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let load = load_average();
    b.line(format!(
        "Measured by `cargo run --release --example validation -- --timing` on a machine with \
         {} cores shared with other work (one-minute load average {} when the timing ended). \
         Wall-clock times include the time other work holds the cores, so they vary from run \
         to run; CPU times (from Linux's `/proc`) count only this work's own time.",
        b.count(threads as u64),
        b.fixed(load, 1, shown),
    ));
    b.line("");
    b.line("| figure | value |");
    b.line("| --- | --- |");
    b.line(format!(
        "| one 0.1 s drop of `problems/paper.toml` (Fig. 5(b)) in one process, on one thread, {} runs | CPU time {}; wall time {} |",
        b.count(RUNS as u64),
        spread_ms(&b, &planar.cpu),
        spread_ms(&b, &planar.wall),
    ));
    b.line(format!(
        "| the same drop on the symmetric two-plane rotor, `problems/two-plane-paper.toml`, in one process, on one thread, {} runs | CPU time {}; wall time {}; CPU time median {} times the planar drop's per simulated second (at most 2.5 wanted); {} right-hand-side evaluations against the planar {} |",
        b.count(RUNS as u64),
        spread_ms(&b, &two_plane.cpu),
        spread_ms(&b, &two_plane.wall),
        b.fixed(median(&two_plane.cpu) / median(&planar.cpu), 2, shown),
        b.count(two_plane.rhs_evaluations),
        b.count(planar.rhs_evaluations),
    ));
    b.line(format!(
        "| `rotordrop simulate problems/paper.toml` in a fresh process (start, problem file, drop, table), {} runs | CPU time {} ms per run (mean); wall time {} |",
        b.count(RUNS as u64),
        b.fixed(fresh_cpu * 1e3, 1, shown),
        spread_ms(&b, &fresh),
    ));
    b.line(format!(
        "| the paper's study, `rotordrop sweep problems/paper-sweep.toml` ({} drops, every core) | wall time {} s, {} drops/s |",
        b.count(drops as u64),
        b.fixed(study, 1, shown),
        b.fixed(drops as f64 / study, 0, shown),
    ));
    b.line(format!(
        "| the default optimisation, `rotordrop optimize problems/paper.toml` | wall time {} s |",
        b.fixed(optimise, 2, shown),
    ));
    b.line("");
    b.line(
        "`cargo bench --bench drop` and `cargo bench --bench sweep` measure the same drop and \
         the sweep's throughput on one and two threads with criterion.",
    );
    b
}

/// What the command line asks for.
struct Options {
    timing: bool,
    write: Option<PathBuf>,
    check: Option<PathBuf>,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        timing: false,
        write: None,
        check: None,
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--timing" => o.timing = true,
            "--write" | "--check" => {
                let path = args
                    .next()
                    .map(PathBuf::from)
                    .ok_or(format!("{arg} needs the document's path"))?;
                if arg == "--write" {
                    o.write = Some(path);
                } else {
                    o.check = Some(path);
                }
            }
            other => {
                return Err(format!(
                    "unknown argument `{other}`: allowed are --timing, --write FILE, --check FILE"
                ))
            }
        }
    }
    if o.write.is_some() && o.check.is_some() {
        return Err("--write and --check exclude each other".into());
    }
    Ok(o)
}

fn read(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// Writes `text` to `path` whole or not at all: beside it first, then renamed over it.
fn write_whole(path: &Path, text: &str) -> Result<(), String> {
    let partial = path.with_extension("md.partial");
    std::fs::write(&partial, text)
        .and_then(|()| std::fs::rename(&partial, path))
        .map_err(|e| format!("{}: {e}", path.display()))
}

fn run(o: &Options) -> Result<bool, String> {
    let exe = binary();
    let bin = Rotordrop::new(&exe);
    let mut blocks = validation_figures::all_blocks(&bin);
    if let Some(path) = &o.check {
        blocks.extend(validation_figures::measured_blocks());
        let errors = doc_blocks::check(&read(path)?, &blocks);
        for e in &errors {
            eprintln!("{}: {e}", path.display());
        }
        return Ok(errors.is_empty());
    }
    if o.timing {
        blocks.push(speed_block(&bin, &exe));
    }
    match &o.write {
        None => {
            for block in &blocks {
                println!("## {}\n\n{}", block.name, block.render());
            }
        }
        Some(path) => {
            let text = doc_blocks::splice(&read(path)?, &blocks)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            write_whole(path, &text)?;
            eprintln!("{}: {} blocks written", path.display(), blocks.len());
        }
    }
    Ok(true)
}

fn main() -> ExitCode {
    let outcome = options().and_then(|o| run(&o));
    match outcome {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::from(2)
        }
    }
}
