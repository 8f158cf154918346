//! `model`: build the motion model of a scenario's robot, input set, physics and `dt`.
//!
//! ```text
//! cargo run --release --bin model -- [SCENARIO] [--out FILE] [--threads N] [--inputs NAME|FILE]
//!     [--robot NAME|FILE] [--extend BASE.mtm]
//! ```
//! With `--extend`, the model of a set whose first inputs are the base model's set is made
//! from the base model by rolling out only the added inputs (seconds instead of minutes):
//! `--inputs table1_evolved --extend crates/mtran/data/nine_module_table1.mtm` made the shipped
//! `nine_module_table1_evolved.mtm`.
//! Without a scenario: the built-in nine-module robot with Table I, the default physics and
//! `dt = 2 s` (the model shipped as `crates/mtran/data/nine_module_table1.mtm`). The file is
//! written to `--out`, by default `models/<key>.mtm`, where `plan` looks for it. Exit code 0:
//! built; 2: bad input or the build failed.

use clap::Parser;
use mtran::cli::{BuildBar, CtrlC, fail};
use mtran::model::{MotionModel, build_model, extend_model};
use mtran::scenario::InputSource;
use mtran::{Scenario, System};
use std::path::PathBuf;
use std::process::ExitCode;

/// Build the motion model the model planner searches on.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// A scenario file (RON): its robot, input set, physics and planner dt. Default: the
    /// built-in nine-module robot with Table I.
    scenario: Option<PathBuf>,
    /// Output file (default `models/<key>.mtm`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// The input set to use instead of the scenario's: `table1`, `evolved` or an input set
    /// file.
    #[arg(long, value_name = "NAME|FILE")]
    inputs: Option<String>,
    /// The robot to build for instead of the scenario's: a built-in robot's name or a robot
    /// description file (with its own default input set unless `--inputs` names one).
    #[arg(long, value_name = "NAME|FILE")]
    robot: Option<String>,
    /// A model of the first inputs of the set (same robot, physics and dt) to extend: only
    /// the added inputs are rolled out.
    #[arg(long, value_name = "BASE.mtm")]
    extend: Option<PathBuf>,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let mut scenario = match &args.scenario {
        Some(p) => match Scenario::load(p) {
            Ok(s) => s,
            Err(e) => return fail(e),
        },
        None => Scenario::builtin_default(),
    };
    if let Some(r) = &args.robot {
        let robot = mtran::RobotSource::from_arg(r);
        if robot != scenario.robot {
            scenario.inputs = None;
        }
        scenario.robot = robot;
    }
    if let Some(i) = &args.inputs {
        scenario.inputs = Some(InputSource::from_arg(i));
    }
    let system = match System::new(scenario) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let key = system.model_key();
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("models").join(MotionModel::file_name(key)));
    let ctrl_c = CtrlC::install();
    eprintln!("building the motion model {key}: {} inputs", system.inputs.len());
    let bar = BuildBar::new("{bar:40} {pos}/{len} entries  {elapsed_precise} (eta {eta})");
    let show = |p: mtran::model::BuildProgress| bar.show(p);
    let (robot, physics, dt) = (system.sim.robot(), *system.sim.config(), system.scenario.planner.dt);
    let stop = || ctrl_c.cancelled();
    let model = match &args.extend {
        Some(base) => match MotionModel::read(base) {
            Ok(base) => extend_model(&base, robot, &system.inputs, physics, dt, args.threads, &show, &stop),
            Err(e) => Err(e),
        },
        None => build_model(robot, &system.inputs, physics, dt, args.threads, &show, &stop),
    };
    bar.finish();
    let model = match model {
        Ok(m) => m,
        Err(e) => return fail(e),
    };
    if let Err(e) = model.write(&out) {
        return fail(e);
    }
    let size = std::fs::metadata(&out).map(|m| m.len()).unwrap_or(0);
    eprintln!(
        "model {key}: {} contexts x {} inputs, {} rollouts in {:.0} s; {} bytes written to {}",
        model.situations.len(),
        model.inputs,
        model.build_rollouts,
        model.build_seconds,
        size,
        out.display()
    );
    ExitCode::SUCCESS
}
