//! When a search runs out short of the goal: the recovery's state (how many searches in a
//! row ran out, how many steps in a row were discarded, the waypoint headed for) and the
//! replan that reads it. After more than `max_unreached` searches in a row have run out, the
//! walk heads for a waypoint along the grid's shortest way instead (`waypoint_ahead`, or half
//! as far where that cannot be reached); where nothing leads on, it gives up (the parameters
//! of [`crate::settings::ModelSettings`]).

use super::heuristic::{CostGrid, GRID_CLEARANCE};
use super::planner::{ModelPlanner, Walk};
use super::roles::{MotionModel, StepExecutor};
use super::search::{View, search_to};
use crate::lattice::LatticeResult;
use crate::roles::Stop;
use crate::se2::PoseGoal;
use crate::settings::ModelSettings;

/// A waypoint headed for, with the grid that prices the way to it.
pub(super) struct Waypoint {
    goal: PoseGoal,
    grid: CostGrid,
}

/// The recovery's state.
pub(super) struct Recovery {
    /// Searches in a row that ran out short of the goal, and how many may.
    unreached: usize,
    max_unreached: usize,
    /// Steps discarded in a row, and how many do not count toward `max_unreached`.
    escaping: usize,
    max_escapes: usize,
    /// The waypoint the walk is heading for.
    waypoint: Option<Waypoint>,
    /// Whether it has had to head for one: from then on, every search that runs out short of
    /// the goal is followed by one.
    astray: bool,
    /// Whether a search has needed `narrow_margin`: from then on, every search keeps it.
    pub(super) narrow: bool,
}

impl Recovery {
    /// A recovery with nothing to recover from yet, with the limits of `settings`.
    pub(super) fn new(settings: &ModelSettings) -> Self {
        Recovery {
            unreached: 0,
            max_unreached: settings.max_unreached,
            escaping: 0,
            max_escapes: settings.max_escapes,
            waypoint: None,
            astray: false,
            narrow: false,
        }
    }

    /// Starts over at another vertex (after a step back), keeping only whether the
    /// searches keep `narrow_margin`.
    pub(super) fn restart(&mut self) {
        (self.unreached, self.escaping, self.waypoint, self.astray) = (0, 0, None, false);
    }

    /// Records an executed step: it joined the path, or it was discarded.
    pub(super) fn stepped(&mut self, joined: bool) {
        self.escaping = if joined { 0 } else { self.escaping + 1 };
    }

    /// Records a search's outcome toward the goal or a waypoint.
    fn searched(&mut self, reached: bool, toward_waypoint: bool) {
        self.unreached = if reached {
            0
        } else if (1..=self.max_escapes).contains(&self.escaping) {
            // The last step was discarded and banned: the search has one way fewer.
            self.unreached
        } else {
            self.unreached + 1
        };
        if !reached && toward_waypoint {
            self.waypoint = None;
        }
    }

    /// Whether more steps in a row than `max_escapes` were refused where the walk stands: a
    /// place the model's checks let it plan from but physics lets nothing leave (say at the
    /// bounds' edge, where every step carries the reference out midway), so that the walk
    /// had better step back from it.
    pub(super) fn cornered(&self) -> bool {
        self.escaping > self.max_escapes
    }

    /// Whether a search for the goal that ran out should be followed by one for a waypoint.
    fn wants_waypoint(&self) -> bool {
        self.astray || self.unreached > self.max_unreached
    }

    /// Whether searches have run out too often to go on.
    fn exhausted(&self) -> bool {
        self.unreached > self.max_unreached
    }
}

/// What a replan came to.
pub(super) enum Replan {
    /// The plan holds the path of the search.
    Planned,
    /// `stop()` ended the search.
    Stopped,
    /// No search leads anywhere the model trusts.
    Exhausted,
}

