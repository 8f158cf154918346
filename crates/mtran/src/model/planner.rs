//! The model planner: weighted A* on the lattice of the motion model's steps
//! ([`mtran_rrt::lattice`]), collision-checked against the scenario's obstacles with each
//! step's swept footprint and highest point, then executed in physics step by step. Where the
//! physics leaves the plan by more than the replan tolerances, or a step turns out invalid,
//! the search is repeated from the physics state (a repair), and the model learns every step
//! it sees. Every step of the returned path was simulated, so the replay re-simulates it bit
//! for bit.

use super::{BLOCK_RADIUS, MotionModel, Prediction, START_CONTEXT};
use crate::system::{Node, System};
use mtran_rrt::lattice::{LatticeSettings, LatticeStep, Primitive, apply, search};
use mtran_rrt::{PlannerData, PlannerSettings, PlannerStatus, PoseGoal, Progress, Solution, Stop, Vertex};
use mtran_sim::{Invalid, Obstacle, SimError};
use serde::Serialize;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap, HashSet, VecDeque};
use std::time::{Duration, Instant};

/// Height kept between a step's highest measured point and an overhead obstacle's underside,
/// u (1.2 mm: the measured highest points already hold every sample's swing).
pub const HEIGHT_MARGIN: f64 = 0.02;

/// A prediction is trusted when its samples' end positions spread at most this (u) ...
pub const TRUSTED_SPREAD: f64 = 0.1;

/// ... plus this share of the step's length.
pub const TRUSTED_SHARE: f64 = 0.3;

/// Lattice cell across the plane, u.
pub const CELL: f64 = 0.25;

/// Lattice cell of heading, degrees.
pub const HEADING_CELL_DEG: f64 = 10.0;

/// The search aims at this share of the goal's tolerances, so that the physics, which
/// drifts from the model, still ends inside them.
pub const GOAL_SHRINK: f64 = 0.6;

/// What a step that switches input costs, in steps of `dt` (the step itself, plus this
/// much): holding a gait is what the model predicts well (its repeat entry), the first step
/// of another input much less so, so the search switches only where it pays.
pub const SWITCH_COST: f64 = 1.0;

/// Searches in a row that may end short of the goal (the robot then goes to the nearest
/// state found and searches again) before the planner gives up.
pub const MAX_UNREACHED: usize = 4;

/// What the model planner did besides its path.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ModelStats {
    /// Searches run (the first, then one per repair).
    pub searches: usize,
    /// Searches repeated from a physics state that left the plan (or after an invalid step).
    pub repairs: usize,
    /// Lattice states expanded, over all searches.
    pub expansions: usize,
    /// Model edges tried (primitives checked against the obstacles), over all searches.
    pub model_edges: usize,
    /// Executed steps that were invalid in physics and discarded.
    pub discarded: usize,
    /// Motion primitives per context searched (after merging near-equal steps), summed.
    pub primitives: usize,
}

/// What one search of the model planner explored: the lattice states it reached (the first
/// is the physics state it started from) with their parents, and the path it chose.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Explored {
    /// Every state reached, `[X, Y, Theta]`, with the index of the state it was reached from.
    pub states: Vec<([f64; 3], Option<usize>)>,
    /// The poses the model predicts along the chosen path, from the start state on.
    pub path: Vec<[f64; 3]>,
}

/// The model planner of one scenario: the model (it learns as it plans), its primitives and
/// the obstacles they are checked against.
///
/// Its lattice contexts are the settled start (0) and "after input `l`" (`1 + l`): from
/// there an input `i != l` is predicted by the model's entry for the stance of `l`, and `l`
/// itself (the gait held) by its repeat entry. States merge per stance.
pub struct ModelPlanner<'a> {
    system: &'a System,
    model: MotionModel,
    settings: PlannerSettings,
    /// Per model context (start, stances), the primitives of the entries searched.
    primitives: Vec<Vec<Primitive>>,
    /// Per entry `(model context, input)`, the current prediction.
    preds: Vec<Option<Prediction>>,
    /// Per input, the current prediction of its repeat entry.
    repeat_preds: Vec<Option<Prediction>>,
    /// Per input, the model context (stance) it leads to.
    next: Vec<usize>,
    /// Steps seen to collide: (lattice cell of the pose, lattice context, input).
    banned: HashSet<BanKey>,
    limits: (f64, f64, f64),
    grid: Option<CostGrid>,
    /// A search start whose edges are not checked against the obstacles: a physics state
    /// that the model's conservative footprints leave no way out of (physics checks the
    /// step instead).
    relaxed: Option<[f64; 3]>,
    /// What each search explored, in order.
    explored: Vec<Explored>,
}

