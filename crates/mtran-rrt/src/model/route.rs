//! Whether a robot can get from one place to another at all: a way on a grid for the discs
//! the robot covers at rest, past the walls and under the overhead obstacles it fits under.
//! Used to refuse a problem before planning (no way for the robot's narrowest stance) and by
//! problem generators to keep only problems that have one.

use super::world::{BoxWorld, Footprint};
use std::collections::VecDeque;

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
        discs.iter().any(|d| {
            self.obstacles
                .iter()
                .all(|o| (o.is_overhead() && o.underside > d.height) || o.footprint_distance(x, y) > d.radius)
        })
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
