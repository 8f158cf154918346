//! Rollouts: stepping the oscillators and the physics together from a [`SimState`], settling,
//! sampling what a rollout records (Module 1's pose, the joint angles, the height, frames),
//! how a rollout may also record or stop ([`RolloutOptions`]) and what it returns ([`Rollout`],
//! with its [`Frame`]s).

use crate::docking::SimRef;
use crate::error::SimError;
use crate::geometry::{from_pose, pack};
use crate::path::JointPath;
use crate::simulator::Simulator;
use crate::state::{BodyPose, Invalid, Pose2, SimState};
use crate::world::Sets;
use mtran_core::oscillator::Oscillators;
use mtran_core::params::CoherentParams;
use mtran_core::robot::{BondChange, BondTolerance, JOINT_LIMIT_DEG};
use mtran_core::units::{U, wrap_pi};
use nalgebra::Isometry3;
use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};

/// A snapshot of the robot for drawing: every block's centre and orientation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Simulated time, s.
    pub time: f64,
    /// Per block: centre (u) and unit quaternion `(x, y, z, w)`.
    pub blocks: Vec<[f64; 7]>,
}

impl Frame {
    /// The point `p` of a block's own frame (u) where the block's entry of
    /// [`Frame::blocks`] places it (u).
    pub fn place(block: &[f64; 7], p: [f64; 3]) -> nalgebra::Vector3<f64> {
        let b = block;
        let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(b[6], b[3], b[4], b[5]));
        nalgebra::Vector3::new(b[0], b[1], b[2]) + q * nalgebra::Vector3::from(p)
    }
}

/// The result of [`Simulator::rollout`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rollout {
    /// The state at the end (or where the rollout stopped, if invalid).
    pub end: SimState,
    /// Sample times, s.
    pub times: Vec<f64>,
    /// Module 1's pose at each sample time.
    pub poses: Vec<Pose2>,
    /// Joint angles at each sample time, degrees, in actuator order and in the actuators'
    /// convention (the oscillator output `a` they follow; for the nine-module robot positive
    /// bends a leg toward the ground).
    pub joints: Vec<Vec<f64>>,
    /// Highest point of the robot above the ground over the rollout, u.
    pub max_height: f64,
    /// Highest point of the robot above the ground over the rollout's physics steps from the
    /// first at which it is no higher than it comes in the rollout's second half, u
    /// ([`gait_height`]): the posture the rollout started in is left out where that was
    /// higher than anything the motion itself reaches later (a robot starting mid-stride from
    /// another gait, legs raised), and a rise during the motion is always in it.
    #[serde(default)]
    pub gait_height: f64,
    /// A few snapshots of the robot for drawing (start, quarter points, end).
    pub frames: Vec<Frame>,
    /// What made the motion invalid, if anything (the rollout stops there).
    pub invalid: Option<Invalid>,
    /// Every body's pose at a steady rate, for animation: empty unless asked for
    /// ([`RolloutOptions::record_hz`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<BodyFrame>,
    /// The changes of bonds made during the rollout ([`RolloutOptions::docks`]), in order.
    /// After each, [`Rollout::bodies`] holds the bodies of the structure it made.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bond_changes: Vec<BondEvent>,
}

/// A change of bonds made during a rollout.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BondEvent {
    /// Simulated time of the physics step at whose end it was made, s.
    pub time: f64,
    /// The change ([`RolloutOptions::docks`]' entry).
    pub change: BondChange,
    /// The largest distance between the centres of two faces it bonded, u (within
    /// [`BondTolerance::CONNECTOR`]).
    pub distance: f64,
}

/// Every rigid body's pose at one instant, in the physics' frame (m, Z up), in the order of
/// [`Robot::bodies`](mtran_core::robot::Robot::bodies).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyFrame {
    /// Simulated time, s.
    pub time: f64,
    /// Per body: translation (m) and unit quaternion `(x, y, z, w)`.
    pub poses: Vec<BodyPose>,
}

