//! The reference phase of [`Robot::new`](crate::robot::Robot::new): the body the robot's
//! place is read from, and the heading blocks with the robot's forward direction.

use super::ModuleNames;
use super::bodies::{Groups, Tree};
use crate::robot::description::RobotDescription;
use crate::robot::error::RobotError;
use crate::robot::geometry::vec3;
use nalgebra::Vector3;

/// Where the robot is and where it heads, in tree-order bodies.
pub(super) struct Reference {
    /// The reference module's link body.
    pub(super) body: usize,
    /// Each heading block's body, with the robot's forward direction in that body's frame.
    pub(super) heading: Vec<(usize, Vector3<f64>)>,
}

/// Reference and heading: the reference module's link body, and each heading block's body with
/// the robot's forward direction in that body's frame.
pub(super) fn reference_and_heading(
    desc: &RobotDescription,
    names: &ModuleNames,
    groups: &Groups,
    tree: &Tree,
) -> Result<Reference, RobotError> {
    let reference = names.find("the reference".into(), &desc.reference)?;
    let reference_body = tree.new_index[groups.group_count + reference];
    if desc.heading.is_empty() {
        return Err(RobotError::BadReference("heading names no block".into()));
    }
    let forward = vec3(desc.forward);
    if !forward.iter().all(|v| v.is_finite()) || forward.xy().norm() < 1e-6 {
        return Err(RobotError::BadReference("forward must be a finite direction with a horizontal part".into()));
    }
    let forward = forward.normalize();
    let mut heading = Vec::new();
    for h in &desc.heading {
        let m = names.find("heading".into(), &h.module)?;
        let body = tree.new_index[groups.body_of_block(m, h.block)];
        heading.push((body, tree.bodies[body].pose.rotation.inverse() * forward));
    }
    Ok(Reference { body: reference_body, heading })
}
