//! `reconfig`: plan how a robot changes its shape, and confirm it in physics.
//!
//! ```text
//! cargo run --release --bin reconfig -- ROBOT (--to STRUCTURE | --bond CONN,CONN ...)
//!     [--out DIR] [--max-expansions N] [--max-carried K] [--bfs | --weight W] [--assembled]
//!     [--no-confirm]
//! ```
//! `ROBOT` and `STRUCTURE` are built-in robots' names (`simulate --list-robots`) or robot
//! description files; `--bond C1.B.End,C2.A.End`, given once per bond, names the target's
//! bonds instead (connectors `module.block.face`). The robot is settled at the origin (with
//! `--assembled`, its joints then driven to the angles its description is assembled at), the
//! sequence of reconfiguration motions is searched (A*, or breadth-first with `--bfs`) and
//! each motion is confirmed in physics, one after another. Writes `reconfig.json` (the motions
//! as planned and as confirmed: bonds made and released, durations, when and how close each
//! latched), `reconfig.svg` (a panel per confirmed configuration) and, when a motion was
//! confirmed, `structure.ron` (the robot description of the last confirmed configuration, its
//! modules posed where they came to rest: a robot file `learn` and `plan` take) into `--out`
//! (default `out/reconfig`). Exit code 0: found and confirmed; 1: found, but a motion was not
//! confirmed in physics (`reconfig.json` says which and why, with the motions before it);
//! 2: bad input, or no sequence reaches the target within the budget; 130: stopped by
//! Ctrl-C (during the search nothing is written; during the confirmation, what was
//! confirmed).

use clap::Parser;
use mtran::RobotSource;
use mtran::cli::{CtrlC, fail, interrupted};
use mtran::mtran_core::robot::{Bond, Connector, Robot};
use mtran::mtran_sim::{SimConfig, SimError, Simulator};
use mtran::reconfig::{
    ReconfigError, SearchSettings, confirm_prefix, plan_reconfiguration_to, plan_reconfiguration_until, sequence_json,
    sequence_panels, start_state,
};
use mtran::report::sequence_svg;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::Ordering;
use std::time::Instant;

/// Plan a reconfiguration and confirm it in physics.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// The robot: a built-in one's name or a robot description file.
    robot: String,
    /// The structure to become: a built-in robot's name or a description file (any of the
    /// robot's modules may play any of its parts).
    #[arg(long, conflicts_with = "bond")]
    to: Option<String>,
    /// A bond of the target, as two connectors: `C1.B.End,C2.A.End` (once per bond).
    #[arg(long, value_parser = bond)]
    bond: Vec<Bond>,
    /// Output folder.
    #[arg(long, default_value = "out/reconfig")]
    out: PathBuf,
    /// The most configurations the search expands.
    #[arg(long, default_value_t = SearchSettings::default().max_expansions)]
    max_expansions: usize,
    /// The most modules a motion may carry with its free block.
    #[arg(long, default_value_t = SearchSettings::default().max_carried)]
    max_carried: usize,
    /// Breadth-first instead of A*.
    #[arg(long)]
    bfs: bool,
    /// The heuristic's weight: 1 finds a shortest sequence, a larger one a sequence at most
    /// that many times as long, sooner.
    #[arg(long, default_value_t = SearchSettings::default().weight)]
    weight: usize,
    /// Drive the joints to the description's assembled angles before searching.
    #[arg(long)]
    assembled: bool,
    /// Plan only: do not confirm the motions in physics.
    #[arg(long)]
    no_confirm: bool,
}

/// A bond from `CONN,CONN`.
fn bond(s: &str) -> Result<Bond, String> {
    let (a, b) = s.split_once(',').ok_or_else(|| format!("bond `{s}`: two connectors joined by a comma"))?;
    let c = |x: &str| x.trim().parse::<Connector>().map_err(|e| e.to_string());
    Ok(Bond(c(a)?, c(b)?))
}

