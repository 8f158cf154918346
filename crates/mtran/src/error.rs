//! Why a scenario cannot be planned.

use mtran_core::input_set::InputSetError;
use mtran_core::robot::RobotError;
use mtran_core::source::SourceError;
use mtran_rrt::SettingError;
use mtran_sim::SimError;
use thiserror::Error;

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
    #[error("unknown robot `{0}` (built in: {robots})", robots = mtran_core::robot::Robot::builtin_names().collect::<Vec<_>>().join(", "))]
    UnknownRobot(String),
    /// An unknown built-in input set.
    #[error("unknown input set `{0}` (built in: {set})", set = crate::scenario::builtin_input_sets())]
    UnknownInputSet(String),
    /// A robot with no built-in input set, in a scenario that names none.
    #[error(
        "robot `{0}` has no built-in input set: learn one with `learn ROBOT.ron` and name it in the scenario \
         (inputs: File(\"learned/NAME/NAME_learned.ron\"))"
    )]
    NoInputSet(String),
    /// The input set is invalid or empty.
    #[error("input set: {0}")]
    Inputs(#[from] InputSetError),
    /// The simulation cannot be built (bad obstacle, bounds, physics setting).
    #[error("{0}")]
    Sim(#[from] SimError),
    /// A planner setting outside its range (in the scenario or an override).
    #[error(transparent)]
    Setting(#[from] SettingError),
    /// A goal tolerance that cannot work.
    #[error("planner setting {name} = {value}: {why}")]
    BadGoal {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why not.
        why: &'static str,
    },
    /// The goal lies outside the bounds.
    #[error("goal ({0:?}, {1:?}) lies outside the bounds")]
    GoalOutOfBounds(f64, f64),
    /// No pose of the goal region holds the robot in any of its stances.
    #[error(
        "the goal region ({x}, {y}) within {tolerance} u and {heading_tolerance} deg cannot hold the robot in any of \
         its {stances} stances ({poses} poses tried): obstacle {obstacle} (centre ({cx}, {cy}), {sx} x {sy} u) is in \
         the way; move the goal or widen its tolerances"
    )]
    UnreachableGoal {
        /// The goal position.
        x: f64,
        /// The goal position.
        y: f64,
        /// Its position tolerance, u.
        tolerance: f64,
        /// Its heading tolerance, degrees.
        heading_tolerance: f64,
        /// The stances tried (the motion model's situations).
        stances: usize,
        /// The poses tried.
        poses: usize,
        /// The obstacle in the way of the most poses, by index in the scenario.
        obstacle: usize,
        /// Its centre.
        cx: f64,
        /// Its centre.
        cy: f64,
        /// Its size along its own x.
        sx: f64,
        /// Its size along its own y.
        sy: f64,
    },
    /// No way leads from the start to the goal region even for the robot's narrowest stance.
    #[error(
        "no way from the start to the goal region for this robot: in the narrowest of its {stances} stances it is \
         {width:.2} u across, and walls narrower than that (or overhead obstacles lower than its stances) close \
         every way on a 0.25 u grid; widen the passage, move the goal or offer a narrower structure"
    )]
    NoRoute {
        /// The narrowest stance's width (its block centres' narrower side, blocks included), u.
        width: f64,
        /// The stances tried (the motion model's situations).
        stances: usize,
    },
    /// No way leads from the start to a pose of the goal region for the robot's whole
    /// footprint, in any of its stances: it fits through no opening lined up with it, or has
    /// no room to turn to the goal's heading ([`mtran_rrt::model::BoxWorld::has_pose_route`]).
    #[error(
        "no way from the start to a pose of the goal region for this robot's whole footprint: in the shortest of its \
         {stances} stances it is {length:.2} u long and {width:.2} u across, and on a grid of poses ({cell} u, {bin} deg) \
         no way lines it up through the openings and turns it only where there is room; widen the passages, move the \
         goal, widen its heading tolerance or offer a smaller structure"
    )]
    NoPoseRoute {
        /// The shortest stance's length (its blocks' rectangle along its heading), u.
        length: f64,
        /// That stance's width, u.
        width: f64,
        /// The stances tried (the motion model's situations).
        stances: usize,
        /// The grid's cell across the plane, u.
        cell: f64,
        /// The grid's heading bin, degrees.
        bin: f64,
    },
    /// A scenario that allows changes of shape (`reconfigure: true`) with structures it cannot
    /// change between: fewer than two, or one with another number of modules than the first.
    #[error("reconfigure: {0}")]
    Reconfigure(String),
    /// The motion model cannot be built, read or used.
    #[error("{0}")]
    Model(#[from] crate::model::ModelError),
    /// A benchmark sweep file that cannot work (see [`crate::bench::BenchSpec::validate`]).
    #[error("sweep: {0}")]
    Bench(String),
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
