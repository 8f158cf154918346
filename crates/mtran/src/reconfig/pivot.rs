//! [`plan_motion`] and [`plan_pivot_until`]: one module carries its free block, and the
//! modules bonded beyond it, to a site, in its joint space, then in physics.

use super::statics::{gravity_torque, stands};
use mtran_core::robot::{Alignment, Block, Bond, BondChange, BondTolerance, Connector, Robot, block_frame};
use mtran_rrt::joint_grid::{self, GridError, JointGrid};
use mtran_sim::{Invalid, JointPath, Rollout, RolloutOptions, SimError, SimState, Simulator};
use nalgebra::Isometry3;
use std::collections::HashMap;
use thiserror::Error;

/// How a motion is planned and run.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionSettings {
    /// The joints' speed along the path, deg/s.
    pub joint_speed_deg_s: f64,
    /// The grid step of the joint-space search, degrees.
    pub grid_step_deg: f64,
    /// The spacing at which the path's configurations are checked, degrees.
    pub check_step_deg: f64,
    /// The most grid points the search may expand.
    pub max_expansions: usize,
    /// How long the motion holds its last angles for the faces to latch, s.
    pub hold_s: f64,
    /// The share of the motors' stall torque ([`mtran_sim::MotorConfig::max_torque`]) that
    /// gravity on what a joint carries may take, held still, anywhere along the path (the rest
    /// is left to accelerate it and to track the path). Measured by the example `group_lift`
    /// (a joint lifting two modules a quarter turn in 2 s): on target to 0.0 deg up to 0.7 of
    /// the stall torque, 0.2 deg behind at 0.9, unable at 1.1.
    pub torque_share: f64,
    /// Also record every body's pose along each motion at this rate, Hz
    /// ([`RolloutOptions::record_hz`]; the motion is the same with or without).
    pub record_hz: Option<f64>,
}

impl Default for MotionSettings {
    /// 45 deg/s (a quarter turn in 2 s), a 5 deg grid checked every degree, 20,000
    /// expansions, 1 s of hold, 0.7 of the stall torque for gravity, nothing recorded.
    fn default() -> Self {
        Self {
            joint_speed_deg_s: 45.0,
            grid_step_deg: 5.0,
            check_step_deg: 1.0,
            max_expansions: 20_000,
            hold_s: 1.0,
            torque_share: 0.7,
            record_hz: None,
        }
    }
}

/// A pivot: `module` holds still by its block `held` and turns its two joints, carrying its
/// other block and every module bonded beyond that block (a group), until a face of what it
/// carries meets a free face of the rest of the robot (`site`, either face first); at the
/// latch the bonds `release` are released, at the same physics step.
#[derive(Clone, Debug, PartialEq)]
pub struct Pivot {
    /// The module that turns its joints.
    pub module: String,
    /// Its block that holds still.
    pub held: Block,
    /// The bond made: a face of the carried part, a free face of the rest.
    pub site: Bond,
    /// The bonds released at the latch: as many as are made (one), so that the robot, one
    /// piece, has no more loops than before.
    pub release: Vec<Bond>,
    /// The module's physical joint angles (block A, block B, degrees) the site was planned at,
    /// if it was: of the angles that put the face on the site, those within 10 deg of these
    /// are taken (a side face turns about its own normal with the free block's joint, so
    /// several angles align it, each carrying a group another way). `None`: the aligned angles
    /// nearest the start.
    pub angles: Option<[f64; 2]>,
}

/// A reconfiguration motion, planned and confirmed in physics.
#[derive(Clone, Debug)]
pub struct Motion {
    /// The module that moved.
    pub module: String,
    /// The modules it carried with its free block (none: the module moved alone).
    pub carried: Vec<String>,
    /// The bonds made and released.
    pub change: BondChange,
    /// The joint path followed (every actuator; the others held).
    pub path: JointPath,
    /// The planner of the joint path.
    pub planner: &'static str,
    /// The moving module's two physical joint angles (block A, block B) at each waypoint,
    /// degrees.
    pub waypoints: Vec<[f64; 2]>,
    /// Grid points the joint-space search expanded.
    pub expanded: usize,
    /// The physics rollout of the motion; its end state is in the new structure.
    pub rollout: Rollout,
}

