//! What a planning run produces: the explored tree ([`PlannerData`]), the [`Solution`] with
//! its [`PlannerStatus`], and the [`Progress`] reported after every iteration.

use crate::roles::Stop;
use serde::{Deserialize, Serialize};
use std::time::Duration;

/// How planning ended (OMPL's `PlannerStatus`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum PlannerStatus {
    /// A node inside the goal region was reached.
    Exact,
    /// Stopped first; the path ends at the node nearest the goal, this far from it.
    Approximate {
        /// Goal distance of the path's last node.
        distance: f64,
    },
    /// Stopped before the tree grew beyond its start.
    Timeout,
    /// Stopped because it made no progress toward the goal for too long (the model
    /// planner's `stuck_steps` / `stuck_seconds`), or found no way on that its model trusts;
    /// the path ends at the vertex nearest the goal, this far from it, and
    /// [`Solution::reason`] says why.
    Stuck {
        /// Goal distance of the path's last node.
        distance: f64,
    },
    /// The start state is not valid.
    InvalidStart,
    /// The goal lies outside the state space's bounds.
    InvalidGoal,
}

impl PlannerStatus {
    /// A short name: `exact`, `approximate`, `timeout`, `stuck`, `invalid_start`, `invalid_goal`.
    pub fn name(&self) -> &'static str {
        match self {
            PlannerStatus::Exact => "exact",
            PlannerStatus::Approximate { .. } => "approximate",
            PlannerStatus::Timeout => "timeout",
            PlannerStatus::Stuck { .. } => "stuck",
            PlannerStatus::InvalidStart => "invalid_start",
            PlannerStatus::InvalidGoal => "invalid_goal",
        }
    }
}

/// One vertex of the explored tree.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Vertex<S> {
    /// The state.
    pub state: S,
    /// Its parent (`None` for the start).
    pub parent: Option<usize>,
    /// Index of the input that led here from the parent.
    pub input: Option<usize>,
}

/// The explored tree (OMPL's `PlannerData`): vertices, each non-root vertex's edge from its
/// parent carrying the input that made it; what the planner's searches explored, if it runs
/// searches; and the planner's own counts (OMPL's planner properties), in the order it
/// reports them. Reports read these, never the kind of planner.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlannerData<S> {
    /// Vertices; 0 is the start.
    pub vertices: Vec<Vertex<S>>,
    /// What each search explored, in order (the model planner's; empty for the RRT).
    #[serde(default)]
    pub searches: Vec<Explored>,
    /// The planner's counts besides the [`Solution`]'s, by name (for the model planner
    /// `searches`, `repairs`, `expansions`, ...; empty for the RRT).
    #[serde(default)]
    pub counts: Vec<(String, usize)>,
    /// The steps executed and refused, in order, each with why (the model planner's; empty
    /// for the RRT, whose invalid candidates are only counted).
    #[serde(default)]
    pub discarded: Vec<Discarded>,
}

/// A step that was executed and refused: it never joined the path.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Discarded {
    /// The vertex it started from.
    pub from: usize,
    /// Its input.
    pub input: usize,
    /// Why it was refused, in words (`touched obstacle 2`, `tipped over`, ...).
    pub reason: String,
}

/// What one search of a planner that searches a model explored: the states it reached (the
/// first is where it started) with their parents, and the path it chose.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Explored {
    /// Every state reached, `[X, Y, Theta]`, with the index of the state it was reached from.
    pub states: Vec<([f64; 3], Option<usize>)>,
    /// The poses the model predicts along the chosen path, from the start state on.
    pub path: Vec<[f64; 3]>,
    /// The waypoint the search aimed at, or `None` for the goal.
    pub waypoint: Option<[f64; 2]>,
    /// Whether the search reached what it aimed at.
    pub reached: bool,
}

impl<S> PlannerData<S> {
    /// The tree of the start alone.
    pub fn rooted(start: S) -> Self {
        Self {
            vertices: vec![Vertex { state: start, parent: None, input: None }],
            searches: Vec::new(),
            counts: Vec::new(),
            discarded: Vec::new(),
        }
    }

    /// The count named `name`, if the planner reports it.
    pub fn count(&self, name: &str) -> Option<usize> {
        self.counts.iter().find(|(n, _)| n == name).map(|&(_, v)| v)
    }

    /// Edges as `(parent, child, input)`.
    pub fn edges(&self) -> impl Iterator<Item = (usize, usize, usize)> + '_ {
        self.vertices.iter().enumerate().filter_map(|(i, v)| Some((v.parent?, i, v.input?)))
    }

    /// Steps from the start to vertex `end` (one fewer than [`PlannerData::path_to`]'s
    /// vertices, without building the path).
    pub fn depth(&self, end: usize) -> usize {
        let (mut at, mut depth) = (end, 0);
        while let Some(p) = self.vertices[at].parent {
            (at, depth) = (p, depth + 1);
        }
        depth
    }

    /// Vertex indices from the start to `end`.
    pub fn path_to(&self, end: usize) -> Vec<usize> {
        let mut path = vec![end];
        let mut at = end;
        while let Some(p) = self.vertices[at].parent {
            path.push(p);
            at = p;
        }
        path.reverse();
        path
    }
}

/// What a run of the planner produced besides its tree.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// How it ended.
    pub status: PlannerStatus,
    /// Which condition stopped it (`None` for an invalid start or goal).
    pub stop: Option<Stop>,
    /// Vertex indices of the path, start first (empty for an invalid start or goal).
    pub path: Vec<usize>,
    /// Iterations run.
    pub iterations: usize,
    /// Propagations (rollouts) made.
    pub rollouts: usize,
    /// Extensions whose candidates were all invalid.
    pub trapped: usize,
    /// Wall time.
    pub elapsed: Duration,
    /// Wall time spent in propagations (summed over the parallel batches' wall time).
    pub propagation_time: Duration,
    /// Why the planner stopped short of the goal, in words, where it can say more than
    /// [`Solution::stop`] (a stuck run: since when and how far from the goal).
    #[serde(default)]
    pub reason: Option<String>,
}

/// A snapshot handed to a progress callback after every iteration.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Iterations so far.
    pub iterations: usize,
    /// Vertices in the tree.
    pub nodes: usize,
    /// Propagations so far.
    pub rollouts: usize,
    /// Smallest goal distance so far.
    pub best_distance: f64,
    /// Wall time so far.
    pub elapsed: Duration,
}
