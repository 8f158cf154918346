//! The one place a planner is chosen ([`System::planner`]): the paper's RRT over the physics
//! ([`RrtPlanner`]) or the model planner of [`mtran_rrt::model`] over the M-TRAN motion model
//! ([`System::model_planner`]); and [`System::run`], which plans with it and replays the path.
//! Everything after the choice reads the planner's [`Planner`] answers, not its kind.

use crate::error::ScenarioError;
use crate::label::StanceLabel;
use crate::model::{BuildProgress, MotionModel, MtranModelPlanner, StanceModel, box_world};
use crate::overrides::Overrides;
use crate::report::PlanRun;
use crate::system::{Node, System};
use mtran_core::params::CoherentParams;
use mtran_rrt::model::ModelPlanner;
use mtran_rrt::{
    Events, Planned, Planner, PlannerKind, PlannerSettings, Progress, Rrt, Se2Goal, Se2Space, Termination,
};
use std::time::Instant;

/// How far from the scenario's start the way of [`System::model_planner`]'s route check may
/// begin, u: a start beside a wall leaves it by turning, which the check's discs do not see,
/// and a seed moves the start by up to half a unit. Fixed: it is the model planner's own
/// reach for the same question on its heuristic's grid.
pub(crate) const START_CLEARING: f64 = 1.5;

/// The paper's kinodynamic RRT ([`Rrt`]) over `system`'s physics: states are [`Node`]s, a
/// propagation is a rollout that stops within one physics step of the termination's deadline
/// or cancel flag, and the input model's label is [`StanceLabel`].
pub struct RrtPlanner<'a> {
    /// The system planned in.
    pub system: &'a System,
    /// The settings (checked).
    pub settings: PlannerSettings,
}

impl Planner<Node> for RrtPlanner<'_> {
    fn name(&self) -> &'static str {
        "RRT"
    }

    fn solve(&mut self, start: Node, termination: &Termination, events: &mut Events<'_>) -> Planned<Node> {
        let sys = self.system;
        let pose = |n: &Node| (n.pose.x, n.pose.y, n.pose.theta_deg);
        let space = Se2Space::new(sys.space, pose);
        let goal = Se2Goal::new(sys.goal, &sys.space, pose);
        let t0 = Instant::now();
        let stop = || termination.interrupted(t0).is_some();
        let propagate = |n: &Node, u: &CoherentParams, dt: f64| sys.propagate(n, u, dt, Some(&stop));
        let label = StanceLabel::new(sys, &start);
        let mut rrt = Rrt::new(&space, &sys.inputs, &propagate, &goal).context(&label).settings(self.settings);
        Planner::solve(&mut rrt, start, termination, events)
    }
}

