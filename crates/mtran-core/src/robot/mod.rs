//! Robot descriptions: which M-TRAN modules, where, bonded how, and which shared parameters
//! drive each joint.
//!
//! A [`RobotDescription`] is the serialisable form (RON: the crate's `data/nine_module.ron`,
//! also at `scenarios/robots/` in the repository); a [`Robot`] is a validated description
//! together with what follows from it: the rigid bodies (bonded blocks merged), the tree of
//! joints, the oscillator network, and the input that holds the assembled pose.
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

mod build;
mod description;
mod docking;
mod error;
mod geometry;
mod structure;
mod union_find;

pub use description::{
    ActuatorDesc, Block, BlockRef, Bond, BondTolerance, Connector, ConnectorError, Derived, EdgeDesc, Face, ModuleDesc,
    RobotDescription,
};
pub use docking::{Alignment, BondChange, UPRIGHT_TIE_DEG};
pub use error::RobotError;
pub use geometry::{JOINT_LIMIT_DEG, block_frame};
pub use structure::{Part, Recognition};
pub use union_find::UnionFind;

use crate::network::OscillatorNetwork;
use crate::oscillator::{DEFAULT_GAIN, Drive, Oscillators};
use crate::params::{CoherentParams, ParamSpace};
use crate::units::deg;
use nalgebra::{Isometry3, Point3, Vector3};
use std::path::Path;
use std::sync::Arc;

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

impl JointInfo {
    /// The joint coordinate (rad) and its rate (rad/s) that an actuator output `a` (rad) and
    /// its rate `da` (rad/s) ask for: the physical angle `q = sign * a` measured from the
    /// assembled pose in the joint's own direction, `direction * (q - assembled_angle)`. The
    /// coordinate is 0 in the assembled robot and turns the child right-handed about
    /// [`JointInfo::axis`] relative to the parent (the convention of a hinge in MJCF as well).
    pub fn target(&self, a: f64, da: f64) -> (f64, f64) {
        (self.direction * (self.sign * a - self.assembled_angle), self.direction * self.sign * da)
    }

    /// The physical angle `q` (rad) at joint coordinate `coord` (rad): the inverse of
    /// [`JointInfo::target`]'s coordinate, `assembled_angle + direction * coord`.
    pub fn physical_angle(&self, coord: f64) -> f64 {
        self.assembled_angle + self.direction * coord
    }

    /// The joint's range in its coordinate (rad): the physical limits of +-[`JOINT_LIMIT_DEG`]
    /// measured from the assembled pose, lower bound first.
    pub fn coordinate_limits(&self) -> (f64, f64) {
        let limit = JOINT_LIMIT_DEG.to_radians();
        let (lo, hi) =
            (self.direction * (-limit - self.assembled_angle), self.direction * (limit - self.assembled_angle));
        (lo.min(hi), lo.max(hi))
    }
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
    hold: CoherentParams,
    space: ParamSpace,
}

/// The nine-module description: the crate's `data/nine_module.ron`, which the repository also
/// links as `scenarios/robots/nine_module.ron`.
pub const NINE_MODULE_RON: &str = include_str!("../../data/nine_module.ron");

/// The built-in robots, by name: the crate's `data/NAME.ron` (linked as
/// `scenarios/robots/NAME.ron` in the repository; `scenarios/robots/README.md` draws each).
pub const BUILTIN_ROBOTS: [(&str, &str); 7] = [
    ("nine_module", NINE_MODULE_RON),
    ("caterpillar9", include_str!("../../data/caterpillar9.ron")),
    ("caterpillar5", include_str!("../../data/caterpillar5.ron")),
    ("caterpillar3", include_str!("../../data/caterpillar3.ron")),
    ("mini_walker", include_str!("../../data/mini_walker.ron")),
    ("folded5", include_str!("../../data/folded5.ron")),
    ("folded3", include_str!("../../data/folded3.ron")),
];

impl Robot {
    /// The nine-module coherent configuration of the paper's Fig. 3 (MODEL.md section 3).
    pub fn nine_module() -> Self {
        Robot::builtin("nine_module").expect("the shipped description is valid")
    }

    /// A built-in robot by name ([`BUILTIN_ROBOTS`]), or `None`.
    pub fn builtin(name: &str) -> Option<Self> {
        let (file, text) = BUILTIN_ROBOTS.iter().find(|(n, _)| *n == name)?;
        let desc = RobotDescription::from_ron(text, &format!("{file}.ron")).expect("the shipped description parses");
        Some(Robot::new(desc).expect("the shipped description is valid"))
    }