/// Why a motion could not be planned or was not confirmed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MotionError {
    /// The robot has no module of that name.
    #[error("the robot has no module `{0}`")]
    UnknownModule(String),
    /// The module is not attached by exactly one of its blocks.
    #[error("module `{module}` is attached by {attached}: a motion moves a module attached by one block")]
    NotAttachedByOneBlock {
        /// The module.
        module: String,
        /// What it is attached by.
        attached: String,
    },
    /// The site does not name a face of the carried part and a free face of the rest.
    #[error("site {site}: {why}")]
    BadSite {
        /// The site.
        site: String,
        /// What is wrong.
        why: String,
    },
    /// The bonds to release would not leave the robot one tree.
    #[error("releasing {release} at site {site}: {why}")]
    BadRelease {
        /// The site.
        site: String,
        /// The bonds to release.
        release: String,
        /// What is wrong.
        why: String,
    },
    /// No joint angles put the carried face on the site.
    #[error("site {site} is out of reach: the nearest the face comes is {closest:.2} u")]
    Unreachable {
        /// The site.
        site: String,
        /// The smallest distance between the faces over the joints' range, u.
        closest: f64,
    },
    /// No joint path keeps the moving blocks clear (and within the torque).
    #[error("no clear joint path to site {site}: {source}")]
    NoPath {
        /// The site.
        site: String,
        /// Why the search failed.
        source: GridError,
    },
    /// The simulation could not run.
    #[error(transparent)]
    Physics(#[from] SimError),
    /// The motion ran in physics but did not do what it was planned to.
    #[error("the motion to site {site} was not confirmed in physics: {why}")]
    NotConfirmed {
        /// The site.
        site: String,
        /// What happened.
        why: String,
    },
}

/// Plans and runs the motion that carries the free block of `module` (attached by its other
/// block only) to `site`: a bond between a face of the free block and a free face of another
/// module, made at the end, the bonds of the attached block released at the same step.
pub fn plan_motion(
    sim: &Simulator,
    state: &SimState,
    module: &str,
    site: &Bond,
    settings: &MotionSettings,
) -> Result<Motion, MotionError> {
    plan_motion_until(sim, state, module, site, settings, None)
}

/// [`plan_motion`] that gives up with [`SimError::Cancelled`] at the first physics step at
/// which `stop()` is true (a cancel flag, a deadline).
pub fn plan_motion_until(
    sim: &Simulator,
    state: &SimState,
    module: &str,
    site: &Bond,
    settings: &MotionSettings,
    stop: Option<&dyn Fn() -> bool>,
) -> Result<Motion, MotionError> {
    let robot = sim.robot_of(state)?;
    robot.module_index(module).ok_or_else(|| MotionError::UnknownModule(module.to_string()))?;
    let bonds = &robot.description().bonds;
    let (held, _) = attached_block(bonds, module)?;
    let release = bonds.iter().filter(|b| [&b.0, &b.1].iter().any(|c| c.module == module && c.block == held)).cloned();
    let pivot =
        Pivot { module: module.to_string(), held, site: site.clone(), release: release.collect(), angles: None };
    plan_pivot_until(sim, state, &pivot, settings, stop)
}

