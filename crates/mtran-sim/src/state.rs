//! The compact, exact state of a simulated robot, and what a rollout returns.

use mtran_core::params::CoherentParams;
use serde::{Deserialize, Serialize};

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
}

impl SimState {
    /// Heap and inline size in bytes, for memory budgets.
    pub fn approx_bytes(&self) -> usize {
        std::mem::size_of::<Self>() + self.joint_coords.len() * 4 + self.velocities.len() * 4 + self.phases.len() * 8
    }
}

/// The planar pose of the robot: Module 1's position and the robot's heading.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose2 {
    /// `X`, u.
    pub x: f64,
    /// `Y`, u.
    pub y: f64,
    /// Heading `Theta`, degrees in `(-180, 180]`.
    pub theta_deg: f64,
}

/// Why a rollout's motion is not acceptable to a planner.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Invalid {
    /// A part of the robot touched an obstacle.
    Collision,
    /// Module 1 left the bounds.
    OutOfBounds,
    /// Module 1's up axis turned further from vertical than the configured angle.
    Tipped,
    /// The simulation produced NaN or an absurd velocity.
    BlowUp,
}

/// A snapshot of the robot for drawing: every block's centre and orientation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Simulated time, s.
    pub time: f64,
    /// Per block: centre (u) and unit quaternion `(x, y, z, w)`.
    pub blocks: Vec<[f64; 7]>,
}

/// The result of [`crate::Simulator::rollout`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rollout {
    /// The state at the end (or where the rollout stopped, if invalid).
    pub end: SimState,
    /// Sample times, s.
    pub times: Vec<f64>,
    /// Module 1's pose at each sample time.
    pub poses: Vec<Pose2>,
    /// Joint angles at each sample time, degrees, in actuator order and in the actuators'
    /// convention (the oscillator output `a` they follow; for the nine-module robot positive
    /// bends a leg toward the ground).
    pub joints: Vec<Vec<f64>>,
    /// Highest point of the robot above the ground over the rollout, u.
    pub max_height: f64,
    /// A few snapshots of the robot for drawing (start, quarter points, end).
    pub frames: Vec<Frame>,
    /// What made the motion invalid, if anything (the rollout stops there).
    pub invalid: Option<Invalid>,
}

impl Rollout {
    /// The final pose.
    pub fn final_pose(&self) -> Pose2 {
        *self.poses.last().expect("a rollout has at least its start sample")
    }

    /// Displacement from the first sample to the last: along the starting heading (u), across
    /// it (u, positive to the left) and the heading change (degrees, in `[-180, 180)`).
    pub fn displacement(&self) -> (f64, f64, f64) {
        let (a, b) = (self.poses[0], self.final_pose());
        let h = a.theta_deg.to_radians();
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let turn = (b.theta_deg - a.theta_deg + 540.0).rem_euclid(360.0) - 180.0;
        (dx * h.cos() + dy * h.sin(), -dx * h.sin() + dy * h.cos(), turn)
    }

    /// Whether nothing made it invalid.
    pub fn is_valid(&self) -> bool {
        self.invalid.is_none()
    }
}
