//! One search of the model planner. The search is given a view of the lattice made for its
//! purpose: toward the goal or a waypoint (which grid prices the way), and whether the first
//! step is checked against the obstacles (a search from a state the model's conservative
//! footprints leave no way out of is repeated with its first step unchecked: the execution
//! decides whether it holds).

use super::heuristic::CostGrid;
use super::posegrid::PoseGrid;
use super::roles::MotionModel;
use super::steps::Steps;
use super::world::BoxWorld;
use super::{Explored, ModelStats};
use crate::lattice::{Lattice, LatticeResult, LatticeSettings, Primitive, apply, search};
use crate::se2::PoseGoal;

/// The lattice as one search sees it.
pub(super) struct View<'a, M> {
    pub(super) steps: &'a Steps<M>,
    pub(super) world: &'a BoxWorld,
    /// Clearance kept from walls on top of each step's spread.
    pub(super) margin: f64,
    /// The grid that prices the way to what the search aims at.
    pub(super) grid: Option<&'a CostGrid>,
    /// A state whose steps are checked less strictly, and how.
    pub(super) loose_first: Option<([f64; 3], FirstStep)>,
    /// Whether every edge costs its duration alone (no switching cost): the search then
    /// minimises the path's duration.
    pub(super) durations: bool,
    /// The heading-aware grid toward the goal, where the search aims at the goal.
    pub(super) pose: Option<&'a PoseGrid>,
}

/// How the first step of a search from a state the model's footprints leave no way out of
/// is checked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum FirstStep {
    /// Its swept footprint grown by the body radius only (no margin, no spread): a step
    /// that would swing a body into a wall is still refused, one that only comes near is
    /// left to the execution.
    Tight,
    /// Checked against the overhead obstacles alone ([`BoxWorld::step_clear_overhead`]): the
    /// execution decides how near a wall it may come.
    Unchecked,
}

impl<M: MotionModel> View<'_, M> {
    /// Whether the model's step `prim` from `from` in `mode` may be taken: predicted, not
    /// banned there, ending inside the bounds by its spread, and clear of the obstacles
    /// ([`BoxWorld::step_clear`]).
    pub(super) fn step_valid(&self, from: [f64; 3], mode: usize, prim: &Primitive) -> bool {
        let (Some(pred), swept) = self.steps.prediction_of(mode, prim.input) else { return false };
        if self.steps.is_banned(from, mode, prim.input) {
            return false;
        }
        let to = apply(from, prim.motion);
        // Where the step may end: its mean motion, give or take its spread.
        if !self.world.inside(to[0], to[1], self.margin + pred.spread) {
            return false;
        }
        match self.loose_first {
            Some((f, FirstStep::Unchecked)) if f == from => self.world.step_clear_overhead(from, &pred, swept),
            Some((f, FirstStep::Tight)) if f == from => self.world.step_clear_tight(from, &pred, swept),
            _ => self.world.step_clear(from, &pred, swept, self.margin),
        }
    }
}

impl<M: MotionModel> Lattice for View<'_, M> {
    fn edges(&self, mode: usize, out: &mut Vec<Primitive>) {
        let from = out.len();
        self.steps.edges(mode, out);
        if self.durations {
            let dt = self.steps.model.step_duration();
            out[from..].iter_mut().for_each(|p| p.cost = dt);
        }
    }

    fn valid(&self, from: [f64; 3], mode: usize, p: &Primitive) -> bool {
        self.step_valid(from, mode, p)
    }

    fn class(&self, mode: usize) -> usize {
        self.steps.situation(mode)
    }

    fn limits(&self) -> (f64, f64, f64) {
        self.steps.limits
    }

    fn position_cost_to_go(&self, pose: [f64; 3]) -> Option<f64> {
        let plane = self.grid.map(|g| g.at(pose[0], pose[1]));
        // Where the pose grid has the pose closed (the shrunk body still touches a wall, or
        // no way), the plane grid alone prices it.
        match (plane, self.pose.map(|p| p.at(pose)).filter(|c| c.is_finite())) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (plane, _) => plane,
        }
    }
}

/// One search from `here` in `mode` for `target` over `view` (its `loose_first` is set
/// here); where the checked footprints leave no way out of `here`, the search is repeated
/// with the first step checked against the overhead obstacles alone (how near a wall it
/// comes, the execution decides: [`FirstStep::Unchecked`]), or, right after the execution
/// refused a step from here (`after_refusal`), first with it checked tight
/// ([`FirstStep::Tight`]): a place where every step physics tried touched something is one
/// where steps that swing a body into a wall must not be tried again. Counts go to `stats`,
/// what was explored to `explored`.
#[allow(clippy::too_many_arguments)]
pub(super) fn search_to<M: MotionModel>(
    mut view: View<'_, M>,
    here: [f64; 3],
    mode: usize,
    target: &PoseGoal,
    toward_waypoint: bool,
    after_refusal: bool,
    lattice: &LatticeSettings,
    stop: &dyn Fn() -> bool,
    stats: &mut ModelStats,
    explored: &mut Vec<Explored>,
) -> LatticeResult {
    view.loose_first = None;
    let mut r = search(&view, here, mode, target, lattice, stop);
    let tries: &[FirstStep] =
        if after_refusal { &[FirstStep::Tight, FirstStep::Unchecked] } else { &[FirstStep::Unchecked] };
    for &first in tries {
        if !r.path.is_empty() || r.stopped {
            break;
        }
        view.loose_first = Some((here, first));
        let again = search(&view, here, mode, target, lattice, stop);
        stats.expansions += r.expansions;
        stats.model_edges += r.edges;
        r = again;
    }
    stats.searches += 1;
    stats.expansions += r.expansions;
    stats.model_edges += r.edges;
    let mut path = vec![here];
    path.extend(r.path.iter().map(|s| s.to));
    explored.push(Explored {
        states: std::mem::take(&mut r.explored),
        path,
        waypoint: toward_waypoint.then_some(target.position),
        reached: r.reached,
    });
    r
}
