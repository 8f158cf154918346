//! Physical settings, and (re-exported from their own modules) obstacles and bounds.

use crate::error::SimError;
use serde::{Deserialize, Serialize};

pub use crate::bounds::Bounds;
pub use crate::obstacle::Obstacle;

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
        Self { max_torque: 2.0, stiffness: 200.0, damping: 1.0 }
    }
}

/// Gravity along `z`, m/s^2 (the ground is the plane `z = 0`, `z` up).
pub const GRAVITY: f64 = -9.81;

/// The shortest physics step, s: below it a rollout of a few seconds would take millions of
/// steps.
const MIN_DT: f64 = 1e-4;

/// Everything physical the simulation needs besides the robot and the obstacles.
///
/// The defaults are the project's chosen model (`BENCHMARKS.md` says why).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Physics time step, s. Range: `[0.0001, 0.05]`.
    pub dt: f64,
    /// Solver iterations per step. Rapier treats them as substeps: each one updates the
    /// multibody's mass matrix and factorises it again, which is most of the cost of a step.
    pub solver_iterations: usize,
    /// Projected Gauss-Seidel sweeps over the contacts and joints inside each solver
    /// iteration (cheap next to the mass matrix).
    pub pgs_iterations: usize,
    /// Rapier's stabilisation sweeps after each solver iteration (solved without the
    /// position bias). With none, friction is solved in the main sweeps
    /// (`pgs_iterations` of them) instead of in one stabilisation sweep, which keeps a coarse
    /// step's gaits close to a fine step's (`BENCHMARKS.md`); finer than about 1/600 s, one
    /// stabilisation sweep is needed for the gaits to hold (the accuracy reference, 1/1200 s,
    /// has one). Range: `0..=100`.
    pub stabilization_iterations: usize,
    /// Coulomb friction of every contact (rubber-like).
    pub friction: f64,
    /// Rapier's friction model for contacts between rigid bodies: one Coulomb friction
    /// constraint per contact point (`true`) or its simplified model of one per manifold plus
    /// a twist constraint. Rapier solves the contacts of a multibody (the robot is one)
    /// with Coulomb friction per contact point (a circular cone) either way, so for the robot
    /// both give the same result, bit for bit.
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
    /// Module 1's pose is sampled at this rate, Hz: sample `k` at the first physics step at or
    /// after `k / sample_rate` s, so the rate holds on average even where it does not divide
    /// the steps per second (20 Hz at 1/150 s: every 7 or 8 steps).
    pub sample_rate: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            dt: 1.0 / 150.0,
            solver_iterations: 1,
            pgs_iterations: 4,
            stabilization_iterations: 0,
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

impl SimConfig {
    /// The fixed accuracy reference: the model as it was validated before its step was made
    /// coarser (one stabilisation sweep, 100 N m/rad motors, otherwise the defaults), run at
    /// 1/1200 s. The defaults must reproduce its gaits (`examples/accuracy.rs`,
    /// `BENCHMARKS.md`); with `dt: 1.0 / 300.0` it is the previous model itself.
    pub fn reference() -> Self {
        let d = Self::default();
        Self { dt: 1.0 / 1200.0, stabilization_iterations: 1, motor: MotorConfig { stiffness: 100.0, ..d.motor }, ..d }
    }

