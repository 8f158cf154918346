//! `trajectory.csv`: time, Module 1's pose and every joint angle along the replayed path.

use super::PlanRun;
use crate::system::System;
use std::fmt::Write as _;

impl PlanRun {
    /// The content of `trajectory.csv`: time, Module 1's pose and every joint angle along the
    /// replayed path, at the simulator's sample rate.
    pub fn trajectory_csv(&self, system: &System) -> String {
        let mut csv = String::from("time,x_u,y_u,theta_deg");
        for n in system.sim.robot().actuator_names() {
            let _ = write!(csv, ",{n}_deg");
        }
        csv.push('\n');
        for (k, r) in self.replay.steps.iter().enumerate() {
            // Each step starts where the last ended: skip the repeated first sample.
            let skip = usize::from(k > 0);
            for ((t, p), j) in r.times.iter().zip(&r.poses).zip(&r.joints).skip(skip) {
                let _ = write!(csv, "{t:.4},{:.5},{:.5},{:.3}", p.x, p.y, p.theta_deg);
                for a in j {
                    let _ = write!(csv, ",{a:.3}");
                }
                csv.push('\n');
            }
        }
        csv
    }
}
