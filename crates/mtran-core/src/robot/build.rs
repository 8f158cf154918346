//! [`Robot::new`]: the validation of a description and the derivation of what follows from it,
//! one phase at a time (module frames; bonds; actuators; the oscillator network; rigid bodies
//! and the joint tree; reference and heading; the hold input).

use super::description::{Block, Bond, Connector, Face, ModuleDesc, RobotDescription};
use super::error::RobotError;
use super::geometry::{JOINT_LIMIT_DEG, block_frame, face_local, vec3};
use super::union_find::UnionFind;
use super::{BodyInfo, JointInfo, Robot};
use crate::network::{Edge, NetworkError, NodeId, OscillatorNetwork};
use crate::params::{CoherentParams, ParamName};
use crate::units::deg;
use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use std::collections::HashMap;
use std::sync::Arc;

impl Robot {
    /// Validates a description: names unique and known, module axes sound, each connector used
    /// once, bonds between different modules and face to face, one piece, no kinematic loop,
    /// one actuator per joint with shared parameters of the right kind, a tree of oscillator
    /// edges, and actuators that share an offset asking for the same value of it to hold the
    /// assembled pose ([`Robot::hold_params`]).
    pub fn new(desc: RobotDescription) -> Result<Self, RobotError> {
        let names = ModuleNames::new(&desc)?;
        // Module frames and block frames.
        let frames = module_frames(&desc)?;
        // Bonds: connectors used once, different modules, faces meeting; loops and pieces.
        let rigid = bonds(&desc, &names, &frames)?;
        // Actuators: one per joint, parameters of the right kind.
        let actuators = actuators(&desc, &names)?;
        // Oscillator edges and network.
        let network = network(&desc, &actuators)?;
        // Rigid bodies, and the tree of joints breadth-first from the root body.
        let groups = rigid_bodies(&desc, &frames, rigid);
        let tree = joint_tree(&desc, &frames, &groups, &actuators);
        // Reference and heading.
        let reference = reference_and_heading(&desc, &names, &groups, &tree)?;
        // The input that holds the assembled pose.
        let hold = hold_params(&desc, &names)?;
        Ok(Self {
            desc,
            bodies: tree.bodies,
            joints: tree.joints,
            network: Arc::new(network),
            reference_body: reference.body,
            heading: reference.heading,
            block_poses: frames.blocks,
            hold,
        })
    }
}

/// The union-find node of a block: `3m` is module `m`'s block A, `3m + 1` its block B and
/// `3m + 2` its link.
fn node_block(m: usize, b: Block) -> usize {
    3 * m + b.index()
}

/// The modules' indices by name.
struct ModuleNames(HashMap<String, usize>);

impl ModuleNames {
    /// The index of every module; names must be unique and there must be a module.
    fn new(desc: &RobotDescription) -> Result<Self, RobotError> {
        let mut module_ix = HashMap::new();
        for (i, m) in desc.modules.iter().enumerate() {
            if module_ix.insert(m.name.clone(), i).is_some() {
                return Err(RobotError::DuplicateName { kind: "modules", name: m.name.clone() });
            }
        }
        if desc.modules.is_empty() {
            return Err(RobotError::BadReference("the robot has no modules".into()));
        }
        Ok(Self(module_ix))
    }

    /// The index of module `name`, named in `context`.
    fn find(&self, context: String, name: &str) -> Result<usize, RobotError> {
        self.0.get(name).copied().ok_or_else(|| RobotError::UnknownModule { context, module: name.to_string() })
    }
}

/// The frames of the modules and their blocks in the assembled robot.
struct Frames {
    /// Each module's link frame.
    modules: Vec<Isometry3<f64>>,
    /// Each module's block frames, A then B.
    blocks: Vec<[Isometry3<f64>; 2]>,
}

/// Module frames and block frames.
fn module_frames(desc: &RobotDescription) -> Result<Frames, RobotError> {
    let mut block_poses = Vec::with_capacity(desc.modules.len());
    let mut module_poses = Vec::with_capacity(desc.modules.len());
    for m in &desc.modules {
        let pose = module_frame(m)?;
        block_poses
            .push([block_frame(&pose, Block::A, deg(m.angles[0])), block_frame(&pose, Block::B, deg(m.angles[1]))]);
        module_poses.push(pose);
    }
    Ok(Frames { modules: module_poses, blocks: block_poses })
}

