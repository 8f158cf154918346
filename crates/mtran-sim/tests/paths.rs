//! The public paths of the crate's items, kept across reorganisations: the crate root and the
//! `config`, `simulator` and `state` modules name the same items.

use mtran_sim::{
    BodyPose, Bounds, Frame, Invalid, MotorConfig, Obstacle, Pose2, Rollout, SimConfig, SimError, SimState, Simulator,
};

#[test]
fn every_public_item_is_reachable_at_its_old_paths() {
    let _: mtran_sim::config::Bounds = Bounds { min: [0.0; 2], max: [1.0; 2] };
    let _: mtran_sim::config::Obstacle = Obstacle { center: [0.0; 3], size: [1.0; 3], yaw_deg: 0.0 };
    let _: mtran_sim::config::MotorConfig = MotorConfig::default();
    let _: mtran_sim::config::SimConfig = SimConfig::default();
    let _: mtran_sim::simulator::SimError = SimError::Cancelled;
    let _: Option<&mtran_sim::simulator::Simulator> = None::<&Simulator>;
    let _: Option<mtran_sim::state::BodyPose> = None::<BodyPose>;
    let _: Option<mtran_sim::state::Frame> = None::<Frame>;
    let _: Option<mtran_sim::state::Invalid> = None::<Invalid>;
    let _: Option<mtran_sim::state::Pose2> = None::<Pose2>;
    let _: Option<mtran_sim::state::Rollout> = None::<Rollout>;
    let _: Option<mtran_sim::state::SimState> = None::<SimState>;
}
