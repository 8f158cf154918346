//! Learning a coherent structure: find its stances, evolve one input per stance and
//! behaviour, check each against the fine physics step and a long run, write the input set
//! and build its motion model (`learn ROBOT.ron`, Python's `mtran.learn`).
//!
//! The steps, each measured by physics rollouts:
//! 1. **Stances** ([`stances::find_stances`]): every combination of
//!    [`LearnSettings::stance_values`] over the robot's stance groups is held for 3 s after
//!    settling; those that neither tip nor keep moving are told apart by the blocks on the
//!    ground and the reference module's height, and the flat stance (all offsets 0) and up to
//!    [`LearnSettings::stances`]` - 1` more that differ most are kept.
//! 2. **Inputs** ([`evolve::search`]): per stance and [`Behaviour`], CMA-ES over the
//!    amplitudes, the offsets that are not the stance, and the phase differences (`omega`
//!    fixed, 360 deg/s: two oscillations per planner step, so that a held input repeats its
//!    step as the motion model assumes), each candidate scored by
//!    [`LearnSettings::steps`] planner steps from [`LearnSettings::starts`] start states of
//!    the stance ([`evolve::score`]: the behaviour's motion, less the drift and, for a gait
//!    that rears up more than [`LearnSettings::max_rise`] above its stance, the rise;
//!    [`evolve::fitness`]).
//! 3. **Checks**: the best candidates in order until one passes: from
//!    [`LearnSettings::check_starts`] start states the search never saw, it must move at
//!    least [`LearnSettings::min_motion`], at the fine physics step
//!    ([`LearnSettings::fine_dt`]) keep the direction and
//!    [`LearnSettings::fine_share`] of its motion, and a straight one must run
//!    [`LearnSettings::tip_seconds`] without tipping; a behaviour none of whose candidates
//!    pass, or whose motion is below [`LearnSettings::min_motion`], is left out and reported.
//! 4. **Output**: `NAME_learned.ron` (the input set: input `k` is its `k`th alternative,
//!    named `"STANCE BEHAVIOUR"`), `NAME_learned.mtm` (its motion model for the default
//!    physics and 2 s steps; also as `<key>.mtm`, so that `plan --model-dir OUT` finds it)
//!    and `learn.json` (what was found and measured) in the output folder; each finished stance and behaviour is saved at once in `progress/`, so a run
//!    that is stopped resumes where it was (same robot and settings; a run that only adds
//!    behaviours reuses the searches it shares with the run before).
//!
//! Every random choice comes from [`LearnSettings::seed`]; the result does not depend on the
//! number of threads (rollouts are deterministic and the optimiser sees its scores in order).

pub mod evolve;
mod output;
pub mod stances;
mod task;

pub use output::{LearnReport, LearnedInput};

use crate::model::{BuildProgress, ModelError, build_model};
use mtran_core::robot::Robot;
use mtran_sim::{SimConfig, SimError, Simulator};
use serde::{Deserialize, Serialize};
use stances::FoundStance;
use std::path::{Path, PathBuf};
use std::time::Instant;
use task::{Task, learn_one};
use thiserror::Error;

pub use task::TaskResult;

/// What an input is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Behaviour {
    /// Along the heading.
    Forward,
    /// Against it.
    Backward,
    /// Turning left on the spot.
    TurnLeft,
    /// Turning right.
    TurnRight,
    /// Across the heading, to the left.
    SidewaysLeft,
    /// To the right.
    SidewaysRight,
    /// Forward, keeping under [`LearnSettings::low_height`].
    Low,
    /// Forward on a gentle arc to the left, turning about [`LearnSettings::veer_deg`] per
    /// planner step: how a long robot lines itself up with a passage.
    VeerLeft,
    /// The same to the right.
    VeerRight,
    /// Across the heading to the left, keeping under [`LearnSettings::low_height`]: how a
    /// chain that cannot crawl forward low rolls under a tunnel.
    LowSidewaysLeft,
    /// The same to the right.
    LowSidewaysRight,
    /// Turning left where it stands: the turn less [`evolve::SPIN_PENALTY`] per u the
    /// reference moves, for a robot whose turns carry it far (a long chain's swing a body
    /// length), so that it can face the goal's heading once it is there.
    SpinLeft,
    /// The same to the right.
    SpinRight,
}

