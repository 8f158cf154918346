//! The M-TRAN side of the model planner of [`mtran_rrt::model`]: the motion model of a robot
//! and its input set as the planner's [`mtran_rrt::model::MotionModel`] ([`StanceModel`]:
//! its situations are the settled start and the stances), the physics as its
//! [`StepExecutor`] (a rollout of the input, refused when it touches an obstacle or leaves
//! the bounds, unfit when the robot tips over or the physics blows up), and the scenario's
//! bounds and box obstacles as its [`BoxWorld`].

use super::{BLOCK_RADIUS, MotionModel};
use crate::system::{Node, System};
use mtran_core::params::CoherentParams;
use mtran_rrt::Pose2;
use mtran_rrt::model::{BoxWorld, Execution, Follows, Footprint, Prediction, Rect, StepExecutor, Verdict};
use mtran_sim::{Bounds, Invalid, Obstacle, Rollout, RolloutOptions, SimError};

/// A [`MotionModel`] as the model planner reads it: situation [`super::START_SITUATION`] is the
/// settled start, each other one a stance of the input set, and each input leads to its
/// stance's situation.
#[derive(Clone, Debug, PartialEq)]
pub struct StanceModel {
    /// The model (it learns as the planner executes steps).
    pub model: MotionModel,
    /// Per input, the situation (model context) of its stance.
    next: Vec<usize>,
}

impl StanceModel {
    /// The planner's view of `model` for `inputs` (the set it was built for); `None` if a
    /// stance of `inputs` has no context in the model.
    pub fn new(model: MotionModel, inputs: &[CoherentParams]) -> Option<Self> {
        let next = model.situations_after(inputs)?;
        Some(Self { model, next })
    }
}

impl StanceModel {
    /// The robot at rest in each situation (the start, each stance): the rectangle of its
    /// blocks ([`super::Entry::corners`]) where its steps start, and its height, the least
    /// highest point of any step from there (a lower bound on what it needs overhead). A
    /// situation with no valid step has none.
    pub fn footprints(&self) -> Vec<Footprint> {
        (0..self.model.situations.len()).filter_map(|s| self.footprint(s)).collect()
    }

    /// The robot at rest in `situation` (0: the start, as it settles), as [`Self::footprints`]
    /// has it; `None` where it has no valid step.
    pub fn footprint(&self, situation: usize) -> Option<Footprint> {
        self.footprint_of(situation, |e| &e.corners)
    }

    /// [`Self::footprints`] with each height the one the planner lets the robot pass under
    /// from there: the least highest point, over all its samples, of a step valid in every
    /// sample (an input's held step included where it keeps the robot in that situation).
    /// Where the footprints' own height is a lower bound on what the robot needs overhead,
    /// this is what its walks are allowed: an overhead obstacle whose underside is not above
    /// it (less the planner's margin) closes the way for them. Situations as in
    /// [`Self::footprints`].
    pub fn passing_footprints(&self) -> Vec<Footprint> {
        use mtran_rrt::model::MotionModel as _;
        let held = |s: usize| {
            let entries = (0..self.model.inputs).filter_map(|i| self.predict(s, i, Follows::Other));
            let repeats = (0..self.model.inputs)
                .filter(|&i| self.next[i] == s)
                .filter_map(|i| self.predict(s, i, Follows::Itself));
            entries
                .chain(repeats)
                .filter(|p| p.valid_fraction >= 1.0)
                .map(|p| p.max_height)
                .fold(f64::INFINITY, f64::min)
        };
        (0..self.model.situations.len())
            .filter_map(|s| self.footprint(s).map(|f| Footprint { height: held(s).max(f.height), ..f }))
            .collect()
    }

    /// [`Self::footprints`] with the rectangle of the block *centres* ([`super::Entry::rects`],
    /// to be grown by [`BLOCK_RADIUS`]): the problem generator's footprints.
    pub fn centre_footprints(&self) -> Vec<Footprint> {
        (0..self.model.situations.len()).filter_map(|s| self.centre_footprint(s)).collect()
    }

    /// [`Self::footprint`] with the rectangle of the block centres.
    pub fn centre_footprint(&self, situation: usize) -> Option<Footprint> {
        self.footprint_of(situation, |e| &e.rects)
    }

    fn footprint_of(&self, situation: usize, rects: fn(&super::Entry) -> &Vec<Rect>) -> Option<Footprint> {
        let n = self.model.inputs;
        let entries = (0..n).map(|i| self.model.entry(situation, i)).filter(|e| !rects(e).is_empty());
        let mut rect = None;
        let mut height = f64::INFINITY;
        for e in entries {
            rect.get_or_insert(rects(e)[0]);
            let lowest = e.samples.iter().filter(|x| x.valid).map(|x| x.max_height).fold(f64::INFINITY, f64::min);
            height = height.min(lowest);
        }
        Some(Footprint { rect: rect?, height })
    }
}

impl mtran_rrt::model::MotionModel for StanceModel {
    type Observation = Rollout;

