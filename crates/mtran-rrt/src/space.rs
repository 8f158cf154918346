//! State spaces: how states are embedded for nearest-neighbour search and sampled.

use rand::Rng;

/// A point of the search space: the embedding in which Euclidean distance is the planner's
/// metric. Every state has one ([`StateSpace::key`]); random targets are drawn as keys.
pub type Key<const D: usize> = [f64; D];

/// A state space as the planner sees it: a key for every state, and uniform sampling.
pub trait StateSpace<S, const D: usize>: Sync {
    /// The embedding of a state.
    fn key(&self, state: &S) -> Key<D>;
    /// A key drawn uniformly in the bounds.
    fn sample(&self, rng: &mut dyn Rng) -> Key<D>;
    /// Whether a key lies inside the bounds (used to reject a goal outside them).
    fn contains(&self, key: &Key<D>) -> bool;
    /// The motion from `from` to `to`, expressed so that it can be replayed from another state
    /// with [`StateSpace::apply`]: the planner's input model averages these per input. The
    /// default is the difference of the keys (a translation in key space).
    fn motion(&self, from: &S, to: &S) -> Key<D> {
        let (a, b) = (self.key(from), self.key(to));
        std::array::from_fn(|i| b[i] - a[i])
    }
    /// The key reached by making `motion` (from [`StateSpace::motion`]) from `from`.
    fn apply(&self, from: &S, motion: &Key<D>) -> Key<D> {
        let a = self.key(from);
        std::array::from_fn(|i| a[i] + motion[i])
    }
}

/// Squared Euclidean distance between keys.
pub fn dist2<const D: usize>(a: &Key<D>, b: &Key<D>) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}
