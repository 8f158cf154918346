//! Problems nobody tuned for: scenario files drawn from seeded distributions of obstacle
//! layouts and goals ([`Family`]), each checked before it is written (a free start, also
//! where a planning seed moves it, a goal region that holds the robot in one of its stances,
//! a way for its narrowest stance from start to goal, and one for its whole footprint, lined
//! up through the openings and turning only where there is room), with the draws rejected
//! and why
//! ([`Generated::rejected`]). Every problem `i` of a set comes from `ChaCha8(seed, stream
//! i)` alone, so a set is the same whatever is drawn or rejected before it, and a held-out
//! set is just other seeds.
//!
//! The families, on the paper's field (bounds `(-6, -12)` to `(24, 12)` u, start `(0, 0, 0)`,
//! goal drawn with `x` in `[12, 20]`, `y` in `[-6, 6]`, heading uniform, within 1.5 u and
//! 30 degrees; obstacles 3 u high unless overhead):
//! - `walls`: one or two walls, 4-12 u long, 0.5-1.5 u thick, any yaw, centred between 4 u
//!   and 4 u short of the goal along the way, up to 5 u off it;
//! - `boxes`: 3-12 boxes, 1-3 u a side, any yaw, scattered over `x` in `[3, goal - 2]`,
//!   `|y| <= 9`;
//! - `corridors`: two parallel walls 6-14 u long along the way, a corridor 3.5-7 u wide
//!   between them, or a wall across the field with a slot 3.5-7 u wide in it;
//! - `gap`: a wall across the whole field (`y` from -12 to 12) between `x` 5 and 15, one gap
//!   3.5-8 u wide at `|y| <= 7`;
//! - `overhead`: a bar or a tunnel across the whole width, 1-7 u deep, underside 1.72-2.6 u
//!   (from just above the lowest crawl, 1.69 u, to above the legged stance at rest,
//!   1.80 u), sometimes with a wall beside it;
//! - `mixed`: two or three features of the others.

use crate::error::ScenarioError;
use crate::model::{MotionModel, StanceModel, centre_world};
use crate::scenario::{GoalSpec, InputSource, Scenario};
use crate::system::{START_JITTER, START_JITTER_DEG, Start, System};
use mtran_rrt::model::{BoxWorld, Disc, Footprint};
use mtran_sim::Obstacle;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::Path;

/// A family of problems (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// One or two walls, any offset and yaw.
    Walls,
    /// 3-12 boxes.
    Boxes,
    /// A corridor or a slot.
    Corridors,
    /// A wall across the field with one gap.
    Gap,
    /// An overhead bar or tunnel.
    Overhead,
    /// Two or three features of the others.
    Mixed,
}

impl Family {
    /// Every family, in order.
    pub const ALL: [Family; 6] =
        [Family::Walls, Family::Boxes, Family::Corridors, Family::Gap, Family::Overhead, Family::Mixed];

    /// Its name: `walls`, `boxes`, `corridors`, `gap`, `overhead`, `mixed`.
    pub fn name(self) -> &'static str {
        match self {
            Family::Walls => "walls",
            Family::Boxes => "boxes",
            Family::Corridors => "corridors",
            Family::Gap => "gap",
            Family::Overhead => "overhead",
            Family::Mixed => "mixed",
        }
    }

    /// The family called `name`; an error lists the names.
    pub fn from_name(name: &str) -> Result<Self, String> {
        Family::ALL.into_iter().find(|f| f.name() == name).ok_or_else(|| {
            let names: Vec<&str> = Family::ALL.iter().map(|f| f.name()).collect();
            format!("unknown family {name:?} (families: {})", names.join(", "))
        })
    }
}

/// Why a draw was not written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Rejection {
    /// The robot touches an obstacle (or leaves the bounds) where it starts.
    StartBlocked,
    /// The robot, at rest where it starts, would touch an obstacle at a start moved by a
    /// planning seed (anywhere within [`START_JITTER`] u and [`START_JITTER_DEG`] degrees).
    SeededStartBlocked,
    /// No pose of the goal region holds the robot in any of its stances.
    GoalBlocked,
    /// No way for the robot's narrowest stance from the start to the goal.
    NoRoute,
    /// No way for the robot's whole footprint (in any of its stances, lined up through the
    /// openings and turning only where there is room) from the start to a pose of the goal
    /// region ([`BoxWorld::has_pose_route`]).
    NoPoseRoute,
}

