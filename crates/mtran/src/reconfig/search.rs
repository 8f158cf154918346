//! [`plan_reconfiguration`]: a search over the robot's connection graphs whose edges are
//! reconfiguration motions, then every motion confirmed in physics ([`confirm`]).
//!
//! A configuration is where every block is, which way it faces, every module's joint angles
//! and the bonds. Its moves, as RoFI's planner takes them on a lattice: every module holding
//! one of its bonded blocks still turns its two joints to any of the quarter-turn angles
//! (-90, 0, +90 deg), carrying its free block and the modules bonded beyond it (up to
//! [`SearchSettings::max_carried`]), and wherever a face of what it carries then meets a free
//! face of the rest (within 0.05 u and 3 deg), it may bond there and release the bond of the
//! loop this closes at its held block (it goes with what it carried) or at its free block (it
//! hands it over), if a joint path to those angles keeps every moving block clear and each
//! joint's gravity load within its share of the stall torque (joint-grid A*, as
//! [`plan_pivot_until`] plans it). A* over the configurations (unit cost per motion;
//! heuristic: the target's bonds not yet made, or for a library structure the kinds of faces
//! its bonds join not yet joined; a motion makes one bond, so neither overestimates) or
//! breadth-first search (the heuristic off) finds a shortest sequence to the target.

use super::pivot::{Pivoting, beyond, carried_by, joint_path, moved_blocks, physical_angles, same_bond};
use super::{Motion, MotionError, MotionSettings, Pivot, plan_pivot_until};
use mtran_core::robot::{
    Alignment, Block, Bond, BondTolerance, Connector, Derived, Face, JOINT_LIMIT_DEG, Robot, UnionFind,
};
use mtran_sim::{SimError, SimState, Simulator};
use nalgebra::{Isometry3, Vector3};
use std::collections::{BTreeSet, BinaryHeap, HashMap, HashSet};
use thiserror::Error;

/// One motion of a reconfiguration sequence: which module turns, the block it holds still,
/// the site its free block or a module it carries bonds to (a face of the carried part, a free
/// face of the rest) and the bond of the loop that closes released at the latch.
#[derive(Clone, Debug, PartialEq)]
pub struct Move {
    /// The module that moves.
    pub module: String,
    /// Its block that holds still.
    pub held: Block,
    /// The modules it carries with its free block (none: it moves alone).
    pub carried: Vec<String>,
    /// The bond it makes.
    pub site: Bond,
    /// The bond released.
    pub release: Bond,
    /// Its physical joint angles at the end (block A, block B), degrees.
    pub angles: [f64; 2],
}

impl Move {
    /// The motion as a [`Pivot`], to plan it again from where the robot is.
    pub fn pivot(&self) -> Pivot {
        Pivot {
            module: self.module.clone(),
            held: self.held,
            site: self.site.clone(),
            release: vec![self.release.clone()],
            angles: Some(self.angles),
        }
    }
}

/// A sequence found by [`plan_reconfiguration`].
#[derive(Clone, Debug, PartialEq)]
pub struct Sequence {
    /// The motions, in order.
    pub moves: Vec<Move>,
    /// Configurations expanded.
    pub expanded: usize,
    /// Configurations seen (expanded or waiting).
    pub seen: usize,
}

/// How [`plan_reconfiguration`] searches.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchSettings {
    /// A* with its heuristic (the target's missing bonds, or a structure's missing kinds of
    /// bonds) (`true`), or breadth-first (`false`).
    pub heuristic: bool,
    /// The heuristic's weight (weighted A*): 1 finds a shortest sequence; a larger weight
    /// expands fewer configurations for a sequence at most that many times as long.
    pub weight: usize,
    /// The most configurations to expand.
    pub max_expansions: usize,
    /// The most modules a motion may carry with its free block (0: every module moves
    /// alone).
    pub max_carried: usize,
    /// How each motion's joint path is searched.
    pub motion: MotionSettings,
}

