//! Everything planar, `(X, Y, Theta)`, in one home: the pose ([`Pose2`]: compose with a
//! motion, the motion between two poses, world and local frames, the lattice cell), the two
//! angle rules ([`wrap_deg`], [`turn_deg`]), the bounds and metric ([`Se2Bounds`]), the state
//! space of states that expose a pose ([`Se2Space`]), the goal pose with its tolerances
//! ([`PoseGoal`]) and the goal region for the planner ([`Se2Goal`]). The simulator, both
//! planners and the reports take their poses and angles from here.

use crate::roles::Goal;
use crate::space::{Key, StateSpace, dist2};
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// Wraps an angle in degrees into `[-180, 180)`: the heading a composed motion ends at
/// ([`Pose2::apply`]) and the mean turn of a model's samples.
pub fn wrap_deg(a: f64) -> f64 {
    (a + 180.0).rem_euclid(360.0) - 180.0
}

/// The turn from heading `from` to heading `to`, degrees in `[-180, 180)`: the heading change
/// of a motion and a heading error. (Computed as `(to - from + 540) mod 360 - 180`, which can
/// differ from [`wrap_deg`]`(to - from)` in the last bit; both are kept as they are, because
/// recorded plans depend on each.)
pub fn turn_deg(from: f64, to: f64) -> f64 {
    (to - from + 540.0).rem_euclid(360.0) - 180.0
}

/// A planar pose: position and heading (degrees).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose2 {
    /// `X`.
    pub x: f64,
    /// `Y`.
    pub y: f64,
    /// Heading `Theta`, degrees.
    pub theta_deg: f64,
}

/// The lattice cell of a pose: `(x, y, heading)` cell indices ([`Pose2::cell`]).
pub type Cell = (i64, i64, i64);

impl Pose2 {
    /// The pose `(x, y, theta_deg)`.
    pub const fn new(x: f64, y: f64, theta_deg: f64) -> Self {
        Self { x, y, theta_deg }
    }

    /// The pose of `[x, y, theta_deg]`.
    pub const fn of(p: [f64; 3]) -> Self {
        Self { x: p[0], y: p[1], theta_deg: p[2] }
    }

    /// `[x, y, theta_deg]`.
    pub const fn array(self) -> [f64; 3] {
        [self.x, self.y, self.theta_deg]
    }

    /// The pose reached by `motion` (`[forward, left, turn in degrees]` in this pose's own
    /// frame), its heading wrapped into `[-180, 180)`.
    pub fn apply(self, motion: [f64; 3]) -> Self {
        self.apply_turned(self.sin_cos(), motion)
    }

    /// The sine and cosine of the heading, `(sin, cos)`: what [`Pose2::apply_turned`] takes,
    /// worked out once for many motions from the same pose.
    pub fn sin_cos(self) -> (f64, f64) {
        self.theta_deg.to_radians().sin_cos()
    }

    /// [`Pose2::apply`] with the heading's sine and cosine given ([`Pose2::sin_cos`]); the
    /// same result to the bit.
    pub fn apply_turned(self, (s, c): (f64, f64), motion: [f64; 3]) -> Self {
        let t = self.theta_deg + motion[2];
        Self {
            x: self.x + c * motion[0] - s * motion[1],
            y: self.y + s * motion[0] + c * motion[1],
            theta_deg: wrap_deg(t),
        }
    }

    /// The motion from this pose to `to` in this pose's frame: forward, left and the turn
    /// ([`turn_deg`]), the inverse of [`Pose2::apply`].
    pub fn motion_to(self, to: Pose2) -> [f64; 3] {
        let h = self.theta_deg.to_radians();
        let (dx, dy) = (to.x - self.x, to.y - self.y);
        [dx * h.cos() + dy * h.sin(), -dx * h.sin() + dy * h.cos(), turn_deg(self.theta_deg, to.theta_deg)]
    }

