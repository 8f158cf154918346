//! # mtran-core
//!
//! The physics-free heart of mtran: how a modular robot built of M-TRAN modules is described
//! ([`robot`]), the phase-synchronised oscillator network that drives its joints
//! ([`network`], [`oscillator`]), the shared parameters of the paper's coherent structure
//! ([`params`]), the stance those parameters put the legs in ([`stance`]) and the planner's input
//! sets ([`input_set`]).
//!
//! Lengths are in `u` (one block edge, [`units::U`] metres) and angles in degrees at every
//! public boundary; radians inside.
//!
//! # Example
//! ```
//! use mtran_core::prelude::*;
//! let robot = Robot::nine_module();
//! assert_eq!(robot.actuator_count(), 18);
//! let mut osc = robot.oscillators(&CoherentParams::preset("fig5").unwrap());
//! osc.step(0.5);
//! let (angles, _rates) = osc.outputs(-1.57, 1.57);
//! assert_eq!(angles.len(), 18);
//! ```
#![warn(missing_docs)]

pub mod input_set;
pub mod network;
pub mod oscillator;
pub mod params;
pub mod robot;
pub mod source;
pub mod stance;
pub mod units;

/// The common imports.
pub mod prelude {
    pub use crate::input_set::{InputSet, InputSetError};
    pub use crate::network::{Edge, EdgeId, NetworkError, NodeId, OscillatorNetwork};
    pub use crate::oscillator::{Drive, Oscillators};
    pub use crate::params::{CoherentParams, ParamError, ParamName};
    pub use crate::robot::{Robot, RobotDescription, RobotError};
    pub use crate::stance::Stance;
    pub use crate::units::U;
}
