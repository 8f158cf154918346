//! # mtran
//!
//! Where the crates meet: scenario files ([`Scenario`]), the M-TRAN planning system (the
//! planner of `mtran-rrt` over the physics of `mtran-sim` and the input sets of `mtran-core`,
//! [`plan`]) and the replay that confirms a plan. The `plan` command and the Python bindings
//! both use this one implementation.
#![warn(missing_docs)]

pub mod report;

use mtran_core::input_set::{InputSet, InputSetDesc};
use mtran_core::params::CoherentParams;
use mtran_core::robot::{Robot, RobotError};
use mtran_core::source::{SourceError, from_ron_file, from_ron_str};
use mtran_rrt::{
    Outcome, PlannerData, PlannerSettings, PoseGoal, Progress, Rrt, Se2Bounds, Se2Goal, Se2Space, Solution, Termination,
};
use mtran_sim::{Bounds, Invalid, Obstacle, Pose2, SimConfig, SimError, SimState, Simulator};
pub use report::{PlanRun, UnderStep};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;
use thiserror::Error;

/// Which robot a scenario uses.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum RobotSource {
    /// A robot built into the library: `"nine_module"`.
    Builtin(String),
    /// A robot description file, relative to the scenario file.
    File(PathBuf),
}

/// The goal region of a scenario.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoalSpec {
    /// Goal pose `(X, Y, Theta)`, u and degrees.
    pub pose: (f64, f64, f64),
    /// Position tolerance, u.
    pub position_tolerance: f64,
    /// Heading tolerance, degrees.
    pub heading_tolerance_deg: f64,
}

/// Planner settings of a scenario.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerSpec {
    /// Duration each input is held, s.
    pub dt: f64,
    /// Candidate inputs per extension.
    pub candidates: usize,
    /// Probability of steering to the goal. The default, 0.3, did well on both shipped
    /// problems (`BENCHMARKS.md`): fig11 7/10 (best 0.4: 9/10), fig12 4/10 with connect 5 (the
    /// best; 0.4: 2/10). The paper used 0.05.
    pub goal_bias: f64,
    /// Weight of one u of position in the metric.
    pub position_weight: f64,
    /// Weight of the heading embedding (`w` in `(w cos Theta, w sin Theta)`).
    pub heading_weight: f64,
    /// Iteration limit.
    pub max_iterations: usize,
    /// Wall-time limit, s.
    pub time_limit: f64,
    /// Seed.
    pub seed: u64,
    /// Threads for candidate rollouts (0: all cores).
    pub threads: usize,
    /// Candidates chosen by the planner's learned input model rather than at random (0: all
    /// at random, as in the paper; must be less than `candidates`). The defaults of this and
    /// the three settings below are the ones measured best on fig11 (`BENCHMARKS.md`).
    pub guided: usize,
    /// Add every valid candidate to the tree, not only the one nearest the target.
    pub keep_all: bool,
    /// Dynamic-domain radius in metric units (u): a node whose candidates were all invalid is
    /// extended only toward targets this near it (0: off, as in the paper).
    pub dynamic_domain: f64,
    /// Extend a new node toward the same target up to this many more times while it gets
    /// nearer (0: once per iteration, as in the paper).
    pub connect: usize,
}

impl Default for PlannerSpec {
    fn default() -> Self {
        Self {
            dt: 2.0,
            candidates: 8,
            goal_bias: 0.3,
            position_weight: 1.0,
            heading_weight: 3.0,
            max_iterations: 2000,
            time_limit: 300.0,
            seed: 0,
            threads: 0,
            guided: 4,
            keep_all: true,
            dynamic_domain: 3.0,
            connect: 5,
        }
    }
}

