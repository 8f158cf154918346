//! The world the model planner checks its steps against: a rectangle of ground with box
//! obstacles, each standing on the ground (a wall) or overhead (a bar the robot may pass
//! under), and the footprint check of a step (its swept rectangles against the boxes).

use super::roles::{Prediction, Rect};
use crate::se2::Pose2;

/// Height kept between a step's highest point and an overhead obstacle's underside (in the
/// world's unit; for M-TRAN 0.02 u, 1.2 mm: the measured highest points already hold every
/// sample's swing). Fixed: it is the rounding of a measurement, not a trade-off.
pub const HEIGHT_MARGIN: f64 = 0.02;

/// How much farther apart than the sum of their radii the circles round two rectangles must
/// be for [`BoxWorld::step_clear`] to call them apart without the separating-axis test: room
/// for the rounding of either test, so that the answer is the test's own.
const CIRCLE_SLACK: f64 = 1e-6;

/// A box obstacle as the planner sees it from above.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxObstacle {
    /// Centre of the box on the ground, `(x, y)`.
    pub center: [f64; 2],
    /// Full extents along its own x and y.
    pub size: [f64; 2],
    /// Turn about the vertical, degrees.
    pub yaw_deg: f64,
    /// Height of its underside above the ground (0 for a box standing on the ground).
    pub underside: f64,
}

impl BoxObstacle {
    /// Distance across the ground from `(x, y)` to the box seen from above; 0 inside it.
    pub fn footprint_distance(&self, x: f64, y: f64) -> f64 {
        let local = Pose2::new(self.center[0], self.center[1], self.yaw_deg).to_local(x, y);
        let ex = (local[0].abs() - self.size[0] / 2.0).max(0.0);
        let ey = (local[1].abs() - self.size[1] / 2.0).max(0.0);
        ex.hypot(ey)
    }

    /// Whether the underside is above the ground, so that the robot may pass under it.
    pub fn is_overhead(&self) -> bool {
        self.underside > 0.0
    }

    /// The radius of the circle round its footprint (half its diagonal).
    pub fn half_diagonal(&self) -> f64 {
        self.size[0].hypot(self.size[1]) / 2.0
    }

    /// Whether a robot `height` high passes under it.
    pub fn clears(&self, height: f64) -> bool {
        self.is_overhead() && self.underside > height
    }
}

/// The planner's world: the bounds, the obstacles, and how far the model's rectangles are
/// grown for the robot's bodies: the radius of a body seen from above where the rectangles
/// hold the bodies' centres (a body's centre lies at least this far inside the footprint of
/// anything it touches), 0 where they hold the bodies' full extent (as M-TRAN's do).
#[derive(Clone, Debug, PartialEq)]
pub struct BoxWorld {
    /// Lower corner of the bounds, `(x, y)`.
    pub min: [f64; 2],
    /// Upper corner of the bounds, `(x, y)`.
    pub max: [f64; 2],
    /// The obstacles.
    pub obstacles: Vec<BoxObstacle>,
    /// The radius of a body seen from above (0 for rectangles of the bodies' extent).
    pub body_radius: f64,
}

/// An oriented rectangle on the ground: centre, half extents, and its axes (those of its
/// angle, worked out once).
#[derive(Clone, Copy, Debug)]
pub(super) struct Obb {
    pub(super) c: [f64; 2],
    pub(super) h: [f64; 2],
    axes: [[f64; 2]; 2],
}

impl Obb {
    /// The rectangle at angle `a` (radians).
    pub(super) fn new(c: [f64; 2], h: [f64; 2], a: f64) -> Self {
        Self::turned(c, h, a.sin_cos())
    }

    /// The rectangle at the angle of sine and cosine `(s, co)`.
    pub(super) fn turned(c: [f64; 2], h: [f64; 2], (s, co): (f64, f64)) -> Self {
        Obb { c, h, axes: [[co, s], [-s, co]] }
    }

    /// The rectangle `r` of a robot's frame grown by `grow` on every side (to no less than a
    /// line), with the robot's reference at `at`, turned by the angle of sine and cosine
    /// `(s, co)`.
    pub(super) fn of_rect(r: &Rect, at: [f64; 2], (s, co): (f64, f64), grow: f64) -> Self {
        let (u, v) = ((r[0] + r[1]) as f64 / 2.0, (r[2] + r[3]) as f64 / 2.0);
        let h = [((r[1] - r[0]) as f64 / 2.0 + grow).max(0.0), ((r[3] - r[2]) as f64 / 2.0 + grow).max(0.0)];
        Self::turned([at[0] + co * u - s * v, at[1] + s * u + co * v], h, (s, co))
    }