impl Default for SearchSettings {
    /// A* (weight 1), 5,000 configurations, groups of up to 2 modules carried, the default
    /// motions.
    fn default() -> Self {
        Self { heuristic: true, weight: 1, max_expansions: 5_000, max_carried: 2, motion: MotionSettings::default() }
    }
}

/// Why no sequence was found or confirmed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ReconfigError {
    /// The target structure has another number of modules than the robot.
    #[error("the structure `{structure}` has {expected} modules, the robot {got}")]
    ModuleCount {
        /// The structure.
        structure: String,
        /// Its modules.
        expected: usize,
        /// The robot's.
        got: usize,
    },
    /// The target names a module the robot does not have.
    #[error("the target bond {bond} names a module the robot does not have")]
    UnknownModule {
        /// The bond.
        bond: String,
    },
    /// No sequence reaches the target within the budget, or none exists.
    #[error(
        "no reconfiguration reaches the target ({expanded} configuration{} expanded, {})",
        if *.expanded == 1 { "" } else { "s" },
        match (*.exhausted, *.expanded) {
            (true, 1) => "every reachable one: no motion is possible from the start",
            (true, _) => "every reachable one",
            (false, _) => "the budget",
        }
    )]
    Unreachable {
        /// Configurations expanded.
        expanded: usize,
        /// Whether every reachable configuration was expanded.
        exhausted: bool,
    },
    /// The simulation could not run.
    #[error(transparent)]
    Physics(#[from] SimError),
    /// A motion of the sequence was not confirmed in physics.
    #[error("motion {index} of the sequence: {source}")]
    Motion {
        /// Its index in the sequence.
        index: usize,
        /// Why.
        source: MotionError,
    },
}

/// A configuration of the search.
#[derive(Clone)]
struct Config {
    blocks: Vec<[Isometry3<f64>; 2]>,
    /// Physical joint angles per module (A, B), degrees.
    angles: Vec<[f64; 2]>,
    bonds: Vec<Bond>,
}

/// A bond as its two connectors' names in a fixed order, for sets.
type BondKey = (String, String);

/// What identifies a configuration ([`Config::key`]).
type ConfigKey = (BTreeSet<BondKey>, Vec<[[i64; 3]; 3]>);

/// A configuration of the search, how it was reached (the configuration before and the
/// motion) and its cost so far.
type Node = (Config, Option<(usize, Move)>, usize);

/// A bond with its connectors in a fixed order, for sets.
fn key_of(b: &Bond) -> BondKey {
    let (x, y) = (b.0.to_string(), b.1.to_string());
    if x <= y { (x, y) } else { (y, x) }
}

impl Config {
    /// Whether the configuration is `structure`: `robot`'s modules posed where its blocks are,
    /// with its bonds, recognised as the structure standing as it was described, its up within
    /// the tip angle (`up_cos`, its cosine) of the world's
    /// ([`Recognition::up`](mtran_core::robot::Recognition::up)): a structure
    /// lying upside down has the same bonds, but its stances and gaits were learned the right
    /// way up, and the physics would count it as tipped.
    fn is(&self, robot: &Robot, structure: &Robot, up_cos: f64) -> bool {
        if self.bonds.len() != structure.description().bonds.len() {
            return false;
        }
        let mut desc = robot.description().clone();
        desc.bonds = self.bonds.clone();
        let mut links = Vec::with_capacity(self.blocks.len());
        for ((m, blocks), q) in desc.modules.iter_mut().zip(&self.blocks).zip(&self.angles) {
            // Block A's frame is the link's moved to x = -1/2 and turned by q_A about y.
            let link = blocks[0]
                * Isometry3::rotation(Vector3::y() * -q[0].to_radians())
                * Isometry3::translation(0.5, 0.0, 0.0);
            links.push(link);
            let (t, x, y) = (link.translation.vector, link.rotation * Vector3::x(), link.rotation * Vector3::y());
            // The physics may carry a joint a little past its range; a description may not.
            let angles = q.map(|a| a.clamp(-JOINT_LIMIT_DEG, JOINT_LIMIT_DEG));
            (m.position, m.x_axis, m.joint_axis, m.angles) = (t.into(), x.into(), y.into(), angles);
        }
        desc.derived =
            Some(Derived { tolerance: BondTolerance::CONNECTOR, hold_beta: robot.hold_params().beta().to_vec() });
        let Ok(r) = Robot::new(desc) else { return false };
        r.recognitions(structure).iter().any(|how| how.up(structure, &links).z >= up_cos)
    }

