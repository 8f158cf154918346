//! Why a simulation could not be built or run.

use crate::bounds::Bounds;
use crate::state::Pose2;
use thiserror::Error;

/// Why a simulation could not be built or run.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SimError {
    /// A duration that is not a positive finite number of seconds.
    #[error("duration must be a positive number of seconds, got {0}")]
    BadDuration(f64),
    /// A recording rate that is not a positive finite number of samples per second.
    #[error("recording rate must be a positive number of samples per second, got {0}")]
    BadRate(f64),
    /// An obstacle of non-positive or non-finite size, or with a non-finite position.
    #[error("obstacle {index}: {what}")]
    BadObstacle {
        /// Index of the obstacle.
        index: usize,
        /// What is wrong.
        what: String,
    },
    /// Bounds that are empty or not finite.
    #[error("bounds min {:?} to max {:?}: each coordinate of min must be finite and below max's", .0.min, .0.max)]
    BadBounds(Bounds),
    /// A setting that cannot work (non-positive time step, ...).
    #[error("simulation setting {name} = {value} is not allowed: {why}")]
    BadConfig {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why not.
        why: &'static str,
    },
    /// A state made for another robot.
    #[error("the state has {got} joints, the robot {expected}")]
    StateMismatch {
        /// The robot's joint count.
        expected: usize,
        /// The state's.
        got: usize,
    },
    /// Body poses that are not one pose per body of the robot.
    #[error("expected {expected} body poses (x, y, z, qx, qy, qz, qw), one per body, got {got}")]
    BodyPoseCount {
        /// The robot's body count.
        expected: usize,
        /// How many poses were given.
        got: usize,
    },
    /// A body pose with a non-finite number or a zero quaternion.
    #[error("body pose {index} {pose:?} is not a pose: {why}")]
    BadBodyPose {
        /// Which pose (body order).
        index: usize,
        /// The pose given.
        pose: [f32; 7],
        /// What is wrong.
        why: &'static str,
    },
    /// A start pose that is not finite.
    #[error("start pose {0:?} is not finite")]
    BadPose(Pose2),
    /// A change of bonds that cannot be made, or a state's structure that is not a robot.
    #[error("bonds: {0}")]
    Rebond(mtran_core::robot::RobotError),
    /// A state whose structure ([`SimState::topology`](crate::SimState::topology)) has other
    /// modules than the simulator's robot.
    #[error("the state's structure has other modules than the robot `{robot}`")]
    OtherModules {
        /// The simulator's robot.
        robot: String,
    },
    /// A joint path that cannot be followed ([`JointPath::validate`](crate::JointPath::validate)).
    #[error("joint path: {0}")]
    BadPath(String),
    /// The caller's stop condition ([`RolloutOptions::stop`](crate::RolloutOptions::stop))
    /// became true during a rollout or a settle.
    #[error("cancelled")]
    Cancelled,
}
