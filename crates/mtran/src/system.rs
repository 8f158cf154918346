//! The M-TRAN planning system: the planner of `mtran-rrt` over the physics of `mtran-sim` and
//! the input set of a scenario, from the settled start through the plan to its replay.

use crate::error::ScenarioError;
use crate::glb::RECORD_RATE_HZ;
use crate::model::{BuildProgress, MotionModel, build_model};
use crate::overrides::Overrides;
use crate::replay::{Replay, UnderStep};
use crate::scenario::Scenario;
use mtran_core::params::CoherentParams;
use mtran_rrt::{
    Events, Outcome, Planner, PlannerData, PlannerKind, PlannerSettings, PoseGoal, Progress, Se2Bounds, Solution,
    Termination,
};
use mtran_sim::{Invalid, Obstacle, Pose2, RolloutOptions, SimState, Simulator};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// A node of the M-TRAN planning tree: the exact simulation state and the pose it has.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Node {
    /// The simulation state.
    pub state: SimState,
    /// Module 1's pose in it.
    pub pose: Pose2,
}

/// Everything needed to plan one scenario: the simulator, the inputs, the planner's
/// geometry. Build it with [`System::new`].
pub struct System {
    /// The scenario.
    pub scenario: Scenario,
    /// The simulator (robot, obstacles, bounds).
    pub sim: Simulator,
    /// The input set, enumerated.
    pub inputs: Vec<CoherentParams>,
    /// Bounds and metric of the planner.
    pub space: Se2Bounds,
    /// The goal region.
    pub goal: PoseGoal,
}

/// Where [`System::start`] settles the robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start<'a> {
    /// At the scenario's start pose.
    Scenario,
    /// Where a run with these settings plans from ([`System::start_pose`]): the scenario's
    /// start, moved by the seed for the model planner.
    Seeded(&'a PlannerSettings),
    /// At `(x, y, theta)`: u, u, degrees.
    At(f64, f64, f64),
}

/// How far the seed moves the model planner's start, u ([`System::start_pose`]).
pub const START_JITTER: f64 = 0.5;

/// How far the seed turns the model planner's start, degrees.
pub const START_JITTER_DEG: f64 = 10.0;

/// Seconds of settling before planning starts.
pub const SETTLE_SECONDS: f64 = 1.0;

impl System {
    /// Validates the scenario and builds the simulator.
    pub fn new(scenario: Scenario) -> Result<Self, ScenarioError> {
        scenario.validate()?;
        let robot = scenario.robot()?;
        let set = scenario.input_set(&robot)?;
        let sim = Simulator::new(robot, scenario.physics, scenario.obstacles.clone(), Some(scenario.bounds))?;
        let p = &scenario.planner;
        let space =
            Se2Bounds::new(scenario.bounds.min, scenario.bounds.max, p.rrt.position_weight, p.rrt.heading_weight);
        let goal = scenario.goal.region();
        Ok(Self { inputs: set.iter().collect(), scenario, sim, space, goal })
    }

    /// The key of this scenario's motion model: its robot, input set, physics and `dt`.
    pub fn model_key(&self) -> crate::model::ModelKey {
        crate::model::ModelKey::of(self.sim.robot(), &self.inputs, self.sim.config(), self.scenario.planner.dt)
    }

    /// The scenario's planner settings with `overrides` in place, checked
    /// ([`PlannerSettings::validate`]).
    pub fn settings(&self, overrides: &Overrides) -> Result<PlannerSettings, ScenarioError> {
        let settings = overrides.apply(&self.scenario.planner);
        settings.validate()?;
        Ok(settings)
    }

    /// The settled start node at `at` ([`Start`]): the robot placed there and left to come to
    /// rest for [`SETTLE_SECONDS`] under its hold input; an error if the pose is outside the
    /// bounds or the robot touches an obstacle, leaves the bounds or does not come to rest.
    pub fn start(&self, at: Start<'_>) -> Result<Node, ScenarioError> {
        let (x, y, theta) = match at {
            Start::Scenario => self.scenario.start,
            Start::Seeded(settings) => self.start_pose(settings),
            Start::At(x, y, theta) => (x, y, theta),
        };
        let bad = |why| ScenarioError::BadStart { x, y, theta, why };
        if !self.scenario.bounds.contains(x, y) {
            return Err(bad("outside the bounds"));
        }
        let s0 = self.sim.initial_state(Pose2 { x, y, theta_deg: theta })?;
        let r = self.sim.rollout(&s0, &self.sim.robot().hold_params(), SETTLE_SECONDS, &RolloutOptions::default())?;
        match r.invalid {
            Some(Invalid::Collision { .. }) => return Err(bad("the robot touches an obstacle there")),
            Some(Invalid::OutOfBounds) => return Err(bad("the robot leaves the bounds while settling")),
            Some(_) => return Err(bad("the robot does not come to rest there")),
            None => {}
        }
        let pose = r.final_pose();
        let mut state = r.end;
        state.time = 0.0;
        Ok(Node { state, pose })
    }

