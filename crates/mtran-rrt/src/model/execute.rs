//! Executing the plan's next step and deciding what it means: a step refused by the
//! executor is discarded (one that touched something is banned from that lattice cell); an
//! accepted one joins the path and teaches the model; where it drifted past the replan
//! tolerances, the rest of the plan is either moved to where the robot is (re-anchored) or
//! dropped (a repair).

use super::planner::{ModelPlanner, Walk};
use super::roles::{Execution, MotionModel, StepExecutor, Verdict};
use super::steps::{mode_after, trusted};
use crate::data::{Discarded, Vertex};
use crate::lattice::{LatticeStep, apply};
use crate::roles::Stop;
use crate::se2::PoseGoal;
use std::collections::VecDeque;
use std::time::Instant;

/// What executing one step gave ([`ModelPlanner::run_step`]).
pub(super) enum Ran {
    /// The stop condition ended it: nothing happened.
    Stopped,
    /// Physics refused it; `failed` where it could not even be carried out.
    Refused { failed: bool },
    /// It joined the tree as `vertex`, ending at `pose`.
    Joined { vertex: usize, pose: [f64; 3] },
}

/// How far an executed step may end from where the plan put it.
struct Drift {
    /// Past the replan tolerances: the plan no longer holds as it was.
    drifted: bool,
    /// Past the tolerances plus the step's own spread in the model: the plan is dropped.
    astray: bool,
}

impl<S, E, M> ModelPlanner<'_, S, E, M>
where
    E: StepExecutor<S>,
    M: MotionModel<Observation = E::Observation>,
{
    /// Executes the plan's next step from `here`; `false` where the execution did not finish
    /// (stopped, or failed): nothing to report.
    pub(super) fn execute(
        &mut self,
        w: &mut Walk<S>,
        here: [f64; 3],
        stop: &dyn Fn() -> Option<Stop>,
        on_step: &mut dyn FnMut(usize),
    ) -> bool {
        let step = w.plan.pop_front().expect("a plan");
        let input = step.primitive.input;
        // What the model expects of the step: its samples' spread, before it learns this one.
        let expected = self.steps.prediction_of(w.mode, input).0;
        let spread = expected.map_or((0.0, 0.0), |p| (p.spread, p.turn_spread));
        match self.run_step(w, w.at, w.mode, here, input, stop) {
            Ran::Stopped => return false,
            Ran::Refused { failed } => {
                // The rest of the plan goes: the next search is a repair.
                w.stats.repairs += 1;
                w.plan.clear();
                w.recovery.stepped(false);
                if failed {
                    return false;
                }
            }
            Ran::Joined { vertex, pose } => {
                w.at = vertex;
                w.mode = mode_after(input);
                on_step(input);
                let drift = self.drift(&step, pose, spread);
                if !w.plan.is_empty() && drift.drifted && (drift.astray || !self.reanchor(&mut w.plan, pose)) {
                    w.plan.clear();
                    w.stats.repairs += 1;
                }
                w.recovery.stepped(true);
            }
        }
        true
    }

    /// Executes `input` from vertex `from` (at `here`, in lattice `mode`) and records what it
    /// gave: a step refused by the executor is listed as discarded (one that touched
    /// something, or could not be carried out, is banned from that lattice cell; one that
    /// tipped is learnt); an accepted one becomes a new vertex, child of `from`, and teaches
    /// the model. The walk's place is not changed.
    pub(super) fn run_step(
        &mut self,
        w: &mut Walk<S>,
        from: usize,
        mode: usize,
        here: [f64; 3],
        input: usize,
        stop: &dyn Fn() -> Option<Stop>,
    ) -> Ran {
        let expected = self.steps.prediction_of(mode, input).0;
        let tr = Instant::now();
        let done = self.executor.execute(&w.data.vertices[from].state, input, self.settings.dt, &|| stop().is_some());
        w.propagation += tr.elapsed();
        w.rollouts += 1;
        let ban = self.steps.ban_key(here, mode, input);
        let refused = |w: &mut Walk<S>, reason: String| {
            w.data.discarded.push(Discarded { from, input, reason });
            w.stats.discarded += 1;
        };
        match done {
            Execution::Stopped => Ran::Stopped,
            Execution::Failed(reason) => {
                refused(w, reason);
                self.steps.ban(ban);
                Ran::Refused { failed: true }
            }
            Execution::Done { verdict: Verdict::Blocked(reason), .. } => {
                refused(w, reason);
                self.steps.ban(ban);
                Ran::Refused { failed: false }
            }
            Execution::Done { verdict: Verdict::Unfit(reason), observation, .. } => {
                // Tipped or blew up: a property of the input from here, which the model learns.
                refused(w, reason);
                self.steps.learn(mode, input, &observation);
                Ran::Refused { failed: false }
            }
            Execution::Done { verdict: Verdict::Valid, observation, state } => {
                if self.steps.is_loose() && expected.is_some_and(|p| !trusted(&p)) {
                    w.stats.untrusted += 1;
                }
                self.steps.learn(mode, input, &observation);
                let pose = self.executor.pose(&state).array();
                w.data.vertices.push(Vertex { state, parent: Some(from), input: Some(input) });
                Ran::Joined { vertex: w.data.vertices.len() - 1, pose }
            }
        }
    }

    /// How far `pose` (where the step ended) is from where the plan put it, against the
    /// replan tolerances and, on top of them, the step's spread `(position, heading)`.
    fn drift(&self, step: &LatticeStep, pose: [f64; 3], (spread, turn_spread): (f64, f64)) -> Drift {
        let planned = PoseGoal { position: [step.to[0], step.to[1]], heading_deg: step.to[2], ..self.goal };
        let (dp, dh) = planned.errors(pose[0], pose[1], pose[2]);
        let (rd, rh) = (self.settings.model.replan_distance, self.settings.model.replan_heading_deg);
        Drift { drifted: dp > rd || dh > rh, astray: dp > rd + spread || dh > rh + turn_spread }
    }

    /// Moves the rest of `plan` to start from `pose` (where the robot drifted to), each step
    /// the same motion from its new start; `false`, and `plan` untouched, where a moved step
    /// would no longer keep clear of the obstacles, or where the plan ended in the goal region
    /// and the moved one would not (a drift in heading turns the whole rest of the plan, so
    /// the longer it is, the farther its end moves).
    pub fn reanchor(&self, plan: &mut VecDeque<LatticeStep>, pose: [f64; 3]) -> bool {
        let view = self.view(None);
        let mut from = pose;
        let mut moved = Vec::with_capacity(plan.len());
        for s in plan.iter() {
            if !view.step_valid(from, s.mode, &s.primitive) {
                return false;
            }
            let to = apply(from, s.primitive.motion);
            moved.push(LatticeStep { from, to, ..*s });
            from = to;
        }
        let in_goal = |s: Option<&LatticeStep>| s.is_some_and(|s| self.goal.contains(s.to[0], s.to[1], s.to[2]));
        if in_goal(plan.back()) && !in_goal(moved.last()) {
            return false;
        }
        plan.clear();
        plan.extend(moved);
        true
    }
}
