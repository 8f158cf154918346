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