    /// The start pose a run with `settings` plans from: the scenario's, or for the model
    /// planner (whose search is deterministic) the scenario's moved by the seed, uniformly
    /// within [`START_JITTER`] u and [`START_JITTER_DEG`] degrees, so that each seed is a
    /// problem of its own.
    pub fn start_pose(&self, settings: &PlannerSettings) -> (f64, f64, f64) {
        let (x, y, theta) = self.scenario.start;
        if settings.kind != PlannerKind::Model {
            return (x, y, theta);
        }
        let mut rng = ChaCha8Rng::seed_from_u64(settings.termination.seed ^ 0x5354_4152_5421);
        let (u, a, t): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
        let r = START_JITTER * u.sqrt();
        let a = a * std::f64::consts::TAU;
        (x + r * a.cos(), y + r * a.sin(), theta + START_JITTER_DEG * (2.0 * t - 1.0))
    }

    /// The limits of `settings` as one termination condition for a run started at `t0`: its
    /// deadline and iteration limit, and the cancel flag of `overrides`.
    pub fn termination(&self, settings: &PlannerSettings, overrides: &Overrides, t0: Instant) -> Termination {
        let term = settings.termination(settings.deadline(t0));
        match &overrides.cancel {
            Some(c) => term.or_cancel(c.clone()),
            None => term,
        }
    }

    /// One propagation of the planner: a rollout of `input` from `node` for `dt`. With
    /// `stop`, it stops at the first physics step at which `stop()` is true (a cancel flag, a
    /// deadline or both); the outcome is then invalid, so the planner drops it.
    pub fn propagate(
        &self,
        node: &Node,
        input: &CoherentParams,
        dt: f64,
        stop: Option<&dyn Fn() -> bool>,
    ) -> Outcome<Node> {
        let options = RolloutOptions { stop, ..Default::default() };
        match self.sim.rollout(&node.state, input, dt, &options) {
            Ok(r) => {
                let valid = r.is_valid();
                let pose = r.final_pose();
                Outcome { state: Node { state: r.end, pose }, valid }
            }
            Err(_) => Outcome { state: node.clone(), valid: false },
        }
    }

    /// Plans with the scenario's settings, overridden by `overrides` (seed, threads, limits
    /// and a cancel flag); `progress` is called after every iteration. The states are
    /// [`Node`]s, the propagator is a rollout, and the input model's context is
    /// [`crate::StanceLabel`]. The time limit and the cancel flag hold within one physics step:
    /// every rollout stops at the first step past the deadline or after the flag is set, and
    /// the planner discards the batch it cut short.
    pub fn plan(
        &self,
        start: Node,
        overrides: &Overrides,
        progress: &mut (dyn FnMut(&Progress) + Send),
    ) -> Result<(Solution, PlannerData<Node>), ScenarioError> {
        let settings = self.settings(overrides)?;
        let mut rrt = crate::planners::RrtPlanner { system: self, settings };
        let planned =
            rrt.solve(start, &self.termination(&settings, overrides, Instant::now()), &mut Events::progress(progress));
        Ok((planned.solution, planned.data))
    }

