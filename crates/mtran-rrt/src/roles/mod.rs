//! The planner's roles, in OMPL's vocabulary, one per file: the [`StatePropagator`] and its
//! [`Outcome`], the [`StateValidityChecker`], the [`Goal`], the [`InputContext`] of the input
//! model, and the [`Termination`] condition. Each accepts a trait object or a plain closure.

mod context;
mod goal;
mod propagator;
mod termination;
mod validity;

pub use context::InputContext;
pub use goal::Goal;
pub use propagator::{Outcome, StatePropagator};
pub use termination::{Stop, Termination};
pub use validity::StateValidityChecker;
