//! The `rotordrop` command line: each command parses its options, calls one library function
//! and prints the result.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use clap::{Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use rotordrop::command::Shorthands;
use rotordrop::model::flexible;
use rotordrop::problem::{label, ProblemDoc};
use rotordrop::progress::{Event, Observer};
use rotordrop::study::{self, OptimiseOverrides, Study};
use rotordrop::sweep::{Shard, ShardEnv};
use rotordrop::Result;

#[derive(Parser)]
#[command(
    name = "rotordrop",
    version,
    about = "Rotor-drop simulation and elastic-buffer design"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate one drop and print its metrics.
    Simulate(SimulateArgs),
    /// Evaluate the problem's [sweep] grid under every scenario, in parallel and resumable.
    Sweep(SweepArgs),
    /// Join sweep shard files into one.
    Merge(MergeArgs),
    /// Search the [design] space for the best buffer over the [scenarios].
    Optimize(OptimizeArgs),
    /// Write the design report (HTML and Markdown), reusing existing results.
    Report(ReportArgs),
    /// Run one design under the [uncertainty] distributions: failure probabilities,
    /// peak-force quantiles and Sobol indices; resumable and shardable like sweeps.
    Uncertainty(UncertaintyArgs),
    /// Print the flexible rotor's natural frequencies on its AMBs (`modes`) and with the
    /// sleeves on their buffers (`system_modes`), at rotor.speed_rpm or --rpm.
    Modes(ModesArgs),
}

/// Options that change a problem before it is resolved.
#[derive(Args)]
struct ProblemArgs {
    /// Problem file (TOML).
    problem: PathBuf,
    /// Buffer stiffness K_f (N/m); overrides buffer.stiffness_n_per_m.
    #[arg(long = "kf", value_name = "N_PER_M", allow_negative_numbers = true)]
    kf: Option<f64>,
    /// Buffer damping C_f (N s/m); overrides buffer.damping_n_s_per_m.
    #[arg(long = "cf", value_name = "NS_PER_M", allow_negative_numbers = true)]
    cf: Option<f64>,
    /// Initial spin speed (rpm); overrides rotor.speed_rpm.
    #[arg(long, value_name = "RPM", allow_negative_numbers = true)]
    rpm: Option<f64>,
    /// Simulated time after the drop (s); overrides simulation.duration_s.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Override any problem key: `--set section.key=value` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Directory of results files that are not named explicitly [default: results].
    #[arg(long, value_name = "DIR")]
    results: Option<PathBuf>,
}

/// Where results files not named explicitly go when `--results` is not given.
const RESULTS_DIR: &str = "results";

impl ProblemArgs {
    /// The study `command` runs, refusing overrides of sections it does not read.
    fn study(&self, command: study::Command) -> Result<Study> {
        let mut study = Study::for_command(self.load()?, command)?;
        study.results_dir = self.results.clone().unwrap_or_else(|| RESULTS_DIR.into());
        Ok(study)
    }

    /// Refuses the options that `command`, which keeps no results and drops no rotor when it
    /// is `modes`, would accept and ignore.
    fn refuse_unread(&self, command: &str, drops: bool) -> Result<()> {
        let unread = match (&self.results, self.duration) {
            (Some(dir), _) => Some((
                "--results",
                dir.display().to_string(),
                "keeps no results files",
            )),
            (None, Some(duration)) if !drops => {
                Some(("--duration", duration.to_string(), "simulates no drop"))
            }
            _ => None,
        };
        match unread {
            Some((option, value, why)) => Err(rotordrop::Error::invalid(
                option,
                option,
                value,
                format!("`{command}` {why}, so {option} would change nothing: leave it out"),
            )),
            None => Ok(()),
        }
    }

    fn shorthands(&self) -> Shorthands {
        Shorthands {
            kf: self.kf,
            cf: self.cf,
            rpm: self.rpm,
            duration: self.duration,
        }
    }