impl Behaviour {
    /// Every behaviour, in the learned set's order.
    pub const ALL: [Behaviour; 13] = [
        Behaviour::Forward,
        Behaviour::Backward,
        Behaviour::TurnLeft,
        Behaviour::TurnRight,
        Behaviour::SidewaysLeft,
        Behaviour::SidewaysRight,
        Behaviour::VeerLeft,
        Behaviour::VeerRight,
        Behaviour::Low,
        Behaviour::LowSidewaysLeft,
        Behaviour::LowSidewaysRight,
        Behaviour::SpinLeft,
        Behaviour::SpinRight,
    ];

    /// Its name in the learned set: `forward`, `turn_left`, ...
    pub fn name(self) -> &'static str {
        match self {
            Behaviour::Forward => "forward",
            Behaviour::Backward => "backward",
            Behaviour::TurnLeft => "turn_left",
            Behaviour::TurnRight => "turn_right",
            Behaviour::SidewaysLeft => "sideways_left",
            Behaviour::SidewaysRight => "sideways_right",
            Behaviour::Low => "low",
            Behaviour::VeerLeft => "veer_left",
            Behaviour::VeerRight => "veer_right",
            Behaviour::LowSidewaysLeft => "low_sideways_left",
            Behaviour::LowSidewaysRight => "low_sideways_right",
            Behaviour::SpinLeft => "spin_left",
            Behaviour::SpinRight => "spin_right",
        }
    }

    /// Whether it is learned in the first, flattest stance only (the low crawls, the veers
    /// and the spins: one stance's arcs and spins line the robot up, and the flat stance is
    /// the narrowest and lowest).
    pub fn first_stance_only(self) -> bool {
        self.is_low()
            || matches!(self, Behaviour::VeerLeft | Behaviour::VeerRight | Behaviour::SpinLeft | Behaviour::SpinRight)
    }

    /// Whether it is scored and checked on the second of two held steps
    /// ([`evolve::motion_of`]): the low crawls, the veers and the spins, which the planner
    /// holds step after step (under a tunnel, lining up with a passage, turning to the goal's
    /// heading), so that what they do held is what they are kept for.
    pub fn is_held(self) -> bool {
        self.first_stance_only()
    }

    /// Whether it keeps under [`LearnSettings::low_height`]: [`Behaviour::Low`] and the low
    /// sideways crawls.
    pub fn is_low(self) -> bool {
        matches!(self, Behaviour::Low | Behaviour::LowSidewaysLeft | Behaviour::LowSidewaysRight)
    }

    /// The turn per planner step it aims at, degrees (0 for all but the veers).
    pub fn veer(self, settings: &LearnSettings) -> f64 {
        match self {
            Behaviour::VeerLeft => settings.veer_deg,
            Behaviour::VeerRight => -settings.veer_deg,
            _ => 0.0,
        }
    }

    /// Whether it goes straight (checked for [`LearnSettings::tip_seconds`] without tipping).
    pub fn is_straight(self) -> bool {
        !matches!(self, Behaviour::TurnLeft | Behaviour::TurnRight | Behaviour::SpinLeft | Behaviour::SpinRight)
    }

    /// The unit of its motion: `u` or `deg`.
    pub fn unit(self) -> &'static str {
        if self.is_straight() { "u" } else { "deg" }
    }
}

/// What [`learn`] does; every field has a `learn` flag of the same name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LearnSettings {
    /// Seed of every random choice.
    pub seed: u64,
    /// Stances to keep (the flat one and up to this many less one more).
    pub stances: usize,
    /// The offsets tried on every stance group, degrees.
    pub stance_values: Vec<f64>,
    /// The behaviours to evolve in every stance (the low crawls and the veers only in the
    /// flat one, [`Behaviour::first_stance_only`]); by default the first six of
    /// [`Behaviour::ALL`], the veers, the low crawls and the spins on request.
    pub behaviours: Vec<Behaviour>,
    /// Start states per stance that the search scores on.
    pub starts: usize,
    /// Start states per stance, never seen by the search, that the checks and the reported
    /// figures use.
    pub check_starts: usize,
    /// Planner steps per scored rollout.
    pub steps: usize,
    /// Seconds of one planner step.
    pub step_seconds: f64,
    /// CMA-ES generations per stance and behaviour.
    pub generations: usize,
    /// CMA-ES population (0: its default, `4 + 3 ln n`).
    pub popsize: usize,
    /// CMA-ES initial step, as a share of each parameter's range.
    pub sigma: f64,
    /// The oscillators' speed of every input, deg/s.
    pub omega: f64,
    /// The largest amplitude searched, and how far an offset that is not the stance may move
    /// from its hold value, degrees.
    pub max_amplitude: f64,
    /// The height limit of the low crawls ([`Behaviour::is_low`]), u: the score pays 20 u
    /// of motion per u above it, and a candidate that rises more than 0.05 u above it from
    /// a start state the search never saw is refused.
    pub low_height: f64,
    /// The turn per planner step of [`Behaviour::VeerLeft`] and [`Behaviour::VeerRight`],
    /// degrees (the planner's heading cell: one cell per step).
    pub veer_deg: f64,
    /// What each u a spin ([`Behaviour::SpinLeft`], [`Behaviour::SpinRight`]) moves its
    /// reference costs its score, degrees of turn ([`evolve::SPIN_PENALTY`] by default).
    #[serde(default = "default_spin_penalty")]
    pub spin_penalty: f64,
    /// How far a gait's highest point may rise above its stance's at rest before its score
    /// pays for it, u ([`evolve::score`]).
    pub max_rise: f64,
    /// What each u of rise beyond `max_rise` costs the score, u of motion per u.
    pub rise_penalty: f64,

    /// The fine physics step of the check, s.
    pub fine_dt: f64,
    /// The share of its motion an input must keep at the fine step.
    pub fine_share: f64,
    /// Seconds a straight input must run without tipping.
    pub tip_seconds: f64,
    /// Candidates tried against the checks, best first.
    pub candidates: usize,
    /// The least motion per planner step an input must keep (u, or degrees for a turn, each
    /// times 10), else its behaviour is left out.
    pub min_motion: f64,
    /// Worker threads (0: one per core).
    pub threads: usize,
}

