//! `simulate`: settle a robot (the nine-module one unless `--robot` names another), run one
//! parameter set, report how it moved.
//!
//! ```text
//! cargo run --release --bin simulate -- --list-robots
//! cargo run --release --bin simulate -- --robot caterpillar5 --hold --seconds 5
//! cargo run --release --bin simulate -- --preset fig6 --seconds 20 [--reversed] [--json]
//! cargo run --release --bin simulate -- --params '(alpha: [..6], beta: [..6], phi: [..5], omega: 180)'
//! cargo run --release --bin simulate -- --params my_params.ron
//! cargo run --release --bin simulate -- --preset fig7 --seconds 20 --glb fig7.glb
//! cargo run --release --bin simulate -- --inputs evolved --input 0 --seconds 20
//! cargo run --release --bin simulate -- --inputs scenarios/inputs/table1.ron --input 1505
//! ```
//!
//! `--glb FILE` also writes the motion as an animated glTF binary (the settled start through
//! the end, bodies sampled at 30 Hz; see `mtran::glb`), to watch in Blender or any glTF viewer.

use clap::Parser;
use mtran::cli::fail;
use mtran::glb::{RECORD_RATE_HZ, Surroundings, write_glb};
use mtran::{InputSource, RobotSource};
use mtran_core::params::{CoherentParams, PRESETS};
use mtran_core::robot::Robot;
use mtran_core::source::{from_ron_file, from_ron_str};
use mtran_sim::{Invalid, Pose2, RolloutOptions, SimConfig, Simulator};
use std::path::Path;
use std::process::ExitCode;

/// Settle an M-TRAN robot, run a parameter set, print how it moved.
#[derive(Parser, Debug)]
#[command(name = "simulate", version)]
struct Args {
    /// The robot: a built-in one's name (`--list-robots`) or a robot description file.
    #[arg(long, value_name = "NAME|FILE", default_value = "nine_module")]
    robot: String,
    /// Print the built-in robots' names, one a line, and exit.
    #[arg(long)]
    list_robots: bool,
    /// Run the robot's hold input (every amplitude 0: it keeps its assembled pose).
    #[arg(long, conflicts_with_all = ["preset", "params", "input"])]
    hold: bool,
    /// One of the paper's parameter sets of the nine-module robot: fig5, fig6, fig7, fig8.
    #[arg(long, conflicts_with_all = ["params", "input"])]
    preset: Option<String>,
    /// Explicit parameters: RON text `(alpha: [..], beta: [..], phi: [..], omega: ..)` (degrees)
    /// or the path of a RON file holding it.
    #[arg(long, conflicts_with = "input")]
    params: Option<String>,
    /// Run input N (counted from 0) of the input set `--inputs`.
    #[arg(long, value_name = "N")]
    input: Option<usize>,
    /// The input set of `--input`: `table1` (the default), `evolved` or an input set file.
    #[arg(long, value_name = "NAME|FILE", requires = "input")]
    inputs: Option<String>,
    /// Simulated seconds to run after settling.
    #[arg(long, default_value_t = 20.0)]
    seconds: f64,
    /// Negate every phase difference (runs the gait backwards).
    #[arg(long)]
    reversed: bool,
    /// Print exactly one JSON object.
    #[arg(long)]
    json: bool,
    /// Also write the motion as an animated glTF binary (`.glb`) to this file.
    #[arg(long, value_name = "FILE")]
    glb: Option<std::path::PathBuf>,
}

/// The input of `--input N` and the names of the axes that make it.
fn input(args: &Args, robot: &Robot, n: usize) -> Result<(CoherentParams, Vec<String>), String> {
    let source = InputSource::from_arg(args.inputs.as_deref().unwrap_or("table1"));
    let set = source.input_set(robot).map_err(|e| e.to_string())?;
    match (set.get(n), set.names_of(n)) {
        (Some(p), Some(names)) => Ok((p, names)),
        _ => Err(format!("--input {n}: the input set has {} inputs (0 to {})", set.len(), set.len().saturating_sub(1))),
    }
}

