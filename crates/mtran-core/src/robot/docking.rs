//! Changing a robot's bonds where its modules are: how well two faces meet ([`Alignment`]),
//! a change of bonds made at one instant ([`BondChange`]) and the robot it gives
//! ([`Robot::rebonded`]).
//!
//! A robot is a tree of bonds, so a bond made between two of its modules closes a loop and a
//! bond released splits it. A change is therefore atomic: the bonds it makes and the bonds it
//! releases switch at one instant, and the robot after it must be one piece without a loop
//! (else [`RobotError::KinematicLoop`] or [`RobotError::TwoPieces`]).

use super::Robot;
use super::description::{Block, Bond, BondTolerance, Connector, Derived, ModuleDesc, RobotDescription};
use super::error::RobotError;
use super::geometry::{block_frame, face_local};
use super::structure::Part;
use crate::units::deg;
use nalgebra::{Isometry3, Vector3};
use serde::{Deserialize, Serialize};

/// Tilts from upright within this many degrees of each other count as the same when a
/// structure taking over is played the way that stands ([`Robot::rebonded_as`]).
pub const UPRIGHT_TIE_DEG: f64 = 5.0;

/// Bonds made and released at one instant ([`Robot::rebonded`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BondChange {
    /// The bonds made: each joins two faces that are aligned within
    /// [`BondTolerance::CONNECTOR`] at the instant of the change.
    #[serde(default)]
    pub make: Vec<Bond>,
    /// The bonds released (either order of the two connectors names a bond).
    #[serde(default)]
    pub release: Vec<Bond>,
    /// The library structure the change forms, if it is to take over: the robot after the
    /// change must be this structure ([`Robot::recognise`]), and it becomes the structure's
    /// description played by its modules ([`Robot::as_structure`]): that structure's oscillator
    /// network, actuator groups, parameters, stance, heading and reference, the modules' names
    /// (and colours) kept. `None` (the default): the robot keeps its own network.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub becomes: Option<RobotDescription>,
}

/// How well two faces meet: the distance between their centres, the angle between one's
/// normal and the other's reversed, and the twist of one against the other about the normal,
/// from the nearest quarter turn (a square face bonds in four ways).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Alignment {
    /// Distance between the face centres, u.
    pub distance: f64,
    /// Angle between the normals (0: face to face), degrees.
    pub normal_deg: f64,
    /// Twist about the normal from the nearest quarter turn, degrees in `[0, 45]`.
    pub twist_deg: f64,
}

impl Alignment {
    /// The alignment of face `a` of a block at `pose_a` with face `b` of a block at `pose_b`
    /// (block frames, u).
    pub fn of(pose_a: &Isometry3<f64>, a: &Connector, pose_b: &Isometry3<f64>, b: &Connector) -> Self {
        let (pa, na) = face_local(a.block, a.face);
        let (pb, nb) = face_local(b.block, b.face);
        let (pa, na, pb, nb) = (pose_a * pa, pose_a * na, pose_b * pb, pose_b * nb);
        // Every face's plane holds its block's z axis: compare the two in `a`'s plane.
        let za = pose_a * Vector3::z();
        let zb = pose_b * Vector3::z();
        let zb_in = zb - na * na.dot(&zb);
        let twist = na.dot(&za.cross(&zb_in)).atan2(za.dot(&zb_in)).to_degrees().abs() % 90.0;
        Self {
            distance: (pa - pb).norm(),
            normal_deg: na.angle(&(-nb)).to_degrees(),
            twist_deg: twist.min(90.0 - twist),
        }
    }

    /// Whether the faces are aligned within `tol`.
    pub fn within(&self, tol: BondTolerance) -> bool {
        self.distance <= tol.distance && self.normal_deg <= tol.angle_deg && self.twist_deg <= tol.angle_deg
    }
}

impl Robot {
    /// The index of the module named `name`, if there is one.
    pub fn module_index(&self, name: &str) -> Option<usize> {
        self.desc.modules.iter().position(|m| m.name == name)
    }

