//! The network phase of [`Robot::new`](crate::robot::Robot::new): the oscillator edges and
//! the network they make, its errors told in actuator names and edges.

use super::actuators::Actuators;
use crate::network::{Edge, NetworkError, NodeId, OscillatorNetwork};
use crate::params::ParamName;
use crate::robot::description::RobotDescription;
use crate::robot::error::RobotError;

/// Oscillator edges: known actuators, a phase difference, a sign of +-1; and the network they
/// make, which must be a tree over the actuators.
pub(super) fn network(desc: &RobotDescription, actuators: &Actuators) -> Result<OscillatorNetwork, RobotError> {
    let mut edges = Vec::with_capacity(desc.edges.len());
    for (k, e) in desc.edges.iter().enumerate() {
        let look = |name: &str| {
            actuators
                .by_name
                .get(name)
                .copied()
                .ok_or_else(|| RobotError::UnknownActuator { edge: k, actuator: name.to_string() })
        };
        let (from, to) = (look(&e.from)?, look(&e.to)?);
        let context = format!("edge {k} ({} -> {})", e.from, e.to);
        if !matches!(e.phi, ParamName::Phi(_)) {
            return Err(RobotError::BadParameter {
                context,
                what: format!("phi names `{}`, not a shared phase difference phiN", e.phi),
            });
        }
        if e.sign != 1.0 && e.sign != -1.0 {
            return Err(RobotError::BadParameter { context, what: format!("sign is {}, not 1 or -1", e.sign) });
        }
        edges.push(Edge { from: NodeId(from), to: NodeId(to) });
    }
    OscillatorNetwork::new(desc.actuators.len(), edges).map_err(|source| network_error(desc, source))
}

/// The network's error, with its message in actuator names and edges.
fn network_error(desc: &RobotDescription, source: NetworkError) -> RobotError {
    let name = |i: usize| desc.actuators.get(i).map_or_else(|| i.to_string(), |a| a.name.clone());
    let edge = |k: usize| desc.edges.get(k).map_or_else(|| k.to_string(), |e| format!("{k} ({} -> {})", e.from, e.to));
    let message = match &source {
        NetworkError::Loop { edge: k, .. } => format!("edge {} closes a loop", edge(*k)),
        NetworkError::Disconnected { node } => {
            format!("actuator `{}` is not connected to actuator `{}`", name(*node), name(0))
        }
        NetworkError::Duplicate { edge: k, first, .. } => {
            format!("edge {} duplicates edge {}", edge(*k), edge(*first))
        }
        NetworkError::Contradictory { edge: k, first, .. } => {
            format!("edge {} contradicts edge {}", edge(*k), edge(*first))
        }
        NetworkError::SelfEdge { edge: k, .. } => format!("edge {} couples an actuator to itself", edge(*k)),
        other => other.to_string(),
    };
    RobotError::Network { source, message }
}
