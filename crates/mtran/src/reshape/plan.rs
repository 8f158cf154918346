//! A plan that changes shape once: locomotion as the scenario's first structure to a place
//! where the change fits ([`Switch`]), the change in physics ([`change_shape`]), locomotion as
//! the new structure to the goal; and the choice among such plans and the plan that keeps
//! its shape ([`plan_changing_shape`]).

use super::change::{Change, ChangeError, Unfinished, change_shape_keeping};
use super::switch::{Sweep, Switch, route_discs, sweep_of, switches};
use crate::error::ScenarioError;
use crate::glb::RECORD_RATE_HZ;
use crate::model::box_world;
use crate::overrides::Overrides;
use crate::reconfig::SearchSettings;
use crate::report::PlanRun;
use crate::scenario::{GoalSpec, Scenario};
use crate::system::{Node, Start, System};
use std::sync::atomic::Ordering;
use std::time::Instant;
use thiserror::Error;

/// One structure's locomotion: its system and its planned, replayed run.
pub struct Leg {
    /// The system it was planned in (its scenario's goal is the leg's own).
    pub system: System,
    /// The run.
    pub run: PlanRun,
}

impl Leg {
    /// Simulated seconds of its path.
    pub fn seconds(&self) -> f64 {
        self.run.path_inputs().len() as f64 * self.system.scenario.planner.dt
    }
}

/// A plan that changes shape once.
pub struct Reshaped {
    /// The scenario's first structure at the scenario's start (the system the change is made in).
    pub home: System,
    /// Where the change was planned.
    pub switch: Switch,
    /// The settled start, in the first structure.
    pub start: Node,
    /// The locomotion to the place of the change (`None`: the change is made at the start).
    pub before: Option<Leg>,
    /// The change, confirmed in physics.
    pub change: Change,
    /// The locomotion from the change to the goal.
    pub after: Leg,
}

impl Reshaped {
    /// Simulated seconds of the whole plan: both legs and the change.
    pub fn seconds(&self) -> f64 {
        self.before.as_ref().map_or(0.0, Leg::seconds) + self.change.seconds() + self.after.seconds()
    }

    /// Solved: the last leg's run solved and confirmed (the one before had to be, to get here).
    pub fn solved(&self) -> bool {
        self.after.run.solved()
    }

    /// Locomotion steps of both legs.
    pub fn path_steps(&self) -> usize {
        self.before.as_ref().map_or(0, |l| l.run.path_inputs().len()) + self.after.run.path_inputs().len()
    }
}

/// Why a plan that changes shape could not be made.
#[derive(Debug, Error)]
pub enum ReshapeError {
    /// The scenario of a leg is not valid, or its planner could not start.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The locomotion before the change did not reach its place.
    #[error("{structure} did not reach the place of the change at ({x:.2}, {y:.2}): {status}")]
    NotReached {
        /// The structure.
        structure: String,
        /// The place.
        x: f64,
        /// The place.
        y: f64,
        /// How its run ended.
        status: String,
    },
    /// The change was not made.
    #[error(transparent)]
    Change(#[from] ChangeError),
}

/// A plan that changes shape that was not made: why, and what of it was confirmed (the
/// locomotion before the change, and what of the change), to be written when nothing better
/// was planned (a stop during the change).
pub struct Failed {
    /// Why.
    pub why: String,
    /// The locomotion to the place of the change, if it was made.
    pub before: Option<Box<Leg>>,
    /// What of the change was confirmed, if it was begun.
    pub change: Option<Box<Unfinished>>,
}

impl std::fmt::Debug for Failed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let steps = self.before.as_ref().map(|l| l.run.path_inputs().len());
        let motions = self.change.as_ref().map(|c| c.motions.len());
        f.debug_struct("Failed")
            .field("why", &self.why)
            .field("steps_before", &steps)
            .field("motions", &motions)
            .finish()
    }
}

impl From<ReshapeError> for Failed {
    fn from(e: ReshapeError) -> Self {
        Failed { why: e.to_string(), before: None, change: None }
    }
}

