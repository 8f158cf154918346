//! Recognising a library structure in a robot whose bonds changed ([`Robot::recognise`]), and
//! the robot that structure's description makes of it ([`Robot::as_structure`]): its oscillator
//! network, actuator groups, parameters, stance, heading and reference take over, the modules
//! keep their names.
//!
//! Two robots are the same structure when their modules can be matched one to one so that
//! every bond of one is a bond of the other, between the matched modules' matched faces, with
//! the two blocks turned against each other the same way (a bond's four twists differ). A
//! module may play its part turned round: an M-TRAN module is the same object turned a half
//! turn about its `x` axis (joint axes reversed, side faces swapped, angles negated), about
//! its `y` axis (blocks swapped) or about its `z` axis (both), so matching tries those too.

use super::Robot;
use super::description::{ActuatorDesc, Block, BlockRef, Bond, Connector, Face, ModuleDesc, RobotDescription};
use super::error::RobotError;
use nalgebra::{Isometry3, UnitQuaternion, Vector3};

/// How one module plays a part of a structure: which module, and turned how.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Part {
    /// The module's index in the recognised robot.
    pub module: usize,
    /// Its blocks swapped: the part's block A is the module's block B.
    pub swap: bool,
    /// Its joint axes reversed: the part's angles are the module's negated, its side faces
    /// swapped.
    pub flip: bool,
}

/// Angles within which two bonds' relative turns count as the same, degrees: a bond made in a
/// simulation is within the connector's 11.5 deg; two twists of a bond differ by 90.
const SAME_TURN_DEG: f64 = 30.0;

impl Part {
    /// The module's block that plays the part's block `b`.
    pub fn block(&self, b: Block) -> Block {
        match (self.swap, b) {
            (false, b) => b,
            (true, Block::A) => Block::B,
            (true, Block::B) => Block::A,
        }
    }

    /// The module's face that plays the part's face `f` (of either block).
    pub fn face(&self, f: Face) -> Face {
        match (self.flip, f) {
            (true, Face::SidePlus) => Face::SideMinus,
            (true, Face::SideMinus) => Face::SidePlus,
            (_, f) => f,
        }
    }

    /// The half turn (in the module's own frame) from the module's link frame to the part's.
    fn turn(&self) -> UnitQuaternion<f64> {
        let axis = match (self.swap, self.flip) {
            (false, false) => return UnitQuaternion::identity(),
            (false, true) => Vector3::x_axis(),
            (true, false) => Vector3::y_axis(),
            (true, true) => Vector3::z_axis(),
        };
        UnitQuaternion::from_axis_angle(&axis, std::f64::consts::PI)
    }

    /// The part's link frame, given the module's.
    pub fn link(&self, module_link: &Isometry3<f64>) -> Isometry3<f64> {
        module_link * Isometry3::from_parts(Default::default(), self.turn())
    }

    /// The part's physical angles `(q_A, q_B)`, given the module's (any unit).
    pub fn angles(&self, q: [f64; 2]) -> [f64; 2] {
        let q = if self.swap { [q[1], q[0]] } else { q };
        if self.flip { [-q[0], -q[1]] } else { q }
    }

    /// The part's frame of its block `b`, given the module's block frames (A, B).
    pub fn block_frame(&self, blocks: &[Isometry3<f64>; 2], b: Block) -> Isometry3<f64> {
        blocks[self.block(b).index()] * Isometry3::from_parts(Default::default(), self.turn())
    }
}

/// How a robot is a library structure ([`Robot::recognise`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Recognition {
    /// The structure's name.
    pub structure: String,
    /// Per module of the structure, in its order, the module that plays it.
    pub parts: Vec<Part>,
}

impl Recognition {
    /// Which way is up for `structure` played so, with the modules' link frames `links` (in
    /// the recognised robot's module order, any world frame whose `z` is up): the world
    /// direction of the structure's own up (its assembled frame's `z`), placed by its reference
    /// module's link. Its `z` component is 1 for the structure standing as it was described
    /// (as its stances and gaits were learned), -1 for it lying upside down.
    ///
    /// # Panics
    /// Where the recognition was made for another structure, or `links` has fewer frames
    /// than the recognised robot has modules.
    pub fn up(&self, structure: &Robot, links: &[Isometry3<f64>]) -> Vector3<f64> {
        debug_assert_eq!(self.structure, structure.name(), "a recognition of another structure");
        let body = &structure.bodies()[structure.reference_body()];
        let reference = body.link_of.expect("the reference body is a link");
        let part = &self.parts[reference];
        (part.link(&links[part.module]) * body.pose.inverse()).rotation * Vector3::z()
    }
}

