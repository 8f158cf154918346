//! [`plan_motion`]: one module carries its free block to a site, in its joint space, then in
//! physics.

use mtran_core::robot::{Alignment, Block, Bond, BondChange, BondTolerance, Connector, Robot, block_frame};
use mtran_rrt::joint_grid::{self, GridError, JointGrid};
use mtran_sim::{Invalid, JointPath, Rollout, RolloutOptions, SimError, SimState, Simulator};
use nalgebra::Isometry3;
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
}

impl Default for MotionSettings {
    /// 45 deg/s (a quarter turn in 2 s), a 5 deg grid checked every degree, 20,000
    /// expansions, 1 s of hold.
    fn default() -> Self {
        Self { joint_speed_deg_s: 45.0, grid_step_deg: 5.0, check_step_deg: 1.0, max_expansions: 20_000, hold_s: 1.0 }
    }
}

/// A reconfiguration motion, planned and confirmed in physics.
#[derive(Clone, Debug)]
pub struct Motion {
    /// The module that moved.
    pub module: String,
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
    /// The site does not name a face of the moving module's free block and a face of another.
    #[error("site {site}: {why}")]
    BadSite {
        /// The site.
        site: String,
        /// What is wrong.
        why: String,
    },
    /// No joint angles put the free block's face on the site.
    #[error("site {site} is out of reach: the nearest the face comes is {closest:.2} u")]
    Unreachable {
        /// The site.
        site: String,
        /// The smallest distance between the faces over the joints' range, u.
        closest: f64,
    },
    /// No joint path keeps the moving block clear.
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
    let blocks = sim.block_frames_of(state)?;
    // The held angles as targets: within the joint range (a joint at its limit reads a hair
    // past it in physics).
    let limit = mtran_core::robot::JOINT_LIMIT_DEG;
    let angles: Vec<f64> = sim.joint_angles_of(state)?.iter().map(|a| a.clamp(-limit, limit)).collect();
    let m = robot.module_index(module).ok_or_else(|| MotionError::UnknownModule(module.to_string()))?;
    let name = format!("{} to {}", site.0, site.1);
    let (held, free) = attached_block(&robot.description().bonds, module)?;
    let (face, target) = site_faces(&robot, module, free, site, &name)?;
    let joint = |b: Block| {
        let j = robot.joints().iter().find(|j| j.module == m && j.block == b).expect("every block has a joint");
        (j.actuator, robot.description().actuators[j.actuator].sign)
    };
    let ((act_a, sign_a), (act_b, sign_b)) = (joint(Block::A), joint(Block::B));
    let start = physical_angles(&robot, &angles)[m];

    // The free block's frame for the module's physical angles (deg), its held block fixed.
    let held_pose = blocks[m][held.index()];
    let free_pose = |q: &[f64]| free_block_pose(&held_pose, held, q);
    let target_module = robot.module_index(&target.module).expect("checked");
    let target_pose = blocks[target_module][target.block.index()];
    let goal = reach(&free_pose, &face, &target_pose, &target, &start)
        .map_err(|closest| MotionError::Unreachable { site: name.clone(), closest })?;
    let found = joint_path(sim, m, held, &blocks, &start, &goal, settings)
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
    let held_bonds: Vec<Bond> = robot
        .description()
        .bonds
        .iter()
        .filter(|b| [&b.0, &b.1].iter().any(|c| c.module == module && c.block == held))
        .cloned()
        .collect();
    let change = BondChange { make: vec![site.clone()], release: held_bonds, becomes: None };
    let docks = [change.clone()];
    let rollout =
        sim.follow(state, &path, settings.hold_s, &RolloutOptions { docks: &docks, stop, ..Default::default() })?;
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
        let left = sim.alignment(&rollout.end, site)?;
        let why = format!(
            "the faces never latched (they end {:.3} u apart, normals at {:.1} deg)",
            left.distance, left.normal_deg
        );
        return Err(MotionError::NotConfirmed { site: name, why });
    }
    Ok(Motion {
        module: module.to_string(),
        change,
        path,
        planner: "joint-grid A*",
        waypoints: found.waypoints.iter().map(|w| [w[0], w[1]]).collect(),
        expanded: found.expanded,
        rollout,
    })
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

/// A joint path of module `m` (its physical angles, degrees) from `start` to `goal` by
/// joint-grid A*, its free block clear of the other blocks (at `blocks`), the ground and the
/// obstacles all along.
pub(super) fn joint_path(
    sim: &Simulator,
    m: usize,
    held: Block,
    blocks: &[[Isometry3<f64>; 2]],
    start: &[f64],
    goal: &[f64],
    settings: &MotionSettings,
) -> Result<joint_grid::GridPath, GridError> {
    let held_pose = blocks[m][held.index()];
    let free = if held == Block::A { Block::B } else { Block::A };
    let clear = |q: &[f64]| sim.block_in_the_way(m, free, &free_block_pose(&held_pose, held, q), blocks).is_none();
    let limit = mtran_core::robot::JOINT_LIMIT_DEG;
    let grid = JointGrid {
        ranges: vec![(-limit, limit); 2],
        step: settings.grid_step_deg,
        check_step: settings.check_step_deg,
        max_expansions: settings.max_expansions,
    };
    joint_grid::plan(&grid, start, goal, clear)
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

/// The site's face on the moving module's free block and the face it goes to, in that order.
fn site_faces(
    robot: &Robot,
    module: &str,
    free: Block,
    site: &Bond,
    name: &str,
) -> Result<(Connector, Connector), MotionError> {
    let bad = |why: String| MotionError::BadSite { site: name.to_string(), why };
    let (face, target) = if site.0.module == module { (&site.0, &site.1) } else { (&site.1, &site.0) };
    if face.module != module || face.block != free {
        return Err(bad(format!("one of its faces must be on the free block {module}.{free:?}")));
    }
    if target.module == module {
        return Err(bad("its other face must be another module's".into()));
    }
    if robot.module_index(&target.module).is_none() {
        return Err(MotionError::UnknownModule(target.module.clone()));
    }
    let taken = robot.description().bonds.iter().any(|b| [&b.0, &b.1].contains(&target));
    if taken {
        return Err(bad(format!("face {target} is bonded already")));
    }
    Ok((face.clone(), target.clone()))
}

/// The module's physical angles (deg, on a 1 deg grid) that bring `face` closest to `target`
/// aligned within the connector tolerance (of those equally close, the nearest to `start` in
/// joint space), or the closest distance found if none does.
fn reach(
    free_pose: &impl Fn(&[f64]) -> Isometry3<f64>,
    face: &Connector,
    target_pose: &Isometry3<f64>,
    target: &Connector,
    start: &[f64],
) -> Result<Vec<f64>, f64> {
    let mut best: Option<(f64, f64, Vec<f64>)> = None;
    let mut closest = f64::INFINITY;
    for qa in -90..=90 {
        for qb in -90..=90 {
            let q = [qa as f64, qb as f64];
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
