//! Bonds made and released during a simulation: the simulator of a state's structure, how
//! well two faces meet in a state, and a state carried across a change of bonds
//! ([`Simulator::rebond`]).
//!
//! A change of bonds changes the rigid bodies and the tree of joints, so the robot after it is
//! another multibody: its description is derived from where the modules are
//! ([`Robot::rebonded`]), carried in the state ([`SimState::topology`]), and every rollout from
//! such a state runs in a world built for it. The switch is atomic: the bonds made and
//! released change at one physics step, every block stays where it is (the new bonds are made
//! where the faces are, within the connector tolerance), and every body keeps its velocity
//! but for the relative velocity of the faces being bonded, which the latch stops.

use crate::error::SimError;
use crate::geometry::{pack, scale_to_m};
use crate::simulator::Simulator;
use crate::state::SimState;
use crate::world::Sets;
use mtran_core::robot::{Alignment, Block, Bond, BondChange, Part, Robot};
use mtran_core::units::U;
use nalgebra::{Isometry3, Translation3, Vector3};
use std::ops::Deref;
use std::sync::Arc;

/// A simulator of the structure a state is in: the one asked, or one built for the state's
/// topology.
pub(crate) enum SimRef<'a> {
    /// The simulator asked (the state has its structure).
    Home(&'a Simulator),
    /// A simulator built for the state's topology.
    Other(Box<Simulator>),
}

impl Deref for SimRef<'_> {
    type Target = Simulator;
    fn deref(&self) -> &Simulator {
        match self {
            SimRef::Home(s) => s,
            SimRef::Other(s) => s,
        }
    }
}

/// A body's velocity: of the point at its frame's origin (m/s) and angular (rad/s), world.
type BodyVelocity = (Vector3<f64>, Vector3<f64>);

