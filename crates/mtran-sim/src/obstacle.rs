//! A static box obstacle, and its geometry on the ground.

use crate::error::SimError;
use serde::{Deserialize, Serialize};

/// A static box obstacle, in `u` and degrees.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Centre of the box, u (`z` is the height of the centre above the ground).
    pub center: [f64; 3],
    /// Full extents along its own x, y, z, u.
    pub size: [f64; 3],
    /// Turn about the vertical, degrees.
    #[serde(default)]
    pub yaw_deg: f64,
}

impl Obstacle {
    /// Checks that the centre and yaw are finite and every size is positive
    /// ([`SimError::BadObstacle`] for obstacle number `index` otherwise).
    pub fn validate(&self, index: usize) -> Result<(), SimError> {
        if self.center.iter().chain(std::iter::once(&self.yaw_deg)).any(|v| !v.is_finite()) {
            return Err(SimError::BadObstacle { index, what: "centre or yaw is not finite".into() });
        }
        if self.size.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(SimError::BadObstacle { index, what: format!("size {:?} must be positive", self.size) });
        }
        Ok(())
    }

    /// The box seen from above, with its underside: what the planners check footprints
    /// against ([`mtran_rrt::model::BoxObstacle`], the one home of that geometry).
    pub fn footprint(&self) -> mtran_rrt::model::BoxObstacle {
        mtran_rrt::model::BoxObstacle {
            center: [self.center[0], self.center[1]],
            size: [self.size[0], self.size[1]],
            yaw_deg: self.yaw_deg,
            underside: self.underside(),
        }
    }

    /// Distance across the ground from `(x, y)` to the obstacle's footprint (the box seen from
    /// above, turned by its yaw), u; 0 inside it.
    pub fn footprint_distance(&self, x: f64, y: f64) -> f64 {
        self.footprint().footprint_distance(x, y)
    }

    /// Height of the box's underside above the ground, u.
    pub fn underside(&self) -> f64 {
        self.center[2] - self.size[2] / 2.0
    }

    /// Height of the box's top above the ground, u.
    pub fn top(&self) -> f64 {
        self.center[2] + self.size[2] / 2.0
    }

    /// Whether the underside is above the ground, so that the robot may pass under it.
    pub fn is_overhead(&self) -> bool {
        self.underside() > 0.0
    }

    /// The extent `(lowest, highest)` along the world `X` axis of the box turned by its yaw, u.
    pub fn x_extent(&self) -> (f64, f64) {
        let (c, s) = (self.yaw_deg.to_radians().cos().abs(), self.yaw_deg.to_radians().sin().abs());
        let half = (self.size[0] * c + self.size[1] * s) / 2.0;
        (self.center[0] - half, self.center[0] + half)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn footprint_distance_is_zero_inside_and_euclidean_outside() {
        let o = Obstacle { center: [9.0, 0.0, 2.0], size: [2.0, 4.0, 1.0], yaw_deg: 0.0 };
        assert_eq!(o.footprint_distance(9.5, 1.9), 0.0);
        assert!((o.footprint_distance(12.0, 0.0) - 2.0).abs() < 1e-12);
        assert!((o.footprint_distance(13.0, 6.0) - 5.0).abs() < 1e-12, "corner: 3-4-5");
        // Turned by 90 deg the box is 4 u along x and 2 u along y.
        let t = Obstacle { yaw_deg: 90.0, ..o };
        assert_eq!(t.footprint_distance(10.9, 0.0), 0.0);
        assert!((t.footprint_distance(9.0, 3.0) - 2.0).abs() < 1e-9);
    }

    #[test]
    fn underside_top_and_overhead() {
        let beam = Obstacle { center: [9.0, 0.0, 2.0], size: [2.0, 4.0, 1.0], yaw_deg: 0.0 };
        assert_eq!((beam.underside(), beam.top()), (1.5, 2.5));
        assert!(beam.is_overhead());
        let wall = Obstacle { center: [4.0, 0.0, 1.0], size: [0.4, 6.0, 2.0], yaw_deg: 30.0 };
        assert_eq!((wall.underside(), wall.top()), (0.0, 2.0));
        assert!(!wall.is_overhead(), "a box standing on the ground is not overhead");
        let sunk = Obstacle { center: [0.0, 0.0, -1.0], ..wall };
        assert!(!sunk.is_overhead());
    }

    #[test]
    fn x_extent_follows_the_yaw() {
        let o = Obstacle { center: [5.0, 1.0, 0.5], size: [2.0, 4.0, 1.0], yaw_deg: 0.0 };
        assert_eq!(o.x_extent(), (4.0, 6.0));
        let (lo, hi) = Obstacle { yaw_deg: 90.0, ..o }.x_extent();
        assert!((lo - 3.0).abs() < 1e-12 && (hi - 7.0).abs() < 1e-12);
        let (lo, hi) = Obstacle { yaw_deg: -90.0, ..o }.x_extent();
        assert!((lo - 3.0).abs() < 1e-12 && (hi - 7.0).abs() < 1e-12, "the sign of the turn does not matter");
        // At 45 deg both sides contribute: half = (2 + 4) / 2 * cos 45.
        let (lo, hi) = Obstacle { yaw_deg: 45.0, ..o }.x_extent();
        let half = 3.0 * std::f64::consts::FRAC_1_SQRT_2;
        assert!((lo - (5.0 - half)).abs() < 1e-12 && (hi - (5.0 + half)).abs() < 1e-12);
    }

    #[test]
    fn validate_names_the_obstacle_and_the_problem() {
        let o = Obstacle { center: [5.0, 0.0, 0.5], size: [1.0, 1.0, 1.0], yaw_deg: 0.0 };
        assert_eq!(o.validate(3), Ok(()));
        let e = Obstacle { yaw_deg: f64::NAN, ..o }.validate(3).unwrap_err();
        assert_eq!(e.to_string(), "obstacle 3: centre or yaw is not finite");
        let e = Obstacle { size: [1.0, 0.0, 1.0], center: [f64::INFINITY, 0.0, 0.0], ..o }.validate(0).unwrap_err();
        assert_eq!(e.to_string(), "obstacle 0: centre or yaw is not finite", "position is checked first");
        let e = Obstacle { size: [1.0, -1.0, 1.0], ..o }.validate(1).unwrap_err();
        assert_eq!(e.to_string(), "obstacle 1: size [1.0, -1.0, 1.0] must be positive");
        assert!(Obstacle { size: [1.0, 1.0, f64::NAN], ..o }.validate(0).is_err());
    }
}