    pub(super) fn of(o: &BoxObstacle) -> Self {
        Self::new(o.center, [o.size[0] / 2.0, o.size[1] / 2.0], o.yaw_deg.to_radians())
    }

    /// Separating-axis test.
    pub(super) fn overlaps(&self, o: &Obb) -> bool {
        let (aa, ba) = (self.axes, o.axes);
        let d = [o.c[0] - self.c[0], o.c[1] - self.c[1]];
        let dot = |u: [f64; 2], v: [f64; 2]| u[0] * v[0] + u[1] * v[1];
        aa.iter().chain(ba.iter()).all(|&ax| {
            let ra = self.h[0] * dot(aa[0], ax).abs() + self.h[1] * dot(aa[1], ax).abs();
            let rb = o.h[0] * dot(ba[0], ax).abs() + o.h[1] * dot(ba[1], ax).abs();
            dot(d, ax).abs() <= ra + rb
        })
    }
}

impl BoxWorld {
    /// Whether any obstacle is overhead.
    pub fn has_overhead(&self) -> bool {
        self.obstacles.iter().any(BoxObstacle::is_overhead)
    }

    /// Whether `(x, y)` lies inside the bounds shrunk by `margin`.
    pub fn inside(&self, x: f64, y: f64, margin: f64) -> bool {
        x >= self.min[0] + margin && x <= self.max[0] - margin && y >= self.min[1] + margin && y <= self.max[1] - margin
    }

    /// Whether a step predicted as `pred` with the swept footprint `swept`, taken from `from`,
    /// keeps clear of the obstacles: each snapshot's rectangle after the first (the start,
    /// already checked), grown by the body radius, `margin`, the step's spread and how far
    /// its heading spread swings the rectangle's far corner, against each obstacle's
    /// footprint, except overhead obstacles the step's highest point passes under with
    /// [`HEIGHT_MARGIN`] to spare.
    pub fn step_clear(&self, from: [f64; 3], pred: &Prediction, swept: &[Rect], margin: f64) -> bool {
        self.step_clear_of(from, pred, swept, margin, false)
    }

    /// [`BoxWorld::step_clear`] over the obstacles the step meets: all of them, or
    /// (`overhead_only`) only the overhead ones it rises into.
    fn step_clear_of(
        &self,
        from: [f64; 3],
        pred: &Prediction,
        swept: &[Rect],
        margin: f64,
        overhead_only: bool,
    ) -> bool {
        let heading = from[2].to_radians().sin_cos();
        let turn = pred.turn_spread.to_radians().sin();
        for r in swept.iter().skip(1) {
            let reach = (r[0].abs().max(r[1].abs()) as f64).hypot(r[2].abs().max(r[3].abs()) as f64);
            let grow = self.body_radius + margin + pred.spread + reach * turn;
            let obb = Obb::of_rect(r, [from[0], from[1]], heading, grow);
            let radius = (obb.h[0] * obb.h[0] + obb.h[1] * obb.h[1]).sqrt();
            for o in &self.obstacles {
                if o.clears(pred.max_height + HEIGHT_MARGIN) || (overhead_only && !o.is_overhead()) {
                    continue;
                }
                // The circles round the two rectangles apart (with room for rounding): the
                // rectangles are too, and the obstacle's axes need not be worked out.
                let apart = radius + o.half_diagonal() + CIRCLE_SLACK;
                let (dx, dy) = (obb.c[0] - o.center[0], obb.c[1] - o.center[1]);
                if dx * dx + dy * dy > apart * apart {
                    continue;
                }
                if obb.overlaps(&Obb::of(o)) {
                    return false;
                }
            }
        }
        true
    }
}

/// A robot's resting footprint in one of its situations (a stance): the rectangle of its
/// bodies (their centres or their extent, as [`BoxWorld::body_radius`] says) in the frame
/// of its pose, and its height.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footprint {
    /// `[min forward, max forward, min left, max left]` of the bodies.
    pub rect: Rect,
    /// The robot's height in it (it passes under an overhead box higher than this).
    pub height: f64,
}

/// Why no pose of the goal region fits the robot: the obstacle in the way of the most poses
/// tried, and how many poses were tried.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoalBlocked {
    /// The obstacle's index in the world.
    pub obstacle: usize,
    /// The poses tried (positions within the tolerance times headings within it, for every
    /// footprint).
    pub poses: usize,
}

impl BoxWorld {
    /// The first obstacle a robot of `footprint` standing at `pose` overlaps (its bodies'
    /// rectangle grown by the body radius), or `None` where it fits; overhead
    /// obstacles count only where they are lower than the footprint's height.
    pub fn footprint_blocked(&self, pose: [f64; 3], footprint: &Footprint) -> Option<usize> {
        let obb = Obb::of_rect(&footprint.rect, [pose[0], pose[1]], pose[2].to_radians().sin_cos(), self.body_radius);
        self.obstacles.iter().position(|o| !o.clears(footprint.height) && obb.overlaps(&Obb::of(o)))
    }