impl<S, E, M> ModelPlanner<'_, S, E, M>
where
    E: StepExecutor<S>,
    M: MotionModel<Observation = E::Observation>,
{
    /// One search from the walk's place for `target`, priced by `grid` (the goal's, or a
    /// waypoint's: `toward_waypoint`).
    #[allow(clippy::too_many_arguments)]
    fn search(
        &self,
        w: &mut Walk<S>,
        here: [f64; 3],
        target: &PoseGoal,
        grid: Option<&CostGrid>,
        toward_waypoint: bool,
        stop: &dyn Fn() -> bool,
    ) -> LatticeResult {
        let lattice = *self.steps.lattice();
        let (stats, explored) = (&mut w.stats, &mut w.explored);
        let after_refusal = w.recovery.escaping > 0;
        let narrow = self.settings.model.narrow_margin;
        // The heading-aware grid prices the way to the goal only (a waypoint's heading is free).
        let pose = if toward_waypoint { None } else { self.pose_grid.as_ref() };
        let base = || View { pose, ..self.view(grid) };
        let narrow_view = || View { margin: narrow, ..base() };
        let view = if w.recovery.narrow { narrow_view() } else { base() };
        let r = search_to(view, here, w.mode, target, toward_waypoint, after_refusal, &lattice, stop, stats, explored);
        if r.reached || r.stopped || w.recovery.narrow || narrow >= self.settings.model.margin {
            return r;
        }
        // Perhaps a passage narrower than the robot's swept width plus twice the margin: tried
        // again closer to the walls, and kept so from then on (physics confirms every step).
        let again = search_to(
            narrow_view(),
            here,
            w.mode,
            target,
            toward_waypoint,
            after_refusal,
            &lattice,
            stop,
            stats,
            explored,
        );
        if again.path.is_empty() && !again.stopped {
            return r;
        }
        w.recovery.narrow = true;
        again
    }

    /// Searches from `here` for the goal (or the waypoint the walk is heading for) and puts
    /// the path found into `w.plan`; after searches that ran out, heads for a waypoint or
    /// gives up (see the [module docs](self)).
    pub(super) fn replan(
        &mut self,
        w: &mut Walk<S>,
        here: [f64; 3],
        aim: &PoseGoal,
        stop: &dyn Fn() -> Option<Stop>,
    ) -> Replan {
        let stop_search = || stop().is_some();
        self.steps.refresh_limits();
        if w.recovery.waypoint.as_ref().is_some_and(|p| p.goal.contains(here[0], here[1], here[2])) {
            w.recovery.waypoint = None;
        }
        let waypoint = w.recovery.waypoint.take();
        let toward = waypoint.is_some();
        let mut r = match &waypoint {
            Some(p) => self.search(w, here, &p.goal, Some(&p.grid), true, &stop_search),
            None => self.search(w, here, aim, self.goal_grid.as_ref(), false, &stop_search),
        };
        w.recovery.waypoint = waypoint;
        if r.stopped {
            return Replan::Stopped;
        }
        w.recovery.searched(r.reached, toward);
        if !r.reached && !toward && w.recovery.wants_waypoint() {
            // Going to the nearest state found has not led to the goal: head for a waypoint
            // along the grid's shortest way instead (any heading), and search for the goal
            // again from there.
            let ahead0 = self.settings.model.waypoint_ahead;
            for ahead in [ahead0, ahead0 / 2.0] {
                let Some(target) = self.waypoint(here, aim, ahead) else { break };
                let rw = self.search(w, here, &target.goal, Some(&target.grid), true, &stop_search);
                if rw.stopped {
                    return Replan::Stopped;
                }
                if rw.reached {
                    r = rw;
                    let rec = &mut w.recovery;
                    (rec.waypoint, rec.unreached, rec.astray) = (Some(target), 0, true);
                    w.stats.waypoints += 1;
                    break;
                }
            }
        }
        if r.path.is_empty() || w.recovery.exhausted() {
            return Replan::Exhausted;
        }
        w.plan.extend(r.path);
        Replan::Planned
    }

    /// The waypoint `ahead` along the shortest way from `here` to `aim` (on the grid that
    /// keeps `route_clearance` from walls where `here` has a way on it, else on the
    /// heuristic's own), with any heading and its grid; `None` where there is no way or the
    /// waypoint would be where the robot already is.
    fn waypoint(&mut self, here: [f64; 3], aim: &PoseGoal, ahead: f64) -> Option<Waypoint> {
        if self.route.is_none() {
            self.route = Some(self.grid_to(aim, self.settings.model.route_clearance));
        }
        let w = self.route.as_ref().and_then(|g| g.ahead(here[0], here[1], ahead));
        let w = w.or_else(|| self.goal_grid.as_ref().and_then(|g| g.ahead(here[0], here[1], ahead)))?;
        let tolerance = self.settings.model.waypoint_tolerance;
        if (w[0] - here[0]).hypot(w[1] - here[1]) <= tolerance {
            return None;
        }
        let goal =
            PoseGoal { position: w, heading_deg: 0.0, position_tolerance: tolerance, heading_tolerance_deg: 180.0 };
        Some(Waypoint { grid: self.grid_to(&goal, GRID_CLEARANCE), goal })
    }
}
