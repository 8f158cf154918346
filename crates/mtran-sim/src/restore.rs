//! Between compact states and worlds: the start state, restoring a [`SimState`] into a copy
//! of the template, capturing one back, and reading a state's pose and blocks.

use crate::error::SimError;
use crate::geometry::{from_pose, pack, to_pose, unpack};
use crate::simulator::Simulator;
use crate::state::{BodyPose, Frame, Pose2, SimState};
use crate::world::Sets;
use mtran_core::oscillator::Oscillators;
use mtran_core::params::CoherentParams;
use mtran_core::units::U;
use nalgebra::{Isometry3, UnitQuaternion, Vector3};

impl Simulator {
    /// The robot in its assembled pose just above the ground, placed so that Module 1 is at
    /// `(start.x, start.y)` with heading `start.theta_deg`, at rest, held by
    /// the robot's hold input ([`Robot::hold_params`](mtran_core::robot::Robot::hold_params)). Not settled: see [`Simulator::settle`].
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
            params: self.robot.hold_params(),
            time: 0.0,
            topology: self.topology.clone(),
        })
    }

    /// Module 1's planar pose in a state.
    pub fn pose(&self, state: &SimState) -> Result<Pose2, SimError> {
        let sim = self.for_state(state)?;
        let sets = sim.restore(state)?;
        Ok(sim.pose_of(&sim.body_poses(&sets)))
    }

    /// Module 1's planar pose from every body's pose (m, Z up; in the order of
    /// [`Simulator::body_poses_of`]), by the same rule as a rollout's samples: Module 1's
    /// position and the mean heading of the robot's heading bodies. For poses computed
    /// elsewhere (another engine running the exported model, say).
    pub fn pose_from_bodies(&self, poses: &[BodyPose]) -> Result<Pose2, SimError> {
        let n = self.robot.bodies().len();
        if poses.len() != n {
            return Err(SimError::BodyPoseCount { expected: n, got: poses.len() });
        }
        for (index, p) in poses.iter().enumerate() {
            let why = if p.iter().any(|v| !v.is_finite()) {
                "a number is not finite"
            } else if p[3..].iter().map(|v| v * v).sum::<f32>() < 1e-12 {
                "the quaternion is zero"
            } else {
                continue;
            };
            return Err(SimError::BadBodyPose { index, pose: *p, why });
        }
        let isos: Vec<Isometry3<f64>> = poses.iter().map(|p| from_pose(&unpack(p))).collect();
        Ok(self.pose_of(&isos))
    }

    /// Where every block is in a state (the same snapshot a rollout from it records first).
    pub fn frame_of(&self, state: &SimState) -> Result<Frame, SimError> {
        let sim = self.for_state(state)?;
        let sets = sim.restore(state)?;
        Ok(sim.frame(&sim.body_poses(&sets), state.time))
    }

    /// Restores `state` into a fresh copy of the template: the root body's pose, the joint
    /// coordinates (with forward kinematics) and the generalised velocities.
    pub(crate) fn restore(&self, state: &SimState) -> Result<Sets, SimError> {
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
    pub(crate) fn capture(&self, sets: &Sets, osc: &Oscillators, params: CoherentParams, time: f64) -> SimState {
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
            topology: self.topology.clone(),
        }
    }
}