    /// The names of the built-in robots, in [`BUILTIN_ROBOTS`]' order.
    pub fn builtin_names() -> impl Iterator<Item = &'static str> {
        BUILTIN_ROBOTS.iter().map(|(n, _)| *n)
    }

    /// Reads and validates a description file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, RobotError> {
        Robot::new(RobotDescription::load(path)?)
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

    /// The input that holds the robot still in its assembled pose: every amplitude and phase
    /// difference 0, `omega` 180 deg/s, and each shared offset `beta_k` at `sign * q` of the
    /// actuators that take it, `q` their physical angle in the assembled robot (an output `a`
    /// sets `q = sign * a`); an offset no actuator takes is 0. For the nine-module robot the
    /// offsets are `[0, 0, 0, 0, -90, 90]`.
    pub fn hold_params(&self) -> CoherentParams {
        self.hold
    }

    /// The robot's coherent parameters: its amplitude and offset groups, phase differences,
    /// `omega` and stance groups.
    pub fn space(&self) -> ParamSpace {
        self.space
    }

    /// Expands shared parameters onto actuators and edges (radians). A parameter the robot has
    /// and `params` do not (parameters of another robot) drives as 0; use parameters of
    /// [`Robot::space`], which [`InputSet::for_space`](crate::input_set::InputSet::for_space)
    /// and [`ParamSpace::adopt`] check.
    pub fn drive(&self, params: &CoherentParams) -> Drive {
        let get = |p| params.get(p).unwrap_or(0.0);
        Drive {
            alpha: self.desc.actuators.iter().map(|a| deg(get(a.alpha))).collect(),
            beta: self.desc.actuators.iter().map(|a| deg(get(a.beta))).collect(),
            phi: self.desc.edges.iter().map(|e| deg(e.sign * get(e.phi))).collect(),
            omega: deg(params.omega()),
        }
    }

    /// Oscillators for this robot at the paper's gain (10 /s), phases zero, driven by `params`.
    pub fn oscillators(&self, params: &CoherentParams) -> Oscillators {
        Oscillators::new(self.network.clone(), DEFAULT_GAIN, self.drive(params))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn every_built_in_robot_validates_and_is_named_as_its_file() {
        let expected = [
            ("nine_module", 9, "alpha1..6, beta1..6, phi1..5, omega", "beta1, beta2, beta3, beta4"),
            ("caterpillar9", 9, "alpha1..2, beta1..2, phi1..4, omega", "beta1"),
            ("caterpillar5", 5, "alpha1..2, beta1..2, phi1..4, omega", "beta1"),
            ("caterpillar3", 3, "alpha1..2, beta1..2, phi1..4, omega", "beta1"),
            ("mini_walker", 5, "alpha1..3, beta1..3, phi1..4, omega", "beta1, beta2, beta3"),
            ("folded5", 5, "alpha1..2, beta1..2, phi1..4, omega", "beta1"),
            ("folded3", 3, "alpha1..2, beta1..2, phi1..4, omega", "beta1"),
        ];
        assert_eq!(Robot::builtin_names().collect::<Vec<_>>(), expected.map(|e| e.0));
        for (name, modules, space, stance) in expected {
            let r = Robot::builtin(name).unwrap();
            assert_eq!((r.name(), r.module_count()), (name, modules));
            assert_eq!(r.actuator_count(), 2 * modules);
            assert_eq!(r.network().edge_count(), 2 * modules - 1, "{name}: a tree over the actuators");
            assert_eq!(r.space().to_string(), space, "{name}");
            let groups: Vec<String> = r.space().stance_groups().map(|g| g.to_string()).collect();
            assert_eq!(groups.join(", "), stance, "{name}");
            // The hold input has the robot's own parameters.
            assert_eq!(r.hold_params().space(), r.space());
        }
        assert!(Robot::builtin("walker").is_none());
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

    #[test]
    fn the_nine_module_robot_holds_at_its_assembled_angles() {
        let hold = Robot::nine_module().hold_params();
        let expected = CoherentParams::new([0.0; 6], [0.0, 0.0, 0.0, 0.0, -90.0, 90.0], [0.0; 5], 180.0).unwrap();
        assert_eq!(hold, expected);
        // Bit for bit: no negative zeros.
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(hold.beta()), bits(expected.beta()));
        assert_eq!(bits(hold.alpha()), bits(expected.alpha()));
        assert_eq!(bits(hold.phi()), bits(expected.phi()));
        assert_eq!(hold.space(), ParamSpace::NINE_MODULE, "the stance is the legs' offsets, derived");
        assert_eq!(Robot::nine_module().space(), ParamSpace::NINE_MODULE);
    }
}
