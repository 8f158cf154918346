//! Robot descriptions: which M-TRAN modules, where, bonded how, and which shared parameters
//! drive each joint.
//!
//! A [`RobotDescription`] is the serialisable form (RON, see `scenarios/robots/`); a
//! [`Robot`] is a validated description together with what follows from it: the rigid bodies
//! (bonded blocks merged), the tree of joints, and the oscillator network.
//!
//! # Geometry of one module
//! A module has a link and two blocks, A and B. In the module frame (origin at the middle of the
//! link, `x` from A's joint axis to B's, `y` along the joint axes) block A's centre is at
//! `(-1/2, 0, 0)` u and block B's at `(+1/2, 0, 0)`; each block turns about the `y` axis through
//! its centre by its *physical angle* `q` (block relative to link, right-handed about `y`,
//! limited to +-90 deg). A block's frame is the module frame moved to the block's centre and
//! turned by `q`. Its connectors, in the block frame: the end face at `(-1/2, 0, 0)` (A) or
//! `(+1/2, 0, 0)` (B) facing away from the link, and the side faces at `(0, +-1/2, 0)` facing
//! `+-y`.
//!
//! An actuator's output `a` (degrees, from the oscillators) sets the physical angle
//! `q = sign * a`: the sign is the joint's convention (for the nine-module robot, positive `a`
//! bends every leg toward the ground).

use crate::network::{Edge, NetworkError, NodeId, OscillatorNetwork};
use crate::oscillator::{DEFAULT_GAIN, Drive, Oscillators};
use crate::params::{CoherentParams, ParamName};
use crate::source::{SourceError, from_ron_file, from_ron_str};
use crate::units::deg;
use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;
use thiserror::Error;

/// The joint range of every M-TRAN joint, degrees: `[-JOINT_LIMIT_DEG, +JOINT_LIMIT_DEG]`.
pub const JOINT_LIMIT_DEG: f64 = 90.0;

/// One of a module's two blocks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Block {
    /// The active block.
    A,
    /// The passive block.
    B,
}

impl Block {
    fn index(self) -> usize {
        match self {
            Block::A => 0,
            Block::B => 1,
        }
    }
}

/// One of a block's three connecting faces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Face {
    /// The flat face pointing away from the link.
    End,
    /// The side face whose normal is the joint axis (`+y` of the module).
    SidePlus,
    /// The side face whose normal is minus the joint axis.
    SideMinus,
}

/// A connector: one face of one block of a named module.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Connector {
    /// The module's name.
    pub module: String,
    /// Which block.
    pub block: Block,
    /// Which face.
    pub face: Face,
}

impl std::fmt::Display for Connector {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{:?}.{:?}", self.module, self.block, self.face)
    }
}

/// One module: where its link is and how it is turned, in the assembled robot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModuleDesc {
    /// Unique name.
    pub name: String,
    /// Middle of the link, u.
    pub position: [f64; 3],
    /// Direction from block A's joint axis to block B's.
    pub x_axis: [f64; 3],
    /// Direction of the joint axes (perpendicular to `x_axis`).
    pub joint_axis: [f64; 3],
    /// Physical angles `(q_A, q_B)` of the two joints in the assembled robot, degrees.
    #[serde(default)]
    pub angles: [f64; 2],
}

/// A rigid magnetic bond between two connectors of different modules.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bond(pub Connector, pub Connector);

/// An actuator: the motor of one joint (one block of one module), and the shared amplitude and
/// offset it takes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorDesc {
    /// Unique name (also the oscillator's name).
    pub name: String,
    /// The module.
    pub module: String,
    /// The block whose joint this actuator drives.
    pub block: Block,
    /// `+1` or `-1`: the physical angle is `sign * a`.
    pub sign: f64,
    /// The shared amplitude, one of `alpha1..6`.
    pub alpha: ParamName,
    /// The shared offset, one of `beta1..6`.
    pub beta: ParamName,
}

/// An oscillator edge `from -> to`: it carries `sign * phi`, the phase difference
/// `theta_from - theta_to` converges to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EdgeDesc {
    /// The leading actuator.
    pub from: String,
    /// The following actuator.
    pub to: String,
    /// The shared phase difference, one of `phi1..5`.
    pub phi: ParamName,
    /// `+1` (default) or `-1`.
    #[serde(default = "one")]
    pub sign: f64,
}

fn one() -> f64 {
    1.0
}

