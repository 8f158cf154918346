//! `plan`: plan a scenario: by default on the motion model, each step confirmed in physics;
//! with `planner: (kind: Rrt)` by the paper's kinodynamic RRT over the physics.
//!
//! ```text
//! cargo run --release --bin plan -- SCENARIO [--out DIR] [--model-dir DIR] [--build-model]
//!                                            [--inputs table1|evolved|FILE]
//!                                            [--PARAMETER VALUE ...]
//! ```
//! Every declared planner parameter is a flag (`--seed N`, `--threads N`, `--time-limit S`,
//! `--max-iterations N`, `--kind Rrt`, `--weight W`, ...; `plan --help` lists them with their
//! sections, defaults and ranges), overriding the scenario's `planner` section.
//! Exit code 0: solved and the replay confirmed it; 1: not solved within the limits (the
//! approximate result is still written); 3: stuck, no progress toward the goal for
//! `stuck_steps` executed steps or `stuck_seconds` (the path to the vertex nearest the goal
//! is written, and `plan.json`'s `reason` says why); 2: bad input, or a model `--build-model` asked for
//! could not be built within the time limit; 130: Ctrl-C during a model build (nothing is
//! written). Ctrl-C while planning stops planning and the path found so far is replayed and
//! written; a second Ctrl-C stops the replay as well (the result is written, its replay
//! marked `cancelled`). The time limit counts from the start, a model build included.

use clap::{CommandFactory, FromArgMatches, Parser};
use indicatif::{ProgressBar, ProgressStyle};
use mtran::cli::{BuildBar, CtrlC, fail, interrupted};
use mtran::mtran_rrt::PlannerSettings;
use mtran::scenario::InputSource;
use mtran::{Overrides, Scenario, Start, System};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

/// Exit code of a run that stopped as stuck.
const STUCK: u8 = 3;

/// Plan how an M-TRAN robot reaches the goal of a scenario.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// The scenario file (RON).
    scenario: PathBuf,
    /// Planner parameters given as flags (one per declared parameter, `--seed N`,
    /// `--time-limit S`, `--weight W`, ...: `mtran::overrides::planner_args`).
    #[arg(skip)]
    settings: Overrides,
    /// Output folder (default `out/<scenario name>/`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Where motion models other than the built-in one are kept (default `models`).
    #[arg(long)]
    model_dir: Option<PathBuf>,
    /// Build the scenario's motion model if it is missing, within the time limit (a build
    /// takes minutes to tens of minutes: give a long `--time-limit`, or build it once with the
    /// `model` command; the shipped input sets with the built-in robot and default physics
    /// need none).
    #[arg(long)]
    build_model: bool,
    /// The input set to use instead of the scenario's: `table1`, `evolved` or an input set
    /// file.
    #[arg(long, value_name = "NAME|FILE")]
    inputs: Option<String>,
}

fn main() -> ExitCode {
    let matches = Args::command().args(mtran::overrides::planner_args()).get_matches();
    let mut args = match Args::from_arg_matches(&matches) {
        Ok(a) => a,
        Err(e) => e.exit(),
    };
    args.settings = match Overrides::from_matches(&matches) {
        Ok(o) => o,
        Err(e) => return fail(e),
    };
    let system = match load(&args) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    // The first Ctrl-C stops planning, or a model build (the path found so far is still
    // replayed and written); a second one stops the replay too (the result is written,
    // marked cancelled).
    let ctrl_c = CtrlC::install();
    let overrides = Overrides {
        cancel: Some(ctrl_c.cancel.clone()),
        cancel_replay: Some(ctrl_c.again.clone()),
        model_dir: args.model_dir.clone(),
        build_model: args.build_model,
        ..args.settings.clone()
    };
    // The overrides are checked with the scenario's own settings, before the robot settles.
    let settings = match system.settings(&overrides) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    // The planner (for the model planner, its motion model, built here if it is missing and
    // `--build-model` allows: the time limit counts from now, the build included).
    let t0 = Instant::now();
    let bar = BuildBar::new("building the motion model {bar:40} {pos}/{len} entries (eta {eta})");
    let planner = system.planner(&settings, &overrides, t0, &|p| bar.show(p));
    bar.finish();
    let planner = match planner {
        Ok(p) => p,
        Err(e) if ctrl_c.cancelled() => return interrupted(e),
        Err(e) => return fail(e),
    };
    let start = match system.start(Start::Seeded(&settings)) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    announce(&system, planner.name(), &start);
    let run = plan_with_status_line(&system, planner, start, settings, &overrides, t0);
    let out = args.out.unwrap_or_else(|| Path::new("out").join(&system.scenario.name));
    if let Err(e) = run.write(&system, &out) {
        return fail(format!("cannot write {}: {e}", out.display()));
    }
    summarise(&system, &run, &out);
    match run.solution.status {
        _ if run.solved() => ExitCode::SUCCESS,
        mtran::mtran_rrt::PlannerStatus::Stuck { .. } => ExitCode::from(STUCK),
        _ => ExitCode::from(1),
    }
}