/// A planning problem, as written in a RON scenario file (see `scenarios/README.md`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name (used for the output folder).
    pub name: String,
    /// The robot.
    #[serde(default = "nine")]
    pub robot: RobotSource,
    /// Bounds Module 1 must stay in, u.
    pub bounds: Bounds,
    /// Start pose `(X, Y, Theta)`, u and degrees.
    pub start: (f64, f64, f64),
    /// Goal region.
    pub goal: GoalSpec,
    /// Static box obstacles.
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// The input set (Table I when absent).
    #[serde(default)]
    pub inputs: Option<InputSetDesc>,
    /// Planner settings.
    #[serde(default)]
    pub planner: PlannerSpec,
    /// Physics settings.
    #[serde(default)]
    pub physics: SimConfig,
}

fn nine() -> RobotSource {
    RobotSource::Builtin("nine_module".into())
}

/// Why a scenario cannot be planned.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// RON syntax or schema error, with file, line and column.
    #[error(transparent)]
    Source(#[from] SourceError),
    /// The robot cannot be loaded or is invalid.
    #[error("robot: {0}")]
    Robot(#[from] RobotError),
    /// An unknown built-in robot.
    #[error("unknown robot `{0}` (built in: nine_module)")]
    UnknownRobot(String),
    /// The input set is invalid or empty.
    #[error("input set: {0}")]
    Inputs(#[from] mtran_core::input_set::InputSetError),
    /// The simulation cannot be built (bad obstacle, bounds, physics setting).
    #[error("{0}")]
    Sim(#[from] SimError),
    /// A planner setting that cannot work.
    #[error("planner setting {name} = {value}: {why}")]
    BadSetting {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why not.
        why: &'static str,
    },
    /// The goal lies outside the bounds.
    #[error("goal ({0}, {1}) lies outside the bounds")]
    GoalOutOfBounds(f64, f64),
    /// The start pose touches an obstacle or lies outside the bounds.
    #[error("start ({x}, {y}, {theta}): {why}")]
    BadStart {
        /// X, u.
        x: f64,
        /// Y, u.
        y: f64,
        /// Theta, degrees.
        theta: f64,
        /// What is wrong.
        why: &'static str,
    },
}

impl Scenario {
    /// Reads a scenario file; a robot file is resolved relative to it.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let mut s: Scenario = from_ron_file(path)?;
        if let RobotSource::File(f) = &s.robot {
            if f.is_relative() {
                s.robot = RobotSource::File(path.parent().unwrap_or(Path::new(".")).join(f));
            }
        }
        Ok(s)
    }

    /// Parses scenario text; `file` labels errors.
    pub fn from_ron(text: &str, file: &str) -> Result<Self, ScenarioError> {
        Ok(from_ron_str(text, file)?)
    }

    /// The robot.
    pub fn robot(&self) -> Result<Robot, ScenarioError> {
        match &self.robot {
            RobotSource::Builtin(n) if n == "nine_module" => Ok(Robot::nine_module()),
            RobotSource::Builtin(n) => Err(ScenarioError::UnknownRobot(n.clone())),
            RobotSource::File(p) => Ok(Robot::load(p)?),
        }
    }

    /// The input set.
    pub fn input_set(&self) -> Result<InputSet, ScenarioError> {
        Ok(match &self.inputs {
            None => InputSet::table1(),
            Some(d) => InputSet::new(d.clone())?,
        })
    }

    fn check_settings(&self) -> Result<(), ScenarioError> {
        let p = &self.planner;
        let bad = |name, value: f64, why| Err(ScenarioError::BadSetting { name, value, why });
        if !(p.dt.is_finite() && p.dt > 0.0) {
            return bad("dt", p.dt, "must be positive");
        }
        if p.candidates == 0 {
            return bad("candidates", 0.0, "must be at least 1");
        }
        if p.guided > 0 && p.guided >= p.candidates {
            return bad("guided", p.guided as f64, "must be less than candidates (one is always random)");
        }
        if !(0.0..=1.0).contains(&p.goal_bias) {
            return bad("goal_bias", p.goal_bias, "must be in [0, 1]");
        }
        if p.max_iterations == 0 {
            return bad("max_iterations", 0.0, "must be positive");
        }
        if !(p.time_limit.is_finite() && p.time_limit > 0.0) {
            return bad("time_limit", p.time_limit, "must be positive");
        }
        for (name, v) in [
            ("position_weight", p.position_weight),
            ("heading_weight", p.heading_weight),
            ("dynamic_domain", p.dynamic_domain),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, v, "must be non-negative");
            }
        }
        let g = &self.goal;
        for (name, v) in
            [("goal.position_tolerance", g.position_tolerance), ("goal.heading_tolerance_deg", g.heading_tolerance_deg)]
        {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, v, "must be positive");
            }
        }
        if !self.bounds.contains(g.pose.0, g.pose.1) {
            return Err(ScenarioError::GoalOutOfBounds(g.pose.0, g.pose.1));
        }
        Ok(())
    }
}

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