/// [`LearnSettings::spin_penalty`] of a report written before the setting existed.
fn default_spin_penalty() -> f64 {
    evolve::SPIN_PENALTY
}

impl Default for LearnSettings {
    fn default() -> Self {
        Self {
            seed: 1,
            stances: 2,
            stance_values: vec![-30.0, 0.0, 30.0],
            behaviours: Behaviour::ALL[..6].to_vec(),
            starts: 2,
            check_starts: 3,
            steps: 1,
            step_seconds: 2.0,
            generations: 25,
            popsize: 0,
            sigma: 0.25,
            omega: 360.0,
            max_amplitude: 30.0,
            low_height: 1.2,
            veer_deg: 10.0,
            spin_penalty: evolve::SPIN_PENALTY,
            max_rise: 1.0,
            rise_penalty: 2.0,
            fine_dt: 1.0 / 1200.0,
            fine_share: 0.75,
            tip_seconds: 20.0,
            candidates: 6,
            min_motion: 0.1,
            threads: 0,
        }
    }
}

/// Why a structure could not be learned.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum LearnError {
    /// The physics failed.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The motion model could not be built or written.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What failed.
        source: std::io::Error,
    },
    /// The robot tips or keeps moving with every stance offset at 0.
    #[error("the robot does not settle with its stance offsets at 0, so it has no flat stance to start from")]
    NoFlatStance,
    /// A stance that settled once no longer gives start states.
    #[error("stance `{0}`: no start states could be walked into it without tipping")]
    StanceLost(String),
    /// The optimiser refused its options.
    #[error("the optimiser: {0}")]
    Optimiser(String),
    /// Nothing passed the checks.
    #[error("no behaviour of any stance passed the checks: nothing to write")]
    NothingLearned,
    /// Stopped by the caller (Ctrl-C); what finished is kept in `progress/`.
    #[error("stopped; what finished is saved and a rerun resumes from it")]
    Cancelled,
    /// Bad settings.
    #[error("{0}")]
    Settings(String),
}

/// What [`learn`] reports as it goes.
#[derive(Clone, Debug)]
pub enum LearnProgress {
    /// The stances are being searched.
    Stances,
    /// One generation of a search finished: searches done and of all, generations done in
    /// this one and of all.
    Generation {
        /// The stance's name and the behaviour.
        task: String,
        /// Searches finished before this one.
        done: usize,
        /// Searches in all.
        total: usize,
    },
    /// The motion model is being built.
    Model(BuildProgress),
}

