//! How much of the stall torque a joint can spend holding what it carries: caterpillar9 lying
//! flat, module C7 (a pitch module) holding its block A still lifts its block B with C8 and C9
//! bonded beyond it a quarter turn off the ground in 2 s and holds 1 s, with the motors'
//! stall torque set so that the group's static gravity torque at the start (horizontal, the
//! largest) is a given share of it. Prints, per share, how far the joint lags its target at the
//! end and how high C9 ends, against the kinematic lift.
//!
//! ```sh
//! cargo run --release -p mtran --example group_lift
//! ```

use mtran::mtran_core::robot::Robot;
use mtran::mtran_sim::{JointPath, MotorConfig, Pose2, RolloutOptions, SimConfig, Simulator};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let robot = Robot::builtin("caterpillar9").expect("built in");
    let base = SimConfig::default();
    // The static torque of C7.B (1 u), the link (1/2 u), C8 and C9 (2 to 5 u) held horizontal.
    let (g, u) = (9.81, mtran::mtran_core::units::U);
    let lever: f64 = base.block_mass * (1.0 + 2.0 + 3.0 + 4.0 + 5.0) + base.link_mass * 0.5;
    let torque = lever * u * g;
    println!("static torque of the group held horizontal: {torque:.2} N m");
    println!(
        "| share of the stall torque | stall torque (N m) | joint lag at the end (deg) | C9.B height (u), kinematic 5.0 |"
    );
    println!("|---|---|---|---|");
    for share in [0.3, 0.5, 0.7, 0.9, 1.1] {
        let config = SimConfig { motor: MotorConfig { max_torque: torque / share, ..base.motor }, ..base };
        let sim = Simulator::new(robot.clone(), config, vec![], None)?;
        let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None)?;
        let a0 = sim.joint_angles_of(&start)?;
        let act = robot.description().actuators.iter().position(|a| a.name == "C7A").expect("C7A");
        let sign = robot.description().actuators[act].sign;
        // Lifting the B side up: the physical angle that turns the link toward +z.
        let mut best = None;
        for dir in [-1.0, 1.0] {
            let mut up = a0.clone();
            up[act] = sign * dir * 90.0;
            let path = JointPath { times: vec![0.0, 2.0], angles: vec![a0.clone(), up.clone()] };
            let r = sim.follow(&start, &path, 1.0, &RolloutOptions::default())?;
            let blocks = sim.block_frames_of(&r.end)?;
            let c9 = robot.module_index("C9").expect("C9");
            let c7 = robot.module_index("C7").expect("C7");
            let height = (blocks[c9][1].translation.z - blocks[c7][0].translation.z) / 1.0;
            let lag = (sim.joint_angles_of(&r.end)?[act] - up[act]).abs();
            if best.as_ref().is_none_or(|(h, _, _): &(f64, f64, bool)| height > *h) {
                best = Some((height, lag, r.is_valid()));
            }
        }
        let (height, lag, valid) = best.expect("two directions");
        println!(
            "| {share} | {:.2} | {lag:.1} | {height:.2}{} |",
            torque / share,
            if valid { "" } else { " (invalid)" }
        );
    }
    Ok(())
}
