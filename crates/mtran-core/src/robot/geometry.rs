//! The geometry of one module: its joint range, its block frames and its connecting faces (see
//! the module docs of [`crate::robot`]).

use super::description::{Block, Face};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// The joint range of every M-TRAN joint, degrees: `[-JOINT_LIMIT_DEG, +JOINT_LIMIT_DEG]`.
pub const JOINT_LIMIT_DEG: f64 = 90.0;

/// A vector from its components.
pub(super) fn vec3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// The frame of one block, given its module's link frame and the block's physical angle
/// (rad): the link frame moved to the block's centre (`x = -1/2` for A, `+1/2` for B) and
/// turned by the angle about `y` (see the module docs of [`crate::robot`]).
pub fn block_frame(module: &Isometry3<f64>, block: Block, angle: f64) -> Isometry3<f64> {
    let x = match block {
        Block::A => -0.5,
        Block::B => 0.5,
    };
    module
        * Isometry3::from_parts(
            Translation3::new(x, 0.0, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), angle),
        )
}

/// A face's centre and outward normal in its block's frame.
pub(super) fn face_local(block: Block, face: Face) -> (Point3<f64>, Vector3<f64>) {
    match (block, face) {
        (Block::A, Face::End) => (Point3::new(-0.5, 0.0, 0.0), -Vector3::x()),
        (Block::B, Face::End) => (Point3::new(0.5, 0.0, 0.0), Vector3::x()),
        (_, Face::SidePlus) => (Point3::new(0.0, 0.5, 0.0), Vector3::y()),
        (_, Face::SideMinus) => (Point3::new(0.0, -0.5, 0.0), -Vector3::y()),
    }
}
