//! Validity of a single state (OMPL's `StateValidityChecker`).

/// Whether a single state is acceptable (OMPL's `StateValidityChecker`); used on the start.
/// The validity of a motion is the propagator's [`crate::Outcome::valid`].
pub trait StateValidityChecker<S>: Sync {
    /// Whether `state` is valid.
    fn is_valid(&self, state: &S) -> bool;
}

impl<S, F: Fn(&S) -> bool + Sync> StateValidityChecker<S> for F {
    fn is_valid(&self, state: &S) -> bool {
        self(state)
    }
}
