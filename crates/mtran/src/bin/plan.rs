//! `plan`: plan a scenario: by default on the motion model, each step confirmed in physics;
//! with `planner: (kind: Rrt)` by the paper's kinodynamic RRT over the physics.
//!
//! ```text
//! cargo run --release --bin plan -- SCENARIO [--out DIR] [--model-dir DIR] [--build-model]
//!                                            [--robot NAME|FILE] [--inputs table1|evolved|FILE]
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
//!
//! A scenario that offers several structures (`robots: [...]`) is planned for each one, side
//! by side; the solved and confirmed plan of the shortest duration is written (each
//! structure's own run under `structures/NAME/`), and `plan.json`'s `structures` says for
//! each whether it solved, its path's duration and its planning time. Only when no offered
//! structure can start (an unreachable goal, a missing model) is the run refused.

use clap::{CommandFactory, FromArgMatches, Parser};
use indicatif::{ProgressBar, ProgressStyle};
use mtran::cli::{BuildBar, CtrlC, fail, interrupted};
use mtran::mtran_rrt::{PlannerSettings, PlannerStatus};
use mtran::scenario::{InputSource, RobotSource};
use mtran::{Overrides, PlanRun, Scenario, Start, System};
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
    /// The robot to plan for instead of the scenario's (or its `robots`): a built-in robot's
    /// name or a robot description file; its own default input set unless `--inputs` names
    /// one (or it is the scenario's robot).
    #[arg(long, value_name = "NAME|FILE")]
    robot: Option<String>,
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
    let scenario = match load(&args) {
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
    let out = args.out.clone().unwrap_or_else(|| Path::new("out").join(&scenario.name));
    if scenario.reconfigure {
        return reshape(&scenario, &overrides, &out, &ctrl_c);
    }
    let structures = scenario.structures();
    if structures.len() == 1 {
        return match plan_one(structures[0].clone(), &overrides, true) {
            Ok((system, run)) => finish(&system, &run, &out, None),
            Err(e) if ctrl_c.cancelled() => interrupted(e),
            Err(e) => fail(e),
        };
    }
    choose(structures, &overrides, &out, &ctrl_c)
}

/// Plans one structure: its system, settings, planner (its model built if `--build-model`
/// allows) and seeded start, with a status line if `status`.
fn plan_one(scenario: Scenario, overrides: &Overrides, status: bool) -> Result<(System, PlanRun), String> {
    let system = System::new(scenario).map_err(|e| e.to_string())?;
    // The overrides are checked with the scenario's own settings, before the robot settles.
    let settings = system.settings(overrides).map_err(|e| e.to_string())?;
    // The planner (for the model planner, its motion model, built here if it is missing and
    // `--build-model` allows: the time limit counts from now, the build included).
    let t0 = Instant::now();
    let bar = BuildBar::new("building the motion model {bar:40} {pos}/{len} entries (eta {eta})");
    let planner = system.planner(&settings, overrides, t0, &|p| bar.show(p));
    bar.finish();
    let planner = planner.map_err(|e| e.to_string())?;
    let start = system.start(Start::Seeded(&settings)).map_err(|e| e.to_string())?;
    announce(&system, planner.name(), &start);
    let run = if status {
        plan_with_status_line(&system, planner, start, settings, overrides, t0)
    } else {
        system.run_with(planner, start, settings, overrides, t0, &mut |_| {})
    };
    Ok((system, run))
}

/// Writes a run, prints its summary and gives its exit code; `structures` is added to
/// `plan.json` when the run was chosen among several.
fn finish(system: &System, run: &PlanRun, out: &Path, structures: Option<serde_json::Value>) -> ExitCode {
    if let Err(e) = run.write(system, out) {
        return fail(format!("cannot write {}: {e}", out.display()));
    }
    if let Some(v) = structures {
        let path = out.join("plan.json");
        let added =
            std::fs::read_to_string(&path).ok().and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
        if let Some(mut plan) = added {
            plan["structures"] = v;
            let text = serde_json::to_string_pretty(&plan).expect("plain data");
            if let Err(e) = std::fs::write(&path, text) {
                return fail(format!("cannot write {}: {e}", path.display()));
            }
        }
    }
    summarise(system, run, out);
    match run.solution.status {
        _ if run.solved() => ExitCode::SUCCESS,
        PlannerStatus::Stuck { .. } => ExitCode::from(STUCK),
        _ => ExitCode::from(1),
    }
}

