//! The goal region (OMPL's `Goal`); the planar one is [`crate::Se2Goal`].

use crate::space::Key;

/// A goal region.
pub trait Goal<S, const D: usize>: Sync {
    /// Whether `state` is in the region.
    fn is_satisfied(&self, state: &S, key: &Key<D>) -> bool;
    /// Distance from `state` to the region (0 inside), for the approximate solution.
    fn distance(&self, state: &S, key: &Key<D>) -> f64;
    /// The key the planner steers toward when it samples the goal.
    fn target(&self) -> Key<D>;
}
