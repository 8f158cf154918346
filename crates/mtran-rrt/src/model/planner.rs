//! The model planner's loop: check the goal and the limits, search when the plan has run
//! out ([`super::recovery`]), execute the plan's next step ([`super::execute`]), report.

use super::headway::Headway;
use super::heuristic::{CostGrid, GRID_CLEARANCE, pace};
use super::posegrid::{PoseGrid, PoseGridSpec, Ways, overhead_classes};
use super::recovery::{Recovery, Replan};
use super::roles::{MotionModel, Rect, StepExecutor};
use super::search::View;
use super::steps::{START_MODE, Steps, mode_after};
use super::world::{BoxWorld, Footprint};
use super::{Explored, MIN_GAIN, ModelStats, UNTRUSTED_HOLD_SHARE};
use crate::base::{Events, Planned, Planner};
use crate::data::{PlannerData, PlannerStatus, Progress, Solution};
use crate::lattice::LatticeStep;
use crate::roles::{Stop, Termination};
use crate::se2::PoseGoal;
use crate::settings::PlannerSettings;
use std::collections::{HashSet, VecDeque};
use std::marker::PhantomData;
use std::time::{Duration, Instant};

/// How far from the start a way to the goal on the heuristic's grid is looked for before a
/// walk is refused as having none, u: the start's own cell may be within the grid's clearance
/// of a wall, a cell beyond a thin wall only makes the check more lenient.
pub(super) const NO_WAY_RADIUS: f64 = 1.5;

/// The share of the first walk's steps that the second walk's plan to the goal (steps
/// already executed included) must keep within for the second walk to go on (with
/// [`ModelSettings::improve_weight`](crate::settings::ModelSettings::improve_weight)):
/// executed paths were about a tenth longer than the plans they started from.
pub const IMPROVE_SHARE: f64 = 0.9;

/// The model planner of one problem: the model (it learns as it plans), the lattice made of
/// it, the executor every step goes through, the world the steps are checked against and
/// the goal. Plan with [`Planner::solve`].
pub struct ModelPlanner<'a, S, E, M> {
    pub(super) executor: &'a E,
    pub(super) world: BoxWorld,
    pub(super) goal: PoseGoal,
    pub(super) settings: PlannerSettings,
    pub(super) steps: Steps<M>,
    /// The heuristic's grid toward the goal.
    pub(super) goal_grid: Option<CostGrid>,
    /// The heading-aware grid toward the goal (`pose_heuristic`), where it could be built.
    pub(super) pose_grid: Option<PoseGrid>,
    /// The grid the waypoints are picked on: toward the goal, keeping
    /// `route_clearance` from walls (built when first needed).
    pub(super) route: Option<CostGrid>,
    /// The grids the physics search is priced on, built when first needed: toward the
    /// goal, keeping the half width of the robot's narrowest stance from walls, and over
    /// headings for that stance's whole footprint (`None` inside where the model has no
    /// steps to measure the robot by, or the goal region does not hold it).
    pub(super) physics_grid: Option<Option<(CostGrid, Option<PoseGrid>)>>,
    /// The most rollouts one physics search may spend (0: none runs): `physics_rollouts`,
    /// or where that is 0 and the model trusts few of its held steps
    /// ([`UNTRUSTED_HOLD_SHARE`]), `untrusted_physics_rollouts`.
    pub(super) physics_budget: usize,
    _state: PhantomData<fn(S)>,
}

/// What [`ModelPlanner::model_path`] found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelPath {
    /// Whether the path ends in the region aimed at (else the search ran out or was stopped).
    pub reached: bool,
    /// Its steps.
    pub steps: usize,
    /// Its duration (steps times the step's duration).
    pub duration: f64,
    /// States expanded.
    pub expansions: usize,
    /// Whether `stop` ended the search.
    pub stopped: bool,
}

