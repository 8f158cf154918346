//! Whether a robot can get from one place to another at all: a way on a grid for the discs
//! the robot covers at rest, past the walls and under the overhead obstacles it fits under.
//! Used to refuse a problem before planning (no way for the robot's narrowest stance) and by
//! problem generators to keep only problems that have one. [`BoxWorld::has_pose_route`] asks
//! the same of the robot's whole footprint, its length and the room it needs to turn
//! included.

use super::world::{BoxObstacle, BoxWorld, Footprint, Obb};
use crate::se2::{PoseGoal, turn_deg};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, VecDeque};

/// The grid cell of [`BoxWorld::has_route`], in the world's unit (for M-TRAN 0.25 u: a
/// quarter block, finer than any passage a block passes through).
pub const ROUTE_CELL: f64 = 0.25;

/// The disc a robot at rest covers in every pose, seen from above, and the height it needs
/// overhead.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disc {
    /// Its radius.
    pub radius: f64,
    /// The robot passes under an overhead obstacle whose underside is higher than this.
    pub height: f64,
}

impl Footprint {
    /// The disc of half this footprint's narrower side, grown by `body` (the least half
    /// width of one of the robot's bodies seen from above), at the footprint's height.
    pub fn disc(&self, body: f64) -> Disc {
        let r = self.rect;
        let (l, w) = ((r[1] - r[0]) as f64, (r[3] - r[2]) as f64);
        Disc { radius: l.min(w) / 2.0 + body, height: self.height }
    }
}

/// The cells a robot can reach from a place, with the number of cell steps to each
/// ([`BoxWorld::route_field`]).
#[derive(Clone, Debug)]
pub struct RouteField {
    min: [f64; 2],
    n: [usize; 2],
    /// Cell steps from the start, per cell (row by row); `u32::MAX` where the way does not lead.
    steps: Vec<u32>,
}

impl RouteField {
    /// The centre of cell `k`.
    fn at(&self, k: usize) -> [f64; 2] {
        [self.min[0] + (k % self.n[0]) as f64 * ROUTE_CELL, self.min[1] + (k / self.n[0]) as f64 * ROUTE_CELL]
    }

    /// The cell nearest `p` (clamped into the grid).
    fn index(&self, p: [f64; 2]) -> usize {
        let ix = ((p[0] - self.min[0]) / ROUTE_CELL).round().clamp(0.0, (self.n[0] - 1) as f64) as usize;
        let iy = ((p[1] - self.min[1]) / ROUTE_CELL).round().clamp(0.0, (self.n[1] - 1) as f64) as usize;
        iy * self.n[0] + ix
    }

    /// The fewest cell steps from the start to `p`'s own cell or to a cell within `radius` of
    /// `p`; `None` where the way leads to none of them.
    pub fn steps_to(&self, p: [f64; 2], radius: f64) -> Option<u32> {
        let own = self.steps[self.index(p)];
        let near = (0..self.steps.len())
            .filter(|&k| {
                let q = self.at(k);
                (q[0] - p[0]).hypot(q[1] - p[1]) <= radius
            })
            .map(|k| self.steps[k]);
        near.chain([own]).min().filter(|&s| s != u32::MAX)
    }

    /// The cells the way leads to: their centres and cell steps from the start.
    pub fn reached(&self) -> impl Iterator<Item = ([f64; 2], u32)> + '_ {
        (0..self.steps.len()).filter(|&k| self.steps[k] != u32::MAX).map(|k| (self.at(k), self.steps[k]))
    }
}

impl BoxWorld {
    /// Whether a way of grid cells ([`ROUTE_CELL`], 4-connected) leads from `from` to within
    /// `to_radius` of `to` (or to `to`'s own cell), each cell on it holding one of `discs`
    /// clear of the walls and of the overhead obstacles lower than that disc's height. The
    /// cell of `from` is where the way starts whether or not it is free, and so is every free
    /// cell within `from_radius` of it (a robot that starts beside a wall leaves it by
    /// turning, which the discs do not see).
    pub fn has_route(&self, discs: &[Disc], from: [f64; 2], from_radius: f64, to: [f64; 2], to_radius: f64) -> bool {
        self.route_field(discs, from, from_radius).steps_to(to, to_radius).is_some()
    }

