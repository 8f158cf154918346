//! Joint-grid A*: a collision-free path through a few joint angles, for motions a robot plans
//! in its joint space (a module carrying its free block to a new face, say).
//!
//! The joints' ranges are cut into a grid of one step; A* searches the grid from the start to
//! the goal (each exact, joined to its nearest grid point) with diagonal moves, Euclidean costs
//! and the Euclidean heuristic (so the path is the shortest on the grid), asking a validity
//! callback of every configuration along every edge at a finer spacing, then shortens the path
//! by dropping waypoints whose neighbours see each other. Deterministic: ties break by grid
//! index. Nothing here knows what the joints move.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};
use thiserror::Error;

/// The grid: each joint's range (lower, upper) and the step, in one unit (degrees, say).
#[derive(Clone, Debug, PartialEq)]
pub struct JointGrid {
    /// Each joint's range, lower bound first.
    pub ranges: Vec<(f64, f64)>,
    /// The grid step.
    pub step: f64,
    /// The spacing at which edges are checked (at most `step`).
    pub check_step: f64,
    /// The most grid points A* may expand before it gives up.
    pub max_expansions: usize,
}

/// A path found by [`plan`]: the waypoints from the start to the goal (each a configuration)
/// and how many grid points A* expanded.
#[derive(Clone, Debug, PartialEq)]
pub struct GridPath {
    /// The configurations to pass through, the start first and the goal last.
    pub waypoints: Vec<Vec<f64>>,
    /// Grid points expanded.
    pub expanded: usize,
}

impl GridPath {
    /// The path's length (Euclidean, in the joints' unit).
    pub fn length(&self) -> f64 {
        self.waypoints.windows(2).map(|w| distance(&w[0], &w[1])).sum()
    }
}

/// Why no path was found.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum GridError {
    /// A grid that cannot be searched.
    #[error("joint grid: {0}")]
    BadGrid(String),
    /// The start or the goal is not a configuration of the grid's joints, or is not valid.
    #[error("the {which} configuration {config:?} is {why}")]
    BadEnd {
        /// `start` or `goal`.
        which: &'static str,
        /// The configuration.
        config: Vec<f64>,
        /// Why: out of range, not valid.
        why: &'static str,
    },
    /// The search ran out of grid points or of its budget.
    #[error("no valid path on the grid ({expanded} grid points expanded{})", if *.exhausted { ", every reachable one" } else { ", the budget" })]
    NoPath {
        /// Grid points expanded.
        expanded: usize,
        /// Whether every grid point reachable from the start was expanded (else the budget ran
        /// out).
        exhausted: bool,
    },
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

/// Whether every configuration on the segment from `a` to `b`, at most `spacing` apart, is
/// valid (`a` itself is not asked).
fn segment_valid(a: &[f64], b: &[f64], spacing: f64, valid: &mut impl FnMut(&[f64]) -> bool) -> bool {
    let n = ((distance(a, b) / spacing).ceil() as usize).max(1);
    let mut q = vec![0.0; a.len()];
    (1..=n).all(|k| {
        let t = k as f64 / n as f64;
        for (i, v) in q.iter_mut().enumerate() {
            *v = a[i] + t * (b[i] - a[i]);
        }
        valid(&q)
    })
}