/// Where the walk through the problem is: the tree of executed steps, the step it stands
/// at, the plan ahead, and the recovery's state.
pub(super) struct Walk<S> {
    pub(super) data: PlannerData<S>,
    /// The vertex the robot stands at, and its lattice mode.
    pub(super) at: usize,
    pub(super) mode: usize,
    /// The steps still to execute.
    pub(super) plan: VecDeque<LatticeStep>,
    /// Executions made (discarded ones included), and the time they took.
    pub(super) rollouts: usize,
    pub(super) propagation: Duration,
    pub(super) recovery: Recovery,
    /// Whether it is still getting anywhere.
    pub(super) headway: Headway,
    pub(super) stats: ModelStats,
    /// What each search explored, in order.
    pub(super) explored: Vec<Explored>,
    /// Set when the walk stopped before its first step: no way to the goal on the grid.
    pub(super) no_way: Option<String>,
    /// The vertices a physics search has started from.
    pub(super) physics_tried: HashSet<usize>,
    /// Executions made by the walks before this one in the same run (the limits count them
    /// all).
    pub(super) before: usize,
}

impl<S> Walk<S> {
    /// Executions made in the run so far, this walk's and the walks' before it.
    pub(super) fn run_rollouts(&self) -> usize {
        self.before + self.rollouts
    }

    /// The lattice mode of vertex `v`: after the input that led to it (the start's mode at
    /// the root).
    pub(super) fn mode_of(&self, v: usize) -> usize {
        self.data.vertices[v].input.map_or(START_MODE, mode_after)
    }
}

