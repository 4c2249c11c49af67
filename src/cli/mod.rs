//! The command line's options, each command's mapped onto its request of
//! `rotordrop::command`, and the progress bars on stderr.

pub mod bars;

use std::path::PathBuf;

use clap::Args;

use bars::Bars;
use rotordrop::command::{
    self, printed, MergeRequest, ModesRequest, OptimizeRequest, ProblemRequest, ReportRequest,
    ShardRequest, Shorthands, SimulateRequest, SweepRequest, UncertaintyRequest,
};
use rotordrop::study::OptimiseOverrides;
use rotordrop::Result;

/// Options that change a problem before it is resolved.
#[derive(Args)]
pub struct ProblemArgs {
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
    #[arg(short = 's', long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Directory of results files that are not named explicitly [default: results].
    #[arg(short = 'r', long, value_name = "DIR")]
    results: Option<PathBuf>,
}

impl ProblemArgs {
    /// The problem file with its `--set` overrides, and the shorthand options.
    fn request(&self) -> Result<ProblemRequest> {
        Ok(ProblemRequest {
            doc: command::load(&self.problem, &self.set)?,
            shorthands: Shorthands {
                kf: self.kf,
                cf: self.cf,
                rpm: self.rpm,
                duration: self.duration,
            },
        })
    }

    /// `--results`, or its default.
    fn results(&self) -> PathBuf {
        self.results
            .clone()
            .unwrap_or_else(|| command::RESULTS_DIR.into())
    }

    /// The request of a command that keeps no results files, refusing `--results`.
    fn without_results(&self, command: &str) -> Result<ProblemRequest> {
        command::refuse_results(command, self.results.as_ref())?;
        self.request()
    }
}

/// `simulate`'s options.
#[derive(Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    problem: ProblemArgs,
    /// Write the sampled time history to this CSV file.
    #[arg(short = 't', long, value_name = "FILE.csv")]
    trace: Option<PathBuf>,
    /// Print one JSON object (SI units) instead of the table.
    #[arg(long)]
    json: bool,
}

impl SimulateArgs {
    /// Simulates the drop; its metrics as printed.
    pub fn run(&self) -> Result<String> {
        let request = SimulateRequest {
            problem: self.problem.without_results("simulate")?,
            trace: self.trace.clone(),
        };
        Ok(printed(&request.run()?, self.json))
    }
}

/// `modes`' options.
#[derive(Args)]
pub struct ModesArgs {
    #[command(flatten)]
    problem: ProblemArgs,
    /// Print one JSON object (frequencies in Hz) instead of the table.
    #[arg(long)]
    json: bool,
}

impl ModesArgs {
    /// Computes the modes; as printed.
    pub fn run(&self) -> Result<String> {
        let request = ModesRequest {
            problem: self.problem.without_results("modes")?,
        };
        Ok(printed(&request.run()?, self.json))
    }
}

/// Which shard of the cases to run.
#[derive(Args)]
pub struct ShardArgs {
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
    /// The shard as the command layer takes it.
    fn request(&self) -> ShardRequest {
        ShardRequest {
            shard: self.shard.clone(),
            shard_count: self.shard_count,
        }
    }
}

/// `sweep`'s options.
#[derive(Args)]
pub struct SweepArgs {
    #[command(flatten)]
    problem: ProblemArgs,
    /// Results file (CSV); default `results/<problem>-<hash>.sweep.csv`. An existing file of
    /// the same problem is resumed.
    #[arg(short = 'o', long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    #[command(flatten)]
    shard: ShardArgs,
}

impl SweepArgs {
    /// Runs the sweep; its outcome as printed.
    pub fn run(&self) -> Result<String> {
        let request = SweepRequest {
            problem: self.problem.request()?,
            results: self.problem.results(),
            out: self.out.clone(),
            shard: self.shard.request(),
            table: false,
        };
        Ok(printed(&request.run(&Bars::default())?, false))
    }
}

/// `merge`'s options.
#[derive(Args)]
pub struct MergeArgs {
    /// Shard files to join.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// The merged file.
    #[arg(short = 'o', long, value_name = "FILE.csv")]
    out: PathBuf,
    /// The problem the shards belong to: checks them against it and lists missing cases.
    #[arg(short = 'p', long, value_name = "PROBLEM")]
    problem: Option<PathBuf>,
}