    /// The motion model of this scenario ([`System::model_key`]): a shipped one when the
    /// key is its key (Table I's or the evolved set's); else `<model_dir>/<key>.mtm` (read, and refused if stale); else, when
    /// `overrides.build_model` allows, built ([`build_model`], on all cores; `progress`
    /// follows it) and saved there; else [`crate::model::ModelError::Missing`]. A build stops
    /// within one physics step of `overrides.cancel` ([`crate::model::ModelError::Cancelled`])
    /// or of `deadline` ([`crate::model::ModelError::OutOfTime`]), and then writes nothing.
    pub fn motion_model(
        &self,
        overrides: &Overrides,
        deadline: Option<Instant>,
        progress: &(dyn Fn(BuildProgress) + Sync),
    ) -> Result<MotionModel, ScenarioError> {
        let key = self.model_key();
        let dt = self.scenario.planner.dt;
        if let Some(m) = MotionModel::builtin_for(key)? {
            m.check_fits(&self.inputs, dt, std::path::Path::new("<built-in model>"))?;
            return Ok(m);
        }
        let dir = overrides.model_dir.clone().unwrap_or_else(|| "models".into());
        let path = dir.join(MotionModel::file_name(key));
        if path.exists() {
            let m = MotionModel::read_for(&path, key)?;
            m.check_fits(&self.inputs, dt, &path)?;
            return Ok(m);
        }
        if !overrides.build_model {
            return Err(crate::model::ModelError::Missing(key).into());
        }
        let cancel = overrides.cancel.as_deref();
        let late = || deadline.is_some_and(|d| Instant::now() >= d);
        let stop = || cancel.is_some_and(|c| c.load(Ordering::Relaxed)) || late();
        let seen = std::sync::Mutex::new(BuildProgress { done: 0, total: 0 });
        let track = |p: BuildProgress| {
            if let Ok(mut s) = seen.lock() {
                *s = BuildProgress { done: s.done.max(p.done), total: p.total };
            }
            progress(p)
        };
        let built = build_model(self.sim.robot(), &self.inputs, *self.sim.config(), dt, 0, &track, &stop);
        let m = match built {
            Err(crate::model::ModelError::Cancelled)
                if late() && !cancel.is_some_and(|c| c.load(Ordering::Relaxed)) =>
            {
                let p = seen.into_inner().unwrap_or_else(|e| e.into_inner());
                let seconds = self
                    .settings(overrides)
                    .map_or(self.scenario.planner.termination.time_limit, |s| s.termination.time_limit);
                return Err(crate::model::ModelError::OutOfTime { seconds, done: p.done, total: p.total }.into());
            }
            r => r?,
        };
        m.write(&path)?;
        Ok(m)
    }

    /// Replays a path's inputs from the start node, chaining rollouts as the planner did and
    /// recording every body's pose at [`RECORD_RATE_HZ`]. `inputs` may come as they are found
    /// (for example from a channel, while the path is still being planned). With `cancel`, it
    /// stops soon after the flag is set (within one physics step): the rest of the inputs are
    /// taken and dropped, and the replay is marked cancelled and does not confirm the path
    /// ([`Replay::confirms`]).
    pub fn replay(&self, start: &Node, inputs: impl IntoIterator<Item = usize>, cancel: Option<&AtomicBool>) -> Replay {
        let mut state = start.state.clone();
        let mut collisions = 0;
        let mut pose = start.pose;
        let mut steps = Vec::new();
        let mut cancelled = false;
        let stop = || cancel.is_some_and(|c| c.load(Ordering::Relaxed));
        for i in inputs {
            if cancelled {
                continue;
            }
            let options = RolloutOptions::until(&stop).recording(RECORD_RATE_HZ);
            match self.sim.rollout(&state, &self.inputs[i], self.scenario.planner.dt, &options) {
                Err(mtran_sim::SimError::Cancelled) => cancelled = true,
                Ok(r) => {
                    if !r.is_valid() {
                        collisions += 1;
                    }
                    pose = r.final_pose();
                    state = r.end.clone();
                    steps.push(r);
                }
                Err(_) => collisions += 1,
            }
        }
        Replay {
            reached_goal: !cancelled && self.goal.contains(pose.x, pose.y, pose.theta_deg),
            collisions,
            final_pose: [pose.x, pose.y, pose.theta_deg],
            cancelled,
            steps,
        }
    }

    /// The steps of a replayed path (`inputs` in order) that have the robot under an overhead
    /// obstacle, with their stance: [`Replay::steps_under_overhead`] with this scenario's
    /// obstacles and inputs.
    pub fn steps_under_overhead(&self, replay: &Replay, inputs: &[usize]) -> Vec<UnderStep> {
        replay.steps_under_overhead(&self.scenario.obstacles, &self.inputs, inputs)
    }

    /// The obstacles whose underside is above the ground: the robot may pass under them.
    pub fn overhead_obstacles(&self) -> Vec<&Obstacle> {
        self.scenario.obstacles.iter().filter(|o| o.is_overhead()).collect()
    }

    /// The centres of the robot's blocks in `node` as seen from Module 1: `[forward, left]` in
    /// Module 1's ground frame (along its heading), u. Empty if the physics cannot say.
    pub fn block_offsets(&self, node: &Node) -> Vec<[f64; 2]> {
        let Ok(f) = self.sim.frame_of(&node.state) else {
            return Vec::new();
        };
        f.blocks.iter().map(|b| node.pose.to_local(b[0], b[1])).collect()
    }
}