    fn load(&self) -> Result<ProblemDoc> {
        let mut doc = ProblemDoc::load(&self.problem)?;
        for assignment in &self.set {
            doc.set_assignment(assignment)?;
        }
        self.shorthands().apply(&mut doc)?;
        Ok(doc)
    }
}

#[derive(Args)]
struct SimulateArgs {
    #[command(flatten)]
    problem: ProblemArgs,
    /// Write the sampled time history to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    trace: Option<PathBuf>,
    /// Print one JSON object (SI units) instead of the table.
    #[arg(long)]
    json: bool,
}

fn simulate(args: &SimulateArgs, out: &mut String) -> Result<()> {
    args.problem.refuse_unread("simulate", true)?;
    let result = study::single_drop(&args.problem.load()?, args.trace.as_deref())?;
    if args.json {
        out.push_str(&format!(
            "{}\n",
            serde_json::to_string_pretty(&result.metrics).expect("metrics serialise")
        ));
    } else {
        out.push_str(&rotordrop::metrics::summary_table(
            &result.problem,
            &result.metrics,
        ));
    }
    Ok(())
}

#[derive(Args)]
struct ModesArgs {
    #[command(flatten)]
    problem: ProblemArgs,
    /// Print one JSON object (frequencies in Hz) instead of the table.
    #[arg(long)]
    json: bool,
}

fn modes(args: &ModesArgs, out: &mut String) -> Result<()> {
    args.problem.refuse_unread("modes", false)?;
    let doc = args.problem.load()?;
    study::refuse_overrides_modes_ignores(&doc)?;
    let problem = doc.resolve()?;
    if problem.flexible.is_none() {
        // Named here, where the file that sets the rotor is known.
        return Err(doc.invalid("model.rotor", flexible::MODES_NEED_FLEXIBLE));
    }
    let modes = flexible::problem_modes(&problem)?;
    if args.json {
        out.push_str(&format!(
            "{}\n",
            serde_json::to_string_pretty(&modes).expect("modes serialise")
        ));
    } else {
        out.push_str(&modes.table());
    }
    Ok(())
}

#[derive(Args)]
struct SweepArgs {
    #[command(flatten)]
    problem: ProblemArgs,
    /// Results file (CSV); default `results/<problem>-<hash>.sweep.csv`. An existing file of
    /// the same problem is resumed.
    #[arg(long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    #[command(flatten)]
    shard: ShardArgs,
}

/// Which shard of the cases to run.
#[derive(Args)]
struct ShardArgs {
    /// Run only shard I of N (1-based); default from SLURM_ARRAY_TASK_ID/COUNT or
    /// JOB_COMPLETION_INDEX with --shard-count.
    #[arg(long, value_name = "I/N", allow_hyphen_values = true)]
    shard: Option<String>,
    /// Number of shards when the index comes from JOB_COMPLETION_INDEX (or to override
    /// SLURM_ARRAY_TASK_COUNT).
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole_number::<usize>)]
    shard_count: Option<usize>,
}

impl ShardArgs {
    fn resolve(&self) -> Result<Shard> {
        Shard::resolve(
            self.shard.as_deref(),
            self.shard_count,
            &ShardEnv::from_process(),
        )
    }
}

fn sweep(args: &SweepArgs, out: &mut String) -> Result<()> {
    let study = args.problem.study(study::Command::Sweep)?;
    let shard = args.shard.resolve()?;
    let outcome = study::sweep(&study, args.out.as_deref(), shard, &Bars::default())?;
    out.push_str(&format!(
        "{}: {} of {} cases in shard {shard}: {} simulated, {} already done\n",
        outcome.path.display(),
        outcome.shard_cases,
        outcome.cases,
        outcome.evaluated,
        outcome.skipped
    ));
    Ok(())
}

#[derive(Args)]
struct MergeArgs {
    /// Shard files to join.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// The merged file.
    #[arg(long, value_name = "FILE.csv")]
    out: PathBuf,
    /// The problem the shards belong to: checks them against it and lists missing cases.
    #[arg(long, value_name = "PROBLEM")]
    problem: Option<PathBuf>,
}