    /// A world point `(x, y)` in this pose's frame: `[forward, left]`.
    pub fn to_local(self, x: f64, y: f64) -> [f64; 2] {
        let (s, c) = self.theta_deg.to_radians().sin_cos();
        let (dx, dy) = (x - self.x, y - self.y);
        [c * dx + s * dy, -s * dx + c * dy]
    }

    /// A point `[forward, left]` of this pose's frame in the world.
    pub fn to_world(self, local: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.theta_deg.to_radians().sin_cos();
        [self.x + c * local[0] - s * local[1], self.y + s * local[0] + c * local[1]]
    }

    /// The lattice cell holding this pose: `cell` across the plane, `heading_cell_deg` of
    /// heading (from -180 deg).
    pub fn cell(self, cell: f64, heading_cell_deg: f64) -> Cell {
        (
            (self.x / cell).floor() as i64,
            (self.y / cell).floor() as i64,
            ((self.theta_deg + 180.0) / heading_cell_deg).floor() as i64,
        )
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
    /// The rectangle from `min` to `max` with the metric's weights.
    pub const fn new(min: [f64; 2], max: [f64; 2], position_weight: f64, heading_weight: f64) -> Self {
        Self { min, max, position_weight, heading_weight }
    }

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

impl<F> Se2Space<F> {
    /// The space of states whose pose `(x, y, theta_deg)` is `pose(state)`, within `bounds`.
    pub fn new(bounds: Se2Bounds, pose: F) -> Self {
        Self { bounds, pose }
    }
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

/// A planar goal: a pose with a position tolerance and a heading tolerance.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoseGoal {
    /// Goal position `(x, y)`.
    pub position: [f64; 2],
    /// Goal heading, degrees.
    pub heading_deg: f64,
    /// Position tolerance (same unit as the position).
    pub position_tolerance: f64,
    /// Heading tolerance, degrees.
    pub heading_tolerance_deg: f64,
}

impl PoseGoal {
    /// Position error and heading error (degrees, in `[0, 180]`) of a pose.
    pub fn errors(&self, x: f64, y: f64, theta_deg: f64) -> (f64, f64) {
        let dp = ((x - self.position[0]).powi(2) + (y - self.position[1]).powi(2)).sqrt();
        let dh = turn_deg(self.heading_deg, theta_deg).abs();
        (dp, dh)
    }

    /// Whether a pose is within both tolerances.
    pub fn contains(&self, x: f64, y: f64, theta_deg: f64) -> bool {
        let (dp, dh) = self.errors(x, y, theta_deg);
        dp <= self.position_tolerance && dh <= self.heading_tolerance_deg
    }
}

/// A [`PoseGoal`] for states whose pose a closure gives, keyed in the metric of the
/// [`Se2Bounds`] it was made with: the planner steers toward the goal pose's key, and the
/// distance to the goal is the metric distance of keys.
pub struct Se2Goal<F> {
    goal: PoseGoal,
    key: Key<4>,
    pose: F,
}

impl<F> Se2Goal<F> {
    /// The goal region `goal` in the metric of `bounds`, for states whose pose
    /// `(x, y, theta_deg)` is `pose(state)`.
    pub fn new(goal: PoseGoal, bounds: &Se2Bounds, pose: F) -> Self {
        let key = bounds.key_of(goal.position[0], goal.position[1], goal.heading_deg);
        Self { goal, key, pose }
    }

    /// The goal region.
    pub fn region(&self) -> &PoseGoal {
        &self.goal
    }

    /// The key of the goal pose.
    pub fn key(&self) -> Key<4> {
        self.key
    }
}

impl<S, F: Fn(&S) -> (f64, f64, f64) + Sync> Goal<S, 4> for Se2Goal<F> {
    fn is_satisfied(&self, state: &S, _key: &Key<4>) -> bool {
        let (x, y, t) = (self.pose)(state);
        self.goal.contains(x, y, t)
    }
    fn distance(&self, _state: &S, key: &Key<4>) -> f64 {
        dist2(key, &self.key).sqrt()
    }
    fn target(&self) -> Key<4> {
        self.key
    }
}
