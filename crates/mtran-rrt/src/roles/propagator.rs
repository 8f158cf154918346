//! Propagation: moving a state forward under an input (OMPL's `StatePropagator`).

/// What a propagation produced: the state reached and whether the motion was valid.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome<S> {
    /// The state at the end of the motion.
    pub state: S,
    /// Whether the whole motion was acceptable (no collision, in bounds, ...).
    pub valid: bool,
}

/// Moves a state forward under an input for a duration (OMPL's `StatePropagator`).
///
/// Called from several threads at once; it must not depend on anything but its arguments for
/// the planner to be reproducible.
pub trait StatePropagator<S, I>: Sync {
    /// The outcome of applying `input` to `from` for `duration`.
    fn propagate(&self, from: &S, input: &I, duration: f64) -> Outcome<S>;
}

impl<S, I, F: Fn(&S, &I, f64) -> Outcome<S> + Sync> StatePropagator<S, I> for F {
    fn propagate(&self, from: &S, input: &I, duration: f64) -> Outcome<S> {
        self(from, input, duration)
    }
}
