//! The model planner: weighted A* on the lattice of the motion model's steps
//! ([`mtran_rrt::lattice`]), collision-checked against the scenario's obstacles with each
//! step's swept footprint and highest point, then executed in physics step by step. Where the
//! physics leaves the plan by more than the replan tolerances, or a step turns out invalid,
//! the search is repeated from the physics state (a repair), and the model learns every step
//! it sees. Every step of the returned path was simulated, so the replay re-simulates it bit
//! for bit.

use super::{BLOCK_RADIUS, MotionModel, Prediction, START_CONTEXT};
use crate::system::{Node, System};
use mtran_rrt::lattice::{LatticeSettings, Primitive, apply, search};
use mtran_rrt::{PlannerData, PlannerSettings, PlannerStatus, PoseGoal, Progress, Solution, Stop, Vertex};
use mtran_sim::{Invalid, Obstacle, SimError};
use serde::Serialize;
use std::collections::{HashMap, HashSet};
use std::time::{Duration, Instant};

/// Height kept between a step's highest measured point and an overhead obstacle's underside,
/// u (1.2 mm: the measured highest points already hold every sample's swing).
pub const HEIGHT_MARGIN: f64 = 0.02;

/// Lattice cell across the plane, u.
pub const CELL: f64 = 0.25;

/// Lattice cell of heading, degrees.
pub const HEADING_CELL_DEG: f64 = 10.0;

/// The search aims at this share of the goal's tolerances, so that the physics, which
/// drifts from the model, still ends inside them.
pub const GOAL_SHRINK: f64 = 0.6;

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

/// The model planner of one scenario: the model (it learns as it plans), its primitives and
/// the obstacles they are checked against.
pub struct ModelPlanner<'a> {
    system: &'a System,
    model: MotionModel,
    settings: PlannerSettings,
    /// Per context, the primitives searched.
    primitives: Vec<Vec<Primitive>>,
    /// Per entry `(context, input)`, the current prediction.
    preds: Vec<Option<Prediction>>,
    /// Per input, the context it leads to.
    next: Vec<usize>,
    /// Steps seen to collide: (lattice cell of the pose, context, input).
    banned: HashSet<(i64, i64, i64, usize, usize)>,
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

impl<'a> ModelPlanner<'a> {
    /// A planner for `system` on `model` with `settings` (checked).
    pub fn new(system: &'a System, model: MotionModel, settings: PlannerSettings) -> Self {
        let next = model
            .contexts_after(&system.inputs)
            .expect("the model has a context for every stance of the set (same key)");
        let preds: Vec<Option<Prediction>> = model.entries.iter().map(|e| e.prediction()).collect();
        let mut p = ModelPlanner { system, model, settings, primitives: Vec::new(), preds, next, banned: HashSet::new() };
        p.primitives = p.select_primitives();
        p
    }