impl Rejection {
    /// In words.
    pub fn text(self) -> &'static str {
        match self {
            Rejection::StartBlocked => "the start touches an obstacle",
            Rejection::SeededStartBlocked => "the start moved by a seed touches an obstacle",
            Rejection::GoalBlocked => "no pose of the goal region holds the robot",
            Rejection::NoRoute => "no way for the narrowest stance from start to goal",
            Rejection::NoPoseRoute => "no way for the whole footprint, turns included, from start to goal",
        }
    }
}

/// A generated set: the scenarios (as read back from their files), and the draws rejected
/// with why.
#[derive(Clone, Debug)]
pub struct Generated {
    /// The problems, in order.
    pub scenarios: Vec<Scenario>,
    /// Every rejected draw, in order.
    pub rejected: Vec<Rejection>,
}

/// The most draws per problem before giving up on it.
const MAX_DRAWS: usize = 1000;

/// Draws `count` checked problems of `family` from `seed`: problem `i` from
/// `ChaCha8(seed, stream i)`, redrawn from the same stream until it passes the checks.
pub fn generate(family: Family, count: usize, seed: u64) -> Result<Generated, ScenarioError> {
    let shapes = shipped_shapes()?;
    let mut out = Generated { scenarios: Vec::new(), rejected: Vec::new() };
    for i in 0..count {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(i as u64);
        let mut draws = 0;
        loop {
            draws += 1;
            let drawn = draw(family, &mut rng, &format!("{}_{seed}_{i:03}", family.name()));
            // Checked as it will be read back: the file's rounded numbers.
            let s = Scenario::from_ron(&to_ron(&drawn, family, seed), &format!("{}.ron", drawn.name))?;
            match check(&s, &shapes)? {
                None => {
                    out.scenarios.push(s);
                    break;
                }
                Some(why) if draws < MAX_DRAWS => out.rejected.push(why),
                Some(why) => {
                    return Err(ScenarioError::Bench(format!(
                        "family {}: problem {i} still rejected after {MAX_DRAWS} draws ({})",
                        family.name(),
                        why.text()
                    )));
                }
            }
        }
    }
    Ok(out)
}

/// Why `s` fails the checks a generated problem must pass, if it does: a free start (also
/// wherever a planning seed moves it), a goal region that holds the robot in one of the
/// stances of the shipped `table1_evolved` model, a way for the narrowest of them from
/// start to goal, and a way for the robot's whole footprint in its stances from the start
/// pose to a pose of the goal region ([`BoxWorld::has_pose_route`]: a robot 8 u long passes
/// a slot only lined up with it, and turns only where there is room).
pub fn check_problem(s: &Scenario) -> Result<Option<Rejection>, ScenarioError> {
    check(s, &shipped_shapes()?)
}

/// The resting footprints of the shipped `table1_evolved` model (every generated problem
/// plans with that set), as rectangles of block centres grown by the block's radius (the
/// footprint the held-out set was drawn with, kept so that the same seeds draw the same
/// problems): read once per set, not once per draw.
struct Shapes {
    /// Of each stance.
    stances: Vec<Footprint>,
    /// Of the robot as it settles at the start.
    start: Footprint,
}

/// The shipped model's [`Shapes`].
fn shipped_shapes() -> Result<Shapes, ScenarioError> {
    let model = MotionModel::builtin_table1_evolved()?.expect("the shipped table1_evolved model");
    let inputs: Vec<_> = mtran_core::input_set::InputSet::table1_evolved().iter().collect();
    let model = StanceModel::new(model, &inputs).expect("the shipped set's model");
    let start = model.centre_footprint(0).expect("the start has valid steps");
    Ok(Shapes { stances: model.centre_footprints(), start })
}

/// Whether the robot at rest at `start`, moved as far as a planning seed moves it (the
/// jitter disc's centre and 16 points of its rim, each turned by 0 and both extremes of the
/// jitter's turn), stays clear of the obstacles.
fn seeded_start_clear(world: &BoxWorld, start: (f64, f64, f64), footprint: &Footprint) -> bool {
    let rim = (0..16).map(|k| {
        let a = k as f64 * std::f64::consts::TAU / 16.0;
        (START_JITTER * a.cos(), START_JITTER * a.sin())
    });
    std::iter::once((0.0, 0.0)).chain(rim).all(|(dx, dy)| {
        [-START_JITTER_DEG, 0.0, START_JITTER_DEG]
            .iter()
            .all(|dt| world.footprint_blocked([start.0 + dx, start.1 + dy, start.2 + dt], footprint).is_none())
    })
}