impl<'a, S, E, M> ModelPlanner<'a, S, E, M>
where
    E: StepExecutor<S>,
    M: MotionModel<Observation = E::Observation>,
{
    /// A planner on `model` executing through `executor`, in `world`, to `goal`, with the
    /// model planner's part of `settings` (checked by the caller,
    /// [`PlannerSettings::validate`]): `weight`, `margin`, `replan_distance`,
    /// `replan_heading_deg`, `max_expansions`, `dt` (the duration each input is held for) and
    /// the limits.
    pub fn new(executor: &'a E, model: M, world: BoxWorld, goal: PoseGoal, settings: PlannerSettings) -> Self {
        let steps = Steps::new(model, world.has_overhead(), &settings.model);
        let m = &settings.model;
        let physics_budget = if m.physics_rollouts > 0 || steps.trusted_hold_share() >= UNTRUSTED_HOLD_SHARE {
            m.physics_rollouts
        } else {
            m.untrusted_physics_rollouts
        };
        ModelPlanner {
            executor,
            world,
            goal,
            settings,
            steps,
            physics_budget,
            goal_grid: None,
            pose_grid: None,
            route: None,
            physics_grid: None,
            _state: PhantomData,
        }
    }

    /// The model, as it has learned so far.
    pub fn model(&self) -> &M {
        &self.steps.model
    }

    /// The share of the model's held steps (each input repeated from where it ends) that
    /// the walk trusts; below [`UNTRUSTED_HOLD_SHARE`] the physics search runs with
    /// `untrusted_physics_rollouts` where `physics_rollouts` is 0.
    pub fn trusted_hold_share(&self) -> f64 {
        self.steps.trusted_hold_share()
    }

    /// The most rollouts one physics search of this planner may spend (0: none runs).
    pub fn physics_budget(&self) -> usize {
        self.physics_budget
    }

    /// The primitives searched from each situation (after merging near-equal steps).
    pub fn primitives(&self) -> &[Vec<crate::lattice::Primitive>] {
        &self.steps.primitives
    }

    /// The heuristic's grid toward `goal`, keeping `clearance` from walls, at the fastest
    /// step's pace (under overhead obstacles the fastest that fits).
    pub(super) fn grid_to(&self, goal: &PoseGoal, clearance: f64) -> CostGrid {
        self.grid_with(goal, clearance, &|u| self.steps.low_speed(u))
    }

    /// [`ModelPlanner::grid_to`] with `low_speed` the pace under an overhead obstacle of a
    /// given underside.
    fn grid_with(&self, goal: &PoseGoal, clearance: f64, low_speed: &dyn Fn(f64) -> f64) -> CostGrid {
        let dt = self.steps.model.step_duration();
        let cell = self.settings.model.cell;
        CostGrid::build(&self.world, goal, self.steps.limits.0, low_speed, dt, clearance, cell)
    }

    /// The heading-aware grid toward `goal` ([`PoseGrid`]), for the body every step covers
    /// at its start; `None` where the steps have no such body or no pose of the goal is open.
    fn pose_grid_to(&self, goal: &PoseGoal) -> Option<PoseGrid> {
        self.pose_grid_with(goal, self.steps.body()?, false)
    }

    /// [`ModelPlanner::pose_grid_to`] for the robot's `body` (in its frame); `goal_open`
    /// seeds every pose of the goal region, whether the body fits there or not.
    pub(super) fn pose_grid_with(&self, goal: &PoseGoal, body: Rect, goal_open: bool) -> Option<PoseGrid> {
        let cell = self.settings.model.cell;
        let dt = self.steps.model.step_duration();
        let (vmax, wmax, _) = self.steps.limits;
        let pace = pace(&self.world, vmax, &|u| self.steps.low_speed(u), dt, 0.0, cell);
        let (class, undersides) = overhead_classes(&self.world, cell);
        let support: Vec<Vec<f64>> = undersides.iter().map(|&u| self.steps.support(u)).collect();
        let ways = self.settings.model.directional.then_some(Ways { class: &class, support: &support });
        let spec = PoseGridSpec { body, wmax, dt, pace: &pace, cell, ways, goal_open };
        PoseGrid::build(&self.world, goal, &spec)
    }

    /// A view of the lattice priced by `grid`.
    pub(super) fn view<'v>(&'v self, grid: Option<&'v CostGrid>) -> View<'v, M> {
        View {
            steps: &self.steps,
            world: &self.world,
            margin: self.settings.model.margin,
            grid,
            loose_first: None,
            durations: false,
            pose: None,
        }
    }

    /// The shortest path in duration that the model alone (no physics) finds from `from`
    /// (in the start's mode) to the goal region (its full tolerances, not the share the
    /// planner's searches aim at): one weighted A* search with `weight` (1: plain A*, so the
    /// path is the shortest on the lattice when the search finishes) and at most
    /// `max_expansions`, stopping when `stop()` says so. Each step costs its duration alone
    /// and is checked with the planner's margin, so the result is what the planner's
    /// executed paths can be measured against.
    pub fn model_path(&self, from: [f64; 3], weight: f64, max_expansions: usize, stop: &dyn Fn() -> bool) -> ModelPath {
        let grid = self.grid_to(&self.goal, GRID_CLEARANCE);
        let view = View { durations: true, ..self.view(Some(&grid)) };
        let lattice = crate::lattice::LatticeSettings { weight, max_expansions, ..*self.steps.lattice() };
        let r = crate::lattice::search(&view, from, START_MODE, &self.goal, &lattice, stop);
        ModelPath {
            reached: r.reached,
            steps: r.path.len(),
            duration: r.path.len() as f64 * self.steps.model.step_duration(),
            expansions: r.expansions,
            stopped: r.stopped,
        }
    }

    /// The weight of weighted A* the searches run with (the setting, or where it is 0 the
    /// one derived from the model's steps: [`super::derived_weight`]).
    pub fn weight(&self) -> f64 {
        self.steps.lattice().weight
    }

    /// The share of the goal region the searches aim at: `goal_shrink` of its tolerances,
    /// or, where no pose of that share holds the robot in any of its stances with the
    /// planner's margin (a long robot whose goal lies near a wall: its far end would be in
    /// the wall), the least larger share, in tenths of the tolerances, where one does. The
    /// whole region at most; where even it holds none, `goal_shrink`'s share.
    pub(super) fn aim(&self) -> PoseGoal {
        let share = |k: f64| PoseGoal {
            position_tolerance: self.goal.position_tolerance * k,
            heading_tolerance_deg: self.goal.heading_tolerance_deg * k,
            ..self.goal
        };
        let shrink = self.settings.model.goal_shrink;
        let m = self.settings.model.margin as f32;
        // Overhead obstacles left out: a stance lower than a bar over the goal passes under.
        let footprints: Vec<Footprint> = self
            .steps
            .bodies()
            .iter()
            .map(|r| Footprint { rect: [r[0] - m, r[1] + m, r[2] - m, r[3] + m], height: f64::INFINITY })
            .collect();
        let fits = |k: f64| self.world.goal_fits(&share(k), &footprints).is_ok();
        if footprints.is_empty() || fits(shrink) {
            return share(shrink);
        }
        (1..=10).map(|t| t as f64 / 10.0).filter(|&k| k > shrink).find(|&k| fits(k)).map_or(share(shrink), share)
    }

    /// The pose of the vertex the walk stands at.
    pub(super) fn here(&self, w: &Walk<S>) -> [f64; 3] {
        self.here_of(w, w.at)
    }

    /// The pose of vertex `v` of the walk's tree.
    pub(super) fn here_of(&self, w: &Walk<S>, v: usize) -> [f64; 3] {
        self.executor.pose(&w.data.vertices[v].state).array()
    }

    /// Plans from `start` and executes step by step until the goal region is reached or a
    /// limit stops it: `termination` (asked every executed step, every expansion of a search
    /// and, through `stop`, every moment of an execution), `max_iterations` executions,
    /// `max_rollouts`, `max_nodes` vertices.
    ///
    /// The run started at `t0`, and walks before this one made `before` executions (the
    /// time and iteration limits count from the run's start). Where `beat` is given (a path
    /// of so many steps is known), the walk stops as soon as it cannot end shorter
    /// ([`ModelPlanner::cannot_beat`] where it stands, [`ModelPlanner::plan_cannot_beat`]
    /// after each search).
    fn walk(
        &mut self,
        start: S,
        termination: &Termination,
        events: &mut Events<'_>,
        t0: Instant,
        before: usize,
        beat: Option<usize>,
    ) -> Planned<S> {
        let stop = || termination.interrupted(t0);
        let goal = self.goal;
        let aim = self.aim();
        let grid = self.grid_to(&aim, GRID_CLEARANCE);
        let gain = MIN_GAIN * self.steps.model.step_duration() / self.steps.limits.0;
        let from = self.executor.pose(&start).array();
        let headway = Headway::new(&grid, &goal, from, gain);
        self.goal_grid = Some(grid);
        self.pose_grid = if self.settings.model.pose_heuristic { self.pose_grid_to(&aim) } else { None };
        self.route = None;
        self.physics_grid = None;
        let mut w = Walk {
            headway,
            data: PlannerData::rooted(start),
            at: 0,
            mode: START_MODE,
            plan: VecDeque::new(),
            rollouts: 0,
            propagation: Duration::ZERO,
            recovery: Recovery::new(&self.settings.model),
            explored: Vec::new(),
            stats: ModelStats { primitives: self.steps.primitive_count(), ..Default::default() },
            no_way: None,
            physics_tried: HashSet::new(),
            before,
        };
        w.no_way = self.no_way(&aim, from);
        let reason = loop {
            if w.no_way.is_some() {
                break Stop::Exhausted;
            }
            let mut on_step = |i: usize| {
                if let Some(f) = events.on_step.as_deref_mut() {
                    f(i)
                }
            };
            let spent = |rollouts: usize| termination.check(before + rollouts, t0).is_some();
            let here = self.here(&w);
            if beat.is_some_and(|n| !goal.contains(here[0], here[1], here[2]) && self.cannot_beat(&w, here, n)) {
                break Stop::Iterations;
            }
            if let Some(reason) = self.limit_reached(&w, here, &stop, termination, t0) {
                // Stuck on the steps the model trusts (going round in circles on them, say):
                // once, plan on from the vertex nearest the goal with every step valid in
                // all its samples before giving up; else search on in physics from there.
                if matches!(reason, Stop::Stuck)
                    && (self.loosen_when_stuck(&mut w) || self.physics_search(&mut w, &stop, &spent, &mut on_step))
                {
                    continue;
                }
                break reason;
            }
            // Stalled (no progress for `physics_after` steps or `physics_after_seconds`):
            // once from each best vertex, search on in physics itself.
            let m = &self.settings.model;
            if w.headway.stalled(w.rollouts, m.physics_after, m.physics_after_seconds)
                && self.physics_search(&mut w, &stop, &spent, &mut on_step)
            {
                continue;
            }
            // Refused step after step where it stands: back to where the step that led
            // here started, if that may be.
            if w.plan.is_empty() && w.recovery.cornered() && self.backtrack(&mut w) {
                continue;
            }
            if w.plan.is_empty() {
                match self.replan(&mut w, here, &aim, &stop) {
                    Replan::Planned => {}
                    Replan::Stopped => continue,
                    // Nowhere to go from here that the model trusts: back to where the
                    // step that led here started, if that may be.
                    Replan::Exhausted if self.backtrack(&mut w) => continue,
                    // Nor a step back: plan on with the steps the model knows less well,
                    // counting progress afresh.
                    Replan::Exhausted if self.loosen(&mut w) => continue,
                    // Nor that: search on in physics from the best vertex, if not yet.
                    Replan::Exhausted if self.physics_search(&mut w, &stop, &spent, &mut on_step) => continue,
                    Replan::Exhausted => break Stop::Exhausted,
                }
                // A walk that must beat a known path stops where its own plan to the goal
                // is not shorter.
                if beat.is_some_and(|n| self.plan_cannot_beat(&w, &aim, n)) {
                    break Stop::Iterations;
                }
            }
            if !self.execute(&mut w, here, &stop, &mut on_step) {
                continue;
            }
            let p = self.here(&w);
            if let Some(grid) = &self.goal_grid {
                w.headway.saw(grid, &goal, p, w.at, w.rollouts);
            }
            (events.progress)(&Progress {
                iterations: w.run_rollouts(),
                nodes: w.data.vertices.len(),
                rollouts: w.run_rollouts(),
                best_distance: goal.errors(p[0], p[1], p[2]).0,
                elapsed: t0.elapsed(),
            });
        };
        self.finish(w, reason, t0)
    }

    /// Why the goal cannot be reached from `p`, if it cannot even on the heuristic's grid: no
    /// cell within [`NO_WAY_RADIUS`] of `p` has a way to `aim` past the walls and under the
    /// overhead obstacles with the steps the model trusts, nor (where the walk may loosen its
    /// trust rule, [`ModelSettings::untrusted`](crate::settings::ModelSettings::untrusted)) with every step valid in all its samples.
    fn no_way(&self, aim: &PoseGoal, p: [f64; 3]) -> Option<String> {
        let blocked = |g: &CostGrid| !g.min_near(p[0], p[1], NO_WAY_RADIUS).is_finite();
        if !blocked(self.goal_grid.as_ref()?) {
            return None;
        }
        if self.settings.model.untrusted
            && !blocked(&self.grid_with(aim, GRID_CLEARANCE, &|u| self.steps.low_speed_valid(u)))
        {
            return None;
        }
        Some(
            "no way to the goal from the start: walls, and overhead obstacles lower than the highest point of \
             every step of the motion model valid in all its samples, close every way on the heuristic's grid"
                .to_string(),
        )
    }

    /// Steps the walk back from a dead end (a vertex where nothing the model trusts leads
    /// on) to its parent, and bans there the step that led to it; `false` at the start or
    /// once `max_backtracks` are spent. The search, not the robot, goes back: the path is
    /// the tree's branch to the vertex the walk ends at.
    fn backtrack(&mut self, w: &mut Walk<S>) -> bool {
        let v = &w.data.vertices[w.at];
        let (Some(parent), Some(input)) = (v.parent, v.input) else { return false };
        if w.stats.backtracks >= self.settings.model.max_backtracks {
            return false;
        }
        let mode = w.mode_of(parent);
        let pose = self.executor.pose(&w.data.vertices[parent].state).array();
        self.steps.ban(self.steps.ban_key(pose, mode, input));
        (w.at, w.mode) = (parent, mode);
        w.plan.clear();
        w.recovery.restart();
        w.stats.backtracks += 1;
        true
    }

    /// Loosens the trust rule (where the settings allow it and it is not loosened yet) for a
    /// walk that goes on from where it is, counting progress afresh; `false` where nothing
    /// changed.
    fn loosen(&mut self, w: &mut Walk<S>) -> bool {
        if !self.settings.model.untrusted || !self.steps.loosen() {
            return false;
        }
        w.recovery.restart();
        w.headway.restart(w.rollouts);
        w.stats.primitives = self.steps.primitive_count();
        true
    }

    /// [`ModelPlanner::loosen`] for a walk that is stuck, which then goes on from the vertex
    /// nearest the goal along the way.
    fn loosen_when_stuck(&mut self, w: &mut Walk<S>) -> bool {
        if !self.loosen(w) {
            return false;
        }
        let best = w.headway.best_vertex();
        w.at = best;
        w.mode = w.mode_of(best);
        w.plan.clear();
        true
    }

    /// The solution and data of a walk that ended for `reason`.
    fn finish(&self, mut w: Walk<S>, reason: Stop, t0: Instant) -> Planned<S> {
        let m = &self.settings.model;
        let stuck = match reason {
            Stop::Stuck => Some(w.headway.stuck(w.rollouts, m.stuck_steps, m.stuck_seconds)),
            Stop::Exhausted if w.no_way.is_some() => Some(w.no_way.clone()),
            Stop::Exhausted => Some(Some(format!(
                "no step the model trusts leads on from where the robot is{} (after {} executed steps, {} of them \
                 refused, and {} steps back from dead ends; the last refusal: {})",
                if self.steps.is_loose() { ", nor any step valid in all its samples" } else { "" },
                w.rollouts,
                w.stats.discarded,
                w.stats.backtracks,
                w.data.discarded.last().map_or("none", |d| d.reason.as_str())
            ))),
            _ => None,
        };
        // A stuck walk answers with its best path: to the vertex nearest the goal.
        let end_vertex = if stuck.is_some() { w.headway.best_vertex() } else { w.at };
        let path = w.data.path_to(end_vertex);
        let end = self.executor.pose(&w.data.vertices[end_vertex].state).array();
        let distance = self.goal.errors(end[0], end[1], end[2]).0;
        let status = if reason == Stop::Solved {
            PlannerStatus::Exact
        } else if stuck.is_some() {
            PlannerStatus::Stuck { distance }
        } else if w.at == 0 {
            PlannerStatus::Timeout
        } else {
            PlannerStatus::Approximate { distance }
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
            reason: stuck.flatten(),
        };
        w.data.counts = w.stats.counts();
        w.data.searches = w.explored;
        Planned { solution, data: w.data }
    }

    /// Whether a walk that must end in fewer than `beat` steps, standing at `here` outside
    /// the goal region, cannot any more: the steps from the start to where it stands and
    /// the fewest the heuristic's grid allows from `here` make `beat`, or it has executed
    /// `beat` steps more than its path has. The fewest is the grid's cost-to-go at the
    /// fastest step's pace, less one step, and none in a cell the grid has no way from
    /// (within its clearance of a wall, say, where the walk may still stand); not a strict
    /// bound (the grid is 8-connected and measured to the aim, a share of the region), so a
    /// walk that would have ended a step or so shorter may be stopped.
    fn cannot_beat(&self, w: &Walk<S>, here: [f64; 3], beat: usize) -> bool {
        let depth = w.data.depth(w.at);
        let dt = self.steps.model.step_duration();
        let to_go = self.goal_grid.as_ref().map_or(0.0, |g| g.at(here[0], here[1]));
        let fewest = if to_go.is_finite() { ((to_go / dt).floor() as usize).saturating_sub(1) } else { 0 };
        depth + fewest >= beat || w.rollouts >= depth + beat
    }

    /// Whether the walk's plan, where it ends in `aim`, leads there in more than
    /// [`IMPROVE_SHARE`] of `beat` steps, counting the steps from the start to where the walk
    /// stands: executed, a plan drifts and is repaired, so one that saves less is unlikely to
    /// end shorter.
    fn plan_cannot_beat(&self, w: &Walk<S>, aim: &PoseGoal, beat: usize) -> bool {
        let Some(end) = w.plan.back().map(|s| s.to) else { return false };
        let steps = w.data.depth(w.at) + w.plan.len();
        aim.contains(end[0], end[1], end[2]) && steps as f64 > IMPROVE_SHARE * beat as f64
    }

    /// After a walk that reached the goal, the problem walked again from `start` with the
    /// searches weighted [`ModelSettings::improve_weight`] (nearer the shortest on the
    /// model, and slower to find), where that is below the walk's own weight: the second
    /// walk stops once it cannot end shorter ([`ModelPlanner::cannot_beat`]) or a limit of
    /// the run is reached, and the shorter of the two exact paths is kept, with its walk's
    /// tree, discarded steps and counts. The solution's executions, iterations and times are
    /// the run's, both walks together (its `trapped` is the kept walk's);
    /// `improve_rollouts` says how many executions the second walk took, `improved` whether
    /// its path was kept.
    ///
    /// [`ModelSettings::improve_weight`]: crate::settings::ModelSettings::improve_weight
    fn improve(
        &mut self,
        first: Planned<S>,
        start: S,
        termination: &Termination,
        events: &mut Events<'_>,
        t0: Instant,
    ) -> Planned<S> {
        let weight = self.settings.model.improve_weight;
        if first.solution.status != PlannerStatus::Exact || weight <= 0.0 || weight >= self.weight() {
            return first;
        }
        let steps = first.solution.path.len() - 1;
        let saved = self.steps.reweight(weight);
        let mut progress = Events::progress(&mut *events.progress);
        let second = self.walk(start, termination, &mut progress, t0, first.solution.rollouts, Some(steps));
        self.steps.restore_weight(saved);
        let extra = second.solution.rollouts;
        let better =
            second.solution.status == PlannerStatus::Exact && second.solution.path.len() < first.solution.path.len();
        let (mut kept, other) = if better { (second, first) } else { (first, second) };
        let s = &mut kept.solution;
        s.rollouts += other.solution.rollouts;
        s.iterations += other.solution.iterations;
        s.propagation_time += other.solution.propagation_time;
        s.elapsed = t0.elapsed();
        kept.data.counts.push(("improve_rollouts".to_string(), extra));
        kept.data.counts.push(("improved".to_string(), usize::from(better)));
        kept
    }

    /// Why the walk ends at `here`, if it does: the goal reached, `stop()` (deadline or
    /// cancel), `termination`'s iteration limit, or a limit on executions, rollouts or nodes.
    fn limit_reached(
        &self,
        w: &Walk<S>,
        here: [f64; 3],
        stop: &dyn Fn() -> Option<Stop>,
        termination: &Termination,
        t0: Instant,
    ) -> Option<Stop> {
        if self.goal.contains(here[0], here[1], here[2]) {
            return Some(Stop::Solved);
        }
        if let Some(s) = stop().or_else(|| termination.check(w.run_rollouts(), t0)) {
            return Some(s);
        }
        if let Some(s) = self.count_limit(w) {
            return Some(s);
        }
        let m = &self.settings.model;
        w.headway.stuck(w.rollouts, m.stuck_steps, m.stuck_seconds).map(|_| Stop::Stuck)
    }
}

