//! Where a plan changes shape: the ground a change sweeps ([`Sweep`], found by making the
//! change once in free space) and the places where it fits on the way ([`switches`]).

use super::change::{ChangeError, change_shape};
use crate::error::ScenarioError;
use crate::overrides::Overrides;
use crate::reconfig::{SearchSettings, Sequence};
use crate::system::System;
use mtran_core::robot::Robot;
use mtran_rrt::PoseGoal;
use mtran_rrt::model::{BoxWorld, Disc, HEIGHT_MARGIN};
use mtran_sim::{Pose2, Rollout, RolloutOptions, SimConfig, Simulator};

/// How far the robot may be from the planned place of a change, u (the locomotion before it
/// ends within this of it), and how far its heading may be, degrees.
pub const SWITCH_POSITION_TOLERANCE: f64 = 1.0;

/// See [`SWITCH_POSITION_TOLERANCE`].
pub const SWITCH_HEADING_TOLERANCE_DEG: f64 = 30.0;

/// How far every block of a change keeps from the walls beyond its own half width, u, and
/// under an overhead obstacle.
pub const SWEEP_MARGIN: f64 = 0.25;

/// Half the width of a block, u.
const BLOCK_HALF: f64 = 0.5;

/// The ground a change of shape sweeps, seen from where it starts.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// Block centres `[forward, left, height]` (u), in the frame of the robot's pose where the
    /// change starts, at every snapshot of every rollout of the change.
    pub points: Vec<[f64; 3]>,
    /// The sequence of motions found (each planned again from where the robot is when used).
    pub sequence: Sequence,
    /// Simulated seconds the change took in free space.
    pub seconds: f64,
    /// Seconds the search of its sequence took (each plan reuses the sequence).
    pub search_seconds: f64,
}

/// The change from `from` into `to` made once on flat ground with nothing around (settled at
/// the origin), and the ground it swept.
pub fn sweep_of(
    from: &Robot,
    to: &Robot,
    physics: SimConfig,
    settings: &SearchSettings,
    stop: Option<&dyn Fn() -> bool>,
) -> Result<Sweep, ChangeError> {
    let a = Simulator::new(from.clone(), physics, vec![], None)?;
    let b = Simulator::new(to.clone(), physics, vec![], None)?;
    let s0 = a.initial_state(Pose2::new(0.0, 0.0, 0.0))?;
    let settled = a.rollout(&s0, &a.robot().hold_params(), 1.0, &RolloutOptions { stop, ..Default::default() })?;
    let (at, start) = (settled.final_pose(), settled.end);
    let change = change_shape(&a, &start, &b, None, settings, None, stop)?;
    let rollouts: Vec<&Rollout> = std::iter::once(&change.prepare)
        .chain(change.motions.iter().map(|m| &m.rollout))
        .chain([&change.assemble])
        .collect();
    let mut points = Vec::new();
    for r in rollouts {
        for f in &r.frames {
            for b in &f.blocks {
                let [u, v] = at.to_local(b[0], b[1]);
                points.push([u, v, b[2]]);
            }
        }
    }
    Ok(Sweep { points, seconds: change.seconds(), search_seconds: change.search_seconds, sequence: change.sequence })
}

/// A place to change shape: the goal of the locomotion before the change.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Switch {
    /// Where, `(x, y, heading)`: u, u, degrees.
    pub pose: (f64, f64, f64),
    /// Whether it is the start itself (no locomotion before the change).
    pub at_start: bool,
}

impl Switch {
    /// The goal region of the locomotion before the change.
    pub fn goal(&self) -> PoseGoal {
        PoseGoal {
            position: [self.pose.0, self.pose.1],
            heading_deg: self.pose.2,
            position_tolerance: SWITCH_POSITION_TOLERANCE,
            heading_tolerance_deg: SWITCH_HEADING_TOLERANCE_DEG,
        }
    }
}