/// The highest of `heights` (a robot's highest point after each physics step of a rollout,
/// at least one) from the first that is no higher than the
/// highest of the second half on: a start posture higher than anything the motion reaches
/// later is left out, and while the robot comes down from it; a rise anywhere after that is
/// kept.
pub fn gait_height(heights: &[f64]) -> f64 {
    let later = heights[heights.len() / 2..].iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let from = heights.iter().position(|&h| h <= later).unwrap_or(0);
    heights[from..].iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

impl Rollout {
    /// The final pose.
    pub fn final_pose(&self) -> Pose2 {
        *self.poses.last().expect("a rollout has at least its start sample")
    }

    /// Displacement from the first sample to the last: along the starting heading (u), across
    /// it (u, positive to the left) and the heading change (degrees, in `[-180, 180)`).
    pub fn displacement(&self) -> (f64, f64, f64) {
        let [forward, left, turn] = self.poses[0].motion_to(self.final_pose());
        (forward, left, turn)
    }

    /// Whether nothing made it invalid.
    pub fn is_valid(&self) -> bool {
        self.invalid.is_none()
    }
}

/// How [`Simulator::rollout`] runs beyond the plain rollout: what else it records and when it
/// gives up. [`RolloutOptions::default()`] is the plain rollout. Neither option changes the
/// motion: until a stop, the rollout is bit-identical to the plain one.
#[derive(Clone, Copy, Default)]
pub struct RolloutOptions<'a> {
    /// Also record every body's pose ([`Rollout::bodies`]) at this rate, Hz (rounded to a
    /// whole number of physics steps, at least one), from the start state through the last
    /// step. Not finite or not positive: [`SimError::BadRate`].
    pub record_hz: Option<f64>,
    /// Asked before every physics step; the rollout gives up with [`SimError::Cancelled`] at
    /// the first step at which it is true (a cancel flag, a deadline, or both).
    pub stop: Option<&'a dyn Fn() -> bool>,
    /// Changes of bonds armed for the rollout: each is made at the end of the first physics
    /// step at which every face it bonds is aligned within [`BondTolerance::CONNECTOR`] and
    /// no longer coming closer (at rest against its partner, or just past its closest)
    /// ([`Simulator::rebond`]), once, and the rollout goes on in the structure it makes
    /// ([`Rollout::bond_changes`]). A change that aligns but cannot be made (a loop left, the
    /// robot split) ends the rollout with [`SimError::Rebond`]. Empty (the default): the bonds
    /// stay as they are.
    pub docks: &'a [BondChange],
    /// Seconds from the rollout's start before which no armed change is made (the connectors
    /// switched on then, as a motion switches them on when it reaches its site, so that faces
    /// aligned on the way, or from the start, do not latch early). 0 (the default): from the
    /// first step.
    pub dock_after: f64,
    /// The block (`module * 2 + block`) whose tilt from its orientation at the start counts
    /// as the robot tipping ([`Invalid::Tipped`]), instead of the reference body's tilt from
    /// upright: for a motion that turns the reference module itself, the block that holds
    /// still. `None` (the default): the reference body.
    pub tip_block: Option<usize>,
}

impl<'a> RolloutOptions<'a> {
    /// The plain rollout that gives up when `stop()` is true ([`RolloutOptions::stop`]).
    pub fn until(stop: &'a dyn Fn() -> bool) -> Self {
        Self { stop: Some(stop), ..Self::default() }
    }

    /// These options, also recording every body's pose at `hz` ([`RolloutOptions::record_hz`]).
    pub fn recording(self, hz: f64) -> Self {
        Self { record_hz: Some(hz), ..self }
    }

    /// [`RolloutOptions::dock_after`] is a duration: finite, not negative.
    fn check_dock_after(&self) -> Result<(), SimError> {
        if self.dock_after.is_finite() && self.dock_after >= 0.0 {
            Ok(())
        } else {
            Err(SimError::BadDuration(self.dock_after))
        }
    }
}

