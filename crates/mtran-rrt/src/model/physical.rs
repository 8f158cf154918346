//! The physics search, for a walk that has stalled: a best-first search whose edges are
//! executions, not predictions. Where an opening leaves the robot little to spare, a plan on
//! the model goes through it, but each executed step drifts from its prediction and the
//! walk, repairing, dithers in front of it. The physics search starts at the walk's best
//! vertex (nearest the goal along the way), ranks the model's steps from each state it
//! reached by the cost-to-go where the model says they end (on grids for the robot's
//! narrowest stance, `physics_view`; checked against the walls with the body
//! alone: the execution decides how near a wall a step may come), executes the best
//! [`PHYSICS_CANDIDATES`] of them, and goes on from the executed state of least cost-to-go
//! (greedy, [`PHYSICS_TIE`]), until one is [`PHYSICS_REACH`] body lengths nearer the goal
//! along the way than the walk's best (or in the goal region), or `physics_rollouts` are
//! spent. The way the walk came to its best vertex is searched on too, after everything
//! nearer the goal: a step back where nothing leads on. Every state it reaches was executed,
//! so its branches join the walk's tree, and the walk goes on from the state it reached, or
//! short of it from the search's state nearest the goal where that was progress.

use super::MIN_GAIN;
use super::execute::Ran;
use super::heuristic::CostGrid;
use super::planner::{ModelPlanner, NO_WAY_RADIUS, Walk};
use super::posegrid::PoseGrid;
use super::roles::{MotionModel, StepExecutor};
use super::search::{FirstStep, View};
use super::steps::{half_width, mode_after};
use crate::lattice::{Lattice, Primitive, apply, cell_key};
use crate::roles::Stop;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashSet};

/// How many of the model's steps the physics search executes from each state it expands:
/// the best by predicted cost-to-go, one per predicted end cell.
pub const PHYSICS_CANDIDATES: usize = 6;

/// How much nearer the goal along the way than the walk's best a physics search must carry
/// the robot, in lengths of the robot's body (the longer side of its footprint).
pub const PHYSICS_REACH: f64 = 1.0;

/// How much the cost so far counts beside the cost-to-go in the physics search's order
/// (greedy: near an opening the steps that line the robot up gain little cost-to-go each,
/// and weighted A* there would try every small move from every state before it goes on).
pub const PHYSICS_TIE: f64 = 0.01;

/// The predicted end cells by which candidates count as one: cells of this many lattice
/// cells across the plane (and the lattice's heading cell).
const CANDIDATE_CELLS: f64 = 2.0;

/// A state of the physics search: a vertex of the walk's tree, its lattice mode and its
/// cost so far.
#[derive(Clone, Copy)]
struct Reached {
    vertex: usize,
    mode: usize,
    g: f64,
}

