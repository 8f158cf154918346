//! Why a robot description is not valid.

use super::description::Block;
use crate::network::NetworkError;
use crate::params::ParamName;
use crate::source::SourceError;
use thiserror::Error;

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
    /// The robot a change of bonds makes is not the structure the change was to form.
    #[error(
        "the change of bonds makes a robot that is not `{structure}`: no matching of its modules with \
         the structure's gives every bond of the structure, turned as it is there"
    )]
    NotStructure {
        /// The structure's name.
        structure: String,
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
    /// Two blocks of different modules in one place.
    #[error(
        "blocks {first} and {second} overlap: their centres are {distance:.3} u apart, and blocks \
         meet at 1 u (face to face)"
    )]
    Overlap {
        /// One block, `module.A` or `module.B`.
        first: String,
        /// The other.
        second: String,
        /// The distance between their centres, u.
        distance: f64,
    },
    /// The reference module or the heading blocks are missing or unusable.
    #[error("{0}")]
    BadReference(String),
    /// Two actuators share an offset but their assembled angles ask for different values of
    /// it, so no parameters hold the robot still in its assembled pose (an actuator's output
    /// `a` sets the physical angle `q = sign * a`, so it holds the angle `q` at `a = sign * q`).
    #[error(
        "actuators `{first}` and `{second}` share {param}, but their assembled angles \
         ({first_angle_deg} deg and {second_angle_deg} deg) ask for different values of it"
    )]
    AssembledAnglesDisagree {
        /// The shared offset group, `betaN`.
        param: ParamName,
        /// The first actuator taking it.
        first: String,
        /// The first actuator's physical angle in the assembled robot, degrees.
        first_angle_deg: f64,
        /// A later actuator taking it that asks for another value.
        second: String,
        /// That actuator's physical angle in the assembled robot, degrees.
        second_angle_deg: f64,
    },
    /// A bond change releases a bond the robot does not have.
    #[error("there is no bond {bond} to release")]
    NoSuchBond {
        /// The bond, `module.block.face` to `module.block.face`.
        bond: String,
    },
    /// A bond change makes a bond whose faces are not aligned within the connector tolerance.
    #[error(
        "faces {a} and {b} are not aligned to bond: {distance:.3} u apart, normals at \
         {normal_deg:.1} deg, twisted {twist_deg:.1} deg from a quarter turn (tolerance {tolerance_u:.3} u, \
         {tolerance_deg:.1} deg)"
    )]
    NotAligned {
        /// First connector.
        a: String,
        /// Second connector.
        b: String,
        /// Distance between the face centres, u.
        distance: f64,
        /// Angle between one normal and the other's opposite, degrees.
        normal_deg: f64,
        /// Twist about the normal from the nearest quarter turn, degrees.
        twist_deg: f64,
        /// The distance allowed, u.
        tolerance_u: f64,
        /// The angles allowed, degrees.
        tolerance_deg: f64,
    },
    /// Module poses or angles that are not one per module of the robot.
    #[error("expected {expected} module poses and angle pairs, one per module, got {got}")]
    ModuleCount {
        /// The robot's module count.
        expected: usize,
        /// How many were given.
        got: usize,
    },
}
