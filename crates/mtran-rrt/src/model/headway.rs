//! Whether the walk is still getting anywhere: the best distance to the goal seen so far
//! (along the heuristic grid's way, so that a detour round a wall counts as progress) and,
//! within the goal's position tolerance, the best heading error; a run that has improved
//! neither by [`MIN_GAIN`] (or [`MIN_TURN_GAIN_DEG`]) within the last `stuck_steps`
//! executions or `stuck_seconds` stops as stuck, with the path to its best vertex.

use super::heuristic::CostGrid;
use crate::se2::PoseGoal;
use std::time::{Duration, Instant};

/// The least gain in distance to the goal (along the grid's way) that counts as progress, u.
pub const MIN_GAIN: f64 = 0.5;

/// The least gain in heading error that counts as progress within the position tolerance,
/// degrees.
pub const MIN_TURN_GAIN_DEG: f64 = 10.0;

/// The walk's best so far and when it last improved.
pub(super) struct Headway {
    /// Grid cost of [`MIN_GAIN`] at the fastest step's pace.
    gain: f64,
    /// The least grid cost-to-go seen, and the vertex it was seen at.
    best_cost: f64,
    best_vertex: usize,
    /// The least heading error seen within the position tolerance.
    best_turn: f64,
    /// Executions made, and the moment, from which progress is counted: the last progress,
    /// or a [`Headway::restart`] after it.
    at_rollouts: usize,
    at_time: Instant,
    /// Executions made at the last progress itself (what the stuck message reports).
    progress_rollouts: usize,
}

impl Headway {
    /// The headway of a walk starting at vertex 0, `pose`; `gain` is the grid cost of
    /// [`MIN_GAIN`].
    pub(super) fn new(grid: &CostGrid, goal: &PoseGoal, pose: [f64; 3], gain: f64) -> Self {
        let mut h = Headway {
            gain,
            best_cost: f64::INFINITY,
            best_vertex: 0,
            best_turn: f64::INFINITY,
            at_rollouts: 0,
            at_time: Instant::now(),
            progress_rollouts: 0,
        };
        h.saw(grid, goal, pose, 0, 0);
        h
    }

    /// Records vertex `vertex` at `pose`, reached after `rollouts` executions.
    pub(super) fn saw(&mut self, grid: &CostGrid, goal: &PoseGoal, pose: [f64; 3], vertex: usize, rollouts: usize) {
        let cost = grid.at(pose[0], pose[1]);
        let (dp, dh) = goal.errors(pose[0], pose[1], pose[2]);
        let mut progress = false;
        if cost.is_finite() && cost < self.best_cost {
            progress = cost <= self.best_cost - self.gain || !self.best_cost.is_finite();
            (self.best_cost, self.best_vertex) = (cost, vertex);
        }
        if dp <= goal.position_tolerance && dh < self.best_turn {
            progress |= dh <= self.best_turn - MIN_TURN_GAIN_DEG || !self.best_turn.is_finite();
            self.best_turn = dh;
        }
        if progress {
            (self.at_rollouts, self.at_time, self.progress_rollouts) = (rollouts, Instant::now(), rollouts);
        }
    }

    /// Counts progress afresh from now, after `rollouts` executions (the walk goes on
    /// another way: [`super::planner`]'s loosened trust rule).
    pub(super) fn restart(&mut self, rollouts: usize) {
        (self.at_rollouts, self.at_time) = (rollouts, Instant::now());
    }

    /// Why the walk is stuck after `rollouts` executions, if it is: no progress within
    /// `steps` executions or `seconds`.
    pub(super) fn stuck(&self, rollouts: usize, steps: usize, seconds: f64) -> Option<String> {
        if !self.stalled(rollouts, steps, seconds) {
            return None;
        }
        let (n, t) = (rollouts - self.at_rollouts, self.at_time.elapsed());
        let (what, limit) = if n >= steps {
            (format!("{n} executed steps"), "stuck_steps")
        } else {
            (format!("{:.1} s", t.as_secs_f64()), "stuck_seconds")
        };
        let afresh = if self.at_rollouts > self.progress_rollouts {
            format!(", counted afresh from step {}, where the walk went on another way", self.at_rollouts)
        } else {
            String::new()
        };
        Some(format!(
            "no progress toward the goal in the last {what} ({limit}{afresh}): the best was {:.2} u along the way \
             from it, after {} steps",
            self.best_cost / self.gain * MIN_GAIN,
            self.progress_rollouts
        ))
    }

    /// The vertex nearest the goal along the way.
    pub(super) fn best_vertex(&self) -> usize {
        self.best_vertex
    }

    /// Its grid cost-to-go.
    pub(super) fn best_cost(&self) -> f64 {
        self.best_cost
    }

    /// The grid cost of [`MIN_GAIN`].
    pub(super) fn gain(&self) -> f64 {
        self.gain
    }

    /// Whether `steps` executions or `seconds` have passed, after `rollouts` executions,
    /// since progress was last counted (the last progress, or a restart).
    pub(super) fn stalled(&self, rollouts: usize, steps: usize, seconds: f64) -> bool {
        rollouts - self.at_rollouts >= steps || self.at_time.elapsed() >= Duration::from_secs_f64(seconds)
    }
}

#[cfg(test)]
mod tests {
    use super::super::world::BoxWorld;
    use super::*;

    #[test]
    fn a_walk_counted_afresh_still_says_when_it_last_made_progress() {
        let field = BoxWorld { min: [-10.0, -10.0], max: [10.0, 10.0], obstacles: vec![], body_radius: 0.7 };
        let goal =
            PoseGoal { position: [8.0, 0.0], heading_deg: 0.0, position_tolerance: 0.6, heading_tolerance_deg: 30.0 };
        let grid = CostGrid::build(&field, &goal, 1.0, &|_| 1.0, 1.0, 2.0, 0.25);
        let gain = grid.at(0.0, 0.0) - grid.at(MIN_GAIN, 0.0);
        let mut h = Headway::new(&grid, &goal, [0.0, 0.0, 0.0], gain);
        h.saw(&grid, &goal, [2.0, 0.0, 0.0], 1, 40);
        assert!(h.stuck(100, 80, 1e9).is_none(), "60 steps without progress: not yet");
        h.restart(200);
        assert!(h.stuck(250, 80, 1e9).is_none(), "counted afresh from step 200");
        let why = h.stuck(280, 80, 1e9).expect("80 steps after the restart");
        assert!(why.contains("after 40 steps"), "the last progress, not the restart: {why}");
        assert!(why.contains("counted afresh from step 200"), "{why}");
        assert_eq!(h.best_vertex(), 1);
    }
}