impl<S, E, M> ModelPlanner<'_, S, E, M>
where
    E: StepExecutor<S>,
    M: MotionModel<Observation = E::Observation>,
{
    /// The view the physics search prices poses with: the heading-aware grid and the plane
    /// grid that keeps the robot's narrowest half width from walls, so that the way leads
    /// through the middle of an opening, where the robot fits, not along its edge (the
    /// goal's own grid where that one has no way from near the search's start: `wide`
    /// says which); the first step from `from` checked with the body alone.
    fn physics_view(&self, from: [f64; 3], wide: bool) -> View<'_, M> {
        let grids = self.physics_grids().filter(|_| wide);
        View {
            loose_first: Some((from, FirstStep::Tight)),
            margin: 0.0,
            pose: grids.map_or(self.pose_grid.as_ref(), |g| g.1.as_ref().or(self.pose_grid.as_ref())),
            ..self.view(grids.map(|g| &g.0).or(self.goal_grid.as_ref()))
        }
    }

    /// The physics search's grids, where they were built and the model has a stance.
    fn physics_grids(&self) -> Option<&(CostGrid, Option<PoseGrid>)> {
        self.physics_grid.as_ref().and_then(Option::as_ref)
    }

    /// The cost-to-go of `pose` on `view`, `None` where no way leads on.
    fn physics_h(view: &View<'_, M>, pose: [f64; 3]) -> Option<f64> {
        view.position_cost_to_go(pose).filter(|h| h.is_finite())
    }

    /// The model's steps from `pose` in `mode` worth executing, best first: valid with the
    /// body alone kept clear of the walls, at most [`PHYSICS_CANDIDATES`], one per predicted
    /// end cell, each with its cost so far and its input.
    fn physics_candidates(&self, view: &View<'_, M>, pose: [f64; 3], mode: usize, g: f64) -> Vec<(f64, Primitive)> {
        let mut edges = Vec::new();
        self.steps.edges(mode, &mut edges);
        let mut ranked: Vec<(f64, [f64; 3], Primitive)> = edges
            .into_iter()
            .filter(|p| view.step_valid(pose, mode, p))
            .filter_map(|p| {
                let to = apply(pose, p.motion);
                let h = Self::physics_h(view, to)?;
                Some((h + PHYSICS_TIE * (g + p.cost), to, p))
            })
            .collect();
        ranked.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.input.cmp(&b.2.input)));
        let lattice = self.steps.lattice();
        let coarse = crate::lattice::LatticeSettings { cell: lattice.cell * CANDIDATE_CELLS, ..*lattice };
        let mut cells = HashSet::new();
        ranked
            .into_iter()
            .filter(|(_, to, _)| cells.insert(cell_key(*to, 0, &coarse)))
            .take(PHYSICS_CANDIDATES)
            .map(|(_, _, p)| (g + p.cost, p))
            .collect()
    }

    /// Runs a physics search from the walk's best vertex, once per best vertex; `true` where
    /// the walk now stands somewhere new (the state it reached, or, short of it, the search's
    /// state nearest the goal along the way where that was progress), with its plan and
    /// recovery cleared. `on_step` hears the inputs from the walk's place to the state it
    /// reached, where that state is on a branch from it.
    pub(super) fn physics_search(
        &mut self,
        w: &mut Walk<S>,
        stop: &dyn Fn() -> Option<Stop>,
        spent: &dyn Fn(usize) -> bool,
        on_step: &mut dyn FnMut(usize),
    ) -> bool {
        let budget = self.physics_budget;
        let start = w.headway.best_vertex();
        if budget == 0 || !w.physics_tried.insert(start) {
            return false;
        }
        let (true, Some(body)) = (self.goal_grid.is_some(), self.steps.body()) else { return false };
        let length = f64::from((body[1] - body[0]).max(body[3] - body[2])) + 2.0 * self.world.body_radius;
        // Where no vertex has had a way on the grid yet, only the goal region will do.
        let best_cost = w.headway.best_cost();
        let target = if best_cost.is_finite() {
            best_cost - w.headway.gain() * PHYSICS_REACH * length / MIN_GAIN
        } else {
            f64::NEG_INFINITY
        };
        w.stats.physics_searches += 1;
        if self.physics_grid.is_none() {
            let aim = self.aim();
            self.physics_grid = Some(self.steps.narrowest_body().map(|body| {
                let clearance = half_width(&body) + self.world.body_radius;
                (self.grid_to(&aim, clearance), self.pose_grid_with(&aim, body, true))
            }));
        }
        let goal = self.goal;
        let lattice = *self.steps.lattice();
        let first = Reached { vertex: start, mode: w.mode_of(start), g: 0.0 };
        let rollouts_before = w.rollouts;
        let mut open = BinaryHeap::new();
        let mut seen = HashSet::new();
        let mut states = vec![first];
        let pose0 = self.here_of(w, start);
        let wide = self.physics_grids().is_some_and(|g| g.0.min_near(pose0[0], pose0[1], NO_WAY_RADIUS).is_finite());
        seen.insert(cell_key(pose0, self.steps.situation(first.mode), &lattice));
        open.push((Reverse(0u64), Reverse(0usize)));
        // The way the walk came to its best vertex, to step back along where nothing leads
        // on from it (each after every state nearer the goal, the search being greedy).
        let mut back = w.data.vertices[start].parent;
        while let Some(v) = back {
            let pose = self.here_of(w, v);
            let mode = w.mode_of(v);
            if seen.insert(cell_key(pose, self.steps.situation(mode), &lattice))
                && let Some(h) = Self::physics_h(&self.physics_view(pose, wide), pose)
            {
                states.push(Reached { vertex: v, mode, g: 0.0 });
                open.push((Reverse(h.max(0.0).to_bits()), Reverse(states.len() - 1)));
            }
            back = w.data.vertices[v].parent;
        }
        let mut reached = None;
        'search: while let Some((_, Reverse(i))) = open.pop() {
            let s = states[i];
            let pose = self.here_of(w, s.vertex);
            let candidates = self.physics_candidates(&self.physics_view(pose, wide), pose, s.mode, s.g);
            for (g, p) in candidates {
                if w.rollouts - rollouts_before >= budget
                    || self.count_limit(w).is_some()
                    || stop().is_some()
                    || spent(w.rollouts)
                {
                    break 'search;
                }
                let Ran::Joined { vertex, pose: to } = self.run_step(w, s.vertex, s.mode, pose, p.input, stop) else {
                    continue;
                };
                let mode = mode_after(p.input);
                let grid = self.goal_grid.as_ref().expect("checked above");
                w.headway.saw(grid, &goal, to, vertex, w.rollouts);
                if goal.contains(to[0], to[1], to[2]) || grid.at(to[0], to[1]) <= target {
                    reached = Some(vertex);
                    break 'search;
                }
                if !seen.insert(cell_key(to, self.steps.situation(mode), &lattice)) {
                    continue;
                }
                let Some(h) = Self::physics_h(&self.physics_view(to, wide), to) else { continue };
                let f = h + PHYSICS_TIE * g;
                states.push(Reached { vertex, mode, g });
                // Costs are not negative, so their bits order as they do.
                open.push((Reverse(f.max(0.0).to_bits()), Reverse(states.len() - 1)));
            }
        }
        w.stats.physics_rollouts += w.rollouts - rollouts_before;
        let end = match reached {
            Some(vertex) => vertex,
            // Short of it, the search's best state where that was progress (by the
            // headway's least gain: a lesser gain would leave the walk stalled there).
            None if w.headway.best_vertex() != start && w.headway.best_cost() <= best_cost - w.headway.gain() => {
                w.headway.best_vertex()
            }
            None => return false,
        };
        // The path grows by the branch from the walk's place, where `end` is on one (else the
        // caller replays the path anew).
        let mut branch = Vec::new();
        let mut v = Some(end);
        while let Some(u) = v.filter(|&u| u != w.at) {
            branch.extend(w.data.vertices[u].input);
            v = w.data.vertices[u].parent;
        }
        if v.is_some() {
            branch.iter().rev().for_each(|&i| on_step(i));
        }
        w.at = end;
        w.mode = w.mode_of(end);
        w.plan.clear();
        w.recovery.restart();
        if reached.is_some() {
            w.stats.physics_reached += 1;
        }
        true
    }
}
