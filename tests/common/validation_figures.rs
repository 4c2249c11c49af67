//! The figures of `docs/validation.md`, computed afresh: the paper's `K_f` x `C_f` study and
//! the optimisation by the `rotordrop` binary (its command line and results columns are its
//! contract), the integrator's orders through `rotordrop::integrator`, and the physics checks.
//! `examples/validation.rs` prints or writes them; `tests/integration/validation_doc.rs` checks the
//! committed document against them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::Vector2;
use rotordrop::integrator::{integrate, OdeSystem, StepLimits, Tolerances};
use rotordrop::metrics::WhirlClass;
use rotordrop::model::bearing::Drag;
use rotordrop::model::idx as model_idx;
use rotordrop::model::two_plane::{self, levitated::LevitatedTwoPlane, TwoPlaneModel};
use rotordrop::problem::{BufferKind, Problem, ProblemDoc, TwoPlane};
use rotordrop::simulation::{step_limits, tolerances};

#[path = "doc_blocks.rs"]
pub mod doc_blocks;
#[path = "validation_figures_flexible.rs"]
mod flexible;

use super::{flexible_drop, measure};
use doc_blocks::{Block, Tol};

/// The repository's root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A bundled problem file, resolved.
fn bundled(name: &str) -> Problem {
    bundled_with(name, &[])
}