impl LearnSettings {
    /// Checks the settings: counts at least 1, steps and shares in range.
    pub fn validate(&self) -> Result<(), LearnError> {
        let bad = |what: &str| Err(LearnError::Settings(what.into()));
        if self.stances == 0 || self.starts == 0 || self.check_starts == 0 || self.steps == 0 {
            return bad("stances, starts, check_starts and steps must be at least 1");
        }
        if self.generations == 0 || self.candidates == 0 || self.behaviours.is_empty() || self.stance_values.is_empty()
        {
            return bad("generations, candidates, behaviours and stance_values must not be 0 or empty");
        }
        if !(self.step_seconds > 0.0 && self.step_seconds <= 60.0) {
            return bad("step_seconds must be in (0, 60]");
        }
        if !(self.sigma > 0.0 && self.sigma <= 1.0 && self.fine_share > 0.0 && self.fine_share <= 1.0) {
            return bad("sigma and fine_share must be in (0, 1]");
        }
        if !(self.fine_dt >= 0.0001 && self.fine_dt <= 0.05) {
            return bad("fine_dt must be in [0.0001, 0.05] s");
        }
        if !(self.max_amplitude > 0.0 && self.max_amplitude <= 90.0 && self.omega.is_finite()) {
            return bad("max_amplitude must be in (0, 90] deg and omega finite");
        }
        if !(self.veer_deg > 0.0 && self.veer_deg <= 90.0) {
            return bad("veer_deg must be in (0, 90] deg");
        }
        if !(self.spin_penalty >= 0.0 && self.spin_penalty <= 1000.0) {
            return bad("spin_penalty must be in [0, 1000] deg per u");
        }
        if !(self.low_height > 0.0 && self.low_height <= 100.0) {
            return bad("low_height must be in (0, 100] u");
        }
        if !self.stance_values.iter().all(|v| v.abs() <= 90.0) {
            return bad("stance_values must be in [-90, 90] deg");
        }
        if !(self.max_rise >= 0.0
            && self.max_rise <= 100.0
            && self.rise_penalty >= 0.0
            && self.rise_penalty.is_finite())
        {
            return bad("max_rise must be in [0, 100] u and rise_penalty finite and not negative");
        }
        Ok(())
    }
}

/// The fine-step simulator of the checks: one stabilisation sweep, as the accuracy
/// reference has (`SimConfig::stabilization_iterations`).
fn fine_config(settings: &LearnSettings) -> SimConfig {
    SimConfig { dt: settings.fine_dt, stabilization_iterations: 1, ..SimConfig::default() }
}

/// What every run of [`learn`], [`learn_tasks`] and [`learn_task`] starts from: the
/// simulators, the pool, the report so far, the stances (found, or read back from
/// `progress/`) and the genes of the searches.
struct Begun {
    sim: Simulator,
    fine: Simulator,
    pool: rayon::ThreadPool,
    report: LearnReport,
    stances: Vec<FoundStance>,
    genes: Vec<evolve::Gene>,
}

/// Checks the settings, makes `out/progress` and finds the stances of `robot` (or reads them
/// back).
fn begin(
    robot: &Robot,
    settings: &LearnSettings,
    out: &Path,
    progress: &(dyn Fn(LearnProgress) + Sync),
) -> Result<Begun, LearnError> {
    settings.validate()?;
    let dir = out.join("progress");
    std::fs::create_dir_all(&dir).map_err(|source| LearnError::Io { path: dir.clone(), source })?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(settings.threads)
        .build()
        .map_err(|e| LearnError::Settings(format!("threads: {e}")))?;
    let sim = Simulator::new(robot.clone(), SimConfig::default(), vec![], None)?;
    let fine = Simulator::new(robot.clone(), fine_config(settings), vec![], None)?;
    let mut report = LearnReport::new(robot, settings);
    progress(LearnProgress::Stances);
    let t = Instant::now();
    let ((stances, rollouts), reused) =
        output::cached(out, "stances", &report.fingerprint, || stances::find_stances(&sim, settings))?;
    if reused {
        report.resumed.push("stances".into());
    }
    report.rollouts += rollouts;
    report.seconds.insert("stances".into(), t.elapsed().as_secs_f64());
    let genes = evolve::genes(robot, settings);
    Ok(Begun { sim, fine, pool, report, stances, genes })
}

/// `p`, saved in `progress/KEY.json`, in the robot's own space (its stance groups), with the
/// same values.
fn in_space(
    robot: &Robot,
    p: &mtran_core::params::CoherentParams,
    key: &str,
) -> Result<mtran_core::params::CoherentParams, LearnError> {
    robot
        .space()
        .params(p.alpha(), p.beta(), p.phi(), p.omega())
        .map_err(|e| LearnError::Settings(format!("progress/{key}.json: not an input of this robot: {e}")))
}

/// The searches of a run: each stance with each behaviour (the low crawl and the veers in
/// the first, flattest stance only).
fn tasks_of<'a>(stances: &'a [FoundStance], settings: &'a LearnSettings) -> Vec<Task<'a>> {
    stances
        .iter()
        .enumerate()
        .flat_map(|(k, s)| {
            settings.behaviours.iter().filter(move |b| !b.first_stance_only() || k == 0).map(move |&b| Task {
                stance_index: k,
                stance: s,
                behaviour: b,
            })
        })
        .collect()
}