/// The outcome of replaying a path in a fresh simulation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Replay {
    /// Whether the replay ends inside the goal region.
    pub reached_goal: bool,
    /// Steps of the replay that were invalid (touched an obstacle, left the bounds, tipped).
    pub collisions: usize,
    /// Final pose `[X, Y, Theta]`.
    pub final_pose: [f64; 3],
    /// The rollouts of the path's steps, in order.
    #[serde(skip)]
    pub steps: Vec<mtran_sim::Rollout>,
}

/// Seconds of settling before planning starts.
pub const SETTLE_SECONDS: f64 = 1.0;

impl System {
    /// Validates the scenario and builds the simulator.
    pub fn new(scenario: Scenario) -> Result<Self, ScenarioError> {
        scenario.check_settings()?;
        let robot = scenario.robot()?;
        let set = scenario.input_set()?;
        let sim = Simulator::new(robot, scenario.physics, scenario.obstacles.clone(), Some(scenario.bounds))?;
        let p = &scenario.planner;
        let space = Se2Bounds {
            min: scenario.bounds.min,
            max: scenario.bounds.max,
            position_weight: p.position_weight,
            heading_weight: p.heading_weight,
        };
        let g = scenario.goal;
        let goal = PoseGoal {
            position: [g.pose.0, g.pose.1],
            heading_deg: g.pose.2,
            position_tolerance: g.position_tolerance,
            heading_tolerance_deg: g.heading_tolerance_deg,
        };
        Ok(Self { inputs: set.iter().collect(), scenario, sim, space, goal })
    }

    /// The settled start node; an error if the start touches an obstacle or leaves the bounds.
    pub fn start(&self) -> Result<Node, ScenarioError> {
        let (x, y, theta) = self.scenario.start;
        let bad = |why| ScenarioError::BadStart { x, y, theta, why };
        if !self.scenario.bounds.contains(x, y) {
            return Err(bad("outside the bounds"));
        }
        let s0 = self.sim.initial_state(Pose2 { x, y, theta_deg: theta })?;
        let r = self.sim.rollout(&s0, &Simulator::hold_params(), SETTLE_SECONDS)?;
        match r.invalid {
            Some(Invalid::Collision) => return Err(bad("the robot touches an obstacle there")),
            Some(Invalid::OutOfBounds) => return Err(bad("the robot leaves the bounds while settling")),
            Some(_) => return Err(bad("the robot does not come to rest there")),
            None => {}
        }
        let mut state = r.end;
        state.time = 0.0;
        let pose = r.poses.last().copied().expect("a rollout has samples");
        Ok(Node { state, pose })
    }

    /// One propagation of the planner: a rollout of `input` from `node` for `dt`.
    pub fn propagate(&self, node: &Node, input: &CoherentParams, dt: f64) -> Outcome<Node> {
        self.propagate_cancellable(node, input, dt, None)
    }

