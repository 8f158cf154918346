//! The bodies phase of [`Robot::new`](crate::robot::Robot::new): the rigid bodies (bonded
//! block groups, then links) and the tree of joints breadth-first from the root body.

use super::actuators::Actuators;
use super::frames::Frames;
use super::node_block;
use crate::robot::description::{Block, RobotDescription};
use crate::robot::union_find::UnionFind;
use crate::robot::{BodyInfo, JointInfo};
use crate::units::deg;
use nalgebra::{Point3, Vector3};
use std::collections::HashMap;

/// The rigid bodies in description order: the bonded block groups, then the links.
pub(super) struct Groups {
    /// The bodies: `group_count` block groups, then one link per module.
    bodies: Vec<BodyInfo>,
    /// Number of block groups.
    pub(super) group_count: usize,
    /// The group that becomes body 0, the root of the joint tree.
    root: usize,
    /// Group index by the rigid union-find root of its blocks.
    group_of: HashMap<usize, usize>,
    /// The rigid union-find of the bonds.
    rigid: UnionFind,
}

impl Groups {
    /// The group of module `m`'s block `b`.
    pub(super) fn body_of_block(&self, m: usize, b: Block) -> usize {
        self.group_of[&self.rigid.clone_find(node_block(m, b))]
    }
}

/// Rigid bodies: bonded block groups, then links. Body 0 (the root) is the group with the most
/// blocks (the first such).
pub(super) fn rigid_bodies(desc: &RobotDescription, frames: &Frames, mut rigid: UnionFind) -> Groups {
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
pub(super) struct Tree {
    /// The bodies, breadth-first from the root.
    pub(super) bodies: Vec<BodyInfo>,
    /// The joints, parent to child, in the same order.
    pub(super) joints: Vec<JointInfo>,
    /// Tree-order index of each body of [`Groups::bodies`].
    pub(super) new_index: Vec<usize>,
}

/// The joints, breadth-first from the root: the new order of the bodies and the joints from
/// parent to child.
pub(super) fn joint_tree(desc: &RobotDescription, frames: &Frames, groups: &Groups, actuators: &Actuators) -> Tree {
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
