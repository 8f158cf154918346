//! The stance of the coherent structure: the posture the legs oscillate about.
//!
//! In the coherent structure of the nine-module robot (the paper's Fig. 3) every leg takes the
//! same offsets `beta1..4`, numbered from the body core (1) to the leg tip (4), and a positive
//! offset bends the outer part of the leg toward the ground. Those four offsets are the robot's
//! *stance*: whatever the amplitudes, phases and speed, they decide what the robot stands on.
//! With the legs straight or bent up (`beta2..4` all at or below 0) the rails and the body core
//! lie on the ground and the gaits are snake-like; with the legs curled down (for example
//! `{0, 10, 20, 40}`) the body core stands on the four leg tips and the gaits are legged.
//!
//! The paper's Table I (the crate's `data/table1.ron`) offers three
//! stances: `{0, 0, 0, 0}` and `{0, -5, -5, -5}`, both flat, and `{0, 10, 20, 40}`, legged.
//! An input moves the robot very differently from one stance and from another, and the first
//! seconds of a change of stance go into the change, so the planner's input model keeps its
//! statistics per stance ([`Stance::key`]).
//!
//! # Example
//! ```
//! use mtran_core::prelude::*;
//! let walk = CoherentParams::preset("fig6").unwrap().stance();
//! assert_eq!(walk.beta, [0.0, 10.0, 20.0, 40.0]);
//! assert!(walk.is_legged());
//! assert!(CoherentParams::preset("fig5").unwrap().stance().is_flat());
//! ```

/// The offsets `beta1..4` of the legs, degrees: the posture the legs oscillate about (see the
/// [module docs](self)). Taken from parameters with
/// [`CoherentParams::stance`](crate::params::CoherentParams::stance).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stance {
    /// The leg offsets `beta1..4`, degrees (1 next to the body core, 4 at the leg tip).
    pub beta: [f64; 4],
}

impl Stance {
    /// A key for the stance: the offsets rounded to thousandths of a degree, folded into one
    /// number. Equal stances have equal keys, and the three stances of Table I have three
    /// different keys. The planner's input model is keyed by it, so its value is fixed.
    pub fn key(&self) -> u64 {
        self.beta.iter().fold(0u64, |h, b| h.wrapping_mul(1_000_003) ^ (b * 1000.0).round() as i64 as u64)
    }

    /// Whether the stance is flat: `beta2`, `beta3` and `beta4` all at or below 0, so the legs
    /// do not curl down and the body core lies on the ground. (`beta1`, at the body core, is
    /// 0 in every stance of Table I and does not enter.)
    pub fn is_flat(&self) -> bool {
        self.beta[1..4].iter().all(|&v| v <= 0.0)
    }

    /// Whether the stance is legged (not flat): a leg curls down and the body core stands on
    /// the leg tips.
    pub fn is_legged(&self) -> bool {
        !self.is_flat()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input_set::InputSet;
    use std::collections::HashSet;

    #[test]
    fn table1_has_three_stances_and_legged_is_beta4_above_zero() {
        let set = InputSet::table1();
        let keys: HashSet<u64> = set.iter().map(|p| p.stance().key()).collect();
        assert_eq!(keys.len(), 3);
        for p in set.iter() {
            let s = p.stance();
            assert_eq!(s.beta, [p.beta()[0], p.beta()[1], p.beta()[2], p.beta()[3]]);
            assert_eq!(s.is_legged(), p.beta()[3] > 0.0, "{p}");
            assert_eq!(s.is_flat(), p.beta()[3] <= 0.0, "{p}");
            // The key is the planner's hash of beta1-4, bit for bit.
            let h =
                p.beta()[..4].iter().fold(0u64, |h, b| h.wrapping_mul(1_000_003) ^ (b * 1000.0).round() as i64 as u64);
            assert_eq!(s.key(), h);
        }
    }

    #[test]
    fn the_two_flat_stances_have_different_keys() {
        let flat = Stance { beta: [0.0, 0.0, 0.0, 0.0] };
        let raised = Stance { beta: [0.0, -5.0, -5.0, -5.0] };
        assert!(flat.is_flat() && raised.is_flat());
        assert_ne!(flat.key(), raised.key());
    }
}
