//! `learn`: learn a coherent structure: its stances, one checked input per stance and
//! behaviour, the input set and its motion model.
//!
//! ```text
//! cargo run --release --bin learn -- ROBOT [--out DIR] [--seed S] [--threads N]
//!     [--generations G] [--stances K] [--behaviours forward,veer_left,...] [--veer-deg D]
//!     [--low-height H]
//!     [--fresh]
//! ```
//! `ROBOT` is a built-in robot's name (`simulate --list-robots`) or a robot description file.
//! Writes `NAME_learned.ron` (the input set), `NAME_learned.mtm` (its motion model, also as
//! `<key>.mtm` for `plan --model-dir DIR`) and
//! `learn.json` (the stances, each input's motion per step from start states the search never
//! saw, at the planner's and the fine physics step, what was left out and why, rollouts and
//! seconds per phase) into `--out` (default `learned/NAME`). A stopped run (Ctrl-C) keeps what
//! finished in `DIR/progress/` and a rerun with the same robot and settings resumes from it
//! (one that only adds behaviours reuses the searches it shares with the run before);
//! `--fresh` forgets it. Exit code 0: learned; 2: bad input or nothing learned; 130: stopped.

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use mtran::RobotSource;
use mtran::cli::{CtrlC, fail, interrupted};
use mtran::learn::{Behaviour, LearnError, LearnProgress, LearnSettings, learn};
use std::path::PathBuf;
use std::process::ExitCode;

/// Learn a coherent structure: stances, inputs, input set and motion model.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// The robot: a built-in one's name or a robot description file.
    robot: String,
    /// Output folder (default `learned/NAME`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Seed of every random choice.
    #[arg(long, default_value_t = LearnSettings::default().seed)]
    seed: u64,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// CMA-ES generations per stance and behaviour.
    #[arg(long, default_value_t = LearnSettings::default().generations)]
    generations: usize,
    /// Stances to keep.
    #[arg(long, default_value_t = LearnSettings::default().stances)]
    stances: usize,
    /// Start states per stance the search scores on.
    #[arg(long, default_value_t = LearnSettings::default().starts)]
    starts: usize,
    /// The behaviours to learn, comma-separated (default: forward, backward, turn_left,
    /// turn_right, sideways_left, sideways_right; also veer_left, veer_right, low,
    /// low_sideways_left, low_sideways_right, spin_left and spin_right).
    #[arg(long, value_delimiter = ',', value_parser = behaviour)]
    behaviours: Option<Vec<Behaviour>>,
    /// The turn per step the veers aim at, degrees.
    #[arg(long, default_value_t = LearnSettings::default().veer_deg)]
    veer_deg: f64,
    /// What each u a spin moves the robot's reference costs its score, degrees of turn.
    #[arg(long, default_value_t = LearnSettings::default().spin_penalty)]
    spin_penalty: f64,
    /// The height the low crawls keep under when held, u (they pass under a tunnel whose
    /// underside is the planner's 0.02 u margin higher).
    #[arg(long, default_value_t = LearnSettings::default().low_height)]
    low_height: f64,
    /// The largest joint amplitude the search tries, and how far an offset that is not the
    /// stance may move from its hold value, degrees (at most 90).
    #[arg(long, default_value_t = LearnSettings::default().max_amplitude)]
    max_amplitude: f64,
    /// How far a gait's highest point may rise above its stance's at rest before its score
    /// pays for it, u.
    #[arg(long, default_value_t = LearnSettings::default().max_rise)]
    max_rise: f64,
    /// Forget saved progress and start again.
    #[arg(long)]
    fresh: bool,
}

/// A behaviour by its name in the learned set.
fn behaviour(name: &str) -> Result<Behaviour, String> {
    Behaviour::ALL.into_iter().find(|b| b.name() == name).ok_or_else(|| {
        let all: Vec<&str> = Behaviour::ALL.iter().map(|b| b.name()).collect();
        format!("unknown behaviour `{name}` (expected one of {})", all.join(", "))
    })
}

fn main() -> ExitCode {
    let args = Args::parse();
    let robot = match RobotSource::from_arg(&args.robot).robot() {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("learned").join(robot.name()));
    let settings = LearnSettings {
        seed: args.seed,
        threads: args.threads,
        generations: args.generations,
        stances: args.stances,
        starts: args.starts,
        behaviours: args.behaviours.clone().unwrap_or_else(|| LearnSettings::default().behaviours),
        veer_deg: args.veer_deg,
        spin_penalty: args.spin_penalty,
        low_height: args.low_height,
        max_amplitude: args.max_amplitude,
        max_rise: args.max_rise,
        ..LearnSettings::default()
    };
    if let Err(e) = settings.validate() {
        return fail(e);
    }
    if args.fresh {
        let _ = std::fs::remove_dir_all(out.join("progress"));
    }
    let ctrl_c = CtrlC::install();
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template("{prefix:>22} {bar:40} {pos}/{len}  {elapsed_precise} (eta {eta})  {msg}")
            .expect("a valid template"),
    );
    let generations = settings.generations as u64;
    let show = |p: LearnProgress| match p {
        LearnProgress::Stances => bar.set_prefix("stances"),
        LearnProgress::Generation { task, done, total } => {
            bar.set_prefix("inputs");
            bar.set_length(total as u64 * generations);
            bar.set_position((done as u64 * generations).max(bar.position()));
            bar.inc(1);
            bar.set_message(task);
        }
        LearnProgress::Model(m) => {
            bar.set_prefix("motion model");
            bar.set_message("");
            bar.set_length(m.total as u64);
            bar.set_position(m.done as u64);
        }
    };
    eprintln!("learning {} ({}) into {}", robot.name(), robot.space(), out.display());
    let result = learn(robot, &settings, &out, &show, &|| ctrl_c.cancelled());
    bar.finish_and_clear();
    let report = match result {
        Ok(r) => r,
        Err(LearnError::Cancelled) => return interrupted(LearnError::Cancelled),
        Err(e) => return fail(e),
    };
    for s in &report.stances {
        eprintln!(
            "stance {:<9} offsets {:?}: reference {:.2} u high, {} blocks on the ground",
            s.name,
            s.offsets,
            s.reference_height,
            s.contacts.len()
        );
    }
    for (k, i) in report.inputs.iter().enumerate() {
        eprintln!(
            "input {k:>2} {:<24} {:>7.2} {} per step ({:.2} at the fine step)",
            i.name,
            i.per_step,
            i.behaviour.unit(),
            i.per_step_fine
        );
    }
    for (name, why) in &report.left_out {
        eprintln!("left out  {name}: {why}");
    }
    eprintln!(
        "{} rollouts ({} for the model) in {:.0} s (stances {:.0} s, inputs {:.0} s, model {:.0} s)",
        report.rollouts,
        report.model_rollouts,
        report.seconds.get("total").copied().unwrap_or(0.0),
        report.seconds.get("stances").copied().unwrap_or(0.0),
        report.seconds.get("inputs").copied().unwrap_or(0.0),
        report.seconds.get("model").copied().unwrap_or(0.0),
    );
    eprintln!(
        "plan with it: plan SCENARIO --robot {robot} --inputs {set} --model-dir {dir}",
        robot = args.robot,
        set = out.join(format!("{}_learned.ron", report.robot)).display(),
        dir = out.display(),
    );
    ExitCode::SUCCESS
}
