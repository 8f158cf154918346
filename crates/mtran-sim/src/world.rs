//! The template world every rollout starts from, and [`Simulator::new`] that builds it.
//!
//! Building runs in phases: check the settings, the obstacles and the bounds; insert the
//! robot's rigid bodies and block colliders; join the bodies with motorised, limited revolute
//! joints; add the ground and the obstacles; choose the integration parameters; and run the
//! forward kinematics once.

use crate::config::{Bounds, Obstacle, SimConfig};
use crate::error::SimError;
use crate::geometry::{block_points, scale_to_m, to_pose};
use crate::simulator::Simulator;
use mtran_core::robot::{Block, BodyInfo, JointInfo, Robot};
use mtran_core::units::U;
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;
use std::sync::Arc;

/// Every physics set of one world: cloned from the template for each rollout.
#[derive(Clone)]
pub(crate) struct Sets {
    pub(crate) bodies: RigidBodySet,
    pub(crate) colliders: ColliderSet,
    pub(crate) impulse_joints: ImpulseJointSet,
    pub(crate) multibody_joints: MultibodyJointSet,
    pub(crate) islands: IslandManager,
    pub(crate) broad_phase: BroadPhaseBvh,
    pub(crate) narrow_phase: NarrowPhase,
    pub(crate) ccd: CCDSolver,
    pub(crate) soft_bodies: SoftBodySet,
}

/// Collision groups: the robot, the ground, the obstacles.
const ROBOT: Group = Group::GROUP_1;
const GROUND: Group = Group::GROUP_2;
const OBSTACLE: Group = Group::GROUP_3;

/// The robot's rigid bodies as inserted into the template, in the robot's body order.
struct RobotBodies {
    body_handles: Vec<RigidBodyHandle>,
    /// Template pose of each body (m).
    template_poses: Vec<Isometry3<f64>>,
    /// Per block (module * 2 + block index): body index and pose in the body frame (m).
    blocks: Vec<(usize, Isometry3<f64>)>,
    robot_colliders: Vec<ColliderHandle>,
    /// Per block (module * 2 + block index): its collider.
    block_colliders: Vec<ColliderHandle>,
}

impl Simulator {
    /// Builds the template world for `robot` with `config`, static box `obstacles` and,
    /// optionally, `bounds` Module 1 must stay in.
    pub fn new(
        robot: Robot,
        config: SimConfig,
        obstacles: Vec<Obstacle>,
        bounds: Option<Bounds>,
    ) -> Result<Self, SimError> {
        config.validate()?;
        for (index, o) in obstacles.iter().enumerate() {
            o.validate(index)?;
        }
        if let Some(b) = bounds {
            b.validate()?;
        }

        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let mut multibody_joints = MultibodyJointSet::new();
        let lift = lift_above_ground(&robot);
        let parts = insert_bodies(&robot, &config, lift, &mut bodies, &mut colliders);
        let (joint_handles, joint_frames) = insert_joints(&robot, &config, lift, &parts, &mut multibody_joints);
        insert_ground(&config, &mut colliders);
        let obstacle_colliders = insert_obstacles(&config, &obstacles, &mut colliders);
        let integration = integration_parameters(&config);

        let ref_body = robot.reference_body();
        let reference_up = robot.bodies()[ref_body].pose.rotation.inverse() * Vector3::z();
        let template = Sets::template(bodies, colliders, multibody_joints, &joint_handles);

        let RobotBodies { body_handles, template_poses, blocks, robot_colliders, block_colliders } = parts;
        Ok(Self {
            robot: Arc::new(robot),
            config,
            obstacles,
            bounds,
            template,
            integration,
            body_handles,
            joint_handles,
            joint_frames,
            obstacle_colliders,
            robot_colliders,
            block_colliders,
            blocks,
            reference_up,
            template_poses,
            topology: None,
        })
    }
}

impl Sets {
    /// The template's sets around the robot, ground and obstacles, with the forward kinematics
    /// run once so that every link agrees with its joint at coordinate 0.
    fn template(
        bodies: RigidBodySet,
        colliders: ColliderSet,
        multibody_joints: MultibodyJointSet,
        joint_handles: &[MultibodyJointHandle],
    ) -> Self {
        let mut template = Sets {
            bodies,
            colliders,
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints,
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            ccd: CCDSolver::new(),
            soft_bodies: SoftBodySet::new(),
        };
        if let Some(&h) = joint_handles.first() {
            let (mb, _) = template.multibody_joints.get_mut(h).expect("inserted");
            mb.forward_kinematics(&template.bodies, true);
            mb.update_rigid_bodies(&mut template.bodies, true);
        }
        template
    }
}