impl Simulator {
    /// The simulator of `state`'s structure: `self` when the state has the robot's own bonds,
    /// else one built for [`SimState::topology`] with the same settings, obstacles and bounds.
    pub(crate) fn for_state(&self, state: &SimState) -> Result<SimRef<'_>, SimError> {
        let Some(d) = &state.topology else { return Ok(SimRef::Home(self)) };
        if **d == *self.robot.description() {
            return Ok(SimRef::Home(self));
        }
        // The same modules, in any order (a structure that took over lists them in its own).
        let names = |ms: &[mtran_core::robot::ModuleDesc]| {
            let mut n: Vec<String> = ms.iter().map(|m| m.name.clone()).collect();
            n.sort_unstable();
            n
        };
        if names(&d.modules) != names(&self.robot.description().modules) {
            return Err(SimError::OtherModules { robot: self.robot.name().to_string() });
        }
        let robot = Robot::new((**d).clone()).map_err(SimError::Rebond)?;
        let mut sim = Simulator::new(robot, self.config, self.obstacles.clone(), self.bounds)?;
        sim.topology = Some(d.clone());
        Ok(SimRef::Other(Box::new(sim)))
    }

    /// How well the two faces of `bond` meet in `state` ([`Alignment`]).
    pub fn alignment(&self, state: &SimState, bond: &Bond) -> Result<Alignment, SimError> {
        let sim = self.for_state(state)?;
        let sets = sim.restore(state)?;
        sim.robot.alignment(&sim.block_frames(&sets), bond).map_err(SimError::Rebond)
    }

    /// `state` after `change`: the same instant, every block where it is, in the structure
    /// the change makes ([`Robot::rebonded`]; its description in [`SimState::topology`]).
    /// Refused with [`SimError::Rebond`] when the change cannot be made there (a face not
    /// aligned within the connector tolerance, a bond the robot does not have, a result with a
    /// loop or in two pieces).
    pub fn rebond(&self, state: &SimState, change: &BondChange) -> Result<SimState, SimError> {
        let sim = self.for_state(state)?;
        let sets = sim.restore(state)?;
        Ok(sim.rebond_in(&sets, state, change)?.state)
    }

    /// Every block's frame (u), per module, A then B.
    pub(crate) fn block_frames(&self, sets: &Sets) -> Vec<[Isometry3<f64>; 2]> {
        let poses = self.body_poses(sets);
        let block = |i: usize| {
            let (b, local) = &self.blocks[i];
            to_u(&(poses[*b] * local))
        };
        (0..self.robot.module_count()).map(|m| [block(2 * m), block(2 * m + 1)]).collect()
    }

    /// The change made in the world `sets` holding `state`: the simulator of the structure it
    /// makes, the state in it, and how the new actuators' outputs follow from the old ones.
    pub(crate) fn rebond_in(&self, sets: &Sets, state: &SimState, change: &BondChange) -> Result<Switch, SimError> {
        let poses = self.body_poses(sets);
        let robot = &self.robot;
        let mut links = vec![Isometry3::identity(); robot.module_count()];
        for (i, b) in robot.bodies().iter().enumerate() {
            if let Some(m) = b.link_of {
                links[m] = to_u(&poses[i]);
            }
        }
        // Physical angles (rad) and rates (rad/s) by module and block.
        let rates = self.joint_rates(state);
        let (mut q, mut dq) = (vec![[0.0; 2]; robot.module_count()], vec![[0.0; 2]; robot.module_count()]);
        for (j, info) in robot.joints().iter().enumerate() {
            q[info.module][info.block.index()] = info.physical_angle(state.joint_coords[j] as f64);
            dq[info.module][info.block.index()] = info.direction * rates[j];
        }
        let angles_deg: Vec<[f64; 2]> = q.iter().map(|a| a.map(f64::to_degrees)).collect();
        let (next, parts) = robot.rebonded_as(&links, &angles_deg, change).map_err(SimError::Rebond)?;
        let took_over = parts.is_some();
        // Where a structure took over, its modules are this robot's turned as they play it: the
        // old module, link frame, angles and rates of each new module.
        let parts: Vec<Part> = parts.unwrap_or_else(|| {
            (0..robot.module_count()).map(|module| Part { module, swap: false, flip: false }).collect()
        });
        let links: Vec<Isometry3<f64>> = parts.iter().map(|p| p.link(&links[p.module])).collect();
        let q: Vec<[f64; 2]> = parts.iter().map(|p| p.angles(q[p.module])).collect();
        let dq: Vec<[f64; 2]> = parts.iter().map(|p| p.angles(dq[p.module])).collect();
        let desc = Arc::new(next.description().clone());
        let mut sim = Simulator::new(next, self.config, self.obstacles.clone(), self.bounds)?;
        sim.topology = Some(desc.clone());

        // The new structure's assembled frame (u) to the world (u), by the reference link.
        let new = &sim.robot;
        let reference = new.bodies()[new.reference_body()].link_of.expect("the reference body is a link");
        let to_world = links[reference] * new.bodies()[new.reference_body()].pose.inverse();
        let root = match (new.bodies()[0].blocks.first(), new.bodies()[0].link_of) {
            // A structure that took over is assembled as the structure is, not where the
            // modules are: its root goes where the block (or link) it holds is.
            (Some(&(m, b)), _) if took_over => {
                let at = parts[m].block_frame(&self.block_frames(sets)[parts[m].module], b);
                at * new.block_pose(m, b).inverse() * new.bodies()[0].pose
            }
            (None, Some(m)) if took_over => links[m],
            _ => to_world * new.bodies()[0].pose,
        };
        let root = scale_to_m(&root);
        // The root's velocity: that of the old body holding its first block (or its link).
        let old_body = match (new.bodies()[0].blocks.first(), new.bodies()[0].link_of) {
            (Some(&(m, b)), _) => self.blocks[parts[m].module * 2 + parts[m].block(b).index()].0,
            (None, Some(m)) => {
                robot.bodies().iter().position(|b| b.link_of == Some(parts[m].module)).expect("a link body")
            }
            (None, None) => unreachable!("a body holds blocks or is a link"),
        };
        let (v_old, w) = self.body_velocities(sets, state, &rates)[old_body];
        let o_old = poses[old_body].translation.vector;
        let com = root * sim.body_mass(0).com;
        let v_com = v_old + w.cross(&(com.coords - o_old));

        let mut coords = Vec::with_capacity(new.joints().len());
        let mut joint_rates = Vec::with_capacity(new.joints().len());
        for info in new.joints() {
            let (m, b) = (info.module, info.block.index());
            coords.push((info.direction * (q[m][b] - info.assembled_angle)) as f32);
            joint_rates.push(info.direction * dq[m][b]);
        }
        let mut velocities = vec![0.0f32; 6 + joint_rates.len()];
        for k in 0..3 {
            velocities[k] = v_com[k] as f32;
            velocities[3 + k] = w[k] as f32;
        }
        for (j, slot) in sim.joint_slots().into_iter().enumerate() {
            velocities[slot] = joint_rates[j] as f32;
        }
        let (phases, outputs) = carried_network(robot, new, &parts, &state.phases);
        // A structure that took over holds still by its own hold input.
        let params = if change.becomes.is_some() { new.hold_params() } else { state.params };
        let next_state = SimState {
            root_pose: pack(&crate::geometry::to_pose(&root)),
            joint_coords: coords,
            velocities,
            phases,
            params,
            time: state.time,
            topology: Some(desc),
        };
        Ok(Switch { sim, state: next_state, outputs })
    }

    /// Each joint's place in the multibody's generalised velocities, in joint order.
    pub(crate) fn joint_slots(&self) -> Vec<usize> {
        let Some(&h0) = self.joint_handles.first() else { return Vec::new() };
        let mb = &self.template.multibody_joints.get(h0).expect("joint").0;
        self.joint_handles
            .iter()
            .map(|h| {
                let id = self.template.multibody_joints.get(*h).expect("joint").1;
                mb.link(id).expect("link").assembly_id()
            })
            .collect()
    }

    /// Each joint's coordinate rate (rad/s) in `state`, in joint order.
    fn joint_rates(&self, state: &SimState) -> Vec<f64> {
        self.joint_slots().into_iter().map(|s| state.velocities[s] as f64).collect()
    }

    /// Every body's velocity in the world `sets` holding `state`: the root's from its free
    /// joint (its centre of mass's), the others down the tree of joints.
    fn body_velocities(&self, sets: &Sets, state: &SimState, rates: &[f64]) -> Vec<BodyVelocity> {
        let poses = self.body_poses(sets);
        let v = &state.velocities;
        let (v_com, w0) =
            (Vector3::new(v[0] as f64, v[1] as f64, v[2] as f64), Vector3::new(v[3] as f64, v[4] as f64, v[5] as f64));
        let com0 = poses[0] * self.body_mass(0).com;
        let mut out = vec![(Vector3::zeros(), Vector3::zeros()); poses.len()];
        out[0] = (v_com + w0.cross(&(poses[0].translation.vector - com0.coords)), w0);
        for (j, info) in self.robot.joints().iter().enumerate() {
            let (p, c) = (info.parent, info.child);
            let frame = poses[c] * self.joint_frames[j];
            let (anchor, axis) = (frame.translation.vector, frame.rotation * Vector3::x());
            let (vp, wp) = out[p];
            let wc = wp + axis * rates[j];
            let v_anchor = vp + wp.cross(&(anchor - poses[p].translation.vector));
            out[c] = (v_anchor + wc.cross(&(poses[c].translation.vector - anchor)), wc);
        }
        out
    }
}

