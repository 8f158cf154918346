//! The M-TRAN robot in Rapier: building the world, settling, and exact rollouts.

use crate::config::{Bounds, Obstacle, SimConfig};
use crate::state::{BodyPose, Frame, Invalid, Pose2, Rollout, SimState};
use mtran_core::oscillator::Oscillators;
use mtran_core::params::CoherentParams;
use mtran_core::robot::{JOINT_LIMIT_DEG, Robot};
use mtran_core::units::{U, wrap_pi};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use thiserror::Error;

/// Why a simulation could not be built or run.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SimError {
    /// A duration that is not a positive finite number of seconds.
    #[error("duration must be a positive number of seconds, got {0}")]
    BadDuration(f64),
    /// An obstacle of non-positive or non-finite size, or with a non-finite position.
    #[error("obstacle {index}: {what}")]
    BadObstacle {
        /// Index of the obstacle.
        index: usize,
        /// What is wrong.
        what: String,
    },
    /// Bounds that are empty or not finite.
    #[error("bounds {0:?} are empty or not finite")]
    BadBounds(Bounds),
    /// A setting that cannot work (non-positive time step, ...).
    #[error("simulation setting {name} = {value} is not allowed: {why}")]
    BadConfig {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why not.
        why: &'static str,
    },
    /// A state made for another robot.
    #[error("the state has {got} joints, the robot {expected}")]
    StateMismatch {
        /// The robot's joint count.
        expected: usize,
        /// The state's.
        got: usize,
    },
    /// A start pose that is not finite.
    #[error("start pose {0:?} is not finite")]
    BadPose(Pose2),
    /// The caller's cancel flag was set during [`Simulator::rollout_cancellable`].
    #[error("cancelled")]
    Cancelled,
}

/// Every physics set of one world: cloned from the template for each rollout.
#[derive(Clone)]
struct Sets {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    ccd: CCDSolver,
    soft_bodies: SoftBodySet,
}

/// Collision groups: the robot, the ground, the obstacles.
const ROBOT: Group = Group::GROUP_1;
const GROUND: Group = Group::GROUP_2;
const OBSTACLE: Group = Group::GROUP_3;

/// A simulator of one robot among fixed obstacles.
///
/// It holds a template world (robot at its assembled pose resting above the ground, the
/// ground, the obstacles). Every [`Simulator::rollout`] clones the template, restores the
/// given [`SimState`] into it, and steps; nothing carries over between rollouts, so results do
/// not depend on what ran before or on which thread runs them. `Simulator` is `Send + Sync`.
///
/// # Example
/// ```no_run
/// use mtran_core::prelude::*;
/// use mtran_sim::{Pose2, SimConfig, Simulator};
/// let sim = Simulator::new(Robot::nine_module(), SimConfig::default(), vec![], None).unwrap();
/// let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0).unwrap();
/// let r = sim.rollout(&start, &CoherentParams::preset("fig5").unwrap(), 2.0).unwrap();
/// println!("moved to {:?}", r.final_pose());
/// ```
pub struct Simulator {
    robot: Arc<Robot>,
    config: SimConfig,
    obstacles: Vec<Obstacle>,
    bounds: Option<Bounds>,
    template: Sets,
    integration: IntegrationParameters,
    body_handles: Vec<RigidBodyHandle>,
    joint_handles: Vec<MultibodyJointHandle>,
    obstacle_colliders: Vec<ColliderHandle>,
    robot_colliders: Vec<ColliderHandle>,
    /// Per block (module * 2 + block index): body index and pose in the body frame (m).
    blocks: Vec<(usize, Isometry3<f64>)>,
    /// Module 1's up axis in the reference body's frame.
    reference_up: Vector3<f64>,
    /// Template pose of each body (m), for the start state.
    template_poses: Vec<Isometry3<f64>>,
}

fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let iso32: Isometry3<f32> = iso.cast::<f32>();
    iso32.into()
}

