//! The serialisable description of a robot: modules, bonds, actuators, oscillator edges, and
//! the reference and heading used for planning (RON, see the crate's `data/nine_module.ron`).

use super::error::RobotError;
use crate::params::ParamName;
use crate::source::{from_ron_file, from_ron_str};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One of a module's two blocks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Block {
    /// The active block.
    A,
    /// The passive block.
    B,
}

impl Block {
    /// The block's place in a module: `A` is 0, `B` is 1.
    pub fn index(self) -> usize {
        match self {
            Block::A => 0,
            Block::B => 1,
        }
    }

    /// The module's other block.
    pub fn other(self) -> Block {
        match self {
            Block::A => Block::B,
            Block::B => Block::A,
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

/// A connector name that is not `module.block.face`: the name and what is wrong with it.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("connector `{name}`: {why} (a connector is `module.block.face`, e.g. `P1.A.End`)")]
pub struct ConnectorError {
    /// The name given.
    pub name: String,
    /// What is wrong with it.
    pub why: &'static str,
}

impl std::str::FromStr for Connector {
    type Err = ConnectorError;

    /// A connector from its name as [`Connector`]'s `Display` writes it: `P1.A.End`,
    /// `C3.B.SidePlus` (the module's name may itself hold dots).
    fn from_str(name: &str) -> Result<Self, Self::Err> {
        let bad = |why| ConnectorError { name: name.to_string(), why };
        let mut parts = name.rsplitn(3, '.');
        let (Some(face), Some(block), Some(module)) = (parts.next(), parts.next(), parts.next()) else {
            return Err(bad("not three parts"));
        };
        let block = match block {
            "A" => Block::A,
            "B" => Block::B,
            _ => return Err(bad("the block is A or B")),
        };
        let face = match face {
            "End" => Face::End,
            "SidePlus" => Face::SidePlus,
            "SideMinus" => Face::SideMinus,
            _ => return Err(bad("the face is End, SidePlus or SideMinus")),
        };
        if module.is_empty() {
            return Err(bad("no module"));
        }
        Ok(Connector { module: module.to_string(), block, face })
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
    /// The shared amplitude group, `alphaN` (actuators that mirror each other share one).
    pub alpha: ParamName,
    /// The shared offset group, `betaN`.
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
    /// The shared phase difference, `phiN`.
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

/// The serialisable description of a modular robot. Validate it with
/// [`Robot::new`](super::Robot::new).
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
    /// The offset groups that make the robot's stance ([`crate::stance::Stance`]); empty
    /// (the default) takes every offset group of a joint whose axis is off the vertical.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stance: Vec<ParamName>,
    /// Set only on a description a simulation derived when the robot's bonds changed
    /// ([`Robot::rebonded`](super::Robot::rebonded)): its modules are posed as they were at the
    /// change, its new bonds were made where the faces were, and it holds still as the robot it
    /// came from did. `None` (the default, and what a written description says): every bond
    /// is held to [`BondTolerance::EXACT`] and the hold input follows the assembled angles.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub derived: Option<Derived>,
}

/// What a description derived in a simulation carries ([`RobotDescription::derived`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Derived {
    /// How far apart its bonded faces may be ([`BondTolerance::CONNECTOR`]).
    pub tolerance: BondTolerance,
    /// The offsets of its hold input, `beta1..` (the robot's it was derived from: the assembled
    /// angles of a derived description are wherever the joints were, which need not agree
    /// within an offset group).
    pub hold_beta: Vec<f64>,
}

/// How far apart two faces may be and still be bonded: the distance between their centres and
/// the angle between one's normal and the other's reversed, and (for a bond being made) the
/// twist of one face against the other about the normal, to the nearest quarter turn.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BondTolerance {
    /// Distance between the face centres, u.
    pub distance: f64,
    /// Angle between the normals (and the twist), degrees.
    pub angle_deg: f64,
}

impl BondTolerance {
    /// What a written description is held to: face centres within 1e-3 u, normals within
    /// 0.1 deg.
    pub const EXACT: Self = Self { distance: 1e-3, angle_deg: 0.1 };

    /// When a connector latches: face centres within 0.01 m (1/6 u) and normals and twist
    /// within 0.2 rad (11.46 deg). M-TRAN's own latching tolerance is not published in the
    /// sources this project follows; these are the defaults of the Webots `Connector` node
    /// (`distanceTolerance` 0.01 m, `axisTolerance` and `rotationTolerance` 0.2 rad), made for
    /// the reconfiguration of modular robots, at M-TRAN's scale (u = 0.06 m).
    pub const CONNECTOR: Self = Self { distance: 0.01 / crate::units::U, angle_deg: 11.459155902616464 };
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_connector_reads_back_from_its_name_and_a_bad_name_says_what_is_wrong() {
        for c in [
            Connector { module: "C1".into(), block: Block::B, face: Face::End },
            Connector { module: "arm.left".into(), block: Block::A, face: Face::SideMinus },
        ] {
            assert_eq!(c.to_string().parse::<Connector>(), Ok(c));
        }
        let why = |s: &str| s.parse::<Connector>().unwrap_err().why;
        assert_eq!(why("C1.End"), "not three parts");
        assert_eq!(why("C1.C.End"), "the block is A or B");
        assert_eq!(why("C1.A.Top"), "the face is End, SidePlus or SideMinus");
        assert_eq!(why(".A.End"), "no module");
        assert!("C1.C.End".parse::<Connector>().unwrap_err().to_string().contains("`C1.C.End`"));
    }
}