/// How the oscillators carry over a change from `robot` to `new`, whose modules `parts` play:
/// each new oscillator keeps the phase of the old one driving its joint (`phases`: the old
/// ones), and per new actuator, the old actuator driving the same joint and the factor from
/// its output to the new one's (`q = sign * a` in each robot's convention; a part's angle is
/// its module's negated where it is flipped).
fn carried_network(robot: &Robot, new: &Robot, parts: &[Part], phases: &[f64]) -> (Vec<f64>, Vec<(usize, f64)>) {
    let old_joint = |m: usize, b: Block| {
        robot.joints().iter().find(|j| j.module == m && j.block == b).expect("a joint of every block")
    };
    let mut carried = phases.to_vec();
    let mut outputs = vec![(0, 1.0); new.actuator_count()];
    for j in new.joints() {
        let p = parts[j.module];
        let old = old_joint(p.module, p.block(j.block));
        carried[j.actuator] = phases[old.actuator];
        let flip = if p.flip { -1.0 } else { 1.0 };
        outputs[j.actuator] = (old.actuator, flip * old.sign / j.sign);
    }
    (carried, outputs)
}

/// A change of bonds made ([`Simulator::rebond_in`]).
pub(crate) struct Switch {
    /// The simulator of the structure the change makes.
    pub(crate) sim: Simulator,
    /// The state in it.
    pub(crate) state: SimState,
    /// Per actuator of the new structure, the old actuator driving the same joint and the
    /// factor from the old output to the new (`+-1`; the old actuator and `1` where the
    /// structure kept its network).
    pub(crate) outputs: Vec<(usize, f64)>,
}

/// A pose in m to one in u.
fn to_u(iso: &Isometry3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(iso.translation.vector / U),
        nalgebra::UnitQuaternion::new_normalize(iso.rotation.into_inner()),
    )
}