fn default_forward() -> [f64; 3] {
    [1.0, 0.0, 0.0]
}

/// A block named by module and block.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlockRef {
    /// The module's name.
    pub module: String,
    /// Which block.
    pub block: Block,
}

/// The serialisable description of a modular robot. Validate it with [`Robot::new`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotDescription {
    /// A name for messages and file names.
    pub name: String,
    /// The modules.
    pub modules: Vec<ModuleDesc>,
    /// The bonds between modules.
    pub bonds: Vec<Bond>,
    /// One actuator per joint (two per module).
    pub actuators: Vec<ActuatorDesc>,
    /// The oscillator network: a tree over the actuators.
    pub edges: Vec<EdgeDesc>,
    /// The module whose link frame is the robot's position for planning.
    pub reference: String,
    /// The blocks whose mean forward direction is the robot's heading.
    pub heading: Vec<BlockRef>,
    /// The robot's forward direction in the assembled description (default `+x`).
    #[serde(default = "default_forward")]
    pub forward: [f64; 3],
}

/// Why a robot description is not valid. Each variant names the culprit.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum RobotError {
    /// The file could not be read or is not valid RON for a description.
    #[error(transparent)]
    Source(#[from] SourceError),
    /// Two items of one kind share a name.
    #[error("two {kind} are named `{name}`")]
    DuplicateName {
        /// `modules` or `actuators`.
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// A reference to a module that does not exist.
    #[error("{context} names unknown module `{module}`")]
    UnknownModule {
        /// Where the reference is.
        context: String,
        /// The name.
        module: String,
    },
    /// An edge names an actuator that does not exist.
    #[error("edge {edge} names unknown actuator `{actuator}`")]
    UnknownActuator {
        /// Index of the edge.
        edge: usize,
        /// The name.
        actuator: String,
    },
    /// A module's axes are zero, non-finite or not perpendicular, or a value is not finite.
    #[error("module `{module}`: {what}")]
    BadModule {
        /// The module.
        module: String,
        /// What is wrong.
        what: String,
    },
    /// A connector appears in two bonds.
    #[error("connector {connector} is used by bond {first} and again by bond {second}")]
    ConnectorUsedTwice {
        /// The connector.
        connector: String,
        /// The first bond using it.
        first: usize,
        /// The second.
        second: usize,
    },
    /// A bond joins two connectors of the same module.
    #[error("bond {bond} joins module `{module}` to itself")]
    BondInsideModule {
        /// Index of the bond.
        bond: usize,
        /// The module.
        module: String,
    },
    /// A bond's two faces are not face to face in the assembled robot.
    #[error("bond {bond}: faces {a} and {b} do not meet ({distance:.3} u apart, normals at {angle_deg:.1} deg)")]
    FacesDoNotMeet {
        /// Index of the bond.
        bond: usize,
        /// First connector.
        a: String,
        /// Second connector.
        b: String,
        /// Distance between the face centres, u.
        distance: f64,
        /// Angle between one normal and the other's opposite, degrees.
        angle_deg: f64,
    },
    /// The modules do not form one piece.
    #[error("the robot is in two pieces: module `{module}` is not connected to module `{first}`")]
    TwoPieces {
        /// The first module.
        first: String,
        /// A module not connected to it.
        module: String,
    },
    /// A bond closes a kinematic loop through one or more joints.
    #[error("bond {bond} ({a} to {b}) closes a kinematic loop")]
    KinematicLoop {
        /// Index of the bond.
        bond: usize,
        /// First connector.
        a: String,
        /// Second connector.
        b: String,
    },
    /// A joint has no actuator.
    #[error("the joint of block {block:?} of module `{module}` has no actuator")]
    JointWithoutActuator {
        /// The module.
        module: String,
        /// The block.
        block: Block,
    },
    /// A joint has two actuators.
    #[error("actuators `{first}` and `{second}` both drive block {block:?} of module `{module}`")]
    JointWithTwoActuators {
        /// The module.
        module: String,
        /// The block.
        block: Block,
        /// The first actuator.
        first: String,
        /// The second.
        second: String,
    },
    /// An actuator or edge names a parameter of the wrong kind, or a sign that is not +-1.
    #[error("{context}: {what}")]
    BadParameter {
        /// The actuator or edge.
        context: String,
        /// What is wrong.
        what: String,
    },
    /// The oscillator edges are not a tree over the actuators.
    #[error("oscillator network: {message}")]
    Network {
        /// The network's own error.
        source: NetworkError,
        /// The same, with actuator names.
        message: String,
    },
    /// The reference module or the heading blocks are missing or unusable.
    #[error("{0}")]
    BadReference(String),
}

/// A rigid body of the robot: either bonded blocks (one or more) or one module's link.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyInfo {
    /// A name for messages: the blocks' names joined by `+`, or `<module>.link`.
    pub name: String,
    /// The blocks merged into this body, as (module index, block); empty for a link.
    pub blocks: Vec<(usize, Block)>,
    /// The module whose link this body is, if it is a link.
    pub link_of: Option<usize>,
    /// The body's frame in the assembled robot, u.
    pub pose: Isometry3<f64>,
}