    /// How well the two faces of `bond` meet when every block is at `blocks` (per module, A
    /// then B; block frames in any one world frame, u).
    pub fn alignment(&self, blocks: &[[Isometry3<f64>; 2]], bond: &Bond) -> Result<Alignment, RobotError> {
        if blocks.len() != self.module_count() {
            return Err(RobotError::ModuleCount { expected: self.module_count(), got: blocks.len() });
        }
        let pose = |c: &Connector, context: &str| -> Result<Isometry3<f64>, RobotError> {
            let m = self
                .module_index(&c.module)
                .ok_or_else(|| RobotError::UnknownModule { context: context.to_string(), module: c.module.clone() })?;
            Ok(blocks[m][c.block.index()])
        };
        let context = format!("bond {} to {}", bond.0, bond.1);
        Ok(Alignment::of(&pose(&bond.0, &context)?, &bond.0, &pose(&bond.1, &context)?, &bond.1))
    }

    /// The robot after `change`, its modules where they are now: `links` holds each module's
    /// link frame and `angles_deg` its physical joint angles `(q_A, q_B)` (degrees; clamped to
    /// the joint range), in module order, in any one world frame (u) whose `z` is up (which
    /// way up a structure taking over stands is read in it).
    ///
    /// The result is a derived description ([`RobotDescription::derived`](super::RobotDescription::derived)):
    /// the same modules, actuators, oscillator edges, reference and heading, posed so that the
    /// reference module's link is where it is in this robot's assembled pose; the bonds this
    /// robot has, less those released, with those made; its bonds held to
    /// [`BondTolerance::CONNECTOR`]; this robot's hold input. Refused with a clear error when a
    /// bond to release is not the robot's ([`RobotError::NoSuchBond`]), a bond to make is not
    /// aligned ([`RobotError::NotAligned`]) or uses a connector already bonded, or the result
    /// has a loop or is in two pieces.
    ///
    /// With [`BondChange::becomes`] set, the robot after the change is that structure played by
    /// these modules ([`Robot::rebonded_as`]), or [`RobotError::NotStructure`]; where they play
    /// it in several ways, the one standing most nearly as the structure was described, `z`
    /// being up ([`Recognition::up`](super::Recognition::up)).
    pub fn rebonded(
        &self,
        links: &[Isometry3<f64>],
        angles_deg: &[[f64; 2]],
        change: &BondChange,
    ) -> Result<Robot, RobotError> {
        Ok(self.rebonded_as(links, angles_deg, change)?.0)
    }

    /// [`Robot::rebonded`], and where the change forms a structure ([`BondChange::becomes`]) how
    /// this robot's modules play it: per module of the result (the structure's order), the
    /// [`Part`] (this robot's module, turned how). The result is then the structure's
    /// description played by the modules ([`Robot::as_structure`]), assembled as the structure
    /// is, its bonds held to [`BondTolerance::CONNECTOR`] and its hold input the structure's.
    /// Where the modules play it in several ways ([`Robot::recognitions`]), the first whose
    /// tilt from upright ([`Recognition::up`](super::Recognition::up)) is within
    /// [`UPRIGHT_TIE_DEG`] of the least tilted is taken. Where every way lies upside down the
    /// structure still takes over, and the physics then counts the robot as tipped.
    pub fn rebonded_as(
        &self,
        links: &[Isometry3<f64>],
        angles_deg: &[[f64; 2]],
        change: &BondChange,
    ) -> Result<(Robot, Option<Vec<Part>>), RobotError> {
        let plain = self.rebonded_here(links, angles_deg, change)?;
        let Some(sd) = &change.becomes else { return Ok((plain, None)) };
        let structure = Robot::new(sd.clone())?;
        // Of the ways the modules play it (a chain read from either end, either way up), one
        // standing as the structure was described: its stances and gaits were learned that
        // way up. Near-ties go to the first, so that physics noise does not choose.
        let ways = plain.recognitions(&structure);
        let tilt: Vec<f64> =
            ways.iter().map(|w| w.up(&structure, links).z.clamp(-1.0, 1.0).acos().to_degrees()).collect();
        let least = tilt.iter().copied().fold(f64::INFINITY, f64::min);
        let how = ways
            .into_iter()
            .zip(&tilt)
            .find(|(_, t)| **t <= least + UPRIGHT_TIE_DEG)
            .map(|(w, _)| w)
            .ok_or_else(|| RobotError::NotStructure { structure: structure.name().to_string() })?;
        let mut desc = plain.as_structure(&structure, &how)?;
        desc.derived = Some(Derived { tolerance: BondTolerance::CONNECTOR, hold_beta: structure.hold.beta().to_vec() });
        Ok((Robot::new(desc)?, Some(how.parts)))
    }