impl Robot {
    /// How this robot is `structure`, if it is: its modules matched one to one with the
    /// structure's so that every bond of the structure is one of this robot's, between the
    /// matched faces and turned the same way (see the module docs). Joint angles do not matter.
    /// The first match in a fixed order: the structure's first module played unturned by this
    /// robot's first module that can, then turned (so that a match keeping every module's
    /// blocks and faces as they are named is found where there is one, the chain read the way
    /// it runs), whichever way up that has the structure lie: [`Robot::recognitions`] gives
    /// every way, [`Recognition::up`] which way up each stands.
    pub fn recognise(&self, structure: &Robot) -> Option<Recognition> {
        self.recognitions(structure).into_iter().next()
    }

    /// Every way this robot is `structure`, in [`Robot::recognise`]'s order (the first is
    /// its answer), each once: a symmetric structure has several (a chain, read from either
    /// end). Bonds do not say which way up a structure lies: [`Recognition::up`] does.
    pub fn recognitions(&self, structure: &Robot) -> Vec<Recognition> {
        let n = self.module_count();
        let mut out: Vec<Recognition> = Vec::new();
        if structure.module_count() != n || structure.desc.bonds.len() != self.desc.bonds.len() {
            return out;
        }
        let ways = [(false, false), (false, true), (true, false), (true, true)];
        for (swap, flip) in ways {
            for root in 0..n {
                // Each root and turn gives at most one match, and matches with other roots or
                // turns differ in their first part: none is found twice.
                if let Some(parts) = self.match_from(structure, Part { module: root, swap, flip }) {
                    out.push(Recognition { structure: structure.name().to_string(), parts });
                }
            }
        }
        out
    }

    /// The match that has the structure's module 0 played by `root`, if there is one: each
    /// bond of the structure from a module matched already names the connector of this robot
    /// it must be, and that connector's partner the next module and how it is turned.
    fn match_from(&self, structure: &Robot, root: Part) -> Option<Vec<Part>> {
        let n = self.module_count();
        let mut parts: Vec<Option<Part>> = vec![None; n];
        let mut used = vec![false; n];
        parts[0] = Some(root);
        used[root.module] = true;
        let mut queue = vec![0usize];
        while let Some(s) = queue.pop() {
            let part = parts[s]?;
            for bond in &structure.desc.bonds {
                let (mine, other) = if structure.module_index(&bond.0.module) == Some(s) {
                    (&bond.0, &bond.1)
                } else if structure.module_index(&bond.1.module) == Some(s) {
                    (&bond.1, &bond.0)
                } else {
                    continue;
                };
                let t = structure.module_index(&other.module)?;
                let here = Connector {
                    module: self.desc.modules[part.module].name.clone(),
                    block: part.block(mine.block),
                    face: part.face(mine.face),
                };
                let there = self.partner(&here)?;
                let m = self.module_index(&there.module)?;
                let swap = there.block != other.block;
                let p = [false, true]
                    .into_iter()
                    .map(|flip| Part { module: m, swap, flip })
                    .filter(|p| p.face(other.face) == there.face)
                    .find(|p| self.turned_alike(structure, (&part, mine), (p, other)))?;
                match parts[t] {
                    Some(q) if q == p => {}
                    Some(_) => return None,
                    None if used[m] => return None,
                    None => {
                        parts[t] = Some(p);
                        used[m] = true;
                        queue.push(t);
                    }
                }
            }
        }
        parts.into_iter().collect()
    }

    /// The connector bonded to `c`, if any.
    fn partner(&self, c: &Connector) -> Option<&Connector> {
        self.desc.bonds.iter().find_map(|Bond(a, b)| {
            if a == c {
                Some(b)
            } else if b == c {
                Some(a)
            } else {
                None
            }
        })
    }