/// One revolute joint, oriented from parent to child in the tree rooted at body 0.
#[derive(Clone, Debug, PartialEq)]
pub struct JointInfo {
    /// Parent body index.
    pub parent: usize,
    /// Child body index (children come after their parents).
    pub child: usize,
    /// The module.
    pub module: usize,
    /// The block whose joint this is.
    pub block: Block,
    /// The actuator driving it (index into the description's actuators and the oscillators).
    pub actuator: usize,
    /// The joint axis in the assembled robot (unit, the module's `y`).
    pub axis: Vector3<f64>,
    /// A point on the axis (the block's centre), u.
    pub anchor: Point3<f64>,
    /// `+1` if the child turns by `+q` about `axis` relative to the parent, `-1` if by `-q`.
    pub direction: f64,
    /// The physical angle in the assembled robot, radians.
    pub assembled_angle: f64,
    /// The actuator's sign: `q = sign * a`.
    pub sign: f64,
}

/// A validated robot description and what follows from it.
#[derive(Clone, Debug)]
pub struct Robot {
    desc: RobotDescription,
    bodies: Vec<BodyInfo>,
    joints: Vec<JointInfo>,
    network: Arc<OscillatorNetwork>,
    reference_body: usize,
    heading: Vec<(usize, Vector3<f64>)>,
    block_poses: Vec<[Isometry3<f64>; 2]>,
}

/// The nine-module description shipped in `scenarios/robots/nine_module.ron`.
pub const NINE_MODULE_RON: &str = include_str!("../../../scenarios/robots/nine_module.ron");

fn vec3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// Frame of one block in the assembled robot.
fn block_frame(module: &Isometry3<f64>, block: Block, angle: f64) -> Isometry3<f64> {
    let x = match block {
        Block::A => -0.5,
        Block::B => 0.5,
    };
    module
        * Isometry3::from_parts(
            Translation3::new(x, 0.0, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), angle),
        )
}

/// A face's centre and outward normal in its block's frame.
fn face_local(block: Block, face: Face) -> (Point3<f64>, Vector3<f64>) {
    match (block, face) {
        (Block::A, Face::End) => (Point3::new(-0.5, 0.0, 0.0), -Vector3::x()),
        (Block::B, Face::End) => (Point3::new(0.5, 0.0, 0.0), Vector3::x()),
        (_, Face::SidePlus) => (Point3::new(0.0, 0.5, 0.0), Vector3::y()),
        (_, Face::SideMinus) => (Point3::new(0.0, -0.5, 0.0), -Vector3::y()),
    }
}

struct UnionFind(Vec<usize>);
impl UnionFind {
    fn new(n: usize) -> Self {
        Self((0..n).collect())
    }
    fn find(&mut self, mut x: usize) -> usize {
        while self.0[x] != x {
            self.0[x] = self.0[self.0[x]];
            x = self.0[x];
        }
        x
    }
    fn union(&mut self, a: usize, b: usize) -> bool {
        let (a, b) = (self.find(a), self.find(b));
        self.0[a] = b;
        a != b
    }
}

impl RobotDescription {
    /// Parses a description from RON text; `file` labels errors.
    pub fn from_ron(text: &str, file: &str) -> Result<Self, RobotError> {
        Ok(from_ron_str(text, file)?)
    }

    /// Reads a description from a RON file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, RobotError> {
        Ok(from_ron_file(path.as_ref())?)
    }

    /// The description as pretty RON.
    pub fn to_ron(&self) -> String {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default()).expect("a description always serialises")
    }
}

impl Robot {
    /// The nine-module coherent configuration of the paper's Fig. 3 (MODEL.md section 3).
    pub fn nine_module() -> Self {
        let desc =
            RobotDescription::from_ron(NINE_MODULE_RON, "nine_module.ron").expect("the shipped description parses");
        Robot::new(desc).expect("the shipped description is valid")
    }

