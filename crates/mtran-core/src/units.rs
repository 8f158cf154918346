//! Units and conversions.
//!
//! Robot descriptions, scenarios and every public parameter speak in `u` (the edge of one
//! M-TRAN block) and in degrees; the physics runs in SI and the oscillators in radians.

/// The unit length `u` in metres: the edge of one M-TRAN II block (60 mm).
pub const U: f64 = 0.06;

/// Degrees to radians.
#[inline]
pub fn deg(x: f64) -> f64 {
    x.to_radians()
}

/// Wraps an angle in radians into `(-pi, pi]`.
#[inline]
pub fn wrap_pi(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let mut w = a.rem_euclid(tau);
    if w > std::f64::consts::PI {
        w -= tau;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn wrap_pi_stays_in_range() {
        for i in -100..100 {
            let a = i as f64 * 0.37;
            let w = wrap_pi(a);
            assert!(w > -std::f64::consts::PI - 1e-12 && w <= std::f64::consts::PI + 1e-12);
            assert!(
                ((a - w) / std::f64::consts::TAU).fract().abs() < 1e-9
                    || ((a - w) / std::f64::consts::TAU).fract().abs() > 1.0 - 1e-9
            );
        }
    }
}
