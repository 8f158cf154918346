//! One change of shape in physics: the robot's joints driven to its assembled angles, the
//! reconfiguration motions that make the target structure ([`plan_reconfiguration_to`],
//! confirmed motion by motion), the target's network taking over, and its joints driven to
//! the target's assembled angles.

use crate::reconfig::{
    Motion, MotionSettings, ReconfigError, SearchSettings, Sequence, confirm_prefix, plan_reconfiguration_to,
};
use mtran_core::robot::BondChange;
use mtran_sim::{JointPath, Rollout, RolloutOptions, SimError, SimState, Simulator};
use std::time::Instant;
use thiserror::Error;

/// The joint speed of the moves to the assembled angles, degrees per second (the
/// reconfiguration motions' own, [`crate::reconfig::MotionSettings::joint_speed_deg_s`]).
pub const ASSEMBLE_SPEED_DEG_S: f64 = 45.0;

/// Seconds the joints are held at the assembled angles after each such move.
pub const ASSEMBLE_HOLD_S: f64 = 1.0;

/// A change of shape, confirmed in physics.
#[derive(Clone, Debug)]
pub struct Change {
    /// The structure it starts as.
    pub from: String,
    /// The structure it ends as.
    pub to: String,
    /// The joints driven to `from`'s assembled angles and held, in `from`'s simulator.
    pub prepare: Rollout,
    /// The sequence of motions the search found.
    pub sequence: Sequence,
    /// The motions, each confirmed in physics from where the one before left the robot.
    pub motions: Vec<Motion>,
    /// After `to`'s network took over: its joints driven to `to`'s assembled angles and held,
    /// in `to`'s own simulator (the state carries no topology: it is `to`'s).
    pub assemble: Rollout,
    /// Per module of `to`, in its order, the name of the module that plays it.
    pub modules: Vec<String>,
    /// Seconds the search of the sequence took (in a plan, the search made once for the
    /// change's sweep, [`super::Sweep`], whose sequence every place reuses).
    pub search_seconds: f64,
}

impl Change {
    /// Simulated seconds of the whole change: both moves to the assembled angles and every
    /// motion.
    pub fn seconds(&self) -> f64 {
        let d = |r: &Rollout| r.times.last().copied().unwrap_or(0.0) - r.times.first().copied().unwrap_or(0.0);
        d(&self.prepare) + self.motions.iter().map(|m| d(&m.rollout)).sum::<f64>() + d(&self.assemble)
    }

    /// The bonds made and released.
    pub fn bond_changes(&self) -> usize {
        self.motions.iter().map(|m| m.change.make.len() + m.change.release.len()).sum()
    }

    /// The state after the change, in `to`'s simulator.
    pub fn end(&self) -> &SimState {
        &self.assemble.end
    }
}

/// Why a change of shape could not be made.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ChangeError {
    /// No reconfiguration sequence, or a motion not confirmed.
    #[error("no change from {from} to {to}: {source}")]
    Reconfig {
        /// The structure it starts as.
        from: String,
        /// The structure to become.
        to: String,
        /// Why.
        source: Box<ReconfigError>,
    },
    /// A move to the assembled angles touched something or tipped the robot.
    #[error("{structure}: driving the joints to its assembled angles is not valid there ({why})")]
    Assemble {
        /// The structure moving.
        structure: String,
        /// What happened.
        why: String,
    },
    /// The physics could not run (or was stopped).
    #[error(transparent)]
    Physics(#[from] SimError),
}

/// The joint path from `state` to the assembled angles of its structure at
/// [`ASSEMBLE_SPEED_DEG_S`] (at least 0.1 s); angles a hair past the joint range (a joint
/// held at its limit) start at the limit.
pub fn assembled_path(sim: &Simulator, state: &SimState) -> Result<JointPath, SimError> {
    let robot = sim.robot_of(state)?;
    let limit = mtran_core::robot::JOINT_LIMIT_DEG;
    let now: Vec<f64> = sim.joint_angles_of(state)?.into_iter().map(|a| a.clamp(-limit, limit)).collect();
    let mut target = now.clone();
    for j in robot.joints() {
        let sign = robot.description().actuators[j.actuator].sign;
        target[j.actuator] = sign * robot.description().modules[j.module].angles[j.block.index()];
    }
    let turn = now.iter().zip(&target).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    Ok(JointPath { times: vec![0.0, (turn / ASSEMBLE_SPEED_DEG_S).max(0.1)], angles: vec![now, target] })
}