    /// [`System::propagate`] that stops as soon as `cancel` is set (the outcome is then
    /// invalid, so the planner drops it).
    pub fn propagate_cancellable(
        &self,
        node: &Node,
        input: &CoherentParams,
        dt: f64,
        cancel: Option<&AtomicBool>,
    ) -> Outcome<Node> {
        let r = match cancel {
            Some(c) => self.sim.rollout_cancellable(&node.state, input, dt, c),
            None => self.sim.rollout(&node.state, input, dt),
        };
        match r {
            Ok(r) => {
                let valid = r.is_valid();
                let pose = r.final_pose();
                Outcome { state: Node { state: r.end, pose }, valid }
            }
            Err(_) => Outcome { state: node.clone(), valid: false },
        }
    }

    /// Plans with the scenario's settings, overridden by `seed`, `threads`, limits and a cancel
    /// flag; `progress` is called after every iteration.
    pub fn plan(
        &self,
        start: Node,
        overrides: &Overrides,
        progress: &mut (dyn FnMut(&Progress) + Send),
    ) -> (Solution, PlannerData<Node>) {
        let p = &self.scenario.planner;
        let pose = |n: &Node| (n.pose.x, n.pose.y, n.pose.theta_deg);
        let space = Se2Space { bounds: self.space, pose };
        let goal = Se2Goal {
            goal: self.goal,
            key: self.space.key_of(self.goal.position[0], self.goal.position[1], self.goal.heading_deg),
            pose,
        };
        let cancel = overrides.cancel.as_deref();
        let propagate = |n: &Node, u: &CoherentParams, dt: f64| self.propagate_cancellable(n, u, dt, cancel);
        // Always a pool of our own (0: one thread per core), never rayon's global one: the
        // result does not depend on the count, and a pool built per call keeps working in a
        // child after `fork` (the global pool's threads do not survive it).
        let threads = match overrides.threads.unwrap_or(p.threads) {
            0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
            n => n,
        };
        let settings = PlannerSettings {
            dt: p.dt,
            candidates: p.candidates,
            goal_bias: p.goal_bias,
            seed: overrides.seed.unwrap_or(p.seed),
            threads: Some(threads),
            guided: p.guided,
            keep_all: p.keep_all,
            dynamic_domain: p.dynamic_domain,
            connect: p.connect,
        };
        // The input model's context: the stance in force (beta1-4 of the parameters the node
        // was reached with), since an input moves the robot very differently from the flat and
        // the legged stance (the first seconds of a change of stance go into the change); and
        // whether a block of the robot is within a step of an overhead obstacle's footprint,
        // since there the inputs that lift the robot high fail and the model learns which pass.
        let overhead = self.overhead_obstacles();
        let blocks = if overhead.is_empty() { Vec::new() } else { self.block_offsets(&start) };
        let margin = OVERHEAD_STEP_MARGIN + std::f64::consts::FRAC_1_SQRT_2;
        let stance = |n: &Node| {
            let h = n.state.params.beta()[..4]
                .iter()
                .fold(0u64, |h, b| h.wrapping_mul(1_000_003) ^ (b * 1000.0).round() as i64 as u64);
            let (s, c) = n.pose.theta_deg.to_radians().sin_cos();
            let near = blocks.iter().any(|&[bx, by]| {
                let (x, y) = (n.pose.x + c * bx - s * by, n.pose.y + s * bx + c * by);
                overhead.iter().any(|o| footprint_distance(o, x, y) <= margin)
            });
            if near { h ^ 0x9e37_79b9_7f4a_7c15 } else { h }
        };
        let rrt = Rrt {
            space: &space,
            inputs: &self.inputs,
            propagator: &propagate,
            goal: &goal,
            validity: None,
            context: Some(&stance),
            settings,
        };
        let mut term = Termination::iterations(overrides.max_iterations.unwrap_or(p.max_iterations))
            .or_time(Duration::from_secs_f64(overrides.time_limit.unwrap_or(p.time_limit)));
        if let Some(c) = &overrides.cancel {
            term = term.or_cancel(c.clone());
        }
        rrt.solve_with_progress(start, &term, progress)
    }