/// The searches [`learn`] runs for `robot` with `settings`, by the key each is saved under
/// in `out/progress` (`STANCE-BEHAVIOUR`, such as `flat-forward`), after finding the stances
/// (saved there too). With [`learn_task`] the searches can run anywhere (as `mtran.learn`
/// sends them to Ray) and a final [`learn`] with the same settings and `out` finds them all
/// done and writes the set and its model.
pub fn learn_tasks(robot: &Robot, settings: &LearnSettings, out: &Path) -> Result<Vec<String>, LearnError> {
    let begun = begin(robot, settings, out, &|_| {})?;
    Ok(tasks_of(&begun.stances, settings).iter().map(Task::key).collect())
}

/// Runs the one search of [`learn_tasks`] named `key` and saves it in `out/progress`
/// (nothing to do where it is saved already: `Ok(true)`). An unknown key is an error that
/// lists the known ones.
pub fn learn_task(
    robot: &Robot,
    settings: &LearnSettings,
    out: &Path,
    key: &str,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<bool, LearnError> {
    let b = begin(robot, settings, out, &|_| {})?;
    let tasks = tasks_of(&b.stances, settings);
    let Some(task) = tasks.iter().find(|t| t.key() == key) else {
        let known: Vec<String> = tasks.iter().map(Task::key).collect();
        return Err(LearnError::Settings(format!("no search `{key}`; this robot's are {}", known.join(", "))));
    };
    let (_, reused) = output::cached(out, key, &b.report.fingerprint, || {
        learn_one(&b.sim, &b.fine, &b.pool, &b.genes, task, settings, &|| {}, stop)
    })?;
    Ok(reused)
}

/// Learns `robot`: stances, one checked input per stance and behaviour, the input set and its
/// motion model, written into `out` (see the [module docs](self)). `stop` is asked between
/// generations and rollouts of the model build.
pub fn learn(
    robot: Robot,
    settings: &LearnSettings,
    out: &Path,
    progress: &(dyn Fn(LearnProgress) + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<LearnReport, LearnError> {
    let started = Instant::now();
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| LearnError::Io { path, source }
    };
    let Begun { sim, fine, pool, mut report, stances, genes } = begin(&robot, settings, out, progress)?;
    let tasks = tasks_of(&stances, settings);
    let t = Instant::now();
    for (done, task) in tasks.iter().enumerate() {
        if stop() {
            return Err(LearnError::Cancelled);
        }
        let key = task.key();
        let label = format!("{} {}", task.stance.name, task.behaviour.name());
        let tick = || progress(LearnProgress::Generation { task: label.clone(), done, total: tasks.len() });
        let ((mut result, rollouts), reused) = output::cached(out, &key, &report.fingerprint, || {
            learn_one(&sim, &fine, &pool, &genes, task, settings, &tick, stop)
        })?;
        if reused {
            report.resumed.push(key.clone());
            // A saved input comes back with every offset group as its stance: give it the
            // robot's stance groups again, or the model's contexts would split by them.
            result.input = result.input.map(|p| in_space(&robot, &p, &key)).transpose()?;
        }
        report.rollouts += rollouts;
        report.add(task.stance, task.behaviour, result);
    }
    report.stances = stances.clone();
    report.seconds.insert("inputs".into(), t.elapsed().as_secs_f64());
    let inputs: Vec<_> = report.inputs.iter().map(|i| i.params).collect();
    if inputs.is_empty() {
        return Err(LearnError::NothingLearned);
    }
    let set_path = out.join(format!("{}_learned.ron", robot.name()));
    std::fs::write(&set_path, report.input_set_ron()).map_err(io(&set_path))?;
    let t = Instant::now();
    let show = |p: BuildProgress| progress(LearnProgress::Model(p));
    let model =
        build_model(&robot, &inputs, SimConfig::default(), settings.step_seconds, settings.threads, &show, stop)?;
    let model_path = out.join(format!("{}_learned.mtm", robot.name()));
    model.write(&model_path)?;
    // The same file under the name `plan --model-dir OUT` looks for.
    model.write(&out.join(crate::model::MotionModel::file_name(model.key)))?;
    report.model_rollouts = model.build_rollouts;
    report.model_key = model.key.to_string();
    report.rollouts += model.build_rollouts;
    report.seconds.insert("model".into(), t.elapsed().as_secs_f64());
    report.seconds.insert("total".into(), started.elapsed().as_secs_f64());
    let json_path = out.join("learn.json");
    std::fs::write(&json_path, serde_json::to_string_pretty(&report).expect("plain data")).map_err(io(&json_path))?;
    Ok(report)
}