fn merge(args: &MergeArgs, out: &mut String) -> Result<()> {
    let study = match &args.problem {
        Some(path) => Some(Study::from_doc(ProblemDoc::load(path)?)?),
        None => None,
    };
    let summary = study::merge(&args.files, &args.out, study.as_ref())?;
    out.push_str(&format!("{}: {summary}\n", args.out.display()));
    Ok(())
}

#[derive(Args)]
struct OptimizeArgs {
    #[command(flatten)]
    problem: ProblemArgs,
    /// pso, nelder-mead or global-local (default: the problem's [optimise] method).
    #[arg(long)]
    method: Option<String>,
    /// Random seed of the swarm.
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole_number::<u64>)]
    seed: Option<u64>,
    /// Most designs to evaluate.
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole_number::<usize>)]
    max_evals: Option<usize>,
    /// Evaluation log (JSON Lines); default `results/<problem>-<hash>.evals.jsonl`. An
    /// existing log of the same problem is replayed, so an interrupted run resumes. A robust
    /// study's later rounds of scenario generation log beside it, to `FILE.roundN.jsonl`, and
    /// its verifications to `FILE.verified.jsonl`.
    #[arg(long, value_name = "FILE.jsonl")]
    log: Option<PathBuf>,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    json: bool,
}

fn optimize(args: &OptimizeArgs, out: &mut String) -> Result<()> {
    let study = args.problem.study(study::Command::Optimize)?;
    let overrides = OptimiseOverrides {
        method: args.method.clone(),
        seed: args.seed,
        max_evals: args.max_evals,
    };
    let report = study::optimize_with(&study, &overrides, args.log.as_deref(), &Bars::default())?;
    let options = &report.options;
    if args.json {
        out.push_str(&format!(
            "{}\n",
            serde_json::to_string_pretty(&report).expect("report serialises")
        ));
        return Ok(());
    }
    out.push_str(&format!(
        "best design ({}, seed {}):\n",
        options.method, options.seed
    ));
    // In the order of the design variables, K_f before C_f.
    for v in &study.design.variable {
        if let Some(value) = report.best.get(&v.key) {
            out.push_str(&format!("  {}\n", label::assignment(&v.key, *value)));
        }
    }
    out.push_str(&format!(
        "objective {} ({}), {} designs, {} drops; log {}\n",
        label::format_number(report.objective),
        if report.feasible {
            "feasible"
        } else {
            "INFEASIBLE"
        },
        report.evaluations,
        report.simulations,
        report.log.display()
    ));
    if report.active_cases > 0 {
        out.push_str(&format!(
            "scenario generation: {} rounds, {} cases in the last active set, each round's best \
             verified over its box and ranges; {} drops simulated by this run\n",
            report.rounds, report.active_cases, report.drops_simulated
        ));
    }
    for (name, margin) in &report.constraints {
        out.push_str(&format!(
            "  margin {name:<22} {}\n",
            label::format_number(*margin)
        ));
    }
    Ok(())
}

#[derive(Args)]
struct ReportArgs {
    #[command(flatten)]
    problem: ProblemArgs,
    /// Directory for index.html, report.md and figures/.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
}

fn report(args: &ReportArgs, out: &mut String) -> Result<()> {
    let study = args.problem.study(study::Command::Report)?;
    let outcome = rotordrop::report::build_report(&study, &args.out, &Bars::default())?;
    out.push_str(&format!("{}\n", outcome.html.display()));
    for v in &study.design.variable {
        if let Some(value) = outcome.recommended.get(&v.key) {
            out.push_str(&format!(
                "  recommended {}\n",
                label::assignment(&v.key, *value)
            ));
        }
    }
    for warning in &outcome.warnings {
        out.push_str(&format!("  warning: {warning}\n"));
    }
    Ok(())
}