/// Plans and runs a [`Pivot`]: the joint angles that put the carried face on the site, a
/// joint path to them that keeps every moving block clear and within the torque, followed in
/// physics with every other joint held, the bond made and `release` released at the latch.
/// Stopped as [`plan_motion_until`] is.
pub fn plan_pivot_until(
    sim: &Simulator,
    state: &SimState,
    pivot: &Pivot,
    settings: &MotionSettings,
    stop: Option<&dyn Fn() -> bool>,
) -> Result<Motion, MotionError> {
    let robot = sim.robot_of(state)?;
    let blocks = sim.block_frames_of(state)?;
    // The held angles as targets: within the joint range (a joint at its limit reads a hair
    // past it in physics).
    let limit = mtran_core::robot::JOINT_LIMIT_DEG;
    let angles: Vec<f64> = sim.joint_angles_of(state)?.iter().map(|a| a.clamp(-limit, limit)).collect();
    let module = pivot.module.as_str();
    let m = robot.module_index(module).ok_or_else(|| MotionError::UnknownModule(module.to_string()))?;
    let name = format!("{} to {}", pivot.site.0, pivot.site.1);
    let (held, free) = (pivot.held, pivot.held.other());
    let carried = carried_modules(&robot, m, free);
    let (face, target) = site_faces(&robot, m, free, &carried, &pivot.site, &name)?;
    check_release(&robot, pivot, &name)?;
    let joint = |b: Block| {
        let j = robot.joints().iter().find(|j| j.module == m && j.block == b).expect("every block has a joint");
        (j.actuator, robot.description().actuators[j.actuator].sign)
    };
    let ((act_a, sign_a), (act_b, sign_b)) = (joint(Block::A), joint(Block::B));
    let start = physical_angles(&robot, &angles)[m];

    // The carried face's block frame for the module's physical angles (deg).
    let face_module = robot.module_index(&face.module).expect("checked");
    let face_pose = |q: &[f64]| {
        moved_blocks(&blocks, m, held, &carried, q)
            .into_iter()
            .find(|(k, b, _)| *k == face_module && *b == face.block)
            .expect("the face is on a moving block")
            .2
    };
    let target_module = robot.module_index(&target.module).expect("checked");
    let target_pose = blocks[target_module][target.block.index()];
    let goal = reach(&face_pose, &face, &target_pose, &target, &start, pivot.angles)
        .map_err(|closest| MotionError::Unreachable { site: name.clone(), closest })?;
    let motion = Pivoting { m, held, carried: &carried, blocks: &blocks };
    let found = joint_path(sim, &motion, &start, &goal, settings, &mut HashMap::new())
        .map_err(|source| MotionError::NoPath { site: name.clone(), source })?;

    // Timed at the joint speed, every other actuator held where it is.
    let (mut times, mut rows) = (vec![0.0], vec![angles.clone()]);
    for w in found.waypoints.windows(2) {
        let turn = (w[1][0] - w[0][0]).abs().max((w[1][1] - w[0][1]).abs());
        times.push(times.last().unwrap() + (turn / settings.joint_speed_deg_s).max(1e-3));
        let mut row = angles.clone();
        row[act_a] = sign_a * w[1][0];
        row[act_b] = sign_b * w[1][1];
        rows.push(row);
    }
    let path = JointPath { times, angles: rows };
    let change = BondChange { make: vec![pivot.site.clone()], release: pivot.release.clone(), becomes: None };
    let docks = [change.clone()];
    // The connectors switched on once the joints reach the site's angles: a face that meets
    // its site on the way (a side face on the free block's own axis meets it all along)
    // latches where the motion was planned to end, not on the way.
    // The robot tips when the held block does (the module's other block and what it carries
    // turn by design, the reference module among them, maybe).
    let tip_block = Some(2 * m + held.index());
    let options =
        RolloutOptions { docks: &docks, dock_after: path.duration(), stop, tip_block, record_hz: settings.record_hz };
    let rollout = sim.follow(state, &path, settings.hold_s, &options)?;
    if let Some(why) = rollout.invalid {
        let why = match why {
            Invalid::SelfCollision { first, second } => {
                format!("blocks {} and {} went through each other", sim.block_name(first), sim.block_name(second))
            }
            other => other.to_string(),
        };
        return Err(MotionError::NotConfirmed { site: name, why });
    }
    if rollout.bond_changes.len() != 1 {
        let left = sim.alignment(&rollout.end, &pivot.site)?;
        let why = format!(
            "the faces never latched (they end {:.3} u apart, normals at {:.1} deg)",
            left.distance, left.normal_deg
        );
        return Err(MotionError::NotConfirmed { site: name, why });
    }
    let names = |ks: &[usize]| ks.iter().map(|&k| robot.description().modules[k].name.clone()).collect();
    Ok(Motion {
        module: module.to_string(),
        carried: names(&carried),
        change,
        path,
        planner: "joint-grid A*",
        waypoints: found.waypoints.iter().map(|w| [w[0], w[1]]).collect(),
        expanded: found.expanded,
        rollout,
    })
}

/// The modules bonded beyond block `free` of module `m` (by its bonds, and theirs, never
/// back through `m`), in module order: what `m` carries when it holds its other block still.
pub(super) fn carried_modules(robot: &Robot, m: usize, free: Block) -> Vec<usize> {
    carried_by(robot, &robot.description().bonds, m, free)
}