    /// What identifies the configuration: its bonds, where each block's centre is (to a tenth
    /// of a unit) and which way it faces (its x and joint axes, to a tenth).
    fn key(&self) -> ConfigKey {
        let tenths =
            |v: Vector3<f64>| [(v.x * 10.0).round() as i64, (v.y * 10.0).round() as i64, (v.z * 10.0).round() as i64];
        let frames = self
            .blocks
            .iter()
            .flatten()
            .map(|p| {
                [tenths(p.translation.vector), tenths(p.rotation * Vector3::x()), tenths(p.rotation * Vector3::y())]
            })
            .collect();
        (self.bonds.iter().map(key_of).collect(), frames)
    }
}

/// A bond's faces as kinds (an end or a side, the two sides alike), in a fixed order: what a
/// library structure's bond keeps whichever of the robot's modules play its parts.
fn kinds(b: &Bond) -> (bool, bool) {
    let side = |c: &Connector| c.face != Face::End;
    let (x, y) = (side(&b.0), side(&b.1));
    if x <= y { (x, y) } else { (y, x) }
}

/// How many of `structure`'s bonds have no bond of the same kinds ([`kinds`]) among `bonds`:
/// a motion makes one bond, so no sequence reaches the structure in fewer motions.
fn kinds_missing(structure: &Robot, bonds: &[Bond]) -> usize {
    let mut have: HashMap<(bool, bool), usize> = HashMap::new();
    for b in bonds {
        *have.entry(kinds(b)).or_default() += 1;
    }
    let mut missing = 0;
    for b in &structure.description().bonds {
        match have.get_mut(&kinds(b)) {
            Some(n) if *n > 0 => *n -= 1,
            _ => missing += 1,
        }
    }
    missing
}

/// Every face of a block.
const FACES: [Face; 3] = [Face::End, Face::SidePlus, Face::SideMinus];