    /// The obstacles whose underside is above the ground: the robot may pass under them.
    pub fn overhead_obstacles(&self) -> Vec<&Obstacle> {
        self.scenario.obstacles.iter().filter(|o| o.center[2] - o.size[2] / 2.0 > 0.0).collect()
    }

    /// The centres of the robot's blocks in `node` as seen from Module 1: `[forward, left]` in
    /// Module 1's ground frame (along its heading), u. Empty if the physics cannot say.
    pub fn block_offsets(&self, node: &Node) -> Vec<[f64; 2]> {
        let Ok(f) = self.sim.frame_of(&node.state) else {
            return Vec::new();
        };
        let (s, c) = node.pose.theta_deg.to_radians().sin_cos();
        f.blocks
            .iter()
            .map(|b| {
                let (dx, dy) = (b[0] - node.pose.x, b[1] - node.pose.y);
                [c * dx + s * dy, -s * dx + c * dy]
            })
            .collect()
    }

    /// Replays a path's inputs from the start node, chaining rollouts as the planner did.
    pub fn replay(&self, start: &Node, inputs: &[usize]) -> Replay {
        let mut state = start.state.clone();
        let mut collisions = 0;
        let mut pose = start.pose;
        let mut steps = Vec::new();
        for &i in inputs {
            match self.sim.rollout(&state, &self.inputs[i], self.scenario.planner.dt) {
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
            reached_goal: self.goal.contains(pose.x, pose.y, pose.theta_deg),
            collisions,
            final_pose: [pose.x, pose.y, pose.theta_deg],
            steps,
        }
    }
}

/// How far beyond a block's edge an overhead obstacle counts as near for the input model, u:
/// about the longest step of the input set (2 s of the fastest gait).
const OVERHEAD_STEP_MARGIN: f64 = 1.0;

/// Distance across the ground from `(x, y)` to an obstacle's footprint, u (0 inside it).
pub(crate) fn footprint_distance(o: &Obstacle, x: f64, y: f64) -> f64 {
    let (s, c) = o.yaw_deg.to_radians().sin_cos();
    let (dx, dy) = (x - o.center[0], y - o.center[1]);
    let (lx, ly) = (c * dx + s * dy, -s * dx + c * dy);
    let ex = (lx.abs() - o.size[0] / 2.0).max(0.0);
    let ey = (ly.abs() - o.size[1] / 2.0).max(0.0);
    ex.hypot(ey)
}

/// Command-line or caller overrides of a scenario's planner settings.
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    /// Seed.
    pub seed: Option<u64>,
    /// Threads.
    pub threads: Option<usize>,
    /// Time limit, s.
    pub time_limit: Option<f64>,
    /// Iteration limit.
    pub max_iterations: Option<usize>,
    /// Stops the search when set.
    pub cancel: Option<Arc<AtomicBool>>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn footprint_distance_is_zero_inside_and_euclidean_outside() {
        let o = Obstacle { center: [9.0, 0.0, 2.0], size: [2.0, 4.0, 1.0], yaw_deg: 0.0 };
        assert_eq!(footprint_distance(&o, 9.5, 1.9), 0.0);
        assert!((footprint_distance(&o, 12.0, 0.0) - 2.0).abs() < 1e-12);
        assert!((footprint_distance(&o, 13.0, 6.0) - 5.0).abs() < 1e-12, "corner: 3-4-5");
        // Turned by 90 deg the box is 4 u along x and 2 u along y.
        let t = Obstacle { yaw_deg: 90.0, ..o };
        assert_eq!(footprint_distance(&t, 10.9, 0.0), 0.0);
        assert!((footprint_distance(&t, 9.0, 3.0) - 2.0).abs() < 1e-9);
    }
}