/// An open grid point: its estimated total cost, its cost so far and its index, ordered for
/// a min-heap with ties broken by the index.
#[derive(PartialEq)]
struct Open {
    f: f64,
    g: f64,
    cell: Vec<i64>,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other.f.total_cmp(&self.f).then_with(|| other.cell.cmp(&self.cell))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// A valid path from `start` to `goal` through the grid, every configuration along it
/// (checked `grid.check_step` apart) valid by `valid`.
pub fn plan(
    grid: &JointGrid,
    start: &[f64],
    goal: &[f64],
    mut valid: impl FnMut(&[f64]) -> bool,
) -> Result<GridPath, GridError> {
    let n = grid.ranges.len();
    if n == 0 || !(grid.step.is_finite() && grid.step > 0.0) {
        return Err(GridError::BadGrid(format!("{n} joints, step {}", grid.step)));
    }
    if !(grid.check_step.is_finite() && grid.check_step > 0.0 && grid.check_step <= grid.step) {
        return Err(GridError::BadGrid(format!("check step {} is not in (0, step]", grid.check_step)));
    }
    if grid.ranges.iter().any(|(lo, hi)| !(lo.is_finite() && hi.is_finite() && lo <= hi)) {
        return Err(GridError::BadGrid(format!("ranges {:?}", grid.ranges)));
    }
    for (which, c) in [("start", start), ("goal", goal)] {
        let inside = c.len() == n && c.iter().zip(&grid.ranges).all(|(v, (lo, hi))| v >= lo && v <= hi);
        if !inside {
            return Err(GridError::BadEnd { which, config: c.to_vec(), why: "out of the joints' ranges" });
        }
        if !valid(c) {
            return Err(GridError::BadEnd { which, config: c.to_vec(), why: "not valid" });
        }
    }
    let cells: Vec<i64> = grid.ranges.iter().map(|(lo, hi)| ((hi - lo) / grid.step).floor() as i64).collect();
    let at = |cell: &[i64]| -> Vec<f64> {
        cell.iter().zip(&grid.ranges).map(|(&k, (lo, _))| lo + k as f64 * grid.step).collect()
    };
    let nearest = |c: &[f64]| -> Vec<i64> {
        c.iter()
            .zip(&grid.ranges)
            .zip(&cells)
            .map(|((v, (lo, _)), &m)| ((v - lo) / grid.step).round().clamp(0.0, m as f64) as i64)
            .collect()
    };
    // The start and the goal are their own nodes, joined to their nearest grid points; a
    // straight segment between them is tried first.
    if segment_valid(start, goal, grid.check_step, &mut valid) {
        return Ok(GridPath { waypoints: vec![start.to_vec(), goal.to_vec()], expanded: 0 });
    }
    let (first, last) = (nearest(start), nearest(goal));
    let (first_q, last_q) = (at(&first), at(&last));
    if !segment_valid(start, &first_q, grid.check_step, &mut valid) {
        return Err(GridError::NoPath { expanded: 0, exhausted: true });
    }
    let goal_link_valid = segment_valid(&last_q, goal, grid.check_step, &mut valid);
    let mut came: HashMap<Vec<i64>, (Vec<i64>, f64)> = HashMap::new();
    came.insert(first.clone(), (first.clone(), distance(start, &first_q)));
    let mut open = BinaryHeap::new();
    let g0 = distance(start, &first_q);
    open.push(Open { f: g0 + distance(&first_q, goal), g: g0, cell: first.clone() });
    let mut expanded = 0;
    let offsets = neighbour_offsets(n);
    while let Some(Open { g, cell, .. }) = open.pop() {
        if came.get(&cell).is_some_and(|(_, best)| *best < g) {
            continue;
        }
        if cell == last && goal_link_valid {
            let mut path = vec![goal.to_vec()];
            let mut c = cell;
            loop {
                path.push(at(&c));
                let (parent, _) = &came[&c];
                if *parent == c {
                    break;
                }
                c = parent.clone();
            }
            path.push(start.to_vec());
            path.reverse();
            path.dedup();
            return Ok(GridPath { waypoints: shortcut(path, grid.check_step, &mut valid), expanded });
        }
        expanded += 1;
        if expanded > grid.max_expansions {
            return Err(GridError::NoPath { expanded, exhausted: false });
        }
        let q = at(&cell);
        for off in &offsets {
            let next: Vec<i64> = cell.iter().zip(off).map(|(c, o)| c + o).collect();
            if next.iter().zip(&cells).any(|(&k, &m)| k < 0 || k > m) {
                continue;
            }
            let nq = at(&next);
            let g_next = g + distance(&q, &nq);
            if came.get(&next).is_some_and(|(_, best)| *best <= g_next) {
                continue;
            }
            if !segment_valid(&q, &nq, grid.check_step, &mut valid) {
                continue;
            }
            came.insert(next.clone(), (cell.clone(), g_next));
            open.push(Open { f: g_next + distance(&nq, goal), g: g_next, cell: next });
        }
    }
    Err(GridError::NoPath { expanded, exhausted: true })
}

/// Every move to a neighbouring grid point: each joint by -1, 0 or +1 steps, not all 0.
fn neighbour_offsets(n: usize) -> Vec<Vec<i64>> {
    let mut out = vec![vec![]];
    for _ in 0..n {
        out = out.into_iter().flat_map(|o: Vec<i64>| [-1, 0, 1].map(|d| [o.clone(), vec![d]].concat())).collect();
    }
    out.retain(|o| o.iter().any(|&d| d != 0));
    out
}

/// The path with every waypoint dropped whose neighbours see each other (greedily from the
/// start: the farthest waypoint in sight is the next).
fn shortcut(path: Vec<Vec<f64>>, spacing: f64, valid: &mut impl FnMut(&[f64]) -> bool) -> Vec<Vec<f64>> {
    let mut out = vec![path[0].clone()];
    let mut i = 0;
    while i + 1 < path.len() {
        let mut j = path.len() - 1;
        while j > i + 1 && !segment_valid(&path[i], &path[j], spacing, valid) {
            j -= 1;
        }
        out.push(path[j].clone());
        i = j;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> JointGrid {
        JointGrid { ranges: vec![(-90.0, 90.0), (-90.0, 90.0)], step: 5.0, check_step: 1.0, max_expansions: 100_000 }
    }

    /// Valid outside a wall at x in [-10, 10] for y below 60.
    fn wall(q: &[f64]) -> bool {
        !(q[0].abs() <= 10.0 && q[1] < 60.0)
    }

    #[test]
    fn a_straight_segment_when_nothing_is_in_the_way() {
        let p = plan(&grid(), &[-30.0, 0.0], &[40.0, 10.0], |_| true).unwrap();
        assert_eq!(p.waypoints, vec![vec![-30.0, 0.0], vec![40.0, 10.0]]);
        assert_eq!(p.expanded, 0);
    }

    #[test]
    fn around_a_wall_every_configuration_valid_and_nearly_shortest() {
        let (start, goal) = ([-50.0, 0.0], [50.0, 0.0]);
        let p = plan(&grid(), &start, &goal, wall).unwrap();
        assert_eq!(
            (p.waypoints.first().unwrap().as_slice(), p.waypoints.last().unwrap().as_slice()),
            (&start[..], &goal[..])
        );
        for w in p.waypoints.windows(2) {
            assert!(segment_valid(&w[0], &w[1], 0.5, &mut wall), "{w:?}");
        }
        // Over the wall's end at y = 60: the shortest way is two segments of about
        // sqrt(40^2 + 60^2) + 20, so about 164 (the corners of the grid cost a little more).
        let best = 2.0 * (40.0f64.powi(2) + 60.0f64.powi(2)).sqrt() + 20.0;
        assert!(p.length() >= best - 1e-9 && p.length() < best * 1.05, "{} against {best}", p.length());
        // The same again: deterministic.
        assert_eq!(plan(&grid(), &start, &goal, wall).unwrap(), p);
    }

    #[test]
    fn no_path_and_bad_ends_say_why() {
        let closed = |q: &[f64]| q[0].abs() > 10.0;
        assert!(matches!(
            plan(&grid(), &[-50.0, 0.0], &[50.0, 0.0], closed),
            Err(GridError::NoPath { exhausted: true, .. })
        ));
        assert!(matches!(
            plan(&grid(), &[0.0, 0.0], &[50.0, 0.0], wall),
            Err(GridError::BadEnd { which: "start", why: "not valid", .. })
        ));
        assert!(matches!(
            plan(&grid(), &[-50.0, 0.0], &[95.0, 0.0], wall),
            Err(GridError::BadEnd { which: "goal", .. })
        ));
        let tight = JointGrid { max_expansions: 3, ..grid() };
        assert!(matches!(
            plan(&tight, &[-50.0, 0.0], &[50.0, 0.0], wall),
            Err(GridError::NoPath { exhausted: false, .. })
        ));
        let bad = JointGrid { step: 0.0, ..grid() };
        assert!(matches!(plan(&bad, &[0.0, 0.0], &[1.0, 0.0], |_| true), Err(GridError::BadGrid(_))));
    }
}
