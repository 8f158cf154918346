//! State spaces: how states are embedded for nearest-neighbour search and sampled.

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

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

/// The plane with heading, `(X, Y, Theta)`, in a rectangle, keyed as
/// `(wx X, wy Y, wt cos Theta, wt sin Theta)` so that headings near +-180 deg are near each
/// other. Theta is in degrees.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Se2Bounds {
    /// Lower corner `(x, y)`.
    pub min: [f64; 2],
    /// Upper corner `(x, y)`.
    pub max: [f64; 2],
    /// Weight of a unit of position.
    pub position_weight: f64,
    /// Weight of the heading embedding: two headings `d` radians apart are
    /// `2 wt sin(d / 2)` apart (about `wt d` for small `d`).
    pub heading_weight: f64,
}

impl Se2Bounds {
    /// The key of `(x, y, theta_deg)`.
    pub fn key_of(&self, x: f64, y: f64, theta_deg: f64) -> Key<4> {
        let t = theta_deg.to_radians();
        [
            self.position_weight * x,
            self.position_weight * y,
            self.heading_weight * t.cos(),
            self.heading_weight * t.sin(),
        ]
    }

    /// The pose `(x, y, theta_deg)` of a key.
    pub fn pose_of(&self, k: &Key<4>) -> (f64, f64, f64) {
        (k[0] / self.position_weight, k[1] / self.position_weight, k[3].atan2(k[2]).to_degrees())
    }

    /// A uniformly random key: position uniform in the rectangle, heading uniform.
    pub fn sample_key(&self, rng: &mut dyn Rng) -> Key<4> {
        let x = rng.random_range(self.min[0]..=self.max[0]);
        let y = rng.random_range(self.min[1]..=self.max[1]);
        let t = rng.random_range(-180.0..180.0);
        self.key_of(x, y, t)
    }

    /// Whether the key's position lies in the rectangle.
    pub fn contains_key(&self, k: &Key<4>) -> bool {
        let (x, y, _) = self.pose_of(k);
        x >= self.min[0] && x <= self.max[0] && y >= self.min[1] && y <= self.max[1]
    }
}

/// A planar state space for states that expose a pose.
pub struct Se2Space<F> {
    /// The bounds and metric weights.
    pub bounds: Se2Bounds,
    /// The pose `(x, y, theta_deg)` of a state.
    pub pose: F,
}

impl<S, F: Fn(&S) -> (f64, f64, f64) + Sync> StateSpace<S, 4> for Se2Space<F> {
    fn key(&self, state: &S) -> Key<4> {
        let (x, y, t) = (self.pose)(state);
        self.bounds.key_of(x, y, t)
    }
    fn sample(&self, rng: &mut dyn Rng) -> Key<4> {
        self.bounds.sample_key(rng)
    }
    fn contains(&self, key: &Key<4>) -> bool {
        self.bounds.contains_key(key)
    }
    /// The motion in `from`'s own frame: `(forward, left, cos turn, sin turn)`, unweighted, so
    /// that a walk forward predicts a walk forward whichever way the next state faces.
    fn motion(&self, from: &S, to: &S) -> Key<4> {
        let (x0, y0, t0) = (self.pose)(from);
        let (x1, y1, t1) = (self.pose)(to);
        let (s, c) = t0.to_radians().sin_cos();
        let (dx, dy) = (x1 - x0, y1 - y0);
        let turn = (t1 - t0).to_radians();
        [c * dx + s * dy, -s * dx + c * dy, turn.cos(), turn.sin()]
    }
    fn apply(&self, from: &S, motion: &Key<4>) -> Key<4> {
        let (x0, y0, t0) = (self.pose)(from);
        let (s, c) = t0.to_radians().sin_cos();
        let turn = motion[3].atan2(motion[2]).to_degrees();
        self.bounds.key_of(x0 + c * motion[0] - s * motion[1], y0 + s * motion[0] + c * motion[1], t0 + turn)
    }
}

/// Squared Euclidean distance between keys.
pub fn dist2<const D: usize>(a: &Key<D>, b: &Key<D>) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}