    /// Whether one of `discs` fits at `(x, y)`: clear of the walls, and of the overhead
    /// obstacles lower than that disc's height.
    pub fn disc_fits(&self, discs: &[Disc], x: f64, y: f64) -> bool {
        discs.iter().any(|d| self.obstacles.iter().all(|o| o.clears(d.height) || o.footprint_distance(x, y) > d.radius))
    }

    /// Every cell a way of [`BoxWorld::has_route`] leads to from `from`, with its cell steps
    /// (breadth first, 4-connected).
    pub fn route_field(&self, discs: &[Disc], from: [f64; 2], from_radius: f64) -> RouteField {
        let cell = ROUTE_CELL;
        let n = [((self.max[0] - self.min[0]) / cell) as usize + 1, ((self.max[1] - self.min[1]) / cell) as usize + 1];
        let mut field = RouteField { min: self.min, n, steps: vec![u32::MAX; n[0] * n[1]] };
        let free = |f: &RouteField, k: usize| {
            let [x, y] = f.at(k);
            self.disc_fits(discs, x, y)
        };
        let start = field.index(from);
        let mut todo = VecDeque::from([start]);
        field.steps[start] = 0;
        for k in 0..field.steps.len() {
            let q = field.at(k);
            if field.steps[k] == u32::MAX && (q[0] - from[0]).hypot(q[1] - from[1]) <= from_radius && free(&field, k) {
                field.steps[k] = 0;
                todo.push_back(k);
            }
        }
        while let Some(k) = todo.pop_front() {
            let (ix, iy) = (k % n[0], k / n[0]);
            for (dx, dy) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
                let (jx, jy) = (ix as i64 + dx, iy as i64 + dy);
                if jx < 0 || jy < 0 || jx >= n[0] as i64 || jy >= n[1] as i64 {
                    continue;
                }
                let j = jy as usize * n[0] + jx as usize;
                if field.steps[j] == u32::MAX && free(&field, j) {
                    field.steps[j] = field.steps[k] + 1;
                    todo.push_back(j);
                }
            }
        }
        field
    }
}

/// The cell across the plane of [`BoxWorld::has_pose_route`], in the world's unit: the
/// finest it takes ([`BoxWorld::pose_route_cell`]).
pub const POSE_ROUTE_CELL: f64 = 0.1;

/// The most poses the grid of [`BoxWorld::has_pose_route`] holds: a larger field gets a
/// coarser cell (the paper's field, 30 x 24 u, has 10.4 million at [`POSE_ROUTE_CELL`]).
pub const POSE_ROUTE_MAX_POSES: f64 = 16e6;

/// The heading bin of [`BoxWorld::has_pose_route`], degrees.
pub const POSE_ROUTE_BIN_DEG: f64 = 2.5;

impl BoxWorld {
    /// The cell across the plane of [`BoxWorld::has_pose_route`] for this world's bounds:
    /// [`POSE_ROUTE_CELL`], or coarser where the bounds would hold more than
    /// [`POSE_ROUTE_MAX_POSES`] poses.
    pub fn pose_route_cell(&self) -> f64 {
        let area = (self.max[0] - self.min[0]) * (self.max[1] - self.min[1]);
        POSE_ROUTE_CELL.max((area * 360.0 / POSE_ROUTE_BIN_DEG / POSE_ROUTE_MAX_POSES).sqrt())
    }