/// A bundled problem file with the `key=value` assignments `sets`, resolved.
fn bundled_with(name: &str, sets: &[&str]) -> Problem {
    let path = root().join("problems").join(name);
    let mut doc = ProblemDoc::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    for set in sets {
        doc.set_assignment(set)
            .unwrap_or_else(|e| panic!("{}: {set}: {e}", path.display()));
    }
    doc.resolve()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The `rotordrop` binary, run in a scratch directory so that no results file is left behind.
pub struct Rotordrop {
    exe: PathBuf,
    scratch: tempfile::TempDir,
    /// Sweeps run so far: each writes a fresh results file, so none resumes another.
    sweeps: AtomicUsize,
}

impl Rotordrop {
    /// The binary at `exe`.
    pub fn new(exe: &Path) -> Self {
        Rotordrop {
            exe: exe.to_path_buf(),
            scratch: tempfile::tempdir().expect("scratch directory"),
            sweeps: AtomicUsize::new(0),
        }
    }

    /// A file name in the scratch directory.
    pub fn scratch(&self, name: &str) -> PathBuf {
        self.scratch.path().join(name)
    }

    /// Runs `rotordrop args...` with the results directory in scratch; returns stdout.
    pub fn run(&self, args: &[&str]) -> String {
        let results = self.scratch("results");
        let out = Command::new(&self.exe)
            .args(args)
            .arg("--results")
            .arg(&results)
            .current_dir(self.scratch.path())
            .output()
            .unwrap_or_else(|e| panic!("{}: {e}", self.exe.display()));
        assert!(
            out.status.success(),
            "rotordrop {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).expect("UTF-8 output")
    }

    /// Runs `rotordrop sweep` on a problem file and reads the results.
    pub fn sweep(&self, problem: &Path) -> Sweep {
        let name = problem.file_stem().unwrap().to_string_lossy().into_owned();
        let run = self.sweeps.fetch_add(1, Ordering::Relaxed);
        let out = self.scratch(&format!("{name}-{run}.csv"));
        self.run(&[
            "sweep",
            &problem.display().to_string(),
            "--out",
            &out.display().to_string(),
        ]);
        Sweep::read(&out)
    }
}

/// One case of a sweep: a design under one scenario.
#[derive(Debug, Clone)]
pub struct Case {
    /// Column values by name.
    cells: BTreeMap<String, String>,
}

impl Case {
    fn text(&self, column: &str) -> &str {
        self.cells
            .get(column)
            .unwrap_or_else(|| panic!("no results column {column}"))
    }

    fn f64(&self, column: &str) -> f64 {
        self.text(column)
            .parse()
            .unwrap_or_else(|_| panic!("{column} = {}", self.text(column)))
    }

    fn flag(&self, column: &str) -> bool {
        self.text(column) == "true"
    }
}

/// A sweep's results on its `K_f` x `C_f` grid.
pub struct Sweep {
    /// Grid stiffnesses, ascending (N/m).
    pub kfs: Vec<f64>,
    /// Grid dampings, ascending (N s/m).
    pub cfs: Vec<f64>,
    /// Scenario labels, in file order.
    pub scenarios: Vec<String>,
    /// Cases by (K_f index, C_f index), one per scenario in scenario order.
    cases: BTreeMap<(usize, usize), Vec<Case>>,
}

const KF: &str = "buffer.stiffness_n_per_m";
const CF: &str = "buffer.damping_n_s_per_m";

fn sorted_unique(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

impl Sweep {
    fn read(path: &Path) -> Sweep {
        let mut reader = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .from_path(path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let header = reader.headers().expect("header").clone();
        let rows: Vec<Case> = reader
            .records()
            .map(|r| Case {
                cells: header
                    .iter()
                    .zip(r.expect("results row").iter())
                    .map(|(h, v)| (h.to_string(), v.to_string()))
                    .collect(),
            })
            .collect();
        let kfs = sorted_unique(rows.iter().map(|c| c.f64(KF)).collect());
        let cfs = sorted_unique(rows.iter().map(|c| c.f64(CF)).collect());
        let mut scenarios: Vec<String> = Vec::new();
        for c in &rows {
            if !scenarios.iter().any(|s| s == c.text("scenario")) {
                scenarios.push(c.text("scenario").to_string());
            }
        }
        scenarios.sort_by(|a, b| speed_of(a).total_cmp(&speed_of(b)));
        let at = |v: &[f64], x: f64| v.iter().position(|&y| y == x).unwrap();
        let mut cases: BTreeMap<(usize, usize), Vec<Case>> = BTreeMap::new();
        for c in rows {
            cases
                .entry((at(&kfs, c.f64(KF)), at(&cfs, c.f64(CF))))
                .or_default()
                .push(c);
        }
        for v in cases.values_mut() {
            v.sort_by(|a, b| speed_of(a.text("scenario")).total_cmp(&speed_of(b.text("scenario"))));
            assert_eq!(v.len(), scenarios.len(), "a design without every scenario");
        }
        assert_eq!(cases.len(), kfs.len() * cfs.len(), "an incomplete grid");
        Sweep {
            kfs,
            cfs,
            scenarios,
            cases,
        }
    }

    fn design(&self, i: usize, j: usize) -> &[Case] {
        &self.cases[&(i, j)]
    }

    fn worst(&self, i: usize, j: usize, column: &str) -> f64 {
        self.design(i, j)
            .iter()
            .map(|c| c.f64(column))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    fn feasible(&self, i: usize, j: usize) -> bool {
        self.design(i, j).iter().all(|c| c.flag("feasible"))
    }

    fn collides(&self, i: usize, j: usize, scenario: usize) -> bool {
        self.design(i, j)[scenario].f64("rotor_sleeve_collisions") > 0.0
    }

    /// Drops in the sweep: designs times scenarios.
    pub fn drops(&self) -> usize {
        self.cases.len() * self.scenarios.len()
    }

    fn designs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.cases.keys().copied()
    }

    /// The best worst-case objective among designs feasible at every scenario; with `robust`,
    /// only designs whose eight grid neighbours (those inside the grid) are feasible too.
    fn best(&self, robust: bool) -> Option<(f64, usize, usize)> {
        let ok = |i: usize, j: usize| {
            let near = |k: usize, n: usize| k.saturating_sub(1)..=(k + 1).min(n - 1);
            if robust {
                near(i, self.kfs.len())
                    .all(|a| near(j, self.cfs.len()).all(|b| self.feasible(a, b)))
            } else {
                self.feasible(i, j)
            }
        };
        self.designs()
            .filter(|&(i, j)| ok(i, j))
            .map(|(i, j)| (self.worst(i, j, "objective"), i, j))
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }
}

/// The speed (rpm) of a scenario label `rotor.speed_rpm=V`.
fn speed_of(label: &str) -> f64 {
    label
        .strip_prefix("rotor.speed_rpm=")
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("scenario {label} is not a speed"))
}

/// The paper's design window (docs/model.md "What the paper reports"): `K_f` 7e5-5e6 N/m, `C_f` 2000-8000 N s/m.
const WINDOW_KF: (f64, f64) = (7e5, 5e6);
const WINDOW_CF: (f64, f64) = (2000.0, 8000.0);
/// The force the paper's Fig. 3 calls low (N).
const LOW_FORCE_N: f64 = 600.0;

/// Values of well-conditioned drops: peaks, margins, objectives.
const STUDY_TOL: Tol = Tol::Rel(1e-3);
/// Peaks of undamped drops, which are chaotic (docs/model.md "Metrics and whirl classes"): only their size is a claim.
const CHAOTIC_TOL: Tol = Tol::Rel(0.5);
/// Constraint margins, fractions near zero at the edge of feasibility.
const MARGIN_TOL: Tol = Tol::Abs(5e-3);
/// The optimum's location: it lies in a flat valley along the collision edge, so a change of
/// the drops far below the objective's tolerance moves it along the edge.
const OPTIMUM_TOL: Tol = Tol::Rel(0.25);

/// The blocks of the paper's study (Figs. 3 and 4) and of the optimisation.
pub fn study_blocks(bin: &Rotordrop) -> Vec<Block> {
    let study = bin.sweep(&root().join("problems/paper-sweep.toml"));
    let paper = bundled("paper.toml");
    vec![
        grid_block(&study),
        low_force_block(&study, &paper),
        damping_block(&study, &paper),
        collision_block(&study, &paper),
        optimisation_block(bin, &study),
    ]
}

fn grid_block(s: &Sweep) -> Block {
    let b = Block::generated("study-grid");
    let speeds: Vec<String> = s
        .scenarios
        .iter()
        .map(|l| b.fixed(speed_of(l), 0, Tol::Exact))
        .collect();
    let line = format!(
        "`rotordrop sweep problems/paper-sweep.toml`: a {} x {} grid, `K_f` {}-{} N/m (log), \
         `C_f` {}-{} N s/m, at {} rpm: {} drops.",
        b.count(s.kfs.len() as u64),
        b.count(s.cfs.len() as u64),
        b.sci(s.kfs[0], 0, Tol::Exact),
        b.sci(*s.kfs.last().unwrap(), 0, Tol::Exact),
        b.fixed(s.cfs[0], 0, Tol::Exact),
        b.fixed(*s.cfs.last().unwrap(), 0, Tol::Exact),
        speeds.join(" and "),
        b.count(s.drops() as u64),
    );
    b.line(line);
    b
}

/// For a lower bound on `C_f`, the widest run of grid `K_f` over which every design with
/// at least that damping stays below the low force at every scenario.
fn low_force_run(s: &Sweep, j0: usize) -> Option<(usize, usize)> {
    let low =
        |i: usize| (j0..s.cfs.len()).all(|j| s.worst(i, j, "peak_contact_force_n") < LOW_FORCE_N);
    let mut best: Option<(usize, usize)> = None;
    let mut start = None;
    for i in 0..=s.kfs.len() {
        match (i < s.kfs.len() && low(i), start) {
            (true, None) => start = Some(i),
            (false, Some(a)) => {
                if best.is_none_or(|(p, q)| i - a > q - p + 1) {
                    best = Some((a, i - 1));
                }
                start = None;
            }
            _ => {}
        }
    }
    best
}

fn in_window(s: &Sweep, i: usize, j: usize) -> bool {
    window_side(s.kfs[i], WINDOW_KF) == "inside" && window_side(s.cfs[j], WINDOW_CF) == "inside"
}

/// Where `v` lies against the range `(lo, hi)`, in words.
fn window_side(v: f64, (lo, hi): (f64, f64)) -> &'static str {
    if v < lo {
        "below"
    } else if v > hi {
        "above"
    } else {
        "inside"
    }
}

fn low_force_block(s: &Sweep, paper: &Problem) -> Block {
    let b = Block::generated("study-low-force");
    b.line(format!(
        "Peak CB contact force below {} N at every speed (the worst of the speeds at each \
         design), for every grid `C_f` from a lower bound up to {} N s/m: the widest run of \
         grid `K_f` where it holds.",
        b.fixed(LOW_FORCE_N, 0, Tol::Exact),
        b.fixed(*s.cfs.last().unwrap(), 0, Tol::Exact)
    ));
    b.line("");
    b.line("| `C_f` at least (N s/m) | `K_f` from (N/m) | `K_f` to (N/m) | designs |");
    b.line("| --- | --- | --- | --- |");
    for j0 in 1..s.cfs.len() {
        if s.cfs[j0] > WINDOW_CF.0 + 1000.0 {
            break;
        }
        let row = match low_force_run(s, j0) {
            Some((a, z)) => format!(
                "| {} | {} | {} | {} |",
                b.fixed(s.cfs[j0], 0, Tol::Exact),
                b.sci(s.kfs[a], 2, Tol::Exact),
                b.sci(s.kfs[z], 2, Tol::Exact),
                b.count(((z - a + 1) * (s.cfs.len() - j0)) as u64)
            ),
            None => format!(
                "| {} | none | none | 0 |",
                b.fixed(s.cfs[j0], 0, Tol::Exact)
            ),
        };
        b.line(row);
    }
    b.line("");
    let window: Vec<(usize, usize)> = s.designs().filter(|&(i, j)| in_window(s, i, j)).collect();
    let feasible = window.iter().filter(|&&(i, j)| s.feasible(i, j)).count();
    let colliding = window
        .iter()
        .filter(|&&(i, j)| (0..s.scenarios.len()).any(|k| s.collides(i, j, k)))
        .count();
    let range = |column: &str| {
        let v: Vec<f64> = window.iter().map(|&(i, j)| s.worst(i, j, column)).collect();
        (
            v.iter().copied().fold(f64::INFINITY, f64::min),
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    };
    let (lo, hi) = range("peak_contact_force_n");
    let (lo_b, hi_b) = range("peak_load_per_bearing_n");
    let c0 = paper.catcher_bearing.static_load_rating_n;
    b.line(format!(
        "The paper's window (`K_f` {}-{} N/m, `C_f` {}-{} N s/m) holds {} grid designs; {} of \
         them meet every requirement of `problems/paper-sweep.toml` at both speeds and {} of \
         them have the rotor touch the sleeve. Their worst-case peaks are {}-{} N, {}-{} N per bearing \
         against `C_0` = {} N.",
        b.sci(WINDOW_KF.0, 0, Tol::Exact),
        b.sci(WINDOW_KF.1, 0, Tol::Exact),
        b.fixed(WINDOW_CF.0, 0, Tol::Exact),
        b.fixed(WINDOW_CF.1, 0, Tol::Exact),
        b.count(window.len() as u64),
        b.count(feasible as u64),
        b.count(colliding as u64),
        b.fixed(lo, 0, STUDY_TOL),
        b.fixed(hi, 0, STUDY_TOL),
        b.fixed(lo_b, 0, STUDY_TOL),
        b.fixed(hi_b, 0, STUDY_TOL),
        b.fixed(c0, 0, Tol::Exact),
    ));
    b.line("");
    let low = window
        .iter()
        .filter(|&&(i, j)| s.worst(i, j, "peak_contact_force_n") < LOW_FORCE_N)
        .count();
    b.line(format!(
        "{} of the window's designs lie in the low-force region. The paper's first conclusion \
         (small forces and no collision in the window, at both speeds) {}.",
        b.count(low as u64),
        if low == window.len() && colliding == 0 {
            "holds"
        } else {
            "does not hold on this grid"
        }
    ));
    b.line("");
    b.line(format!(
        "*Checked: forces within {} %, counts and grid values exact.*",
        b.fixed(0.1, 1, Tol::Exact)
    ));
    b
}

fn damping_block(s: &Sweep, paper: &Problem) -> Block {
    let b = Block::generated("study-damping");
    let m_s = paper.sleeve.mass_kg;
    for (k, label) in s.scenarios.iter().enumerate() {
        let rpm = speed_of(label);
        let omega = rpm * std::f64::consts::PI / 30.0;
        let (peak_i, peak) = (0..s.kfs.len())
            .map(|i| (i, s.design(i, 0)[k].f64("peak_contact_force_n")))
            .max_by(|a, c| a.1.total_cmp(&c.1))
            .unwrap();
        let low = (0..s.kfs.len())
            .map(|i| s.design(i, 0)[k].f64("peak_contact_force_n"))
            .fold(f64::INFINITY, f64::min);
        b.line(format!(
            "- At {} rpm with `C_f` = {}: peaks from {} kN to {} kN (at `K_f` {} N/m); the \
             levitated sleeve mode is resonant at `K_f` = `m_s omega^2` = {} N/m.",
            b.fixed(rpm, 0, Tol::Exact),
            b.fixed(s.cfs[0], 0, Tol::Exact),
            b.fixed(low / 1e3, 1, CHAOTIC_TOL),
            b.fixed(peak / 1e3, 1, CHAOTIC_TOL),
            b.sci(s.kfs[peak_i], 2, Tol::Exact),
            b.sci(m_s * omega * omega, 2, Tol::Exact),
        ));
    }
    let overloaded = s
        .designs()
        .flat_map(|(i, j)| s.design(i, j).iter())
        .filter(|c| c.flag("cb_overloaded"))
        .count();
    let undamped = s
        .designs()
        .filter(|&(_, j)| j == 0)
        .flat_map(|(i, j)| s.design(i, j).iter())
        .filter(|c| c.flag("cb_overloaded"))
        .count();
    b.line(format!(
        "- {} of the {} drops overload the CB (peak load per bearing above `C_0`), {} of them \
         among the {} undamped ones.",
        b.count(overloaded as u64),
        b.count(s.drops() as u64),
        b.count(undamped as u64),
        b.count((s.kfs.len() * s.scenarios.len()) as u64),
    ));
    b.line(format!(
        "\n*Checked: undamped peaks within {} % (chaotic), counts and grid values exact.*",
        b.fixed(50.0, 0, Tol::Exact)
    ));
    b
}

fn collision_block(s: &Sweep, paper: &Problem) -> Block {
    let b = Block::generated("study-collisions");
    let every =
        |i: usize| (0..s.cfs.len()).all(|j| (0..s.scenarios.len()).all(|k| s.collides(i, j, k)));
    let below = (0..s.kfs.len()).take_while(|&i| every(i)).last();
    let border =
        paper.rotor.mass_kg * paper.model.gravity_m_per_s2 / paper.buffer.rotor_clearance_m;
    let side = |k: f64| if k < border { "below" } else { "above" };
    if let Some(i) = below.filter(|&i| i + 1 < s.kfs.len()) {
        b.line(format!(
            "- Every design with `K_f` up to {} N/m ({} the static border `m_r g / s` = {} N/m, \
             below which the rotor's weight alone pushes it onto the sleeve) collides at every \
             `C_f` and speed; at the next grid stiffness, {} N/m ({} the border), some do not.",
            b.sci(s.kfs[i], 2, Tol::Exact),
            side(s.kfs[i]),
            b.sci(border, 2, Tol::Exact),
            b.sci(s.kfs[i + 1], 2, Tol::Exact),
            side(s.kfs[i + 1]),
        ));
    }
    for (k, label) in s.scenarios.iter().enumerate() {
        let stiff: Vec<(usize, usize)> = s
            .designs()
            .filter(|&(i, j)| s.kfs[i] > WINDOW_KF.1 && j > 0 && s.collides(i, j, k))
            .collect();
        let rpm = b.fixed(speed_of(label), 0, Tol::Exact);
        if stiff.is_empty() {
            b.line(format!(
                "- At {rpm} rpm no damped design stiffer than the paper's window collides."
            ));
            continue;
        }
        let kf = |f: fn(f64, f64) -> f64| stiff.iter().map(|&(i, _)| s.kfs[i]).reduce(f).unwrap();
        let cf = |f: fn(f64, f64) -> f64| stiff.iter().map(|&(_, j)| s.cfs[j]).reduce(f).unwrap();
        let backward = stiff
            .iter()
            .filter(|&&(i, j)| s.design(i, j)[k].text("whirl_class") == "backward_whirl")
            .count();
        b.line(format!(
            "- At {rpm} rpm {} damped designs stiffer than the paper's window collide ({} of \
             them in backward whirl), with `K_f` {}-{} N/m and `C_f` {}-{} N s/m.",
            b.count(stiff.len() as u64),
            b.count(backward as u64),
            b.sci(kf(f64::min), 2, Tol::Exact),
            b.sci(kf(f64::max), 2, Tol::Exact),
            b.fixed(cf(f64::min), 0, Tol::Exact),
            b.fixed(cf(f64::max), 0, Tol::Exact),
        ));
    }
    b.line("");
    b.line("*Checked: counts and grid values exact.*");
    b
}

fn optimisation_block(bin: &Rotordrop, study: &Sweep) -> Block {
    let b = Block::generated("optimisation");
    // The paper's own study: its two speeds, designs built exactly. The robust study of
    // problems/paper.toml has its own page, docs/robustness.md.
    let problem = root().join("problems/paper-sweep.toml");
    let grid = study;
    let log = bin.scratch("optimise.jsonl");
    let out = bin.run(&[
        "optimize",
        &problem.display().to_string(),
        "--json",
        "--log",
        &log.display().to_string(),
    ]);
    let opt: serde_json::Value = serde_json::from_str(&out).expect("optimize --json");
    let num = |v: &serde_json::Value| v.as_f64().expect("a number");
    let worst_peak = opt["per_scenario"]
        .as_array()
        .expect("per_scenario")
        .iter()
        .map(|s| num(&s["metrics"]["peak_contact_force_n"]))
        .fold(f64::NEG_INFINITY, f64::max);
    let (kf, cf) = (num(&opt["best"][KF]), num(&opt["best"][CF]));
    b.line("| | objective (peak load per bearing / `C_0`) | `K_f` (N/m) | `C_f` (N s/m) |");
    b.line("| --- | --- | --- | --- |");
    let (obj, i, j) = grid.best(false).expect("a feasible grid design");
    b.line(format!(
        "| best feasible point of the {} x {} grid ({} drops) | {} | {} | {} |",
        b.count(grid.kfs.len() as u64),
        b.count(grid.cfs.len() as u64),
        b.count(grid.drops() as u64),
        b.fixed(obj, 5, STUDY_TOL),
        b.sci(grid.kfs[i], 2, Tol::Exact),
        b.fixed(grid.cfs[j], 0, Tol::Exact),
    ));
    b.line(format!(
        "| global-local optimiser, {} evaluations ({} drops) | **{}** ({} N worst case) | **{}** | **{}** |",
        b.count(opt["evaluations"].as_u64().expect("evaluations")),
        b.count(opt["simulations"].as_u64().expect("simulations")),
        b.fixed(num(&opt["objective"]), 5, STUDY_TOL),
        b.fixed(worst_peak, 0, STUDY_TOL),
        b.sci(kf, 2, OPTIMUM_TOL),
        b.fixed(cf, 0, OPTIMUM_TOL),
    ));
    b.line("");
    let binding = opt["constraints"]
        .as_object()
        .expect("constraints")
        .iter()
        .map(|(k, v)| (k.clone(), num(v)))
        .min_by(|a, c| a.1.total_cmp(&c.1))
        .expect("a constraint");
    let window_best = grid
        .designs()
        .filter(|&(i, j)| in_window(grid, i, j) && grid.feasible(i, j))
        .map(|(i, j)| grid.worst(i, j, "peak_contact_force_n"))
        .fold(f64::INFINITY, f64::min);
    b.line(format!(
        "The optimum's tightest constraint is `{}`, with margin {} against the {} required; \
         the best feasible grid design inside the paper's window peaks at {} N against the \
         optimum's {} N.",
        binding.0,
        b.fixed(binding.1, 3, MARGIN_TOL),
        b.fixed(paper_required_margin(), 1, Tol::Exact),
        b.fixed(window_best, 0, STUDY_TOL),
        b.fixed(worst_peak, 0, STUDY_TOL),
    ));
    b.line("");
    b.line(format!(
        "The optimum's `K_f` is {} the paper's window and its `C_f` {} it.",
        window_side(kf, WINDOW_KF),
        window_side(cf, WINDOW_CF)
    ));
    b.line("");
    sensitivity(bin, &b, kf, cf);
    b.line("");
    let (_, i, j) = grid.best(true).expect("a robust grid design");
    b.line(format!(
        "The best grid design whose eight grid neighbours also meet every requirement: `K_f` {} \
         N/m, `C_f` {} N s/m ({} the paper's window).",
        b.sci(grid.kfs[i], 2, Tol::Exact),
        b.fixed(grid.cfs[j], 0, Tol::Exact),
        if in_window(grid, i, j) {
            "inside"
        } else {
            "outside"
        }
    ));
    b.line("");
    b.line(format!(
        "*Checked: objectives and forces within {} %, margins within {}, the optimum's `K_f` and \
         `C_f` within {} % (it lies in a flat valley along the collision edge), counts and grid \
         values exact.*",
        b.fixed(0.1, 1, Tol::Exact),
        b.fixed(0.005, 3, Tol::Exact),
        b.fixed(25.0, 0, Tol::Exact),
    ));
    b
}

/// `required_margin` of the bundled problem's objective.
fn paper_required_margin() -> f64 {
    let doc = ProblemDoc::load(&root().join("problems/paper.toml")).expect("paper.toml");
    doc.table()["objective"]["required_margin"]
        .as_float()
        .expect("objective.required_margin")
}

/// The optimum moved by -20 % and +20 % in `K_f` and in `C_f`, as a two-by-two-point sweep of
/// `problems/paper-sweep.toml`: a line per move with its tightest margin.
fn sensitivity(bin: &Rotordrop, b: &Block, kf: f64, cf: f64) {
    let file = bin.scratch("sensitivity.toml");
    let base = root()
        .join("problems/paper-sweep.toml")
        .display()
        .to_string();
    let axis = |key: &str, v: f64| {
        format!(
            "[[sweep.axis]]\nkey = \"{key}\"\nmin = {}\nmax = {}\npoints = 3\n",
            0.8 * v,
            1.2 * v
        )
    };
    std::fs::write(
        &file,
        format!(
            "extends = {base:?}\n[sweep]\n{}{}",
            axis(KF, kf),
            axis(CF, cf)
        ),
    )
    .expect("sensitivity problem written");
    let s = bin.sweep(&file);
    b.line("| design | tightest margin at the worst speed | meets every requirement |");
    b.line("| --- | --- | --- |");
    let margin = |i: usize, j: usize| {
        s.design(i, j)
            .iter()
            .flat_map(|c| {
                c.cells
                    .iter()
                    .filter(|(k, v)| {
                        k.starts_with("margin_")
                            && *k != "margin_cb_overload"
                            && *k != "margin_contact_stress"
                            && *k != "margin_temperature_rise"
                            && *k != "margin_internal_clearance"
                            && *k != "margin_race_clearance"
                            // Empty where the constraint does not apply (a rigid rotor's discs).
                            && !v.is_empty()
                    })
                    .map(|(_, v)| v.parse::<f64>().expect("margin"))
            })
            .fold(f64::INFINITY, f64::min)
    };
    for (label, i, j) in [
        ("the optimum", 1, 1),
        ("`K_f` -20 %", 0, 1),
        ("`K_f` +20 %", 2, 1),
        ("`C_f` -20 %", 1, 0),
        ("`C_f` +20 %", 1, 2),
    ] {
        b.line(format!(
            "| {label} | {} | {} |",
            b.fixed(margin(i, j), 3, MARGIN_TOL),
            if s.feasible(i, j) { "yes" } else { "no" }
        ));
    }
}

/// `y'' = -y` from `(1, 0)`: exact solution `(cos t, -sin t)`.
struct Oscillator;

impl OdeSystem<2> for Oscillator {
    fn rhs(&self, _t: f64, y: &nalgebra::SVector<f64, 2>) -> nalgebra::SVector<f64, 2> {
        Vector2::new(y[1], -y[0])
    }
}

/// Largest error against the exact solution at the step ends and at the middle of every step,
/// integrating to `t_end` with `limits` and `rtol` (absolute tolerance `rtol` too).
fn oscillator_errors(limits: StepLimits, rtol: f64, t_end: f64) -> (f64, f64) {
    let tolerances = Tolerances {
        rtol,
        atol: Vector2::repeat(rtol),
    };
    let exact = |t: f64| Vector2::new(t.cos(), -t.sin());
    let (mut ends, mut middles) = (0.0f64, 0.0f64);
    integrate(
        &Oscillator,
        0.0,
        Vector2::new(1.0, 0.0),
        t_end,
        limits,
        &tolerances,
        |step| {
            ends = ends.max((step.y1 - exact(step.t1)).norm());
            let mid = 0.5 * (step.t0 + step.t1);
            middles = middles.max((step.interpolate(mid) - exact(mid)).norm());
            Ok(())
        },
    )
    .expect("the oscillator integrates");
    (ends, middles)
}

/// Steps of exactly `h`: the error test passes whatever the step, which the step limits hold.
fn fixed(h: f64) -> (f64, f64) {
    let limits = StepLimits {
        initial: h,
        max: h,
        min: 1e-3 * h,
        max_steps: 10_000_000,
    };
    oscillator_errors(limits, 1e10, 10.0)
}

/// The blocks of figures measured on a noisy machine or by other programs (speed, the accuracy
/// over the grid, the mutation check): located so that their numbers are not read as prose,
/// never compared or regenerated.
pub fn measured_blocks() -> Vec<Block> {
    vec![
        Block::measured("speed"),
        Block::measured("accuracy"),
        Block::measured("mutation"),
    ]
}

/// Every checked block of the document.
pub fn all_blocks(bin: &Rotordrop) -> Vec<Block> {
    let ((physics, (borders, paper)), (((integrator, two_plane), flexible), study)) = rayon::join(
        || rayon::join(physics_block, || rayon::join(borders_block, paper_block)),
        || {
            (
                (
                    (integrator_block(), two_plane_block()),
                    flexible::flexible_block(),
                ),
                study_blocks(bin),
            )
        },
    );
    let mut blocks = vec![physics, borders, integrator, two_plane, flexible, paper];
    blocks.extend(study);
    blocks
}

/// The integrator's orders on the harmonic oscillator, re-measured through the public API.
pub fn integrator_block() -> Block {
    let b = Block::generated("integrator");
    let order = |e: (f64, f64), f: (f64, f64)| ((e.0 / f.0).log2(), (e.1 / f.1).log2());
    let (h0, h1) = (0.1, 0.05);
    let (coarse, fine) = (fixed(h0), fixed(h1));
    let (end_order, mid_order) = order(coarse, fine);
    let tols = [1e-6, 1e-9, 1e-12];
    let adaptive: Vec<f64> = tols
        .iter()
        .map(|&tol| {
            let limits = StepLimits {
                initial: 1e-3,
                max: 1.0,
                min: 1e-12,
                max_steps: 10_000_000,
            };
            oscillator_errors(limits, tol, 10.0).0
        })
        .collect();
    let slope = (adaptive[2] / adaptive[0]).log10() / (tols[2] / tols[0]).log10();
    let tol = Tol::Rel(1e-2);
    b.line("| check | known independently | measured |");
    b.line("| --- | --- | --- |");
    b.line(format!(
        "| order with the step fixed | `y'' = -y` over {} s, exact solution; steps {} and {} s | \
         observed order {} at the step ends (Dormand-Prince 5(4) is fifth order) |",
        b.fixed(10.0, 0, Tol::Exact),
        b.fixed(h0, 2, Tol::Exact),
        b.fixed(h1, 2, Tol::Exact),
        b.fixed(end_order, 2, tol),
    ));
    b.line(format!(
        "| dense output | same steps, error at the middle of every step | {} and {} at steps {} \
         and {} s: observed order {} (the continuous extension is fourth order, so its error \
         per step falls at least as the fifth power of the step) |",
        b.sci(coarse.1, 1, tol),
        b.sci(fine.1, 1, tol),
        b.fixed(h0, 2, Tol::Exact),
        b.fixed(h1, 2, Tol::Exact),
        b.fixed(mid_order, 2, tol),
    ));
    let cells: Vec<String> = tols
        .iter()
        .zip(&adaptive)
        .map(|(&t, &e)| format!("{} at {}", b.sci(e, 1, tol), b.sci(t, 0, Tol::Exact)))
        .collect();
    b.line(format!(
        "| adaptive error against tolerance | same problem, adaptive steps, `rtol` = `atol` | \
         global error {}: slope {} in log-log |",
        cells.join(", "),
        b.fixed(slope, 2, tol),
    ));
    let (stopped, last) = collapse();
    b.line(format!(
        "| step collapse | `y' = y^2` from `y(0) = 1` blows up at t = 1 | the integration stops \
         with an error: {}; its last accepted step ends at t = {} |",
        if stopped { "yes" } else { "no" },
        b.fixed(last, 6, Tol::Rel(1e-5)),
    ));
    b
}

/// `y' = y^2`: `y = 1 / (1 - t)`, infinite at t = 1.
struct BlowUp;

impl OdeSystem<1> for BlowUp {
    fn rhs(&self, _t: f64, y: &nalgebra::SVector<f64, 1>) -> nalgebra::SVector<f64, 1> {
        y.component_mul(y)
    }
}

/// Integrates `y' = y^2` towards t = 2: whether it stopped with an error, and the end of its
/// last accepted step.
fn collapse() -> (bool, f64) {
    let tolerances = Tolerances {
        rtol: 1e-8,
        atol: nalgebra::SVector::<f64, 1>::repeat(1e-8),
    };
    let limits = StepLimits {
        initial: 1e-3,
        max: 0.1,
        min: 1e-12,
        max_steps: 10_000_000,
    };
    let mut last = 0.0;
    let outcome = integrate(
        &BlowUp,
        0.0,
        nalgebra::SVector::<f64, 1>::repeat(1.0),
        2.0,
        limits,
        &tolerances,
        |step| {
            last = step.t1;
            Ok(())
        },
    );
    (outcome.is_err(), last)
}

/// Physical values of the checks: forces, times, deflections, stiffnesses.
const VALUE_TOL: Tol = Tol::Rel(1e-3);
/// Measured errors and mismatches: numerical noise, meaningful as a size only.
const ERROR_TOL: Tol = Tol::Rel(1.0);

/// The closing line of a block checked to [`VALUE_TOL`] and [`ERROR_TOL`].
fn value_and_error_tolerances(b: &Block) {
    b.line("");
    b.line(format!(
        "*Checked: physical values within {} %, errors and mismatches within a factor of {}, \
         counts and classes exact.*",
        b.fixed(0.1, 1, Tol::Exact),
        b.count(2u32),
    ));
}

/// The largest of `values`.
fn largest(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(0.0, f64::max)
}

/// The physics checks against closed forms, conservation and symmetry (`measure`).
pub fn physics_block() -> Block {
    let b = Block::generated("physics");
    let ((lev, (rest, defl)), ((loose, tight), (spin, (variants, mirror)))) = rayon::join(
        || {
            rayon::join(measure::levitated_vs_integrated, || {
                rayon::join(measure::rest_in_bearing, measure::race_deflection)
            })
        },
        || {
            rayon::join(
                || {
                    rayon::join(
                        || measure::energy_drift(1e-6, 1e-11),
                        || measure::energy_drift(1e-9, 1e-14),
                    )
                },
                || {
                    rayon::join(measure::spin_up, || {
                        rayon::join(measure::friction_variants, mirrors)
                    })
                },
            )
        },
    );
    let um = |m: f64| b.fixed(m * 1e6, 4, VALUE_TOL);
    let worst_rest =
        |f: fn(&measure::RestCheck) -> f64| b.sci(largest(rest.iter().map(f)), 1, ERROR_TOL);
    b.line("| check | measured by | known independently | measured |");
    b.line("| --- | --- | --- | --- |");
    b.line(format!(
        "| levitated steady state | `levitated_vs_integrated` | eq. 1 integrated for 0.2 s from \
         rest (rtol 1e-10) | closed form and integration agree to {} m on a {} um orbit |",
        b.sci(lev.max_error_m, 1, ERROR_TOL),
        b.fixed(lev.orbit_radius_m * 1e6, 2, VALUE_TOL),
    ));
    b.line(format!(
        "| rest in the bearing, both CB forms | `rest_in_bearing` | `K_c delta^(10/9) = (m_r + \
         m_s) g` = {} N; ball load = weight, straight down | after 0.4 s of settling: \
         penetration within {}, `F_n` within {}, ball force within {} of the weight, sideways \
         {} of it; speed left {} m/s |",
        b.fixed(rest[0].weight_n, 2, VALUE_TOL),
        worst_rest(|r| r.penetration_error),
        worst_rest(|r| r.contact_force_error),
        worst_rest(|r| r.ball_force_error),
        small(&b, largest(rest.iter().map(|r| r.ball_force_sideways))),
        worst_rest(|r| r.speed_m_per_s),
    ));
    let deflections: Vec<String> = defl
        .iter()
        .map(|d| {
            format!(
                "{}: settled {} um, ball sum {} um",
                d.form,
                um(d.settled_m),
                um(d.ball_sum_m)
            )
        })
        .collect();
    b.line(format!(
        "| race deflection under the weight | `race_deflection` | ball sums solved by bisection; \
         docs/model.md, Catcher bearing, quotes 2.9 and 4.1 um | {} |",
        deflections.join("; ")
    ));
    b.line(format!(
        "| `K_n` of the 4.762 mm ball | `ball_stiffness` | docs/model.md, Assumed values: 7.26e9 N/m^1.5 | {} \
         N/m^1.5 |",
        b.sci(measure::ball_stiffness(), 4, VALUE_TOL)
    ));
    b.line(format!(
        "| energy conservation | `energy_drift` | no damping, friction, drag or unbalance, Hertz \
         CB: energy is constant; {} impacts in 0.05 s | largest drift {} of the initial kinetic \
         energy at rtol 1e-6, {} at rtol 1e-9: {} times smaller for a 1000 times tighter \
         tolerance |",
        b.count(loose.impacts),
        b.sci(loose.drift, 1, ERROR_TOL),
        b.sci(tight.drift, 1, ERROR_TOL),
        b.fixed(loose.drift / tight.drift, 0, ERROR_TOL),
    ));
    b.line(format!(
        "| race spin-up by sliding | `spin_up` | `J_b theta_b'' = mu_d F_n R_b - T_b` (Palmgren \
         written out afresh) | race speed gain within {} of Simpson's rule on that acceleration \
         over {} pairs of sample intervals; the Palmgren load term is at least {} of the torque |",
        b.sci(spin.max_simpson_error, 1, ERROR_TOL),
        b.count(spin.sliding_intervals as u64),
        b.sci(spin.min_load_term_share, 2, VALUE_TOL),
    ));
    b.line(format!(
        "| rolling after the speeds match | `spin_up` | eq. 16, `F_t = J_r R_b T_b / (J_r R_b^2 + \
         J_b R_s^2)` | rolls from t = {} s at 3000 rpm; {} samples slip afterwards; slip speed \
         at most {} m/s; `F_t` equals eq. 16 to {} |",
        b.fixed(spin.rolls_at_s, 5, VALUE_TOL),
        b.count(spin.slipping_after_rolling as u64),
        b.sci(spin.max_rolling_slip_m_per_s, 1, ERROR_TOL),
        b.sci(spin.max_eq16_error, 1, ERROR_TOL),
    ));
    b.line(format!(
        "| friction variants | `friction_variants` | the same spin-up with full slip and with the \
         `tanh` law: the sleeve rests, so whirl terms vanish and `tanh` tends to Coulomb | \
         rolling from {} s (spin-only), {} s (full slip), {} s (`tanh`, slip below 3 `v_reg`); \
         rolling force against eq. 16: {} (full slip, at the end), {} (full slip, mean over \
         the last 0.1 s), {} (`tanh`) |",
        b.fixed(variants.rolls_spin_only_s, 5, VALUE_TOL),
        b.fixed(variants.rolls_full_slip_s, 5, VALUE_TOL),
        b.fixed(variants.rolls_tanh_s, 5, VALUE_TOL),
        b.sci(variants.full_slip_eq16_error, 1, ERROR_TOL),
        b.sci(variants.full_slip_mean_eq16_error, 1, ERROR_TOL),
        b.sci(variants.tanh_eq16_error, 1, ERROR_TOL),
    ));
    let mirrored: Vec<String> = mirror
        .iter()
        .map(|(variant, m)| {
            format!(
                "{variant}: mismatch {} m on a {} um orbit, peak forces differ by {}, classes \
                 `{}` and `{}`, impacts {} and {}",
                small(&b, m.max_position_mismatch_m),
                b.fixed(m.orbit_radius_m * 1e6, 1, VALUE_TOL),
                small(&b, m.peak_force_difference),
                m.forward.whirl_class.as_str(),
                m.backward.whirl_class.as_str(),
                b.count(m.forward.impacts),
                b.count(m.backward.impacts),
            )
        })
        .collect();
    b.line(format!(
        "| mirror symmetry | `mirror` | reversing the spin maps `Y -> -Y`: the mirrored drop must \
         be the same to the last bit, over 0.03 s at rtol 1e-8 | {} |",
        mirrored.join("; ")
    ));
    value_and_error_tolerances(&b);
    b
}

/// The mirror check for the bundled model and three variants, by name.
fn mirrors() -> Vec<(&'static str, measure::Mirror)> {
    [
        ("bundled", &[][..]),
        ("Hertz CB", &["model.catcher_bearing=\"hertz\""][..]),
        (
            "full slip, `tanh` friction",
            &["model.slip=\"full\"", "model.friction=\"regularised\""][..],
        ),
        ("no buffer", &["model.buffer=\"none\""][..]),
    ]
    .into_iter()
    .map(|(name, extra)| (name, measure::mirror(extra)))
    .collect()
}

/// A measured error or mismatch: `0` when exactly zero, else one significant decimal.
fn small(b: &Block, value: f64) -> String {
    if value == 0.0 {
        b.fixed(0.0, 0, Tol::Exact)
    } else {
        b.sci(value, 1, ERROR_TOL)
    }
}

/// The physics borders of docs/model.md "Levitated phase" and the whirl classes the paper's figures do not reach.
pub fn borders_block() -> Block {
    let b = Block::generated("borders");
    let ((pre, collision), (resonance, (bouncing, forward))) = rayon::join(
        || rayon::join(measure::pre_drop_border, measure::collision_border),
        || {
            rayon::join(measure::buffer_resonance, || {
                rayon::join(
                    measure::bouncing_without_dissipation,
                    measure::forward_whirl_from_heavy_unbalance,
                )
            })
        },
    );
    let margin = |v: f64| b.sci(v, 2, VALUE_TOL);
    b.line("| border or class | measured by | known independently | measured |");
    b.line("| --- | --- | --- | --- |");
    b.line(format!(
        "| pre-drop contact | `pre_drop_border` | `K_f = m_s g / (c - (m_r + m_s) g / K_mb)` = {} \
         N/m from the problem's parameters (docs/model.md, Levitated phase) | balanced rotor, `C_f` 0: margin {} at \
         0.1 % below the border, {} at 0.1 % above; the Fig. 5(a) design lies {} below it, \
         margin {}; with the bundled unbalance, margin {} at 1 % above |",
        b.sci(pre.border_n_per_m, 4, VALUE_TOL),
        margin(pre.balanced_margin_below),
        margin(pre.balanced_margin_above),
        b.sci(pre.fig5a_below_border, 2, VALUE_TOL),
        margin(pre.fig5a_margin),
        margin(pre.unbalanced_margin_above),
    ));
    let rest = |r: &measure::BufferRest| {
        format!(
            "{} collisions, final gap {} um",
            b.count(r.collisions),
            b.fixed(r.final_gap_m * 1e6, 3, VALUE_TOL)
        )
    };
    b.line(format!(
        "| static collision | `collision_border` | `K_f = m_r g / s` = {} N/m (docs/model.md, Levitated phase) | \
         at rest on an overdamped buffer: 2 % below, {}; 2 % above, {}; the bundled drop 10 % \
         below: {} collisions |",
        b.sci(collision.border_n_per_m, 4, VALUE_TOL),
        rest(&collision.below),
        rest(&collision.above),
        b.count(collision.drop_below_collisions),
    ));
    b.line(format!(
        "| buffer resonance | `buffer_resonance` | `K_f = m_s omega^2` = {} N/m at 20000 rpm \
         (docs/model.md, Levitated phase) | undamped, the levitated sleeve orbit peaks at `K_f` = {} N/m; margins \
         {}, {} and {} at 0.5, 1 and 2 times `m_s omega^2`; with `C_f` 2000, {} at the \
         resonance |",
        b.sci(resonance.k_resonance_n_per_m, 4, VALUE_TOL),
        b.sci(resonance.orbit_peak_k_n_per_m, 4, VALUE_TOL),
        margin(resonance.margins[0]),
        margin(resonance.margins[1]),
        margin(resonance.margins[2]),
        margin(resonance.damped_margin),
    ));
    b.line(format!(
        "| `bouncing` | `bouncing_without_dissipation` | nothing takes the energy of the fall \
         away | `{}`: {} impacts, window contact fraction {}, {} revolutions |",
        bouncing.whirl_class.as_str(),
        b.count(bouncing.impacts),
        b.fixed(bouncing.whirl_window_contact_fraction, 3, VALUE_TOL),
        b.fixed(bouncing.whirl_revolutions, 3, ERROR_TOL),
    ));
    b.line(format!(
        "| `forward_whirl` | `forward_whirl_from_heavy_unbalance` | no buffer, no friction, \
         `e_r` 30 um: the unbalance force turns with the spin, whirl ratio 1 | `{}`: whirl \
         ratio {}, {} revolutions, window contact fraction {} |",
        forward.whirl_class.as_str(),
        b.fixed(forward.whirl_ratio, 3, VALUE_TOL),
        b.fixed(forward.whirl_revolutions, 2, VALUE_TOL),
        b.fixed(forward.whirl_window_contact_fraction, 3, VALUE_TOL),
    ));
    b.line("");
    b.line(format!(
        "*Checked: physical values within {} %, counts and classes exact.*",
        b.fixed(0.1, 1, Tol::Exact),
    ));
    b
}

/// Whether a flag holds, in words.
fn yes_no(flag: bool) -> &'static str {
    if flag {
        "yes"
    } else {
        "no"
    }
}

/// The paper's Figs. 5 and 6, and the convergence of the bundled drop with the tolerance.
pub fn paper_block() -> Block {
    let b = Block::generated("paper");
    let (((f5a, early), f5b), (f6, conv)) = rayon::join(
        || {
            rayon::join(
                || rayon::join(measure::fig5a, measure::fig5a_first_40ms),
                measure::fig5b,
            )
        },
        || rayon::join(measure::fig6, measure::peak_force_convergence),
    );
    b.line("| statement | measured by | measured |");
    b.line("| --- | --- | --- |");
    let m = &f5b.metrics;
    b.line(format!(
        "| Fig. 5(b): `K_f` 1e6, `C_f` 2000, 20000 rpm settles after a few bounces and rocks at \
         the bottom, no collision | `fig5b` | `{}`, {} impact(s), {} rotor-sleeve contacts, \
         peak {} N; in the last 20 ms the sleeve's sideways offset is at most {} of its depth \
         in the race (below 1: the bottom quadrant) |",
        m.whirl_class.as_str(),
        b.count(m.impacts),
        b.count(m.rotor_sleeve_collisions),
        b.fixed(m.peak_contact_force_n, 1, VALUE_TOL),
        b.fixed(f5b.max_side_over_depth, 3, VALUE_TOL),
    ));
    b.line(format!(
        "| Fig. 5(a): `K_f` 5e4, `C_f` 0 does not settle: it bounces for some tens of milliseconds, then whirls backward (docs/model.md, What the paper reports) | `fig5a`, `fig5a_first_40ms` | cut at \
         40 ms (window 20-40 ms): `{}`, {} impacts, window contact fraction {}; over 0.1 s: \
         `{}`, {} impacts, {} whirl revolutions in the last 50 ms (whirl ratio {}); pre-drop \
         contact flagged: {} (clearance margin {}: the design sits on the pre-drop border) |",
        early.whirl_class.as_str(),
        b.count(early.impacts),
        b.fixed(early.whirl_window_contact_fraction, 2, CHAOTIC_TOL),
        f5a.whirl_class.as_str(),
        b.count(f5a.impacts),
        b.fixed(f5a.whirl_revolutions, 1, CHAOTIC_TOL),
        b.fixed(f5a.whirl_ratio, 3, CHAOTIC_TOL),
        yes_no(f5a.pre_drop_contact),
        b.sci(f5a.pre_drop_clearance_margin, 1, VALUE_TOL),
    ));
    let m = &f6.metrics;
    b.line(format!(
        "| Fig. 6: without buffer, backward whirl with growing displacement | `fig6` | `{}`, {} \
         revolutions in the last half (whirl ratio {}); largest rotor radius {}, {} and {} um \
         in 0-40, 40-70 and 70-100 ms; peak {} kN, CB overloaded: {} |",
        m.whirl_class.as_str(),
        b.fixed(m.whirl_revolutions, 1, VALUE_TOL),
        b.fixed(m.whirl_ratio, 3, VALUE_TOL),
        b.fixed(f6.radius_peaks_m[0] * 1e6, 1, VALUE_TOL),
        b.fixed(f6.radius_peaks_m[1] * 1e6, 1, VALUE_TOL),
        b.fixed(f6.radius_peaks_m[2] * 1e6, 1, VALUE_TOL),
        b.fixed(m.peak_contact_force_n / 1e3, 1, VALUE_TOL),
        yes_no(m.cb_overloaded),
    ));
    b.line("");
    b.line(format!(
        "Peak-force convergence (`peak_force_convergence`): the bundled drop at `rtol` 1e-9 \
         (positions to 1e-5 of it in m, velocities to 0.1 of it in m/s) peaks at {} N, first \
         impact {} N; the bundled tolerances give a peak {} from it.",
        b.fixed(conv.reference_peak_n, 2, VALUE_TOL),
        b.fixed(conv.reference_first_impact_n, 2, VALUE_TOL),
        b.sci(conv.bundled_peak_error, 1, ERROR_TOL),
    ));
    b.line("");
    b.line("| `rtol` | peak (N) | peak against the reference | first impact against the reference | accepted steps |");
    b.line("| --- | --- | --- | --- | --- |");
    for r in &conv.rows {
        b.line(format!(
            "| {} | {} | {} | {} | {} |",
            b.sci(r.rtol, 0, Tol::Exact),
            b.fixed(r.peak_n, 2, VALUE_TOL),
            b.sci(r.peak_error, 1, ERROR_TOL),
            b.sci(r.first_impact_error, 1, ERROR_TOL),
            b.count(r.steps),
        ));
    }
    b.line("");
    b.line(format!(
        "*Checked: physical values within {} %, errors within a factor of {}, the undamped \
         Fig. 5(a) drop's whirl figures (chaotic) within {} %, counts and classes exact.*",
        b.fixed(0.1, 1, Tol::Exact),
        b.count(2u32),
        b.fixed(50.0, 0, Tol::Exact),
    ));
    b
}

/// The two-plane machine of a resolved problem.
fn machine_of(problem: &Problem) -> TwoPlane {
    problem.two_plane.clone().expect("a two-plane problem")
}

/// `problems/two-plane-paper.toml` against `problems/paper.toml` at one speed, both through
/// `rotordrop::measure::simulate` as `rotordrop simulate` runs them.
struct SymmetricDrop {
    rpm: f64,
    planar_peak_n: f64,
    planar_class: WhirlClass,
    /// Peak contact force and whirl class of bearings A and B.
    bearings: Vec<(f64, WhirlClass)>,
}

fn symmetric_drop(rpm: f64) -> SymmetricDrop {
    let speed = format!("rotor.speed_rpm={rpm}");
    let drop = |name: &str| {
        rotordrop::measure::simulate(&bundled_with(name, &[&speed]), false)
            .unwrap_or_else(|e| panic!("{name} at {rpm} rpm: {e}"))
            .metrics
    };
    let (planar, two) = rayon::join(|| drop("paper.toml"), || drop("two-plane-paper.toml"));
    SymmetricDrop {
        rpm,
        planar_peak_n: planar.peak_contact_force_n,
        planar_class: planar.whirl_class,
        bearings: two
            .bearings
            .iter()
            .map(|b| (b.metrics.peak_contact_force_n, b.metrics.whirl_class))
            .collect(),
    }
}

/// Shares of a total load carried by supports at axial positions `za` and `zb` (m) under
/// loads `(position, force)` (m, N), by the lever rule: moments about the other support.
fn lever_rule(loads: &[(f64, f64)], za: f64, zb: f64) -> [f64; 2] {
    let b: f64 = loads.iter().map(|&(z, f)| f * (z - za) / (zb - za)).sum();
    let total: f64 = loads.iter().map(|&(_, f)| f).sum();
    [total - b, b]
}

/// The overhung machine's static loads: the AMB reactions of its levitated sag, and the
/// catcher-bearing reactions once it has come to rest in them, each against the lever rule.
struct RestLoads {
    /// AMB reactions `K (sag at the AMB)` (N), planes A and B.
    amb_n: [f64; 2],
    /// The lever rule about the AMB positions: rotor at its mass centre, sleeves at their
    /// catcher bearings (N).
    amb_lever_n: [f64; 2],
    /// Sleeve - race contact force at rest (N).
    cb_n: [f64; 2],
    /// The lever rule about the catcher bearings, plus each plane's sleeve weight (N).
    cb_lever_n: [f64; 2],
    /// Largest rotor speed left at the end of the settling (m/s).
    speed_left_m_per_s: f64,
}

/// Settling time of the rest in the catcher bearings (s).
const REST_SETTLING_S: f64 = 1.0;

fn rest_loads() -> RestLoads {
    let problem = bundled("two-plane.toml");
    let machine = machine_of(&problem);
    let g = problem.model.gravity_m_per_s2;
    let from_centre = |position: f64| position - machine.rotor.mass_centre_m;
    let planes = machine.planes();
    let rotor_weight = (0.0, machine.rotor.mass_kg * g);
    let sleeve_weights = planes.map(|p| (from_centre(p.cb_position_m), p.sleeve.mass_kg * g));
    // Levitated: the closed-form steady state's sag, on the straight rigid axis through its
    // sags at the catcher bearings, taken at each AMB and times its stiffness.
    let steady = LevitatedTwoPlane::new(&machine, &problem.model).steady_state();
    let [(sag_a, _), (sag_b, _)] = [0, 1].map(|k| steady.rotor_at(k));
    let [za, zb] = steady.planes;
    let sag_at = |z: f64| sag_a + (sag_b - sag_a) * (z - za) / (zb - za);
    let amb_z = planes.map(|p| from_centre(p.amb.position_m));
    let amb_n = [0, 1].map(|k| planes[k].amb.stiffness_n_per_m * sag_at(amb_z[k]));
    let amb_lever_n = lever_rule(
        &[rotor_weight, sleeve_weights[0], sleeve_weights[1]],
        amb_z[0],
        amb_z[1],
    );
    // At rest: no spin or unbalance, from the bearing centre; the contact damped more so that
    // the bouncing dies within the settling time (statics do not depend on it).
    let mut sets = BALANCED.to_vec();
    sets.extend(["rotor.speed_rpm=0", "contact.damping_alpha_s_per_m=1"]);
    let resting = bundled_with("two-plane.toml", &sets);
    let model = TwoPlaneModel::new(&machine_of(&resting), &resting.model);
    let sim = &problem.simulation;
    let (y, _) = integrate(
        &model,
        0.0,
        two_plane::State::zeros(),
        REST_SETTLING_S,
        step_limits(sim),
        &tolerances(sim, two_plane::state_kind),
        |_| Ok(()),
    )
    .expect("the rest integrates");
    let obs = model.evaluate(&y).1;
    let cb_z = planes.map(|p| from_centre(p.cb_position_m));
    let rotor_share = lever_rule(&[rotor_weight], cb_z[0], cb_z[1]);
    let cb_lever_n = [0, 1].map(|k| rotor_share[k] + planes[k].sleeve.mass_kg * g);
    let speed_left_m_per_s = two_plane::idx::ROTOR
        .iter()
        .map(|&i| Vector2::new(y[i + two_plane::idx::RATE], y[i + two_plane::idx::RATE + 1]).norm())
        .fold(0.0, f64::max);
    RestLoads {
        amb_n,
        amb_lever_n,
        cb_n: obs.map(|o| o.race_force),
        cb_lever_n,
        speed_left_m_per_s,
    }
}

/// The levitated whirl frequencies of a rotor on two undamped springs, found as the real roots
/// of the dynamic stiffness's determinant, against the gyroscopic closed form.
struct Whirl {
    /// AMB stiffness of each plane (N/m).
    k: f64,
    /// Distance of each AMB from the mass centre (m).
    l: f64,
    /// Rotor mass (kg).
    m: f64,
    /// Transverse inertia (kg m^2).
    i_t: f64,
    /// Polar inertia (kg m^2).
    i_p: f64,
    /// Per speed (rpm): the closed-form whirl frequencies (rad/s, the cylindrical pair and the
    /// conical pair) and the roots found, each in ascending order.
    rows: Vec<(f64, [f64; 4], Vec<f64>)>,
}

/// Real roots of `f` on `[lo, hi]`, bracketed on `points` even samples and bisected.
fn real_roots(f: impl Fn(f64) -> f64, lo: f64, hi: f64, points: usize) -> Vec<f64> {
    let at = |i: usize| lo + (hi - lo) * i as f64 / points as f64;
    let mut roots = Vec::new();
    for i in 0..points {
        let (mut a, mut b) = (at(i), at(i + 1));
        if f(a) * f(b) > 0.0 {
            continue;
        }
        for _ in 0..100 {
            let mid = 0.5 * (a + b);
            if f(a) * f(mid) <= 0.0 {
                b = mid;
            } else {
                a = mid;
            }
        }
        roots.push(0.5 * (a + b));
    }
    roots
}

fn conical_whirl() -> Whirl {
    // The paper's 5 kg rotor, its planes 0.2 m either side of the mass centre on 1e6 N/m
    // springs, without buffers, damping or sleeve mass, with a disc-like I_p / I_t of 0.4 so
    // that the spin splits the conical whirl wide.
    let mut problem = bundled("paper.toml");
    problem.model.buffer = BufferKind::None;
    let (k, l, i_t, i_p) = (1.0e6, 0.2, 0.05, 0.02);
    let mut machine = TwoPlane::symmetric(&problem, l, i_t);
    machine.rotor.polar_inertia_kg_m2 = i_p;
    for plane in [&mut machine.a, &mut machine.b] {
        plane.amb.stiffness_n_per_m = k;
        plane.amb.damping_n_s_per_m = 0.0;
        plane.sleeve.mass_kg = 0.0;
    }
    let m = machine.rotor.mass_kg;
    let rows = [-30000.0, 0.0, 10000.0, 20000.0, 30000.0]
        .into_iter()
        .map(|rpm: f64| {
            machine.rotor.speed_rpm = rpm;
            let omega = rpm * std::f64::consts::PI / 30.0;
            let levitated = LevitatedTwoPlane::new(&machine, &problem.model);
            let det = |nu: f64| levitated.dynamic_stiffness(nu, omega).determinant().re;
            // m nu^2 = 2 k, and I_t nu^2 - I_p Omega nu - 2 k l^2 = 0 on the slope.
            let cylindrical = (2.0 * k / m).sqrt();
            let disc = ((i_p * omega).powi(2) + 8.0 * i_t * k * l * l).sqrt();
            let mut expected = [
                -cylindrical,
                cylindrical,
                (i_p * omega - disc) / (2.0 * i_t),
                (i_p * omega + disc) / (2.0 * i_t),
            ];
            expected.sort_by(f64::total_cmp);
            let reach = 1.5 * expected[3].abs().max(expected[0].abs());
            (rpm, expected, real_roots(det, -reach, reach, 4001))
        })
        .collect();
    Whirl {
        k,
        l,
        m,
        i_t,
        i_p,
        rows,
    }
}

/// The overhung machine under the conservative options (Hertz balls; no damping, friction,
/// drag or unbalance), thrown sideways and tilting: energy drift at two tolerances.
struct TwoPlaneEnergy {
    /// Largest drift of the mechanical energy over the initial translational and tilt kinetic
    /// energy, at each tolerance.
    drift: [f64; 2],
    /// Sleeve - race impacts of planes A and B at the tighter tolerance.
    impacts: [u64; 2],
}

const ENERGY_RTOLS: [f64; 2] = [1e-6, 1e-9];

/// The overhung machine's rotor and sleeves moving sideways and tilting at the drop, so that
/// both planes and the conical motion take part.
fn thrown(model: &TwoPlaneModel, spin: f64) -> two_plane::State {
    use two_plane::idx;
    let mut y = two_plane::State::zeros();
    for (k, z) in model.plane_positions().into_iter().enumerate() {
        for i in [idx::ROTOR[k], idx::SLEEVE[k]] {
            y[i + idx::RATE] = 0.02 + 0.1 * z;
            y[i + idx::RATE + 1] = 0.03 - 0.2 * z;
        }
    }
    y[idx::ROTOR_SPIN] = spin;
    y
}

/// Overrides that take the unbalance out of `problems/two-plane.toml`.
const BALANCED: [&str; 2] = ["rotor.eccentricity_m=0", "two_plane.couple_unbalance_rad=0"];

fn two_plane_energy() -> TwoPlaneEnergy {
    // The planar check's conservative options, with the planes' own buffer damping in place
    // of the shared one (which both planes override) and the couple unbalance too.
    let mut sets: Vec<&str> = measure::CONSERVATIVE
        .iter()
        .copied()
        .filter(|set| !set.starts_with("buffer.damping_n_s_per_m"))
        .collect();
    sets.extend(BALANCED);
    sets.extend([
        "two_plane.a.buffer.damping_n_s_per_m=0",
        "two_plane.b.buffer.damping_n_s_per_m=0",
    ]);
    let problem = bundled_with("two-plane.toml", &sets);
    let machine = machine_of(&problem);
    let model = TwoPlaneModel::new(&machine, &problem.model);
    let y0 = thrown(&model, machine.spin_speed_rad_per_s());
    let e0 = model.mechanical_energy(&y0);
    let mut still = y0;
    for i in two_plane::idx::RATE..two_plane::idx::ROTOR_SPIN {
        still[i] = 0.0;
    }
    let kinetic = e0 - model.mechanical_energy(&still);
    let run = |rtol: f64| {
        let mut sim = problem.simulation.clone();
        sim.rtol = rtol;
        sim.atol_position_m = rtol * 1e-5;
        sim.atol_velocity_m_per_s = rtol * 1e-1;
        let mut drift = 0.0f64;
        let mut impacts = [0u64; 2];
        let mut touching = [false; 2];
        integrate(
            &model,
            0.0,
            y0,
            0.05,
            step_limits(&sim),
            &tolerances(&sim, two_plane::state_kind),
            |step| {
                drift = drift.max((model.mechanical_energy(step.y1) - e0).abs());
                let obs = model.evaluate(step.y1).1;
                for k in 0..2 {
                    let now = obs[k].race_force > 0.0;
                    impacts[k] += u64::from(now && !touching[k]);
                    touching[k] = now;
                }
                Ok(())
            },
        )
        .expect("the conservative drop integrates");
        (drift / kinetic, impacts)
    };
    let (loose, (tight, impacts)) = rayon::join(|| run(ENERGY_RTOLS[0]).0, || run(ENERGY_RTOLS[1]));
    TwoPlaneEnergy {
        drift: [loose, tight],
        impacts,
    }
}

/// The bundled overhung drop's energy account.
fn overhung_energy() -> rotordrop::model::energy::Energy {
    rotordrop::measure::simulate(&bundled("two-plane.toml"), false)
        .expect("the overhung drop runs")
        .metrics
        .energy
}

/// The overhung machine without unbalance dropped from its levitated state with its friction
/// and drag: the change of the axial angular momentum against the integrated torques.
struct AxialMomentum {
    change: f64,
    impulse: f64,
}

/// Length of the axial angular momentum check (s).
const MOMENTUM_S: f64 = 0.05;

fn axial_momentum() -> AxialMomentum {
    use two_plane::idx;
    let problem = bundled_with("two-plane.toml", &BALANCED);
    let machine = machine_of(&problem);
    let model = TwoPlaneModel::new(&machine, &problem.model);
    let drags = machine.planes().map(|p| Drag::new(&p.catcher_bearing));
    let lever = machine.planes().map(|p| p.sleeve.race_clearance_m);
    // About the axis: friction acts at the sleeve radius on the rotor and at the bore radius
    // on the race, so the pair turns the whole by F_t (R_b - R_s) = F_t c; drag brakes the
    // race.
    let torque = |y: &two_plane::State| {
        let obs = model.evaluate(y).1;
        (0..2)
            .map(|k| {
                obs[k].friction_force * lever[k]
                    - drags[k].torque(obs[k].race_force, y[idx::RACE_SPIN[k]])
            })
            .sum::<f64>()
    };
    let y0 = LevitatedTwoPlane::new(&machine, &problem.model)
        .steady_state()
        .initial_state(0.0);
    let sim = &problem.simulation;
    let mut impulse = 0.0;
    let mut start = torque(&y0);
    let (y1, _) = integrate(
        &model,
        0.0,
        y0,
        MOMENTUM_S,
        step_limits(sim),
        &tolerances(sim, two_plane::state_kind),
        |step| {
            // Simpson's rule on the step's ends and its midpoint (the dense output).
            let (mid, end) = (
                torque(&step.interpolate(0.5 * (step.t0 + step.t1))),
                torque(step.y1),
            );
            impulse += (step.t1 - step.t0) / 6.0 * (start + 4.0 * mid + end);
            start = end;
            Ok(())
        },
    )
    .expect("the drop integrates");
    AxialMomentum {
        change: model.axial_momentum(&y1) - model.axial_momentum(&y0),
        impulse,
    }
}

/// The overhung drop with the spin reversed: the mirror image `Y -> -Y` of the drop.
struct TwoPlaneMirror {
    /// Largest `|X - X'|`, `|Y + Y'|` of the rotor and sleeve in either plane (m).
    mismatch_m: f64,
    /// Largest rotor radius in either plane (m).
    orbit_m: f64,
    /// Per plane: peak forces (N) and whirl classes of the drop and its mirror.
    bearings: Vec<([f64; 2], [WhirlClass; 2])>,
}

fn two_plane_mirror() -> TwoPlaneMirror {
    // The unbalance phases are measured in the spin sense: the file as written, spun either
    // way, is the drop and its mirror image.
    let drop = |rpm: &str| {
        let problem = bundled_with("two-plane.toml", &[rpm, "simulation.duration_s=0.03"]);
        rotordrop::measure::simulate(&problem, true).expect("the mirror drop runs")
    };
    let (ahead, back) = rayon::join(
        || drop("rotor.speed_rpm=20000"),
        || drop("rotor.speed_rpm=-20000"),
    );
    let mut mismatch_m = 0.0f64;
    for (plane, mirrored) in ahead.traces.iter().zip(&back.traces) {
        for (f, b) in plane.iter().zip(mirrored) {
            for i in [model_idx::ROTOR, model_idx::SLEEVE] {
                mismatch_m = mismatch_m
                    .max((f.y[i] - b.y[i]).abs())
                    .max((f.y[i + 1] + b.y[i + 1]).abs());
            }
        }
    }
    let bearings = ahead
        .metrics
        .bearings
        .iter()
        .zip(&back.metrics.bearings)
        .map(|(f, b)| {
            (
                [
                    f.metrics.peak_contact_force_n,
                    b.metrics.peak_contact_force_n,
                ],
                [f.metrics.whirl_class, b.metrics.whirl_class],
            )
        })
        .collect();
    TwoPlaneMirror {
        mismatch_m,
        orbit_m: ahead.metrics.max_rotor_radius_m,
        bearings,
    }
}

/// The two-plane rotor (docs/model.md, "Two bearing planes") against the planar model, the
/// lever rule, the gyroscopic whirl of a rigid rotor on two springs, energy, axial angular
/// momentum and mirror symmetry.
pub fn two_plane_block() -> Block {
    let b = Block::generated("two_plane");
    let (((slow, fast), rest), ((whirl, energy), (account, (momentum, mirror)))) = rayon::join(
        || {
            rayon::join(
                || rayon::join(|| symmetric_drop(20000.0), || symmetric_drop(30000.0)),
                rest_loads,
            )
        },
        || {
            rayon::join(
                || rayon::join(conical_whirl, two_plane_energy),
                || {
                    rayon::join(overhung_energy, || {
                        rayon::join(axial_momentum, two_plane_mirror)
                    })
                },
            )
        },
    );
    let newtons = |f: f64| b.fixed(f, 2, VALUE_TOL);
    let pair =
        |v: [f64; 2], unit: &str| format!("A {} {unit}, B {} {unit}", newtons(v[0]), newtons(v[1]));
    let off = |found: [f64; 2], expected: [f64; 2]| {
        let e = [0, 1].map(|k| found[k] / expected[k] - 1.0);
        format!("{} and {}", small(&b, e[0]), small(&b, e[1]))
    };
    b.line("| check | known independently | measured |");
    b.line("| --- | --- | --- |");
    let symmetric: Vec<String> = [slow, fast]
        .iter()
        .map(|d| {
            let half = d.planar_peak_n / 2.0;
            let bearings: Vec<String> = d
                .bearings
                .iter()
                .map(|(peak, _)| small(&b, peak / half - 1.0))
                .collect();
            let classes: Vec<String> = d
                .bearings
                .iter()
                .map(|(_, c)| format!("`{}`", c.as_str()))
                .collect();
            format!(
                "{} rpm: planar peak {} N, bearings A and B {} N and {} N, off half the planar \
                 by {}; classes `{}` (planar), {} (A and B)",
                b.fixed(d.rpm, 0, Tol::Exact),
                newtons(d.planar_peak_n),
                newtons(d.bearings[0].0),
                newtons(d.bearings[1].0),
                bearings.join(" and "),
                d.planar_class.as_str(),
                classes.join(" and "),
            )
        })
        .collect();
    b.line(format!(
        "| symmetric rotor against the planar drop | `problems/two-plane-paper.toml` is \
         `problems/paper.toml` with half of every lumped value in each of two planes \
         (docs/model.md): each bearing carries half the planar peak within {} % and has the \
         planar drop's whirl class | `rotordrop::measure::simulate` of both files, 0.1 s: {} |",
        b.fixed(0.5, 1, Tol::Exact),
        symmetric.join("; "),
    ));
    b.line(format!(
        "| levitated loads by the lever rule | `problems/two-plane.toml`: the AMBs carry the \
         rotor's weight at its mass centre and each sleeve's at its catcher bearing, by \
         moments about the other AMB: {} | AMB stiffness times the closed-form levitated sag \
         at each AMB: {}, off by {} |",
        pair(rest.amb_lever_n, "N"),
        pair(rest.amb_n, "N"),
        off(rest.amb_n, rest.amb_lever_n),
    ));
    b.line(format!(
        "| rest in both catcher bearings | the same machine at rest (no spin or unbalance, \
         contact damping `alpha` {} s/m so that it settles in {} s): each bearing carries the \
         rotor's weight by moments about the other bearing, plus its own sleeve: {} | \
         sleeve - race forces after the settling: {}, off by {}; rotor speed left {} m/s |",
        b.fixed(1.0, 0, Tol::Exact),
        b.fixed(REST_SETTLING_S, 0, Tol::Exact),
        pair(rest.cb_lever_n, "N"),
        pair(rest.cb_n, "N"),
        off(rest.cb_n, rest.cb_lever_n),
        b.sci(rest.speed_left_m_per_s, 1, ERROR_TOL),
    ));
    let hz = |nu: f64| b.fixed(nu / std::f64::consts::TAU, 1, VALUE_TOL);
    let mut worst = 0.0f64;
    let speeds: Vec<String> = whirl
        .rows
        .iter()
        .map(|(rpm, expected, found)| {
            assert_eq!(found.len(), expected.len(), "{rpm} rpm: roots {found:?}");
            for (f, e) in found.iter().zip(expected) {
                worst = worst.max((f / e - 1.0).abs());
            }
            // The conical roots are the outer pair at every speed: the cylindrical pair
            // +-sqrt(2 k / m) lies inside them here.
            assert!(expected[1].abs() < expected[0].abs().min(expected[3]));
            format!(
                "{} rpm: {} and {} Hz ({} and {} Hz closed form)",
                b.fixed(*rpm, 0, Tol::Exact),
                hz(found[0]),
                hz(found[3]),
                hz(expected[0]),
                hz(expected[3]),
            )
        })
        .collect();
    b.line(format!(
        "| conical whirl against speed | the paper's {} kg rotor on two undamped springs \
         `k` = {} N/m at `l` = {} m either side of the mass centre, `I_t` {}, `I_p` {} kg m^2, \
         no buffer: cylindrical `m nu^2 = 2 k`, conical `I_t nu^2 - I_p Omega nu - 2 k l^2 = \
         0`, forward rising and backward falling in size with the spin | the real roots of \
         `det` of `LevitatedTwoPlane::dynamic_stiffness`, bracketed on a scan and bisected; the \
         conical pair (negative whirl, positive whirl): {}; all {} roots within {} of the \
         closed form |",
        b.fixed(whirl.m, 0, Tol::Exact),
        b.sci(whirl.k, 0, Tol::Exact),
        b.fixed(whirl.l, 1, Tol::Exact),
        b.fixed(whirl.i_t, 2, Tol::Exact),
        b.fixed(whirl.i_p, 2, Tol::Exact),
        speeds.join("; "),
        b.count((whirl.rows.len() * 4) as u64),
        small(&b, worst),
    ));
    b.line(format!(
        "| energy conservation | `problems/two-plane.toml` under the conservative options \
         (Hertz balls; no damping, friction, drag or unbalance), thrown sideways and tilting: \
         energy is constant (gyroscopic moments do no work); {} and {} impacts at A and B in \
         {} s | largest drift {} of the initial translational and tilt kinetic energy at \
         rtol {}, {} at rtol {} |",
        b.count(energy.impacts[0]),
        b.count(energy.impacts[1]),
        b.fixed(0.05, 2, Tol::Exact),
        b.sci(energy.drift[0], 1, ERROR_TOL),
        b.sci(ENERGY_RTOLS[0], 0, Tol::Exact),
        b.sci(energy.drift[1], 1, ERROR_TOL),
        b.sci(ENERGY_RTOLS[1], 0, Tol::Exact),
    ));
    b.line(format!(
        "| energy account of the overhung drop | `problems/two-plane.toml` as bundled: energy at \
         the drop plus the unbalance's and the ball set's work = energy at the end plus \
         everything dissipated | {} J dissipated of {} J at the drop; `balance_error_j` {} J, \
         {} of the dissipated |",
        b.fixed(account.dissipated_j(), 2, VALUE_TOL),
        b.sci(account.initial_j, 4, VALUE_TOL),
        b.sci(account.balance_error_j, 1, ERROR_TOL),
        b.sci(
            account.balance_error_j / account.dissipated_j(),
            1,
            ERROR_TOL
        ),
    ));
    b.line(format!(
        "| axial angular momentum | the same machine without unbalance, dropped for {} s: \
         `I_p Omega + J_b,A omega_b,A + J_b,B omega_b,B` changes by the integral of each \
         plane's `F_t c - T_b` (friction at the sleeve - race contact, Palmgren drag) | change \
         {} kg m^2/s, torque impulse {} kg m^2/s (Simpson's rule on the dense output): {} of \
         the change apart |",
        b.fixed(MOMENTUM_S, 2, Tol::Exact),
        b.sci(momentum.change, 4, VALUE_TOL),
        b.sci(momentum.impulse, 4, VALUE_TOL),
        small(&b, (momentum.impulse / momentum.change - 1.0).abs()),
    ));
    let planes: Vec<String> = mirror
        .bearings
        .iter()
        .zip(["A", "B"])
        .map(|((peaks, classes), plane)| {
            format!(
                "{plane}: peaks {} N and {} N, classes `{}` and `{}`",
                newtons(peaks[0]),
                newtons(peaks[1]),
                classes[0].as_str(),
                classes[1].as_str(),
            )
        })
        .collect();
    b.line(format!(
        "| mirror symmetry | `problems/two-plane.toml` over {} s at {} and {} rpm, its \
         unbalance phases measured in the spin sense: reversing the spin maps `Y -> -Y`, in \
         both planes to the last bit | \
         mismatch {} m on a {} um orbit; {} |",
        b.fixed(0.03, 2, Tol::Exact),
        b.fixed(20000.0, 0, Tol::Exact),
        b.fixed(-20000.0, 0, Tol::Exact),
        small(&b, mirror.mismatch_m),
        b.fixed(mirror.orbit_m * 1e6, 1, VALUE_TOL),
        planes.join("; "),
    ));
    value_and_error_tolerances(&b);
    b
}