/// [`check_problem`] with the robot's `shapes` at hand.
fn check(s: &Scenario, shapes: &Shapes) -> Result<Option<Rejection>, ScenarioError> {
    let footprints = &shapes.stances;
    let system = System::new(s.clone())?;
    if system.start(Start::Scenario).is_err() {
        return Ok(Some(Rejection::StartBlocked));
    }
    let world = centre_world(&s.bounds, &s.obstacles);
    if !seeded_start_clear(&world, s.start, &shapes.start) {
        return Ok(Some(Rejection::SeededStartBlocked));
    }
    if world.goal_fits(&system.goal, footprints).is_err() {
        return Ok(Some(Rejection::GoalBlocked));
    }
    if !route(&world, footprints, [s.start.0, s.start.1], system.goal.position) {
        return Ok(Some(Rejection::NoRoute));
    }
    if !world.has_pose_route(footprints, [s.start.0, s.start.1, s.start.2], (0.0, 0.0), &system.goal) {
        return Ok(Some(Rejection::NoPoseRoute));
    }
    Ok(None)
}

/// Whether the robot's narrowest stance (a disc of half its narrowest width, bodies
/// included) has a way on the route grid from `from` to `to` past the walls and the
/// overhead obstacles lower than that stance.
fn route(world: &BoxWorld, footprints: &[Footprint], from: [f64; 2], to: [f64; 2]) -> bool {
    let narrowest = footprints
        .iter()
        .map(|f| f.disc(world.body_radius))
        .fold(None, |a: Option<Disc>, d| if a.is_some_and(|a| a.radius <= d.radius) { a } else { Some(d) });
    narrowest.is_some_and(|d| world.has_route(&[d], from, 0.0, to, 0.0))
}

/// A wall or box standing on the ground, 3 u high.
fn standing(x: f64, y: f64, sx: f64, sy: f64, yaw_deg: f64) -> Obstacle {
    Obstacle { center: [x, y, 1.5], size: [sx, sy, 3.0], yaw_deg }
}

/// One draw of `family`.
fn draw(family: Family, rng: &mut ChaCha8Rng, name: &str) -> Scenario {
    let goal = [rng.random_range(12.0..=20.0), rng.random_range(-6.0..=6.0), rng.random_range(-180.0..180.0)];
    let mut obstacles = Vec::new();
    match family {
        Family::Mixed => {
            let parts = rng.random_range(2..=3);
            for _ in 0..parts {
                let f = [Family::Walls, Family::Boxes, Family::Corridors, Family::Gap, Family::Overhead]
                    [rng.random_range(0..5)];
                feature(f, rng, goal, &mut obstacles);
            }
        }
        f => feature(f, rng, goal, &mut obstacles),
    }
    let mut s = Scenario::builtin_default();
    s.name = name.to_string();
    s.goal = GoalSpec { pose: (goal[0], goal[1], goal[2]), position_tolerance: 1.5, heading_tolerance_deg: 30.0 };
    s.obstacles = obstacles;
    s.inputs = Some(InputSource::Builtin("table1_evolved".into()));
    s
}

/// Adds one feature of `family` (not `Mixed`) on the way to `goal`.
fn feature(family: Family, rng: &mut ChaCha8Rng, goal: [f64; 3], out: &mut Vec<Obstacle>) {
    let along = |rng: &mut ChaCha8Rng| rng.random_range(4.0..=(goal[0] - 4.0).max(4.5));
    match family {
        Family::Walls => {
            for _ in 0..rng.random_range(1..=2) {
                let (x, y) = (along(rng), rng.random_range(-5.0..=5.0));
                out.push(standing(
                    x,
                    y,
                    rng.random_range(0.5..=1.5),
                    rng.random_range(4.0..=12.0),
                    rng.random_range(0.0..180.0),
                ));
            }
        }
        Family::Boxes => {
            for _ in 0..rng.random_range(3..=12) {
                let (x, y) = (rng.random_range(3.0..=(goal[0] - 2.0)), rng.random_range(-9.0..=9.0));
                let (a, b) = (rng.random_range(1.0..=3.0), rng.random_range(1.0..=3.0));
                out.push(standing(x, y, a, b, rng.random_range(0.0..90.0)));
            }
        }
        Family::Corridors => corridor(rng, goal, out),
        Family::Gap => {
            let x = rng.random_range(5.0..=15.0f64.min(goal[0] - 3.0));
            let (centre, width) = (rng.random_range(-7.0..=7.0), rng.random_range(3.5..=8.0));
            let (lo, hi) = (centre - width / 2.0, centre + width / 2.0);
            let t = rng.random_range(0.5..=1.5);
            out.push(standing(x, (-12.0 + lo) / 2.0, t, lo + 12.0, 0.0));
            out.push(standing(x, (hi + 12.0) / 2.0, t, 12.0 - hi, 0.0));
        }
        Family::Overhead => {
            let (x, depth) = (along(rng), rng.random_range(1.0..=7.0));
            let underside = rng.random_range(1.72..=2.6);
            out.push(Obstacle { center: [x, 0.0, underside + 0.5], size: [depth, 24.0, 1.0], yaw_deg: 0.0 });
            if rng.random_bool(0.3) {
                out.push(standing(
                    x + depth / 2.0 + 2.0,
                    rng.random_range(-6.0..=6.0),
                    1.0,
                    rng.random_range(4.0..=8.0),
                    0.0,
                ));
            }
        }
        Family::Mixed => unreachable!("mixed is made of the others"),
    }
}