    /// The robot after `change` with this robot's network, posed where the modules are.
    fn rebonded_here(
        &self,
        links: &[Isometry3<f64>],
        angles_deg: &[[f64; 2]],
        change: &BondChange,
    ) -> Result<Robot, RobotError> {
        let n = self.module_count();
        if links.len() != n || angles_deg.len() != n {
            return Err(RobotError::ModuleCount { expected: n, got: links.len().min(angles_deg.len()) });
        }
        let limit = super::JOINT_LIMIT_DEG;
        let angles: Vec<[f64; 2]> = angles_deg.iter().map(|a| a.map(|q| q.clamp(-limit, limit))).collect();
        // The frame in which the reference module's link is where the assembled robot has it.
        let reference = self.bodies[self.reference_body].link_of.expect("the reference body is a link");
        let to_assembled = self.bodies[self.reference_body].pose * links[reference].inverse();
        let frames: Vec<Isometry3<f64>> = links.iter().map(|l| to_assembled * l).collect();
        let blocks: Vec<[Isometry3<f64>; 2]> = frames
            .iter()
            .zip(&angles)
            .map(|(f, a)| [block_frame(f, Block::A, deg(a[0])), block_frame(f, Block::B, deg(a[1]))])
            .collect();
        let tolerance = BondTolerance::CONNECTOR;
        for bond in &change.make {
            let al = self.alignment(&blocks, bond)?;
            if !al.within(tolerance) {
                return Err(RobotError::NotAligned {
                    a: bond.0.to_string(),
                    b: bond.1.to_string(),
                    distance: al.distance,
                    normal_deg: al.normal_deg,
                    twist_deg: al.twist_deg,
                    tolerance_u: tolerance.distance,
                    tolerance_deg: tolerance.angle_deg,
                });
            }
        }
        let same = |x: &Bond, y: &Bond| (x.0 == y.0 && x.1 == y.1) || (x.0 == y.1 && x.1 == y.0);
        let mut bonds = self.desc.bonds.clone();
        for r in &change.release {
            let k = bonds
                .iter()
                .position(|b| same(b, r))
                .ok_or_else(|| RobotError::NoSuchBond { bond: format!("{} to {}", r.0, r.1) })?;
            bonds.remove(k);
        }
        bonds.extend(change.make.iter().cloned());
        let mut desc = self.desc.clone();
        desc.bonds = bonds;
        for ((m, f), a) in desc.modules.iter_mut().zip(&frames).zip(&angles) {
            *m = posed(m, f, *a);
        }
        desc.derived = Some(Derived { tolerance, hold_beta: self.hold.beta().to_vec() });
        Robot::new(desc)
    }
}

