//! The model planner: weighted A* on the lattice of a motion model's steps
//! ([`crate::lattice`]), each step's swept footprint checked against a [`BoxWorld`], then
//! every step executed ([`StepExecutor`]) before it joins the path. Where the execution
//! leaves the plan by more than the replan tolerances, or a step turns out invalid, the
//! search is repeated from the executed state (a repair); the model learns every step it
//! sees. Every step of the returned path was executed, so a replay re-executes it.
//!
//! It knows nothing of the robot: a user gives it a [`MotionModel`] (predictions with their
//! spread and swept footprint, learning from an execution), a [`StepExecutor`] (physics, or
//! anything that carries a step out), a [`BoxWorld`] and a [`crate::PoseGoal`].
//!
//! Where things are, one stage per file: `roles.rs` (what a user implements), `world.rs`
//! (the world and the footprint check), `steps.rs` (the lattice environment: primitives,
//! modes, the ban key), `heuristic.rs` (the grid of the way still to go and the waypoints
//! along it), `search.rs` (one search, given a view for its purpose), `execute.rs`
//! (execution, confirmation, learning, re-anchoring, the repair decision), `recovery.rs`
//! (when to head for a waypoint or give up), `planner.rs` (the loop, and the
//! [`crate::Planner`] implementation).

mod execute;
mod heuristic;
mod planner;
mod recovery;
mod roles;
mod search;
mod steps;
mod world;

pub use heuristic::{GRID_CELL, GRID_CLEARANCE};
pub use planner::ModelPlanner;
pub use roles::{Execution, Follows, MotionModel, Prediction, Rect, StepExecutor, Verdict};
pub use steps::{START_MODE, mode_after};
pub use world::{BoxObstacle, BoxWorld, HEIGHT_MARGIN};

pub use crate::data::Explored;

use serde::Serialize;

/// A prediction is trusted when its samples' end positions spread at most this (u for
/// M-TRAN) ... Fixed: together with [`TRUSTED_SHARE`] it decides which steps the search may
/// use at all, and the shipped models' primitives were measured with it.
pub const TRUSTED_SPREAD: f64 = 0.1;

/// ... plus this share of the step's length.
pub const TRUSTED_SHARE: f64 = 0.3;

/// Lattice cell across the plane (u for M-TRAN). Fixed: coarser cells lost the gaps of the
/// shipped problems (fig12, the tunnel), finer ones only slow the search.
pub const CELL: f64 = 0.25;

/// Lattice cell of heading, degrees. Fixed with [`CELL`].
pub const HEADING_CELL_DEG: f64 = 10.0;

/// Near-equal primitives are merged when their mean motions fall in the same cell of this
/// size (forward and left) ...
pub const MERGE_CELL: f64 = 0.2;

/// ... and of this turn, degrees ...
pub const MERGE_HEADING_DEG: f64 = 5.0;

/// ... and, with overhead obstacles about, the same band of this height.
pub const MERGE_HEIGHT: f64 = 0.05;

/// The search aims at this share of the goal's tolerances, so that the execution, which
/// drifts from the model, still ends inside them.
pub const GOAL_SHRINK: f64 = 0.6;

/// What a step that switches input costs, in steps (the step itself, plus this much):
/// holding a gait is what a model predicts well (its repeat prediction), the first step of
/// another input much less so, so the search switches only where it pays.
pub const SWITCH_COST: f64 = 1.0;

/// Searches in a row that may end short of the goal (the robot then goes to the nearest
/// state found and searches again) before the planner heads for a waypoint instead, and,
/// where no waypoint can be reached either, gives up.
pub const MAX_UNREACHED: usize = 4;

/// Steps in a row that may be discarded while searches run out short of the goal without
/// counting toward [`MAX_UNREACHED`]: in a tight place (a corridor, a wall's end) where the
/// model sees no way out, each discarded step is banned from that place, so the next search
/// tries another first step; after this many the planner gives up there.
pub const MAX_ESCAPES: usize = 16;

/// When more than [`MAX_UNREACHED`] searches in a row have run out short of the goal, the
/// planner aims at a waypoint this far ahead along the shortest way to the goal on the
/// heuristic's grid, with any heading, goes there, and searches for the goal again from
/// there (and from then on heads for a waypoint after every search that runs out).
pub const WAYPOINT_AHEAD: f64 = 5.0;

/// How close the robot must come to a waypoint.
pub const WAYPOINT_TOLERANCE: f64 = 1.0;

/// How far from walls the way to the waypoints keeps, where the field leaves room (about the
/// M-TRAN robot's half length, so that a waypoint is a place the robot fits).
pub const ROUTE_CLEARANCE: f64 = 2.0;

/// What the model planner did besides its path (also in [`crate::PlannerData::counts`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ModelStats {
    /// Searches run (the first, then one per repair).
    pub searches: usize,
    /// Searches repeated from an executed state that left the plan (or after an invalid step).
    pub repairs: usize,
    /// Lattice states expanded, over all searches.
    pub expansions: usize,
    /// Model edges tried (primitives checked against the obstacles), over all searches.
    pub model_edges: usize,
    /// Executed steps that were invalid and discarded.
    pub discarded: usize,
    /// Motion primitives per situation searched (after merging near-equal steps), summed.
    pub primitives: usize,
    /// Waypoints headed for after searches ran out short of the goal ([`WAYPOINT_AHEAD`]).
    pub waypoints: usize,
}

impl ModelStats {
    /// The counts by name, in the order `plan.json` has always listed them.
    pub fn counts(&self) -> Vec<(String, usize)> {
        [
            ("searches", self.searches),
            ("repairs", self.repairs),
            ("expansions", self.expansions),
            ("model_edges", self.model_edges),
            ("discarded", self.discarded),
            ("primitives", self.primitives),
            ("waypoints", self.waypoints),
        ]
        .into_iter()
        .map(|(n, v)| (n.to_string(), v))
        .collect()
    }
}