/// Cell of the heuristic's grid, u.
pub const GRID_CELL: f64 = 0.25;

/// How close to a wall the heuristic's grid lets Module 1 pass, u (half a block: less than
/// any real clearance, so the estimate stays low).
const GRID_CLEARANCE: f64 = 0.5;

/// The heuristic of the model planner: the least time to the goal's position over a grid of
/// the bounds (Dijkstra from the goal, 8-connected), walls blocked, and under each overhead
/// obstacle only as fast as the fastest trusted step that fits under it.
struct CostGrid {
    min: [f64; 2],
    n: [usize; 2],
    cost: Vec<f64>,
}

impl CostGrid {
    fn build(system: &System, goal: &PoseGoal, vmax: f64, low_speed: &dyn Fn(f64) -> f64, dt: f64) -> Self {
        let b = &system.scenario.bounds;
        let n = [
            ((b.max[0] - b.min[0]) / GRID_CELL).ceil() as usize + 1,
            ((b.max[1] - b.min[1]) / GRID_CELL).ceil() as usize + 1,
        ];
        let centre = |ix: usize, iy: usize| [b.min[0] + ix as f64 * GRID_CELL, b.min[1] + iy as f64 * GRID_CELL];
        // Time per unit length through each cell (infinite: blocked).
        let mut pace = vec![dt / vmax; n[0] * n[1]];
        for iy in 0..n[1] {
            for ix in 0..n[0] {
                let [x, y] = centre(ix, iy);
                for o in &system.scenario.obstacles {
                    let d = o.footprint_distance(x, y);
                    if !o.is_overhead() && d < GRID_CLEARANCE {
                        pace[iy * n[0] + ix] = f64::INFINITY;
                    } else if o.is_overhead() && d <= BLOCK_RADIUS {
                        let v = low_speed(o.underside());
                        let p = if v > 0.0 { dt / v } else { f64::INFINITY };
                        pace[iy * n[0] + ix] = pace[iy * n[0] + ix].max(p);
                    }
                }
            }
        }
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
        while let Some(Reverse((c, k))) = open.pop() {
            let c = f64::from_bits(c);
            if c > cost[k] {
                continue;
            }
            let (ix, iy) = ((k % n[0]) as i64, (k / n[0]) as i64);
            for (dx, dy) in [(-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1)] {
                let (jx, jy) = (ix + dx, iy + dy);
                if jx < 0 || jy < 0 || jx >= n[0] as i64 || jy >= n[1] as i64 {
                    continue;
                }
                let j = jy as usize * n[0] + jx as usize;
                let len = if dx != 0 && dy != 0 { std::f64::consts::SQRT_2 } else { 1.0 } * GRID_CELL;
                let step = len * 0.5 * (pace[k] + pace[j]);
                if c + step < cost[j] {
                    cost[j] = c + step;
                    open.push(Reverse(((c + step).to_bits(), j)));
                }
            }
        }
        CostGrid { min: b.min, n, cost }
    }

    fn at(&self, x: f64, y: f64) -> f64 {
        let ix = ((x - self.min[0]) / GRID_CELL).round().clamp(0.0, (self.n[0] - 1) as f64) as usize;
        let iy = ((y - self.min[1]) / GRID_CELL).round().clamp(0.0, (self.n[1] - 1) as f64) as usize;
        self.cost[iy * self.n[0] + ix]
    }
}

/// An oriented rectangle on the ground: centre, half extents, angle (radians).
#[derive(Clone, Copy, Debug)]
struct Obb {
    c: [f64; 2],
    h: [f64; 2],
    a: f64,
}

impl Obb {
    fn of(o: &Obstacle) -> Self {
        Obb { c: [o.center[0], o.center[1]], h: [o.size[0] / 2.0, o.size[1] / 2.0], a: o.yaw_deg.to_radians() }
    }

    fn axes(&self) -> [[f64; 2]; 2] {
        let (s, c) = self.a.sin_cos();
        [[c, s], [-s, c]]
    }