impl Sweep {
    /// Whether the change, started anywhere within `slack` u of `(x, y)` at any heading
    /// within `spread` degrees of `heading`, keeps every block inside the bounds, clear of
    /// the walls and under the overhead obstacles it passes under ([`SWEEP_MARGIN`]).
    pub fn fits(&self, world: &BoxWorld, x: f64, y: f64, heading: f64, spread: f64, slack: f64) -> bool {
        let clear = BLOCK_HALF + SWEEP_MARGIN + slack;
        let turns = (spread / 5.0).ceil().max(0.0) as i64;
        (-turns..=turns).all(|k| {
            let pose = Pose2::new(x, y, heading + if turns == 0 { 0.0 } else { spread * k as f64 / turns as f64 });
            self.points.iter().all(|p| {
                let [wx, wy] = pose.to_world([p[0], p[1]]);
                let inside = wx - clear >= world.min[0]
                    && wx + clear <= world.max[0]
                    && wy - clear >= world.min[1]
                    && wy + clear <= world.max[1];
                inside
                    && world.obstacles.iter().all(|o| {
                        (o.is_overhead() && o.underside > p[2] + BLOCK_HALF + SWEEP_MARGIN)
                            || o.footprint_distance(wx, wy) > clear
                    })
            })
        })
    }
}

/// The discs of `system`'s stances that the places of a change are picked on
/// ([`switches`]): each at the height the planner lets the stance pass under
/// ([`System::stance_footprints`]) plus the planner's height margin, so that a structure
/// whose lowest step clears a tunnel by less than the margin is not routed under it.
pub fn route_discs(system: &System, overrides: &Overrides) -> Result<Vec<Disc>, ScenarioError> {
    let footprints = system.stance_footprints(overrides)?;
    Ok(footprints.into_iter().map(|(_, d)| Disc { height: d.height + HEIGHT_MARGIN, ..d }).collect())
}

/// The places to change shape on the way from `start` to `goal`: at the start itself, if
/// the change fits there, or else the place the structure before (`before`, its discs)
/// reaches nearest the start where the change fits; and the one from which the structure
/// after (`after`) has the shortest way to the goal. Each is a cell both structures' ways
/// reach (the first from the start, the second to the goal), the change fitting there
/// within the switch tolerances ([`SWITCH_POSITION_TOLERANCE`],
/// [`SWITCH_HEADING_TOLERANCE_DEG`]) at the heading nearest the bearing from the start (10
/// deg steps). Duplicates are dropped; in that order.
pub fn switches(
    world: &BoxWorld,
    before: &[Disc],
    after: &[Disc],
    sweep: &Sweep,
    start: Pose2,
    start_radius: f64,
    goal: &PoseGoal,
) -> Vec<Switch> {
    let mut out = Vec::new();
    let (jitter, slack) = (crate::system::START_JITTER_DEG, crate::system::START_JITTER);
    if sweep.fits(world, start.x, start.y, start.theta_deg, jitter, slack) {
        out.push(Switch { pose: (start.x, start.y, start.theta_deg), at_start: true });
    }
    let from = world.route_field(before, [start.x, start.y], start_radius);
    let to = world.route_field(after, goal.position, goal.position_tolerance);
    let mut cells: Vec<([f64; 2], u32, u32)> =
        from.reached().filter_map(|(p, a)| to.steps_to(p, 0.0).map(|b| (p, a, b))).collect();
    let place = |cells: &[([f64; 2], u32, u32)]| {
        cells.iter().find_map(|&(p, _, _)| {
            let bearing = (p[1] - start.y).atan2(p[0] - start.x).to_degrees();
            let mut headings: Vec<f64> = (0..36).map(|k| -180.0 + 10.0 * k as f64).collect();
            let off = |h: f64| (h - bearing + 540.0).rem_euclid(360.0) - 180.0;
            headings.sort_by(|a, b| off(*a).abs().total_cmp(&off(*b).abs()));
            let (spread, slack) = (SWITCH_HEADING_TOLERANCE_DEG, SWITCH_POSITION_TOLERANCE);
            let h = headings.into_iter().find(|&h| sweep.fits(world, p[0], p[1], h, spread, slack))?;
            Some(Switch { pose: (p[0], p[1], h), at_start: false })
        })
    };
    if out.is_empty() {
        cells.sort_by_key(|c| (c.1, c.2));
        out.extend(place(&cells));
    }
    cells.sort_by_key(|c| (c.2, c.1));
    if let Some(s) = place(&cells) {
        let far = |o: &Switch| (o.pose.0 - s.pose.0).hypot(o.pose.1 - s.pose.1) > SWITCH_POSITION_TOLERANCE;
        if out.iter().all(far) {
            out.push(s);
        }
    }
    out
}