/// [`carried_modules`] for the bonds `bonds` of `robot`'s modules.
pub(super) fn carried_by(robot: &Robot, bonds: &[Bond], m: usize, free: Block) -> Vec<usize> {
    let index = |c: &Connector| robot.module_index(&c.module).expect("a module of the robot");
    let todo: Vec<usize> = bonds
        .iter()
        .filter_map(|b| {
            let (x, y) = (index(&b.0), index(&b.1));
            if x == m && b.0.block == free {
                Some(y)
            } else if y == m && b.1.block == free {
                Some(x)
            } else {
                None
            }
        })
        .collect();
    beyond(robot, bonds, m, todo)
}

/// Every module reached by `bonds` from the modules `todo` (themselves included) without
/// passing module `m`, in module order.
pub(super) fn beyond(robot: &Robot, bonds: &[Bond], m: usize, mut todo: Vec<usize>) -> Vec<usize> {
    let index = |c: &Connector| robot.module_index(&c.module).expect("a module of the robot");
    let mut seen = vec![false; robot.module_count()];
    seen[m] = true;
    while let Some(k) = todo.pop() {
        if std::mem::replace(&mut seen[k], true) {
            continue;
        }
        for b in bonds {
            let (x, y) = (index(&b.0), index(&b.1));
            if x == k && !seen[y] {
                todo.push(y);
            } else if y == k && !seen[x] {
                todo.push(x);
            }
        }
    }
    seen[m] = false;
    (0..seen.len()).filter(|&k| seen[k]).collect()
}

/// Every block that moves when module `m`, holding its block `held` still at `blocks`, turns
/// to the physical angles `q` (degrees), with its frame there: the free block, then the
/// carried modules' blocks (A, B each), carried rigidly with it.
pub(super) fn moved_blocks(
    blocks: &[[Isometry3<f64>; 2]],
    m: usize,
    held: Block,
    carried: &[usize],
    q: &[f64],
) -> Vec<(usize, Block, Isometry3<f64>)> {
    let free = held.other();
    let pose = free_block_pose(&blocks[m][held.index()], held, q);
    let carry = pose * blocks[m][free.index()].inverse();
    let mut out = vec![(m, free, pose)];
    for &k in carried {
        out.extend([Block::A, Block::B].map(|b| (k, b, carry * blocks[k][b.index()])));
    }
    out
}

/// Whether `pivot`'s release leaves the robot, with the site made, one tree.
fn check_release(robot: &Robot, pivot: &Pivot, name: &str) -> Result<(), MotionError> {
    let bonds = &robot.description().bonds;
    let bad = |why: String| MotionError::BadRelease {
        site: name.to_string(),
        release: pivot.release.iter().map(|b| format!("{} to {}", b.0, b.1)).collect::<Vec<_>>().join(", "),
        why,
    };
    if let Some(b) = pivot.release.iter().find(|b| !bonds.iter().any(|x| same_bond(x, b))) {
        return Err(bad(format!("{} to {} is not a bond of the robot", b.0, b.1)));
    }
    let twice = pivot.release.iter().enumerate().find(|(i, b)| pivot.release[..*i].iter().any(|x| same_bond(x, b)));
    if let Some((_, b)) = twice {
        return Err(bad(format!("{} to {} is named twice", b.0, b.1)));
    }
    let mut after: Vec<Bond> =
        bonds.iter().filter(|x| !pivot.release.iter().any(|b| same_bond(x, b))).cloned().collect();
    after.push(pivot.site.clone());
    let names: Vec<&str> = robot.description().modules.iter().map(|m| m.name.as_str()).collect();
    // As many bonds after as before (one made, one released, none twice) and one piece: no
    // more loops than the robot had.
    if after.len() != bonds.len() || !super::search::one_piece(&names, &after) {
        return Err(bad("the robot would not stay one piece without a loop".into()));
    }
    Ok(())
}

/// Whether two bonds join the same two faces (in either order).
pub(super) fn same_bond(x: &Bond, y: &Bond) -> bool {
    (x.0 == y.0 && x.1 == y.1) || (x.0 == y.1 && x.1 == y.0)
}

/// The frame of a module's free block (u) for its physical angles `q` (degrees, block A's then
/// block B's), its block `held` fixed at `held_pose`.
pub(super) fn free_block_pose(held_pose: &Isometry3<f64>, held: Block, q: &[f64]) -> Isometry3<f64> {
    let (qa, qb) = (q[0].to_radians(), q[1].to_radians());
    let (q_held, q_free) = if held == Block::A { (qa, qb) } else { (qb, qa) };
    let link = held_pose * block_frame(&Isometry3::identity(), held, q_held).inverse();
    let free = if held == Block::A { Block::B } else { Block::A };
    block_frame(&link, free, q_free)
}