impl MergeArgs {
    /// Joins the shard files; what was written as printed.
    pub fn run(&self) -> Result<String> {
        let request = MergeRequest {
            files: self.files.clone(),
            out: self.out.clone(),
            problem: self
                .problem
                .as_ref()
                .map(|path| command::load(path, &[]))
                .transpose()?,
        };
        Ok(printed(&request.run()?, false))
    }
}

/// `optimize`'s options.
#[derive(Args)]
pub struct OptimizeArgs {
    #[command(flatten)]
    problem: ProblemArgs,
    /// pso, nelder-mead or global-local (default: the problem's [optimise] method).
    #[arg(short = 'm', long)]
    method: Option<String>,
    /// Random seed of the swarm.
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole_number::<u64>)]
    seed: Option<u64>,
    /// Most designs to evaluate.
    #[arg(short = 'n', long, value_name = "N", allow_negative_numbers = true, value_parser = whole_number::<usize>)]
    max_evals: Option<usize>,
    /// Evaluation log (JSON Lines); default `results/<problem>-<hash>.evals.jsonl`. An
    /// existing log of the same problem is replayed, so an interrupted run resumes. A robust
    /// study's later rounds of scenario generation log beside it, to `FILE.roundN.jsonl`, and
    /// its verifications and screens to `FILE.verified.jsonl` and `FILE.screened.jsonl`.
    #[arg(short = 'l', long, value_name = "FILE.jsonl")]
    log: Option<PathBuf>,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    json: bool,
}

impl OptimizeArgs {
    /// Runs the search; the best design as printed.
    pub fn run(&self) -> Result<String> {
        let request = OptimizeRequest {
            problem: self.problem.request()?,
            results: self.problem.results(),
            overrides: OptimiseOverrides {
                method: self.method.clone(),
                seed: self.seed,
                max_evals: self.max_evals,
            },
            log: self.log.clone(),
        };
        Ok(printed(&request.run(&Bars::default())?, self.json))
    }
}

/// `report`'s options.
#[derive(Args)]
pub struct ReportArgs {
    #[command(flatten)]
    problem: ProblemArgs,
    /// Directory for index.html, report.md and figures/.
    #[arg(short = 'o', long, value_name = "DIR")]
    out: PathBuf,
}

impl ReportArgs {
    /// Writes the report; its page and recommendation as printed.
    pub fn run(&self) -> Result<String> {
        let request = ReportRequest {
            problem: self.problem.request()?,
            results: self.problem.results(),
            out: self.out.clone(),
        };
        Ok(printed(&request.run(&Bars::default())?, false))
    }
}

/// `uncertainty`'s options.
#[derive(Args)]
pub struct UncertaintyArgs {
    #[command(flatten)]
    problem: ProblemArgs,
    /// Samples instead of the file's uncertainty.samples.
    #[arg(short = 'n', long, value_name = "N", allow_negative_numbers = true, value_parser = whole_number::<usize>)]
    samples: Option<usize>,
    /// Results file (CSV); default `results/<problem>-<hash>.uncertainty.csv`. An existing file
    /// of the same study is resumed.
    #[arg(short = 'o', long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    #[command(flatten)]
    shard: ShardArgs,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

impl UncertaintyArgs {
    /// Runs the design's drops; the summary (or the shard's progress) as printed.
    pub fn run(&self) -> Result<String> {
        let request = UncertaintyRequest {
            problem: self.problem.request()?,
            results: self.problem.results(),
            samples: self.samples,
            out: self.out.clone(),
            shard: self.shard.request(),
        };
        Ok(printed(&request.run(&Bars::default())?, self.json))
    }
}

/// A whole-number option, with a message saying what is allowed instead of clap's guess that a
/// negative number is another option.
pub fn whole_number<T: std::str::FromStr>(text: &str) -> std::result::Result<T, String> {
    text.parse()
        .map_err(|_| format!("`{text}` is not a whole number of 0 or more (nor too large)"))
}