/// The lift (m) that rests the assembled robot just above the ground: its lowest point is
/// 1/2 u below the joint axes of a flat robot.
fn lift_above_ground(robot: &Robot) -> Isometry3<f64> {
    let lowest = robot
        .bodies()
        .iter()
        .flat_map(|b| b.blocks.iter())
        .map(|&(m, blk)| robot.block_pose(m, blk).translation.z)
        .fold(f64::INFINITY, f64::min);
    Isometry3::translation(0.0, 0.0, (0.5 - lowest) * U + 0.0005)
}

/// Inserts one dynamic body per rigid body of the robot, lifted, with a collider per block.
fn insert_bodies(
    robot: &Robot,
    config: &SimConfig,
    lift: Isometry3<f64>,
    bodies: &mut RigidBodySet,
    colliders: &mut ColliderSet,
) -> RobotBodies {
    let robot_groups = InteractionGroups::new(ROBOT, GROUND | OBSTACLE, InteractionTestMode::And);
    let mut out = RobotBodies {
        body_handles: Vec::new(),
        template_poses: Vec::new(),
        blocks: vec![(0, Isometry3::identity()); robot.module_count() * 2],
        robot_colliders: Vec::new(),
        block_colliders: vec![ColliderHandle::invalid(); robot.module_count() * 2],
    };
    for (bi, info) in robot.bodies().iter().enumerate() {
        let pose = lift * scale_to_m(&info.pose);
        let handle = bodies.insert(body_builder(info, &pose, config).build());
        for &(m, blk) in &info.blocks {
            let local = info.pose.inverse() * robot.block_pose(m, blk);
            let local_m = scale_to_m(&local);
            let collider = block_collider(blk, &local_m, config, robot_groups);
            let ch = colliders.insert_with_parent(collider, handle, bodies);
            out.robot_colliders.push(ch);
            let idx = m * 2 + blk.index();
            out.block_colliders[idx] = ch;
            out.blocks[idx] = (bi, local_m);
        }
        out.body_handles.push(handle);
        out.template_poses.push(pose);
    }
    out
}

/// A dynamic body at `pose` (m); a link gets its mass here, without a collider (its frame
/// lies inside the blocks' shapes).
fn body_builder(info: &BodyInfo, pose: &Isometry3<f64>, config: &SimConfig) -> RigidBodyBuilder {
    let mut builder = RigidBodyBuilder::dynamic().pose(to_pose(pose)).can_sleep(false);
    if info.blocks.is_empty() {
        let l = (U * 2.0) as f32;
        let m = config.link_mass as f32;
        let inertia = m * l * l / 12.0;
        builder = builder.additional_mass_properties(MassProperties::new(
            Vector::ZERO,
            m,
            Vector::new(inertia, inertia, inertia),
        ));
    }
    builder
}

/// The collider of one block at `local` (m) in its body's frame.
fn block_collider(blk: Block, local: &Isometry3<f64>, config: &SimConfig, groups: InteractionGroups) -> Collider {
    let end_x = if blk == Block::A { -0.5 } else { 0.5 };
    ColliderBuilder::convex_hull(&block_points(end_x))
        .expect("the block shape is a valid hull")
        .position(to_pose(local))
        .mass(config.block_mass as f32)
        .friction(config.friction as f32)
        .collision_groups(groups)
        .build()
}

/// Joins the bodies with one revolute joint per joint of the robot (one multibody, self
/// contacts off); returns the joints' handles and their frames in their child bodies.
fn insert_joints(
    robot: &Robot,
    config: &SimConfig,
    lift: Isometry3<f64>,
    parts: &RobotBodies,
    multibody_joints: &mut MultibodyJointSet,
) -> (Vec<MultibodyJointHandle>, Vec<Isometry3<f64>>) {
    let (mut joint_handles, mut joint_frames) = (Vec::new(), Vec::new());
    for j in robot.joints() {
        let joint = revolute_joint(j, config, lift, &parts.template_poses);
        let h = multibody_joints
            .insert(parts.body_handles[j.parent], parts.body_handles[j.child], joint, true)
            .expect("the robot's joints form a tree");
        joint_handles.push(h);
        joint_frames.push(joint_frame(j, lift, &parts.template_poses[j.child]));
    }
    if let Some(&h) = joint_handles.first() {
        let (mb, _) = multibody_joints.get_mut(h).expect("just inserted");
        mb.set_self_contacts_enabled(false);
    }
    (joint_handles, joint_frames)
}