fn from_pose(p: &Pose) -> Isometry3<f64> {
    let iso: Isometry3<f32> = (*p).into();
    iso.cast::<f64>()
}

fn pack(p: &Pose) -> BodyPose {
    let t = p.translation;
    let r = p.rotation;
    [t.x, t.y, t.z, r.x, r.y, r.z, r.w]
}

fn unpack(b: &BodyPose) -> Pose {
    Pose::from_parts(Vector::new(b[0], b[1], b[2]), Rotation::from_xyzw(b[3], b[4], b[5], b[6]).normalize())
}

/// The block's convex shape in its own frame (u): the end half a half-cube, the link half a
/// half-cylinder of radius 1/2 about the joint axis (`y`).
fn block_points(end_x: f64) -> Vec<Vector> {
    let s = end_x.signum();
    let mut pts = Vec::new();
    for y in [-0.5, 0.5] {
        for z in [-0.5, 0.5] {
            pts.push(Vector::new((s * 0.5 * U) as f32, (y * U) as f32, (z * U) as f32));
        }
        for k in 0..=8 {
            let a = std::f64::consts::PI * (k as f64 / 8.0 - 0.5);
            pts.push(Vector::new((-s * 0.5 * a.cos() * U) as f32, (y * U) as f32, (0.5 * a.sin() * U) as f32));
        }
    }
    pts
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
        let bad = |name, value: f64, why| Err(SimError::BadConfig { name, value, why });
        if !(config.dt.is_finite() && config.dt > 0.0 && config.dt <= 0.05) {
            return bad("dt", config.dt, "must be in (0, 0.05] s");
        }
        if config.solver_iterations == 0 || config.solver_iterations > 100 {
            return bad("solver_iterations", config.solver_iterations as f64, "must be 1..=100");
        }
        if config.pgs_iterations == 0 || config.pgs_iterations > 100 {
            return bad("pgs_iterations", config.pgs_iterations as f64, "must be 1..=100");
        }
        for (name, v) in [
            ("friction", config.friction),
            ("block_mass", config.block_mass),
            ("link_mass", config.link_mass),
            ("motor.max_torque", config.motor.max_torque),
            ("gain", config.gain),
            ("tip_angle_deg", config.tip_angle_deg),
            ("max_speed", config.max_speed),
            ("sample_rate", config.sample_rate),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, v, "must be a positive number");
            }
        }
        for (name, v) in [("motor.stiffness", config.motor.stiffness), ("motor.damping", config.motor.damping)] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, v, "must be a non-negative number");
            }
        }
        for (index, o) in obstacles.iter().enumerate() {
            if o.center.iter().chain(std::iter::once(&o.yaw_deg)).any(|v| !v.is_finite()) {
                return Err(SimError::BadObstacle { index, what: "centre or yaw is not finite".into() });
            }
            if o.size.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
                return Err(SimError::BadObstacle { index, what: format!("size {:?} must be positive", o.size) });
            }
        }
        if let Some(b) = bounds {
            let ok = b.min.iter().chain(&b.max).all(|v| v.is_finite()) && b.min[0] < b.max[0] && b.min[1] < b.max[1];
            if !ok {
                return Err(SimError::BadBounds(b));
            }
        }

        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let mut multibody_joints = MultibodyJointSet::new();
        let robot_groups = InteractionGroups::new(ROBOT, GROUND | OBSTACLE, InteractionTestMode::And);

        // Rest the assembled robot just above the ground: its lowest point is 1/2 u below
        // the joint axes of a flat robot.
        let lowest = robot
            .bodies()
            .iter()
            .flat_map(|b| b.blocks.iter())
            .map(|&(m, blk)| robot.block_pose(m, blk).translation.z)
            .fold(f64::INFINITY, f64::min);
        let lift = Isometry3::translation(0.0, 0.0, (0.5 - lowest) * U + 0.0005);
        let scale = |iso: &Isometry3<f64>| {
            let mut i = *iso;
            i.translation.vector *= U;
            i
        };

        let mut body_handles = Vec::new();
        let mut template_poses = Vec::new();
        let mut blocks = vec![(0, Isometry3::identity()); robot.module_count() * 2];
        let mut robot_colliders = Vec::new();
        for (bi, info) in robot.bodies().iter().enumerate() {
            let pose = lift * scale(&info.pose);
            let mut builder = RigidBodyBuilder::dynamic().pose(to_pose(&pose)).can_sleep(false);
            if info.blocks.is_empty() {
                // A link: mass without a collider (its frame lies inside the blocks' shapes).
                let l = (U * 2.0) as f32;
                let m = config.link_mass as f32;
                let inertia = m * l * l / 12.0;
                builder = builder.additional_mass_properties(MassProperties::new(
                    Vector::ZERO,
                    m,
                    Vector::new(inertia, inertia, inertia),
                ));
            }
            let handle = bodies.insert(builder.build());
            for &(m, blk) in &info.blocks {
                let local = info.pose.inverse() * robot.block_pose(m, blk);
                let local_m = scale(&local);
                let end_x = if blk == mtran_core::robot::Block::A { -0.5 } else { 0.5 };
                let collider = ColliderBuilder::convex_hull(&block_points(end_x))
                    .expect("the block shape is a valid hull")
                    .position(to_pose(&local_m))
                    .mass(config.block_mass as f32)
                    .friction(config.friction as f32)
                    .collision_groups(robot_groups)
                    .build();
                robot_colliders.push(colliders.insert_with_parent(collider, handle, &mut bodies));
                let idx = m * 2 + if blk == mtran_core::robot::Block::A { 0 } else { 1 };
                blocks[idx] = (bi, local_m);
            }
            body_handles.push(handle);
            template_poses.push(pose);
        }

        let limit = JOINT_LIMIT_DEG.to_radians();
        let mut joint_handles = Vec::new();
        for j in robot.joints() {
            // The joint axis runs through the block's centre (a point: lifted with the robot).
            let anchor = lift * nalgebra::Point3::from(j.anchor.coords * U);
            // A frame at the anchor whose x is the joint axis.
            let rot = UnitQuaternion::rotation_between(&Vector3::x(), &j.axis)
                .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI));
            let frame = Isometry3::from_parts(anchor.coords.into(), rot);
            let f1 = template_poses[j.parent].inverse() * frame;
            let f2 = template_poses[j.child].inverse() * frame;
            let (lo, hi) = ((-limit - j.assembled_angle) * j.direction, (limit - j.assembled_angle) * j.direction);
            let (lo, hi) = (lo.min(hi), lo.max(hi));
            let joint = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                .local_frame1(to_pose(&f1))
                .local_frame2(to_pose(&f2))
                .limits(JointAxis::AngX, [lo as f32, hi as f32])
                .motor_model(JointAxis::AngX, MotorModel::ForceBased)
                .set_motor(JointAxis::AngX, 0.0, 0.0, config.motor.stiffness as f32, config.motor.damping as f32)
                .motor_max_force(JointAxis::AngX, config.motor.max_torque as f32)
                .contacts_enabled(false)
                .build();
            let h = multibody_joints
                .insert(body_handles[j.parent], body_handles[j.child], joint, true)
                .expect("the robot's joints form a tree");
            joint_handles.push(h);
        }
        if let Some(&h) = joint_handles.first() {
            let (mb, _) = multibody_joints.get_mut(h).expect("just inserted");
            mb.set_self_contacts_enabled(false);
        }

        // The ground: the half-space z <= 0.
        let ground_groups = InteractionGroups::new(GROUND, ROBOT, InteractionTestMode::And);
        colliders.insert(
            ColliderBuilder::halfspace(rapier3d::na::Unit::new_unchecked(Vector::Z))
                .friction(config.friction as f32)
                .collision_groups(ground_groups)
                .build(),
        );
        let obstacle_groups = InteractionGroups::new(OBSTACLE, ROBOT, InteractionTestMode::And);
        let mut obstacle_colliders = Vec::new();
        for o in &obstacles {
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

        let mut integration = IntegrationParameters { dt: config.dt as f32, ..Default::default() };
        integration.num_solver_iterations = config.solver_iterations;
        integration.num_internal_pgs_iterations = config.pgs_iterations;
        if config.coulomb_friction {
            integration.friction_model = FrictionModel::Coulomb;
        }

        let ref_body = robot.reference_body();
        let reference_up = robot.bodies()[ref_body].pose.rotation.inverse() * Vector3::z();

        // Forward kinematics once so that every link agrees with its joint at coordinate 0.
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

        Ok(Self {
            robot: Arc::new(robot),
            config,
            obstacles,
            bounds,
            template,
            integration,
            body_handles,
            joint_handles,
            obstacle_colliders,
            robot_colliders,
            blocks,
            reference_up,
            template_poses,
        })
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The settings.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// The bounds, if any.
    pub fn bounds(&self) -> Option<Bounds> {
        self.bounds
    }

    /// The parameters that hold the robot still in its assembled (flat) pose: every amplitude
    /// zero, offsets at the assembled angles of the nine-module robot.
    pub fn hold_params() -> CoherentParams {
        CoherentParams::new([0.0; 6], [0.0, 0.0, 0.0, 0.0, -90.0, 90.0], [0.0; 5], 180.0).expect("finite values")
    }

    /// The robot in its assembled pose just above the ground, placed so that Module 1 is at
    /// `(start.x, start.y)` with heading `start.theta_deg`, at rest, held by
    /// [`Simulator::hold_params`]. Not settled: see [`Simulator::settle`].
    pub fn initial_state(&self, start: Pose2) -> Result<SimState, SimError> {
        if !(start.x.is_finite() && start.y.is_finite() && start.theta_deg.is_finite()) {
            return Err(SimError::BadPose(start));
        }
        let here = self.pose_of(&self.template_poses);
        let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), (start.theta_deg - here.theta_deg).to_radians());
        let r = &self.template_poses[self.robot.reference_body()];
        let pivot = Vector3::new(r.translation.x, r.translation.y, 0.0);
        let target = Vector3::new(start.x * U, start.y * U, 0.0);
        let root = self.template_poses[0];
        let moved =
            Isometry3::from_parts((target + turn * (root.translation.vector - pivot)).into(), turn * root.rotation);
        let n = self.robot.joints().len();
        Ok(SimState {
            root_pose: pack(&to_pose(&moved)),
            joint_coords: vec![0.0; n],
            velocities: vec![0.0; n + 6],
            phases: vec![0.0; self.robot.actuator_count()],
            params: Self::hold_params(),
            time: 0.0,
        })
    }

    /// Places the robot as [`Simulator::initial_state`] does and lets it come to rest for
    /// `seconds` under [`Simulator::hold_params`]; returns the settled state (time reset to 0).
    pub fn settle(&self, start: Pose2, seconds: f64) -> Result<SimState, SimError> {
        self.settle_inner(start, seconds, None)
    }

    /// [`Simulator::settle`] that gives up with [`SimError::Cancelled`] soon after `cancel` is
    /// set.
    pub fn settle_cancellable(&self, start: Pose2, seconds: f64, cancel: &AtomicBool) -> Result<SimState, SimError> {
        self.settle_inner(start, seconds, Some(cancel))
    }

    fn settle_inner(&self, start: Pose2, seconds: f64, cancel: Option<&AtomicBool>) -> Result<SimState, SimError> {
        let s = self.initial_state(start)?;
        let mut end = self.rollout_inner(&s, &Self::hold_params(), seconds, cancel)?.end;
        end.time = 0.0;
        Ok(end)
    }

    /// Planar pose from body poses (m).
    fn pose_of(&self, poses: &[Isometry3<f64>]) -> Pose2 {
        let r = &poses[self.robot.reference_body()];
        let (mut cx, mut cy) = (0.0, 0.0);
        for (b, fwd) in self.robot.heading_bodies() {
            let d = poses[*b].rotation * fwd;
            let n = d.xy().norm().max(1e-12);
            cx += d.x / n;
            cy += d.y / n;
        }
        Pose2 { x: r.translation.x / U, y: r.translation.y / U, theta_deg: wrap_pi(cy.atan2(cx)).to_degrees() }
    }

    /// Restores `state` into a fresh copy of the template.
    fn restore(&self, state: &SimState) -> Result<Sets, SimError> {
        let n = self.robot.joints().len();
        if state.joint_coords.len() != n || state.velocities.len() != n + 6 {
            return Err(SimError::StateMismatch { expected: n, got: state.joint_coords.len() });
        }
        if state.phases.len() != self.robot.actuator_count() {
            return Err(SimError::StateMismatch { expected: self.robot.actuator_count(), got: state.phases.len() });
        }
        let mut sets = self.template.clone();
        sets.bodies[self.body_handles[0]].set_position(unpack(&state.root_pose), true);
        if let Some(&h0) = self.joint_handles.first() {
            let ids: Vec<usize> =
                self.joint_handles.iter().map(|h| sets.multibody_joints.get(*h).expect("joint").1).collect();
            let (mb, _) = sets.multibody_joints.get_mut(h0).expect("joint");
            let mut disp = vec![0.0f32; mb.ndofs()];
            for (j, id) in ids.iter().enumerate() {
                let link = mb.link(*id).expect("link");
                disp[link.assembly_id()] = state.joint_coords[j];
            }
            mb.apply_displacements(&disp);
            mb.forward_kinematics(&sets.bodies, true);
            mb.update_rigid_bodies(&mut sets.bodies, true);
            let mut v = mb.generalized_velocity_mut();
            for (k, x) in state.velocities.iter().enumerate() {
                v[k] = *x;
            }
        }
        Ok(sets)
    }

    /// Reads the compact state out of a world.
    fn capture(&self, sets: &Sets, osc: &Oscillators, params: CoherentParams, time: f64) -> SimState {
        let root = sets.bodies[self.body_handles[0]].position();
        let (mut coords, mut vels) = (Vec::new(), Vec::new());
        if let Some(&h0) = self.joint_handles.first() {
            let (mb, _) = sets.multibody_joints.get(h0).expect("joint");
            for h in &self.joint_handles {
                let (_, id) = sets.multibody_joints.get(*h).expect("joint");
                coords.push(mb.link(id).expect("link").joint().coords()[3]);
            }
            vels.extend(mb.generalized_velocity().iter().copied());
        }
        SimState {
            root_pose: pack(root),
            joint_coords: coords,
            velocities: vels,
            phases: osc.phases().to_vec(),
            params,
            time,
        }
    }

    fn body_poses(&self, sets: &Sets) -> Vec<Isometry3<f64>> {
        self.body_handles.iter().map(|h| from_pose(sets.bodies[*h].position())).collect()
    }

    /// Joint angles in the actuators' convention (`a = sign * q`, degrees), actuator order.
    fn joint_angles(&self, sets: &Sets) -> Vec<f64> {
        let mut out = vec![0.0; self.robot.actuator_count()];
        if let Some(&h0) = self.joint_handles.first() {
            let (mb, _) = sets.multibody_joints.get(h0).expect("joint");
            for (j, info) in self.robot.joints().iter().enumerate() {
                let (_, id) = sets.multibody_joints.get(self.joint_handles[j]).expect("joint");
                let c = mb.link(id).expect("link").joint().coords()[3] as f64;
                out[info.actuator] = info.sign * (info.assembled_angle + info.direction * c).to_degrees();
            }
        }
        out
    }

    fn frame(&self, poses: &[Isometry3<f64>], time: f64) -> Frame {
        let blocks = self
            .blocks
            .iter()
            .map(|(b, local)| {
                let p = poses[*b] * local;
                let q = p.rotation.coords;
                let t = p.translation.vector / U;
                [t.x, t.y, t.z, q.x, q.y, q.z, q.w]
            })
            .collect();
        Frame { time, blocks }
    }

    /// Rolls the robot out from `state` under `params` for `duration` seconds.
    ///
    /// Every physics step the oscillators advance and each motor is set from `a_i` and
    /// `da_i/dt`. The rollout stops early at the first step that makes the motion invalid
    /// (obstacle contact, out of bounds, tipped, blow-up) and reports it in
    /// [`Rollout::invalid`]; a blow-up is never a panic.
    pub fn rollout(&self, state: &SimState, params: &CoherentParams, duration: f64) -> Result<Rollout, SimError> {
        self.rollout_inner(state, params, duration, None)
    }

    /// [`Simulator::rollout`] that gives up with [`SimError::Cancelled`] soon after `cancel`
    /// is set (it is read every physics step). Until then the result is bit-identical to
    /// [`Simulator::rollout`]'s.
    pub fn rollout_cancellable(
        &self,
        state: &SimState,
        params: &CoherentParams,
        duration: f64,
        cancel: &AtomicBool,
    ) -> Result<Rollout, SimError> {
        self.rollout_inner(state, params, duration, Some(cancel))
    }

    fn rollout_inner(
        &self,
        state: &SimState,
        params: &CoherentParams,
        duration: f64,
        cancel: Option<&AtomicBool>,
    ) -> Result<Rollout, SimError> {
        if !(duration.is_finite() && duration > 0.0) {
            return Err(SimError::BadDuration(duration));
        }
        let mut sets = self.restore(state)?;
        let mut osc = Oscillators::new(self.robot.network().clone(), self.config.gain, self.robot.drive(params));
        osc.set_phases(&state.phases);
        let mut pipeline = PhysicsPipeline::new();
        let dt = self.config.dt;
        let steps = ((duration / dt).round() as usize).max(1);
        let every = ((1.0 / (self.config.sample_rate * dt)).round() as usize).max(1);
        let limit = JOINT_LIMIT_DEG.to_radians();
        let n_act = self.robot.actuator_count();
        let (mut a, mut da) = (vec![0.0; n_act], vec![0.0; n_act]);
        let joint_ids: Vec<usize> =
            self.joint_handles.iter().map(|h| sets.multibody_joints.get(*h).expect("joint").1).collect();
        let tip_cos = self.config.tip_angle_deg.to_radians().cos();
        let (k, d) = (self.config.motor.stiffness as f32, self.config.motor.damping as f32);

        let mut time = state.time;
        let mut poses = self.body_poses(&sets);
        let mut out = Rollout {
            end: state.clone(),
            times: vec![time],
            poses: vec![self.pose_of(&poses)],
            joints: vec![self.joint_angles(&sets)],
            max_height: self.height(&sets),
            frames: vec![self.frame(&poses, time)],
            invalid: None,
        };
        let frame_marks = [steps / 4, steps / 2, 3 * steps / 4];
        for step in 1..=steps {
            if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                return Err(SimError::Cancelled);
            }
            osc.outputs_into(-limit, limit, &mut a, &mut da);
            if let Some(&h0) = self.joint_handles.first() {
                let (mb, _) = sets.multibody_joints.get_mut(h0).expect("joint");
                for (j, info) in self.robot.joints().iter().enumerate() {
                    let i = info.actuator;
                    let target = info.direction * (info.sign * a[i] - info.assembled_angle);
                    let vel = info.direction * info.sign * da[i];
                    mb.link_mut(joint_ids[j]).expect("link").joint.data.set_motor(
                        JointAxis::AngX,
                        target as f32,
                        vel as f32,
                        k,
                        d,
                    );
                }
            }
            pipeline.step(
                Vector::new(0.0, 0.0, -9.81),
                &self.integration,
                &mut sets.islands,
                &mut sets.broad_phase,
                &mut sets.narrow_phase,
                &mut sets.bodies,
                &mut sets.colliders,
                &mut sets.impulse_joints,
                &mut sets.multibody_joints,
                &mut sets.soft_bodies,
                &mut sets.ccd,
                &(),
                &(),
            );
            osc.step(dt);
            time = state.time + step as f64 * dt;

            let invalid = self.check(&sets, tip_cos);
            out.max_height = out.max_height.max(self.height(&sets));
            let last = step == steps || invalid.is_some();
            if step % every == 0 || last || frame_marks.contains(&step) {
                poses = self.body_poses(&sets);
                if step % every == 0 || last {
                    out.times.push(time);
                    out.poses.push(self.pose_of(&poses));
                    out.joints.push(self.joint_angles(&sets));
                }
                if frame_marks.contains(&step) || last {
                    out.frames.push(self.frame(&poses, time));
                }
            }
            if let Some(inv) = invalid {
                out.invalid = Some(inv);
                break;
            }
        }
        out.end = self.capture(&sets, &osc, *params, time);
        Ok(out)
    }

    /// Highest point of the robot, u.
    fn height(&self, sets: &Sets) -> f64 {
        self.robot_colliders
            .iter()
            .map(|h| sets.colliders[*h].compute_aabb().maxs.z as f64)
            .fold(f64::NEG_INFINITY, f64::max)
            / U
    }

    /// What, if anything, makes the current step invalid.
    fn check(&self, sets: &Sets, tip_cos: f64) -> Option<Invalid> {
        for h in &self.body_handles {
            let b = &sets.bodies[*h];
            let (t, v, w) = (b.translation(), b.linvel(), b.angvel());
            let finite = t.is_finite() && v.is_finite() && w.is_finite();
            if !finite || v.length() as f64 > self.config.max_speed || w.length() > 200.0 {
                return Some(Invalid::BlowUp);
            }
        }
        // Touching: a contact point closer than 1 mm, or one the solver pushed on. (Rapier also
        // reports predictive contacts up to 2 cm apart; those are near misses, not touches.)
        const TOUCH_M: f32 = 1e-3;
        for h in &self.obstacle_colliders {
            let touching = sets.narrow_phase.contact_pairs_with(*h).any(|p| {
                p.solver_manifolds()
                    .iter()
                    .chain(p.manifolds())
                    .any(|m| m.points.iter().any(|c| c.dist <= TOUCH_M || c.data.impulse > 0.0))
            });
            if touching {
                return Some(Invalid::Collision);
            }
        }
        let r = from_pose(sets.bodies[self.body_handles[self.robot.reference_body()]].position());
        if (r.rotation * self.reference_up).z < tip_cos {
            return Some(Invalid::Tipped);
        }
        if let Some(b) = self.bounds {
            if !b.contains(r.translation.x / U, r.translation.y / U) {
                return Some(Invalid::OutOfBounds);
            }
        }
        None
    }

    /// Module 1's planar pose in a state.
    pub fn pose(&self, state: &SimState) -> Result<Pose2, SimError> {
        let sets = self.restore(state)?;
        Ok(self.pose_of(&self.body_poses(&sets)))
    }

    /// Where every block is in a state (the same snapshot a rollout from it records first).
    pub fn frame_of(&self, state: &SimState) -> Result<Frame, SimError> {
        let sets = self.restore(state)?;
        Ok(self.frame(&self.body_poses(&sets), state.time))
    }
}
