//! Physical settings, obstacles and bounds.

use serde::{Deserialize, Serialize};

/// The motors of every joint: force-based, velocity control with position correction.
///
/// The motor torque is `stiffness * (a - q) + damping * (da/dt - dq/dt)`, capped at
/// `max_torque`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotorConfig {
    /// Stall torque, N m.
    pub max_torque: f64,
    /// Position gain, N m per rad.
    pub stiffness: f64,
    /// Velocity gain, N m s per rad.
    pub damping: f64,
}

impl Default for MotorConfig {
    fn default() -> Self {
        Self { max_torque: 2.0, stiffness: 100.0, damping: 1.0 }
    }
}

/// Everything physical the simulation needs besides the robot and the obstacles.
///
/// The defaults are the project's chosen model (`BENCHMARKS.md` says why).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Physics time step, s.
    pub dt: f64,
    /// Solver iterations per step. Rapier treats them as substeps: each one updates the
    /// multibody's mass matrix and factorises it again, which is most of the cost of a step.
    pub solver_iterations: usize,
    /// Projected Gauss-Seidel sweeps over the contacts and joints inside each solver
    /// iteration (cheap next to the mass matrix).
    pub pgs_iterations: usize,
    /// Coulomb friction of every contact (rubber-like).
    pub friction: f64,
    /// Solve one Coulomb friction constraint per contact point (`true`) rather than Rapier's
    /// faster simplified model of one per manifold plus a twist constraint.
    pub coulomb_friction: bool,
    /// Mass of one block, kg.
    pub block_mass: f64,
    /// Mass of one link, kg.
    pub link_mass: f64,
    /// The motors.
    pub motor: MotorConfig,
    /// Gain `k` of the oscillators, 1/s.
    pub gain: f64,
    /// The robot has tipped over when Module 1's up axis is further than this from vertical,
    /// degrees.
    pub tip_angle_deg: f64,
    /// Any body faster than this is a numerical blow-up, m/s.
    pub max_speed: f64,
    /// Module 1's pose is sampled at this rate, Hz.
    pub sample_rate: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            dt: 1.0 / 300.0,
            solver_iterations: 1,
            pgs_iterations: 4,
            friction: 1.0,
            coulomb_friction: true,
            block_mass: 0.18,
            link_mass: 0.04,
            motor: MotorConfig::default(),
            gain: mtran_core::oscillator::DEFAULT_GAIN,
            tip_angle_deg: 60.0,
            max_speed: 5.0,
            sample_rate: 20.0,
        }
    }
}

/// A static box obstacle, in `u` and degrees.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Centre of the box, u (`z` is the height of the centre above the ground).
    pub center: [f64; 3],
    /// Full extents along its own x, y, z, u.
    pub size: [f64; 3],
    /// Turn about the vertical, degrees.
    #[serde(default)]
    pub yaw_deg: f64,
}

/// A rectangle of the ground plane the robot must stay in, u.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    /// Lower corner `(x, y)`, u.
    pub min: [f64; 2],
    /// Upper corner `(x, y)`, u.
    pub max: [f64; 2],
}

impl Bounds {
    /// Whether `(x, y)` lies inside.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.min[0] && x <= self.max[0] && y >= self.min[1] && y <= self.max[1]
    }
}