/// A frame at the joint's anchor whose `x` is its axis, in the lifted assembled robot (m).
fn joint_world_frame(j: &JointInfo, lift: Isometry3<f64>) -> Isometry3<f64> {
    // The joint axis runs through the block's centre (a point: lifted with the robot).
    let anchor = lift * nalgebra::Point3::from(j.anchor.coords * U);
    let rot = UnitQuaternion::rotation_between(&Vector3::x(), &j.axis)
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI));
    Isometry3::from_parts(anchor.coords.into(), rot)
}

/// The joint's frame (anchor, `x` along the axis) in its child body's frame (m).
fn joint_frame(j: &JointInfo, lift: Isometry3<f64>, child_pose: &Isometry3<f64>) -> Isometry3<f64> {
    child_pose.inverse() * joint_world_frame(j, lift)
}

/// One joint: free to turn about its axis within the joint limits, with a force-based motor
/// (at rest until a rollout drives it) and no contacts between the two bodies.
fn revolute_joint(
    j: &JointInfo,
    config: &SimConfig,
    lift: Isometry3<f64>,
    template_poses: &[Isometry3<f64>],
) -> GenericJoint {
    let frame = joint_world_frame(j, lift);
    let f1 = template_poses[j.parent].inverse() * frame;
    let f2 = template_poses[j.child].inverse() * frame;
    let (lo, hi) = j.coordinate_limits();
    GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
        .local_frame1(to_pose(&f1))
        .local_frame2(to_pose(&f2))
        .limits(JointAxis::AngX, [lo as f32, hi as f32])
        .motor_model(JointAxis::AngX, MotorModel::ForceBased)
        .set_motor(JointAxis::AngX, 0.0, 0.0, config.motor.stiffness as f32, config.motor.damping as f32)
        .motor_max_force(JointAxis::AngX, config.motor.max_torque as f32)
        .contacts_enabled(false)
        .build()
}

/// The ground: the half-space z <= 0.
fn insert_ground(config: &SimConfig, colliders: &mut ColliderSet) {
    let ground_groups = InteractionGroups::new(GROUND, ROBOT, InteractionTestMode::And);
    colliders.insert(
        ColliderBuilder::halfspace(rapier3d::na::Unit::new_unchecked(Vector::Z))
            .friction(config.friction as f32)
            .collision_groups(ground_groups)
            .build(),
    );
}

/// One static cuboid collider per obstacle, in the obstacles' order.
fn insert_obstacles(config: &SimConfig, obstacles: &[Obstacle], colliders: &mut ColliderSet) -> Vec<ColliderHandle> {
    let obstacle_groups = InteractionGroups::new(OBSTACLE, ROBOT, InteractionTestMode::And);
    let mut obstacle_colliders = Vec::new();
    for o in obstacles {
        let iso = Isometry3::from_parts(
            Vector3::new(o.center[0] * U, o.center[1] * U, o.center[2] * U).into(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), o.yaw_deg.to_radians()),
        );
        let h = colliders.insert(
            ColliderBuilder::cuboid(
                (o.size[0] * U / 2.0) as f32,
                (o.size[1] * U / 2.0) as f32,
                (o.size[2] * U / 2.0) as f32,
            )
            .position(to_pose(&iso))
            .friction(config.friction as f32)
            .collision_groups(obstacle_groups)
            .build(),
        );
        obstacle_colliders.push(h);
    }
    obstacle_colliders
}

/// The integration parameters: the time step, the solver's iterations and the friction model.
fn integration_parameters(config: &SimConfig) -> IntegrationParameters {
    let mut integration = IntegrationParameters { dt: config.dt as f32, ..Default::default() };
    integration.num_solver_iterations = config.solver_iterations;
    integration.num_internal_pgs_iterations = config.pgs_iterations;
    integration.num_internal_stabilization_iterations = config.stabilization_iterations;
    if config.coulomb_friction {
        integration.friction_model = FrictionModel::Coulomb;
    }
    integration
}
