//! What every planner of this crate is (OMPL's `ompl::base::Planner`): it is given a start,
//! a termination condition and somewhere to report to, and gives back a [`Planned`]: the
//! solution (status, path, counts) and the planner data. The kinodynamic RRT
//! ([`crate::Rrt`]) and the model planner ([`crate::model::ModelPlanner`]) both implement it,
//! so a caller chooses one in one place and reads every result the same way.

use crate::data::{PlannerData, Progress, Solution};
use crate::roles::Termination;

/// Where a planner reports while it plans.
pub struct Events<'a> {
    /// Called after every iteration (an RRT extension, an executed step).
    pub progress: &'a mut (dyn FnMut(&Progress) + Send),
    /// Called with a step's input as soon as the step joins the path, by planners whose path
    /// only grows ([`Planner::path_only_grows`]): what it saw, in order, is the returned
    /// path's inputs, so a caller can replay them while planning goes on.
    pub on_step: Option<&'a mut dyn FnMut(usize)>,
}

impl<'a> Events<'a> {
    /// Progress reports only.
    pub fn progress(progress: &'a mut (dyn FnMut(&Progress) + Send)) -> Self {
        Self { progress, on_step: None }
    }
}

/// What a planner gives back.
#[derive(Clone, Debug, PartialEq)]
pub struct Planned<S> {
    /// Status, the path's vertex indices, counts and timings.
    pub solution: Solution,
    /// The explored tree, the searches and the planner's own counts.
    pub data: PlannerData<S>,
}

/// A planner (OMPL's `Planner::solve(PlannerTerminationCondition)`).
pub trait Planner<S> {
    /// A short name for reports and logs (`model planner`, `RRT`).
    fn name(&self) -> &'static str;
    /// Whether the path is streamed as it grows ([`Events::on_step`]; the model planner:
    /// every step is executed before it joins); the RRT's path is only known at the end. A
    /// walk that goes on from another branch (a step back from a dead end, a physics search
    /// that ends beside the walk's place) leaves what was streamed behind, and a second walk
    /// whose path is kept (the model planner's `improve_weight`) streams nothing, so a caller
    /// compares the stream with the returned path.
    fn path_only_grows(&self) -> bool {
        false
    }
    /// Plans from `start` until the goal is reached or `termination` says stop.
    fn solve(&mut self, start: S, termination: &Termination, events: &mut Events<'_>) -> Planned<S>;
}
