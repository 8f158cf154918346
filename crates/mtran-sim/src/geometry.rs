//! Conversions between the project's `f64` poses and the physics' `f32` ones, and the block's
//! convex shape.

use crate::state::BodyPose;
use mtran_core::units::U;
use nalgebra::Isometry3;
use rapier3d::prelude::*;

/// An `f64` pose (m) as the physics' `f32` pose.
pub(crate) fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let iso32: Isometry3<f32> = iso.cast::<f32>();
    iso32.into()
}

/// The physics' `f32` pose as an `f64` pose (m).
pub(crate) fn from_pose(p: &Pose) -> Isometry3<f64> {
    let iso: Isometry3<f32> = (*p).into();
    iso.cast::<f64>()
}

/// A pose packed as translation and quaternion `(x, y, z, w)`.
pub(crate) fn pack(p: &Pose) -> BodyPose {
    let t = p.translation;
    let r = p.rotation;
    [t.x, t.y, t.z, r.x, r.y, r.z, r.w]
}

/// A packed pose back as a pose (the quaternion normalised).
pub(crate) fn unpack(b: &BodyPose) -> Pose {
    Pose::from_parts(Vector::new(b[0], b[1], b[2]), Rotation::from_xyzw(b[3], b[4], b[5], b[6]).normalize())
}

/// An `f64` pose with its translation scaled from u to m.
pub(crate) fn scale_to_m(iso: &Isometry3<f64>) -> Isometry3<f64> {
    let mut i = *iso;
    i.translation.vector *= U;
    i
}

/// The points whose convex hull is a block in its own frame (u): the end half a half-cube
/// (four corners on each side face), the link half a half-cylinder of radius 1/2 u about the
/// joint axis (`y`, nine points of its arc on each side). `end_x` is on the side of the end
/// (negative for block A, positive for B). The collider is their hull; drawings use it too.
pub fn block_shape(end_x: f64) -> Vec<[f64; 3]> {
    let s = end_x.signum();
    let mut pts = Vec::new();
    for y in [-0.5, 0.5] {
        for z in [-0.5, 0.5] {
            pts.push([s * 0.5, y, z]);
        }
        for k in 0..=8 {
            let a = std::f64::consts::PI * (k as f64 / 8.0 - 0.5);
            pts.push([-s * 0.5 * a.cos(), y, 0.5 * a.sin()]);
        }
    }
    pts
}

/// [`block_shape`] in metres, as the physics' points.
pub(crate) fn block_points(end_x: f64) -> Vec<Vector> {
    block_shape(end_x).iter().map(|p| Vector::new((p[0] * U) as f32, (p[1] * U) as f32, (p[2] * U) as f32)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    #[test]
    fn pack_and_unpack_round_trip() {
        let iso = Isometry3::from_parts(
            Vector3::new(0.1, -0.2, 0.3).into(),
            UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1),
        );
        let p = to_pose(&iso);
        assert_eq!(unpack(&pack(&p)), p);
        let back = from_pose(&p);
        assert!((back.translation.vector - iso.translation.vector).norm() < 1e-7);
        assert!(back.rotation.angle_to(&iso.rotation) < 1e-6);
    }

    #[test]
    fn the_block_spans_one_unit() {
        for end_x in [-0.5, 0.5] {
            let pts = block_points(end_x);
            assert_eq!(pts.len(), 2 * (2 + 9));
            let max = |f: fn(&Vector) -> f32| pts.iter().map(f).fold(f32::MIN, f32::max);
            let min = |f: fn(&Vector) -> f32| pts.iter().map(f).fold(f32::MAX, f32::min);
            for (lo, hi) in [(min(|p| p.x), max(|p| p.x)), (min(|p| p.y), max(|p| p.y)), (min(|p| p.z), max(|p| p.z))] {
                assert!(((hi - lo) as f64 - U).abs() < 1e-6, "{lo} {hi}");
            }
            // The flat end is on the side of `end_x`.
            let end = if end_x < 0.0 { min(|p| p.x) } else { max(|p| p.x) };
            assert_eq!(pts.iter().filter(|p| p.x == end).count(), 4);
        }
    }
}
