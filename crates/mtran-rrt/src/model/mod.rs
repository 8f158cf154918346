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
//! along it), `posegrid.rs` (the same over headings, with the robot's body kept clear of
//! the walls), `search.rs` (one search, given a view for its purpose), `execute.rs`
//! (execution, confirmation, learning, re-anchoring, the repair decision), `recovery.rs`
//! (when to head for a waypoint or give up), `physical.rs` (the physics search of a walk
//! that has stalled: best-first, every edge executed), `planner.rs` (the loop, and the
//! [`crate::Planner`] implementation).

mod execute;
mod headway;
mod heuristic;
mod physical;
mod planner;
mod posegrid;
mod recovery;
mod roles;
mod route;
mod search;
mod steps;
mod world;

pub use headway::{MIN_GAIN, MIN_TURN_GAIN_DEG};
pub use heuristic::GRID_CLEARANCE;
pub use physical::{PHYSICS_CANDIDATES, PHYSICS_REACH, PHYSICS_TIE};
pub use planner::{IMPROVE_SHARE, ModelPath, ModelPlanner};
pub use roles::{Execution, Follows, MotionModel, Prediction, Rect, StepExecutor, Verdict};
pub use route::{Disc, POSE_ROUTE_BIN_DEG, POSE_ROUTE_CELL, POSE_ROUTE_MAX_POSES, ROUTE_CELL, RouteField};
pub use steps::{START_MODE, derived_weight, mode_after};
pub use world::{BoxObstacle, BoxWorld, Footprint, GoalBlocked, HEIGHT_MARGIN};

pub use crate::data::Explored;

use serde::Serialize;

/// A prediction is trusted when its samples' end positions spread at most this (u for
/// M-TRAN) ... Fixed: together with [`TRUSTED_SHARE`] it is the model planner's rule of
/// which steps a model knows well enough to plan with, and every figure of `BENCHMARKS.md`
/// was measured with it; a model whose spreads are of another scale should report them in
/// proportion.
pub const TRUSTED_SPREAD: f64 = 0.1;

/// ... plus this share of the step's length.
pub const TRUSTED_SHARE: f64 = 0.3;

/// Below this share of its held steps trusted (an input repeated from where it ends, the
/// step a walk takes most), a motion model is one the walk cannot lean on, and the physics
/// search runs with `untrusted_physics_rollouts` where `physics_rollouts` is 0. Fixed at a
/// half by reading the shipped models' shares, not tuned: caterpillar9's is 0 (none of 13),
/// every other shipped model's 0.81 or more (the nine-module robot's 0.87).
pub const UNTRUSTED_HOLD_SHARE: f64 = 0.5;

/// Near-equal primitives are merged when their mean motions fall in the same cell of this
/// size (forward and left) ... Fixed, with the two below: merging only removes steps that
/// the lattice could not tell apart anyway (finer than its cell).
pub const MERGE_CELL: f64 = 0.2;

/// ... and of this turn, degrees ...
pub const MERGE_HEADING_DEG: f64 = 5.0;

/// ... and, with overhead obstacles about, the same band of this height.
pub const MERGE_HEIGHT: f64 = 0.05;

// The model planner's parameters a user may want to change (the lattice's cells, the goal's
// shrink, the switching cost, the recovery's limits and waypoints) are declared with the
// rest of the settings: `crate::settings::ModelSettings`, `crate::settings::table::PARAMS`.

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
    /// Waypoints headed for after searches ran out short of the goal (`waypoint_ahead`).
    pub waypoints: usize,
    /// Steps back from dead ends (`max_backtracks`).
    pub backtracks: usize,
    /// Executed steps accepted in physics, once the walk has loosened the trust rule (nothing
    /// trusted led on: the `untrusted` setting), whose prediction the rule does not admit.
    pub untrusted: usize,
    /// Physics searches run where the walk had stalled (`physics_rollouts`).
    pub physics_searches: usize,
    /// Of them, those that carried the robot as far as they aimed.
    pub physics_reached: usize,
    /// Physics rollouts the physics searches made (part of the run's rollouts).
    pub physics_rollouts: usize,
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
            ("backtracks", self.backtracks),
            ("untrusted", self.untrusted),
            ("physics_searches", self.physics_searches),
            ("physics_reached", self.physics_reached),
            ("physics_rollouts", self.physics_rollouts),
        ]
        .into_iter()
        .map(|(n, v)| (n.to_string(), v))
        .collect()
    }
}