    /// Reads and validates a description file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, RobotError> {
        Robot::new(RobotDescription::load(path)?)
    }

    /// Validates a description: names unique and known, module axes sound, each connector used
    /// once, bonds between different modules and face to face, one piece, no kinematic loop,
    /// one actuator per joint with shared parameters of the right kind, and a tree of
    /// oscillator edges.
    pub fn new(desc: RobotDescription) -> Result<Self, RobotError> {
        let mut module_ix = HashMap::new();
        for (i, m) in desc.modules.iter().enumerate() {
            if module_ix.insert(m.name.clone(), i).is_some() {
                return Err(RobotError::DuplicateName { kind: "modules", name: m.name.clone() });
            }
        }
        if desc.modules.is_empty() {
            return Err(RobotError::BadReference("the robot has no modules".into()));
        }
        let find_module = |context: String, name: &str| {
            module_ix.get(name).copied().ok_or_else(|| RobotError::UnknownModule { context, module: name.to_string() })
        };

        // Module frames and block frames.
        let mut block_poses = Vec::with_capacity(desc.modules.len());
        let mut module_poses = Vec::with_capacity(desc.modules.len());
        for m in &desc.modules {
            let bad = |what: &str| RobotError::BadModule { module: m.name.clone(), what: what.to_string() };
            let all = m.position.iter().chain(&m.x_axis).chain(&m.joint_axis).chain(&m.angles);
            if all.clone().any(|v| !v.is_finite()) {
                return Err(bad("a position, axis or angle is not a finite number"));
            }
            let (x, y) = (vec3(m.x_axis), vec3(m.joint_axis));
            if x.norm() < 1e-9 || y.norm() < 1e-9 {
                return Err(bad("an axis is zero"));
            }
            let (x, y) = (x.normalize(), y.normalize());
            if x.dot(&y).abs() > 1e-6 {
                return Err(bad("x_axis and joint_axis are not perpendicular"));
            }
            if m.angles.iter().any(|a| a.abs() > JOINT_LIMIT_DEG + 1e-9) {
                return Err(bad("an assembled angle is outside +-90 deg"));
            }
            let rot = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, x.cross(&y)]));
            let pose = Isometry3::from_parts(
                Translation3::new(m.position[0], m.position[1], m.position[2]),
                UnitQuaternion::from_rotation_matrix(&rot),
            );
            block_poses
                .push([block_frame(&pose, Block::A, deg(m.angles[0])), block_frame(&pose, Block::B, deg(m.angles[1]))]);
            module_poses.push(pose);
        }

        // Bonds: connectors used once, different modules, faces meeting; loops and pieces.
        let n = desc.modules.len();
        let node_block = |m: usize, b: Block| 3 * m + b.index(); // 3m: A, 3m+1: B, 3m+2: link
        let mut full = UnionFind::new(3 * n);
        for m in 0..n {
            full.union(node_block(m, Block::A), 3 * m + 2);
            full.union(node_block(m, Block::B), 3 * m + 2);
        }
        let mut rigid = UnionFind::new(3 * n);
        let mut used: HashMap<(usize, Block, Face), usize> = HashMap::new();
        for (k, Bond(a, b)) in desc.bonds.iter().enumerate() {
            let ma = find_module(format!("bond {k}"), &a.module)?;
            let mb = find_module(format!("bond {k}"), &b.module)?;
            for (c, m) in [(a, ma), (b, mb)] {
                if let Some(&first) = used.get(&(m, c.block, c.face)) {
                    return Err(RobotError::ConnectorUsedTwice { connector: c.to_string(), first, second: k });
                }
                used.insert((m, c.block, c.face), k);
            }
            if ma == mb {
                return Err(RobotError::BondInsideModule { bond: k, module: a.module.clone() });
            }
            let face = |c: &Connector, m: usize| {
                let pose = block_poses[m][c.block.index()];
                let (p, nrm) = face_local(c.block, c.face);
                (pose * p, pose * nrm)
            };
            let ((pa, na), (pb, nb)) = (face(a, ma), face(b, mb));
            let distance = (pa - pb).norm();
            let angle_deg = na.angle(&(-nb)).to_degrees();
            if distance > 1e-3 || angle_deg > 0.1 {
                return Err(RobotError::FacesDoNotMeet {
                    bond: k,
                    a: a.to_string(),
                    b: b.to_string(),
                    distance,
                    angle_deg,
                });
            }
            let (xa, xb) = (node_block(ma, a.block), node_block(mb, b.block));
            if rigid.find(xa) == rigid.find(xb) {
                continue; // a redundant rigid bond: harmless
            }
            if !full.union(xa, xb) {
                return Err(RobotError::KinematicLoop { bond: k, a: a.to_string(), b: b.to_string() });
            }
            rigid.union(xa, xb);
        }
        for m in 1..n {
            if full.find(3 * m) != full.find(0) {
                return Err(RobotError::TwoPieces {
                    first: desc.modules[0].name.clone(),
                    module: desc.modules[m].name.clone(),
                });
            }
        }

        // Actuators: one per joint, parameters of the right kind.
        let mut act_ix = HashMap::new();
        let mut joint_act: HashMap<(usize, Block), usize> = HashMap::new();
        for (i, a) in desc.actuators.iter().enumerate() {
            if act_ix.insert(a.name.clone(), i).is_some() {
                return Err(RobotError::DuplicateName { kind: "actuators", name: a.name.clone() });
            }
            let m = find_module(format!("actuator `{}`", a.name), &a.module)?;
            if let Some(&first) = joint_act.get(&(m, a.block)) {
                return Err(RobotError::JointWithTwoActuators {
                    module: a.module.clone(),
                    block: a.block,
                    first: desc.actuators[first].name.clone(),
                    second: a.name.clone(),
                });
            }
            joint_act.insert((m, a.block), i);
            let context = format!("actuator `{}`", a.name);
            if !matches!(a.alpha, ParamName::Alpha(_)) {
                return Err(RobotError::BadParameter {
                    context,
                    what: format!("alpha names `{}`, not a shared amplitude alpha1..6", a.alpha),
                });
            }
            if !matches!(a.beta, ParamName::Beta(_)) {
                return Err(RobotError::BadParameter {
                    context,
                    what: format!("beta names `{}`, not a shared offset beta1..6", a.beta),
                });
            }
            if a.sign != 1.0 && a.sign != -1.0 {
                return Err(RobotError::BadParameter { context, what: format!("sign is {}, not 1 or -1", a.sign) });
            }
        }
        for (m, md) in desc.modules.iter().enumerate() {
            for b in [Block::A, Block::B] {
                if !joint_act.contains_key(&(m, b)) {
                    return Err(RobotError::JointWithoutActuator { module: md.name.clone(), block: b });
                }
            }
        }

        // Oscillator edges.
        let mut edges = Vec::with_capacity(desc.edges.len());
        for (k, e) in desc.edges.iter().enumerate() {
            let look = |name: &str| {
                act_ix
                    .get(name)
                    .copied()
                    .ok_or_else(|| RobotError::UnknownActuator { edge: k, actuator: name.to_string() })
            };
            let (from, to) = (look(&e.from)?, look(&e.to)?);
            let context = format!("edge {k} ({} -> {})", e.from, e.to);
            if !matches!(e.phi, ParamName::Phi(_)) {
                return Err(RobotError::BadParameter {
                    context,
                    what: format!("phi names `{}`, not a shared phase difference phi1..5", e.phi),
                });
            }
            if e.sign != 1.0 && e.sign != -1.0 {
                return Err(RobotError::BadParameter { context, what: format!("sign is {}, not 1 or -1", e.sign) });
            }
            edges.push(Edge { from: NodeId(from), to: NodeId(to) });
        }
        let network = OscillatorNetwork::new(desc.actuators.len(), edges).map_err(|source| {
            let name = |i: usize| desc.actuators.get(i).map_or_else(|| i.to_string(), |a| a.name.clone());
            let edge =
                |k: usize| desc.edges.get(k).map_or_else(|| k.to_string(), |e| format!("{k} ({} -> {})", e.from, e.to));
            let message = match &source {
                NetworkError::Loop { edge: k, .. } => format!("edge {} closes a loop", edge(*k)),
                NetworkError::Disconnected { node } => {
                    format!("actuator `{}` is not connected to actuator `{}`", name(*node), name(0))
                }
                NetworkError::Duplicate { edge: k, first, .. } => {
                    format!("edge {} duplicates edge {}", edge(*k), edge(*first))
                }
                NetworkError::Contradictory { edge: k, first, .. } => {
                    format!("edge {} contradicts edge {}", edge(*k), edge(*first))
                }
                NetworkError::SelfEdge { edge: k, .. } => format!("edge {} couples an actuator to itself", edge(*k)),
                other => other.to_string(),
            };
            RobotError::Network { source, message }
        })?;

        // Rigid bodies: bonded block groups, then links. Body 0 (the root) is the group with
        // the most blocks (the first such).
        let mut groups: Vec<Vec<(usize, Block)>> = Vec::new();
        let mut group_of: HashMap<usize, usize> = HashMap::new();
        for m in 0..n {
            for b in [Block::A, Block::B] {
                let r = rigid.find(node_block(m, b));
                let g = *group_of.entry(r).or_insert_with(|| {
                    groups.push(Vec::new());
                    groups.len() - 1
                });
                groups[g].push((m, b));
            }
        }
        let root_group = (0..groups.len()).max_by_key(|&g| (groups[g].len(), usize::MAX - g)).unwrap_or(0);
        let block_name = |(m, b): (usize, Block)| format!("{}.{:?}", desc.modules[m].name, b);
        let mut all_bodies: Vec<BodyInfo> = groups
            .iter()
            .map(|g| BodyInfo {
                name: g.iter().map(|&x| block_name(x)).collect::<Vec<_>>().join("+"),
                blocks: g.clone(),
                link_of: None,
                pose: block_poses[g[0].0][g[0].1.index()],
            })
            .collect();
        let group_count = all_bodies.len();
        for (m, md) in desc.modules.iter().enumerate() {
            all_bodies.push(BodyInfo {
                name: format!("{}.link", md.name),
                blocks: vec![],
                link_of: Some(m),
                pose: module_poses[m],
            });
        }
        let body_of_block = |m: usize, b: Block| group_of[&rigid.clone_find(node_block(m, b))];
        // Undirected joints: (group body, link body, module, block).
        let mut adjacency: Vec<Vec<(usize, usize, Block)>> = vec![Vec::new(); all_bodies.len()];
        for m in 0..n {
            for b in [Block::A, Block::B] {
                let g = body_of_block(m, b);
                let l = group_count + m;
                adjacency[g].push((l, m, b));
                adjacency[l].push((g, m, b));
            }
        }
        // Breadth-first from the root: new order of bodies, joints parent -> child.
        let mut order = vec![root_group];
        let mut new_index = vec![usize::MAX; all_bodies.len()];
        new_index[root_group] = 0;
        let mut joints = Vec::new();
        let mut head = 0;
        while head < order.len() {
            let body = order[head];
            head += 1;
            for &(other, m, b) in &adjacency[body] {
                if new_index[other] != usize::MAX {
                    continue;
                }
                new_index[other] = order.len();
                order.push(other);
                let md = &desc.modules[m];
                let block_pose = block_poses[m][b.index()];
                let actuator = joint_act[&(m, b)];
                joints.push(JointInfo {
                    parent: new_index[body],
                    child: new_index[other],
                    module: m,
                    block: b,
                    actuator,
                    axis: module_poses[m].rotation * Vector3::y(),
                    anchor: block_pose * Point3::origin(),
                    // The block turns by +q relative to the link.
                    direction: if other >= group_count { -1.0 } else { 1.0 },
                    assembled_angle: deg(md.angles[b.index()]),
                    sign: desc.actuators[actuator].sign,
                });
            }
        }
        debug_assert_eq!(order.len(), all_bodies.len(), "connectivity was checked");
        let bodies: Vec<BodyInfo> = order.iter().map(|&i| all_bodies[i].clone()).collect();

        // Reference and heading.
        let reference = find_module("the reference".into(), &desc.reference)?;
        let reference_body = new_index[group_count + reference];
        if desc.heading.is_empty() {
            return Err(RobotError::BadReference("heading names no block".into()));
        }
        let forward = vec3(desc.forward);
        if !forward.iter().all(|v| v.is_finite()) || forward.xy().norm() < 1e-6 {
            return Err(RobotError::BadReference("forward must be a finite direction with a horizontal part".into()));
        }
        let forward = forward.normalize();
        let mut heading = Vec::new();
        for h in &desc.heading {
            let m = find_module("heading".into(), &h.module)?;
            let body = new_index[body_of_block(m, h.block)];
            heading.push((body, bodies[body].pose.rotation.inverse() * forward));
        }
        Ok(Self { desc, bodies, joints, network: Arc::new(network), reference_body, heading, block_poses })
    }

    /// The description this robot was built from.
    pub fn description(&self) -> &RobotDescription {
        &self.desc
    }

    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.desc.name
    }

    /// Number of modules.
    pub fn module_count(&self) -> usize {
        self.desc.modules.len()
    }

    /// Number of actuators (= joints = oscillators).
    pub fn actuator_count(&self) -> usize {
        self.desc.actuators.len()
    }

    /// Actuator names, in oscillator order.
    pub fn actuator_names(&self) -> Vec<&str> {
        self.desc.actuators.iter().map(|a| a.name.as_str()).collect()
    }

    /// The rigid bodies; body 0 is the root of the joint tree.
    pub fn bodies(&self) -> &[BodyInfo] {
        &self.bodies
    }

    /// The joints in tree order (a parent's joint comes before its children's).
    pub fn joints(&self) -> &[JointInfo] {
        &self.joints
    }

    /// The oscillator network (node `i` is actuator `i`).
    pub fn network(&self) -> &Arc<OscillatorNetwork> {
        &self.network
    }

    /// The frame of a block in the assembled robot, u.
    pub fn block_pose(&self, module: usize, block: Block) -> Isometry3<f64> {
        self.block_poses[module][block.index()]
    }

    /// The body whose frame is the robot's reference (the reference module's link).
    pub fn reference_body(&self) -> usize {
        self.reference_body
    }

    /// The heading blocks: (body index, the robot's forward direction in that body's frame).
    pub fn heading_bodies(&self) -> &[(usize, Vector3<f64>)] {
        &self.heading
    }

    /// Expands shared parameters onto actuators and edges (radians).
    pub fn drive(&self, params: &CoherentParams) -> Drive {
        Drive {
            alpha: self.desc.actuators.iter().map(|a| deg(params.get(a.alpha))).collect(),
            beta: self.desc.actuators.iter().map(|a| deg(params.get(a.beta))).collect(),
            phi: self.desc.edges.iter().map(|e| deg(e.sign * params.get(e.phi))).collect(),
            omega: deg(params.omega()),
        }
    }

    /// Oscillators for this robot at the paper's gain (10 /s), phases zero, driven by `params`.
    pub fn oscillators(&self, params: &CoherentParams) -> Oscillators {
        Oscillators::new(self.network.clone(), DEFAULT_GAIN, self.drive(params))
    }
}

