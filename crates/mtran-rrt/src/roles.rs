//! The planner's roles, in OMPL's vocabulary: propagator, validity checker, goal,
//! termination condition. Each accepts a trait object or a plain closure.

use crate::space::{Key, dist2};
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// What a propagation produced: the state reached and whether the motion was valid.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome<S> {
    /// The state at the end of the motion.
    pub state: S,
    /// Whether the whole motion was acceptable (no collision, in bounds, ...).
    pub valid: bool,
}

/// Moves a state forward under an input for a duration (OMPL's `StatePropagator`).
///
/// Called from several threads at once; it must not depend on anything but its arguments for
/// the planner to be reproducible.
pub trait StatePropagator<S, I>: Sync {
    /// The outcome of applying `input` to `from` for `duration`.
    fn propagate(&self, from: &S, input: &I, duration: f64) -> Outcome<S>;
}

impl<S, I, F: Fn(&S, &I, f64) -> Outcome<S> + Sync> StatePropagator<S, I> for F {
    fn propagate(&self, from: &S, input: &I, duration: f64) -> Outcome<S> {
        self(from, input, duration)
    }
}

/// What about a state changes how the inputs act from it, as a small label (for M-TRAN: the
/// stance in force). The planner's input model keeps its means per label and input.
pub trait InputContext<S>: Sync {
    /// The label of `state`.
    fn context(&self, state: &S) -> u64;
}

impl<S, F: Fn(&S) -> u64 + Sync> InputContext<S> for F {
    fn context(&self, state: &S) -> u64 {
        self(state)
    }
}

/// Whether a single state is acceptable (OMPL's `StateValidityChecker`); used on the start.
pub trait StateValidityChecker<S>: Sync {
    /// Whether `state` is valid.
    fn is_valid(&self, state: &S) -> bool;
}

impl<S, F: Fn(&S) -> bool + Sync> StateValidityChecker<S> for F {
    fn is_valid(&self, state: &S) -> bool {
        self(state)
    }
}

/// A goal region.
pub trait Goal<S, const D: usize>: Sync {
    /// Whether `state` is in the region.
    fn is_satisfied(&self, state: &S, key: &Key<D>) -> bool;
    /// Distance from `state` to the region (0 inside), for the approximate solution.
    fn distance(&self, state: &S, key: &Key<D>) -> f64;
    /// The key the planner steers toward when it samples the goal.
    fn target(&self) -> Key<D>;
}

/// A planar goal: a pose with a position tolerance and a heading tolerance.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoseGoal {
    /// Goal position `(x, y)`.
    pub position: [f64; 2],
    /// Goal heading, degrees.
    pub heading_deg: f64,
    /// Position tolerance (same unit as the position).
    pub position_tolerance: f64,
    /// Heading tolerance, degrees.
    pub heading_tolerance_deg: f64,
}

impl PoseGoal {
    /// Position error and heading error (degrees, in `[0, 180]`) of a pose.
    pub fn errors(&self, x: f64, y: f64, theta_deg: f64) -> (f64, f64) {
        let dp = ((x - self.position[0]).powi(2) + (y - self.position[1]).powi(2)).sqrt();
        let dh = ((theta_deg - self.heading_deg + 540.0).rem_euclid(360.0) - 180.0).abs();
        (dp, dh)
    }

    /// Whether a pose is within both tolerances.
    pub fn contains(&self, x: f64, y: f64, theta_deg: f64) -> bool {
        let (dp, dh) = self.errors(x, y, theta_deg);
        dp <= self.position_tolerance && dh <= self.heading_tolerance_deg
    }
}

/// A [`PoseGoal`] for states whose pose a closure gives, keyed like [`crate::Se2Bounds`].
pub struct Se2Goal<F> {
    /// The region.
    pub goal: PoseGoal,
    /// The key of the goal pose (from [`crate::Se2Bounds::key_of`]).
    pub key: Key<4>,
    /// The pose of a state.
    pub pose: F,
}

impl<S, F: Fn(&S) -> (f64, f64, f64) + Sync> Goal<S, 4> for Se2Goal<F> {
    fn is_satisfied(&self, state: &S, _key: &Key<4>) -> bool {
        let (x, y, t) = (self.pose)(state);
        self.goal.contains(x, y, t)
    }
    fn distance(&self, _state: &S, key: &Key<4>) -> f64 {
        dist2(key, &self.key).sqrt()
    }
    fn target(&self) -> Key<4> {
        self.key
    }
}

/// When to stop: any combination of an iteration limit, a time limit and a cancel flag
/// (OMPL's `PlannerTerminationCondition`); the planner stops at the first one met.
#[derive(Clone, Debug, Default)]
pub struct Termination {
    max_iterations: Option<usize>,
    time_limit: Option<Duration>,
    cancel: Option<Arc<AtomicBool>>,
}

/// Which condition stopped the planner.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Stop {
    /// The goal was reached.
    Solved,
    /// The iteration limit.
    Iterations,
    /// The time limit.
    Time,
    /// The cancel flag.
    Cancelled,
}

impl Termination {
    /// Never stops by itself (give at least one limit before planning).
    pub fn none() -> Self {
        Self::default()
    }
    /// Stop after `n` iterations.
    pub fn iterations(n: usize) -> Self {
        Self::none().or_iterations(n)
    }
    /// Stop after `d` of wall time.
    pub fn time(d: Duration) -> Self {
        Self::none().or_time(d)
    }
    /// Also stop after `n` iterations.
    pub fn or_iterations(mut self, n: usize) -> Self {
        self.max_iterations = Some(n);
        self
    }
    /// Also stop after `d` of wall time.
    pub fn or_time(mut self, d: Duration) -> Self {
        self.time_limit = Some(d);
        self
    }
    /// Also stop when `flag` becomes true (set it from another thread or a signal handler).
    pub fn or_cancel(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }
    /// Whether any limit is set.
    pub fn is_bounded(&self) -> bool {
        self.max_iterations.is_some() || self.time_limit.is_some() || self.cancel.is_some()
    }
    /// Which condition, if any, holds after `iterations` iterations started at `start`.
    pub fn check(&self, iterations: usize, start: Instant) -> Option<Stop> {
        if let Some(f) = &self.cancel {
            if f.load(Ordering::Relaxed) {
                return Some(Stop::Cancelled);
            }
        }
        if self.max_iterations.is_some_and(|n| iterations >= n) {
            return Some(Stop::Iterations);
        }
        if self.time_limit.is_some_and(|d| start.elapsed() >= d) {
            return Some(Stop::Time);
        }
        None
    }
}
