//! # mtran
//!
//! Where the crates meet: scenario files ([`Scenario`]), the M-TRAN planning system
//! ([`System`]: the planners of [`mtran_rrt`] over the physics of [`mtran_sim`] and the input
//! sets of [`mtran_core`], [`System::run`]), the motion model the default planner searches
//! ([`model`]: learned from physics, confirmed and repaired in physics while planning), the
//! replay that confirms a plan ([`Replay`]) and the outputs of a run ([`PlanRun`]). The `plan` and `simulate` commands and the Python
//! bindings all use this one implementation.
//!
//! Where things are: `scenario.rs` (the scenario file and its goal), `error.rs`
//! ([`ScenarioError`]), `overrides.rs` (caller overrides of the planner settings, which are
//! defined and checked in [`mtran_rrt::PlannerSettings`]), `system.rs` ([`System`], [`Node`]),
//! `label.rs` (the RRT input model's label of a node), `planners.rs` (the one place a
//! planner is chosen: the RRT over the physics, or the model planner of
//! [`mtran_rrt::model`] over the M-TRAN motion model), `model/` (the motion model, its file
//! and its adapter to the model planner), `replay.rs` ([`Replay`] and what it
//! shows), `report/` (the files a run writes), `glb.rs` (a recorded motion as glTF, for
//! `replay.glb` and `simulate --glb`), `cli.rs` (what the commands share: failing on bad
//! input, Ctrl-C, a model build's progress bar).
//!
//! The three crates underneath are re-exported ([`mtran_core`], [`mtran_sim`], [`mtran_rrt`]),
//! since [`System`]'s fields expose their types.
#![warn(missing_docs)]

pub mod bench;
pub mod cli;
pub mod error;
pub mod generate;
pub mod glb;
pub mod label;
pub mod learn;
pub mod mjcf;
pub mod model;
pub mod overrides;
pub mod planners;
pub mod reconfig;
pub mod replay;
pub mod report;
pub mod reshape;
pub mod scenario;
pub mod system;

pub use error::ScenarioError;
pub use label::StanceLabel;
pub use overrides::Overrides;
pub use replay::{Replay, UnderStep};
pub use report::PlanRun;
pub use scenario::{GoalSpec, InputSource, RobotSource, Scenario, Structure};
pub use system::{Node, SETTLE_SECONDS, Start, System};

pub use mtran_core;
pub use mtran_rrt;
pub use mtran_sim;
