//! The heading-aware part of the model planner's heuristic: the least time to the goal over
//! a grid of poses (the lattice's cells across the plane, heading bins), where a pose is open
//! only where the robot's body fits there beside the walls. It tells the search what the
//! plane grid cannot: that a long robot passes a gap only lined up with it, and turns only
//! where there is room to.
//!
//! The body is the rectangle every step of the model covers at its start (the intersection of
//! their first snapshots: a rectangle the robot's bodies cover whatever its stance),
//! shrunk so that it fits wherever some pose of the cell and bin fits, which keeps the time a
//! lower bound: by how far the rectangle's corners move over half a bin of heading and half a
//! cell's diagonal.
//!
//! Each move across the grid is priced by how fast the robot goes that way in its own frame
//! ([`Ways`]): no faster than the most any one of its steps moves along that direction,
//! which no combination of steps beats without turning. A caterpillar that rolls 7 u a step
//! sideways and crawls 0.5 u ahead then faces across its way before it sets off, and under a
//! tunnel only the low steps count. A move is priced at its bin's centre heading and the
//! heading it starts at, so this part is not a strict lower bound: within a bin's 10 degrees
//! a robot that only rolls sideways, 4.9 deg off its way, makes 0.6 u a step along it, where
//! the grid has it turn first. The supports are those of the steps searched when the grid is
//! built; a walk that loosens its trust rule later keeps them.

use super::heuristic::{grid_size, neighbours as plane_neighbours};
use super::roles::Rect;
use super::steps::SUPPORT_DIRECTIONS;
use super::world::{BoxWorld, Obb};
use crate::se2::{PoseGoal, wrap_deg};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// The heading bins of the grid: 10 degrees each.
pub const POSE_GRID_BINS: usize = 36;

/// The least time to the goal from each pose of a grid of the bounds, with the robot's body
/// kept clear of the walls (see the [module docs](self)).
pub(super) struct PoseGrid {
    min: [f64; 2],
    n: [usize; 2],
    cell: f64,
    cost: Vec<f64>,
}

/// What a [`PoseGrid`] is built from besides the world and the goal.
pub(super) struct PoseGridSpec<'a> {
    /// The rectangle of the bodies (as the world's body radius has them) every step covers
    /// at its start, in the robot's frame.
    pub(super) body: Rect,
    /// The fastest step's turn (degrees) and a step's duration.
    pub(super) wmax: f64,
    pub(super) dt: f64,
    /// Time per unit length through each cell of the plane grid (overhead obstacles slow
    /// it), `n[0] * n[1]` of them, the plane grid's own cells.
    pub(super) pace: &'a [f64],
    /// The cell across the plane.
    pub(super) cell: f64,
    /// Where the way's pace depends on which way the robot moves in its own frame: `None`
    /// prices every direction by `pace` alone.
    pub(super) ways: Option<Ways<'a>>,
    /// Whether the goal region's poses count as open even where the body does not fit
    /// there (a body longer than the region leaves room for: the goal test is on the pose).
    pub(super) goal_open: bool,
}

/// How fast the robot moves along each direction of its own frame, by cell: a robot that
/// rolls sideways and barely crawls ahead must turn before it goes a way it faces.
pub(super) struct Ways<'a> {
    /// The class of each cell of the plane grid (an index into `support`: in the open, or
    /// under an overhead obstacle of some height).
    pub(super) class: &'a [usize],
    /// Per class, the most a step moves along each of [`SUPPORT_DIRECTIONS`] directions of
    /// the robot's frame (u per step; [`super::steps::Steps::support`]).
    pub(super) support: &'a [Vec<f64>],
}

impl Ways<'_> {
    /// Time per unit length of a move by class, by the move's cell offsets
    /// ([`offset_index`]) and by heading bin (of `bin` degrees), for steps of `dt`:
    /// indexed `(class * 9 + offset) * POSE_GRID_BINS + bin`; infinite where no step moves
    /// that way.
    fn table(&self, bin: f64, dt: f64) -> Vec<f64> {
        let per = 360.0 / SUPPORT_DIRECTIONS as f64;
        let mut t = Vec::with_capacity(self.support.len() * 9 * POSE_GRID_BINS);
        for support in self.support {
            for d in 0..9 {
                let (dx, dy) = ((d / 3) as f64 - 1.0, (d % 3) as f64 - 1.0);
                let direction = dy.atan2(dx).to_degrees();
                for b in 0..POSE_GRID_BINS {
                    let at = ((direction - b as f64 * bin) / per).round() as i64;
                    let v = support[at.rem_euclid(SUPPORT_DIRECTIONS as i64) as usize];
                    t.push(if v > 1e-6 { dt / v } else { f64::INFINITY });
                }
            }
        }
        t
    }
}