/// The scenario with the command line's input set, as a system.
fn load(args: &Args) -> Result<System, mtran::ScenarioError> {
    let mut scenario = Scenario::load(&args.scenario)?;
    if let Some(i) = &args.inputs {
        scenario.inputs = Some(InputSource::from_arg(i));
    }
    System::new(scenario)
}

/// The line that says what is about to be planned.
fn announce(system: &System, planner: &str, start: &mtran::Node) {
    let name = &system.scenario.name;
    let (x, y, t) = (start.pose.x, start.pose.y, start.pose.theta_deg);
    eprintln!("planning {name}: {} inputs, {planner}, start ({x:.2}, {y:.2}, {t:.1})", system.inputs.len());
}

/// Plans and replays with a live status line on a terminal (drawn at most a few times a
/// second; nothing when stderr is not a terminal).
fn plan_with_status_line(
    system: &System,
    planner: Box<dyn mtran::mtran_rrt::Planner<mtran::Node> + '_>,
    start: mtran::Node,
    settings: PlannerSettings,
    overrides: &Overrides,
    t0: Instant,
) -> mtran::PlanRun {
    let bar = ProgressBar::new_spinner();
    bar.set_style(ProgressStyle::with_template("{spinner} {elapsed_precise} {msg}").expect("a valid template"));
    bar.enable_steady_tick(Duration::from_millis(250));
    let run = system.run_with(planner, start, settings, overrides, t0, &mut |p| {
        let rate = p.rollouts as f64 / p.elapsed.as_secs_f64().max(1e-9);
        bar.set_message(format!(
            "iteration {}  nodes {}  best distance {:.2}  rollouts/s {:.1}",
            p.iterations, p.nodes, p.best_distance, rate
        ));
    });
    bar.finish_and_clear();
    run
}

/// The summary lines of a finished run: status, counts, timings, the replay, where it went.
fn summarise(system: &System, run: &mtran::PlanRun, out: &Path) {
    let (sol, replay) = (&run.solution, &run.replay);
    let steps = run.path_inputs().len();
    eprintln!(
        "{}: {} iterations, {} nodes, {} rollouts, {:.1} s wall = {:.1} s planning ({:.1} s of it in rollouts) \
         + {:.1} s replay after planning, path {} steps = {:.0} s simulated",
        sol.status.name(),
        sol.iterations,
        run.data.vertices.len(),
        sol.rollouts,
        run.wall_seconds,
        sol.elapsed.as_secs_f64(),
        sol.propagation_time.as_secs_f64(),
        run.wall_seconds - sol.elapsed.as_secs_f64(),
        steps,
        steps as f64 * system.scenario.planner.dt
    );
    if let Some(reason) = &sol.reason {
        eprintln!("{}: {reason}", sol.status.name());
    }
    if !run.data.counts.is_empty() {
        let counts: Vec<String> = run.data.counts.iter().map(|(n, v)| format!("{n} {v}")).collect();
        eprintln!("{}: {}", run.planner, counts.join(", "));
    }
    eprintln!(
        "replay{}: reached_goal {} collisions {} final pose {:?}; written to {}",
        if replay.cancelled { " (cancelled before its end: the path is not confirmed)" } else { "" },
        replay.reached_goal,
        replay.collisions,
        replay.final_pose,
        out.display()
    );
}
