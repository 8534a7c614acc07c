//! `pvc-cli`: solve, simulate and inspect from problem files.
//!
//! - `solve PROBLEM.toml`: the time-optimal speed profile (pvc-opt), as a summary, JSON, CSV,
//!   plots and an MCAP log;
//! - `simulate PROBLEM.toml`: the Path Velocity Controller in closed loop with the thesis's
//!   controller and a simulated robot (pvc-core), logged to MCAP;
//! - `inspect run.mcap`: what a log holds.
//!
//! Errors print one line on stderr and exit non-zero (codes in `error.rs`); bad input leaves
//! no output file behind. The problem format is docs/problem-format.md (`solve --help`).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod error;
mod inspect;
mod output;
mod plot;
mod progress;
mod result;
mod sim_report;
mod simulate;
mod solve;
mod solve_report;

/// The reference of the problem file format, printed by `solve --help` and `simulate --help`.
const FORMAT_HELP: &str = include_str!("../../../docs/problem-format.md");

/// Minimum-time path following for industrial robots: solve the time-optimal speed profile
/// along a path, simulate the Path Velocity Controller following it, inspect run logs.
/// Units are SI and radians everywhere.
#[derive(Parser)]
#[command(name = "pvc-cli", version, about, long_about = None)]
struct Cli {
    /// Print nothing but errors (no summary, no progress bar).
    #[arg(long, short, global = true)]
    quiet: bool,
    /// Print the summary as JSON on stdout (machine-readable).
    #[arg(long, global = true)]
    json: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Solve the time-optimal speed profile of a problem file.
    #[command(after_long_help = FORMAT_HELP)]
    Solve {
        /// Problem file (TOML; format below with --help).
        problem: PathBuf,
        /// Write the result as JSON (s, v1, v2, tau, traversal_time, …; units inside).
        #[arg(short = 'o', long = "output", value_name = "RESULT.json")]
        output: Option<PathBuf>,
        /// Write the profile as CSV (s, t, v1, v2, b, tau_q*, tau_normalized_q*).
        #[arg(long, value_name = "PROFILE.csv")]
        csv: Option<PathBuf>,
        /// Write plots solve.svg and solve.png into this directory (created if missing).
        #[arg(long, value_name = "DIR")]
        plot: Option<PathBuf>,
        /// Log the nominal profile to an MCAP file (the directory must exist).
        #[arg(long, value_name = "RUN.mcap")]
        mcap: Option<PathBuf>,
        /// Grid intervals N (overrides grid.intervals).
        #[arg(long, value_name = "N")]
        intervals: Option<usize>,
    },
    /// Solve (or read a result), then simulate the PVC in closed loop and log it.
    #[command(after_long_help = FORMAT_HELP)]
    Simulate {
        /// Problem file (TOML; format below with --help).
        problem: PathBuf,
        /// Use this result of `solve -o` instead of solving again.
        #[arg(long, value_name = "RESULT.json")]
        result: Option<PathBuf>,
        /// PVC internal feedback gain α (overrides simulate.pvc.alpha).
        #[arg(long)]
        alpha: Option<f64>,
        /// PVC profile-scaling gain k (overrides simulate.pvc.k).
        #[arg(long)]
        k: Option<f64>,
        /// Sample time h in s (overrides simulate.pvc.h).
        #[arg(long)]
        h: Option<f64>,
        /// Stopper tolerance sfeps (overrides simulate.pvc.sfeps).
        #[arg(long)]
        sfeps: Option<f64>,
        /// Model error: the plant's gain K of JOINT (1-based) times FACTOR, e.g. 1=0.8.
        /// Repeatable.
        #[arg(long = "model-error", value_name = "JOINT=FACTOR", value_parser = simulate::parse_model_error)]
        model_error: Vec<(usize, f64)>,
        /// Seed of the measurement noise (overrides simulate.plant.seed).
        #[arg(long)]
        seed: Option<u64>,
        /// Give up after this much simulated time, in s (overrides simulate.t_max).
        #[arg(long = "t-max")]
        t_max: Option<f64>,
        /// Log every control period to this MCAP file (the directory must exist).
        #[arg(long, value_name = "RUN.mcap")]
        mcap: Option<PathBuf>,
        /// Write plots simulate.svg and simulate.png into this directory.
        #[arg(long, value_name = "DIR")]
        plot: Option<PathBuf>,
        /// Write the run's summary as JSON to this file.
        #[arg(short = 'o', long = "output", value_name = "SUMMARY.json")]
        output: Option<PathBuf>,
        /// Grid intervals N (overrides grid.intervals).
        #[arg(long, value_name = "N")]
        intervals: Option<usize>,
    },
    /// Show what an MCAP log holds: topics, counts, time span, summary figures, errors.
    Inspect {
        /// The MCAP file.
        log: PathBuf,
    },
}

fn run(cli: Cli) -> Result<String, error::CliError> {
    let (quiet, json) = (cli.quiet, cli.json);
    match cli.command {
        Command::Solve { problem, output, csv, plot, mcap, intervals } => {
            let out = solve::Outputs { json: output, csv, plot, mcap, intervals };
            solve::run(&problem, &out, quiet, json)
        }
        Command::Simulate {
            problem,
            result,
            alpha,
            k,
            h,
            sfeps,
            model_error,
            seed,
            t_max,
            mcap,
            plot,
            output,
            intervals,
        } => {
            let keys = pvc_spec::SimOverrides { alpha, k, h, sfeps, seed, t_max, gain_factors: model_error };
            let o = simulate::Overrides { keys, result, intervals };
            let out = simulate::SimOutputs { mcap, plot, json: output };
            simulate::run(&problem, &o, &out, quiet, json)
        }
        Command::Inspect { log } => inspect::run(&log, json),
    }
}

/// The command line that was run, for the logs' `command` metadata.
pub fn command_line() -> String {
    std::env::args().collect::<Vec<_>>().join(" ")
}

/// Prints to stdout; a closed pipe (`pvc-cli … | head`) is not an error.
pub fn print_stdout(text: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stdout(), "{}", text.trim_end());
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let quiet = cli.quiet && !cli.json;
    match run(cli) {
        Ok(text) => {
            if !quiet {
                print_stdout(&text);
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
