//! [`Robot::new`]: the validation of a description and the derivation of what follows from it,
//! one phase at a time (module frames; bonds; actuators; the oscillator network; rigid bodies
//! and the joint tree; reference and heading; the hold input).
//!
//! Where things are: this file ([`Robot::new`], which runs the phases in order, and the module
//! names), `frames.rs` (module and block frames), `bonds.rs` (bonds: connectors, faces, loops
//! and pieces), `actuators.rs` (one actuator per joint), `network.rs` (the oscillator edges
//! and network), `bodies.rs` (rigid bodies and the joint tree), `reference.rs` (reference
//! and heading), `hold.rs` (the hold input).

mod actuators;
mod bodies;
mod bonds;
mod frames;
mod hold;
mod network;
mod reference;
mod space;

use super::Robot;
use super::description::{Block, RobotDescription};
use super::error::RobotError;
use actuators::actuators;
use bodies::{joint_tree, rigid_bodies};
use bonds::bonds;
use frames::module_frames;
use hold::hold_params;
use network::network;
use reference::reference_and_heading;
use space::param_space;
use std::collections::HashMap;
use std::sync::Arc;

impl Robot {
    /// Validates a description: names unique and known, module axes sound, each connector used
    /// once, bonds between different modules and face to face, one piece, no kinematic loop,
    /// one actuator per joint with shared parameters of the right kind, a tree of oscillator
    /// edges, no two blocks of different modules overlapping, shared groups numbered from 1
    /// with none left out (the robot's [`ParamSpace`](crate::params::ParamSpace)), and actuators that share an offset asking for the same value of it to hold the
    /// assembled pose ([`Robot::hold_params`]).
    pub fn new(desc: RobotDescription) -> Result<Self, RobotError> {
        let names = ModuleNames::new(&desc)?;
        // Module frames and block frames.
        let frames = module_frames(&desc)?;
        // No two blocks of different modules in one place.
        bonds::no_overlap(&desc, &frames)?;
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
        // The coherent parameters, and the input that holds the assembled pose.
        let space = param_space(&desc)?;
        let hold = hold_params(&desc, &names, &space)?;
        Ok(Self {
            desc,
            bodies: tree.bodies,
            joints: tree.joints,
            network: Arc::new(network),
            reference_body: reference.body,
            heading: reference.heading,
            block_poses: frames.blocks,
            hold,
            space,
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
    fn overlapping_blocks_are_refused_naming_both() {
        // LF2 moved onto LF1: its block A sits where LF1's block B is.
        let mut d = nine();
        let lf2 = d.modules.iter().position(|m| m.name == "LF2").unwrap();
        d.modules[lf2].position = [1.5, 1.0, 0.0];
        d.bonds.retain(|b| b.1.module != "LF2");
        match expect(d) {
            RobotError::Overlap { first, second, distance } => {
                assert_eq!((first.as_str(), second.as_str()), ("LF1.A", "LF2.A"));
                assert!(distance < 1.0, "{distance}");
            }
            e => panic!("{e}"),
        }
    }

    #[test]
    fn the_stance_is_declared_or_the_offsets_of_joints_off_the_vertical() {
        // Derived: Module 1's joints turn about vertical axes, so beta5 and beta6 are not in it.
        let derived: Vec<ParamName> = Robot::new(nine()).unwrap().space().stance_groups().collect();
        assert_eq!(derived, (1..=4).map(ParamName::Beta).collect::<Vec<_>>());
        let mut d = nine();
        d.stance = vec![ParamName::Beta(4), ParamName::Beta(2)];
        let declared: Vec<ParamName> = Robot::new(d.clone()).unwrap().space().stance_groups().collect();
        assert_eq!(declared, vec![ParamName::Beta(2), ParamName::Beta(4)]);
        d.stance = vec![ParamName::Beta(7)];
        assert!(expect(d.clone()).to_string().contains("`beta7` is not one of the robot's offset groups (beta1..6)"));
        d.stance = vec![ParamName::Alpha(1)];
        assert!(matches!(expect(d), RobotError::BadParameter { .. }));
        // An empty declaration is not written, so the description (and the motion model's key,
        // which hashes it) is what it was.
        assert!(!nine().to_ron().contains("stance"));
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
        // Opposite signs hold opposite angles; the groups are numbered from 1 with none left
        // out.
        let text = r#"RobotDescription(name: "pair", reference: "P", heading: [(module: "P", block: A)],
            modules: [(name: "P", position: (0, 0, 0), x_axis: (1, 0, 0), joint_axis: (0, 1, 0), angles: (30, -30))],
            bonds: [],
            actuators: [
              (name: "p", module: "P", block: A, sign: 1, alpha: "alpha1", beta: "beta1"),
              (name: "q", module: "P", block: B, sign: -1, alpha: "alpha1", beta: "beta1"),
            ],
            edges: [(from: "p", to: "q", phi: "phi1")],
        )"#;
        let r = Robot::new(RobotDescription::from_ron(text, "pair.ron").unwrap()).unwrap();
        assert_eq!(r.hold_params().beta(), [30.0]);
        assert_eq!(r.space().to_string(), "alpha1, beta1, phi1, omega");
        let gap = text.replace("\"beta1\"", "\"beta2\"");
        match Robot::new(RobotDescription::from_ron(&gap, "pair.ron").unwrap()).unwrap_err() {
            RobotError::BadParameter { what, .. } => assert!(what.contains("no offset group is beta1"), "{what}"),
            e => panic!("{e}"),
        }
    }
}