/// The index of the move from cell `from` to its neighbour `to` of a grid of `n` cells:
/// `(dx + 1) * 3 + (dy + 1)` of its cell offsets.
fn offset_index(n: [usize; 2], from: usize, to: usize) -> usize {
    let dx = (to % n[0]) as i64 - (from % n[0]) as i64;
    let dy = (to / n[0]) as i64 - (from / n[0]) as i64;
    ((dx + 1) * 3 + (dy + 1)) as usize
}

impl PoseGrid {
    /// The grid toward `goal`; `None` where no pose of the goal region is open (the plane
    /// grid alone then prices the way).
    pub(super) fn build(world: &BoxWorld, goal: &PoseGoal, spec: &PoseGridSpec<'_>) -> Option<Self> {
        let cell = spec.cell;
        let n = grid_size(world, cell);
        debug_assert_eq!(spec.pace.len(), n[0] * n[1], "the pace of the plane grid's own cells");
        let open = open_poses(world, n, spec);
        let bin = 360.0 / POSE_GRID_BINS as f64;
        let centre = |ix: usize, iy: usize| [world.min[0] + ix as f64 * cell, world.min[1] + iy as f64 * cell];
        let mut cost = vec![f64::INFINITY; open.len()];
        let mut queue = BinaryHeap::new();
        for iy in 0..n[1] {
            for ix in 0..n[0] {
                let [x, y] = centre(ix, iy);
                if (x - goal.position[0]).hypot(y - goal.position[1]) > goal.position_tolerance + cell {
                    continue;
                }
                for b in 0..POSE_GRID_BINS {
                    let k = (iy * n[0] + ix) * POSE_GRID_BINS + b;
                    let off = wrap_deg(b as f64 * bin - goal.heading_deg).abs();
                    if (open[k] || spec.goal_open) && off <= goal.heading_tolerance_deg + bin / 2.0 {
                        cost[k] = 0.0;
                        queue.push(Reverse((0f64.to_bits(), k)));
                    }
                }
            }
        }
        if queue.is_empty() {
            return None;
        }
        let turn = bin / spec.wmax * spec.dt;
        // The directional pace by class, direction of the move (its cell offsets) and bin.
        let table = spec.ways.as_ref().map(|w| w.table(bin, spec.dt));
        let pace = |c: usize, d: usize, jb: usize| match (&table, &spec.ways) {
            (Some(t), Some(w)) => spec.pace[c].max(t[(w.class[c] * 9 + d) * POSE_GRID_BINS + jb]),
            _ => spec.pace[c],
        };
        while let Some(Reverse((c, k))) = queue.pop() {
            let c = f64::from_bits(c);
            if c > cost[k] {
                continue;
            }
            let (p, b) = (k / POSE_GRID_BINS, k % POSE_GRID_BINS);
            for (q, len) in plane_neighbours(n, p, cell) {
                // The robot moves from q to p (the costs are times to the goal).
                let d = offset_index(n, q, p);
                for db in [0, 1, POSE_GRID_BINS - 1] {
                    let jb = (b + db) % POSE_GRID_BINS;
                    let j = q * POSE_GRID_BINS + jb;
                    let step = len * 0.5 * (pace(p, d, jb) + pace(q, d, jb));
                    let t = if db == 0 { step } else { step.max(turn) };
                    if open[j] && c + t < cost[j] {
                        cost[j] = c + t;
                        queue.push(Reverse(((c + t).to_bits(), j)));
                    }
                }
            }
            for db in [1, POSE_GRID_BINS - 1] {
                let j = p * POSE_GRID_BINS + (b + db) % POSE_GRID_BINS;
                if open[j] && c + turn < cost[j] {
                    cost[j] = c + turn;
                    queue.push(Reverse(((c + turn).to_bits(), j)));
                }
            }
        }
        Some(PoseGrid { min: world.min, n, cell, cost })
    }

    /// The least time from `pose` (its nearest cell and bin) to the goal; infinite where
    /// that pose is closed or has no way.
    pub(super) fn at(&self, pose: [f64; 3]) -> f64 {
        let ix = ((pose[0] - self.min[0]) / self.cell).round().clamp(0.0, (self.n[0] - 1) as f64) as usize;
        let iy = ((pose[1] - self.min[1]) / self.cell).round().clamp(0.0, (self.n[1] - 1) as f64) as usize;
        let bin = 360.0 / POSE_GRID_BINS as f64;
        let b = ((pose[2].rem_euclid(360.0) / bin).round() as usize) % POSE_GRID_BINS;
        self.cost[(iy * self.n[0] + ix) * POSE_GRID_BINS + b]
    }
}