    /// Whether some pose of `goal` (positions every 0.1 of the position tolerance across it,
    /// headings every 5 degrees within the heading tolerance) fits the robot in one of
    /// `footprints`, inside the bounds; if none does, the obstacle in the way of the most
    /// poses. A goal that cannot hold the robot is refused before planning with it.
    pub fn goal_fits(&self, goal: &crate::se2::PoseGoal, footprints: &[Footprint]) -> Result<(), GoalBlocked> {
        let steps = 10i32;
        let turn = goal.heading_tolerance_deg.min(180.0);
        let headings = ((turn / 5.0).floor() as i32).max(0);
        let mut blocked = vec![0usize; self.obstacles.len()];
        let mut poses = 0;
        for ix in -steps..=steps {
            for iy in -steps..=steps {
                let (dx, dy) = (ix as f64 / steps as f64, iy as f64 / steps as f64);
                if dx.hypot(dy) > 1.0 {
                    continue;
                }
                let (x, y) =
                    (goal.position[0] + dx * goal.position_tolerance, goal.position[1] + dy * goal.position_tolerance);
                if !self.inside(x, y, 0.0) {
                    continue;
                }
                for ih in -headings..=headings {
                    let pose = [x, y, goal.heading_deg + ih as f64 * 5.0];
                    for f in footprints {
                        poses += 1;
                        match self.footprint_blocked(pose, f) {
                            None => return Ok(()),
                            Some(o) => blocked[o] += 1,
                        }
                    }
                }
            }
        }
        // No pose tried at all (a region outside the bounds, no footprint): nothing to say.
        let Some(obstacle) =
            (0..blocked.len()).filter(|&o| blocked[o] > 0).max_by_key(|&o| (blocked[o], std::cmp::Reverse(o)))
        else {
            return Ok(());
        };
        Err(GoalBlocked { obstacle, poses })
    }
}

impl BoxWorld {
    /// [`BoxWorld::step_clear`] with the footprint grown by the body radius only: no margin,
    /// no spread (for a first step out of a place the full check leaves no way out of).
    pub fn step_clear_tight(&self, from: [f64; 3], pred: &Prediction, swept: &[Rect]) -> bool {
        let tight = Prediction { spread: 0.0, turn_spread: 0.0, ..*pred };
        self.step_clear(from, &tight, swept, 0.0)
    }

