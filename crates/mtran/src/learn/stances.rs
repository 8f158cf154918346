//! Finding a robot's stances: offset assignments of its stance groups that settle without
//! tipping, told apart by which blocks touch the ground and how high the robot stands.

use super::{LearnError, LearnSettings};
use mtran_core::params::{CoherentParams, ParamName};
use mtran_core::robot::Robot;
use mtran_sim::{Pose2, RolloutOptions, SimState, Simulator};
use serde::{Deserialize, Serialize};

/// Seconds a candidate stance is held to settle into it.
pub const STANCE_SECONDS: f64 = 3.0;

/// A block whose centre is at most this high touches the ground, u (a block's centre is
/// 1/2 u above the ground when it lies on it).
const CONTACT_HEIGHT: f64 = 0.6;

/// Two stances whose reference heights differ by at least this much are told apart even with
/// the same blocks on the ground, u.
const HEIGHT_APART: f64 = 0.3;

/// One stance the robot was found to hold.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FoundStance {
    /// Its name in the learned set: `flat` for the all-zero offsets, else `stance1`, ...
    pub name: String,
    /// The stance groups' offsets, degrees, in the order of the robot's stance groups.
    pub offsets: Vec<f64>,
    /// Height of the reference module's link after settling, u.
    pub reference_height: f64,
    /// Highest point of the robot after settling, u.
    pub max_height: f64,
    /// The blocks on the ground after settling, as `module.A` / `module.B`.
    pub contacts: Vec<String>,
}

/// The parameters that hold `offsets` on the stance groups and keep the rest of the robot's
/// hold input (amplitudes and phases 0).
pub fn stance_params(robot: &Robot, offsets: &[f64]) -> CoherentParams {
    let mut p = robot.hold_params();
    for (g, v) in robot.space().stance_groups().zip(offsets) {
        p = p.with(g, *v).expect("a stance group of the robot's own space");
    }
    p
}

/// The state of the robot settled at the origin, then `STANCE_SECONDS` in the stance.
pub fn settle_into(sim: &Simulator, offsets: &[f64]) -> Result<Option<(SimState, mtran_sim::Rollout)>, LearnError> {
    let settled = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None)?;
    let r = sim.rollout(&settled, &stance_params(sim.robot(), offsets), STANCE_SECONDS, &RolloutOptions::default())?;
    if r.invalid.is_some() {
        return Ok(None);
    }
    Ok(Some((r.end.clone(), r)))
}

/// Every combination of the settings' stance values over the robot's stance groups.
fn candidates(groups: usize, values: &[f64]) -> Vec<Vec<f64>> {
    let mut out = vec![Vec::new()];
    for _ in 0..groups {
        out = out.into_iter().flat_map(|c| values.iter().map(move |v| [c.clone(), vec![*v]].concat())).collect();
    }
    out
}

/// The robot's stances: of every combination of `settings.stance_values` over its stance
/// groups, those that settle without tipping (and come to rest: the reference moves less than
/// 0.05 u in the last second), grouped by the blocks on the ground and the reference height;
/// the flat one (all offsets 0) first, then up to `settings.stances - 1` more, each time the
/// one whose contacts differ from every stance taken and whose height is furthest from
/// theirs (ties: the smaller offsets).
pub fn find_stances(sim: &Simulator, settings: &LearnSettings) -> Result<(Vec<FoundStance>, usize), LearnError> {
    let robot = sim.robot();
    let groups: Vec<ParamName> = robot.space().stance_groups().collect();
    let mut found: Vec<FoundStance> = Vec::new();
    let mut rollouts = 0;
    let names = block_names(robot);
    for offsets in candidates(groups.len(), &settings.stance_values) {
        rollouts += 2;
        let Some((end, r)) = settle_into(sim, &offsets)? else { continue };
        // At rest: the last second's poses within 0.05 u of the end.
        let t_end = r.times.last().copied().unwrap_or(0.0);
        let last = r.poses.last().copied().unwrap_or(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 });
        let moving = r
            .times
            .iter()
            .zip(&r.poses)
            .filter(|(t, _)| **t >= t_end - 1.0)
            .any(|(_, p)| (p.x - last.x).hypot(p.y - last.y) > 0.05);
        if moving {
            continue;
        }
        let frame = r.frames.last().expect("a rollout records its last frame");
        let contacts: Vec<String> =
            frame.blocks.iter().zip(&names).filter(|(b, _)| b[2] <= CONTACT_HEIGHT).map(|(_, n)| n.clone()).collect();
        let reference_height = reference_height(sim, &end)?;
        found.push(FoundStance { name: String::new(), offsets, reference_height, max_height: r.max_height, contacts });
    }
    let flat = found.iter().position(|s| s.offsets.iter().all(|v| *v == 0.0)).ok_or(LearnError::NoFlatStance)?;
    let mut chosen = vec![found.remove(flat)];
    while chosen.len() < settings.stances {
        let apart = |s: &FoundStance| {
            chosen
                .iter()
                .all(|c| c.contacts != s.contacts || (c.reference_height - s.reference_height).abs() >= HEIGHT_APART)
        };
        let distance = |s: &FoundStance| {
            chosen.iter().map(|c| (c.reference_height - s.reference_height).abs()).fold(f64::INFINITY, f64::min)
        };
        let size = |s: &FoundStance| s.offsets.iter().map(|v| v.abs()).sum::<f64>();
        let best = found
            .iter()
            .enumerate()
            .filter(|(_, s)| apart(s))
            .max_by(|(_, a), (_, b)| distance(a).total_cmp(&distance(b)).then(size(b).total_cmp(&size(a))));
        let Some((i, _)) = best else { break };
        chosen.push(found.remove(i));
    }
    for (k, s) in chosen.iter_mut().enumerate() {
        s.name = if k == 0 { "flat".into() } else { format!("stance{k}") };
    }
    Ok((chosen, rollouts))
}

/// The blocks' names in the order of a frame's blocks ([`Simulator::block_placements`]).
fn block_names(robot: &Robot) -> Vec<String> {
    let modules = &robot.description().modules;
    (0..modules.len()).flat_map(|m| ["A", "B"].map(|b| format!("{}.{b}", modules[m].name))).collect()
}

/// The reference module's link height in `state`, u.
fn reference_height(sim: &Simulator, state: &SimState) -> Result<f64, LearnError> {
    let poses = sim.body_poses_of(state)?;
    let r = &poses[sim.robot().reference_body()];
    Ok(f64::from(r[2]) / mtran_core::units::U)
}
