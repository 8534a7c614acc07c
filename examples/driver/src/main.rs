//! `pvc-driver`: make a plan, run the simulated robot, run the driver (examples/driver/README.md).

use std::io::Write;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use pvc_core::plan::Plan;
use pvc_driver_example::driver::{run_driver, DriverOptions};
use pvc_driver_example::plans;
use pvc_driver_example::robot::{run_robot, RobotOptions};
use pvc_driver_example::runlog::DriverLog;
use pvc_driver_example::transport::Lossy;
use pvc_driver_example::udp::Udp;

#[derive(Parser)]
#[command(name = "pvc-driver", about = "pvc-core's follower driving a simulated robot over UDP at 250 Hz")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Solve a problem and write its plan file.
    Plan {
        /// Output plan file.
        #[arg(long)]
        out: PathBuf,
        /// Use the IRB140 example's recording (e.g. examples/irb140_path.csv) instead of the short line.
        #[arg(long)]
        irb140: Option<PathBuf>,
        /// Grid intervals.
        #[arg(long, default_value_t = 200)]
        intervals: usize,
    },
    /// The simulated robot: prints `listening ADDR`, then streams its state to whoever says hello.
    Robot {
        /// Plan file (the robot's model and start come from it).
        #[arg(long)]
        plan: PathBuf,
        /// Local address.
        #[arg(long, default_value = "127.0.0.1:0")]
        bind: SocketAddr,
        /// Fraction of state packets to drop (0..1).
        #[arg(long, default_value_t = 0.0)]
        drop: f64,
        /// Position noise standard deviation (rad).
        #[arg(long, default_value_t = 1e-5)]
        noise_q: f64,
        /// Velocity noise standard deviation (rad/s).
        #[arg(long, default_value_t = 1e-4)]
        noise_qd: f64,
        /// Seed of the noise and of the drops.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// The driver: prints a JSON summary; exit 0 at the end of the path, 3 after a fault stop, 4 otherwise.
    Drive {
        /// Plan file.
        #[arg(long)]
        plan: PathBuf,
        /// The robot's address.
        #[arg(long)]
        robot: SocketAddr,
        /// Fraction of reference packets to drop (0..1).
        #[arg(long, default_value_t = 0.0)]
        drop: f64,
        /// Seed of the drops.
        #[arg(long, default_value_t = 2)]
        seed: u64,
        /// MCAP log to write.
        #[arg(long)]
        mcap: Option<PathBuf>,
        /// Speed override κ (0..1).
        #[arg(long, default_value_t = 1.0)]
        speed_override: f64,
        /// Time limit (s).
        #[arg(long, default_value_t = 60.0)]
        max_time: f64,
        /// A measurement older than this is stale and fault-stops the follower (s).
        #[arg(long, default_value_t = 0.02)]
        max_age: f64,
    },
}

type AnyError = Box<dyn std::error::Error + Send + Sync>;

fn read_plan(path: &PathBuf) -> Result<Vec<u8>, AnyError> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    Plan::parse(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(bytes)
}

fn check_fraction(name: &str, x: f64) -> Result<(), AnyError> {
    if (0.0..=1.0).contains(&x) {
        Ok(())
    } else {
        Err(format!("--{name} {x}: expected a fraction in [0, 1]").into())
    }
}

fn run(cli: Cli) -> Result<ExitCode, AnyError> {
    match cli.command {
        Command::Plan { out, irb140, intervals } => {
            let bytes = match irb140 {
                Some(csv) => plans::irb140_example(&csv, intervals)?.plan()?,
                None => plans::line_plan(intervals)?,
            };
            std::fs::write(&out, &bytes).map_err(|e| format!("{}: {e}", out.display()))?;
            println!("{}", Plan::parse(&bytes)?.summary());
            Ok(ExitCode::SUCCESS)
        }
        Command::Robot { plan, bind, drop, noise_q, noise_qd, seed } => {
            check_fraction("drop", drop)?;
            let bytes = read_plan(&plan)?;
            let plan = Plan::parse(&bytes)?;
            let mut storage = vec![0.0; plan.storage_len()];
            let view = plan.decode(&mut storage)?;
            let udp = Udp::bind(bind, None)?;
            println!("listening {}", udp.local_addr()?);
            std::io::stdout().flush()?;
            let options = RobotOptions { noise_std: (noise_q, noise_qd), seed, ..RobotOptions::default() };
            let report = run_robot(Lossy::new(udp, drop, seed), &view, &options)?;
            println!("{}", serde_json::to_string(&report)?);
            Ok(ExitCode::SUCCESS)
        }
        Command::Drive { plan, robot, drop, seed, mcap, speed_override, max_time, max_age } => {
            check_fraction("drop", drop)?;
            if !(max_age.is_finite() && max_age >= 0.0) {
                return Err(format!("--max-age {max_age}: expected a finite age >= 0 s").into());
            }
            check_fraction("speed-override", speed_override)?;
            let bytes = read_plan(&plan)?;
            let plan = Plan::parse(&bytes)?;
            let mut storage = vec![0.0; plan.storage_len()];
            let view = plan.decode(&mut storage)?;
            let udp = Udp::bind("127.0.0.1:0".parse()?, Some(robot))?;
            let mut log = mcap.as_deref().map(DriverLog::create).transpose()?;
            let mut options = DriverOptions { max_time, speed_override, ..DriverOptions::default() };
            options.follower.max_measurement_age = max_age;
            let summary = run_driver(Lossy::new(udp, drop, seed), view, &options, log.as_mut())?;
            if let Some(log) = log {
                log.finish(summary.duration, &summary)?;
            }
            println!("{}", serde_json::to_string(&summary)?);
            Ok(ExitCode::from(match summary.outcome.as_str() {
                "reached_end" => 0,
                "fault_stop" => 3,
                _ => 4,
            }))
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("pvc-driver: {e}");
            ExitCode::from(2)
        }
    }
}