/// Plans every offered structure side by side, writes each under `structures/NAME/` and the
/// solved, confirmed one of the shortest path duration (the first offered among equals; if
/// none solved, the one whose path ended nearest the goal) as the run's result.
fn choose(structures: Vec<Scenario>, overrides: &Overrides, out: &Path, ctrl_c: &CtrlC) -> ExitCode {
    let names = structure_names(&structures);
    let runs: Vec<Result<(System, PlanRun), String>> = std::thread::scope(|scope| {
        let handles: Vec<_> =
            structures.into_iter().map(|s| scope.spawn(move || plan_one(s, overrides, false))).collect();
        handles.into_iter().map(|h| h.join().unwrap_or_else(|_| Err("the planner panicked".into()))).collect()
    });
    let mut rows = Vec::new();
    // Solved ones first, by path duration; then the others, by how near the goal they ended.
    let mut best: Option<(usize, (bool, f64))> = None;
    for (k, r) in runs.iter().enumerate() {
        let row = match r {
            Ok((system, run)) => {
                let name = system.sim.robot().name().to_string();
                let _ = run.write(system, &out.join("structures").join(&name));
                let seconds = run.path_inputs().len() as f64 * system.scenario.planner.dt;
                let key = match run.solution.status {
                    _ if run.solved() => (false, seconds),
                    PlannerStatus::Approximate { distance } | PlannerStatus::Stuck { distance } => (true, distance),
                    // Planned to the goal but not confirmed by the replay: near it on the plan.
                    PlannerStatus::Exact => (true, 0.0),
                    _ => (true, f64::INFINITY),
                };
                if best.is_none_or(|(_, b)| key.0.cmp(&b.0).then(key.1.total_cmp(&b.1)).is_lt()) {
                    best = Some((k, key));
                }
                serde_json::json!({
                    "robot": name,
                    "inputs": system.inputs.len(),
                    "status": run.solution.status.name(),
                    "solved": run.solved(),
                    "path_steps": run.path_inputs().len(),
                    "path_seconds": seconds,
                    "planning_seconds": run.solution.elapsed.as_secs_f64(),
                    "reason": run.solution.reason,
                })
            }
            Err(e) => serde_json::json!({ "robot": names[k], "error": e }),
        };
        eprintln!("structure {k}: {row}");
        rows.push(row);
    }
    let Some((k, _)) = best else {
        let why: Vec<String> = runs.iter().filter_map(|r| r.as_ref().err().cloned()).collect();
        return if ctrl_c.cancelled() {
            interrupted(why.join("; "))
        } else {
            fail(format!("no offered structure can plan this scenario: {}", why.join("; ")))
        };
    };
    let (system, run) = runs[k].as_ref().expect("the chosen one ran");
    if run.solved() {
        eprintln!("chosen: {} (structure {k})", system.sim.robot().name());
    } else {
        eprintln!("none solved; nearest the goal: {} (structure {k})", system.sim.robot().name());
    }
    let mut v = serde_json::Value::Array(rows);
    for (i, row) in v.as_array_mut().expect("an array").iter_mut().enumerate() {
        row["chosen"] = serde_json::Value::Bool(i == k);
    }
    finish(system, run, out, Some(v))
}

/// The robot's name of each offered structure, for plan.json's rows (a robot that did not
/// load is named so: its row's error says why).
fn structure_names(structures: &[Scenario]) -> Vec<String> {
    structures.iter().map(|s| s.robot().map_or_else(|_| "(not loaded)".to_string(), |r| r.name().to_string())).collect()
}