    /// Whether the robot can get from the pose `from` to a pose of `goal` at all, its whole
    /// footprint kept clear of the walls (and of the overhead obstacles lower than it), on a
    /// grid of poses ([`BoxWorld::pose_route_cell`] across the plane, [`POSE_ROUTE_BIN_DEG`]
    /// of heading, each pose joined to its four neighbours across the plane and its two in
    /// heading). A long robot passes a slot only lined up with it and turns only where there
    /// is room; the disc of [`BoxWorld::has_route`] sees neither.
    ///
    /// A pose of the grid is open where one of `footprints`, shrunk by how far its points move
    /// within the pose's cell and bin (half the cell's diagonal, and the chord of half a bin
    /// at its farthest corner from the reference), fits at the cell's centre and bin's
    /// heading. So a cell and bin that hold the robot somewhere in one of its stances are
    /// open, and so is every cell a continuous motion of the robot passes: where this says
    /// no, no motion gets there (it does not check that the robot can make the turns and
    /// moves the grid takes, and it takes the robot's bodies to cover its resting footprint
    /// wherever it is). The reference stays inside the bounds. The way starts at `from`'s
    /// cell and bin whatever is there, and at every open pose within `from_radius` of it and
    /// `from_turn_deg` of its heading (a robot that starts beside a wall, or anywhere a
    /// planning seed moves it, as [`BoxWorld::has_route`] has it); a goal pose is one whose
    /// cell and bin come within the goal's tolerances.
    pub fn has_pose_route(
        &self,
        footprints: &[Footprint],
        from: [f64; 3],
        (from_radius, from_turn_deg): (f64, f64),
        goal: &PoseGoal,
    ) -> bool {
        let (cell, bin) = (self.pose_route_cell(), POSE_ROUTE_BIN_DEG);
        let bins = (360.0 / bin).round() as usize;
        let n = [((self.max[0] - self.min[0]) / cell) as usize + 1, ((self.max[1] - self.min[1]) / cell) as usize + 1];
        let index = |p: [f64; 3]| -> [usize; 3] {
            let ix = ((p[0] - self.min[0]) / cell).round().clamp(0.0, (n[0] - 1) as f64) as usize;
            let iy = ((p[1] - self.min[1]) / cell).round().clamp(0.0, (n[1] - 1) as f64) as usize;
            [ix, iy, (p[2].rem_euclid(360.0) / bin).round() as usize % bins]
        };
        let at =
            |k: [usize; 3]| [self.min[0] + k[0] as f64 * cell, self.min[1] + k[1] as f64 * cell, k[2] as f64 * bin];
        let shrunk: Vec<(Footprint, f64, f64)> = footprints
            .iter()
            .map(|f| {
                let r = f.rect;
                let far = [r[0], r[1]]
                    .iter()
                    .flat_map(|&u| [r[2], r[3]].map(|v| (u as f64).hypot(v as f64)))
                    .fold(0.0, f64::max)
                    + self.body_radius;
                let shrink = cell * std::f64::consts::FRAC_1_SQRT_2 + 2.0 * far * (bin / 4.0).to_radians().sin();
                (*f, self.body_radius - shrink, far)
            })
            .collect();
        // Each obstacle with the radius of its circumscribed circle, and each footprint's
        // reach from the reference: a pose farther than both from an obstacle's centre
        // cannot touch it.
        let boxes: Vec<(&BoxObstacle, Obb, f64)> =
            self.obstacles.iter().map(|o| (o, Obb::of(o), o.half_diagonal())).collect();
        let headings: Vec<(f64, f64)> = (0..bins).map(|b| (b as f64 * bin).to_radians().sin_cos()).collect();
        let open = |p: [f64; 3], b: usize| {
            shrunk.iter().any(|(f, grow, far)| {
                let body = Obb::of_rect(&f.rect, [p[0], p[1]], headings[b], *grow);
                boxes.iter().all(|(o, ob, radius)| {
                    o.clears(f.height) || (ob.c[0] - p[0]).hypot(ob.c[1] - p[1]) > radius + far || !body.overlaps(ob)
                })
            })
        };
        let reach = goal.position_tolerance + cell * std::f64::consts::FRAC_1_SQRT_2;
        let reach_deg = goal.heading_tolerance_deg + bin / 2.0;
        let is_goal = |p: [f64; 3]| {
            (p[0] - goal.position[0]).hypot(p[1] - goal.position[1]) <= reach
                && turn_deg(p[2], goal.heading_deg).abs() <= reach_deg
        };
        let flat = |k: [usize; 3]| (k[2] * n[1] + k[1]) * n[0] + k[0];
        let mut seen = vec![false; n[0] * n[1] * bins];
        let start = index(from);
        seen[flat(start)] = true;
        // Greedy best first by the distance left: any order finds a way where there is one,
        // and this one finds it soon in the open.
        let key = |p: [f64; 3]| Reverse(((p[0] - goal.position[0]).hypot(p[1] - goal.position[1]) * 1e3) as u64);
        let mut todo = BinaryHeap::from([(key(at(start)), start)]);
        let near = (from_radius / cell).ceil() as usize;
        let near_bins = ((from_turn_deg / bin).round() as usize).min(bins / 2);
        for ix in start[0].saturating_sub(near)..=(start[0] + near).min(n[0] - 1) {
            for iy in start[1].saturating_sub(near)..=(start[1] + near).min(n[1] - 1) {
                for d in 0..=2 * near_bins {
                    let k = [ix, iy, (start[2] + bins + d - near_bins) % bins];
                    let p = at(k);
                    if !seen[flat(k)] && (p[0] - from[0]).hypot(p[1] - from[1]) <= from_radius && open(p, k[2]) {
                        seen[flat(k)] = true;
                        todo.push((key(p), k));
                    }
                }
            }
        }
        while let Some((_, k)) = todo.pop() {
            let p = at(k);
            if is_goal(p) && (k == start || open(p, k[2])) {
                return true;
            }
            let turned = |d: usize| Some([k[0], k[1], (k[2] + d) % bins]);
            let along = |i: usize, d: i64| {
                let m = k[i] as i64 + d;
                (m >= 0 && m < n[i] as i64).then(|| {
                    let mut j = k;
                    j[i] = m as usize;
                    j
                })
            };
            for j in [turned(1), turned(bins - 1), along(0, -1), along(0, 1), along(1, -1), along(1, 1)]
                .into_iter()
                .flatten()
            {
                let q = at(j);
                if !seen[flat(j)] && open(q, j[2]) {
                    seen[flat(j)] = true;
                    todo.push((key(q), j));
                }
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::BoxObstacle;

    /// A wall across x = 0 with a slot `width` wide at y = 0, in a field 20 u square.
    fn slot(width: f64) -> BoxWorld {
        let half = (10.0 - width / 2.0) / 2.0;
        let wall = |y: f64| BoxObstacle { center: [0.0, y], size: [1.0, 2.0 * half], yaw_deg: 0.0, underside: 0.0 };
        BoxWorld {
            min: [-10.0, -10.0],
            max: [10.0, 10.0],
            obstacles: vec![wall(width / 2.0 + half), wall(-width / 2.0 - half)],
            body_radius: 0.7,
        }
    }

    #[test]
    fn a_disc_passes_a_slot_wider_than_itself_only() {
        let (from, to) = ([-5.0, 0.0], [5.0, 0.0]);
        let narrow = Disc { radius: 0.5, height: 1.0 };
        let wide = Disc { radius: 1.5, height: 1.0 };
        assert!(slot(2.0).has_route(&[narrow], from, 0.0, to, 0.0));
        assert!(!slot(2.0).has_route(&[wide], from, 0.0, to, 1.5));
        assert!(slot(3.5).has_route(&[wide], from, 0.0, to, 0.0));
        // Either disc may hold a cell: the narrow one passes the slot for both.
        assert!(slot(2.0).has_route(&[wide, narrow], from, 0.0, to, 0.0));
    }

    #[test]
    fn an_overhead_obstacle_closes_the_way_only_to_discs_taller_than_its_underside() {
        let mut w = slot(20.0);
        w.obstacles = vec![BoxObstacle { center: [0.0, 0.0], size: [2.0, 20.0], yaw_deg: 0.0, underside: 1.2 }];
        let (from, to) = ([-5.0, 0.0], [5.0, 0.0]);
        assert!(w.has_route(&[Disc { radius: 0.5, height: 1.1 }], from, 0.0, to, 0.0));
        assert!(!w.has_route(&[Disc { radius: 0.5, height: 1.3 }], from, 0.0, to, 0.0));
    }

    /// A closed room 20 u long (x from -10 to 10) and `width` wide, its walls 1 u thick.
    fn room(width: f64) -> BoxWorld {
        let side = |y: f64| BoxObstacle { center: [0.0, y], size: [22.0, 1.0], yaw_deg: 0.0, underside: 0.0 };
        let end = |x: f64| BoxObstacle { center: [x, 0.0], size: [1.0, width + 2.0], yaw_deg: 0.0, underside: 0.0 };
        BoxWorld {
            min: [-12.0, -10.0],
            max: [12.0, 10.0],
            obstacles: vec![side(width / 2.0 + 0.5), side(-width / 2.0 - 0.5), end(10.5), end(-10.5)],
            body_radius: 0.25,
        }
    }

    /// A robot 8 u long and 3 u wide (its bodies' rectangle about its reference, grown by
    /// the world's body radius to that), 1 u high.
    fn long_robot() -> Footprint {
        Footprint { rect: [-3.75, 3.75, -1.25, 1.25], height: 1.0 }
    }

    fn goal(x: f64, y: f64, heading_deg: f64) -> PoseGoal {
        PoseGoal { position: [x, y], heading_deg, position_tolerance: 1.5, heading_tolerance_deg: 30.0 }
    }

    #[test]
    fn a_long_robot_turns_round_only_where_there_is_room() {
        let robot = [long_robot()];
        let from = [-5.0, 0.0, 0.0];
        // 4 u wide: along it, but not round; its width's disc (1.5 u) goes everywhere in it.
        let narrow = room(4.0);
        assert!(narrow.has_pose_route(&robot, from, (0.0, 0.0), &goal(5.0, 0.0, 0.0)));
        assert!(!narrow.has_pose_route(&robot, from, (0.0, 0.0), &goal(5.0, 0.0, 180.0)));
        assert!(narrow.has_route(&[robot[0].disc(0.25)], [from[0], from[1]], 0.0, [5.0, 0.0], 0.0));
        // 9 u wide: room to turn round (its half diagonal is 4.27 u).
        assert!(room(9.0).has_pose_route(&robot, from, (0.0, 0.0), &goal(5.0, 0.0, 180.0)));
    }

    #[test]
    fn a_long_robot_passes_a_slot_lined_up_with_it_and_not_one_narrower_than_itself() {
        let robot = [long_robot()];
        let (from, to) = ([-5.0, 0.0, 90.0], goal(5.0, 0.0, 90.0));
        // Facing along the wall, it turns to pass the 4 u slot and back beyond it.
        assert!(slot(4.0).has_pose_route(&robot, from, (0.0, 0.0), &to));
        assert!(!slot(2.5).has_pose_route(&robot, from, (0.0, 0.0), &to));
        // Overhead, a footprint passes under a bar higher than itself only.
        let mut w = slot(20.0);
        w.obstacles = vec![BoxObstacle { center: [0.0, 0.0], size: [2.0, 20.0], yaw_deg: 0.0, underside: 1.2 }];
        assert!(w.has_pose_route(&robot, from, (0.0, 0.0), &to));
        let tall = Footprint { height: 1.3, ..robot[0] };
        assert!(!w.has_pose_route(&[tall], from, (0.0, 0.0), &to));
        // Either footprint may hold a pose.
        assert!(w.has_pose_route(&[tall, robot[0]], from, (0.0, 0.0), &to));
    }

    #[test]
    fn a_large_field_gets_a_coarser_pose_grid_and_keeps_its_answers() {
        let robot = [long_robot()];
        let mut w = room(4.0);
        assert_eq!(w.pose_route_cell(), POSE_ROUTE_CELL);
        // 200 x 200 u: 0.6 u cells keep the grid within its poses.
        (w.min, w.max) = ([-100.0, -100.0], [100.0, 100.0]);
        let cell = w.pose_route_cell();
        assert!((0.55..0.65).contains(&cell), "{cell}");
        let from = [-5.0, 0.0, 0.0];
        assert!(w.has_pose_route(&robot, from, (0.0, 0.0), &goal(5.0, 0.0, 0.0)));
        assert!(!w.has_pose_route(&robot, from, (0.0, 0.0), &goal(5.0, 0.0, 180.0)));
    }

    #[test]
    fn a_long_robot_beside_a_wall_at_the_start_leaves_it_through_the_poses_near_it() {
        // Its side 0.5 u into the room's wall: the way starts there, and goes on from the
        // open poses within the start's radius.
        let w = room(9.0);
        let robot = [long_robot()];
        let from = [-5.0, 3.5, 0.0];
        assert!(!w.has_pose_route(&robot, from, (0.0, 0.0), &goal(5.0, 0.0, 0.0)));
        assert!(w.has_pose_route(&robot, from, (1.5, 0.0), &goal(5.0, 0.0, 0.0)));
    }

    #[test]
    fn a_start_beside_a_wall_leaves_it_through_the_free_cells_near_it() {
        // The start 0.5 u from the wall, within the wide disc's reach of it: the way starts
        // in its cell anyway, and goes on from there only through the free cells near it.
        let w = slot(4.0);
        let wide = Disc { radius: 1.5, height: 1.0 };
        assert!(!w.has_route(&[wide], [-1.0, 5.0], 0.0, [-5.0, 5.0], 0.0));
        assert!(w.has_route(&[wide], [-1.0, 5.0], 1.5, [-5.0, 5.0], 0.0));
    }
}