/// The motions out of `c` and the configurations they give, in a fixed order (modules, the
/// block each holds, their angles, the carried part's faces, the free faces of the rest, the
/// bond released).
fn moves(sim: &Simulator, robot: &Robot, c: &Config, settings: &SearchSettings) -> Vec<(Move, Config)> {
    let names: Vec<&str> = robot.description().modules.iter().map(|m| m.name.as_str()).collect();
    let taken: HashSet<&Connector> = c.bonds.iter().flat_map(|b| [&b.0, &b.1]).collect();
    let free_faces = |k: usize, block: Block| {
        FACES
            .map(|face| Connector { module: names[k].to_string(), block, face })
            .into_iter()
            .filter(|f| !taken.contains(f))
    };
    let mut out = Vec::new();
    for (m, name) in names.iter().enumerate() {
        for held in [Block::A, Block::B] {
            let free = held.other();
            let bonded =
                |b: Block| c.bonds.iter().any(|x| [&x.0, &x.1].iter().any(|y| y.module == *name && y.block == b));
            if !bonded(held) {
                continue;
            }
            let carried = carried_by(robot, &c.bonds, m, free);
            if carried.len() > settings.max_carried {
                continue;
            }
            // The faces of the rest of the robot a carried face may bond to.
            let targets: Vec<(usize, Connector)> = (0..names.len())
                .filter(|k| *k != m && !carried.contains(k))
                .flat_map(|k| [Block::A, Block::B].into_iter().flat_map(move |b| free_faces(k, b).map(move |f| (k, f))))
                .collect();
            let pivoting = Pivoting { m, held, carried: &carried, blocks: &c.blocks };
            let mut memo = HashMap::new();
            for (qh, qf) in [-90.0, 0.0, 90.0].into_iter().flat_map(|qh| [-90.0, 0.0, 90.0].map(|qf| (qh, qf))) {
                let q = if held == Block::A { [qh, qf] } else { [qf, qh] };
                let moving = moved_blocks(&c.blocks, m, held, &carried, &q);
                // Whether a joint path gets there, asked once a site is found.
                let mut reachable: Option<bool> = None;
                for (k, block, pose) in &moving {
                    for face in free_faces(*k, *block) {
                        for (t, target) in &targets {
                            let al = Alignment::of(pose, &face, &c.blocks[*t][target.block.index()], target);
                            if al.distance > 0.05 || al.normal_deg > 3.0 || al.twist_deg > 3.0 {
                                continue;
                            }
                            let ok = *reachable.get_or_insert_with(|| {
                                joint_path(sim, &pivoting, &c.angles[m], &q, &settings.motion, &mut memo).is_ok()
                            });
                            if !ok {
                                continue;
                            }
                            let site = Bond(face.clone(), target.clone());
                            for release in loop_releases(robot, &c.bonds, m, held, *k, *t) {
                                let mut bonds: Vec<Bond> =
                                    c.bonds.iter().filter(|x| !same_bond(x, &release)).cloned().collect();
                                bonds.push(site.clone());
                                let mut next = c.clone();
                                for (kk, bb, pp) in &moving {
                                    next.blocks[*kk][bb.index()] = *pp;
                                }
                                next.angles[m] = q;
                                next.bonds = bonds;
                                let carried = carried.iter().map(|&x| names[x].to_string()).collect();
                                let mv = Move {
                                    module: name.to_string(),
                                    held,
                                    carried,
                                    site: site.clone(),
                                    release,
                                    angles: q,
                                };
                                out.push((mv, next));
                            }
                        }
                    }
                }
            }
        }
    }
    out
}

/// The bonds a motion of module `m` (holding its block `held`) may release when a face of the
/// carried module `k` bonds to the rest's module `t`: the bond of the loop this closes at
/// `m`'s held block (the module goes with what it carried), and, where `k` is not `m`, the
/// loop's bond at `m`'s free block (the module hands what it carried over).
fn loop_releases(robot: &Robot, bonds: &[Bond], m: usize, held: Block, k: usize, t: usize) -> Vec<Bond> {
    let index = |c: &Connector| robot.module_index(&c.module).expect("a module of the robot");
    let at = |block: Block, side: &dyn Fn(usize) -> bool| {
        bonds.iter().find(|b| {
            let (x, y) = (index(&b.0), index(&b.1));
            (x == m && b.0.block == block && side(y)) || (y == m && b.1.block == block && side(x))
        })
    };
    let mut out = Vec::new();
    // The held block's bond toward t: the one whose far side (everything beyond it) holds t.
    let beyond_held = |y: usize| beyond(robot, bonds, m, vec![y]).contains(&t);
    out.extend(at(held, &beyond_held).cloned());
    if k != m {
        let beyond_free = |y: usize| beyond(robot, bonds, m, vec![y]).contains(&k);
        out.extend(at(held.other(), &beyond_free).cloned());
    }
    out
}

/// Whether `bonds` join every module of `names` into one piece.
pub(super) fn one_piece(names: &[&str], bonds: &[Bond]) -> bool {
    let index = |s: &str| names.iter().position(|x| *x == s).expect("a module");
    let mut sets = UnionFind::new(names.len());
    for b in bonds {
        sets.union(index(&b.0.module), index(&b.1.module));
    }
    let root = sets.find(0);
    (1..names.len()).all(|i| sets.find(i) == root)
}

/// An open configuration: estimated total, cost so far, arrival order (ties break by it, so
/// the search is deterministic and breadth-first among equals).
#[derive(PartialEq, Eq)]
struct Open {
    f: usize,
    g: usize,
    order: usize,
}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        other.f.cmp(&self.f).then(other.order.cmp(&self.order))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

