//! The rectangle of the ground the robot must stay in.

use crate::error::SimError;
use serde::{Deserialize, Serialize};

/// A rectangle of the ground plane the robot must stay in, u.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    /// Lower corner `(x, y)`, u.
    pub min: [f64; 2],
    /// Upper corner `(x, y)`, u.
    pub max: [f64; 2],
}

impl Bounds {
    /// Whether `(x, y)` lies inside.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.min[0] && x <= self.max[0] && y >= self.min[1] && y <= self.max[1]
    }

    /// Checks that the corners are finite and the rectangle is not empty
    /// ([`SimError::BadBounds`] otherwise).
    pub fn validate(&self) -> Result<(), SimError> {
        let finite = self.min.iter().chain(&self.max).all(|v| v.is_finite());
        if finite && self.min[0] < self.max[0] && self.min[1] < self.max[1] {
            Ok(())
        } else {
            Err(SimError::BadBounds(*self))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validate_rejects_empty_and_non_finite_bounds() {
        assert_eq!(Bounds { min: [0.0, 0.0], max: [1.0, 2.0] }.validate(), Ok(()));
        for b in [
            Bounds { min: [1.0, 0.0], max: [0.0, 1.0] },
            Bounds { min: [0.0, 1.0], max: [1.0, 1.0] },
            Bounds { min: [f64::NAN, 0.0], max: [1.0, 1.0] },
            Bounds { min: [0.0, 0.0], max: [f64::INFINITY, 1.0] },
        ] {
            assert!(matches!(b.validate(), Err(SimError::BadBounds(_))), "{b:?}");
        }
    }

    #[test]
    fn contains_includes_the_edges() {
        let b = Bounds { min: [-1.0, -2.0], max: [1.0, 2.0] };
        assert!(b.contains(0.0, 0.0) && b.contains(1.0, -2.0));
        assert!(!b.contains(1.0001, 0.0) && !b.contains(0.0, -2.1));
    }
}
