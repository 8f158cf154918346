//! Weighted A* over a lattice of motion primitives: the search of the model planner.
//!
//! A state is a planar pose `(x, y, theta)` and a mode (for a robot, what it arrived by: the
//! input of the step that led there, which decides which steps follow and how they go); an
//! edge is a [`Primitive`], a step whose motion in the state's own frame a motion model
//! predicts, and which leads to a mode of its own. Poses stay continuous; states are merged
//! by lattice cell (`cell` u, `heading_cell_deg`, the mode's class), as
//! hybrid A* does (Dolgov et al., 2008), so the search explores each cell once. The cost of a
//! path is the sum of its primitives' costs (the duration of the behaviour); the heuristic is
//! the least number of steps the fastest primitive and the fastest turn need to close the
//! remaining position and heading errors, so with `weight` 1 the search is admissible and
//! larger weights trade path cost for search time (weighted A*, Pohl 1970).
//!
//! Validity of an edge is the caller's (a closure: obstacles, bounds, what was seen to fail);
//! the search counts the edges it tried.

use crate::se2::{Pose2, PoseGoal};
use rustc_hash::FxHashMap;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::collections::hash_map::Entry;

/// A motion primitive: one input, the motion it makes from a mode, and where it leads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Primitive {
    /// The input's index.
    pub input: usize,
    /// The mode of the state it ends in.
    pub next: usize,
    /// Motion in the frame of the state it starts from: forward, left, turn (degrees).
    pub motion: [f64; 3],
    /// Its cost (a duration).
    pub cost: f64,
}

/// The lattice a search runs on: the edges out of each mode, their validity, and which
/// modes count as one for merging states.
pub trait Lattice {
    /// Appends the edges out of `mode` to `out`.
    fn edges(&self, mode: usize, out: &mut Vec<Primitive>);
    /// Whether the edge `p` may be taken from `from` in `mode`.
    fn valid(&self, from: [f64; 3], mode: usize, p: &Primitive) -> bool;
    /// The class of a mode: states in one lattice cell whose modes share a class are
    /// merged (the first to arrive is kept).
    fn class(&self, mode: usize) -> usize;
    /// For the heuristic: the longest motion of any edge, the largest turn (degrees) and the
    /// least cost.
    fn limits(&self) -> (f64, f64, f64);
    /// A lower estimate of the cost from `pose` to the goal's position that knows the
    /// obstacles (for example a grid search of the plane); `None` (the default) uses the
    /// straight-line distance over the longest motion. The search takes the larger of this
    /// and the heading's own estimate.
    fn position_cost_to_go(&self, _pose: [f64; 3]) -> Option<f64> {
        None
    }
}

/// A lattice of fixed primitive lists, one per mode (the mode is its own class).
pub struct Fixed<'a, F: Fn([f64; 3], usize, &Primitive) -> bool> {
    /// `primitives[c]`: the edges out of mode `c`.
    pub primitives: &'a [Vec<Primitive>],
    /// Edge validity.
    pub valid: F,
}

impl<F: Fn([f64; 3], usize, &Primitive) -> bool> Lattice for Fixed<'_, F> {
    fn edges(&self, mode: usize, out: &mut Vec<Primitive>) {
        out.extend_from_slice(&self.primitives[mode]);
    }
    fn valid(&self, from: [f64; 3], mode: usize, p: &Primitive) -> bool {
        (self.valid)(from, mode, p)
    }
    fn class(&self, mode: usize) -> usize {
        mode
    }
    fn limits(&self) -> (f64, f64, f64) {
        limits_of(self.primitives.iter().flatten())
    }
}

/// [`Lattice::limits`] of a set of primitives.
pub fn limits_of<'a>(ps: impl Iterator<Item = &'a Primitive> + Clone) -> (f64, f64, f64) {
    let vmax = ps.clone().map(|p| p.motion[0].hypot(p.motion[1])).fold(1e-9, f64::max);
    let wmax = ps.clone().map(|p| p.motion[2].abs()).fold(1e-9, f64::max);
    let cmin = ps.map(|p| p.cost).fold(f64::INFINITY, f64::min);
    (vmax, wmax, if cmin.is_finite() { cmin } else { 1.0 })
}

/// The search's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LatticeSettings {
    /// `f = g + weight * h`; 1 is A*.
    pub weight: f64,
    /// Lattice cell across the plane.
    pub cell: f64,
    /// Lattice cell of heading, degrees.
    pub heading_cell_deg: f64,
    /// The most states one search expands.
    pub max_expansions: usize,
}

