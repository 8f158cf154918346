//! Shared set-up for the simulation tests.
#![allow(dead_code)]

use mtran_core::prelude::*;
use mtran_sim::*;
use std::sync::OnceLock;

/// The nine-module robot with the default settings, no obstacles.
pub fn sim() -> &'static Simulator {
    static SIM: OnceLock<Simulator> = OnceLock::new();
    SIM.get_or_init(|| Simulator::new(Robot::nine_module(), SimConfig::default(), vec![], None).unwrap())
}

/// The robot settled flat at the origin facing +x.
pub fn settled() -> &'static SimState {
    static S: OnceLock<SimState> = OnceLock::new();
    S.get_or_init(|| sim().settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap())
}

/// Forward and lateral displacement (u) relative to the start heading, heading change (deg).
pub fn displacement(r: &Rollout) -> (f64, f64, f64) {
    r.displacement()
}

/// A preset by name.
pub fn preset(name: &str) -> CoherentParams {
    CoherentParams::preset(name).unwrap()
}