impl System {
    /// The model planner of this system on `model` with `settings` (checked): the model as
    /// [`StanceModel`], the physics as its executor, the scenario's bounds and obstacles as
    /// its world. An error if the model has no context for a stance of the input set.
    pub fn model_planner(
        &self,
        model: MotionModel,
        settings: PlannerSettings,
    ) -> Result<MtranModelPlanner<'_>, ScenarioError> {
        let key = model.key;
        let model = StanceModel::new(model, &self.inputs).ok_or(crate::model::ModelError::Missing(key))?;
        let world = box_world(&self.scenario.bounds, &self.scenario.obstacles);
        let footprints = model.footprints();
        if let Err(b) = world.goal_fits(&self.goal, &footprints) {
            let (g, o) = (&self.goal, &self.scenario.obstacles[b.obstacle]);
            return Err(ScenarioError::UnreachableGoal {
                x: g.position[0],
                y: g.position[1],
                tolerance: g.position_tolerance,
                heading_tolerance: g.heading_tolerance_deg,
                stances: footprints.len(),
                poses: b.poses,
                obstacle: b.obstacle,
                cx: o.center[0],
                cy: o.center[1],
                sx: o.size[0],
                sy: o.size[1],
            });
        }
        let discs: Vec<_> = footprints.iter().map(|f| f.disc(0.0)).collect();
        let from = [self.scenario.start.0, self.scenario.start.1];
        let g = &self.goal;
        if !discs.is_empty() && !world.has_route(&discs, from, START_CLEARING, g.position, g.position_tolerance) {
            let narrowest = discs.iter().map(|d| d.radius).fold(f64::INFINITY, f64::min);
            return Err(ScenarioError::NoRoute { width: 2.0 * narrowest, stances: footprints.len() });
        }
        let start = [self.scenario.start.0, self.scenario.start.1, self.scenario.start.2];
        if !footprints.is_empty()
            && !world.has_pose_route(&footprints, start, (START_CLEARING, crate::system::START_JITTER_DEG), g)
        {
            let size =
                |f: &mtran_rrt::model::Footprint| ((f.rect[1] - f.rect[0]) as f64, (f.rect[3] - f.rect[2]) as f64);
            let (length, width) =
                footprints.iter().map(size).fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a });
            return Err(ScenarioError::NoPoseRoute {
                length,
                width,
                stances: footprints.len(),
                cell: world.pose_route_cell(),
                bin: mtran_rrt::model::POSE_ROUTE_BIN_DEG,
            });
        }
        Ok(ModelPlanner::new(self, model, world, self.goal, settings))
    }

    /// The planner `settings.kind` names: the one place the choice is made. The model
    /// planner's motion model is found (or built, within the deadline of a run started at
    /// `t0`, `build` following the build) by [`System::motion_model`].
    pub fn planner(
        &self,
        settings: &PlannerSettings,
        overrides: &Overrides,
        t0: Instant,
        build: &(dyn Fn(BuildProgress) + Sync),
    ) -> Result<Box<dyn Planner<Node> + '_>, ScenarioError> {
        Ok(match settings.kind {
            PlannerKind::Rrt => Box::new(RrtPlanner { system: self, settings: *settings }),
            PlannerKind::Model => {
                let model = self.motion_model(overrides, Some(settings.deadline(t0)), build)?;
                Box::new(self.model_planner(model, *settings)?)
            }
        })
    }

    /// Plans from `start` (see [`System::start`]) with `overrides` and the planner the
    /// settings name, and replays the path (to its end unless `overrides.cancel_replay` is
    /// set). Where the planner's path only grows ([`Planner::path_only_grows`]) and a second
    /// thread is allowed, the replay re-simulates each step while the next is planned.
    pub fn run(
        &self,
        start: Node,
        overrides: &Overrides,
        progress: &mut (dyn FnMut(&Progress) + Send),
    ) -> Result<PlanRun, ScenarioError> {
        let t0 = Instant::now();
        let settings = self.settings(overrides)?;
        let planner = self.planner(&settings, overrides, t0, &|_| {})?;
        Ok(self.run_with(planner, start, settings, overrides, t0, progress))
    }

    /// [`System::run`] with a planner made by [`System::planner`] from `settings` (checked:
    /// [`System::settings`]) for a run that started at `t0` (its time limit counts from
    /// then, a model build included).
    pub fn run_with(
        &self,
        mut planner: Box<dyn Planner<Node> + '_>,
        start: Node,
        settings: PlannerSettings,
        overrides: &Overrides,
        t0: Instant,
        progress: &mut (dyn FnMut(&Progress) + Send),
    ) -> PlanRun {
        let term = self.termination(&settings, overrides, t0);
        let mut streamed = None;
        let planned = if planner.path_only_grows() && settings.termination.threads != 1 {
            let (tx, rx) = std::sync::mpsc::channel::<usize>();
            std::thread::scope(|scope| {
                let (start, cancel) = (&start, overrides.cancel_replay.as_deref());
                let replayer = scope.spawn(move || {
                    let mut seen = Vec::new();
                    let r = self.replay(start, rx.iter().inspect(|&i| seen.push(i)), cancel);
                    (r, seen)
                });
                let mut send = |i| {
                    let _ = tx.send(i);
                };
                let out = planner.solve(start.clone(), &term, &mut Events { progress, on_step: Some(&mut send) });
                drop(tx);
                streamed = replayer.join().ok();
                out
            })
        } else {
            planner.solve(start.clone(), &term, &mut Events::progress(progress))
        };
        let Planned { solution, data } = planned;
        let inputs = PlanRun::inputs_along(&solution, &data);
        let replay = match streamed {
            Some((replay, seen)) if seen == inputs => replay,
            _ => self.replay(&start, inputs.iter().copied(), overrides.cancel_replay.as_deref()),
        };
        let wall_seconds = t0.elapsed().as_secs_f64();
        let planner = planner.name();
        PlanRun { start, solution, data, replay, seed: settings.termination.seed, settings, wall_seconds, planner }
    }
}

impl System {
    /// The footprints of the stances of this system's motion model (found as
    /// [`System::motion_model`] finds it, never built here), each at the height the planner
    /// lets it pass under ([`StanceModel::passing_footprints`]), with its disc of the route
    /// check ([`mtran_rrt::model::Footprint::disc`]): where a change of shape may be planned.
    pub fn stance_footprints(
        &self,
        overrides: &Overrides,
    ) -> Result<Vec<(mtran_rrt::model::Footprint, mtran_rrt::model::Disc)>, ScenarioError> {
        let plain = Overrides { build_model: false, ..overrides.clone() };
        let model = self.motion_model(&plain, None, &|_| {})?;
        let key = model.key;
        let model = StanceModel::new(model, &self.inputs).ok_or(crate::model::ModelError::Missing(key))?;
        Ok(model.passing_footprints().into_iter().map(|f| (f, f.disc(0.0))).collect())
    }
}