/// A corridor of two parallel walls along the way, or a wall across the field with a slot.
fn corridor(rng: &mut ChaCha8Rng, goal: [f64; 3], out: &mut Vec<Obstacle>) {
    let width = rng.random_range(3.5..=7.0);
    let t = rng.random_range(0.5..=1.0);
    if rng.random_bool(0.5) {
        // Along the way from the start to the goal, turned with it.
        let yaw = goal[1].atan2(goal[0]).to_degrees() + rng.random_range(-15.0..=15.0);
        let len = rng.random_range(6.0..=14.0);
        let mid = rng.random_range(0.35..=0.65);
        let (cx, cy) = (goal[0] * mid, goal[1] * mid);
        let (s, c) = yaw.to_radians().sin_cos();
        let off = width / 2.0 + t / 2.0;
        for side in [-1.0, 1.0] {
            out.push(standing(cx - s * off * side, cy + c * off * side, len, t, yaw));
        }
    } else {
        let x = rng.random_range(5.0..=(goal[0] - 3.0).max(5.5));
        let centre = rng.random_range(-6.0..=6.0);
        let (lo, hi) = (centre - width / 2.0, centre + width / 2.0);
        let depth = rng.random_range(0.5..=3.0);
        out.push(standing(x, (-12.0 + lo) / 2.0, depth, lo + 12.0, 0.0));
        out.push(standing(x, (hi + 12.0) / 2.0, depth, 12.0 - hi, 0.0));
    }
}

/// The scenario file of a generated problem, as the shipped ones are written (the planner's
/// and the physics' settings left at their defaults).
pub fn to_ron(s: &Scenario, family: Family, seed: u64) -> String {
    let (gx, gy, gh) = s.goal.pose;
    let obstacles: Vec<String> = s
        .obstacles
        .iter()
        .map(|o| {
            format!(
                "        (center: ({:.3}, {:.3}, {:.3}), size: ({:.3}, {:.3}, {:.3}), yaw_deg: {:.2}),",
                o.center[0], o.center[1], o.center[2], o.size[0], o.size[1], o.size[2], o.yaw_deg
            )
        })
        .collect();
    format!(
        "// Generated by mtran's `generate`: family {family}, seed {seed}. Checked: the start is free, a pose\n\
         // of the goal region holds the robot, and its narrowest stance has a way from start to goal,\n\
         // its whole footprint too (lined up through openings, turning only where there is room).\n\
         Scenario(\n    name: \"{name}\",\n    robot: Builtin(\"nine_module\"),\n    \
         bounds: (min: ({:?}, {:?}), max: ({:?}, {:?})),\n    start: ({:?}, {:?}, {:?}),\n    \
         goal: (pose: ({gx:.3}, {gy:.3}, {gh:.2}), position_tolerance: {:?}, heading_tolerance_deg: {:?}),\n    \
         obstacles: [\n{}\n    ],\n    inputs: Builtin(\"table1_evolved\"),\n)\n",
        s.bounds.min[0],
        s.bounds.min[1],
        s.bounds.max[0],
        s.bounds.max[1],
        s.start.0,
        s.start.1,
        s.start.2,
        s.goal.position_tolerance,
        s.goal.heading_tolerance_deg,
        obstacles.join("\n"),
        family = family.name(),
        name = s.name,
    )
}

/// Writes `set` into `dir` as `<name>.ron` ([`to_ron`]).
pub fn write(set: &Generated, family: Family, seed: u64, dir: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    for s in &set.scenarios {
        std::fs::write(dir.join(format!("{}.ron", s.name)), to_ron(s, family, seed))?;
    }
    Ok(())
}
