//! # mtran-rrt
//!
//! A generic, reproducible kinodynamic RRT in the vocabulary of OMPL: a [`StateSpace`]
//! (a key for nearest-neighbour search and uniform sampling), a discrete input set (a slice),
//! a [`StatePropagator`], a [`Goal`], [`Termination`] conditions, and the [`PlannerData`] of
//! the explored tree. It knows nothing about M-TRAN; every role accepts a trait object or a
//! closure. Candidate propagations run in parallel with rayon, and the same seed gives the
//! same tree for any number of threads. Beyond the paper's planner, [`PlannerSettings`] offers
//! a learned input model (`guided`, with an optional [`InputContext`]), `keep_all`,
//! `dynamic_domain` and `connect`; all are off by default (see [`Rrt`]).
//!
//! # Example
//! A point that moves by one of four steps, from `(0, 0)` to `(5, 5)`:
//! ```
//! use mtran_rrt::*;
//! let bounds = Se2Bounds { min: [-1.0, -1.0], max: [6.0, 6.0], position_weight: 1.0, heading_weight: 0.0 };
//! let pose = |s: &[f64; 2]| (s[0], s[1], 0.0);
//! let space = Se2Space { bounds, pose };
//! let steps = [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]];
//! let step = |s: &[f64; 2], d: &[f64; 2], _dt: f64| Outcome { state: [s[0] + d[0], s[1] + d[1]], valid: true };
//! let goal = PoseGoal { position: [5.0, 5.0], heading_deg: 0.0, position_tolerance: 0.5, heading_tolerance_deg: 180.0 };
//! let goal = Se2Goal { goal, key: bounds.key_of(5.0, 5.0, 0.0), pose };
//! let rrt = Rrt { space: &space, inputs: &steps, propagator: &step, goal: &goal, validity: None, context: None,
//!                 settings: PlannerSettings { dt: 1.0, candidates: 4, goal_bias: 0.2, seed: 1, threads: Some(1), ..Default::default() } };
//! let (solution, tree) = rrt.solve([0.0, 0.0], &Termination::iterations(2000));
//! assert_eq!(solution.status, PlannerStatus::Exact);
//! assert_eq!(tree.vertices[*solution.path.last().unwrap()].state, [5.0, 5.0]);
//! ```
#![warn(missing_docs)]

pub mod planner;
pub mod roles;
pub mod space;
pub mod tree;

pub use planner::{PlannerData, PlannerSettings, PlannerStatus, Progress, Rrt, Solution, Vertex};
pub use roles::{
    Goal, InputContext, Outcome, PoseGoal, Se2Goal, StatePropagator, StateValidityChecker, Stop, Termination,
};
pub use space::{Key, Se2Bounds, Se2Space, StateSpace, dist2};
pub use tree::NearestTree;
