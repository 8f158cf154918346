//! # mtran-sim
//!
//! M-TRAN modular robots in Rapier: a [`Simulator`] builds the robot of a
//! [`mtran_core::robot::Robot`] description as one multibody (bonded blocks merged into rigid
//! bodies, one revolute joint per actuator with a force-based motor, self-contacts off) on a
//! ground plane among static box obstacles, drives it with the oscillator network, and rolls it
//! out from compact, exact [`SimState`]s.
//!
//! Lengths at the public boundary are in `u` and angles in degrees; the physics runs in SI.
#![warn(missing_docs)]

mod bounds;
pub mod config;
mod docking;
mod error;
mod geometry;
mod obstacle;
mod path;
mod restore;
mod rollout;
pub mod simulator;
pub mod state;
mod validity;
mod world;

pub use config::{Bounds, GRAVITY, MotorConfig, Obstacle, SimConfig};
pub use geometry::block_shape;
pub use path::JointPath;
pub use rollout::{BondEvent, gait_height};
pub use simulator::{BodyMass, SimError, Simulator};
pub use state::{BodyFrame, BodyPose, Frame, Invalid, Pose2, Rollout, RolloutOptions, SimState};

/// The physics engine this simulator runs, by crate and version (rapier3d and its collision
/// library parry3d, as `Cargo.lock` pins them): results depend on it, so it is part of every
/// motion model's key. A test checks it against `Cargo.lock`.
pub const PHYSICS_ENGINE: &str = "rapier3d 0.36.1, parry3d 0.31.1";
