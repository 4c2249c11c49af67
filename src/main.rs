//! The `rotordrop` command line: each command maps its options onto its request of
//! `rotordrop::command` (in `cli/`), runs it and prints the response.

mod cli;

use std::io::Write;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use cli::bars::report_error;
use cli::{
    MergeArgs, ModesArgs, OptimizeArgs, ReportArgs, SimulateArgs, SweepArgs, UncertaintyArgs,
};

#[derive(Parser)]
#[command(
    name = "rotordrop",
    version,
    about = "Rotor-drop simulation and elastic-buffer design",
    after_help = "Examples:
  rotordrop simulate problems/paper.toml
  rotordrop -j 4 report problems/paper.toml -o report
  rotordrop help sweep            (each command's options, with examples)"
)]
struct Cli {
    /// Worker threads of the parallel runs [default: one per core]; the results are the same
    /// whatever the number.
    #[arg(short = 'j', long, global = true, value_name = "N", value_parser = threads)]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate one drop and print its metrics.
    #[command(after_help = "Examples:
  rotordrop simulate problems/paper.toml
  rotordrop simulate problems/paper.toml --kf 2e6 --cf 3000 --rpm 25000 --json
  rotordrop simulate problems/no-buffer.toml -s simulation.duration_s=0.05 -t drop.csv")]
    Simulate(SimulateArgs),
    /// Evaluate the problem's [sweep] grid under every scenario, in parallel and resumable.
    #[command(after_help = "Examples:
  rotordrop sweep problems/paper-sweep.toml
  rotordrop sweep problems/paper-sweep.toml -j 4 -o sweep.csv
  rotordrop sweep problems/paper-sweep.toml --shard 2/8 -o sweep-2.csv")]
    Sweep(SweepArgs),
    /// Join sweep shard files into one.
    #[command(after_help = "Examples:
  rotordrop merge sweep-*.csv -o sweep.csv
  rotordrop merge sweep-*.csv -o sweep.csv -p problems/paper-sweep.toml")]
    Merge(MergeArgs),
    /// Search the [design] space for the best buffer over the [scenarios].
    #[command(after_help = "Examples:
  rotordrop optimize problems/paper.toml
  rotordrop optimize problems/paper.toml -m nelder-mead -n 200 --json
  rotordrop optimize problems/paper.toml --seed 7 -l run.evals.jsonl")]
    Optimize(OptimizeArgs),
    /// Write the design report (HTML and Markdown), reusing existing results.
    #[command(after_help = "Examples:
  rotordrop report problems/paper.toml -o report
  rotordrop report problems/paper.toml -r results -o report -s rotor.speed_rpm=22000")]
    Report(ReportArgs),
    /// Run one design under the [uncertainty] distributions: failure probabilities,
    /// peak-force quantiles and Sobol indices; resumable and shardable like sweeps.
    #[command(after_help = "Examples:
  rotordrop uncertainty problems/paper.toml --kf 1e6 --cf 2000
  rotordrop uncertainty problems/paper.toml -n 512 --json
  rotordrop uncertainty problems/paper.toml --shard 1/4 -o uq-1.csv")]
    Uncertainty(UncertaintyArgs),
    /// Print the flexible rotor's natural frequencies on its AMBs (`modes`) and with the
    /// sleeves on their buffers (`system_modes`), at rotor.speed_rpm or --rpm.
    #[command(after_help = "Examples (a problem with model.rotor = \"flexible\"):
  rotordrop modes machine.toml
  rotordrop modes machine.toml --rpm 12000 --json")]
    Modes(ModesArgs),
}

/// `--threads`: a whole number from 1 to `command::MAX_THREADS`.
fn threads(text: &str) -> std::result::Result<usize, String> {
    match cli::whole_number(text)? {
        0 => Err("`0` threads: at least 1".to_string()),
        n if n > rotordrop::command::MAX_THREADS => Err(format!(
            "`{n}` threads: at most {}",
            rotordrop::command::MAX_THREADS
        )),
        n => Ok(n),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome = cli
        .threads
        .map_or(Ok(()), rotordrop::command::use_threads)
        .and_then(|()| match &cli.command {
            Command::Simulate(args) => args.run(),
            Command::Sweep(args) => args.run(),
            Command::Merge(args) => args.run(),
            Command::Optimize(args) => args.run(),
            Command::Report(args) => args.run(),
            Command::Uncertainty(args) => args.run(),
            Command::Modes(args) => args.run(),
        });
    let out = match outcome {
        Ok(out) => out,
        Err(e) => {
            report_error(format_args!("error: {e}"));
            return ExitCode::from(e.exit_code() as u8);
        }
    };
    // A reader that closes the pipe early (`| head`) has what it wanted: not an error.
    match std::io::stdout().write_all(out.as_bytes()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            report_error(format_args!("error: standard output: {e}"));
            ExitCode::FAILURE
        }
        _ => ExitCode::SUCCESS,
    }
}
