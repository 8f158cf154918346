//! The model planner: weighted A* on the lattice of the motion model's steps
//! ([`mtran_rrt::lattice`]), collision-checked against the scenario's obstacles with each
//! step's swept footprint and highest point, then executed in physics step by step. Where the
//! physics leaves the plan by more than the replan tolerances, or a step turns out invalid,
//! the search is repeated from the physics state (a repair), and the model learns every step
//! it sees. Every step of the returned path was simulated, so the replay re-simulates it bit
//! for bit.

use super::heuristic::{CostGrid, GRID_CLEARANCE};
use super::{BLOCK_RADIUS, MotionModel, Prediction, START_CONTEXT};
use crate::system::{Node, System};
use mtran_rrt::lattice::{LatticeSettings, LatticeStep, Primitive, apply, search};
use mtran_rrt::{PlannerData, PlannerSettings, PlannerStatus, PoseGoal, Progress, Solution, Stop, Vertex};
use mtran_sim::{Invalid, Obstacle, SimError};
use serde::Serialize;
use std::collections::{HashMap, HashSet, VecDeque};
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
/// state found and searches again) before the planner heads for a waypoint instead, and,
/// where no waypoint can be reached either, gives up.
pub const MAX_UNREACHED: usize = 4;

/// Steps in a row that may be discarded in physics while searches run out short of the
/// goal without counting toward [`MAX_UNREACHED`]: in a tight place (a corridor, a wall's
/// end) where the model sees no way out, each discarded step is banned from that place, so
/// the next search tries another first step; after this many the planner gives up there.
pub const MAX_ESCAPES: usize = 16;

/// When more than [`MAX_UNREACHED`] searches in a row have run out short of the goal, the
/// planner aims at a waypoint this far (u) ahead along the shortest way to the goal on the
/// heuristic's grid, with any heading, goes there, and searches for the goal again from
/// there (and from then on heads for a waypoint after every search that runs out).
pub const WAYPOINT_AHEAD: f64 = 5.0;

/// How close (u) the robot must come to a waypoint.
pub const WAYPOINT_TOLERANCE: f64 = 1.0;

/// How far from walls (u) the way to the waypoints keeps, where the field leaves room (about
/// the robot's half length, so that a waypoint is a place the robot fits).
pub const ROUTE_CLEARANCE: f64 = 2.0;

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
    /// Waypoints headed for after searches ran out short of the goal ([`WAYPOINT_AHEAD`]).
    pub waypoints: usize,
}

/// What one search of the model planner explored: the lattice states it reached (the first
/// is the physics state it started from) with their parents, and the path it chose.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Explored {
    /// Every state reached, `[X, Y, Theta]`, with the index of the state it was reached from.
    pub states: Vec<([f64; 3], Option<usize>)>,
    /// The poses the model predicts along the chosen path, from the start state on.
    pub path: Vec<[f64; 3]>,
    /// The waypoint the search aimed at ([`WAYPOINT_AHEAD`]), or `None` for the goal.
    pub waypoint: Option<[f64; 2]>,
    /// Whether the search reached what it aimed at.
    pub reached: bool,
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
    /// The heuristic's grid toward the goal.
    grid: Option<CostGrid>,
    /// The heuristic's grid toward the current waypoint, and whether a search is heading
    /// for it.
    waypoint_grid: Option<CostGrid>,
    toward_waypoint: bool,
    /// The grid the waypoints are picked on: toward the goal, keeping [`ROUTE_CLEARANCE`]
    /// from walls (built when first needed).
    route: Option<CostGrid>,
    /// A search start whose edges are not checked against the obstacles: a physics state
    /// that the model's conservative footprints leave no way out of (physics checks the
    /// step instead).
    relaxed: Option<[f64; 3]>,
    /// What each search explored, in order.
    explored: Vec<Explored>,
}