/// Module `m` with its link frame at `frame` (u) and its joints at `angles` (degrees).
fn posed(m: &ModuleDesc, frame: &Isometry3<f64>, angles: [f64; 2]) -> ModuleDesc {
    let t = frame.translation.vector;
    let (x, y) = (frame.rotation * Vector3::x(), frame.rotation * Vector3::y());
    ModuleDesc {
        name: m.name.clone(),
        position: [t.x, t.y, t.z],
        x_axis: [x.x, x.y, x.z],
        joint_axis: [y.x, y.y, y.z],
        angles,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{Face, NINE_MODULE_RON, RobotDescription};
    use nalgebra::{Translation3, UnitQuaternion};

    fn c(module: &str, block: Block, face: Face) -> Connector {
        Connector { module: module.into(), block, face }
    }

    #[test]
    fn alignment_measures_distance_tilt_and_twist_to_the_nearest_quarter_turn() {
        // Block B's end face at x = +1/2 meets a block A whose end face is at its x = -1/2: A
        // one unit further along x is face to face.
        let (a, b) = (c("P", Block::B, Face::End), c("Q", Block::A, Face::End));
        let at = |x: f64, yaw: f64, roll: f64| {
            Isometry3::from_parts(
                Translation3::new(x, 0.0, 0.0),
                UnitQuaternion::from_euler_angles(roll.to_radians(), 0.0, yaw.to_radians()),
            )
        };
        let here = Isometry3::identity();
        let al = Alignment::of(&here, &a, &at(1.0, 0.0, 0.0), &b);
        assert!(al.distance < 1e-12 && al.normal_deg < 1e-6 && al.twist_deg < 1e-6, "{al:?}");
        // Turned a quarter turn about the normal: still a fit for a square face.
        let al = Alignment::of(&here, &a, &at(1.0, 0.0, 90.0), &b);
        assert!(al.twist_deg < 1e-6, "{al:?}");
        let al = Alignment::of(&here, &a, &at(1.0, 0.0, 30.0), &b);
        assert!((al.twist_deg - 30.0).abs() < 1e-9, "{al:?}");
        let al = Alignment::of(&here, &a, &at(1.0, 0.0, -70.0), &b);
        assert!((al.twist_deg - 20.0).abs() < 1e-9, "{al:?}");
        // Tilted 10 deg about z (the face centre moves with it) and 0.1 u further away.
        let al = Alignment::of(&here, &a, &at(1.1, 10.0, 0.0), &b);
        assert!((al.normal_deg - 10.0).abs() < 1e-9, "{al:?}");
        assert!(al.distance > 0.1 && !al.within(BondTolerance::EXACT) && al.within(BondTolerance::CONNECTOR));
        assert!(!Alignment::of(&here, &a, &at(1.0, 12.0, 0.0), &b).within(BondTolerance::CONNECTOR));
    }

    #[test]
    fn the_same_bonds_derived_in_place_give_the_same_robot_but_its_poses() {
        let desc = RobotDescription::from_ron(NINE_MODULE_RON, "nine_module.ron").unwrap();
        let r = Robot::new(desc).unwrap();
        let links: Vec<Isometry3<f64>> =
            (0..r.module_count()).map(|m| r.bodies().iter().find(|b| b.link_of == Some(m)).unwrap().pose).collect();
        let angles: Vec<[f64; 2]> = r.description().modules.iter().map(|m| m.angles).collect();
        // Moved and turned as a whole: the derived robot is posed as the original again.
        let shift =
            Isometry3::from_parts(Translation3::new(3.0, -2.0, 0.5), UnitQuaternion::from_euler_angles(0.0, 0.0, 1.0));
        let moved: Vec<Isometry3<f64>> = links.iter().map(|l| shift * l).collect();
        let d = r.rebonded(&moved, &angles, &BondChange::default()).unwrap();
        assert_eq!(d.hold_params(), r.hold_params());
        assert_eq!(d.bodies().len(), r.bodies().len());
        assert_eq!(d.description().bonds, r.description().bonds);
        for (x, y) in d.description().modules.iter().zip(&r.description().modules) {
            let diff = (0..3).map(|k| (x.position[k] - y.position[k]).abs()).fold(0.0, f64::max);
            assert!(diff < 1e-9, "{} moved by {diff}", x.name);
        }
        let derived = d.description().derived.as_ref().unwrap();
        assert_eq!(derived.tolerance, BondTolerance::CONNECTOR);
        // The derived description round-trips through RON; a written one never says `derived`.
        let back = RobotDescription::from_ron(&d.description().to_ron(), "d.ron").unwrap();
        assert_eq!(&back, d.description());
        assert!(!r.description().to_ron().contains("derived"));
        // One pose too few.
        assert!(matches!(
            r.rebonded(&moved[1..], &angles, &BondChange::default()),
            Err(RobotError::ModuleCount { expected: 9, .. })
        ));
    }
}
