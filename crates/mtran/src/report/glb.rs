//! `replay.glb`: the replayed path as an animated glTF binary ([`crate::glb`]).

use super::PlanRun;
use crate::glb::{Marker, Surroundings, motion_of, write_glb};
use crate::system::System;

impl PlanRun {
    /// `replay.glb`: the robot moving along the replayed path (the poses recorded by the
    /// replay that confirms the plan, at [`crate::glb::RECORD_RATE_HZ`]), over the ground of
    /// the scenario's bounds, with its obstacles and the start and goal markers.
    /// With an empty path the robot stands at the start, unanimated.
    pub fn replay_glb(&self, system: &System) -> std::io::Result<Vec<u8>> {
        let mut motion = motion_of(&self.replay.steps);
        if motion.is_empty() {
            if let Ok(poses) = system.sim.body_poses_of(&self.start.state) {
                motion.push(mtran_sim::BodyFrame { time: self.start.state.time, poses });
            }
        }
        write_glb(&system.sim, &surroundings(system), &motion)
    }
}

/// The scenario around the robot: ground over the bounds, obstacles, start and goal markers.
pub(crate) fn surroundings(system: &System) -> Surroundings {
    let b = system.scenario.bounds;
    let (sx, sy, sh) = system.scenario.start;
    let g = system.goal;
    Surroundings {
        ground: [b.min[0], b.min[1], b.max[0], b.max[1]],
        obstacles: system.scenario.obstacles.clone(),
        markers: vec![
            Marker { name: "start".into(), pose: [sx, sy, sh], radius: 1.0, colour: [0.05, 0.45, 0.1, 1.0] },
            Marker {
                name: "goal".into(),
                pose: [g.position[0], g.position[1], g.heading_deg],
                radius: g.position_tolerance,
                colour: [0.9, 0.35, 0.0, 1.0],
            },
        ],
    }
}