#[derive(Args)]
struct UncertaintyArgs {
    #[command(flatten)]
    problem: ProblemArgs,
    /// Samples instead of the file's uncertainty.samples.
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole_number::<usize>)]
    samples: Option<usize>,
    /// Results file (CSV); default `results/<problem>-<hash>.uncertainty.csv`. An existing file
    /// of the same study is resumed.
    #[arg(long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    #[command(flatten)]
    shard: ShardArgs,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

fn uncertainty(args: &UncertaintyArgs, out: &mut String) -> Result<()> {
    let given = args.problem.shorthands().design();
    let problem = ProblemArgs {
        kf: None,
        cf: None,
        problem: args.problem.problem.clone(),
        rpm: args.problem.rpm,
        duration: args.problem.duration,
        set: args.problem.set.clone(),
        results: args.problem.results.clone(),
    };
    let study = problem.study(study::Command::Uncertainty)?;
    let options = study::UncertaintyOptions {
        samples: args.samples,
        out: args.out.clone(),
        shard: args.shard.resolve()?,
    };
    let outcome = study::uncertainty_at(&study, &given, &options, &Bars::default())?;
    let Some(summary) = &outcome.summary else {
        out.push_str(&format!(
            "{}: {} of {} drops in shard {}: {} simulated, {} already done; merge the shards \
             (rotordrop merge ... --out FILE.csv) and rerun with --out FILE.csv for the summary\n",
            outcome.path.display(),
            outcome.shard_cases,
            outcome.cases,
            options.shard,
            outcome.evaluated,
            outcome.skipped
        ));
        return Ok(());
    };
    if args.json {
        out.push_str(&format!(
            "{}\n",
            serde_json::to_string_pretty(&outcome.json()).expect("summary serialises")
        ));
    } else {
        out.push_str(&rotordrop::report::uncertainty_table(summary));
        out.push_str(&format!("results {}\n", outcome.path.display()));
    }
    Ok(())
}

/// Progress on stderr: stage names as lines, sweeps and optimisations as indicatif bars on a
/// terminal; when stderr is not a terminal (a log file, a batch job), the state of the run as
/// a plain line at least every [`PLAIN_EVERY`].
struct Bars {
    bar: Mutex<Option<ProgressBar>>,
    /// The latest plain line, printed by a thread of its own, when stderr is not a terminal.
    plain: Option<Arc<Mutex<Option<PlainLine>>>>,
    /// The stage under way, which the plain line falls back to between sweeps and searches.
    stage: Mutex<Option<String>>,
    started: Instant,
}

/// The longest stretch without a progress line when stderr is not a terminal.
const PLAIN_EVERY: Duration = Duration::from_secs(10);

impl Default for Bars {
    fn default() -> Self {
        let plain = (!std::io::stderr().is_terminal()).then(|| {
            let line: Arc<Mutex<Option<PlainLine>>> = Arc::default();
            let shared = Arc::clone(&line);
            let started = Instant::now();
            // Repeats the latest line while a run is under way, however long one case takes;
            // it ends with the process.
            std::thread::spawn(move || loop {
                std::thread::sleep(PLAIN_EVERY);
                if let Some(line) = shared.lock().unwrap_or_else(|e| e.into_inner()).as_ref() {
                    line.print(started);
                }
            });
            line
        });
        Bars {
            bar: Mutex::new(None),
            plain,
            stage: Mutex::new(None),
            started: Instant::now(),
        }
    }
}

impl Bars {
    /// The bar of the run under way, created with `template` on its first event.
    fn update(&self, total: usize, template: &str, draw: impl FnOnce(&ProgressBar)) {
        let mut bar = self.bar.lock().unwrap_or_else(|e| e.into_inner());
        let bar = bar.get_or_insert_with(|| {
            let bar =
                ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template(template) {
                bar.set_style(style);
            }
            bar
        });
        draw(bar);
    }