/// One step of a found path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LatticeStep {
    /// The mode the step starts from.
    pub mode: usize,
    /// The edge taken.
    pub primitive: Primitive,
    /// The pose the step starts from.
    pub from: [f64; 3],
    /// The pose the model predicts it ends at.
    pub to: [f64; 3],
}

/// What a search found.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct LatticeResult {
    /// The path (to the goal if `reached`, else to the expanded state nearest it by the
    /// heuristic); empty if nothing could be expanded.
    pub path: Vec<LatticeStep>,
    /// Whether the path ends in the goal region.
    pub reached: bool,
    /// States expanded.
    pub expansions: usize,
    /// Edges tried (checked for validity or merged away).
    pub edges: usize,
    /// Every state reached (start first) with its parent's index: what the search explored.
    pub explored: Vec<([f64; 3], Option<usize>)>,
    /// Whether it stopped because `stop` said so.
    pub stopped: bool,
}

struct SNode {
    pose: [f64; 3],
    mode: usize,
    g: f64,
    parent: Option<(usize, Primitive)>,
}

/// Applies a motion in the frame of `pose` ([`Pose2::apply`]).
pub fn apply(pose: [f64; 3], motion: [f64; 3]) -> [f64; 3] {
    Pose2::of(pose).apply(motion).array()
}

/// The key states are merged by: the pose's lattice cell ([`Pose2::cell`]) and a class.
pub type CellKey = (i64, i64, i64, usize);

/// The lattice cell of `pose` with `settings`' cells, and `class`.
pub fn cell_key(pose: [f64; 3], class: usize, settings: &LatticeSettings) -> CellKey {
    let (x, y, h) = Pose2::of(pose).cell(settings.cell, settings.heading_cell_deg);
    (x, y, h, class)
}

/// A [`CellKey`] in 16 bytes, as a search keeps it: each part saturated to 32 bits, so two
/// cells share a key only more than 2^31 cells from the origin (2 x 10^8 u at the default
/// 0.1 u cell, far beyond any field planned in).
fn packed((x, y, h, class): CellKey) -> u128 {
    let part = |v: i64| u128::from(v.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32 as u32);
    let class = u128::from(u32::try_from(class).unwrap_or(u32::MAX));
    part(x) | part(y) << 32 | part(h) << 64 | class << 96
}