/// The classes of [`Ways`] for a plane grid of `cell` over `world`: per cell, the index of
/// the lowest underside of the overhead obstacles within the body radius of it (as
/// [`super::heuristic::pace`] slows the way under them), and the undersides (the first,
/// infinite: the open).
pub(super) fn overhead_classes(world: &BoxWorld, cell: f64) -> (Vec<usize>, Vec<f64>) {
    let n = grid_size(world, cell);
    let mut undersides = vec![f64::INFINITY];
    for o in world.obstacles.iter().filter(|o| o.is_overhead()) {
        if !undersides.contains(&o.underside) {
            undersides.push(o.underside);
        }
    }
    let mut class = vec![0; n[0] * n[1]];
    for iy in 0..n[1] {
        for ix in 0..n[0] {
            let [x, y] = [world.min[0] + ix as f64 * cell, world.min[1] + iy as f64 * cell];
            for o in
                world.obstacles.iter().filter(|o| o.is_overhead() && o.footprint_distance(x, y) <= world.body_radius)
            {
                let c = undersides.iter().position(|&u| u == o.underside).expect("listed");
                let k = iy * n[0] + ix;
                if undersides[c] < undersides[class[k]] {
                    class[k] = c;
                }
            }
        }
    }
    (class, undersides)
}

/// Which poses of the grid hold the shrunk body clear of every wall (overhead obstacles
/// slow the way through `pace` instead), indexed `(cell) * POSE_GRID_BINS + bin`.
fn open_poses(world: &BoxWorld, n: [usize; 2], spec: &PoseGridSpec<'_>) -> Vec<bool> {
    let r = spec.body;
    let cell = spec.cell;
    let bin = (360.0 / POSE_GRID_BINS as f64).to_radians();
    let (hl, hw) = ((r[1] - r[0]) as f64 / 2.0 + world.body_radius, (r[3] - r[2]) as f64 / 2.0 + world.body_radius);
    let slack = cell * std::f64::consts::FRAC_1_SQRT_2;
    let h = [(hl - hw * (bin / 2.0).sin() - slack).max(0.0), (hw - hl * (bin / 2.0).sin() - slack).max(0.0)];
    let (u, v) = ((r[0] + r[1]) as f64 / 2.0, (r[2] + r[3]) as f64 / 2.0);
    let reach = u.hypot(v) + h[0].hypot(h[1]);
    let mut open = vec![true; n[0] * n[1] * POSE_GRID_BINS];
    for o in world.obstacles.iter().filter(|o| !o.is_overhead()) {
        let ob = Obb::of(o);
        let extent = reach + o.half_diagonal();
        let lo = |i: usize| ((o.center[i] - extent - world.min[i]) / cell).floor().max(0.0) as usize;
        let hi = |i: usize| (((o.center[i] + extent - world.min[i]) / cell).ceil().max(0.0) as usize).min(n[i] - 1);
        for iy in lo(1)..=hi(1) {
            for ix in lo(0)..=hi(0) {
                let (x, y) = (world.min[0] + ix as f64 * cell, world.min[1] + iy as f64 * cell);
                for b in 0..POSE_GRID_BINS {
                    let k = (iy * n[0] + ix) * POSE_GRID_BINS + b;
                    if !open[k] {
                        continue;
                    }
                    let a = b as f64 * bin;
                    let (s, c) = a.sin_cos();
                    let body = Obb::turned([x + c * u - s * v, y + s * u + c * v], h, (s, c));
                    if body.overlaps(&ob) {
                        open[k] = false;
                    }
                }
            }
        }
    }
    open
}

#[cfg(test)]
mod tests {
    use super::super::heuristic::pace;
    use super::super::world::BoxObstacle;
    use super::*;

