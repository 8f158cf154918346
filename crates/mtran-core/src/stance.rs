//! The stance of a coherent structure: the posture its joints oscillate about, the offsets of
//! the offset groups its [`ParamSpace`](crate::params::ParamSpace) names as its stance groups
//! (those that change what it stands on; a group of joints that turn about vertical axes only
//! turns the shape in the ground plane).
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
//! assert_eq!(walk.offsets(), [0.0, 10.0, 20.0, 40.0]);
//! assert!(walk.is_legged());
//! assert!(CoherentParams::preset("fig5").unwrap().stance().is_flat());
//! ```

use crate::params::MAX_GROUPS;

/// The offsets of a robot's stance groups, degrees: the posture its joints oscillate about
/// (see the [module docs](self); for the nine-module robot the leg offsets `beta1..4`). Taken
/// from parameters with [`CoherentParams::stance`](crate::params::CoherentParams::stance).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stance {
    offsets: [f64; MAX_GROUPS],
    len: u8,
}

impl Stance {
    /// The stance of these offsets, in the order of their groups (at most [`MAX_GROUPS`]
    /// are kept).
    pub fn of(offsets: impl IntoIterator<Item = f64>) -> Self {
        let mut s = Stance { offsets: [0.0; MAX_GROUPS], len: 0 };
        for (slot, v) in s.offsets.iter_mut().zip(offsets) {
            *slot = v;
            s.len += 1;
        }
        s
    }

    /// The offsets, degrees, in the order of their groups.
    pub fn offsets(&self) -> &[f64] {
        &self.offsets[..self.len as usize]
    }

    /// A key for the stance: the offsets rounded to thousandths of a degree, folded into one
    /// number. Equal stances have equal keys, and the three stances of Table I have three
    /// different keys. The planner's input model is keyed by it, so its value is fixed.
    pub fn key(&self) -> u64 {
        self.offsets().iter().fold(0u64, |h, b| h.wrapping_mul(1_000_003) ^ (b * 1000.0).round() as i64 as u64)
    }

    /// Whether the stance is flat: every offset after the first at or below 0, so nothing
    /// curls down toward the ground (for the nine-module robot: `beta2`, `beta3` and `beta4`,
    /// the legs lie flat and the body core on the ground; `beta1`, at the body core, is 0 in
    /// every stance of Table I and does not enter).
    pub fn is_flat(&self) -> bool {
        self.offsets().iter().skip(1).all(|&v| v <= 0.0)
    }

    /// Whether the stance is legged (not flat): a leg curls down and the body core stands on
    /// the leg tips.
    pub fn is_legged(&self) -> bool {
        !self.is_flat()
    }

    /// A name for messages and model files: `stance 0/10/20/40`.
    pub fn name(&self) -> String {
        let parts: Vec<String> = self.offsets().iter().map(|b| b.to_string()).collect();
        format!("stance {}", parts.join("/"))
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
            assert_eq!(s.offsets(), &p.beta()[..4]);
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
        let flat = Stance::of([0.0, 0.0, 0.0, 0.0]);
        let raised = Stance::of([0.0, -5.0, -5.0, -5.0]);
        assert!(flat.is_flat() && raised.is_flat());
        assert_ne!(flat.key(), raised.key());
    }
}