/// Plans `scenario`'s first structure to `switch`, changes it into structure `to` (an index
/// into [`Scenario::structures`]) by `sweep`'s sequence, each motion planned again where the
/// robot is and confirmed, and plans that structure on to the goal. Every limit of
/// `overrides` holds for the whole plan, counted from `t0`. Where the change is not made
/// (it fails in physics, or a stop or the time limit comes during it), what was confirmed
/// comes back with the reason ([`Failed`]).
pub fn plan_reshaped(
    scenario: &Scenario,
    to: usize,
    switch: Switch,
    sweep: &Sweep,
    overrides: &Overrides,
    t0: Instant,
) -> Result<Reshaped, Failed> {
    let structures = scenario.structures();
    let (first, next) = (structures[0].clone(), structures[to].clone());
    let home = System::new(first.clone()).map_err(ReshapeError::from)?;
    let settings = home.settings(overrides).map_err(ReshapeError::from)?;
    let start = home.start(Start::Seeded(&settings)).map_err(ReshapeError::from)?;
    let deadline = settings.deadline(t0);
    let cancel = overrides.cancel.clone();
    let stop = move || Instant::now() >= deadline || cancel.as_ref().is_some_and(|c| c.load(Ordering::Relaxed));
    let before = if switch.at_start {
        None
    } else {
        let g = switch.goal();
        let goal = GoalSpec {
            pose: (g.position[0], g.position[1], g.heading_deg),
            position_tolerance: g.position_tolerance,
            heading_tolerance_deg: g.heading_tolerance_deg,
        };
        let system = System::new(Scenario { goal, ..first }).map_err(ReshapeError::from)?;
        let planner = system.planner(&settings, overrides, t0, &|_| {}).map_err(ReshapeError::from)?;
        let run = system.run_with(planner, start.clone(), settings, overrides, t0, &mut |_| {});
        if !run.solved() {
            let status = run.solution.reason.clone().unwrap_or_else(|| run.solution.status.name().to_string());
            let structure = system.sim.robot().name().to_string();
            let why = ReshapeError::NotReached { structure, x: g.position[0], y: g.position[1], status }.to_string();
            return Err(Failed { why, before: Some(Box::new(Leg { system, run })), change: None });
        }
        Some(Leg { system, run })
    };
    let state = before.as_ref().and_then(|l| l.run.replay.steps.last()).map_or(&start.state, |r| &r.end);
    let target = System::new(next.clone()).map_err(ReshapeError::from)?;
    let (sequence, search) = (Some(&sweep.sequence), SearchSettings::default());
    let change =
        match change_shape_keeping(&home.sim, state, &target.sim, sequence, &search, Some(RECORD_RATE_HZ), Some(&stop))
        {
            Ok(c) => Change { search_seconds: sweep.search_seconds, ..c },
            Err(u) => return Err(Failed { why: u.why.to_string(), before: before.map(Box::new), change: Some(u) }),
        };
    let pose = change.assemble.final_pose();
    let system =
        System::new(Scenario { start: (pose.x, pose.y, pose.theta_deg), ..next }).map_err(ReshapeError::from)?;
    let settings = system.settings(overrides).map_err(ReshapeError::from)?;
    let mut state = change.end().clone();
    state.time = 0.0;
    let planner = system.planner(&settings, overrides, t0, &|_| {}).map_err(ReshapeError::from)?;
    let run = system.run_with(planner, Node { state, pose }, settings, overrides, t0, &mut |_| {});
    Ok(Reshaped { home, switch, start, before, change, after: Leg { system, run } })
}

/// What [`plan_changing_shape`] tried: the plan that keeps the first structure, and each
/// plan that changes shape, with the structure and place of its change.
pub struct Tried {
    /// The first structure alone.
    pub alone: Result<Leg, String>,
    /// Each change tried: the structure it becomes (index into [`Scenario::structures`]),
    /// where, and how it went.
    pub changes: Vec<(usize, Option<Switch>, Result<Reshaped, Failed>)>,
}

/// Which of [`Tried`] a scenario's plan is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Chosen {
    /// The first structure alone.
    Alone,
    /// The change of this index into [`Tried::changes`].
    Change(usize),
}

impl Tried {
    /// The solved plan of the shortest duration (the plan that keeps its shape among equals);
    /// `None` if none solved.
    pub fn chosen(&self) -> Option<Chosen> {
        let mut best = self.alone.as_ref().ok().filter(|l| l.run.solved()).map(|l| (Chosen::Alone, l.seconds()));
        for (k, (_, _, r)) in self.changes.iter().enumerate() {
            if let Some(p) = r.as_ref().ok().filter(|p| p.solved()) {
                if best.is_none_or(|(_, s)| p.seconds() < s) {
                    best = Some((Chosen::Change(k), p.seconds()));
                }
            }
        }
        best.map(|b| b.0)
    }
}