    /// A wall across the field at x = 5 with a gap of `gap` u about y = 0, the goal beyond.
    fn gap_grid(gap: f64) -> PoseGrid {
        let half = 20.0;
        let wall = |y: f64| BoxObstacle { center: [5.0, y], size: [1.0, 2.0 * half], yaw_deg: 0.0, underside: 0.0 };
        let world = BoxWorld {
            min: [-10.0, -10.0],
            max: [20.0, 10.0],
            obstacles: vec![wall(gap / 2.0 + half), wall(-gap / 2.0 - half)],
            body_radius: 0.5,
        };
        let goal =
            PoseGoal { position: [15.0, 0.0], heading_deg: 0.0, position_tolerance: 1.0, heading_tolerance_deg: 180.0 };
        let cell = 0.25;
        let pace = pace(&world, 1.0, &|_| 1.0, 1.0, 0.0, cell);
        // A body 8 u long and 2 u across (centres 7 by 1 u, grown by 0.5 u) that turns 10
        // deg a step: a quarter turn takes as long as 9 u of way.
        let spec = PoseGridSpec {
            body: [-3.5, 3.5, -0.5, 0.5],
            wmax: 10.0,
            dt: 1.0,
            pace: &pace,
            cell,
            ways: None,
            goal_open: false,
        };
        PoseGrid::build(&world, &goal, &spec).expect("the goal region is open")
    }

    #[test]
    fn a_long_body_passes_a_gap_only_lined_up_with_it() {
        let g = gap_grid(3.0);
        // In the gap: open along it, closed across it.
        assert!(g.at([5.0, 0.0, 0.0]).is_finite());
        assert!(g.at([5.0, 0.0, 90.0]).is_infinite());
        // Before it, standing across: it must turn first, where there is room, so the way
        // costs more than from the same place lined up.
        let (along, across) = (g.at([-2.0, 0.0, 0.0]), g.at([-2.0, 0.0, 90.0]));
        assert!(across > along + 0.5, "across {across}, along {along}");
        // Still a lower bound: no less than the straight way to the goal region's edge (its
        // cells reach a cell further).
        assert!(along >= 17.0 - 1.0 - 0.25 - 1e-9, "{along}");
    }

    #[test]
    fn a_robot_that_only_rolls_sideways_turns_before_it_goes_the_way_it_faces() {
        // The open field, the goal 10 u ahead; a small body that turns 10 deg a step and
        // moves 1 u a step to either side and nowhere else.
        let world = BoxWorld { min: [-10.0, -10.0], max: [20.0, 10.0], obstacles: vec![], body_radius: 0.5 };
        let goal =
            PoseGoal { position: [10.0, 0.0], heading_deg: 0.0, position_tolerance: 1.0, heading_tolerance_deg: 180.0 };
        let cell = 0.25;
        let pace = pace(&world, 1.0, &|_| 1.0, 1.0, 0.0, cell);
        let (class, undersides) = overhead_classes(&world, cell);
        assert_eq!(undersides, vec![f64::INFINITY], "the open alone");
        let sideways: Vec<f64> = (0..SUPPORT_DIRECTIONS)
            .map(|k| (k as f64 * std::f64::consts::TAU / SUPPORT_DIRECTIONS as f64).sin().abs())
            .collect();
        let support = vec![sideways];
        let ways = |on: bool| on.then_some(Ways { class: &class, support: &support });
        let spec = |on| PoseGridSpec {
            body: [0.0, 0.0, 0.0, 0.0],
            wmax: 10.0,
            dt: 1.0,
            pace: &pace,
            cell,
            ways: ways(on),
            goal_open: false,
        };
        let plain = PoseGrid::build(&world, &goal, &spec(false)).expect("open");
        let rolling = PoseGrid::build(&world, &goal, &spec(true)).expect("open");
        // Priced by the fastest step alone, the heading makes no odds: a turn is made on
        // the way (8.75 u from the cell nearest the start to the goal region's edge).
        let (a, b) = (plain.at([0.0, 0.0, 0.0]), plain.at([0.0, 0.0, 90.0]));
        assert_eq!(a, b);
        assert!((a - 8.75).abs() < 1e-9, "{a}");
        // Rolling: standing across the way it goes at full speed, the same price; facing it,
        // it must turn before it gets up to speed (a quarter turn is 9 steps of 10 deg, part
        // of it made while it moves aslant).
        let (facing, across) = (rolling.at([0.0, 0.0, 0.0]), rolling.at([0.0, 0.0, 90.0]));
        assert!((across - b).abs() < 1e-9, "across {across}");
        assert!(facing > across + 5.0, "facing {facing}, across {across}");
    }

    #[test]
    fn a_gap_narrower_than_the_shrunk_body_is_closed_at_every_heading() {
        // The shrunk body is 0.95 u across (1 u less the corners' swing over half a bin and
        // half a cell's diagonal).
        let g = gap_grid(0.8);
        assert!((0..36).all(|b| g.at([-2.0, 0.0, b as f64 * 10.0]).is_infinite()));
        // A wider one is open lined up, both ways along it.
        let g = gap_grid(2.5);
        assert!(g.at([-2.0, 0.0, 0.0]).is_finite() && g.at([-2.0, 0.0, 180.0]).is_finite());
    }
}