    /// Separating-axis test.
    fn overlaps(&self, o: &Obb) -> bool {
        let (aa, ba) = (self.axes(), o.axes());
        let d = [o.c[0] - self.c[0], o.c[1] - self.c[1]];
        let dot = |u: [f64; 2], v: [f64; 2]| u[0] * v[0] + u[1] * v[1];
        aa.iter().chain(ba.iter()).all(|&ax| {
            let ra = self.h[0] * dot(aa[0], ax).abs() + self.h[1] * dot(aa[1], ax).abs();
            let rb = o.h[0] * dot(ba[0], ax).abs() + o.h[1] * dot(ba[1], ax).abs();
            dot(d, ax).abs() <= ra + rb
        })
    }
}

/// A cell of mean motions (forward, left, turn), a height band and the context led to: of
/// the primitives in one cell only the least spread is searched.
type MotionCell = (i64, i64, i64, i64, usize);

/// Whether a prediction moves the robot enough to be worth a step of its own.
fn moves(p: &Prediction) -> bool {
    p.motion[0].hypot(p.motion[1]) >= 0.1 || p.motion[2].abs() >= 3.0
}

/// Whether a prediction is trusted: valid in every sample, and spread little for how far
/// it goes (at most [`TRUSTED_SPREAD`] u plus [`TRUSTED_SHARE`] of its length).
fn trusted(p: &Prediction) -> bool {
    p.valid_fraction >= 1.0 && p.spread <= TRUSTED_SPREAD + TRUSTED_SHARE * p.motion[0].hypot(p.motion[1])
}

impl<'a> ModelPlanner<'a> {
    /// A planner for `system` on `model` with `settings` (checked).
    pub fn new(system: &'a System, model: MotionModel, settings: PlannerSettings) -> Self {
        let next = model
            .contexts_after(&system.inputs)
            .expect("the model has a context for every stance of the set (same key)");
        let preds: Vec<Option<Prediction>> = model.entries.iter().map(|e| e.prediction()).collect();
        let repeat_preds: Vec<Option<Prediction>> = model.repeats.iter().map(|e| e.prediction()).collect();
        let mut p = ModelPlanner {
            system,
            model,
            settings,
            primitives: Vec::new(),
            preds,
            repeat_preds,
            next,
            banned: HashSet::new(),
            limits: (1.0, 1.0, 1.0),
            grid: None,
            relaxed: None,
            explored: Vec::new(),
        };
        p.primitives = p.select_primitives();
        p.refresh_limits();
        p
    }

    /// The fastest trusted step (u) whose highest point passes under `underside`.
    fn low_speed(&self, underside: f64) -> f64 {
        self.preds
            .iter()
            .chain(self.repeat_preds.iter())
            .flatten()
            .filter(|p| trusted(p) && p.max_height + HEIGHT_MARGIN < underside)
            .map(|p| p.motion[0].hypot(p.motion[1]))
            .fold(0.0, f64::max)
    }

    /// The primitives of each model context: the trusted entries ([`trusted`]) that move
    /// the robot or change its stance; of those whose mean motions fall in the same small
    /// cell (and, with overhead obstacles about, the same 5 cm band of height) the one with
    /// the smallest spread.
    fn select_primitives(&self) -> Vec<Vec<Primitive>> {
        let n = self.model.inputs;
        let overhead = self.system.scenario.obstacles.iter().any(|o| o.is_overhead());
        (0..self.model.contexts.len())
            .map(|c| {
                let mut best: HashMap<MotionCell, (f64, usize)> = HashMap::new();
                for i in 0..n {
                    let Some(p) = self.preds[c * n + i].filter(trusted) else { continue };
                    if !moves(&p) && self.next[i] == c {
                        continue;
                    }
                    let [f, l, t] = p.motion;
                    let band = if overhead { (p.max_height / 0.05).floor() as i64 } else { 0 };
                    let key = (
                        (f / 0.2).round() as i64,
                        (l / 0.2).round() as i64,
                        (t / 5.0).round() as i64,
                        band,
                        self.next[i],
                    );
                    let e = best.entry(key).or_insert((p.spread, i));
                    if p.spread < e.0 {
                        *e = (p.spread, i);
                    }
                }
                let mut chosen: Vec<usize> = best.values().map(|&(_, i)| i).collect();
                chosen.sort_unstable();
                chosen
                    .into_iter()
                    .map(|i| Primitive {
                        input: i,
                        next: 1 + i,
                        motion: self.preds[c * n + i].expect("selected").motion,
                        cost: self.model.dt * (1.0 + SWITCH_COST),
                    })
                    .collect()
            })
            .collect()
    }