/// What turns in a pivot: module `m`, holding its block `held` still, with the modules it
/// carries, every block at `blocks` before it turns.
pub(super) struct Pivoting<'a> {
    /// The module.
    pub m: usize,
    /// Its block held still.
    pub held: Block,
    /// The modules bonded beyond its free block.
    pub carried: &'a [usize],
    /// Every block's frame (per module, A then B, u).
    pub blocks: &'a [[Isometry3<f64>; 2]],
}

/// A joint path of the pivoting module (its physical angles, degrees) from `start` to `goal`
/// by joint-grid A*, its free block and the modules it carries clear of the other blocks, the
/// ground and the obstacles all along, and away from the start within the torque
/// ([`MotionSettings::torque_share`]) and standing ([`stands`]). `memo` keeps each angle pair's verdict (to a hundredth
/// of a degree), so that paths from one start to several goals check each pair once.
pub(super) fn joint_path(
    sim: &Simulator,
    p: &Pivoting<'_>,
    start: &[f64],
    goal: &[f64],
    settings: &MotionSettings,
    memo: &mut HashMap<[i64; 2], bool>,
) -> Result<joint_grid::GridPath, GridError> {
    let held_pose = p.blocks[p.m][p.held.index()];
    let limit_nm = settings.torque_share * sim.config().motor.max_torque;
    // The start is where the robot is (part of what it carries may rest on the ground).
    let mut clear = |q: &[f64]| {
        let key = [(q[0] * 100.0).round() as i64, (q[1] * 100.0).round() as i64];
        *memo.entry(key).or_insert_with(|| {
            let moving = moved_blocks(p.blocks, p.m, p.held, p.carried, q);
            sim.group_in_the_way(&moving, p.blocks).is_none()
                && (q == start
                    || (gravity_torque(sim, &held_pose, &moving) <= limit_nm
                        && stands(sim.config(), p.blocks, &moving)))
        })
    };
    let limit = mtran_core::robot::JOINT_LIMIT_DEG;
    let grid = JointGrid {
        ranges: vec![(-limit, limit); 2],
        step: settings.grid_step_deg,
        check_step: settings.check_step_deg,
        max_expansions: settings.max_expansions,
    };
    joint_grid::plan(&grid, start, goal, &mut clear)
}

/// The block of `module` that holds all its bonds among `bonds`, and its free one.
pub(super) fn attached_block(bonds: &[Bond], module: &str) -> Result<(Block, Block), MotionError> {
    let mut used = [false, false];
    for c in bonds.iter().flat_map(|b| [&b.0, &b.1]) {
        if c.module == module {
            used[c.block.index()] = true;
        }
    }
    let attached = |what: &str| MotionError::NotAttachedByOneBlock { module: module.into(), attached: what.into() };
    match used {
        [true, false] => Ok((Block::A, Block::B)),
        [false, true] => Ok((Block::B, Block::A)),
        [true, true] => Err(attached("both blocks")),
        [false, false] => Err(attached("nothing")),
    }
}

/// Every module's physical joint angles (block A, block B), degrees, from actuator angles
/// (actuator order and convention, as [`Simulator::joint_angles_of`] gives them).
pub(super) fn physical_angles(robot: &Robot, angles: &[f64]) -> Vec<[f64; 2]> {
    let mut q = vec![[0.0; 2]; robot.module_count()];
    for j in robot.joints() {
        q[j.module][j.block.index()] = robot.description().actuators[j.actuator].sign * angles[j.actuator];
    }
    q
}

/// The site's face on the moving part (module `m`'s free block or a module it carries) and
/// the free face of the rest of the robot it goes to, in that order.
fn site_faces(
    robot: &Robot,
    m: usize,
    free: Block,
    carried: &[usize],
    site: &Bond,
    name: &str,
) -> Result<(Connector, Connector), MotionError> {
    let bad = |why: String| MotionError::BadSite { site: name.to_string(), why };
    for c in [&site.0, &site.1] {
        if robot.module_index(&c.module).is_none() {
            return Err(MotionError::UnknownModule(c.module.clone()));
        }
    }
    let moves = |c: &Connector| {
        let k = robot.module_index(&c.module).expect("checked");
        (k == m && c.block == free) || carried.contains(&k)
    };
    let (face, target) = match (moves(&site.0), moves(&site.1)) {
        (true, false) => (&site.0, &site.1),
        (false, true) => (&site.1, &site.0),
        _ => {
            let module = &robot.description().modules[m].name;
            return Err(bad(format!(
                "one of its faces must be on the free block {module}.{free:?} or a module it carries, the other on the rest"
            )));
        }
    };
    if robot.module_index(&target.module) == Some(m) {
        return Err(bad("its other face must be another module's".into()));
    }
    for c in [face, target] {
        if robot.description().bonds.iter().any(|b| [&b.0, &b.1].contains(&c)) {
            return Err(bad(format!("face {c} is bonded already")));
        }
    }
    Ok((face.clone(), target.clone()))
}