/// A shortest sequence of reconfiguration motions from `state` to a configuration whose bonds
/// are `target`'s (as a set), planned on the kinematics of the robot where it is (the rest of
/// the robot taken to hold still during each motion).
pub fn plan_reconfiguration(
    sim: &Simulator,
    state: &SimState,
    target: &[Bond],
    settings: &SearchSettings,
) -> Result<Sequence, ReconfigError> {
    plan_reconfiguration_until(sim, state, target, settings, None)
}

/// [`plan_reconfiguration`] that gives up with [`SimError::Cancelled`] at the first
/// configuration it would expand once `stop()` is true.
pub fn plan_reconfiguration_until(
    sim: &Simulator,
    state: &SimState,
    target: &[Bond],
    settings: &SearchSettings,
    stop: Option<&dyn Fn() -> bool>,
) -> Result<Sequence, ReconfigError> {
    let robot = sim.robot_of(state)?;
    for b in target {
        if robot.module_index(&b.0.module).is_none() || robot.module_index(&b.1.module).is_none() {
            return Err(ReconfigError::UnknownModule { bond: format!("{} to {}", b.0, b.1) });
        }
    }
    let goal: BTreeSet<BondKey> = target.iter().map(key_of).collect();
    let reached = |c: &Config| c.bonds.iter().map(key_of).collect::<BTreeSet<BondKey>>() == goal;
    let h = |c: &Config| {
        if settings.heuristic {
            let have: BTreeSet<BondKey> = c.bonds.iter().map(key_of).collect();
            goal.difference(&have).count()
        } else {
            0
        }
    };
    search(sim, state, &robot, &reached, &h, settings, stop)
}

/// A shortest sequence of reconfiguration motions from `state` to a configuration that is
/// `structure` ([`Robot::recognitions`]: any of the robot's modules may play any of the
/// structure's parts, the structure standing within the simulator's tip angle of upright,
/// [`Recognition::up`](mtran_core::robot::Recognition::up)): A* with the heuristic the structure's bonds whose kinds of faces (end
/// or side, each side) no bond has yet ([`SearchSettings::heuristic`]; it never
/// overestimates, since a motion makes one bond), or breadth-first. Stopped as
/// [`plan_reconfiguration_until`] is.
pub fn plan_reconfiguration_to(
    sim: &Simulator,
    state: &SimState,
    structure: &Robot,
    settings: &SearchSettings,
    stop: Option<&dyn Fn() -> bool>,
) -> Result<Sequence, ReconfigError> {
    let robot = sim.robot_of(state)?;
    if structure.module_count() != robot.module_count() {
        return Err(ReconfigError::ModuleCount {
            structure: structure.name().to_string(),
            expected: structure.module_count(),
            got: robot.module_count(),
        });
    }
    let up_cos = sim.tip_cos();
    let reached = |c: &Config| c.is(&robot, structure, up_cos);
    let h = |c: &Config| if settings.heuristic { kinds_missing(structure, &c.bonds) } else { 0 };
    search(sim, state, &robot, &reached, &h, settings, stop)
}

