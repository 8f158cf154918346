//! The parameter-space phase of [`Robot::new`](crate::robot::Robot::new): the robot's coherent
//! parameters, read off its actuators and edges, and its stance groups.

use crate::params::{ParamName, ParamSpace};
use crate::robot::description::RobotDescription;
use crate::robot::error::RobotError;
use crate::robot::geometry::vec3;

/// The robot's parameter space: the amplitude and offset groups its actuators take and the
/// phase differences its edges carry, each kind numbered from 1 with none left out, and
/// `omega`. The stance is the description's `stance` groups, or where it names none, every
/// offset group that some actuator with a joint axis off the vertical takes (a joint turning
/// about a vertical axis turns the shape in the ground plane, not what it stands on): for
/// the nine-module robot `beta1..4`, Module 1's `beta5, beta6` being vertical.
pub(super) fn param_space(desc: &RobotDescription) -> Result<ParamSpace, RobotError> {
    let alphas: Vec<ParamName> = desc.actuators.iter().map(|a| a.alpha).collect();
    let betas: Vec<ParamName> = desc.actuators.iter().map(|a| a.beta).collect();
    let phis: Vec<ParamName> = desc.edges.iter().map(|e| e.phi).collect();
    let a = groups("amplitude", &alphas, ParamName::Alpha)?;
    let b = groups("offset", &betas, ParamName::Beta)?;
    let p = groups("phase difference", &phis, ParamName::Phi)?;
    let stance: Vec<usize> = if desc.stance.is_empty() {
        let mut v: Vec<usize> = desc
            .actuators
            .iter()
            .filter(|act| {
                let m = desc.modules.iter().find(|m| m.name == act.module);
                m.is_some_and(|m| {
                    let axis = vec3(m.joint_axis).normalize();
                    axis.z.abs() < 1.0 - 1e-6
                })
            })
            .filter_map(|act| match act.beta {
                ParamName::Beta(n) => Some(n as usize),
                _ => None,
            })
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    } else {
        let mut v = Vec::new();
        for g in &desc.stance {
            match g {
                ParamName::Beta(n) if (*n as usize) <= b => v.push(*n as usize),
                _ => {
                    return Err(RobotError::BadParameter {
                        context: "stance".into(),
                        what: format!("`{g}` is not one of the robot's offset groups (beta1..{b})"),
                    });
                }
            }
        }
        v
    };
    ParamSpace::new(a, b, p, &stance).map_err(|e| RobotError::BadParameter { context: "parameters".into(), what: e.0 })
}

/// How many groups of one kind the names make: `kind(1)..kind(n)`, each taken at least once.
fn groups(what: &str, names: &[ParamName], kind: fn(u8) -> ParamName) -> Result<usize, RobotError> {
    let n = names
        .iter()
        .filter_map(|p| match (*p, kind(1)) {
            (ParamName::Alpha(k), ParamName::Alpha(_))
            | (ParamName::Beta(k), ParamName::Beta(_))
            | (ParamName::Phi(k), ParamName::Phi(_)) => Some(k as usize),
            _ => None,
        })
        .max()
        .unwrap_or(0);
    if let Some(gap) = (1..=n as u8).map(kind).find(|g| !names.contains(g)) {
        let last = kind(n as u8);
        return Err(RobotError::BadParameter {
            context: "parameters".into(),
            what: format!("{last} is taken but no {what} group is {gap}: number the groups from 1 with none left out"),
        });
    }
    Ok(n)
}
