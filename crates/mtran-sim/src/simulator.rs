//! The M-TRAN robot in Rapier: the [`Simulator`] and what it holds.
//!
//! Building the template world is in the `world` module, rollouts and settling in `rollout`,
//! the per-step validity check in `validity`, and moving states in and out of worlds in
//! `restore`.

use crate::config::{Bounds, Obstacle, SimConfig};
use crate::world::Sets;
use mtran_core::robot::Robot;
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;
use std::sync::Arc;

pub use crate::error::SimError;

/// A rigid body's mass properties as the physics uses them (its colliders' and, for a link,
/// its own), in the body's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyMass {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the body's frame, m.
    pub com: Point3<f64>,
    /// Principal moments of inertia about the centre of mass, kg m^2.
    pub principal_inertia: Vector3<f64>,
    /// The principal axes: the rotation from the principal frame to the body's frame.
    pub principal_frame: UnitQuaternion<f64>,
}

/// A simulator of one robot among fixed obstacles.
///
/// It holds a template world (robot at its assembled pose resting above the ground, the
/// ground, the obstacles). Every [`Simulator::rollout`] clones the template, restores the
/// given [`SimState`](crate::SimState) into it, and steps; nothing carries over between
/// rollouts, so results do not depend on what ran before or on which thread runs them.
/// `Simulator` is `Send + Sync`.
///
/// # Example
/// ```no_run
/// use mtran_core::prelude::*;
/// use mtran_sim::{Pose2, RolloutOptions, SimConfig, Simulator};
/// let sim = Simulator::new(Robot::nine_module(), SimConfig::default(), vec![], None).unwrap();
/// let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
/// let r = sim.rollout(&start, &CoherentParams::preset("fig5").unwrap(), 2.0, &RolloutOptions::default()).unwrap();
/// println!("moved to {:?}", r.final_pose());
/// ```
pub struct Simulator {
    pub(crate) robot: Arc<Robot>,
    pub(crate) config: SimConfig,
    pub(crate) obstacles: Vec<Obstacle>,
    pub(crate) bounds: Option<Bounds>,
    pub(crate) template: Sets,
    pub(crate) integration: IntegrationParameters,
    pub(crate) body_handles: Vec<RigidBodyHandle>,
    pub(crate) joint_handles: Vec<MultibodyJointHandle>,
    /// Per joint: its frame (anchor, `x` along the axis) in the child body's frame (m).
    pub(crate) joint_frames: Vec<Isometry3<f64>>,
    pub(crate) obstacle_colliders: Vec<ColliderHandle>,
    pub(crate) robot_colliders: Vec<ColliderHandle>,
    /// Per block (module * 2 + block index): its collider.
    pub(crate) block_colliders: Vec<ColliderHandle>,
    /// Per block (module * 2 + block index): body index and pose in the body frame (m).
    pub(crate) blocks: Vec<(usize, Isometry3<f64>)>,
    /// Module 1's up axis in the reference body's frame.
    pub(crate) reference_up: Vector3<f64>,
    /// Template pose of each body (m), for the start state.
    pub(crate) template_poses: Vec<Isometry3<f64>>,
    /// The derived description this simulator was built for, when it simulates a structure
    /// a change of bonds made (what the states it captures carry), else `None`.
    pub(crate) topology: Option<Arc<mtran_core::robot::RobotDescription>>,
}

impl Simulator {
    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The settings.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// The bounds, if any.
    pub fn bounds(&self) -> Option<Bounds> {
        self.bounds
    }

    /// Where each block sits, indexed `module * 2 + block` (A = 0, B = 1): the index of the
    /// rigid body it belongs to ([`Robot::bodies`] order) and its pose in that body's frame
    /// (m). A block's shape in its own frame is the half cube on the side of its end face
    /// (`x < 0` for A, `x > 0` for B) and the half cylinder of radius 1/2 u about `y` on the
    /// side of the link.
    pub fn block_placements(&self) -> &[(usize, Isometry3<f64>)] {
        &self.blocks
    }

    /// Body `index`'s pose in the template world (the assembled robot resting above the
    /// origin), m.
    pub fn template_pose(&self, index: usize) -> Isometry3<f64> {
        self.template_poses[index]
    }

    /// Body `index`'s mass properties in the physics model.
    ///
    /// # Panics
    /// If `index` is not a body of the robot.
    pub fn body_mass(&self, index: usize) -> BodyMass {
        // As the first physics step computes them: the colliders' and the body's own.
        let mut body = self.template.bodies[self.body_handles[index]].clone();
        body.recompute_mass_properties_from_colliders(&self.template.colliders);
        let mp = &body.mass_properties().local_mprops;
        let (c, i, f) = (mp.local_com, mp.principal_inertia(), mp.principal_inertia_local_frame);
        BodyMass {
            mass: mp.mass() as f64,
            com: Point3::new(c.x as f64, c.y as f64, c.z as f64),
            principal_inertia: Vector3::new(i.x as f64, i.y as f64, i.z as f64),
            principal_frame: UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                f.w as f64, f.x as f64, f.y as f64, f.z as f64,
            )),
        }
    }

    /// Joint `index`'s frame in its child body's frame (m): the origin on the axis (the
    /// block's centre), `x` along [`JointInfo::axis`](mtran_core::robot::JointInfo::axis). The
    /// joint coordinate turns the child about this `x`, right-handed, relative to the parent.
    ///
    /// # Panics
    /// If `index` is not a joint of the robot.
    pub fn joint_frame(&self, index: usize) -> Isometry3<f64> {
        self.joint_frames[index]
    }
}