/// Searches `lattice` from `start` in `mode` to `goal`; `stop` is asked before every
/// expansion.
pub fn search(
    lattice: &dyn Lattice,
    start: [f64; 3],
    mode: usize,
    goal: &PoseGoal,
    settings: &LatticeSettings,
    stop: &dyn Fn() -> bool,
) -> LatticeResult {
    let (vmax, wmax, cmin) = lattice.limits();
    let h = |p: &[f64; 3]| {
        let (dp, dh) = goal.errors(p[0], p[1], p[2]);
        let turn = (dh - goal.heading_tolerance_deg).max(0.0) / wmax * cmin;
        let position = lattice.position_cost_to_go(*p).unwrap_or((dp - goal.position_tolerance).max(0.0) / vmax * cmin);
        turn.max(position)
    };
    let cell = |p: &[f64; 3], c: usize| packed(cell_key(*p, lattice.class(c), settings));
    let mut nodes = vec![SNode { pose: start, mode, g: 0.0, parent: None }];
    let mut out = LatticeResult { explored: vec![(start, None)], ..Default::default() };
    // Per lattice cell reached: the least cost to it so far, and whether it was expanded.
    let mut seen: FxHashMap<u128, (f64, bool)> = FxHashMap::default();
    seen.insert(cell(&start, mode), (0.0, false));
    // Ordered by f, then by insertion (deterministic ties); f >= 0, so its bits order it.
    let mut open = BinaryHeap::new();
    open.push(Reverse(((settings.weight * h(&start)).to_bits(), 0usize)));
    let (mut nearest, mut nearest_h) = (0usize, h(&start));
    let mut goal_node = goal.contains(start[0], start[1], start[2]).then_some(0);
    let mut edges = Vec::new();
    while goal_node.is_none() {
        let Some(Reverse((_, i))) = open.pop() else { break };
        if out.expansions >= settings.max_expansions {
            break;
        }
        if stop() {
            out.stopped = true;
            break;
        }
        let (pose, ctx, g) = (nodes[i].pose, nodes[i].mode, nodes[i].g);
        let expanded = &mut seen.entry(cell(&pose, ctx)).or_insert((g, false)).1;
        if std::mem::replace(expanded, true) {
            continue;
        }
        out.expansions += 1;
        edges.clear();
        lattice.edges(ctx, &mut edges);
        let from = Pose2::of(pose);
        let turned = from.sin_cos();
        for prim in &edges {
            out.edges += 1;
            let to = from.apply_turned(turned, prim.motion).array();
            let g2 = g + prim.cost;
            // Skipped where that cell was expanded or reached as cheaply already; else
            // entered at this cost once the step is valid.
            let entry = seen.entry(cell(&to, prim.next));
            if matches!(&entry, Entry::Occupied(e) if e.get().1 || e.get().0 <= g2) || !lattice.valid(pose, ctx, prim) {
                continue;
            }
            entry.and_modify(|v| v.0 = g2).or_insert((g2, false));
            let j = nodes.len();
            nodes.push(SNode { pose: to, mode: prim.next, g: g2, parent: Some((i, *prim)) });
            out.explored.push((to, Some(i)));
            let hj = h(&to);
            if hj < nearest_h {
                (nearest, nearest_h) = (j, hj);
            }
            if goal.contains(to[0], to[1], to[2]) {
                goal_node = Some(j);
                break;
            }
            open.push(Reverse(((g2 + settings.weight * hj).to_bits(), j)));
        }
    }
    out.reached = goal_node.is_some();
    let mut at = goal_node.unwrap_or(nearest);
    while let Some((p, prim)) = nodes[at].parent {
        out.path.push(LatticeStep { mode: nodes[p].mode, primitive: prim, from: nodes[p].pose, to: nodes[at].pose });
        at = p;
    }
    out.path.reverse();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn goal(x: f64, y: f64) -> PoseGoal {
        PoseGoal { position: [x, y], heading_deg: 0.0, position_tolerance: 0.5, heading_tolerance_deg: 180.0 }
    }

    fn prims() -> Vec<Vec<Primitive>> {
        // One mode: forward 1, turn left or right 90 degrees on the spot.
        vec![vec![
            Primitive { input: 0, next: 0, motion: [1.0, 0.0, 0.0], cost: 1.0 },
            Primitive { input: 1, next: 0, motion: [0.0, 0.0, 90.0], cost: 1.0 },
            Primitive { input: 2, next: 0, motion: [0.0, 0.0, -90.0], cost: 1.0 },
        ]]
    }

    const S: LatticeSettings =
        LatticeSettings { weight: 1.0, cell: 0.25, heading_cell_deg: 10.0, max_expansions: 100_000 };

    #[test]
    fn a_star_finds_the_shortest_path_in_open_space() {
        let p = prims();
        let r = search(
            &Fixed { primitives: &p, valid: |_, _, _: &Primitive| true },
            [0.0, 0.0, 0.0],
            0,
            &goal(0.0, 3.0),
            &S,
            &|| false,
        );
        assert!(r.reached);
        // Turn left, then three steps forward.
        assert_eq!(r.path.iter().map(|s| s.primitive.input).collect::<Vec<_>>(), vec![1, 0, 0, 0]);
        let end = r.path.last().unwrap().to;
        assert!((end[0]).abs() < 1e-9 && (end[1] - 3.0).abs() < 1e-9);
    }

    #[test]
    fn walls_from_the_validity_closure_are_walked_round() {
        // A wall on x = 1.5 for |y| < 1.6: going straight for x = 3 is blocked.
        let valid = |from: [f64; 3], _: usize, p: &Primitive| {
            let to = apply(from, p.motion);
            let crosses = (from[0] - 1.5).signum() != (to[0] - 1.5).signum();
            !(crosses && from[1].abs() < 1.6 && to[1].abs() < 1.6)
        };
        let p = prims();
        let r = search(&Fixed { primitives: &p, valid }, [0.0, 0.0, 0.0], 0, &goal(3.0, 0.0), &S, &|| false);
        assert!(r.reached);
        assert!(r.path.iter().any(|s| s.to[1].abs() >= 1.6), "the path goes round the wall");
        assert!(r.path.len() > 3);
    }

    #[test]
    fn an_unreachable_goal_returns_the_nearest_state_and_stop_is_obeyed() {
        let p = prims();
        let valid = |from: [f64; 3], _: usize, p: &Primitive| apply(from, p.motion)[0] <= 2.0;
        let r = search(&Fixed { primitives: &p, valid }, [0.0, 0.0, 0.0], 0, &goal(5.0, 0.0), &S, &|| false);
        assert!(!r.reached);
        let end = r.path.last().unwrap().to;
        assert!((end[0] - 2.0).abs() < 1e-9, "{end:?}");
        let open = Fixed { primitives: &p, valid: |_, _, _: &Primitive| true };
        let r = search(&open, [0.0, 0.0, 0.0], 0, &goal(5.0, 0.0), &S, &|| true);
        assert!(r.stopped && r.path.is_empty() && r.expansions == 0);
    }
}
