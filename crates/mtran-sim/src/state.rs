//! The compact, exact state of a simulated robot and its planar pose. (What a rollout returns
//! is in `rollout.rs`, why a motion is invalid in `validity.rs`; both are re-exported here.)

use mtran_core::params::CoherentParams;
use mtran_core::robot::RobotDescription;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A body pose: translation (m) and unit quaternion `(x, y, z, w)`, in the physics' own `f32`.
pub type BodyPose = [f32; 7];

/// All that is needed to continue a simulation exactly: the root body's pose, every joint's
/// coordinate, the generalised velocities, the oscillator phases, the parameters in force and
/// the simulated time. The other bodies' poses follow from the joint coordinates by forward
/// kinematics; contacts are recomputed from the poses.
///
/// A rollout from a state always rebuilds a fresh world from it, so the same state and
/// parameters give a bit-identical rollout on any thread and in any order.
/// About 1 KB for the nine-module robot (see [`SimState::approx_bytes`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimState {
    /// Pose of the root body of the joint tree.
    pub root_pose: BodyPose,
    /// Joint coordinates (rad), in the robot's joint order.
    pub joint_coords: Vec<f32>,
    /// Generalised velocities of the multibody: 6 for the free root, then one per joint.
    pub velocities: Vec<f32>,
    /// Oscillator phases, rad.
    pub phases: Vec<f64>,
    /// The parameters in force.
    pub params: CoherentParams,
    /// Simulated time, s.
    pub time: f64,
    /// The robot's structure when its bonds have changed since the simulator's robot was
    /// built ([`Simulator::rebond`](crate::Simulator::rebond)): the derived description of the
    /// structure it has become (its modules posed as at the change, its bonds). `None`: the
    /// simulator's own robot. A rollout from a state of another structure runs in a world
    /// built for it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub topology: Option<Arc<RobotDescription>>,
}

impl SimState {
    /// Heap and inline size in bytes, for memory budgets.
    pub fn approx_bytes(&self) -> usize {
        std::mem::size_of::<Self>() + self.joint_coords.len() * 4 + self.velocities.len() * 4 + self.phases.len() * 8
    }
}

/// The planar pose of the robot: Module 1's position (u) and the robot's heading (degrees in
/// `(-180, 180]` as the simulator reports it). The one planar pose type of the project,
/// defined with the rest of SE(2) in [`mtran_rrt::se2`].
pub use mtran_rrt::se2::Pose2;

pub use crate::rollout::{BodyFrame, Frame, Rollout, RolloutOptions};
pub use crate::validity::Invalid;