    fn refresh_limits(&mut self) {
        let repeats: Vec<Primitive> = (0..self.model.inputs).filter_map(|i| self.repeat_primitive(i)).collect();
        self.limits = mtran_rrt::lattice::limits_of(self.primitives.iter().flatten().chain(repeats.iter()));
    }

    /// The model context (start or a stance) of a lattice context.
    fn model_context(&self, context: usize) -> usize {
        if context == 0 { START_CONTEXT } else { self.next[context - 1] }
    }

    /// The edge holding input `l` again, if its repeat entry is trusted and moves.
    fn repeat_primitive(&self, l: usize) -> Option<Primitive> {
        let p = self.repeat_preds[l].filter(|p| trusted(p) && moves(p))?;
        Some(Primitive { input: l, next: 1 + l, motion: p.motion, cost: self.model.dt })
    }

    /// The prediction an edge is checked with: the repeat entry when it holds the previous
    /// input, else the entry of the previous input's stance.
    fn prediction_of(&self, context: usize, input: usize) -> (Option<Prediction>, &super::Entry) {
        if context == 1 + input {
            (self.repeat_preds[input], &self.model.repeats[input])
        } else {
            let e = self.model_context(context) * self.model.inputs + input;
            (self.preds[e], &self.model.entries[e])
        }
    }

    /// Whether the model's step `prim` from `from` in lattice context `context` keeps clear
    /// of the obstacles and inside the bounds: each snapshot's footprint after the first,
    /// grown by the blocks' extent, the margin and the step's spread, against each obstacle's footprint,
    /// except overhead obstacles the step's highest point passes under.
    fn step_valid(&self, from: [f64; 3], context: usize, prim: &Primitive) -> bool {
        let (Some(pred), entry) = self.prediction_of(context, prim.input) else { return false };
        if self.banned.contains(&ban_key(from, context, prim.input)) {
            return false;
        }
        let to = apply(from, prim.motion);
        let b = &self.system.scenario.bounds;
        let m = self.settings.margin;
        if !(to[0] >= b.min[0] + m && to[0] <= b.max[0] - m && to[1] >= b.min[1] + m && to[1] <= b.max[1] - m) {
            return false;
        }
        if self.relaxed == Some(from) {
            return true;
        }
        let (s, c) = from[2].to_radians().sin_cos();
        let turn = pred.turn_spread.to_radians().sin();
        let obstacles = &self.system.scenario.obstacles;
        // The first snapshot is the step's start, already checked (by physics for the robot's
        // own state, by the step that led there in the search).
        for r in entry.rects.iter().skip(1) {
            let (u, v) = ((r[0] + r[1]) as f64 / 2.0, (r[2] + r[3]) as f64 / 2.0);
            // The blocks' extent, the margin, the step's spread, and how far the heading's
            // spread swings the rectangle's far corner.
            let reach = (r[0].abs().max(r[1].abs()) as f64).hypot(r[2].abs().max(r[3].abs()) as f64);
            let grow = BLOCK_RADIUS + self.settings.margin + pred.spread + reach * turn;
            let obb = Obb {
                c: [from[0] + c * u - s * v, from[1] + s * u + c * v],
                h: [(r[1] - r[0]) as f64 / 2.0 + grow, (r[3] - r[2]) as f64 / 2.0 + grow],
                a: from[2].to_radians(),
            };
            for o in obstacles {
                if o.is_overhead() && pred.max_height + HEIGHT_MARGIN < o.underside() {
                    continue;
                }
                if obb.overlaps(&Obb::of(o)) {
                    return false;
                }
            }
        }
        true
    }

    /// Drops a step that was invalid in physics: the rest of the plan goes (the next search is
    /// a repair), and a step that collided is not taken from that lattice cell again.
    fn discard(&mut self, stats: &mut ModelStats, plan: &mut VecDeque<LatticeStep>, ban: Option<BanKey>) {
        stats.discarded += 1;
        stats.repairs += 1;
        plan.clear();
        if let Some(b) = ban {
            self.banned.insert(b);
        }
    }