/// The module's physical angles (deg, on a 1 deg grid) that bring `face` closest to `target`
/// aligned within the connector tolerance (of those equally close, the nearest to `start` in
/// joint space), or the closest distance found if none does. With `planned`, only angles
/// within 10 deg of it on both joints count.
fn reach(
    free_pose: &impl Fn(&[f64]) -> Isometry3<f64>,
    face: &Connector,
    target_pose: &Isometry3<f64>,
    target: &Connector,
    start: &[f64],
    planned: Option<[f64; 2]>,
) -> Result<Vec<f64>, f64> {
    let mut best: Option<(f64, f64, Vec<f64>)> = None;
    let mut closest = f64::INFINITY;
    for qa in -90..=90 {
        for qb in -90..=90 {
            let q = [qa as f64, qb as f64];
            if planned.is_some_and(|p| (p[0] - q[0]).abs() > 10.0 || (p[1] - q[1]).abs() > 10.0) {
                continue;
            }
            let al = Alignment::of(&free_pose(&q), face, target_pose, target);
            closest = closest.min(al.distance);
            // Alignment first (to a micro-unit), then the turn from the start.
            let score = ((al.distance + (al.normal_deg + al.twist_deg) / 90.0) * 1e6).round();
            let turn = (q[0] - start[0]).abs() + (q[1] - start[1]).abs();
            let better = best.as_ref().is_none_or(|(s, t, _)| (score, turn) < (*s, *t));
            if al.within(BondTolerance::CONNECTOR) && better {
                best = Some((score, turn, q.to_vec()));
            }
        }
    }
    best.map(|(_, _, q)| q).ok_or(closest)
}

#[cfg(test)]
mod tests {
    use super::*;
    use mtran_sim::{Pose2, SimConfig};

    #[test]
    fn a_joint_lifts_a_group_only_within_its_share_of_the_stall_torque() {
        // caterpillar9 lying flat; C7 holding its block A, carrying C8 and C9.
        let robot = Robot::builtin("caterpillar9").unwrap();
        let sim = Simulator::new(robot.clone(), SimConfig::default(), vec![], None).unwrap();
        let state = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
        let blocks = sim.block_frames_of(&state).unwrap();
        let m = robot.module_index("C7").unwrap();
        let start = physical_angles(&robot, &sim.joint_angles_of(&state).unwrap())[m];
        let carried = carried_modules(&robot, m, Block::B);
        assert_eq!(carried, vec![robot.module_index("C8").unwrap(), robot.module_index("C9").unwrap()]);
        let moving = moved_blocks(&blocks, m, Block::A, &carried, &start);
        // Five blocks and a link out to 5 u, horizontal: 0.18 kg at 1..5 u and 0.04 kg at 0.5 u.
        let by_hand = (0.18 * 15.0 + 0.04 * 0.5) * mtran_core::units::U * 9.81;
        let got = gravity_torque(&sim, &blocks[m][0], &moving);
        assert!((got - by_hand).abs() < 0.02, "{got} N m against {by_hand}");
        // A quarter turn up: refused at 0.7 of the 2 N m stall torque (1.4 < 1.6), planned at 0.9.
        let p = Pivoting { m, held: Block::A, carried: &carried, blocks: &blocks };
        let lifted = |share: f64| {
            let settings = MotionSettings { torque_share: share, ..MotionSettings::default() };
            [90.0, -90.0].iter().any(|up| {
                let goal = [*up, start[1]];
                joint_path(&sim, &p, &start, &goal, &settings, &mut HashMap::new()).is_ok()
            })
        };
        assert!(!lifted(0.7));
        assert!(lifted(0.9));
    }
}