/// The parameters to run, and the input's name where `--input` picks it from a set that
/// names its inputs (the evolved set's "flat forward").
fn params(args: &Args, robot: &Robot) -> Result<(CoherentParams, Option<String>), String> {
    if let Some(n) = args.input {
        return input(args, robot, n).map(|(p, names)| (p, names.last().cloned()));
    }
    if args.hold {
        return Ok((robot.hold_params(), Some("hold".into())));
    }
    let space = robot.space();
    let of_robot = |p: CoherentParams, what: &str| {
        space.adopt(&p).map_err(|e| format!("{what}: {e} (robot `{}` has {space})", robot.name()))
    };
    match (&args.preset, &args.params) {
        (Some(name), _) => {
            let p = CoherentParams::preset(name)
                .ok_or_else(|| format!("unknown preset `{name}` (choose one of {})", PRESETS.join(", ")))?;
            of_robot(p, &format!("--preset {name} is the nine-module robot's")).map(|p| (p, None))
        }
        (None, Some(text)) => {
            let r: Result<CoherentParams, _> =
                if Path::new(text).is_file() { from_ron_file(Path::new(text)) } else { from_ron_str(text, "--params") };
            of_robot(r.map_err(|e| e.to_string())?, "--params").map(|p| (p, None))
        }
        (None, None) => Err("give --preset NAME, --params RON, --input N or --hold".into()),
    }
}

fn main() -> ExitCode {
    let args = Args::parse();
    if args.list_robots {
        Robot::builtin_names().for_each(|n| println!("{n}"));
        return ExitCode::SUCCESS;
    }
    let robot = match RobotSource::from_arg(&args.robot).robot() {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    let (p, name) = match params(&args, &robot) {
        Ok((p, name)) => (if args.reversed { p.reversed() } else { p }, name),
        Err(e) => return fail(e),
    };
    let sim = match Simulator::new(robot, SimConfig::default(), vec![], None) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let wall = std::time::Instant::now();
    let options = match args.glb {
        Some(_) => RolloutOptions::default().recording(RECORD_RATE_HZ),
        None => RolloutOptions::default(),
    };
    let result = sim
        .settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None)
        .and_then(|s| sim.rollout(&s, &p, args.seconds, &options));
    let r = match result {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    let wall_seconds = wall.elapsed().as_secs_f64();
    if let Some(path) = &args.glb {
        let written = write_glb(&sim, &Surroundings::around(&r.bodies, 3.0), &r.bodies)
            .and_then(|bytes| std::fs::write(path, bytes));
        if let Err(e) = written {
            return fail(format!("cannot write {}: {e}", path.display()));
        }
    }
    let (forward, lateral, turn) = r.displacement();
    let out = serde_json::json!({
        "robot": sim.robot().name(),
        "params": p,
        "input": args.input,
        "input_name": name,
        "forward_u": forward,
        "lateral_u": lateral,
        "heading_change_deg": turn,
        "tipped": r.invalid == Some(Invalid::Tipped),
        "invalid": r.invalid,
        "max_height_u": r.max_height,
        "sim_seconds": r.end.time - r.times[0],
        "wall_seconds": wall_seconds,
    });
    if args.json {
        println!("{out}");
    } else {
        if let (Some(n), Some(name)) = (args.input, &name) {
            println!("input               {n} ({name})");
        }
        println!("parameters          {p}");
        println!("forward_u           {forward:.3}");
        println!("lateral_u           {lateral:.3}");
        println!("heading_change_deg  {turn:.2}");
        println!("tipped              {}", r.invalid == Some(Invalid::Tipped));
        println!("invalid             {:?}", r.invalid);
        println!("max_height_u        {:.3}", r.max_height);
        println!("sim_seconds         {:.2}", r.end.time - r.times[0]);
        println!("wall_seconds        {wall_seconds:.3} (including 1 s of settling)");
    }
    ExitCode::SUCCESS
}