    fn inputs(&self) -> usize {
        self.model.inputs
    }

    fn situations(&self) -> usize {
        self.model.situations.len()
    }

    fn situation_after(&self, input: usize) -> usize {
        self.next[input]
    }

    fn step_duration(&self) -> f64 {
        self.model.dt
    }

    fn predict(&self, situation: usize, input: usize, follows: Follows) -> Option<Prediction> {
        match follows {
            Follows::Itself => self.model.repeats[input].prediction(),
            Follows::Other => self.model.entry(situation, input).prediction(),
        }
    }

    fn swept(&self, situation: usize, input: usize, follows: Follows) -> &[Rect] {
        match follows {
            Follows::Itself => &self.model.repeats[input].corners,
            Follows::Other => &self.model.entry(situation, input).corners,
        }
    }

    fn learn(&mut self, situation: usize, input: usize, follows: Follows, rollout: &Rollout) {
        self.model.learn(situation, input, follows == Follows::Itself, rollout);
    }
}

impl StepExecutor<Node> for System {
    type Observation = Rollout;

    fn execute(&self, from: &Node, input: usize, duration: f64, stop: &dyn Fn() -> bool) -> Execution<Node, Rollout> {
        match self.sim.rollout(&from.state, &self.inputs[input], duration, &RolloutOptions::until(stop)) {
            Err(SimError::Cancelled) => Execution::Stopped,
            Err(e) => Execution::Failed(e.to_string()),
            Ok(r) => {
                let verdict = match r.invalid {
                    None => Verdict::Valid,
                    Some(i @ (Invalid::Collision { .. } | Invalid::OutOfBounds)) => Verdict::Blocked(i.to_string()),
                    Some(i) => Verdict::Unfit(i.to_string()),
                };
                let state = Node { state: r.end.clone(), pose: r.final_pose() };
                Execution::Done { state, observation: r, verdict }
            }
        }
    }

    fn pose(&self, node: &Node) -> Pose2 {
        node.pose
    }
}

/// The planner's world of a scenario: its bounds, its obstacles seen from above
/// ([`Obstacle::footprint`]), and no body radius: the rectangles the planner reads
/// ([`StanceModel::footprints`], the swept ones) hold the blocks' corners already.
pub fn box_world(bounds: &Bounds, obstacles: &[Obstacle]) -> BoxWorld {
    BoxWorld {
        min: bounds.min,
        max: bounds.max,
        obstacles: obstacles.iter().map(Obstacle::footprint).collect(),
        body_radius: 0.0,
    }
}

/// [`box_world`] for rectangles of block centres ([`StanceModel::centre_footprints`]): a
/// body radius of [`BLOCK_RADIUS`].
pub fn centre_world(bounds: &Bounds, obstacles: &[Obstacle]) -> BoxWorld {
    BoxWorld { body_radius: BLOCK_RADIUS, ..box_world(bounds, obstacles) }
}

/// The model planner of `system` on `model` with `settings` (checked).
pub type MtranModelPlanner<'a> = mtran_rrt::model::ModelPlanner<'a, Node, System, StanceModel>;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;
    use crate::model::START_SITUATION;
    use mtran_rrt::lattice::{LatticeStep, apply};
    use std::collections::VecDeque;

    #[test]
    fn a_drifted_plan_is_moved_to_the_physics_pose_only_where_it_keeps_clear() {
        let mut scenario = Scenario::builtin_default();
        scenario.obstacles = vec![Obstacle { center: [6.0, 0.0, 1.5], size: [1.0, 4.0, 3.0], yaw_deg: 0.0 }];
        let system = System::new(scenario).unwrap();
        let model = MotionModel::builtin().unwrap().expect("the shipped model of Table I");
        let planner = system.model_planner(model, system.scenario.planner).unwrap();
        // A step straight ahead from the settled start, at least 0.5 u long.
        let prim = *planner.primitives()[START_SITUATION]
            .iter()
            .find(|p| p.motion[0] > 0.5 && p.motion[1].abs() < 0.2 && p.motion[2].abs() < 5.0)
            .expect("a forward step");
        let planned = |from: [f64; 3]| {
            VecDeque::from([LatticeStep {
                mode: mtran_rrt::model::START_MODE,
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
        // A plan that ends in the goal region (18, 0 within 1.5 u and 30 deg) is moved only
        // where it still ends there: 0.2 u aside it does, 40 deg off it does not.
        let goal = system.scenario.goal;
        let near = [goal.pose.0 - prim.motion[0], goal.pose.1, goal.pose.2];
        let mut plan = planned(near);
        assert!(planner.reanchor(&mut plan, [near[0], near[1] + 0.2, near[2]]));
        let mut plan = planned(near);
        let before = plan.clone();
        assert!(
            !planner.reanchor(&mut plan, [near[0], near[1], near[2] + 40.0]),
            "the moved plan ends off the goal's heading"
        );
        assert_eq!(plan, before);
    }
}