impl<S, E, M> ModelPlanner<'_, S, E, M>
where
    E: StepExecutor<S>,
    M: MotionModel<Observation = E::Observation>,
{
    /// The limit on executions, rollouts or vertices the walk has reached, if any.
    pub(super) fn count_limit(&self, w: &Walk<S>) -> Option<Stop> {
        let t = &self.settings.termination;
        if w.run_rollouts() >= t.max_iterations {
            Some(Stop::Iterations)
        } else if w.run_rollouts() >= t.max_rollouts {
            Some(Stop::Rollouts)
        } else if w.data.vertices.len() >= t.max_nodes {
            Some(Stop::Nodes)
        } else {
            None
        }
    }
}

impl<S: Clone, E, M> Planner<S> for ModelPlanner<'_, S, E, M>
where
    E: StepExecutor<S>,
    M: MotionModel<Observation = E::Observation>,
{
    fn name(&self) -> &'static str {
        "model planner"
    }

    fn path_only_grows(&self) -> bool {
        true
    }

    fn solve(&mut self, start: S, termination: &Termination, events: &mut Events<'_>) -> Planned<S> {
        let t0 = Instant::now();
        let first = self.walk(start.clone(), termination, events, t0, 0, None);
        self.improve(first, start, termination, events, t0)
    }
}