/// The search of [`plan_reconfiguration_until`] and [`plan_reconfiguration_to`]: A* from
/// where the robot is to the first configuration `reached` says is the target, `h` its
/// heuristic.
fn search(
    sim: &Simulator,
    state: &SimState,
    robot: &Robot,
    reached: &dyn Fn(&Config) -> bool,
    h: &dyn Fn(&Config) -> usize,
    settings: &SearchSettings,
    stop: Option<&dyn Fn() -> bool>,
) -> Result<Sequence, ReconfigError> {
    // Within the joints' range, as a motion takes them (a joint at its limit reads a hair past
    // it in physics).
    let limit = mtran_core::robot::JOINT_LIMIT_DEG;
    let read: Vec<f64> = sim.joint_angles_of(state)?.iter().map(|a| a.clamp(-limit, limit)).collect();
    let angles = physical_angles(robot, &read);
    let start = Config { blocks: sim.block_frames_of(state)?, angles, bonds: robot.description().bonds.clone() };
    // Every configuration seen: its key's index, the configuration, how it was reached.
    let mut index: HashMap<ConfigKey, usize> = HashMap::new();
    let mut nodes: Vec<Node> = Vec::new();
    index.insert(start.key(), 0);
    let h = |c: &Config| settings.weight.max(1) * h(c);
    let f0 = h(&start);
    nodes.push((start, None, 0));
    let mut open = BinaryHeap::new();
    open.push(Open { f: f0, g: 0, order: 0 });
    let mut expanded = 0;
    while let Some(Open { g, order, .. }) = open.pop() {
        if nodes[order].2 < g {
            continue;
        }
        if reached(&nodes[order].0) {
            let mut moves = Vec::new();
            let mut at = order;
            while let Some((parent, mv)) = nodes[at].1.clone() {
                moves.push(mv);
                at = parent;
            }
            moves.reverse();
            return Ok(Sequence { moves, expanded, seen: nodes.len() });
        }
        if stop.is_some_and(|stop| stop()) {
            return Err(ReconfigError::Physics(SimError::Cancelled));
        }
        if expanded >= settings.max_expansions {
            return Err(ReconfigError::Unreachable { expanded, exhausted: false });
        }
        expanded += 1;
        let current = nodes[order].0.clone();
        for (mv, next) in moves(sim, robot, &current, settings) {
            let key = next.key();
            let g_next = g + 1;
            match index.get(&key) {
                Some(&i) if nodes[i].2 <= g_next => continue,
                Some(&i) => {
                    nodes[i] = (next, Some((order, mv)), g_next);
                    open.push(Open { f: g_next + h(&nodes[i].0), g: g_next, order: i });
                }
                None => {
                    let i = nodes.len();
                    index.insert(key, i);
                    let f = g_next + h(&next);
                    nodes.push((next, Some((order, mv)), g_next));
                    open.push(Open { f, g: g_next, order: i });
                }
            }
        }
    }
    Err(ReconfigError::Unreachable { expanded, exhausted: true })
}

/// Runs `sequence` in physics from `state`, each motion planned again from where the robot
/// really is ([`plan_pivot_until`], at the angles the search chose) and confirmed; the
/// motions, the last one's end state the robot's.
pub fn confirm(
    sim: &Simulator,
    state: &SimState,
    sequence: &Sequence,
    settings: &MotionSettings,
) -> Result<Vec<Motion>, ReconfigError> {
    confirm_until(sim, state, sequence, settings, None)
}

/// [`confirm`] that gives up with [`SimError::Cancelled`] at the first physics step at which
/// `stop()` is true; the motions confirmed before it are lost with the error, the state the
/// caller had is not.
pub fn confirm_until(
    sim: &Simulator,
    state: &SimState,
    sequence: &Sequence,
    settings: &MotionSettings,
    stop: Option<&dyn Fn() -> bool>,
) -> Result<Vec<Motion>, ReconfigError> {
    match confirm_prefix(sim, state, sequence, settings, stop) {
        (motions, None) => Ok(motions),
        (_, Some(e)) => Err(e),
    }
}

/// [`confirm_until`] that keeps what it confirmed: the motions confirmed in order, up to the
/// first that was not (or the stop), and why that one was not ([`ReconfigError::Motion`]).
pub fn confirm_prefix(
    sim: &Simulator,
    state: &SimState,
    sequence: &Sequence,
    settings: &MotionSettings,
    stop: Option<&dyn Fn() -> bool>,
) -> (Vec<Motion>, Option<ReconfigError>) {
    let mut out: Vec<Motion> = Vec::new();
    for (index, mv) in sequence.moves.iter().enumerate() {
        let at = out.last().map_or(state, |m| &m.rollout.end);
        match plan_pivot_until(sim, at, &mv.pivot(), settings, stop) {
            Ok(motion) => out.push(motion),
            Err(source) => return (out, Some(ReconfigError::Motion { index, source })),
        }
    }
    (out, None)
}