/// Where the model planner's walk through the scenario is: the tree of executed steps, the
/// step it stands at, the plan ahead, and what decides when to give up or head for a
/// waypoint.
struct Walk {
    data: PlannerData<Node>,
    /// The vertex the robot stands at, and its lattice context.
    at: usize,
    context: usize,
    /// The steps still to execute.
    plan: VecDeque<LatticeStep>,
    /// Propagations made (discarded ones included), and the time they took.
    rollouts: usize,
    propagation: Duration,
    /// Searches in a row that ran out short of the goal (see [`MAX_UNREACHED`]).
    unreached: usize,
    /// Steps discarded in physics in a row (see [`MAX_ESCAPES`]).
    escaping: usize,
    /// The waypoint the robot is heading for, and whether it has had to head for one (from
    /// then on, every search that runs out short of the goal is followed by one).
    waypoint: Option<PoseGoal>,
    astray: bool,
    stats: ModelStats,
}

impl Walk {
    /// The pose the robot stands at.
    fn here(&self) -> [f64; 3] {
        let p = self.data.vertices[self.at].state.pose;
        [p.x, p.y, p.theta_deg]
    }
}

/// What [`ModelPlanner::replan`] came to.
enum Replan {
    /// The plan holds the path of the search.
    Planned,
    /// `stop()` ended the search.
    Stopped,
    /// No search leads anywhere the model trusts.
    Exhausted,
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
            waypoint_grid: None,
            toward_waypoint: false,
            route: None,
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

