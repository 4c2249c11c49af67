//! Reference problems shared by the integration tests: the bundled paper problem with
//! overrides, and states with known answers.
#![allow(dead_code)]

pub mod browser;
pub mod flexible_drop;
pub mod measure;
pub mod validation_figures;

#[allow(unused_imports)]
pub use measure::{paper, problem, problem_path, rel, CONSERVATIVE};

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The paper's own two-speed study on top of `problems/paper.toml` (which designs robustly
/// over a speed range, the drop phase and a tolerance box): both speeds listed, the AMBs cut
/// at the lowest point of the orbit, the designs built exactly, as `problems/paper-sweep.toml`
/// but on paper.toml's 13 x 9 grid.
pub const TWO_SPEEDS: &str = r#"
[design]
[[design.variable]]
key = "buffer.stiffness_n_per_m"
min = 1.0e4
max = 1.0e8
[[design.variable]]
key = "buffer.damping_n_s_per_m"
min = 0.0
max = 10000.0

[scenarios.vary]
"rotor.speed_rpm" = [20000.0, 30000.0]
"amb.drop_phase_deg" = [0.0]
"#;

/// Writes `two-speeds.toml` into `dir`: `problems/paper.toml` (by absolute path) with
/// [`TWO_SPEEDS`] on top. Returns its path.
pub fn two_speed_paper(dir: &Path) -> PathBuf {
    let base = problem_path("paper.toml").display().to_string();
    let path = dir.join("two-speeds.toml");
    // Tests sharing `dir` call this in parallel while others read the file: each writes its
    // own copy and renames it into place, so a reader never sees a half-written base.
    let own = dir.join(format!(
        "two-speeds.toml.{}-{:?}",
        std::process::id(),
        std::thread::current().id()
    ));
    std::fs::write(&own, format!("extends = {base:?}\n{TWO_SPEEDS}")).expect("base written");
    std::fs::rename(&own, &path).expect("base renamed into place");
    path
}

/// Writes `name` into `dir`: a problem that extends the paper's two-speed study
/// ([`two_speed_paper`]) with `body` on top (tables merge key by key, arrays replace).
/// Returns its path.
pub fn extending_paper(dir: &std::path::Path, name: &str, body: &str) -> PathBuf {
    let base = two_speed_paper(dir).display().to_string();
    let path = dir.join(name);
    std::fs::write(&path, format!("extends = {base:?}\n{body}")).expect("temp problem written");
    path
}

/// Writes `name` into `dir`: a problem that extends the bundled, robust
/// `problems/paper.toml` itself with `body` on top.
pub fn extending_robust_paper(dir: &Path, name: &str, body: &str) -> PathBuf {
    let base = problem_path("paper.toml").display().to_string();
    let path = dir.join(name);
    std::fs::write(&path, format!("extends = {base:?}\n{body}")).expect("temp problem written");
    path
}

/// A small `[sweep]` (3 K_f x 2 C_f points, inside the feasible region) on 0.02 s drops: with
/// paper.toml's two speeds, 12 cheap cases.
pub const SMALL_SWEEP: &str = r#"
[simulation]
duration_s = 0.02

[sweep]
[[sweep.axis]]
key = "buffer.stiffness_n_per_m"
min = 3.0e5
max = 3.0e6
points = 3
scale = "log"
[[sweep.axis]]
key = "buffer.damping_n_s_per_m"
min = 1000.0
max = 5000.0
points = 2
"#;

/// Runs the `rotordrop` binary in `cwd`, with backtraces on so that a panic would show.
pub fn rotordrop_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotordrop"))
        .args(args)
        .current_dir(cwd)
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("binary runs")
}

/// Checks that a run failed as bad input does: exit code 2, no panic or backtrace, nothing on
/// stdout, and a message containing every `needle`; returns the message.
pub fn assert_input_failure(out: &Output, context: &str, needles: &[&str]) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{context}: {stderr}");
    assert!(
        !stderr.contains("panicked") && !stderr.contains("backtrace"),
        "{context}: {stderr}"
    );
    assert!(
        out.stdout.is_empty(),
        "{context}: output on failure: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    for needle in needles {
        assert!(
            stderr.contains(needle),
            "{context}: `{needle}` not in: {stderr}"
        );
    }
    stderr
}

/// Writes a sweep results file at `path` with two rows of nothing but an objective; with
/// `bad = Some((column, value))`, the second row's `column` holds `value` instead.
pub fn results_file(path: &Path, bad: Option<(&str, &str)>) {
    let columns = rotordrop::study::SweepRow::columns();
    let row = |bad: Option<(&str, &str)>| {
        columns
            .iter()
            .map(|c| match (c.as_str(), bad) {
                (c, Some((column, value))) if c == column => value,
                ("objective", _) => "1.5",
                ("feasible", _) => "true",
                _ => "",
            })
            .collect::<Vec<_>>()
            .join(",")
    };
    let text = format!(
        "# rotordrop sweep format=1 problem_hash=0123 problem=p.toml\n\
         case_id,buffer.stiffness_n_per_m,scenario,{}\n\
         0-aa,1000,nominal,{}\n1-bb,2000,nominal,{}\n",
        columns.join(","),
        row(None),
        row(bad)
    );
    std::fs::write(path, text).expect("results file written");
}
