//! The actuators phase of [`Robot::new`](crate::robot::Robot::new): one actuator per joint,
//! names unique, shared parameters of the right kind.

use super::ModuleNames;
use crate::params::ParamName;
use crate::robot::description::{Block, RobotDescription};
use crate::robot::error::RobotError;
use std::collections::HashMap;

/// The actuators by name and by joint.
pub(super) struct Actuators {
    /// Actuator index by name.
    pub(super) by_name: HashMap<String, usize>,
    /// Actuator index by joint (module index, block).
    pub(super) of_joint: HashMap<(usize, Block), usize>,
}

/// Actuators: one per joint, parameters of the right kind.
pub(super) fn actuators(desc: &RobotDescription, names: &ModuleNames) -> Result<Actuators, RobotError> {
    let mut act_ix = HashMap::new();
    let mut joint_act: HashMap<(usize, Block), usize> = HashMap::new();
    for (i, a) in desc.actuators.iter().enumerate() {
        if act_ix.insert(a.name.clone(), i).is_some() {
            return Err(RobotError::DuplicateName { kind: "actuators", name: a.name.clone() });
        }
        let m = names.find(format!("actuator `{}`", a.name), &a.module)?;
        if let Some(&first) = joint_act.get(&(m, a.block)) {
            return Err(RobotError::JointWithTwoActuators {
                module: a.module.clone(),
                block: a.block,
                first: desc.actuators[first].name.clone(),
                second: a.name.clone(),
            });
        }
        joint_act.insert((m, a.block), i);
        let context = format!("actuator `{}`", a.name);
        if !matches!(a.alpha, ParamName::Alpha(_)) {
            return Err(RobotError::BadParameter {
                context,
                what: format!("alpha names `{}`, not a shared amplitude alphaN", a.alpha),
            });
        }
        if !matches!(a.beta, ParamName::Beta(_)) {
            return Err(RobotError::BadParameter {
                context,
                what: format!("beta names `{}`, not a shared offset betaN", a.beta),
            });
        }
        if a.sign != 1.0 && a.sign != -1.0 {
            return Err(RobotError::BadParameter { context, what: format!("sign is {}, not 1 or -1", a.sign) });
        }
    }
    for (m, md) in desc.modules.iter().enumerate() {
        for b in [Block::A, Block::B] {
            if !joint_act.contains_key(&(m, b)) {
                return Err(RobotError::JointWithoutActuator { module: md.name.clone(), block: b });
            }
        }
    }
    Ok(Actuators { by_name: act_ix, of_joint: joint_act })
}