/// One module's link frame: its values finite, its axes sound, its angles in the joint range.
fn module_frame(m: &ModuleDesc) -> Result<Isometry3<f64>, RobotError> {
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
    Ok(Isometry3::from_parts(
        Translation3::new(m.position[0], m.position[1], m.position[2]),
        UnitQuaternion::from_rotation_matrix(&rot),
    ))
}

/// Bonds: connectors used once, different modules, faces meeting; loops and pieces. Returns the
/// rigid union-find, in which bonded blocks are one set.
fn bonds(desc: &RobotDescription, names: &ModuleNames, frames: &Frames) -> Result<UnionFind, RobotError> {
    let n = desc.modules.len();
    // Blocks and links joined by bonds and joints.
    let mut full = UnionFind::new(3 * n);
    for m in 0..n {
        full.union(node_block(m, Block::A), 3 * m + 2);
        full.union(node_block(m, Block::B), 3 * m + 2);
    }
    // Blocks joined by bonds only.
    let mut rigid = UnionFind::new(3 * n);
    let mut used: HashMap<(usize, Block, Face), usize> = HashMap::new();
    for (k, Bond(a, b)) in desc.bonds.iter().enumerate() {
        let ma = names.find(format!("bond {k}"), &a.module)?;
        let mb = names.find(format!("bond {k}"), &b.module)?;
        for (c, m) in [(a, ma), (b, mb)] {
            if let Some(&first) = used.get(&(m, c.block, c.face)) {
                return Err(RobotError::ConnectorUsedTwice { connector: c.to_string(), first, second: k });
            }
            used.insert((m, c.block, c.face), k);
        }
        if ma == mb {
            return Err(RobotError::BondInsideModule { bond: k, module: a.module.clone() });
        }
        faces_meet(k, (a, ma), (b, mb), frames)?;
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
    Ok(rigid)
}

/// Bond `k`'s two faces (connector and module index each) are face to face in the assembled
/// robot.
fn faces_meet(k: usize, a: (&Connector, usize), b: (&Connector, usize), frames: &Frames) -> Result<(), RobotError> {
    let face = |c: &Connector, m: usize| {
        let pose = frames.blocks[m][c.block.index()];
        let (p, nrm) = face_local(c.block, c.face);
        (pose * p, pose * nrm)
    };
    let ((pa, na), (pb, nb)) = (face(a.0, a.1), face(b.0, b.1));
    let distance = (pa - pb).norm();
    let angle_deg = na.angle(&(-nb)).to_degrees();
    if distance > 1e-3 || angle_deg > 0.1 {
        return Err(RobotError::FacesDoNotMeet {
            bond: k,
            a: a.0.to_string(),
            b: b.0.to_string(),
            distance,
            angle_deg,
        });
    }
    Ok(())
}

/// The actuators by name and by joint.
struct Actuators {
    /// Actuator index by name.
    by_name: HashMap<String, usize>,
    /// Actuator index by joint (module index, block).
    of_joint: HashMap<(usize, Block), usize>,
}

/// Actuators: one per joint, parameters of the right kind.
fn actuators(desc: &RobotDescription, names: &ModuleNames) -> Result<Actuators, RobotError> {
    let mut act_ix = HashMap::new();
    let mut joint_act: HashMap<(usize, Block), usize> = HashMap::new();
    for (i, a) in desc.actuators.iter().enumerate() {
        if act_ix.insert(a.name.clone(), i).is_some() {
            return Err(RobotError::DuplicateName { kind: "actuators", name: a.name.clone() });
        }
        let m = names.find(format!("actuator `{}`", a.name), &a.module)?;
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
    Ok(Actuators { by_name: act_ix, of_joint: joint_act })
}

/// Oscillator edges: known actuators, a phase difference, a sign of +-1; and the network they
/// make, which must be a tree over the actuators.
fn network(desc: &RobotDescription, actuators: &Actuators) -> Result<OscillatorNetwork, RobotError> {
    let mut edges = Vec::with_capacity(desc.edges.len());
    for (k, e) in desc.edges.iter().enumerate() {
        let look = |name: &str| {
            actuators
                .by_name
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
    OscillatorNetwork::new(desc.actuators.len(), edges).map_err(|source| network_error(desc, source))
}

/// The network's error, with its message in actuator names and edges.
fn network_error(desc: &RobotDescription, source: NetworkError) -> RobotError {
    let name = |i: usize| desc.actuators.get(i).map_or_else(|| i.to_string(), |a| a.name.clone());
    let edge = |k: usize| desc.edges.get(k).map_or_else(|| k.to_string(), |e| format!("{k} ({} -> {})", e.from, e.to));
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
}

/// The rigid bodies in description order: the bonded block groups, then the links.
struct Groups {
    /// The bodies: `group_count` block groups, then one link per module.
    bodies: Vec<BodyInfo>,
    /// Number of block groups.
    group_count: usize,
    /// The group that becomes body 0, the root of the joint tree.
    root: usize,
    /// Group index by the rigid union-find root of its blocks.
    group_of: HashMap<usize, usize>,
    /// The rigid union-find of the bonds.
    rigid: UnionFind,
}

impl Groups {
    /// The group of module `m`'s block `b`.
    fn body_of_block(&self, m: usize, b: Block) -> usize {
        self.group_of[&self.rigid.clone_find(node_block(m, b))]
    }
}

/// Rigid bodies: bonded block groups, then links. Body 0 (the root) is the group with the most
/// blocks (the first such).
fn rigid_bodies(desc: &RobotDescription, frames: &Frames, mut rigid: UnionFind) -> Groups {
    let n = desc.modules.len();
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
            pose: frames.blocks[g[0].0][g[0].1.index()],
        })
        .collect();
    let group_count = all_bodies.len();
    for (m, md) in desc.modules.iter().enumerate() {
        all_bodies.push(BodyInfo {
            name: format!("{}.link", md.name),
            blocks: vec![],
            link_of: Some(m),
            pose: frames.modules[m],
        });
    }
    Groups { bodies: all_bodies, group_count, root: root_group, group_of, rigid }
}

/// The bodies in tree order and the joints between them.
struct Tree {
    /// The bodies, breadth-first from the root.
    bodies: Vec<BodyInfo>,
    /// The joints, parent to child, in the same order.
    joints: Vec<JointInfo>,
    /// Tree-order index of each body of [`Groups::bodies`].
    new_index: Vec<usize>,
}

/// The joints, breadth-first from the root: the new order of the bodies and the joints from
/// parent to child.
fn joint_tree(desc: &RobotDescription, frames: &Frames, groups: &Groups, actuators: &Actuators) -> Tree {
    let n = desc.modules.len();
    let (all_bodies, group_count) = (&groups.bodies, groups.group_count);
    // Undirected joints: (group body, link body, module, block).
    let mut adjacency: Vec<Vec<(usize, usize, Block)>> = vec![Vec::new(); all_bodies.len()];
    for m in 0..n {
        for b in [Block::A, Block::B] {
            let g = groups.body_of_block(m, b);
            let l = group_count + m;
            adjacency[g].push((l, m, b));
            adjacency[l].push((g, m, b));
        }
    }
    // Breadth-first from the root: new order of bodies, joints parent -> child.
    let mut order = vec![groups.root];
    let mut new_index = vec![usize::MAX; all_bodies.len()];
    new_index[groups.root] = 0;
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
            let block_pose = frames.blocks[m][b.index()];
            let actuator = actuators.of_joint[&(m, b)];
            joints.push(JointInfo {
                parent: new_index[body],
                child: new_index[other],
                module: m,
                block: b,
                actuator,
                axis: frames.modules[m].rotation * Vector3::y(),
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
    Tree { bodies, joints, new_index }
}

/// Where the robot is and where it heads, in tree-order bodies.
struct Reference {
    /// The reference module's link body.
    body: usize,
    /// Each heading block's body, with the robot's forward direction in that body's frame.
    heading: Vec<(usize, Vector3<f64>)>,
}

/// Reference and heading: the reference module's link body, and each heading block's body with
/// the robot's forward direction in that body's frame.
fn reference_and_heading(
    desc: &RobotDescription,
    names: &ModuleNames,
    groups: &Groups,
    tree: &Tree,
) -> Result<Reference, RobotError> {
    let reference = names.find("the reference".into(), &desc.reference)?;
    let reference_body = tree.new_index[groups.group_count + reference];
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
        let m = names.find("heading".into(), &h.module)?;
        let body = tree.new_index[groups.body_of_block(m, h.block)];
        heading.push((body, tree.bodies[body].pose.rotation.inverse() * forward));
    }
    Ok(Reference { body: reference_body, heading })
}

/// The input that holds the robot still in its assembled pose: every amplitude and phase
/// difference 0, `omega` 180 deg/s, and each shared offset at `sign * q` of the actuators that
/// take it (`q` the assembled physical angle); an offset no actuator takes stays 0. Actuators
/// that share an offset must agree on it.
fn hold_params(desc: &RobotDescription, names: &ModuleNames) -> Result<CoherentParams, RobotError> {
    let mut beta = [0.0; 6];
    // The first actuator to set each offset, and its assembled angle.
    let mut set_by: [Option<(usize, f64)>; 6] = [None; 6];
    for (i, a) in desc.actuators.iter().enumerate() {
        let ParamName::Beta(n) = a.beta else { continue };
        let Some(k) = (n as usize).checked_sub(1).filter(|&k| k < beta.len()) else { continue };
        let m = names.find(format!("actuator `{}`", a.name), &a.module)?;
        let angle = desc.modules[m].angles[a.block.index()];
        let offset = a.sign * angle;
        // No negative zero: an angle of 0 holds at +0.
        let offset = if offset == 0.0 { 0.0 } else { offset };
        match set_by[k] {
            None => {
                beta[k] = offset;
                set_by[k] = Some((i, angle));
            }
            Some((first, first_angle)) if beta[k] != offset => {
                return Err(RobotError::AssembledAnglesDisagree {
                    param: a.beta,
                    first: desc.actuators[first].name.clone(),
                    first_angle_deg: first_angle,
                    second: a.name.clone(),
                    second_angle_deg: angle,
                });
            }
            Some(_) => {}
        }
    }
    Ok(CoherentParams::new([0.0; 6], beta, [0.0; 5], 180.0).expect("assembled angles were checked finite"))
}

#[cfg(test)]
mod tests {
    use crate::network::NetworkError;
    use crate::params::ParamName;
    use crate::robot::*;

    fn nine() -> RobotDescription {
        RobotDescription::from_ron(NINE_MODULE_RON, "nine_module.ron").unwrap()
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

    #[test]
    fn actuators_sharing_an_offset_must_hold_it_at_one_value() {
        // Bend the tip of the left front leg (LF2's block B, actuator FL4 with beta4, bonded to
        // nothing) by 10 deg in the assembled robot: the other legs still hold beta4 at 0.
        let mut d = nine();
        d.modules.iter_mut().find(|m| m.name == "LF2").unwrap().angles[1] = 10.0;
        match expect(d) {
            RobotError::AssembledAnglesDisagree { param, first, first_angle_deg, second, second_angle_deg } => {
                assert_eq!(param, ParamName::Beta(4));
                assert_eq!((first.as_str(), first_angle_deg), ("FL4", 10.0));
                assert_eq!((second.as_str(), second_angle_deg), ("BL4", 0.0));
            }
            e => panic!("{e}"),
        }
        // An offset no actuator takes holds at 0; opposite signs hold opposite angles.
        let text = r#"RobotDescription(name: "pair", reference: "P", heading: [(module: "P", block: A)],
            modules: [(name: "P", position: (0, 0, 0), x_axis: (1, 0, 0), joint_axis: (0, 1, 0), angles: (30, -30))],
            bonds: [],
            actuators: [
              (name: "p", module: "P", block: A, sign: 1, alpha: "alpha1", beta: "beta2"),
              (name: "q", module: "P", block: B, sign: -1, alpha: "alpha1", beta: "beta2"),
            ],
            edges: [(from: "p", to: "q", phi: "phi1")],
        )"#;
        let r = Robot::new(RobotDescription::from_ron(text, "pair.ron").unwrap()).unwrap();
        assert_eq!(r.hold_params().beta(), [0.0, 30.0, 0.0, 0.0, 0.0, 0.0]);
    }
}