    /// The primitives of each context: the inputs valid in every sample, less those that
    /// barely move without changing stance; of inputs whose mean motions fall in the same
    /// small cell (and, with overhead obstacles about, the same 5 cm band of height) the one
    /// with the smallest spread.
    fn select_primitives(&self) -> Vec<Vec<Primitive>> {
        let n = self.model.inputs;
        let overhead = self.system.scenario.obstacles.iter().any(|o| o.is_overhead());
        (0..self.model.contexts.len())
            .map(|c| {
                let mut best: HashMap<(i64, i64, i64, i64, usize), (f64, usize)> = HashMap::new();
                for i in 0..n {
                    let Some(p) = self.preds[c * n + i].filter(|p| p.valid_fraction >= 1.0) else { continue };
                    let [f, l, t] = p.motion;
                    if f.hypot(l) < 0.1 && t.abs() < 3.0 && self.next[i] == c {
                        continue;
                    }
                    let band = if overhead { (p.max_height / 0.05).floor() as i64 } else { 0 };
                    let key = ((f / 0.2).round() as i64, (l / 0.2).round() as i64, (t / 5.0).round() as i64, band, self.next[i]);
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
                        next: self.next[i],
                        motion: self.preds[c * n + i].expect("selected").motion,
                        cost: self.model.dt,
                    })
                    .collect()
            })
            .collect()
    }

    /// Whether the model's step `prim` from `from` in `context` keeps clear of the obstacles
    /// and inside the bounds: each snapshot's footprint, grown by the blocks' extent, the
    /// margin and the step's spread, against each obstacle's footprint, except overhead
    /// obstacles the step's highest point passes under.
    fn step_valid(&self, from: [f64; 3], context: usize, prim: &Primitive) -> bool {
        let e = context * self.model.inputs + prim.input;
        let Some(pred) = self.preds[e] else { return false };
        if self.banned.contains(&ban_key(from, context, prim.input)) {
            return false;
        }
        let to = apply(from, prim.motion);
        let b = &self.system.scenario.bounds;
        let m = self.settings.margin;
        if !(to[0] >= b.min[0] + m && to[0] <= b.max[0] - m && to[1] >= b.min[1] + m && to[1] <= b.max[1] - m) {
            return false;
        }
        let grow = BLOCK_RADIUS + self.settings.margin + pred.spread;
        let (s, c) = from[2].to_radians().sin_cos();
        let obstacles = &self.system.scenario.obstacles;
        for r in &self.model.entries[e].rects {
            let (u, v) = ((r[0] + r[1]) as f64 / 2.0, (r[2] + r[3]) as f64 / 2.0);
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

    /// Teaches the model a step seen in physics and refreshes what depends on it.
    fn learn(&mut self, context: usize, input: usize, r: &mtran_sim::Rollout) {
        self.model.learn(context, input, r);
        let e = context * self.model.inputs + input;
        self.preds[e] = self.model.entries[e].prediction();
        if let Some(p) = self.preds[e] {
            for prim in self.primitives[context].iter_mut().filter(|q| q.input == input) {
                prim.motion = p.motion;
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
        let mut stats = ModelStats { primitives: self.primitives.iter().map(Vec::len).sum(), ..Default::default() };
        let mut data = PlannerData { vertices: vec![Vertex { state: start, parent: None, input: None }] };
        let (mut at, mut context) = (0usize, START_CONTEXT);
        let mut plan: std::collections::VecDeque<mtran_rrt::LatticeStep> = Default::default();
        let (mut rollouts, mut propagation) = (0usize, Duration::ZERO);
        let mut reason = None;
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
            if plan.is_empty() {
                let stop_search = || stop().is_some();
                let this = &*self;
                let r = search(
                    &this.primitives,
                    here,
                    context,
                    &aim,
                    &lattice,
                    &mut |from, c, p| this.step_valid(from, c, p),
                    &stop_search,
                );
                stats.searches += 1;
                stats.expansions += r.expansions;
                stats.model_edges += r.edges;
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
            let input = &sys.inputs[step.input];
            let tr = Instant::now();
            let rolled = sys.sim.rollout_until(&node.state, input, self.settings.dt, &|| stop().is_some());
            propagation += tr.elapsed();
            rollouts += 1;
            let r = match rolled {
                Err(SimError::Cancelled) => continue,
                Err(_) => {
                    stats.discarded += 1;
                    self.banned.insert(ban_key(here, context, step.input));
                    plan.clear();
                    stats.repairs += 1;
                    continue;
                }
                Ok(r) => r,
            };
            match r.invalid {
                Some(Invalid::Collision) | Some(Invalid::OutOfBounds) => {
                    stats.discarded += 1;
                    self.banned.insert(ban_key(here, context, step.input));
                    plan.clear();
                    stats.repairs += 1;
                }
                Some(_) => {
                    stats.discarded += 1;
                    self.learn(context, step.input, &r);
                    plan.clear();
                    stats.repairs += 1;
                }
                None => {
                    self.learn(context, step.input, &r);
                    let pose = r.final_pose();
                    data.vertices.push(Vertex { state: Node { state: r.end, pose }, parent: Some(at), input: Some(step.input) });
                    at = data.vertices.len() - 1;
                    context = self.next[step.input];
                    let (dp, dh) = PoseGoal { position: [step.to[0], step.to[1]], heading_deg: step.to[2], ..goal }
                        .errors(pose.x, pose.y, pose.theta_deg);
                    if !plan.is_empty() && (dp > self.settings.replan_distance || dh > self.settings.replan_heading_deg) {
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

/// The key of a step seen to collide: the pose's lattice cell, the context and the input.
fn ban_key(pose: [f64; 3], context: usize, input: usize) -> (i64, i64, i64, usize, usize) {
    (
        (pose[0] / CELL).floor() as i64,
        (pose[1] / CELL).floor() as i64,
        ((pose[2] + 180.0) / HEADING_CELL_DEG).floor() as i64,
        context,
        input,
    )
}
