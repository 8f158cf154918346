//! The last phase of [`Robot::new`](crate::robot::Robot::new): the input that holds the
//! robot still in its assembled pose ([`Robot::hold_params`](crate::robot::Robot::hold_params)).

use super::ModuleNames;
use crate::params::{CoherentParams, ParamName, ParamSpace};
use crate::robot::description::RobotDescription;
use crate::robot::error::RobotError;

/// The input that holds the robot still in its assembled pose: every amplitude and phase
/// difference 0, `omega` 180 deg/s, and each shared offset at `sign * q` of the actuators that
/// take it (`q` the assembled physical angle); an offset no actuator takes stays 0. Actuators
/// that share an offset must agree on it. A derived description ([`RobotDescription::derived`])
/// holds with the offsets it carries.
pub(super) fn hold_params(
    desc: &RobotDescription,
    names: &ModuleNames,
    space: &ParamSpace,
) -> Result<CoherentParams, RobotError> {
    if let Some(d) = &desc.derived {
        return space
            .params(&vec![0.0; space.alpha_count()], &d.hold_beta, &vec![0.0; space.phi_count()], 180.0)
            .map_err(|e| RobotError::BadReference(format!("the derived hold input: {e}")));
    }
    let mut beta = vec![0.0; space.beta_count()];
    // The first actuator to set each offset, and its assembled angle.
    let mut set_by: Vec<Option<(usize, f64)>> = vec![None; space.beta_count()];
    for (i, a) in desc.actuators.iter().enumerate() {
        let ParamName::Beta(n) = a.beta else { continue };
        let Some(k) = (n as usize).checked_sub(1).filter(|&k| k < beta.len()) else { continue };
        let m = names.find(format!("actuator `{}`", a.name), &a.module)?;
        let angle = desc.modules[m].angles[a.block.index()];
        let offset = a.sign * angle;
        // No negative zero: an angle of 0 holds at +0.
        let offset = if offset == 0.0 { 0.0 } else { offset };
        match set_by[k] {
            None => {
                beta[k] = offset;
                set_by[k] = Some((i, angle));
            }
            Some((first, first_angle)) if beta[k] != offset => {
                return Err(RobotError::AssembledAnglesDisagree {
                    param: a.beta,
                    first: desc.actuators[first].name.clone(),
                    first_angle_deg: first_angle,
                    second: a.name.clone(),
                    second_angle_deg: angle,
                });
            }
            Some(_) => {}
        }
    }
    Ok(space
        .params(&vec![0.0; space.alpha_count()], &beta, &vec![0.0; space.phi_count()], 180.0)
        .expect("assembled angles were checked finite"))
}
