//! The `rotordrop` command line: each command parses its options, calls one library function
//! and prints the result.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use rotordrop::problem::ProblemDoc;
use rotordrop::{simulation, Result};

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
}

impl ProblemArgs {
    fn load(&self) -> Result<ProblemDoc> {
        let mut doc = ProblemDoc::load(&self.problem)?;
        for (value, key, option) in [
            (self.kf, "buffer.stiffness_n_per_m", "--kf"),
            (self.cf, "buffer.damping_n_s_per_m", "--cf"),
            (self.rpm, "rotor.speed_rpm", "--rpm"),
            (self.duration, "simulation.duration_s", "--duration"),
        ] {
            if let Some(v) = value {
                doc.set_f64(key, v, option)?;
            }
        }
        for assignment in &self.set {
            doc.set_assignment(assignment)?;
        }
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

fn simulate(args: &SimulateArgs) -> Result<()> {
    let problem = args.problem.load()?.resolve()?;
    let result = simulation::simulate(&problem, args.trace.is_some())?;
    if let Some(path) = &args.trace {
        simulation::write_trace(path, &result.trace)?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&result.metrics).expect("metrics serialise")
        );
    } else {
        print!(
            "{}",
            rotordrop::metrics::summary_table(&problem, &result.metrics)
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome = match &cli.command {
        Command::Simulate(args) => simulate(args),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