/// Plans a scenario whose robot may change its shape ([`mtran::reshape`]): the first
/// structure alone and each change of shape side by side; writes the solved plan of the
/// shortest duration (or, if none solved, the plan that ended nearest the goal; after Ctrl-C
/// during a change, what that change confirmed; if no plan ran to its end, what the one that
/// got furthest confirmed) with `plan.json`'s `tried` saying what else was planned.
fn reshape(scenario: &Scenario, overrides: &Overrides, out: &Path, ctrl_c: &CtrlC) -> ExitCode {
    use mtran::reshape::{Chosen, plan_changing_shape};
    let t0 = Instant::now();
    let names = structure_names(&scenario.structures());
    let tried = match plan_changing_shape(scenario, overrides) {
        Ok(t) => t,
        Err(e) if ctrl_c.cancelled() => return interrupted(e),
        Err(e) => return fail(e),
    };
    let rows = tried.rows(&names);
    for (k, row) in rows.as_array().into_iter().flatten().enumerate() {
        eprintln!("plan {k}: {row}");
    }
    // Nothing solved: the plan that ended nearest the goal, the structure alone or a change;
    // after Ctrl-C, a change stopped midway is written instead (what it confirmed).
    let distance = |pose: [f64; 3], goal: [f64; 2]| (pose[0] - goal[0]).hypot(pose[1] - goal[1]);
    let alone_end =
        tried.alone.as_ref().ok().map(|l| (Chosen::Alone, distance(l.run.replay.final_pose, l.system.goal.position)));
    let changes_end = tried.changes.iter().enumerate().filter_map(|(k, c)| {
        let p = c.2.as_ref().ok()?;
        Some((Chosen::Change(k), distance(p.after.run.replay.final_pose, p.after.system.goal.position)))
    });
    let nearest = alone_end.into_iter().chain(changes_end).min_by(|a, b| a.1.total_cmp(&b.1)).map(|n| n.0);
    let stopped_midway =
        ctrl_c.cancelled() && tried.changes.iter().any(|c| c.2.as_ref().is_err_and(|f| f.change.is_some()));
    let pick = tried.chosen().or(if stopped_midway { None } else { nearest });
    match pick {
        None => {
            // Nothing planned to its end: what was confirmed of the plan that got furthest
            // (one stopped during its change) is written, if anything was.
            let begun = |f: &&mtran::reshape::Failed| f.before.is_some() || f.change.is_some();
            let cut =
                tried.changes.iter().filter_map(|c| c.2.as_ref().err()).filter(begun).max_by_key(|f| f.progress());
            if let Some(f) = cut {
                if let Err(e) = f.write(out, &scenario.name, rows) {
                    return fail(format!("cannot write {}: {e}", out.display()));
                }
                eprintln!("not finished: {}; what was confirmed is written to {}", f.why, out.display());
                return if ctrl_c.cancelled() {
                    interrupted("stopped during a change of shape")
                } else {
                    ExitCode::from(1)
                };
            }
            let why: Vec<String> = std::iter::once(tried.alone.as_ref().err().cloned())
                .chain(tried.changes.iter().map(|c| c.2.as_ref().err().map(|f| f.why.clone())))
                .flatten()
                .collect();
            if ctrl_c.cancelled() {
                return interrupted(why.join("; "));
            }
            let limit = overrides.apply(&scenario.planner).termination.time_limit;
            if t0.elapsed().as_secs_f64() >= limit {
                eprintln!("not solved within the time limit ({limit} s), nothing confirmed: {}", why.join("; "));
                return ExitCode::from(1);
            }
            fail(format!("no plan for this scenario: {}", why.join("; ")))
        }
        Some(Chosen::Alone) => {
            let leg = tried.alone.as_ref().expect("picked because it ran");
            eprintln!("keeps its shape: {}", leg.system.sim.robot().name());
            finish(&leg.system, &leg.run, out, Some(rows))
        }
        Some(Chosen::Change(k)) => match tried.changes[k].2.as_ref() {
            Ok(p) => write_change(p, rows, out, ctrl_c),
            Err(_) => fail("the plan kept did not run"),
        },
    }
}

/// Writes a plan that changes shape, prints its summary and gives its exit code.
fn write_change(p: &mtran::reshape::Reshaped, rows: serde_json::Value, out: &Path, ctrl_c: &CtrlC) -> ExitCode {
    if let Err(e) = p.write(out, rows) {
        return fail(format!("cannot write {}: {e}", out.display()));
    }
    let c = &p.change;
    eprintln!(
        "{}: {} steps as {}, {} to {} in {} motions ({:.1} s, {} bond changes), {} steps as {}; {:.0} s of motion; written to {}",
        if p.solved() { "solved" } else { "not solved" },
        p.before.as_ref().map_or(0, |l| l.run.path_inputs().len()),
        c.from,
        c.from,
        c.to,
        c.motions.len(),
        c.seconds(),
        c.bond_changes(),
        p.after.run.path_inputs().len(),
        c.to,
        p.seconds(),
        out.display()
    );
    if ctrl_c.cancelled() {
        interrupted("stopped; what was confirmed is written")
    } else if p.solved() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

/// The scenario with the command line's robot and input set.
fn load(args: &Args) -> Result<Scenario, mtran::ScenarioError> {
    let mut scenario = Scenario::load(&args.scenario)?;
    if let Some(r) = &args.robot {
        let robot = RobotSource::from_arg(r);
        if robot != scenario.robot {
            scenario.inputs = None;
        }
        scenario.robot = robot;
        scenario.robots.clear();
    }
    if let Some(i) = &args.inputs {
        scenario.inputs = Some(InputSource::from_arg(i));
        for s in &mut scenario.robots {
            s.inputs = Some(InputSource::from_arg(i));
        }
    }
    Ok(scenario)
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
