//! `mjcf`: write a robot as a MuJoCo model (MJCF XML), optionally among a scenario's obstacles.
//!
//! ```text
//! cargo run --release --bin mjcf -- -o nine_module.xml
//! cargo run --release --bin mjcf -- --robot scenarios/robots/nine_module.ron -o robot.xml
//! cargo run --release --bin mjcf -- --scenario scenarios/fig12_under_obstacle.ron -o fig12.xml
//! ```
//!
//! The robot is `--robot FILE` if given, else the scenario's robot, else the built-in
//! nine-module robot; the obstacles and the physical settings (step, masses, motors,
//! friction) come from `--scenario` if given, else mtran's defaults and no obstacles. What the
//! file holds is described in `mtran::mjcf`. Exit status 2 on bad input.

use clap::Parser;
use mtran::Scenario;
use mtran::cli::fail_as;
use mtran::mjcf::to_mjcf;
use mtran_core::robot::Robot;
use mtran_sim::{SimConfig, Simulator};
use std::path::PathBuf;
use std::process::ExitCode;

/// Write a robot as a MuJoCo model (MJCF), optionally with a scenario's obstacles and physics.
#[derive(Parser, Debug)]
#[command(name = "mjcf", version)]
struct Args {
    /// A built-in robot's name or a robot description file (RON); default: the scenario's
    /// robot, or the nine-module robot.
    #[arg(long, value_name = "NAME|FILE")]
    robot: Option<String>,
    /// A scenario file whose obstacles and physical settings to use.
    #[arg(long, value_name = "FILE")]
    scenario: Option<PathBuf>,
    /// Where to write the model; default: standard output.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
}

fn build(args: &Args) -> Result<String, String> {
    let scenario = args.scenario.as_ref().map(Scenario::load).transpose().map_err(|e| e.to_string())?;
    let robot = match (&args.robot, &scenario) {
        (Some(r), _) => mtran::RobotSource::from_arg(r).robot().map_err(|e| e.to_string())?,
        (None, Some(s)) => s.robot().map_err(|e| e.to_string())?,
        (None, None) => Robot::nine_module(),
    };
    let (config, obstacles) = match scenario {
        Some(s) => (s.physics, s.obstacles),
        None => (SimConfig::default(), Vec::new()),
    };
    let sim = Simulator::new(robot, config, obstacles, None).map_err(|e| e.to_string())?;
    Ok(to_mjcf(&sim))
}

fn main() -> ExitCode {
    let args = Args::parse();
    let xml = match build(&args) {
        Ok(x) => x,
        Err(e) => return fail_as("mjcf", e),
    };
    match &args.output {
        None => print!("{xml}"),
        Some(path) => {
            if let Err(e) = std::fs::write(path, xml) {
                return fail_as("mjcf", format!("cannot write {}: {e}", path.display()));
            }
            eprintln!("mjcf: wrote {}", path.display());
        }
    }
    ExitCode::SUCCESS
}