    /// What the searches of [`ModelPlanner::plan`] explored, one entry per search, taken
    /// out of the planner.
    pub fn take_explored(&mut self) -> Vec<Explored> {
        std::mem::take(&mut self.explored)
    }

    /// Teaches the model a step seen in physics and refreshes what depends on it.
    fn learn(&mut self, context: usize, input: usize, r: &mtran_sim::Rollout) {
        let repeat = context == 1 + input;
        let mc = self.model_context(context);
        self.model.learn(mc, input, repeat, r);
        if repeat {
            self.repeat_preds[input] = self.model.repeats[input].prediction();
        } else {
            let e = mc * self.model.inputs + input;
            self.preds[e] = self.model.entries[e].prediction();
            if let Some(p) = self.preds[e] {
                for prim in self.primitives[mc].iter_mut().filter(|q| q.input == input) {
                    prim.motion = p.motion;
                }
            }
        }
    }

    /// Plans from `start` and executes in physics until the goal region is reached or a
    /// limit stops it: `stop()` (deadline or cancel, asked every physics step and every
    /// expansion), `max_iterations` physics steps. `progress` is called after every step.
    pub fn plan(
        &mut self,
        start: Node,
        stop: &dyn Fn() -> Option<Stop>,
        progress: &mut (dyn FnMut(&Progress) + Send),
    ) -> (Solution, PlannerData<Node>, ModelStats) {
        let t0 = Instant::now();
        let sys = self.system;
        let goal = sys.goal;
        let aim = PoseGoal {
            position_tolerance: goal.position_tolerance * GOAL_SHRINK,
            heading_tolerance_deg: goal.heading_tolerance_deg * GOAL_SHRINK,
            ..goal
        };
        let lattice = LatticeSettings {
            weight: self.settings.weight,
            cell: CELL,
            heading_cell_deg: HEADING_CELL_DEG,
            max_expansions: self.settings.max_expansions,
        };
        let (vmax, _, _) = self.limits;
        self.grid = Some(CostGrid::build(sys, &aim, vmax, &|u| self.low_speed(u), self.model.dt));
        let mut stats = ModelStats { primitives: self.primitives.iter().map(Vec::len).sum(), ..Default::default() };
        let mut data = PlannerData { vertices: vec![Vertex { state: start, parent: None, input: None }] };
        let (mut at, mut context) = (0usize, START_CONTEXT);
        let mut plan: VecDeque<LatticeStep> = Default::default();
        let (mut rollouts, mut propagation) = (0usize, Duration::ZERO);
        let reason;
        let mut unreached = 0;
        let pose_of = |n: &Node| [n.pose.x, n.pose.y, n.pose.theta_deg];
        loop {
            let here = pose_of(&data.vertices[at].state);
            if goal.contains(here[0], here[1], here[2]) {
                reason = Some(Stop::Solved);
                break;
            }
            if let Some(s) = stop() {
                reason = Some(s);
                break;
            }
            if rollouts >= self.settings.max_iterations {
                reason = Some(Stop::Iterations);
                break;
            }
            if rollouts >= self.settings.max_rollouts {
                reason = Some(Stop::Rollouts);
                break;
            }
            if plan.is_empty() {
                let stop_search = || stop().is_some();
                self.refresh_limits();
                let mut r = search(&*self, here, context, &aim, &lattice, &stop_search);
                if r.path.is_empty() && !r.stopped {
                    // Pressed against an obstacle by the model's footprints: let the first step
                    // go unchecked; physics decides whether it holds.
                    self.relaxed = Some(here);
                    let again = search(&*self, here, context, &aim, &lattice, &stop_search);
                    self.relaxed = None;
                    stats.expansions += r.expansions;
                    stats.model_edges += r.edges;
                    r = again;
                }
                stats.searches += 1;
                stats.expansions += r.expansions;
                stats.model_edges += r.edges;
                let mut path = vec![here];
                path.extend(r.path.iter().map(|s| s.to));
                self.explored.push(Explored { states: std::mem::take(&mut r.explored), path });
                if r.stopped {
                    continue;
                }
                unreached = if r.reached { 0 } else { unreached + 1 };
                if r.path.is_empty() || unreached > MAX_UNREACHED {
                    // Nowhere to go from here that the model trusts.
                    reason = Some(Stop::Exhausted);
                    break;
                }
                plan.extend(r.path);
            }
            let step = plan.pop_front().expect("a plan");
            let node = &data.vertices[at].state;
            let input = &sys.inputs[step.primitive.input];
            let tr = Instant::now();
            let rolled = sys.sim.rollout_until(&node.state, input, self.settings.dt, &|| stop().is_some());
            propagation += tr.elapsed();
            rollouts += 1;
            let ban = ban_key(here, context, step.primitive.input);
            let r = match rolled {
                Err(SimError::Cancelled) => continue,
                Err(_) => {
                    self.discard(&mut stats, &mut plan, Some(ban));
                    continue;
                }
                Ok(r) => r,
            };
            match r.invalid {
                Some(Invalid::Collision | Invalid::OutOfBounds) => self.discard(&mut stats, &mut plan, Some(ban)),
                Some(_) => {
                    // Tipped or blew up: a property of the input from here, which the model learns.
                    self.learn(context, step.primitive.input, &r);
                    self.discard(&mut stats, &mut plan, None);
                }
                None => {
                    self.learn(context, step.primitive.input, &r);
                    let pose = r.final_pose();
                    data.vertices.push(Vertex {
                        state: Node { state: r.end, pose },
                        parent: Some(at),
                        input: Some(step.primitive.input),
                    });
                    at = data.vertices.len() - 1;
                    context = 1 + step.primitive.input;
                    let (dp, dh) = PoseGoal { position: [step.to[0], step.to[1]], heading_deg: step.to[2], ..goal }
                        .errors(pose.x, pose.y, pose.theta_deg);
                    if !plan.is_empty() && (dp > self.settings.replan_distance || dh > self.settings.replan_heading_deg)
                    {
                        plan.clear();
                        stats.repairs += 1;
                    }
                }
            }
            let p = pose_of(&data.vertices[at].state);
            let (dp, _) = goal.errors(p[0], p[1], p[2]);
            progress(&Progress {
                iterations: rollouts,
                nodes: data.vertices.len(),
                rollouts,
                best_distance: dp,
                elapsed: t0.elapsed(),
            });
        }
        let path = data.path_to(at);
        let end = pose_of(&data.vertices[at].state);
        let status = if reason == Some(Stop::Solved) {
            PlannerStatus::Exact
        } else if at == 0 {
            PlannerStatus::Timeout
        } else {
            PlannerStatus::Approximate { distance: goal.errors(end[0], end[1], end[2]).0 }
        };
        let solution = Solution {
            status,
            stop: reason,
            path,
            iterations: rollouts,
            rollouts,
            trapped: stats.discarded,
            elapsed: t0.elapsed(),
            propagation_time: propagation,
        };
        (solution, data, stats)
    }
}

