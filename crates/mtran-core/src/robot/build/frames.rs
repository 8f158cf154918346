//! The first phase of [`Robot::new`](crate::robot::Robot::new): the frames of the modules
//! and their blocks in the assembled robot, each module's values checked.

use crate::robot::description::{Block, ModuleDesc, RobotDescription};
use crate::robot::error::RobotError;
use crate::robot::geometry::{JOINT_LIMIT_DEG, block_frame, vec3};
use crate::units::deg;
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion};

/// The frames of the modules and their blocks in the assembled robot.
pub(super) struct Frames {
    /// Each module's link frame.
    pub(super) modules: Vec<Isometry3<f64>>,
    /// Each module's block frames, A then B.
    pub(super) blocks: Vec<[Isometry3<f64>; 2]>,
}

/// Module frames and block frames.
pub(super) fn module_frames(desc: &RobotDescription) -> Result<Frames, RobotError> {
    let mut block_poses = Vec::with_capacity(desc.modules.len());
    let mut module_poses = Vec::with_capacity(desc.modules.len());
    for m in &desc.modules {
        let pose = module_frame(m)?;
        block_poses
            .push([block_frame(&pose, Block::A, deg(m.angles[0])), block_frame(&pose, Block::B, deg(m.angles[1]))]);
        module_poses.push(pose);
    }
    Ok(Frames { modules: module_poses, blocks: block_poses })
}

/// One module's link frame: its values finite, its axes sound, its angles in the joint range.
fn module_frame(m: &ModuleDesc) -> Result<Isometry3<f64>, RobotError> {
    let bad = |what: &str| RobotError::BadModule { module: m.name.clone(), what: what.to_string() };
    let all = m.position.iter().chain(&m.x_axis).chain(&m.joint_axis).chain(&m.angles);
    if all.clone().any(|v| !v.is_finite()) {
        return Err(bad("a position, axis or angle is not a finite number"));
    }
    let (x, y) = (vec3(m.x_axis), vec3(m.joint_axis));
    if x.norm() < 1e-9 || y.norm() < 1e-9 {
        return Err(bad("an axis is zero"));
    }
    let (x, y) = (x.normalize(), y.normalize());
    if x.dot(&y).abs() > 1e-6 {
        return Err(bad("x_axis and joint_axis are not perpendicular"));
    }
    if m.angles.iter().any(|a| a.abs() > JOINT_LIMIT_DEG + 1e-9) {
        return Err(bad("an assembled angle is outside +-90 deg"));
    }
    let rot = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, x.cross(&y)]));
    Ok(Isometry3::from_parts(
        Translation3::new(m.position[0], m.position[1], m.position[2]),
        UnitQuaternion::from_rotation_matrix(&rot),
    ))
}
