//! The bonds phase of [`Robot::new`](crate::robot::Robot::new): each connector used once,
//! bonds between different modules and face to face, no kinematic loop, one piece.

use super::frames::Frames;
use super::{ModuleNames, node_block};
use crate::robot::description::{Block, Bond, BondTolerance, Connector, Face, RobotDescription};
use crate::robot::error::RobotError;
use crate::robot::geometry::face_local;
use crate::robot::union_find::UnionFind;
use std::collections::HashMap;

/// Bonds: connectors used once, different modules, faces meeting; loops and pieces. Returns the
/// rigid union-find, in which bonded blocks are one set.
pub(super) fn bonds(desc: &RobotDescription, names: &ModuleNames, frames: &Frames) -> Result<UnionFind, RobotError> {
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
        faces_meet(k, (a, ma), (b, mb), frames, tolerance(desc))?;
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

/// The description's bond tolerance ([`BondTolerance::EXACT`] unless it says otherwise).
fn tolerance(desc: &RobotDescription) -> BondTolerance {
    desc.derived.as_ref().map_or(BondTolerance::EXACT, |d| d.tolerance)
}

/// Bond `k`'s two faces (connector and module index each) are face to face in the assembled
/// robot, within `tol`.
fn faces_meet(
    k: usize,
    a: (&Connector, usize),
    b: (&Connector, usize),
    frames: &Frames,
    tol: BondTolerance,
) -> Result<(), RobotError> {
    let face = |c: &Connector, m: usize| {
        let pose = frames.blocks[m][c.block.index()];
        let (p, nrm) = face_local(c.block, c.face);
        (pose * p, pose * nrm)
    };
    let ((pa, na), (pb, nb)) = (face(a.0, a.1), face(b.0, b.1));
    let distance = (pa - pb).norm();
    let angle_deg = na.angle(&(-nb)).to_degrees();
    if distance > tol.distance || angle_deg > tol.angle_deg {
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

/// No two blocks of different modules in one place: each block holds a ball of 1 u diameter
/// about its centre (its joint axis passes through it), so two blocks whose centres are
/// closer than 1 u overlap. Bonded blocks meet face to face, their centres 1 u apart (less
/// the bond tolerance's distance, for a robot whose bonds were made in a simulation).
pub(super) fn no_overlap(desc: &RobotDescription, frames: &Frames) -> Result<(), RobotError> {
    let slack = desc.derived.as_ref().map_or(0.0, |d| d.tolerance.distance);
    let centres: Vec<(usize, Block, nalgebra::Vector3<f64>)> = (0..desc.modules.len())
        .flat_map(|m| [Block::A, Block::B].map(|b| (m, b, frames.blocks[m][b.index()].translation.vector)))
        .collect();
    for (i, (m1, b1, c1)) in centres.iter().enumerate() {
        for (m2, b2, c2) in &centres[i + 1..] {
            let distance = (c1 - c2).norm();
            if m1 != m2 && distance < 1.0 - slack - 1e-6 {
                return Err(RobotError::Overlap {
                    first: format!("{}.{b1:?}", desc.modules[*m1].name),
                    second: format!("{}.{b2:?}", desc.modules[*m2].name),
                    distance,
                });
            }
        }
    }
    Ok(())
}