    /// Moves the rest of `plan` to start from `pose` (the physics pose the robot drifted to),
    /// each step the same motion from its new start; `false`, and `plan` untouched, where a
    /// moved step would no longer keep clear of the obstacles.
    fn reanchor(&self, plan: &mut VecDeque<LatticeStep>, pose: [f64; 3]) -> bool {
        let mut from = pose;
        let mut moved = Vec::with_capacity(plan.len());
        for s in plan.iter() {
            if !self.step_valid(from, s.context, &s.primitive) {
                return false;
            }
            let to = apply(from, s.primitive.motion);
            moved.push(LatticeStep { from, to, ..*s });
            from = to;
        }
        plan.clear();
        plan.extend(moved);
        true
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

    /// One search from `here` for `target` (the goal, or a waypoint with its own grid);
    /// where the model's footprints leave no way out of `here`, the search is repeated with
    /// the first step unchecked (physics decides whether it holds). Counts go to `stats`, what
    /// was explored to [`ModelPlanner::take_explored`].
    #[allow(clippy::too_many_arguments)]
    fn search_to(
        &mut self,
        here: [f64; 3],
        context: usize,
        target: &PoseGoal,
        toward_waypoint: bool,
        lattice: &LatticeSettings,
        stop: &dyn Fn() -> bool,
        stats: &mut ModelStats,
    ) -> mtran_rrt::lattice::LatticeResult {
        self.toward_waypoint = toward_waypoint;
        let mut r = search(&*self, here, context, target, lattice, stop);
        if r.path.is_empty() && !r.stopped {
            self.relaxed = Some(here);
            let again = search(&*self, here, context, target, lattice, stop);
            self.relaxed = None;
            stats.expansions += r.expansions;
            stats.model_edges += r.edges;
            r = again;
        }
        self.toward_waypoint = false;
        stats.searches += 1;
        stats.expansions += r.expansions;
        stats.model_edges += r.edges;
        let mut path = vec![here];
        path.extend(r.path.iter().map(|s| s.to));
        self.explored.push(Explored {
            states: std::mem::take(&mut r.explored),
            path,
            waypoint: toward_waypoint.then_some(target.position),
            reached: r.reached,
        });
        r
    }

    /// The heuristic's grid of this scenario toward `goal`, keeping `clearance` from walls, at
    /// the fastest step's pace (under overhead obstacles the fastest that fits).
    fn grid_to(&self, goal: &PoseGoal, clearance: f64) -> CostGrid {
        let s = &self.system.scenario;
        CostGrid::build(&s.bounds, &s.obstacles, goal, self.limits.0, &|u| self.low_speed(u), self.model.dt, clearance)
    }

    /// The waypoint `ahead` u along the shortest way from `here` to `aim` (on the
    /// grid that keeps [`ROUTE_CLEARANCE`] from walls where `here` has a way on it, else on
    /// the heuristic's own), with any heading, its grid made ready; `None` where there is no
    /// way or the waypoint would be where the robot already is.
    fn waypoint(&mut self, here: [f64; 3], aim: &PoseGoal, ahead: f64) -> Option<PoseGoal> {
        if self.route.is_none() {
            self.route = Some(self.grid_to(aim, ROUTE_CLEARANCE));
        }
        let w = self.route.as_ref().and_then(|g| g.ahead(here[0], here[1], ahead));
        let w = w.or_else(|| self.grid.as_ref().and_then(|g| g.ahead(here[0], here[1], ahead)))?;
        if (w[0] - here[0]).hypot(w[1] - here[1]) <= WAYPOINT_TOLERANCE {
            return None;
        }
        let target = PoseGoal {
            position: w,
            heading_deg: 0.0,
            position_tolerance: WAYPOINT_TOLERANCE,
            heading_tolerance_deg: 180.0,
        };
        self.waypoint_grid = Some(self.grid_to(&target, GRID_CLEARANCE));
        Some(target)
    }

    /// Plans from `start` and executes in physics until the goal region is reached or a
    /// limit stops it: `stop()` (deadline or cancel, asked every physics step and every
    /// expansion), `max_iterations` physics steps, `max_rollouts`, `max_nodes` vertices.
    /// `progress` is called after every step.
    pub fn plan(
        &mut self,
        start: Node,
        stop: &dyn Fn() -> Option<Stop>,
        progress: &mut (dyn FnMut(&Progress) + Send),
    ) -> (Solution, PlannerData<Node>, ModelStats) {
        self.plan_streaming(start, stop, progress, &mut |_| {})
    }

    /// [`ModelPlanner::plan`] that hands each step to `on_step` (its input) as soon as it
    /// joins the path. Steps never leave the path, so what `on_step` saw, in order, is the
    /// returned path's inputs: a caller can replay them while planning goes on.
    ///
    /// Each turn of the loop checks the goal and the limits, searches when the plan has run
    /// out, then executes the plan's next step in physics.
    pub fn plan_streaming(
        &mut self,
        start: Node,
        stop: &dyn Fn() -> Option<Stop>,
        progress: &mut (dyn FnMut(&Progress) + Send),
        on_step: &mut dyn FnMut(usize),
    ) -> (Solution, PlannerData<Node>, ModelStats) {
        let t0 = Instant::now();
        let goal = self.system.goal;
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
        self.grid = Some(self.grid_to(&aim, GRID_CLEARANCE));
        self.route = None;
        let mut w = Walk {
            data: PlannerData { vertices: vec![Vertex { state: start, parent: None, input: None }] },
            at: 0,
            context: START_CONTEXT,
            plan: VecDeque::new(),
            rollouts: 0,
            propagation: Duration::ZERO,
            unreached: 0,
            escaping: 0,
            waypoint: None,
            astray: false,
            stats: ModelStats { primitives: self.primitives.iter().map(Vec::len).sum(), ..Default::default() },
        };
        let reason = loop {
            let here = w.here();
            if let Some(reason) = self.limit_reached(&w, here, stop) {
                break reason;
            }
            if w.plan.is_empty() {
                match self.replan(&mut w, here, &aim, &lattice, stop) {
                    Replan::Planned => {}
                    Replan::Stopped => continue,
                    // Nowhere to go from here that the model trusts.
                    Replan::Exhausted => break Stop::Exhausted,
                }
            }
            if !self.execute(&mut w, here, stop, on_step) {
                continue;
            }
            let p = w.here();
            progress(&Progress {
                iterations: w.rollouts,
                nodes: w.data.vertices.len(),
                rollouts: w.rollouts,
                best_distance: goal.errors(p[0], p[1], p[2]).0,
                elapsed: t0.elapsed(),
            });
        };
        let path = w.data.path_to(w.at);
        let end = w.here();
        let status = if reason == Stop::Solved {
            PlannerStatus::Exact
        } else if w.at == 0 {
            PlannerStatus::Timeout
        } else {
            PlannerStatus::Approximate { distance: goal.errors(end[0], end[1], end[2]).0 }
        };
        let solution = Solution {
            status,
            stop: Some(reason),
            path,
            iterations: w.rollouts,
            rollouts: w.rollouts,
            trapped: w.stats.discarded,
            elapsed: t0.elapsed(),
            propagation_time: w.propagation,
        };
        (solution, w.data, w.stats)
    }

    /// Why the walk ends at `here`, if it does: the goal reached, `stop()` (deadline or
    /// cancel), or a limit on propagations, rollouts or nodes.
    fn limit_reached(&self, w: &Walk, here: [f64; 3], stop: &dyn Fn() -> Option<Stop>) -> Option<Stop> {
        if self.system.goal.contains(here[0], here[1], here[2]) {
            return Some(Stop::Solved);
        }
        if let Some(s) = stop() {
            return Some(s);
        }
        if w.rollouts >= self.settings.max_iterations {
            return Some(Stop::Iterations);
        }
        if w.rollouts >= self.settings.max_rollouts {
            return Some(Stop::Rollouts);
        }
        (w.data.vertices.len() >= self.settings.max_nodes).then_some(Stop::Nodes)
    }

    /// Searches from `here` for the goal (or the waypoint the walk is heading for) and puts
    /// the path found into `w.plan`. After more than [`MAX_UNREACHED`] searches in a row have
    /// run out short of the goal, the walk heads for a waypoint along the grid's shortest way
    /// instead ([`WAYPOINT_AHEAD`], or half as far where that cannot be reached).
    fn replan(
        &mut self,
        w: &mut Walk,
        here: [f64; 3],
        aim: &PoseGoal,
        lattice: &LatticeSettings,
        stop: &dyn Fn() -> Option<Stop>,
    ) -> Replan {
        let stop_search = || stop().is_some();
        self.refresh_limits();
        if w.waypoint.is_some_and(|p: PoseGoal| p.contains(here[0], here[1], here[2])) {
            w.waypoint = None;
        }
        let toward = w.waypoint.is_some();
        let mut r =
            self.search_to(here, w.context, &w.waypoint.unwrap_or(*aim), toward, lattice, &stop_search, &mut w.stats);
        if r.stopped {
            return Replan::Stopped;
        }
        w.unreached = if r.reached {
            0
        } else if (1..=MAX_ESCAPES).contains(&w.escaping) {
            // The last step was discarded and banned: the search has one way fewer.
            w.unreached
        } else {
            w.unreached + 1
        };
        if !r.reached && toward {
            w.waypoint = None;
        }
        if !r.reached && !toward && (w.astray || w.unreached > MAX_UNREACHED) {
            // Going to the nearest state found has not led to the goal: head for a waypoint
            // along the grid's shortest way instead (any heading), and search for the goal
            // again from there.
            for ahead in [WAYPOINT_AHEAD, WAYPOINT_AHEAD / 2.0] {
                let Some(target) = self.waypoint(here, aim, ahead) else { break };
                let rw = self.search_to(here, w.context, &target, true, lattice, &stop_search, &mut w.stats);
                if rw.stopped {
                    return Replan::Stopped;
                }
                if rw.reached {
                    (w.waypoint, r, w.unreached, w.astray) = (Some(target), rw, 0, true);
                    w.stats.waypoints += 1;
                    break;
                }
            }
        }
        if r.path.is_empty() || w.unreached > MAX_UNREACHED {
            return Replan::Exhausted;
        }
        w.plan.extend(r.path);
        Replan::Planned
    }

    /// Executes the plan's next step from `here` in physics: an invalid step is discarded
    /// (a collision bans it from that lattice cell), a valid one joins the path, teaches the
    /// model, and where it drifted past the replan tolerances either moves the rest of the
    /// plan to the physics pose ([`ModelPlanner::reanchor`]) or clears it (a repair).
    /// `false` where the rollout did not finish (stopped, or failed): nothing to report.
    fn execute(
        &mut self,
        w: &mut Walk,
        here: [f64; 3],
        stop: &dyn Fn() -> Option<Stop>,
        on_step: &mut dyn FnMut(usize),
    ) -> bool {
        let sys = self.system;
        let step = w.plan.pop_front().expect("a plan");
        let input = &sys.inputs[step.primitive.input];
        // What the model expects of the step: its samples' spread, before it learns this one.
        let expected = self.prediction_of(w.context, step.primitive.input).0;
        let (spread, turn_spread) = expected.map_or((0.0, 0.0), |p| (p.spread, p.turn_spread));
        let tr = Instant::now();
        let rolled =
            sys.sim.rollout_until(&w.data.vertices[w.at].state.state, input, self.settings.dt, &|| stop().is_some());
        w.propagation += tr.elapsed();
        w.rollouts += 1;
        let ban = ban_key(here, w.context, step.primitive.input);
        let joined = w.data.vertices.len();
        match rolled {
            Err(SimError::Cancelled) => return false,
            Err(_) => {
                self.discard(&mut w.stats, &mut w.plan, Some(ban));
                w.escaping += 1;
                return false;
            }
            Ok(r) => match r.invalid {
                Some(Invalid::Collision | Invalid::OutOfBounds) => self.discard(&mut w.stats, &mut w.plan, Some(ban)),
                Some(_) => {
                    // Tipped or blew up: a property of the input from here, which the model learns.
                    self.learn(w.context, step.primitive.input, &r);
                    self.discard(&mut w.stats, &mut w.plan, None);
                }
                None => {
                    self.learn(w.context, step.primitive.input, &r);
                    let pose = r.final_pose();
                    w.data.vertices.push(Vertex {
                        state: Node { state: r.end, pose },
                        parent: Some(w.at),
                        input: Some(step.primitive.input),
                    });
                    w.at = w.data.vertices.len() - 1;
                    w.context = 1 + step.primitive.input;
                    on_step(step.primitive.input);
                    let (dp, dh) = PoseGoal { position: [step.to[0], step.to[1]], heading_deg: step.to[2], ..sys.goal }
                        .errors(pose.x, pose.y, pose.theta_deg);
                    let (rd, rh) = (self.settings.replan_distance, self.settings.replan_heading_deg);
                    // Within the step's own spread the rest of the plan is kept, moved to where
                    // the robot is, if it still keeps clear of the obstacles from there.
                    let drifted = dp > rd || dh > rh;
                    let astray_far = dp > rd + spread || dh > rh + turn_spread;
                    let pose = [pose.x, pose.y, pose.theta_deg];
                    if !w.plan.is_empty() && drifted && (astray_far || !self.reanchor(&mut w.plan, pose)) {
                        w.plan.clear();
                        w.stats.repairs += 1;
                    }
                }
            },
        }
        w.escaping = if w.data.vertices.len() > joined { 0 } else { w.escaping + 1 };
        true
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
        if self.toward_waypoint {
            return self.waypoint_grid.as_ref().map(|g| g.at(pose[0], pose[1]));
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;

    #[test]
    fn a_drifted_plan_is_moved_to_the_physics_pose_only_where_it_keeps_clear() {
        let mut scenario = Scenario::builtin_default();
        scenario.obstacles = vec![Obstacle { center: [6.0, 0.0, 1.5], size: [1.0, 4.0, 3.0], yaw_deg: 0.0 }];
        let system = System::new(scenario).unwrap();
        let model = MotionModel::builtin().unwrap().expect("the shipped model of Table I");
        let settings = system.scenario.planner;
        let planner = ModelPlanner::new(&system, model, settings);
        // A step straight ahead from the settled start, at least 0.5 u long.
        let prim = *planner.primitives[START_CONTEXT]
            .iter()
            .find(|p| p.motion[0] > 0.5 && p.motion[1].abs() < 0.2 && p.motion[2].abs() < 5.0)
            .expect("a forward step");
        let planned = |from: [f64; 3]| {
            VecDeque::from([LatticeStep {
                context: START_CONTEXT,
                primitive: prim,
                from,
                to: apply(from, prim.motion),
            }])
        };
        // Far from the wall the step is moved to the drifted pose and keeps its motion.
        let mut plan = planned([0.0, 0.0, 0.0]);
        let drifted = [0.5, 8.0, 20.0];
        assert!(planner.reanchor(&mut plan, drifted));
        assert_eq!(plan[0].from, drifted);
        assert_eq!(plan[0].to, apply(drifted, prim.motion));
        assert_eq!(plan[0].primitive, prim);
        // Drifted to where the same step ends inside the wall: refused, the plan untouched.
        let mut plan = planned([0.0, 0.0, 0.0]);
        let before = plan.clone();
        assert!(!planner.reanchor(&mut plan, [6.0 - prim.motion[0], 0.0, 0.0]));
        assert_eq!(plan, before);
    }
}