    /// Keeps `text` (or, without one, the stage under way) as the plain line, printing it at
    /// once when it begins a sweep or a search.
    fn plain(&self, text: Option<String>) {
        let Some(line) = &self.plain else {
            return;
        };
        let mut line = line.lock().unwrap_or_else(|e| e.into_inner());
        let begins = text.is_some() && !line.as_ref().is_some_and(|l| l.counting);
        *line = match text {
            Some(text) => Some(PlainLine {
                text,
                counting: true,
            }),
            None => self
                .stage
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .as_deref()
                .map(PlainLine::stage),
        };
        if let Some(l) = line.as_ref().filter(|_| begins) {
            l.print(self.started);
        }
    }
}

/// What the plain progress line says.
struct PlainLine {
    text: String,
    /// Whether it counts cases or evaluations, rather than naming the stage under way.
    counting: bool,
}

impl PlainLine {
    fn stage(name: &str) -> PlainLine {
        PlainLine {
            text: format!("{name}: under way"),
            counting: false,
        }
    }

    fn print(&self, started: Instant) {
        report_error(format_args!(
            "progress: {}, {} s",
            self.text,
            started.elapsed().as_secs()
        ));
    }
}

impl Observer for Bars {
    fn observe(&self, event: &Event<'_>) {
        match *event {
            Event::Stage(name) => {
                report_error(format_args!("report: {name}"));
                *self.stage.lock().unwrap_or_else(|e| e.into_inner()) = Some(name.to_string());
                if let Some(line) = &self.plain {
                    *line.lock().unwrap_or_else(|e| e.into_inner()) = Some(PlainLine::stage(name));
                }
            }
            Event::Cases { done, total } => {
                self.plain(Some(format!("{done}/{total} cases")));
                self.update(
                    total,
                    "{elapsed_precise} [{bar:40}] {pos}/{len} cases, {eta} left",
                    |bar| bar.set_position(done as u64),
                )
            }
            Event::Evaluations {
                requested,
                budget,
                best,
                round,
            } => {
                let round = if round > 0 {
                    format!("round {round} of scenario generation, ")
                } else {
                    String::new()
                };
                let best = label::format_number(best);
                self.plain(Some(format!(
                    "{round}{requested}/{budget} evaluations, best {best}"
                )));
                self.update(budget, "{bar:40} {pos}/{len} evaluations, {msg}", |bar| {
                    bar.set_position(requested as u64);
                    bar.set_message(format!("{round}best {best}"));
                })
            }
            Event::Finished => {
                self.plain(None);
                if let Some(bar) = self.bar.lock().unwrap_or_else(|e| e.into_inner()).take() {
                    bar.finish();
                }
            }
        }
    }
}

/// A whole-number option, with a message saying what is allowed instead of clap's guess that a
/// negative number is another option.
fn whole_number<T: std::str::FromStr>(text: &str) -> std::result::Result<T, String> {
    text.parse()
        .map_err(|_| format!("`{text}` is not a whole number of 0 or more (nor too large)"))
}

/// Writes an error to stderr; a closed stderr leaves only the exit code to say it.
fn report_error(message: std::fmt::Arguments<'_>) {
    let _ = writeln!(std::io::stderr(), "{message}");
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let mut out = String::new();
    let outcome = match &cli.command {
        Command::Simulate(args) => simulate(args, &mut out),
        Command::Sweep(args) => sweep(args, &mut out),
        Command::Merge(args) => merge(args, &mut out),
        Command::Optimize(args) => optimize(args, &mut out),
        Command::Report(args) => report(args, &mut out),
        Command::Uncertainty(args) => uncertainty(args, &mut out),
        Command::Modes(args) => modes(args, &mut out),
    };
    // A reader that closes the pipe early (`| head`) has what it wanted: not an error.
    if let Err(e) = std::io::stdout().write_all(out.as_bytes()) {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            report_error(format_args!("error: standard output: {e}"));
            return ExitCode::FAILURE;
        }
    }
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            report_error(format_args!("error: {e}"));
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
