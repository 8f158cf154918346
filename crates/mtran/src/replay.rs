//! A path replayed in a fresh simulation, and what it shows: whether it reaches the goal,
//! whether it touches anything, and which steps pass under an overhead obstacle.

use mtran_core::params::CoherentParams;
use mtran_sim::{Obstacle, Rollout};
use serde::{Deserialize, Serialize};

/// The outcome of replaying a path in a fresh simulation ([`crate::System::replay`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Replay {
    /// Whether the replay ends inside the goal region.
    pub reached_goal: bool,
    /// Steps of the replay that were invalid (touched an obstacle, left the bounds, tipped).
    pub collisions: usize,
    /// Final pose `[X, Y, Theta]`.
    pub final_pose: [f64; 3],
    /// Whether the replay was cancelled before its end (it then confirms nothing).
    pub cancelled: bool,
    /// The rollouts of the path's steps, in order.
    #[serde(skip)]
    pub steps: Vec<Rollout>,
}

/// A path step with the robot under an overhead obstacle: see
/// [`Replay::steps_under_overhead`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct UnderStep {
    /// Index of the step along the path (0 is the first input).
    pub step: usize,
    /// The step's input index.
    pub input: usize,
    /// Whether that input keeps the flat stance ([`mtran_core::stance::Stance::is_flat`]).
    pub flat: bool,
}

impl Replay {
    /// Whether the replay confirms the path: it ran to its end (not cancelled), reached the
    /// goal and touched nothing. The one rule of a confirmed path, for
    /// [`PlanRun::solved`](crate::PlanRun::solved) and the benchmarks' `replay_confirmed`.
    pub fn confirms(&self) -> bool {
        self.reached_goal && self.collisions == 0 && !self.cancelled
    }

    /// The steps that have a block of the robot over the footprint of an overhead obstacle
    /// ([`Obstacle::is_overhead`]) at any of the step's snapshots, with whether the step's
    /// input keeps the flat stance. `path` holds the steps' input indices into `inputs`. In
    /// fig12 a step with the robot's middle under the bar must be flat (the legged stance
    /// does not fit); one with only an end of the robot under it need not be.
    pub fn steps_under_overhead(
        &self,
        obstacles: &[Obstacle],
        inputs: &[CoherentParams],
        path: &[usize],
    ) -> Vec<UnderStep> {
        let overhead: Vec<&Obstacle> = obstacles.iter().filter(|o| o.is_overhead()).collect();
        let mut out = Vec::new();
        for (k, (step, &input)) in self.steps.iter().zip(path).enumerate() {
            let under = step
                .frames
                .iter()
                .any(|f| f.blocks.iter().any(|b| overhead.iter().any(|o| o.footprint_distance(b[0], b[1]) == 0.0)));
            if under {
                out.push(UnderStep { step: k, input, flat: inputs[input].stance().is_flat() });
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::Replay;

    #[test]
    fn only_a_replay_run_to_its_end_in_the_goal_touching_nothing_confirms() {
        let done = Replay { reached_goal: true, collisions: 0, final_pose: [0.0; 3], cancelled: false, steps: vec![] };
        assert!(done.confirms());
        assert!(!Replay { cancelled: true, ..done.clone() }.confirms());
        assert!(!Replay { collisions: 1, ..done.clone() }.confirms());
        assert!(!Replay { reached_goal: false, ..done }.confirms());
    }
}