fn main() -> ExitCode {
    let args = Args::parse();
    let robot = match RobotSource::from_arg(&args.robot).robot() {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    let structure: Option<Robot> = match &args.to {
        Some(t) => match RobotSource::from_arg(t).robot() {
            Ok(r) => Some(r),
            Err(e) => return fail(e),
        },
        None if args.bond.is_empty() => return fail("name the target: --to STRUCTURE or --bond CONN,CONN"),
        None => None,
    };
    let settings = SearchSettings {
        heuristic: !args.bfs,
        weight: args.weight,
        max_expansions: args.max_expansions,
        max_carried: args.max_carried,
        ..SearchSettings::default()
    };
    let ctrl_c = CtrlC::install();
    let stop = || ctrl_c.cancel.load(Ordering::Relaxed);
    let sim = match Simulator::new(robot.clone(), SimConfig::default(), vec![], None) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let start = match start_state(&sim, args.assembled) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let t0 = Instant::now();
    let found = match &structure {
        Some(st) => plan_reconfiguration_to(&sim, &start, st, &settings, Some(&stop)),
        None => plan_reconfiguration_until(&sim, &start, &args.bond, &settings, Some(&stop)),
    };
    let seq = match found {
        Ok(seq) => seq,
        Err(ReconfigError::Physics(SimError::Cancelled)) => return interrupted("stopped; nothing was written"),
        Err(e) => return fail(e),
    };
    let searched = t0.elapsed().as_secs_f64();
    let n = seq.moves.len();
    let plural = |k: usize| if k == 1 { "" } else { "s" };
    let e = seq.expanded;
    eprintln!("found {n} motion{} ({e} configuration{} expanded) in {searched:.1} s", plural(n), plural(e));
    let (motions, why) = if args.no_confirm {
        (Vec::new(), None)
    } else {
        // What was confirmed before a failure or a Ctrl-C is kept.
        let (motions, failed) = confirm_prefix(&sim, &start, &seq, &settings.motion, Some(&stop));
        let why = failed.map(|e| match e {
            ReconfigError::Motion { index, .. } if stop() => {
                format!("stopped by Ctrl-C before motion {} was confirmed", index + 1)
            }
            ReconfigError::Motion { index, source } => format!("motion {}: {source}", index + 1),
            other => other.to_string(),
        });
        (motions, why)
    };
    let code = write(&args, &sim, &start, &robot, &seq, &motions, why.as_deref(), searched);
    if stop() { interrupted("stopped; what was confirmed is written") } else { code }
}

/// Writes `reconfig.json` and `reconfig.svg`, prints what was confirmed and gives the exit code.
#[allow(clippy::too_many_arguments)]
fn write(
    args: &Args,
    sim: &Simulator,
    start: &mtran::mtran_sim::SimState,
    robot: &Robot,
    seq: &mtran::reconfig::Sequence,
    motions: &[mtran::reconfig::Motion],
    why: Option<&str>,
    searched: f64,
) -> ExitCode {
    if let Err(e) = std::fs::create_dir_all(&args.out) {
        return fail(format!("{}: {e}", args.out.display()));
    }
    let mut record = sequence_json(seq, motions);
    record["robot"] = robot.name().into();
    record["target"] = args.to.clone().map_or_else(
        || args.bond.iter().map(|b| format!("{},{}", b.0, b.1)).collect::<Vec<_>>().into(),
        serde_json::Value::from,
    );
    record["search_seconds"] = searched.into();
    record["confirmed"] = (why.is_none() && !args.no_confirm).into();
    record["not_confirmed"] = why.into();
    let json = args.out.join("reconfig.json");
    if let Err(e) = std::fs::write(&json, serde_json::to_string_pretty(&record).expect("plain data")) {
        return fail(format!("{}: {e}", json.display()));
    }
    if !motions.is_empty() {
        let panels = match sequence_panels(sim, start, motions) {
            Ok(p) => p,
            Err(e) => return fail(e),
        };
        let modules: Vec<String> = robot.description().modules.iter().map(|m| m.name.clone()).collect();
        let n = motions.len();
        let title = format!("{}: {n} motion{}, each confirmed in physics", robot.name(), if n == 1 { "" } else { "s" });
        let svg = args.out.join("reconfig.svg");
        if let Err(e) = std::fs::write(&svg, sequence_svg(&title, &panels, &modules)) {
            return fail(format!("{}: {e}", svg.display()));
        }
        if let Some(desc) = motions.last().and_then(|m| m.rollout.end.topology.as_deref()) {
            let ron = args.out.join("structure.ron");
            if let Err(e) = std::fs::write(&ron, desc.to_ron()) {
                return fail(format!("{}: {e}", ron.display()));
            }
        }
    }
    for (i, m) in motions.iter().enumerate() {
        let latch = m.rollout.bond_changes.first();
        let (t, d) = latch.map_or((f64::NAN, f64::NAN), |e| (e.time, e.distance));
        let carrying = if m.carried.is_empty() { String::new() } else { format!(" carrying {}", m.carried.join(", ")) };
        println!("motion {}: {}{carrying}, latched at {t:.2} s, {d:.4} u apart", i + 1, m.module);
    }
    println!("written to {}", args.out.display());
    match why {
        Some(w) => {
            eprintln!("not confirmed in physics: {w}");
            ExitCode::from(1)
        }
        None => ExitCode::SUCCESS,
    }
}
