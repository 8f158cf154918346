//! `replay.glb` of a motion through changes of shape: one node per block and per link (the
//! modules' parts, which every structure has), so that the file holds however the blocks are
//! bonded into bodies at each instant; and one node per bond made at any time, a small dark
//! cube between the two bonded blocks while the bond holds, sunk under the ground while it
//! does not.

use super::meshes::{block_mesh, box_mesh, link_mesh};
use super::writer::Builder;
use super::{Surroundings, module_colour, write_surroundings};
use mtran_sim::{BodyFrame, BodyPose, Simulator};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

/// A stretch of a motion in one structure: the simulator of that structure, the name of the
/// module that plays each of its modules (in its order), and the recorded frames.
pub struct Stretch<'a> {
    /// The structure's simulator (its bodies are the frames' bodies).
    pub sim: &'a Simulator,
    /// Per module of the structure, the name of the module playing it.
    pub modules: Vec<String>,
    /// The frames, on the clock of the whole motion (a frame at or before the last one of
    /// the stretch before, the same instant, is left out).
    pub frames: Vec<BodyFrame>,
}

/// A bond as its two blocks, `(module, block index)`, in a fixed order.
type BondKey = [(String, usize); 2];

/// The bonds of a stretch's structure, by the names of the modules that play its parts.
fn bonds_of(s: &Stretch<'_>) -> Vec<BondKey> {
    let d = s.sim.robot().description();
    let who = |c: &mtran_core::robot::Connector| {
        let i = d.modules.iter().position(|m| m.name == c.module).unwrap_or(0);
        (s.modules.get(i).cloned().unwrap_or_default(), c.block.index())
    };
    d.bonds
        .iter()
        .map(|b| {
            let mut k = [who(&b.0), who(&b.1)];
            k.sort();
            k
        })
        .collect()
}

/// How far under the ground a bond's cube waits while the bond does not hold, m.
const SUNK: f32 = 0.5 * mtran_core::units::U as f32;

fn unpack(p: &BodyPose) -> Isometry3<f64> {
    let q = UnitQuaternion::from_quaternion(Quaternion::new(p[6] as f64, p[3] as f64, p[4] as f64, p[5] as f64));
    Isometry3::from_parts(Translation3::new(p[0] as f64, p[1] as f64, p[2] as f64), q)
}

fn pack(i: &Isometry3<f64>) -> BodyPose {
    let (t, q) = (i.translation.vector, i.rotation.coords);
    [t.x as f32, t.y as f32, t.z as f32, q.x as f32, q.y as f32, q.z as f32, q.w as f32]
}

/// The glTF binary of a motion through `stretches` (in order, on one clock; the file's time
/// starts at 0 at the first frame) among `around`: per module of the first stretch (in its order, coloured as in
/// `replay.glb`), a node for its block A, its block B and its link, each following that part
/// through every structure it is in. A module missing from a stretch is an error.
pub fn write_glb_changing(stretches: &[Stretch<'_>], around: &Surroundings) -> std::io::Result<Vec<u8>> {
    let names: Vec<String> = stretches.first().map(|s| s.modules.clone()).unwrap_or_default();
    let mut bonds: Vec<BondKey> = stretches.iter().flat_map(bonds_of).collect();
    bonds.sort();
    bonds.dedup();
    let node_of = |(m, b): &(String, usize)| names.iter().position(|n| n == m).map(|k| 3 * k + b);
    let mut frames: Vec<BodyFrame> = Vec::new();
    for s in stretches {
        let index: Vec<usize> = names
            .iter()
            .map(|n| s.modules.iter().position(|m| m == n))
            .collect::<Option<_>>()
            .ok_or_else(|| std::io::Error::other("a stretch of the motion lacks one of the robot's modules"))?;
        let links: Vec<usize> = index
            .iter()
            .map(|&i| s.sim.robot().bodies().iter().position(|b| b.link_of == Some(i)).unwrap_or(0))
            .collect();
        let places = s.sim.block_placements();
        let holding = bonds_of(s);
        for f in &s.frames {
            if frames.last().is_some_and(|l| f.time <= l.time) {
                continue;
            }
            let mut poses = Vec::with_capacity(3 * names.len());
            for (m, &i) in index.iter().enumerate() {
                for b in 0..2 {
                    let (body, local) = &places[2 * i + b];
                    poses.push(pack(&(unpack(&f.poses[*body]) * local)));
                }
                poses.push(f.poses[links[m]]);
            }
            for b in &bonds {
                let (Some(i), Some(j)) = (node_of(&b[0]), node_of(&b[1])) else { continue };
                let (p, q) = (poses[i], poses[j]);
                let mut mid = [(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0, (p[2] + q[2]) / 2.0, p[3], p[4], p[5], p[6]];
                if !holding.contains(b) {
                    mid[2] = -SUNK;
                }
                poses.push(mid);
            }
            frames.push(BodyFrame { time: f.time, poses });
        }
    }
    let mut b = Builder::default();
    for (m, name) in names.iter().enumerate() {
        let block = b.material(&format!("module {}", m + 1), module_colour(m, 1.0));
        let link = b.material(&format!("module {} link", m + 1), module_colour(m, 0.55));
        for (part, mesh, mat) in
            [("A", block_mesh(-1.0), block), ("B", block_mesh(1.0), block), ("link", link_mesh(), link)]
        {
            let node = format!("{name} {part}");
            let prim = b.primitive(&mesh.in_file_frame(), mat);
            let mesh = b.mesh(&node, vec![prim]);
            let (t, r) = frames.first().map_or(([0.0; 3], [0.0, 0.0, 0.0, 1.0]), |f| {
                let p = &f.poses[3 * m + ["A", "B", "link"].iter().position(|x| *x == part).unwrap_or(0)];
                (super::yup_t(p), super::yup_q(p))
            });
            b.node(&node, mesh, t, r);
        }
    }
    let bond = b.material("bond", [0.05, 0.05, 0.05, 1.0]);
    let cube = mtran_core::units::U * 0.3;
    for (k, key) in bonds.iter().enumerate() {
        let ab = ["A", "B"];
        let node = format!("bond {}.{} {}.{}", key[0].0, ab[key[0].1], key[1].0, ab[key[1].1]);
        let prim = b.primitive(&box_mesh([0.0; 3], [cube; 3]).in_file_frame(), bond);
        let mesh = b.mesh(&node, vec![prim]);
        let (t, r) = frames.first().map_or(([0.0; 3], [0.0, 0.0, 0.0, 1.0]), |f| {
            let p = &f.poses[3 * names.len() + k];
            (super::yup_t(p), super::yup_q(p))
        });
        b.node(&node, mesh, t, r);
    }
    write_surroundings(&mut b, around);
    if frames.len() >= 2 {
        b.animation(3 * names.len() + bonds.len(), &frames);
    }
    b.finish()
}