impl UnionFind {
    fn clone_find(&self, mut x: usize) -> usize {
        while self.0[x] != x {
            x = self.0[x];
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nine() -> RobotDescription {
        RobotDescription::from_ron(NINE_MODULE_RON, "nine_module.ron").unwrap()
    }

    #[test]
    fn the_shipped_nine_module_robot_validates() {
        let r = Robot::nine_module();
        assert_eq!(r.module_count(), 9);
        assert_eq!(r.actuator_count(), 18);
        assert_eq!(r.network().edge_count(), 17);
        assert_eq!(r.joints().len(), 18);
        assert_eq!(r.bodies().len(), 19, "10 bonded block groups and 9 links");
        // The two body-core groups hold three blocks each, the root is one of them.
        assert_eq!(r.bodies()[0].blocks.len(), 3);
        for j in r.joints() {
            assert!(j.parent < j.child);
        }
        // The description round-trips through RON.
        let back = RobotDescription::from_ron(&r.description().to_ron(), "x").unwrap();
        assert_eq!(&back, r.description());
    }

    #[test]
    fn the_drive_maps_shared_parameters() {
        let r = Robot::nine_module();
        let p = CoherentParams::preset("fig6").unwrap();
        let d = r.drive(&p);
        let names = r.actuator_names();
        let i = names.iter().position(|n| *n == "BR4").unwrap();
        assert!((d.beta[i] - 40f64.to_radians()).abs() < 1e-12);
        let i = names.iter().position(|n| *n == "M6").unwrap();
        assert!((d.beta[i] - 90f64.to_radians()).abs() < 1e-12);
    }

    fn expect(desc: RobotDescription) -> RobotError {
        Robot::new(desc).expect_err("the description is bad")
    }

    #[test]
    fn unknown_module_or_connector() {
        let mut d = nine();
        d.bonds[0].0.module = "Nope".into();
        assert!(matches!(expect(d), RobotError::UnknownModule { module, .. } if module == "Nope"));
        let err =
            RobotDescription::from_ron(&NINE_MODULE_RON.replacen("face: End", "face: Top", 1), "x.ron").unwrap_err();
        match err {
            RobotError::Source(e) => assert!(e.line > 1 && e.message.contains("Top"), "{e}"),
            e => panic!("{e}"),
        }
    }

    #[test]
    fn connector_used_twice() {
        let mut d = nine();
        let b = d.bonds[0].clone();
        d.bonds.push(Bond(b.0.clone(), b.1.clone()));
        assert!(matches!(expect(d), RobotError::ConnectorUsedTwice { first: 0, .. }));
    }

    #[test]
    fn bond_inside_one_module() {
        let mut d = nine();
        d.bonds.push(Bond(
            Connector { module: "LF2".into(), block: Block::A, face: Face::SidePlus },
            Connector { module: "LF2".into(), block: Block::B, face: Face::SidePlus },
        ));
        assert!(matches!(expect(d), RobotError::BondInsideModule { module, .. } if module == "LF2"));
    }

    #[test]
    fn robot_in_two_pieces() {
        let mut d = nine();
        // Cut the left back leg off at its knee.
        d.bonds.retain(|b| !(b.0.module == "LB1" && b.1.module == "LB2"));
        assert!(matches!(expect(d), RobotError::TwoPieces { module, .. } if module == "LB2"));
    }

    #[test]
    fn kinematic_loop() {
        // A three-module ring cannot be made of cubes; fold a two-module chain back instead:
        // module Q's block A sits on P's block B side, and Q's block B on P's block A side.
        let text = r#"RobotDescription(name: "ring", reference: "P", heading: [(module: "P", block: A)],
            modules: [
              (name: "P", position: (0, 0, 0), x_axis: (1, 0, 0), joint_axis: (0, 1, 0)),
              (name: "Q", position: (0, 1, 0), x_axis: (-1, 0, 0), joint_axis: (0, -1, 0)),
            ],
            bonds: [
              ((module: "P", block: B, face: SidePlus), (module: "Q", block: A, face: SidePlus)),
              ((module: "P", block: A, face: SidePlus), (module: "Q", block: B, face: SidePlus)),
            ],
            actuators: [
              (name: "p", module: "P", block: A, sign: 1, alpha: "alpha1", beta: "beta1"),
              (name: "q", module: "P", block: B, sign: 1, alpha: "alpha1", beta: "beta1"),
              (name: "r", module: "Q", block: A, sign: 1, alpha: "alpha1", beta: "beta1"),
              (name: "s", module: "Q", block: B, sign: 1, alpha: "alpha1", beta: "beta1"),
            ],
            edges: [(from: "p", to: "q", phi: "phi1"), (from: "q", to: "r", phi: "phi1"), (from: "r", to: "s", phi: "phi1")],
        )"#;
        let d = RobotDescription::from_ron(text, "ring.ron").unwrap();
        assert!(matches!(expect(d), RobotError::KinematicLoop { bond: 1, .. }));
    }

    #[test]
    fn faces_that_do_not_meet() {
        let mut d = nine();
        d.modules.iter_mut().find(|m| m.name == "LF2").unwrap().position[0] += 0.5;
        assert!(matches!(expect(d), RobotError::FacesDoNotMeet { .. }));
    }

    #[test]
    fn actuator_without_a_shared_parameter() {
        let mut d = nine();
        d.actuators[3].alpha = ParamName::Beta(1);
        assert!(matches!(expect(d), RobotError::BadParameter { .. }));
        // A missing parameter is reported by the parser with its position.
        let text = NINE_MODULE_RON.replacen(r#", beta: "beta1""#, "", 1);
        let err = RobotDescription::from_ron(&text, "x.ron").unwrap_err();
        assert!(err.to_string().contains("beta") && err.to_string().starts_with("x.ron:"), "{err}");
        let mut d = nine();
        d.actuators.pop();
        assert!(matches!(expect(d), RobotError::JointWithoutActuator { .. }));
    }

    #[test]
    fn oscillator_loop_names_the_edge() {
        let mut d = nine();
        d.edges.push(EdgeDesc { from: "FL4".into(), to: "FR4".into(), phi: ParamName::Phi(1), sign: 1.0 });
        match expect(d) {
            RobotError::Network { source: NetworkError::Loop { edge: 17, .. }, message } => {
                assert!(message.contains("FL4 -> FR4"), "{message}")
            }
            e => panic!("{e}"),
        }
    }
}