/// Plans a scenario that allows changes of shape ([`Scenario::reconfigure`]): its first
/// structure alone, and for each other structure with as many modules the change made once
/// in free space ([`sweep_of`]) and then planned at each place it fits on the way
/// ([`switches`]), side by side. The caller keeps [`Tried::chosen`].
pub fn plan_changing_shape(scenario: &Scenario, overrides: &Overrides) -> Result<Tried, ScenarioError> {
    let t0 = Instant::now();
    let structures = scenario.structures();
    check_structures(&structures)?;
    let home = System::new(structures[0].clone())?;
    let settings = home.settings(overrides)?;
    let start = home.start(Start::Seeded(&settings))?;
    let alone = || -> Result<Leg, String> {
        let system = System::new(structures[0].clone()).map_err(|e| e.to_string())?;
        let planner = system.planner(&settings, overrides, t0, &|_| {}).map_err(|e| e.to_string())?;
        let run = system.run_with(planner, start.clone(), settings, overrides, t0, &mut |_| {});
        Ok(Leg { system, run })
    };
    let places = |to: usize| -> Result<(Sweep, Vec<Switch>), String> {
        let target = System::new(structures[to].clone()).map_err(|e| e.to_string())?;
        let discs = |s: &System| route_discs(s, overrides).map_err(|e| e.to_string());
        let (a, b) = (discs(&home)?, discs(&target)?);
        // The search of a sequence stops with the cancel flag and the time limit.
        let (cancel, deadline) = (overrides.cancel.as_deref(), settings.deadline(t0));
        let stop = || Instant::now() >= deadline || cancel.is_some_and(|c| c.load(Ordering::Relaxed));
        let search = SearchSettings::default();
        let sweep = sweep_of(home.sim.robot(), target.sim.robot(), scenario.physics, &search, Some(&stop))
            .map_err(|e| e.to_string())?;
        let world = box_world(&scenario.bounds, &scenario.obstacles);
        let goal = scenario.goal.region();
        let places = switches(&world, &a, &b, &sweep, start.pose, crate::planners::START_CLEARING, &goal);
        Ok((sweep, places))
    };
    // The structure alone runs beside the sweeps and then beside the changes: all of them
    // within the one time limit.
    let others: Vec<usize> = (1..structures.len()).collect();
    let mut changes = Vec::new();
    let mut jobs = Vec::new();
    let (alone, planned) = std::thread::scope(|s| {
        let a = s.spawn(alone);
        for to in others {
            match places(to) {
                Ok((_, places)) if places.is_empty() => {
                    let why = "the change fits nowhere on the way".to_string();
                    changes.push((to, None, Err(Failed { why, before: None, change: None })));
                }
                Ok((sweep, places)) => jobs.extend(places.into_iter().map(|p| (to, p, sweep.clone()))),
                Err(why) => changes.push((to, None, Err(Failed { why, before: None, change: None }))),
            }
        }
        let handles: Vec<_> = jobs
            .iter()
            .map(|(to, p, sweep)| s.spawn(move || plan_reshaped(scenario, *to, *p, sweep, overrides, t0)))
            .collect();
        let join = |h: std::thread::ScopedJoinHandle<'_, Result<Reshaped, Failed>>| {
            h.join().unwrap_or_else(|_| Err(Failed { why: "the planner panicked".into(), before: None, change: None }))
        };
        let planned: Vec<_> = handles.into_iter().map(join).collect();
        (a.join().unwrap_or_else(|_| Err("the planner panicked".into())), planned)
    });
    for ((to, p, _), r) in jobs.into_iter().zip(planned) {
        changes.push((to, Some(p), r));
    }
    Ok(Tried { alone, changes })
}

/// The structures of a scenario that allows changes of shape: at least two, all with as
/// many modules as the first (the one the robot starts as).
fn check_structures(structures: &[Scenario]) -> Result<(), ScenarioError> {
    if structures.len() < 2 {
        return Err(ScenarioError::Reconfigure(
            "a robot that may change its shape needs at least two structures in `robots` (it starts as the first)"
                .into(),
        ));
    }
    let first = structures[0].robot()?;
    for s in &structures[1..] {
        let r = s.robot()?;
        if r.module_count() != first.module_count() {
            return Err(ScenarioError::Reconfigure(format!(
                "{} has {} modules and {} {}: a change of shape keeps the modules, so every structure needs as many as the first",
                first.name(),
                first.module_count(),
                r.name(),
                r.module_count()
            )));
        }
    }
    Ok(())
}
