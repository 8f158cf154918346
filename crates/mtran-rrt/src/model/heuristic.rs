//! The model planner's heuristic: a grid of the field, searched once from the goal, that
//! tells the lattice search how far a position still is from the goal (walls, and how fast a
//! robot passes under an overhead obstacle), and which way leads there (the waypoints the
//! planner heads for when a search runs out short of the goal).

use super::world::BoxWorld;
use crate::se2::PoseGoal;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// How close to a wall the heuristic's grid lets the robot's reference point pass (half an
/// M-TRAN block: less than any real clearance, so the estimate stays a lower bound). Fixed
/// for that reason.
pub const GRID_CLEARANCE: f64 = 0.5;

/// The heuristic of the model planner: the least time to the goal's position over a grid of
/// the bounds (Dijkstra from the goal, 8-connected), walls blocked, and under each overhead
/// obstacle only as fast as the fastest trusted step that fits under it.
pub(super) struct CostGrid {
    min: [f64; 2],
    n: [usize; 2],
    /// The grid's cell: the lattice's own (a coarser grid misses the gaps the lattice passes
    /// through).
    cell: f64,
    cost: Vec<f64>,
}

/// The index of the cell nearest `(x, y)` in a grid of `n` cells of `cell` from `min`
/// (clamped to the grid).
fn cell_index(min: [f64; 2], n: [usize; 2], cell: f64, x: f64, y: f64) -> usize {
    let ix = ((x - min[0]) / cell).round().clamp(0.0, (n[0] - 1) as f64) as usize;
    let iy = ((y - min[1]) / cell).round().clamp(0.0, (n[1] - 1) as f64) as usize;
    iy * n[0] + ix
}

impl CostGrid {
    pub(super) fn build(
        world: &BoxWorld,
        goal: &PoseGoal,
        vmax: f64,
        low_speed: &dyn Fn(f64) -> f64,
        dt: f64,
        clearance: f64,
        cell: f64,
    ) -> Self {
        let b = world;
        let n = grid_size(world, cell);
        let centre = |ix: usize, iy: usize| [b.min[0] + ix as f64 * cell, b.min[1] + iy as f64 * cell];
        let pace = pace(world, vmax, low_speed, dt, clearance, cell);
        let mut cost = vec![f64::INFINITY; n[0] * n[1]];
        let mut open = BinaryHeap::new();
        for iy in 0..n[1] {
            for ix in 0..n[0] {
                let [x, y] = centre(ix, iy);
                if (x - goal.position[0]).hypot(y - goal.position[1]) <= goal.position_tolerance {
                    cost[iy * n[0] + ix] = 0.0;
                    open.push(Reverse((0f64.to_bits(), iy * n[0] + ix)));
                }
            }
        }
        // The goal's own cell too, for a tolerance smaller than the cells.
        let g = cell_index(b.min, n, cell, goal.position[0], goal.position[1]);
        if cost[g] > 0.0 {
            cost[g] = 0.0;
            open.push(Reverse((0f64.to_bits(), g)));
        }
        while let Some(Reverse((c, k))) = open.pop() {
            let c = f64::from_bits(c);
            if c > cost[k] {
                continue;
            }
            for (j, len) in neighbours(n, k, cell) {
                let step = len * 0.5 * (pace[k] + pace[j]);
                if c + step < cost[j] {
                    cost[j] = c + step;
                    open.push(Reverse(((c + step).to_bits(), j)));
                }
            }
        }
        CostGrid { min: b.min, n, cell, cost }
    }

    fn index(&self, x: f64, y: f64) -> usize {
        cell_index(self.min, self.n, self.cell, x, y)
    }

    /// The least cost of the cells within `radius` of `(x, y)` (and of the cell holding it).
    pub(super) fn min_near(&self, x: f64, y: f64, radius: f64) -> f64 {
        let mut best = self.at(x, y);
        let k = (radius / self.cell).ceil() as i64;
        for i in -k..=k {
            for j in -k..=k {
                let (dx, dy) = (i as f64 * self.cell, j as f64 * self.cell);
                if dx.hypot(dy) <= radius {
                    best = best.min(self.at(x + dx, y + dy));
                }
            }
        }
        best
    }

    pub(super) fn at(&self, x: f64, y: f64) -> f64 {
        self.cost[self.index(x, y)]
    }

