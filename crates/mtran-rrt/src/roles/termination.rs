//! When the planner stops (OMPL's `PlannerTerminationCondition`).

use serde::{Deserialize, Serialize};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// When to stop: any combination of an iteration limit, a time limit and a cancel flag
/// (OMPL's `PlannerTerminationCondition`); the planner stops at the first one met.
#[derive(Clone, Debug, Default)]
pub struct Termination {
    max_iterations: Option<usize>,
    time_limit: Option<Duration>,
    deadline: Option<Instant>,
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
    /// The tree reached its node limit ([`crate::Limits::max_nodes`]).
    Nodes,
    /// The model planner's search found no way on from where the robot is (or only ways
    /// that end short of the goal, [`crate::lattice`], several times in a row).
    Exhausted,
    /// The physics rollout budget ([`crate::Limits::max_rollouts`]).
    Rollouts,
    /// No progress toward the goal for too long (the model planner's `stuck_steps`,
    /// `stuck_seconds`).
    Stuck,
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
    /// Also stop at the instant `deadline` (a time limit shared with a propagator that stops
    /// its own work at the same instant).
    pub fn or_deadline(mut self, deadline: Instant) -> Self {
        self.deadline = Some(deadline);
        self
    }
    /// Also stop when `flag` becomes true (set it from another thread or a signal handler).
    pub fn or_cancel(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }
    /// Whether any limit is set.
    pub fn is_bounded(&self) -> bool {
        self.max_iterations.is_some() || self.time_limit.is_some() || self.deadline.is_some() || self.cancel.is_some()
    }
    /// Whether the time limit or the cancel flag holds (the conditions that can come true in
    /// the middle of an iteration), for a run started at `start`.
    pub fn interrupted(&self, start: Instant) -> Option<Stop> {
        if self.cancelled() {
            return Some(Stop::Cancelled);
        }
        self.out_of_time(start).then_some(Stop::Time)
    }

    /// Whether the cancel flag is set.
    fn cancelled(&self) -> bool {
        self.cancel.as_ref().is_some_and(|f| f.load(Ordering::Relaxed))
    }

    /// Whether the time limit or the deadline has passed, for a run started at `start`.
    fn out_of_time(&self, start: Instant) -> bool {
        self.time_limit.is_some_and(|d| start.elapsed() >= d) || self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Which condition, if any, holds after `iterations` iterations started at `start`.
    pub fn check(&self, iterations: usize, start: Instant) -> Option<Stop> {
        if self.cancelled() {
            return Some(Stop::Cancelled);
        }
        if self.max_iterations.is_some_and(|n| iterations >= n) {
            return Some(Stop::Iterations);
        }
        self.out_of_time(start).then_some(Stop::Time)
    }
}