impl std::fmt::Debug for RolloutOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RolloutOptions")
            .field("record_hz", &self.record_hz)
            .field("stop", &self.stop.map(|_| "Fn() -> bool"))
            .field("docks", &self.docks)
            .field("dock_after", &self.dock_after)
            .field("tip_block", &self.tip_block)
            .finish()
    }
}

/// Faces within the connector tolerance latch once they come closer by less than this in a
/// physics step, u (about 0.1 mm/s at the default step).
const LATCH_APPROACH_U: f64 = 1e-5;

/// What drives the joints in a rollout: the oscillators under parameters, or a joint path.
#[derive(Clone, Copy)]
enum Control<'a> {
    Oscillators(&'a CoherentParams),
    Path(&'a JointPath),
}

/// A rollout's world under way: the physics sets, the oscillators, the pipeline and the
/// joints' links in the multibody.
struct Running {
    sets: Sets,
    osc: Oscillators,
    pipeline: PhysicsPipeline,
    joint_ids: Vec<usize>,
}

impl Simulator {
    /// Places the robot as [`Simulator::initial_state`] does and lets it come to rest for
    /// `seconds` under the robot's hold input
    /// ([`Robot::hold_params`](mtran_core::robot::Robot::hold_params)); returns the settled
    /// state (time reset to 0). With `stop`, gives up with [`SimError::Cancelled`] at the
    /// first physics step at which `stop()` is true.
    pub fn settle(&self, start: Pose2, seconds: f64, stop: Option<&dyn Fn() -> bool>) -> Result<SimState, SimError> {
        let s = self.initial_state(start)?;
        let hold = self.robot.hold_params();
        let options = RolloutOptions { stop, ..Default::default() };
        let mut end = self.rollout_inner(&s, Control::Oscillators(&hold), seconds, None, &options)?.end;
        end.time = 0.0;
        Ok(end)
    }

    /// Rolls the robot out from `state` under `params` for `duration` seconds, recording and
    /// stopping as `options` say ([`RolloutOptions::default()`]: the plain rollout).
    ///
    /// Every physics step the oscillators advance and each motor is set from `a_i` and
    /// `da_i/dt`. The rollout stops early at the first step that makes the motion invalid
    /// (obstacle contact, out of bounds, tipped, blow-up) and reports it in
    /// [`Rollout::invalid`]; a blow-up is never a panic. With [`RolloutOptions::stop`] it gives
    /// up with [`SimError::Cancelled`] at the first step at which `stop()` is true; with
    /// [`RolloutOptions::record_hz`] it also fills [`Rollout::bodies`]. Neither changes the
    /// rest of the result: it is bit-identical to the plain rollout's.
    pub fn rollout(
        &self,
        state: &SimState,
        params: &CoherentParams,
        duration: f64,
        options: &RolloutOptions<'_>,
    ) -> Result<Rollout, SimError> {
        let every = self.record_every(options.record_hz)?;
        self.rollout_inner(state, Control::Oscillators(params), duration, every, options)
    }

    /// Moves the robot from `state` along `path` ([`JointPath`]: every actuator's angle over
    /// time, followed piecewise linearly, then held), for the path's duration and `hold`
    /// seconds more, recording, stopping and docking as `options` say. The oscillators do not
    /// run (the state's phases and parameters are kept). Besides a rollout's checks, the
    /// motion is invalid where two blocks of different modules go through each other
    /// ([`Invalid::SelfCollision`]).
    pub fn follow(
        &self,
        state: &SimState,
        path: &JointPath,
        hold: f64,
        options: &RolloutOptions<'_>,
    ) -> Result<Rollout, SimError> {
        path.validate(self.robot.actuator_count())?;
        if !(hold.is_finite() && hold >= 0.0) {
            return Err(SimError::BadDuration(hold));
        }
        let every = self.record_every(options.record_hz)?;
        self.rollout_inner(state, Control::Path(path), path.duration() + hold, every, options)
    }

    /// Physics steps between recorded body poses at `rate` Hz.
    fn record_every(&self, rate: Option<f64>) -> Result<Option<usize>, SimError> {
        match rate {
            None => Ok(None),
            Some(rate) if !(rate.is_finite() && rate > 0.0) => Err(SimError::BadRate(rate)),
            Some(rate) => Ok(Some(((1.0 / (rate * self.config.dt)).round() as usize).max(1))),
        }
    }

    /// Every body's pose (m, Z up) in `state`, in the order of [`Rollout::bodies`]' frames.
    /// For a state of another structure ([`SimState::topology`]), its bodies.
    pub fn body_poses_of(&self, state: &SimState) -> Result<Vec<BodyPose>, SimError> {
        let sim = self.for_state(state)?;
        Ok(sim.packed_poses(&sim.restore(state)?))
    }

    /// The rollout: restore, then per step drive the motors, step the physics and the
    /// oscillators, check validity, make an armed change of bonds whose faces align (and go
    /// on in the world of the structure it makes, as a rollout from the state after it
    /// would) and record the samples due (body poses every `bodies_every` steps if given).
    fn rollout_inner(
        &self,
        state: &SimState,
        control: Control<'_>,
        duration: f64,
        bodies_every: Option<usize>,
        options: &RolloutOptions<'_>,
    ) -> Result<Rollout, SimError> {
        let mut params = *match control {
            Control::Oscillators(p) => p,
            Control::Path(_) => &state.params,
        };
        if !(duration.is_finite() && duration > 0.0) {
            return Err(SimError::BadDuration(duration));
        }
        options.check_dock_after()?;
        let mut sim = self.for_state(state)?;
        let mut world = sim.begin(state, &params)?;
        let tip = sim.tip_block_up(&world.sets, options.tip_block)?;
        // Where a structure took over mid-rollout: the path's outputs in its actuators' order.
        let mut outputs: Option<Vec<(usize, f64)>> = None;
        // Each armed change and the largest distance between its faces at the last step.
        let mut armed: Vec<(&BondChange, f64)> = options.docks.iter().map(|c| (c, f64::INFINITY)).collect();
        let dt = self.config.dt;
        let steps = ((duration / dt).round() as usize).max(1);
        // Sample `k` (at `k / sample_rate` s) falls on the first step at or after its time, so
        // the rate holds on average whether or not it divides the steps per second.
        let samples_due = |step: usize| (step as f64 * dt * self.config.sample_rate + 1e-9).floor() as u64;
        let limit = JOINT_LIMIT_DEG.to_radians();
        let n_act = self.robot.actuator_count();
        let (mut a, mut da) = (vec![0.0; n_act], vec![0.0; n_act]);
        // A path's outputs in its own actuators' order, once a structure took over.
        let mut scratch = (vec![0.0; n_act], vec![0.0; n_act]);
        let tip_cos = self.tip_cos();
        let mut time = state.time;
        let mut out = sim.first_sample(state, &world.sets);
        // The robot's highest point after every physics step (the first sample's is that of
        // the colliders before the first step places them where the restored bodies are).
        let mut heights = Vec::with_capacity(steps);
        if bodies_every.is_some() {
            out.bodies.push(sim.body_frame(&world.sets, state.time));
        }
        let frame_marks = [steps / 4, steps / 2, 3 * steps / 4];
        for step in 1..=steps {
            if options.stop.is_some_and(|stop| stop()) {
                return Err(SimError::Cancelled);
            }
            match control {
                Control::Path(path) => {
                    path_outputs(path, (step - 1) as f64 * dt, outputs.as_deref(), &mut scratch, &mut a, &mut da)
                }
                Control::Oscillators(_) => world.osc.outputs_into(-limit, limit, &mut a, &mut da),
            }
            sim.drive_motors(&mut world.sets, &world.joint_ids, &a, &da);
            sim.step_physics(&mut world.pipeline, &mut world.sets);
            if let Control::Oscillators(_) = control {
                world.osc.step(dt);
            }
            time = state.time + step as f64 * dt;

            let mut invalid = sim.check(&world.sets, tip_cos, tip);
            if invalid.is_none() && matches!(control, Control::Path(_)) {
                invalid = sim
                    .blocks_through_each_other(&world.sets)
                    .map(|(first, second)| Invalid::SelfCollision { first, second });
            }
            let height = sim.height(&world.sets);
            heights.push(height);
            out.max_height = out.max_height.max(height);
            let last = step == steps || invalid.is_some();
            let sample = samples_due(step) > samples_due(step - 1) || last;
            sim.record(&mut out, &world.sets, time, sample, frame_marks.contains(&step) || last);
            if bodies_every.is_some_and(|k| step % k == 0 || last) {
                out.bodies.push(sim.body_frame(&world.sets, time));
            }
            if let Some(inv) = invalid {
                out.invalid = Some(inv);
                break;
            }
            if last {
                break;
            }
            if time - state.time < options.dock_after {
                continue;
            }
            if let Some((k, distance)) = sim.aligned_dock(&world.sets, &mut armed)? {
                // From the captured state, as `Simulator::rebond` would: the rest of the rollout
                // is then a rollout from the state after the change, bit for bit.
                let now = sim.capture(&world.sets, &world.osc, params, time);
                let switch = sim.rebond_in(&sim.restore(&now)?, &now, armed[k].0)?;
                let change = armed.remove(k).0;
                out.bond_changes.push(BondEvent { time, change: change.clone(), distance });
                if change.becomes.is_some() {
                    // The structure's network takes over: a path goes on through its
                    // actuators, oscillators hold it still by its own hold input.
                    params = switch.state.params;
                    outputs = Some(composed(outputs.as_deref(), switch.outputs));
                }
                sim = SimRef::Other(Box::new(switch.sim));
                world = sim.begin(&switch.state, &params)?;
            }
        }
        out.end = sim.capture(&world.sets, &world.osc, params, time);
        out.gait_height = if heights.is_empty() { out.max_height } else { gait_height(&heights) };
        Ok(out)
    }

    /// The block `tip_block` ([`RolloutOptions::tip_block`]) names with its up at the start in
    /// its own frame (a change of bonds that forms no library structure keeps the modules'
    /// order, so the index holds through it).
    fn tip_block_up(
        &self,
        sets: &Sets,
        tip_block: Option<usize>,
    ) -> Result<Option<(usize, nalgebra::Vector3<f64>)>, SimError> {
        match tip_block {
            Some(b) if b < 2 * self.robot.module_count() => {
                let frames = self.block_frames(sets);
                Ok(Some((b, frames[b / 2][b % 2].rotation.inverse() * nalgebra::Vector3::z())))
            }
            Some(b) => Err(SimError::BadPath(format!("no block {b} to check for tipping"))),
            None => Ok(None),
        }
    }

    /// A world holding `state`, with its oscillators under `params` and a fresh pipeline: how
    /// every rollout starts.
    fn begin(&self, state: &SimState, params: &CoherentParams) -> Result<Running, SimError> {
        let sets = self.restore(state)?;
        let mut osc = Oscillators::new(self.robot.network().clone(), self.config.gain, self.robot.drive(params));
        osc.set_phases(&state.phases);
        let joint_ids = self.joint_handles.iter().map(|h| sets.multibody_joints.get(*h).expect("joint").1).collect();
        Ok(Running { sets, osc, pipeline: PhysicsPipeline::new(), joint_ids })
    }

    /// The first armed change to latch now: every face it bonds aligned within the connector
    /// tolerance and no longer coming closer than at the last step (at rest against its
    /// partner, or just past its closest), with the largest face distance among its bonds.
    /// Each change's distance is kept for the next step.
    fn aligned_dock(&self, sets: &Sets, armed: &mut [(&BondChange, f64)]) -> Result<Option<(usize, f64)>, SimError> {
        if armed.is_empty() {
            return Ok(None);
        }
        let blocks = self.block_frames(sets);
        let mut latch = None;
        for (k, (change, last)) in armed.iter_mut().enumerate() {
            let mut worst: f64 = 0.0;
            let mut all = !change.make.is_empty();
            for bond in &change.make {
                let al = self.robot.alignment(&blocks, bond).map_err(SimError::Rebond)?;
                all &= al.within(BondTolerance::CONNECTOR);
                worst = worst.max(al.distance);
            }
            let settled = worst >= *last - LATCH_APPROACH_U;
            *last = worst;
            if all && settled && latch.is_none() {
                latch = Some((k, worst));
            }
        }
        Ok(latch)
    }

    /// Sets every joint's motor to follow its actuator's output `a` (rad) and rate `da`
    /// (rad/s), in the joint's own convention.
    fn drive_motors(&self, sets: &mut Sets, joint_ids: &[usize], a: &[f64], da: &[f64]) {
        let (k, d) = (self.config.motor.stiffness as f32, self.config.motor.damping as f32);
        if let Some(&h0) = self.joint_handles.first() {
            let (mb, _) = sets.multibody_joints.get_mut(h0).expect("joint");
            for (j, info) in self.robot.joints().iter().enumerate() {
                let (target, vel) = info.target(a[info.actuator], da[info.actuator]);
                mb.link_mut(joint_ids[j]).expect("link").joint.data.set_motor(
                    JointAxis::AngX,
                    target as f32,
                    vel as f32,
                    k,
                    d,
                );
            }
        }
    }

    /// One physics step under gravity.
    fn step_physics(&self, pipeline: &mut PhysicsPipeline, sets: &mut Sets) {
        pipeline.step(
            Vector::new(0.0, 0.0, crate::config::GRAVITY as f32),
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
    }

    /// A rollout holding only its start: the first sample and frame, ending where it starts.
    fn first_sample(&self, state: &SimState, sets: &Sets) -> Rollout {
        let poses = self.body_poses(sets);
        let height = self.height(sets);
        Rollout {
            end: state.clone(),
            times: vec![state.time],
            poses: vec![self.pose_of(&poses)],
            joints: vec![self.joint_angles(sets)],
            max_height: height,
            gait_height: height,
            frames: vec![self.frame(&poses, state.time)],
            invalid: None,
            bodies: Vec::new(),
            bond_changes: Vec::new(),
        }
    }

    /// Every body's pose now, packed (m).
    fn body_frame(&self, sets: &Sets, time: f64) -> BodyFrame {
        BodyFrame { time, poses: self.packed_poses(sets) }
    }

    /// Every body's pose, packed (m), in body order.
    fn packed_poses(&self, sets: &Sets) -> Vec<BodyPose> {
        self.body_handles.iter().map(|h| pack(sets.bodies[*h].position())).collect()
    }

    /// Records a sample (time, Module 1's pose, joint angles) if `sample`, a frame if `frame`.
    fn record(&self, out: &mut Rollout, sets: &Sets, time: f64, sample: bool, frame: bool) {
        if !(sample || frame) {
            return;
        }
        let poses = self.body_poses(sets);
        if sample {
            out.times.push(time);
            out.poses.push(self.pose_of(&poses));
            out.joints.push(self.joint_angles(sets));
        }
        if frame {
            out.frames.push(self.frame(&poses, time));
        }
    }

    /// Every body's pose (m).
    pub(crate) fn body_poses(&self, sets: &Sets) -> Vec<Isometry3<f64>> {
        self.body_handles.iter().map(|h| from_pose(sets.bodies[*h].position())).collect()
    }

    /// Planar pose from body poses (m): Module 1's position, and the mean heading of the
    /// robot's heading bodies.
    pub(crate) fn pose_of(&self, poses: &[Isometry3<f64>]) -> Pose2 {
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

    /// Joint angles in the actuators' convention (`a = sign * q`, degrees), actuator order.
    pub(crate) fn joint_angles(&self, sets: &Sets) -> Vec<f64> {
        let mut out = vec![0.0; self.robot.actuator_count()];
        if let Some(&h0) = self.joint_handles.first() {
            let (mb, _) = sets.multibody_joints.get(h0).expect("joint");
            for (j, info) in self.robot.joints().iter().enumerate() {
                let (_, id) = sets.multibody_joints.get(self.joint_handles[j]).expect("joint");
                let c = mb.link(id).expect("link").joint().coords()[3] as f64;
                out[info.actuator] = info.sign * info.physical_angle(c).to_degrees();
            }
        }
        out
    }

    /// Every block's centre (u) and orientation, from body poses (m).
    pub(crate) fn frame(&self, poses: &[Isometry3<f64>], time: f64) -> Frame {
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

    /// Highest point of the robot, u.
    fn height(&self, sets: &Sets) -> f64 {
        self.robot_colliders
            .iter()
            .map(|h| sets.colliders[*h].compute_aabb().maxs.z as f64)
            .fold(f64::NEG_INFINITY, f64::max)
            / U
    }
}

/// `path`'s outputs `a` and rates `da` at `t`: in the path's own actuators' order, or, once a
/// structure took over, in the order of the actuators `map` was made for (per actuator, the
/// path's actuator driving its joint and the factor: see `Switch::outputs`), through
/// `scratch`.
fn path_outputs(
    path: &JointPath,
    t: f64,
    map: Option<&[(usize, f64)]>,
    scratch: &mut (Vec<f64>, Vec<f64>),
    a: &mut [f64],
    da: &mut [f64],
) {
    let Some(map) = map else { return path.at_into(t, a, da) };
    path.at_into(t, &mut scratch.0, &mut scratch.1);
    for (k, &(j, f)) in map.iter().enumerate() {
        (a[k], da[k]) = (f * scratch.0[j], f * scratch.1[j]);
    }
}

/// The map `then` of a switch after an earlier one's, `first`: from the first order of all.
fn composed(first: Option<&[(usize, f64)]>, then: Vec<(usize, f64)>) -> Vec<(usize, f64)> {
    match first {
        None => then,
        Some(before) => then.iter().map(|&(j, f)| (before[j].0, before[j].1 * f)).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::gait_height;

    #[test]
    fn a_start_posture_higher_than_the_motion_ever_comes_again_is_left_out() {
        // Starting mid-stride at 2.6 u, coming down within the first steps, then a gait
        // whose highest point is 1.6 u, in both halves.
        let tall_start = [2.6, 2.2, 1.7, 1.3, 1.6, 1.3, 1.4, 1.3, 1.6, 1.2];
        assert_eq!(gait_height(&tall_start), 1.6);
        // Left out only until the robot first comes down to the second half's highest point.
        assert_eq!(gait_height(&[2.6, 2.2, 1.9, 1.5, 1.4, 1.3, 1.4, 1.5, 1.4, 1.2]), 1.5);
        // A rise during the motion is always kept: from the ground up to a stance...
        let rising = [1.0, 1.2, 1.5, 1.9, 2.4, 2.5, 2.5, 2.4, 2.5, 2.5];
        assert_eq!(gait_height(&rising), 2.5);
        // ...and a bump in the first half after a low start, though the second half is lower.
        let bump = [1.0, 1.1, 2.2, 1.2, 1.1, 1.0, 1.1, 1.0, 1.1, 1.0];
        assert_eq!(gait_height(&bump), 2.2);
        // A start as high as the second half reaches is the motion's own height.
        assert_eq!(gait_height(&[2.0, 1.5, 1.5, 2.0, 1.8, 2.0]), 2.0);
        assert_eq!(gait_height(&[1.25]), 1.25);
    }
}
