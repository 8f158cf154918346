//! # mtran-rrt
//!
//! A generic, reproducible kinodynamic RRT in the vocabulary of OMPL: a [`StateSpace`]
//! (a key for nearest-neighbour search and uniform sampling), a discrete input set (a slice),
//! a [`StatePropagator`], a [`Goal`], [`Termination`] conditions, and the [`PlannerData`] of
//! the explored tree. It knows nothing about M-TRAN; every role accepts a trait object or a
//! closure. Candidate propagations run in parallel with rayon, and the same seed gives the
//! same tree for any number of threads. Beyond the paper's planner, [`PlannerSettings`] offers
//! a learned input model (`guided`, with an optional [`InputContext`]), `keep_all`,
//! `dynamic_domain` and `connect`; the defaults turn them on, [`PlannerSettings::paper`] off
//! (see [`Rrt`]). Its peer is the model planner ([`model::ModelPlanner`], mtran's default,
//! [`PlannerKind::Model`]): weighted A* over the steps a [`model::MotionModel`] predicts
//! ([`lattice`]), every step executed by a [`model::StepExecutor`] before it joins the path,
//! with repairs where the execution leaves the plan. Both implement [`Planner`].
//!
//! Where things are: `base.rs` (the [`Planner`] trait), `model/` (the model planner, one
//! stage per file), `lattice.rs` (the lattice search), `planner.rs` (the RRT's loop: sample a target, nearest, choose inputs,
//! propagate, add), `sampler.rs` (choosing the candidate inputs), `input_model.rs` (what the
//! inputs did so far), `settings.rs` (every setting and its range), `roles/` (one file per
//! role), `space.rs` (keys and the state-space trait), `se2.rs` (the plane with heading:
//! bounds, space, goal), `tree.rs` (the kd-tree), `data.rs` (tree, solution, progress).
//!
//! # Example
//! A point that moves by one of four steps, from `(0, 0)` to `(5, 5)`:
//! ```
//! use mtran_rrt::*;
//! let bounds = Se2Bounds::new([-1.0, -1.0], [6.0, 6.0], 1.0, 0.0);
//! let pose = |s: &[f64; 2]| (s[0], s[1], 0.0);
//! let space = Se2Space::new(bounds, pose);
//! let steps = [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]];
//! let step = |s: &[f64; 2], d: &[f64; 2], _dt: f64| Outcome { state: [s[0] + d[0], s[1] + d[1]], valid: true };
//! let goal = PoseGoal { position: [5.0, 5.0], heading_deg: 0.0, position_tolerance: 0.5, heading_tolerance_deg: 180.0 };
//! let goal = Se2Goal::new(goal, &bounds, pose);
//! let settings = PlannerSettings { dt: 1.0, termination: mtran_rrt::settings::Limits { seed: 1, threads: 1, ..PlannerSettings::paper().termination }, rrt: mtran_rrt::settings::RrtSettings { candidates: 4, goal_bias: 0.2, ..PlannerSettings::paper().rrt }, ..PlannerSettings::paper() };
//! let rrt = Rrt::new(&space, &steps, &step, &goal).settings(settings);
//! let (solution, tree) = rrt.solve([0.0, 0.0], &Termination::iterations(2000));
//! assert_eq!(solution.status, PlannerStatus::Exact);
//! assert_eq!(tree.vertices[*solution.path.last().unwrap()].state, [5.0, 5.0]);
//! ```
#![warn(missing_docs)]

pub mod base;
pub mod data;
mod input_model;
pub mod joint_grid;
pub mod lattice;
pub mod model;
pub mod planner;
pub mod roles;
mod sampler;
pub mod se2;
pub mod settings;
pub mod space;
pub mod tree;

pub use base::{Events, Planned, Planner};
pub use data::{Discarded, Explored, PlannerData, PlannerStatus, Progress, Solution, Vertex};
pub use lattice::{Lattice, LatticeResult, LatticeSettings, LatticeStep, Primitive};
pub use planner::Rrt;
pub use roles::{Goal, InputContext, Outcome, StatePropagator, StateValidityChecker, Stop, Termination};
pub use se2::{Pose2, PoseGoal, Se2Bounds, Se2Goal, Se2Space, turn_deg, wrap_deg};
pub use settings::{
    Limits, ModelSettings, PARAMS, Param, PlannerKind, PlannerSettings, RrtSettings, Section, SettingError, Value,
};
pub use space::{Key, StateSpace, dist2};
pub use tree::NearestTree;