    /// Whether the structure's bond between `(_, a)` and `(_, b)` turns its two blocks against
    /// each other as this robot's bond between the parts `pa` and `pb` plays them.
    fn turned_alike(&self, structure: &Robot, (pa, a): (&Part, &Connector), (pb, b): (&Part, &Connector)) -> bool {
        let ia = structure.module_index(&a.module).expect("a bonded module");
        let ib = structure.module_index(&b.module).expect("a bonded module");
        let s = structure.block_poses[ia][a.block.index()].rotation.inverse()
            * structure.block_poses[ib][b.block.index()].rotation;
        let mine = pa.block_frame(&self.block_poses[pa.module], a.block).rotation.inverse()
            * pb.block_frame(&self.block_poses[pb.module], b.block).rotation;
        s.angle_to(&mine).to_degrees() <= SAME_TURN_DEG
    }

    /// `structure`'s description played by this robot's modules as `how` matches them
    /// ([`Robot::recognise`]): the structure's modules, bonds, actuators, oscillator edges,
    /// reference, heading, forward direction and stance, each module named as the one that
    /// plays it; assembled as the structure is (so its hold input is the structure's). A
    /// simulation carries the modules' poses into it with [`Part::link`] and [`Part::angles`].
    /// [`RobotError::NotStructure`] where `how` is not a matching of this robot with
    /// `structure` (made for another robot or structure).
    pub fn as_structure(&self, structure: &Robot, how: &Recognition) -> Result<RobotDescription, RobotError> {
        let mut played: Vec<usize> = how.parts.iter().map(|p| p.module).collect();
        played.sort_unstable();
        if how.structure != structure.name()
            || played != (0..self.module_count()).collect::<Vec<_>>()
            || structure.module_count() != self.module_count()
        {
            return Err(RobotError::NotStructure { structure: structure.name().to_string() });
        }
        let name = |s: &str| {
            let i = structure.module_index(s).expect("a module of the structure");
            self.desc.modules[how.parts[i].module].name.clone()
        };
        let connector = |c: &Connector| Connector { module: name(&c.module), ..c.clone() };
        let d = &structure.desc;
        Ok(RobotDescription {
            name: d.name.clone(),
            modules: d.modules.iter().map(|m| ModuleDesc { name: name(&m.name), ..m.clone() }).collect(),
            bonds: d.bonds.iter().map(|Bond(a, b)| Bond(connector(a), connector(b))).collect(),
            actuators: d.actuators.iter().map(|a| ActuatorDesc { module: name(&a.module), ..a.clone() }).collect(),
            edges: d.edges.clone(),
            reference: name(&d.reference),
            heading: d.heading.iter().map(|h| BlockRef { module: name(&h.module), block: h.block }).collect(),
            forward: d.forward,
            stance: d.stance.clone(),
            derived: d.derived.clone(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Robot;

    fn caterpillar5() -> Robot {
        Robot::builtin("caterpillar5").expect("built in")
    }

    /// `desc` with module `i`'s record written as the part `(swap, flip)` of it sees the
    /// module: the same object, its link frame turned a half turn, its angles, blocks, faces
    /// and actuator signs relabelled.
    fn turned(desc: &mut RobotDescription, i: usize, swap: bool, flip: bool) {
        let p = Part { module: i, swap, flip };
        let m = desc.modules[i].clone();
        let v = |a: [f64; 3]| Vector3::new(a[0], a[1], a[2]);
        let (x, y) = (v(m.x_axis), v(m.joint_axis));
        let to_world = |u: Vector3<f64>| x * u.x + y * u.y + x.cross(&y) * u.z;
        let (nx, ny) = (to_world(p.turn() * Vector3::x()), to_world(p.turn() * Vector3::y()));
        desc.modules[i] =
            ModuleDesc { x_axis: nx.into(), joint_axis: ny.into(), angles: p.angles(m.angles), ..m.clone() };
        for Bond(a, b) in desc.bonds.iter_mut() {
            for c in [a, b] {
                if c.module == m.name {
                    c.block = p.block(c.block);
                    c.face = p.face(c.face);
                }
            }
        }
        for a in desc.actuators.iter_mut().filter(|a| a.module == m.name) {
            a.block = p.block(a.block);
            if flip {
                a.sign = -a.sign;
            }
        }
        for h in desc.heading.iter_mut().filter(|h| h.module == m.name) {
            h.block = p.block(h.block);
        }
    }

    #[test]
    fn a_structure_is_itself_and_not_another() {
        let c5 = caterpillar5();
        let r = c5.recognise(&c5).expect("itself");
        assert_eq!(r.structure, "caterpillar5");
        assert_eq!(r.parts.iter().map(|p| p.module).collect::<Vec<_>>(), vec![0, 1, 2, 3, 4], "{r:?}");
        assert!(r.parts.iter().all(|p| !p.swap && !p.flip), "{r:?}");
        let c3 = Robot::builtin("caterpillar3").expect("built in");
        assert!(c5.recognise(&c3).is_none());
        let mini = Robot::builtin("mini_walker").expect("built in");
        assert!(mini.recognise(&c5).is_none(), "five modules, another shape");
        let c9 = Robot::builtin("caterpillar9").expect("built in");
        assert!(Robot::nine_module().recognise(&c9).is_none() && c9.recognise(&Robot::nine_module()).is_none());
        assert!(c9.recognise(&c9).is_some());
    }

    /// `c5` with modules turned round as `turns` says (module, swap, flip), renamed and listed
    /// backwards, is recognised as `c5`, each module's part the structure's module moved by one
    /// rigid motion.
    fn recognised_turned_round(c5: &Robot, turns: &[(usize, bool, bool)]) {
        let mut d = c5.description().clone();
        for &(i, swap, flip) in turns {
            turned(&mut d, i, swap, flip);
        }
        assert_ne!(d.bonds, c5.description().bonds, "the records and bonds say other blocks and faces");
        // The same object: each block's faces are where they were.
        let again = Robot::new(d.clone()).expect("a valid description");
        for (m, before) in c5.description().modules.iter().enumerate() {
            for b in [Block::A, Block::B] {
                let q = |r: &Robot, blk: Block| r.block_pose(m, blk).translation.vector;
                let found = [Block::A, Block::B].iter().any(|&o| (q(&again, o) - q(c5, b)).norm() < 1e-9);
                assert!(found, "{}.{b:?} moved", before.name);
            }
        }
        for (k, m) in d.modules.iter_mut().enumerate() {
            let new = format!("X{}", 20 - k);
            for Bond(a, b) in d.bonds.iter_mut() {
                for c in [a, b] {
                    if c.module == m.name {
                        c.module = new.clone();
                    }
                }
            }
            for a in d.actuators.iter_mut().filter(|a| a.module == m.name) {
                a.module = new.clone();
            }
            for h in d.heading.iter_mut().filter(|h| h.module == m.name) {
                h.module = new.clone();
            }
            if d.reference == m.name {
                d.reference = new.clone();
            }
            m.name = new;
        }
        d.modules.reverse();
        let other = Robot::new(d).expect("a valid description");
        let r = other.recognise(c5).expect("the same structure");
        let mut played: Vec<usize> = r.parts.iter().map(|p| p.module).collect();
        played.sort_unstable();
        assert_eq!(played, (0..c5.module_count()).collect::<Vec<_>>(), "each module plays one part: {r:?}");
        // Each module's part is the structure's module moved by one rigid motion (the chain as
        // it lies, or turned end for end and upside down: the structure is symmetric so): the
        // turn from each structure module's link to its part's is the same for all.
        let frame = |m: &ModuleDesc| {
            let (x, y) = (Vector3::from(m.x_axis), Vector3::from(m.joint_axis));
            nalgebra::Rotation3::from_basis_unchecked(&[x, y, x.cross(&y)])
        };
        let motions: Vec<nalgebra::Rotation3<f64>> = r
            .parts
            .iter()
            .zip(&c5.description().modules)
            .map(|(p, s)| {
                let played = frame(&other.description().modules[p.module]) * p.turn().to_rotation_matrix();
                played * frame(s).inverse()
            })
            .collect();
        for g in &motions {
            assert!(g.angle_to(&motions[0]) < 1e-9, "{:?} against {:?}", g, motions[0]);
        }
        // A part's link frame and angles put its blocks where the module's are.
        for p in &r.parts {
            let m = &other.description().modules[p.module];
            let (x, y) = (Vector3::from(m.x_axis), Vector3::from(m.joint_axis));
            let rot = nalgebra::Rotation3::from_basis_unchecked(&[x, y, x.cross(&y)]);
            let link =
                Isometry3::from_parts(Vector3::from(m.position).into(), UnitQuaternion::from_rotation_matrix(&rot));
            let q = p.angles(m.angles.map(f64::to_radians));
            for (k, b) in [Block::A, Block::B].into_iter().enumerate() {
                let part_block = super::super::geometry::block_frame(&p.link(&link), b, q[k]);
                let module_block = other.block_pose(p.module, p.block(b));
                assert!((part_block.translation.vector - module_block.translation.vector).norm() < 1e-9, "{p:?} {b:?}");
                let turned = module_block.rotation * p.turn();
                assert!(part_block.rotation.angle_to(&turned) < 1e-9, "{p:?} {b:?}");
            }
        }
        // The structure's description played by them: the same actuators on the same joints.
        let played = Robot::new(other.as_structure(c5, &r).expect("its own matching")).expect("a valid description");
        let c3 = Robot::builtin("caterpillar3").expect("built in");
        assert!(other.as_structure(&c3, &r).is_err(), "a matching made for another structure");
        assert_eq!(played.space(), c5.space());
        assert_eq!(played.actuator_names(), c5.actuator_names());
    }

    #[test]
    fn modules_turned_round_renamed_and_reordered_still_make_the_structure() {
        // Every way of turning a module round, on a chain and on the walker (side bonds, a
        // module folded at its neutral angles).
        recognised_turned_round(&caterpillar5(), &[(1, false, true), (2, true, false), (3, true, true)]);
        let walker = Robot::nine_module();
        recognised_turned_round(&walker, &[(0, false, true), (1, true, false), (3, true, true), (8, false, true)]);
    }

    #[test]
    fn a_shape_lying_upside_down_is_told_from_the_shape_standing() {
        // folded3, a U lying flat: turned upside down it has the same bonds and footprint, but
        // its stances and gaits were learned the right way up.
        let folded = Robot::builtin("folded3").expect("built in");
        let links_of = |r: &Robot| {
            let mut links = vec![Isometry3::identity(); r.module_count()];
            for b in r.bodies() {
                if let Some(m) = b.link_of {
                    links[m] = b.pose;
                }
            }
            links
        };
        let links = links_of(&folded);
        let ways = folded.recognitions(&folded);
        assert_eq!(ways.len(), 1, "no other way of playing it: {ways:?}");
        assert_eq!(Some(&ways[0]), folded.recognise(&folded).as_ref());
        assert!((ways[0].up(&folded, &links).z - 1.0).abs() < 1e-9, "as described: upright");
        let over = Isometry3::rotation(Vector3::x() * std::f64::consts::PI);
        let upside_down: Vec<Isometry3<f64>> = links.iter().map(|l| over * l).collect();
        assert!((ways[0].up(&folded, &upside_down).z + 1.0).abs() < 1e-9, "turned over: upside down");
        // A chain of end-to-end bonds is read from either end, and either way up: turned a
        // half turn about its length it is the same chain.
        let c5 = caterpillar5();
        let ways = c5.recognitions(&c5);
        assert_eq!(ways.len(), 4, "{ways:?}");
        let ups: Vec<f64> = ways.iter().map(|w| w.up(&c5, &links_of(&c5)).z.round()).collect();
        // As described; turned about its length; end for end about its pitch axes (upside
        // down); end for end about the vertical.
        assert_eq!(ups, vec![1.0, -1.0, -1.0, 1.0], "{ways:?}");
        // Taking over, the modules play it the right way up: lying upside down, every module
        // plays its part turned over.
        let upside_down: Vec<Isometry3<f64>> = links_of(&c5).iter().map(|l| over * l).collect();
        let angles: Vec<[f64; 2]> = c5.description().modules.iter().map(|m| m.angles).collect();
        let change = super::super::BondChange { becomes: Some(c5.description().clone()), ..Default::default() };
        let (_, parts) = c5.rebonded_as(&upside_down, &angles, &change).expect("the same chain");
        let parts = parts.expect("a structure took over");
        assert!(parts.iter().all(|p| p.flip && !p.swap), "{parts:?}");
        let (_, parts) = c5.rebonded_as(&links_of(&c5), &angles, &change).expect("the same chain");
        assert!(parts.expect("a structure took over").iter().all(|p| !p.flip && !p.swap));
    }

    #[test]
    fn a_bond_twisted_a_quarter_turn_is_another_structure() {
        let c5 = caterpillar5();
        let mut d = c5.description().clone();
        // C5 (a pitch module at the head) turned a quarter turn about the chain: its joints
        // yaw, as C4's do.
        d.modules[4].joint_axis = [0.0, 0.0, 1.0];
        let twisted = Robot::new(d).expect("a valid description");
        assert!(twisted.recognise(&c5).is_none());
    }
}