    /// The point `ahead` u along the grid's shortest way from `(x, y)` to the goal (steepest
    /// descent over the 8 neighbours), or where that way ends sooner; `None` if `(x, y)` has
    /// no way to the goal.
    pub(super) fn ahead(&self, x: f64, y: f64, ahead: f64) -> Option<[f64; 2]> {
        let mut k = self.index(x, y);
        if !self.cost[k].is_finite() {
            return None;
        }
        let mut walked = 0.0;
        while walked < ahead && self.cost[k] > 0.0 {
            let mut best = (self.cost[k], k, 0.0);
            for (j, len) in neighbours(self.n, k, self.cell) {
                if self.cost[j] < best.0 {
                    best = (self.cost[j], j, len);
                }
            }
            if best.1 == k {
                break;
            }
            (k, walked) = (best.1, walked + best.2);
        }
        Some([self.min[0] + (k % self.n[0]) as f64 * self.cell, self.min[1] + (k / self.n[0]) as f64 * self.cell])
    }
}

/// The cells of a grid of `cell` over the bounds of `world`, across and along.
pub(super) fn grid_size(world: &BoxWorld, cell: f64) -> [usize; 2] {
    [
        ((world.max[0] - world.min[0]) / cell).ceil() as usize + 1,
        ((world.max[1] - world.min[1]) / cell).ceil() as usize + 1,
    ]
}

/// Time per unit length through each cell of a grid of `cell` over `world` (infinite:
/// blocked): a robot at `vmax` per step of `dt`, blocked within `clearance` of a wall, and
/// under each overhead obstacle only as fast as `low_speed` of its underside.
pub(super) fn pace(
    world: &BoxWorld,
    vmax: f64,
    low_speed: &dyn Fn(f64) -> f64,
    dt: f64,
    clearance: f64,
    cell: f64,
) -> Vec<f64> {
    let n = grid_size(world, cell);
    let mut pace = vec![dt / vmax; n[0] * n[1]];
    for iy in 0..n[1] {
        for ix in 0..n[0] {
            let [x, y] = [world.min[0] + ix as f64 * cell, world.min[1] + iy as f64 * cell];
            for o in &world.obstacles {
                let d = o.footprint_distance(x, y);
                if !o.is_overhead() && d < clearance {
                    pace[iy * n[0] + ix] = f64::INFINITY;
                } else if o.is_overhead() && d <= world.body_radius {
                    let v = low_speed(o.underside);
                    let p = if v > 0.0 { dt / v } else { f64::INFINITY };
                    pace[iy * n[0] + ix] = pace[iy * n[0] + ix].max(p);
                }
            }
        }
    }
    pace
}

/// The 8 neighbours of cell `k` of a grid of `n` cells inside it, each with the length of the
/// step to it (u).
pub(super) fn neighbours(n: [usize; 2], k: usize, cell: f64) -> impl Iterator<Item = (usize, f64)> {
    let (ix, iy) = ((k % n[0]) as i64, (k / n[0]) as i64);
    [(-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1)].into_iter().filter_map(move |(dx, dy)| {
        let (jx, jy) = (ix + dx, iy + dy);
        if jx < 0 || jy < 0 || jx >= n[0] as i64 || jy >= n[1] as i64 {
            return None;
        }
        let len = if dx != 0 && dy != 0 { std::f64::consts::SQRT_2 } else { 1.0 } * cell;
        Some((jy as usize * n[0] + jx as usize, len))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn goal(x: f64, y: f64, heading_tolerance_deg: f64) -> PoseGoal {
        PoseGoal { position: [x, y], heading_deg: 0.0, position_tolerance: 0.6, heading_tolerance_deg }
    }

    #[test]
    fn the_plane_grid_leads_round_a_wall() {
        use super::super::world::BoxObstacle;
        let wall = BoxObstacle { center: [2.5, 0.0], size: [1.0, 9.0], yaw_deg: 0.0, underside: 0.0 };
        let field = BoxWorld { min: [-10.0, -10.0], max: [10.0, 10.0], obstacles: vec![wall], body_radius: 0.7 };
        let g = CostGrid::build(&field, &goal(5.0, 0.0, 180.0), 1.0, &|_| 1.0, 1.0, 2.0, 0.25);
        // Five units along the way from behind the wall: toward its end, not through it.
        let w = g.ahead(0.0, 0.0, 5.0).unwrap();
        assert!(w[0] < 2.5 - 2.0 && w[1].abs() > 2.0, "{w:?}");
        assert!(g.ahead(2.5, 0.0, 5.0).is_none(), "no way from inside the wall");
    }
}