    /// [`BoxWorld::step_clear_tight`] against the overhead obstacles alone: a step may come
    /// as near a wall as it likes (the execution decides), but not rise into an overhead
    /// obstacle it passes under, which it would touch wherever it started (for a first step
    /// whose checked footprints leave no way out).
    pub fn step_clear_overhead(&self, from: [f64; 3], pred: &Prediction, swept: &[Rect]) -> bool {
        let tight = Prediction { spread: 0.0, turn_spread: 0.0, ..*pred };
        self.step_clear_of(from, &tight, swept, 0.0, true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn footprint_distance_is_zero_inside_and_euclidean_outside() {
        let o = BoxObstacle { center: [9.0, 0.0], size: [2.0, 4.0], yaw_deg: 0.0, underside: 0.0 };
        assert_eq!(o.footprint_distance(9.5, 1.9), 0.0);
        assert!((o.footprint_distance(12.0, 0.0) - 2.0).abs() < 1e-12);
        assert!((o.footprint_distance(13.0, 6.0) - 5.0).abs() < 1e-12, "corner: 3-4-5");
    }

    #[test]
    fn a_step_is_clear_beside_a_wall_and_not_through_it_and_passes_under_a_bar_it_fits_under() {
        let wall = BoxObstacle { center: [3.0, 0.0], size: [1.0, 4.0], yaw_deg: 0.0, underside: 0.0 };
        let mut world = BoxWorld { min: [-10.0, -10.0], max: [10.0, 10.0], obstacles: vec![wall], body_radius: 0.5 };
        let pred =
            Prediction { motion: [2.0, 0.0, 0.0], spread: 0.0, turn_spread: 0.0, max_height: 0.5, valid_fraction: 1.0 };
        // The body centre moves from 0 to 2 u ahead: its end reaches 2.5 u, the wall starts at 2.5.
        let swept: [Rect; 2] = [[0.0, 0.0, 0.0, 0.0], [0.0, 2.0, 0.0, 0.0]];
        assert!(!world.step_clear([0.0, 0.0, 0.0], &pred, &swept, 0.1));
        assert!(world.step_clear([0.0, 5.0, 0.0], &pred, &swept, 0.1), "beside the wall");
        assert!(world.step_clear([0.0, 0.0, 180.0], &pred, &swept, 0.1), "away from it");
        world.obstacles[0].underside = 1.0;
        assert!(world.step_clear([0.0, 0.0, 0.0], &pred, &swept, 0.1), "under a bar 1 u up");
        world.obstacles[0].underside = 0.51;
        assert!(!world.step_clear([0.0, 0.0, 0.0], &pred, &swept, 0.1), "not with less than the margin to spare");
    }

    #[test]
    fn an_unchecked_first_step_may_come_near_a_wall_but_not_rise_into_a_bar_it_passes_under() {
        let wall = BoxObstacle { center: [3.0, 0.0], size: [1.0, 4.0], yaw_deg: 0.0, underside: 0.0 };
        let bar = BoxObstacle { center: [0.0, 6.0], size: [4.0, 2.0], yaw_deg: 0.0, underside: 1.0 };
        let world = BoxWorld { min: [-10.0, -10.0], max: [10.0, 10.0], obstacles: vec![wall, bar], body_radius: 0.5 };
        let step = |h: f64| Prediction {
            motion: [2.0, 0.0, 0.0],
            spread: 0.0,
            turn_spread: 0.0,
            max_height: h,
            valid_fraction: 1.0,
        };
        let swept: [Rect; 2] = [[0.0, 0.0, 0.0, 0.0], [0.0, 2.0, 0.0, 0.0]];
        // Into the wall: the full check refuses it, the overhead check leaves it to physics.
        assert!(!world.step_clear([0.2, 0.0, 0.0], &step(0.5), &swept, 0.0));
        assert!(world.step_clear_overhead([0.2, 0.0, 0.0], &step(0.5), &swept));
        // Under the bar (1 u up): a step 0.5 u high passes, one 1.2 u high would touch it.
        assert!(world.step_clear_overhead([-1.0, 6.0, 0.0], &step(0.5), &swept));
        assert!(!world.step_clear_overhead([-1.0, 6.0, 0.0], &step(1.2), &swept));
        // The bar's height margin counts too (0.99 u high leaves 0.01 u).
        assert!(!world.step_clear_overhead([-1.0, 6.0, 0.0], &step(0.99), &swept));
    }

    #[test]
    fn a_goal_region_that_cannot_hold_the_robot_names_the_obstacle_in_the_way() {
        // A robot 3 u long and 1 u wide (body centres), bodies 0.5 u across.
        let long = Footprint { rect: [-1.5, 1.5, -0.5, 0.5], height: 1.0 };
        let aside = BoxObstacle { center: [0.0, 8.0], size: [1.0, 1.0], yaw_deg: 0.0, underside: 0.0 };
        let slot = |width: f64| {
            // Two walls along x, `width` apart, round the goal at the origin.
            let wall = |y: f64| BoxObstacle { center: [0.0, y], size: [20.0, 1.0], yaw_deg: 0.0, underside: 0.0 };
            vec![aside, wall(width / 2.0 + 0.5), wall(-width / 2.0 - 0.5)]
        };
        let goal = |heading_tolerance_deg| crate::se2::PoseGoal {
            position: [0.0, 0.0],
            heading_deg: 90.0,
            position_tolerance: 0.5,
            heading_tolerance_deg,
        };
        let world = |obstacles| BoxWorld { min: [-10.0, -10.0], max: [10.0, 10.0], obstacles, body_radius: 0.25 };
        // A slot 2 u wide holds the robot lying along it, not across.
        let w = world(slot(2.0));
        assert!(w.goal_fits(&goal(180.0), &[long]).is_ok(), "any heading: along the slot");
        let e = w.goal_fits(&goal(30.0), &[long]).unwrap_err();
        assert!(e.obstacle == 1 || e.obstacle == 2, "a wall of the slot, not the box aside: {e:?}");
        assert!(e.poses > 100);
        // Another footprint that fits across (a curled-up stance) makes it reachable.
        let curled = Footprint { rect: [-0.4, 0.4, -0.4, 0.4], height: 1.5 };
        assert!(w.goal_fits(&goal(30.0), &[long, curled]).is_ok());
        // Under a bar higher than the robot it fits; lower, it does not.
        let bar = |underside| vec![BoxObstacle { center: [0.0, 0.0], size: [6.0, 6.0], yaw_deg: 0.0, underside }];
        assert!(world(bar(1.2)).goal_fits(&goal(30.0), &[long]).is_ok());
        assert_eq!(world(bar(0.8)).goal_fits(&goal(30.0), &[long]).unwrap_err().obstacle, 0);
    }
}