/// Drives the joints of `state`'s structure to its assembled angles and holds them for
/// [`ASSEMBLE_HOLD_S`]; an error where that touches an obstacle, leaves the bounds or tips.
fn assemble(
    sim: &Simulator,
    state: &SimState,
    record_hz: Option<f64>,
    stop: Option<&dyn Fn() -> bool>,
) -> Result<Rollout, ChangeError> {
    let path = assembled_path(sim, state)?;
    let options = RolloutOptions { stop, record_hz, ..Default::default() };
    let r = sim.follow(state, &path, ASSEMBLE_HOLD_S, &options)?;
    match &r.invalid {
        None => Ok(r),
        Some(why) => {
            Err(ChangeError::Assemble { structure: sim.robot_of(state)?.name().to_string(), why: why.to_string() })
        }
    }
}

/// What was confirmed of a change that was not finished ([`change_shape_keeping`]): why not,
/// the move to the assembled angles, the sequence if one was found, and the motions confirmed
/// before the one that failed or was stopped.
#[derive(Debug)]
pub struct Unfinished {
    /// Why the change was not finished.
    pub why: ChangeError,
    /// The joints driven to the assembled angles, if that was done.
    pub prepare: Option<Rollout>,
    /// The sequence, if one was found.
    pub sequence: Option<Sequence>,
    /// The motions confirmed, in order.
    pub motions: Vec<Motion>,
}

/// Changes the robot of `from` (in `state`) into the structure of `to`: its joints to its
/// assembled angles, a shortest sequence of reconfiguration motions to the structure
/// (`known`, or searched with `settings`), each motion planned again from where the robot is
/// and confirmed in physics, the structure's network taking over at rest, its joints to its
/// assembled angles. Every rollout records body poses at `record_hz` if given; `stop` stops
/// within one physics step ([`SimError::Cancelled`]).
pub fn change_shape(
    from: &Simulator,
    state: &SimState,
    to: &Simulator,
    known: Option<&Sequence>,
    settings: &SearchSettings,
    record_hz: Option<f64>,
    stop: Option<&dyn Fn() -> bool>,
) -> Result<Change, ChangeError> {
    change_shape_keeping(from, state, to, known, settings, record_hz, stop).map_err(|u| u.why)
}

/// [`change_shape`] that keeps what it confirmed when the change fails or is stopped
/// ([`Unfinished`]).
pub fn change_shape_keeping(
    from: &Simulator,
    state: &SimState,
    to: &Simulator,
    known: Option<&Sequence>,
    settings: &SearchSettings,
    record_hz: Option<f64>,
    stop: Option<&dyn Fn() -> bool>,
) -> Result<Change, Box<Unfinished>> {
    let names = (from.robot().name().to_string(), to.robot().name().to_string());
    let reconfig =
        |source| ChangeError::Reconfig { from: names.0.clone(), to: names.1.clone(), source: Box::new(source) };
    let unfinished = |why, prepare: Option<&Rollout>, sequence: Option<&Sequence>, motions: Vec<Motion>| {
        Box::new(Unfinished { why, prepare: prepare.cloned(), sequence: sequence.cloned(), motions })
    };
    let prepare = assemble(from, state, record_hz, stop).map_err(|e| unfinished(e, None, None, vec![]))?;
    let t0 = Instant::now();
    let sequence = match known {
        Some(s) => s.clone(),
        None => plan_reconfiguration_to(from, &prepare.end, to.robot(), settings, stop)
            .map_err(|e| unfinished(reconfig(e), Some(&prepare), None, vec![]))?,
    };
    let search_seconds = t0.elapsed().as_secs_f64();
    let motion = MotionSettings { record_hz, ..settings.motion.clone() };
    let (motions, failed) = confirm_prefix(from, &prepare.end, &sequence, &motion, stop);
    if let Some(e) = failed {
        return Err(unfinished(reconfig(e), Some(&prepare), Some(&sequence), motions));
    }
    let last = motions.last().map_or(&prepare.end, |m| &m.rollout.end);
    let take_over = BondChange { make: vec![], release: vec![], becomes: Some(to.robot().description().clone()) };
    let mut taken = match from.rebond(last, &take_over) {
        Ok(t) => t,
        Err(e) => return Err(unfinished(e.into(), Some(&prepare), Some(&sequence), motions)),
    };
    let desc = taken.topology.take().expect("a structure that took over is carried in the state");
    let modules: Vec<String> = desc.modules.iter().map(|m| m.name.clone()).collect();
    let assemble = match assemble(to, &taken, record_hz, stop) {
        Ok(a) => a,
        Err(e) => return Err(unfinished(e, Some(&prepare), Some(&sequence), motions)),
    };
    Ok(Change { from: names.0, to: names.1, prepare, sequence, motions, assemble, modules, search_seconds })
}