    /// Checks every setting, in the order they are declared, and reports the first one that
    /// cannot work as [`SimError::BadConfig`]: the time step must be in `[0.0001, 0.05]` s, the
    /// solver and PGS iteration counts in `1..=100`, the stabilisation sweeps in `0..=100`, the motor gains non-negative and every other number
    /// positive (all finite).
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |name, value: f64, why| Err(SimError::BadConfig { name, value, why });
        if !(self.dt.is_finite() && (MIN_DT..=0.05).contains(&self.dt)) {
            return bad("dt", self.dt, "must be in [0.0001, 0.05] s");
        }
        if !(self.tip_angle_deg.is_finite() && self.tip_angle_deg > 0.0 && self.tip_angle_deg <= 180.0) {
            return bad("tip_angle_deg", self.tip_angle_deg, "must be in (0, 180] deg");
        }
        if !(self.sample_rate.is_finite() && self.sample_rate > 0.0 && self.sample_rate <= 1000.0) {
            return bad("sample_rate", self.sample_rate, "must be in (0, 1000] Hz");
        }
        if self.solver_iterations == 0 || self.solver_iterations > 100 {
            return bad("solver_iterations", self.solver_iterations as f64, "must be 1..=100");
        }
        if self.pgs_iterations == 0 || self.pgs_iterations > 100 {
            return bad("pgs_iterations", self.pgs_iterations as f64, "must be 1..=100");
        }
        if self.stabilization_iterations > 100 {
            return bad("stabilization_iterations", self.stabilization_iterations as f64, "must be 0..=100");
        }
        for (name, v) in [
            ("friction", self.friction),
            ("block_mass", self.block_mass),
            ("link_mass", self.link_mass),
            ("motor.max_torque", self.motor.max_torque),
            ("gain", self.gain),
            ("tip_angle_deg", self.tip_angle_deg),
            ("max_speed", self.max_speed),
            ("sample_rate", self.sample_rate),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, v, "must be a positive number");
            }
        }
        for (name, v) in [("motor.stiffness", self.motor.stiffness), ("motor.damping", self.motor.damping)] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, v, "must be a non-negative number");
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rejected(c: SimConfig) -> &'static str {
        match c.validate() {
            Err(SimError::BadConfig { name, .. }) => name,
            other => panic!("expected a bad setting, got {other:?}"),
        }
    }

    #[test]
    fn the_defaults_are_valid() {
        assert_eq!(SimConfig::default().validate(), Ok(()));
        assert_eq!(SimConfig::reference().validate(), Ok(()));
        let d = SimConfig::default();
        assert_eq!(
            SimConfig { motor: MotorConfig { stiffness: 0.0, damping: 0.0, ..d.motor }, ..d }.validate(),
            Ok(())
        );
    }

    #[test]
    fn the_first_bad_setting_is_reported() {
        let d = SimConfig::default();
        assert_eq!(rejected(SimConfig { dt: 0.0, friction: -1.0, ..d }), "dt");
        assert_eq!(rejected(SimConfig { dt: 0.06, ..d }), "dt");
        assert_eq!(rejected(SimConfig { dt: 1e-320, ..d }), "dt");
        assert_eq!(rejected(SimConfig { tip_angle_deg: 720.0, ..d }), "tip_angle_deg");
        assert_eq!(rejected(SimConfig { sample_rate: 1e9, ..d }), "sample_rate");
        assert_eq!(rejected(SimConfig { solver_iterations: 0, pgs_iterations: 0, ..d }), "solver_iterations");
        assert_eq!(rejected(SimConfig { pgs_iterations: 101, ..d }), "pgs_iterations");
        assert_eq!(rejected(SimConfig { stabilization_iterations: 101, ..d }), "stabilization_iterations");
        assert_eq!(rejected(SimConfig { friction: 0.0, gain: -1.0, ..d }), "friction");
        assert_eq!(rejected(SimConfig { sample_rate: f64::NAN, ..d }), "sample_rate");
        let motor = MotorConfig { max_torque: 0.0, stiffness: -1.0, ..d.motor };
        assert_eq!(rejected(SimConfig { motor, ..d }), "motor.max_torque");
        let motor = MotorConfig { stiffness: f64::INFINITY, damping: -1.0, ..d.motor };
        assert_eq!(rejected(SimConfig { motor, ..d }), "motor.stiffness");
        let e = SimConfig { motor: MotorConfig { damping: -1.0, ..d.motor }, ..d }.validate().unwrap_err();
        assert_eq!(
            e.to_string(),
            "simulation setting motor.damping = -1 is not allowed: must be a non-negative number"
        );
    }
}
