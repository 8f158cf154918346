//! The context of the input model: what about a state changes how the inputs act from it.

/// What about a state changes how the inputs act from it, as a small label (for M-TRAN: the
/// stance in force, and whether an overhead obstacle is near). The planner's input model keeps
/// its means per label and input.
pub trait InputContext<S>: Sync {
    /// The label of `state`.
    fn context(&self, state: &S) -> u64;
}

impl<S, F: Fn(&S) -> u64 + Sync> InputContext<S> for F {
    fn context(&self, state: &S) -> u64 {
        self(state)
    }
}