impl mtran_rrt::Lattice for ModelPlanner<'_> {
    fn edges(&self, context: usize, out: &mut Vec<Primitive>) {
        let l = context.checked_sub(1);
        let mc = self.model_context(context);
        out.extend(self.primitives[mc].iter().filter(|p| Some(p.input) != l));
        if let Some(r) = l.and_then(|l| self.repeat_primitive(l)) {
            out.push(r);
        }
    }

    fn valid(&self, from: [f64; 3], context: usize, p: &Primitive) -> bool {
        self.step_valid(from, context, p)
    }

    fn class(&self, context: usize) -> usize {
        self.model_context(context)
    }

    fn limits(&self) -> (f64, f64, f64) {
        self.limits
    }

    fn position_cost_to_go(&self, pose: [f64; 3]) -> Option<f64> {
        self.grid.as_ref().map(|g| g.at(pose[0], pose[1]))
    }
}

/// A lattice cell (x, y, heading), a lattice context and an input.
type BanKey = (i64, i64, i64, usize, usize);

/// The key of a step seen to collide: the pose's lattice cell, the context and the input.
fn ban_key(pose: [f64; 3], context: usize, input: usize) -> BanKey {
    (
        (pose[0] / CELL).floor() as i64,
        (pose[1] / CELL).floor() as i64,
        ((pose[2] + 180.0) / HEADING_CELL_DEG).floor() as i64,
        context,
        input,
    )
}
