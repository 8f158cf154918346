//! Rollouts report what made them invalid; bad input is a typed error, never a panic.

use crate::common::*;
use mtran_core::prelude::*;
use mtran_sim::*;

#[test]
fn touching_an_obstacle_is_reported() {
    // A box touching the front tips of the legs (the robot spans x in [-4, 4] u).
    let wall = Obstacle { center: [4.3, 0.0, 1.0], size: [0.4, 6.0, 2.0], yaw_deg: 0.0 };
    let sim = Simulator::new(Robot::nine_module(), SimConfig::default(), vec![wall], None).unwrap();
    let s = sim.initial_state(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }).unwrap();
    let r = sim.rollout(&s, &preset("fig5"), 2.0, &RolloutOptions::default()).unwrap();
    assert_eq!(r.invalid, Some(Invalid::Collision { obstacle: 0 }));
    assert_eq!(r.invalid.unwrap().to_string(), "touched obstacle 0");
    // The obstacle touched is named by its index in the simulator's obstacles.
    let aside = Obstacle { center: [0.0, 20.0, 1.0], size: [1.0, 1.0, 2.0], yaw_deg: 0.0 };
    let sim2 = Simulator::new(Robot::nine_module(), SimConfig::default(), vec![aside, wall], None).unwrap();
    let r = sim2.rollout(&s, &preset("fig5"), 2.0, &RolloutOptions::default()).unwrap();
    assert_eq!(r.invalid.and_then(|i| i.obstacle()), Some(1));
    // Far away, the same motion is valid.
    let far = Obstacle { center: [12.0, 0.0, 1.0], size: [0.4, 6.0, 2.0], yaw_deg: 30.0 };
    let sim = Simulator::new(Robot::nine_module(), SimConfig::default(), vec![far], None).unwrap();
    let r = sim.rollout(&s, &preset("fig5"), 2.0, &RolloutOptions::default()).unwrap();
    assert_eq!(r.invalid, None);
}

#[test]
fn leaving_the_bounds_is_reported() {
    let b = Bounds { min: [-6.0, -0.001], max: [24.0, 0.001] };
    let sim = Simulator::new(Robot::nine_module(), SimConfig::default(), vec![], Some(b)).unwrap();
    let s = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 0.5, None);
    // Settling itself may wander by a fraction of a millimetre: either it is flagged there, or
    // the gait leaves the thin strip.
    let s = s.unwrap();
    let r = sim.rollout(&s, &preset("fig7"), 4.0, &RolloutOptions::default()).unwrap();
    assert_eq!(r.invalid, Some(Invalid::OutOfBounds));
}

#[test]
fn tipping_over_is_reported() {
    // Start the robot on its side: Module 1's up axis is horizontal.
    let s = settled().clone();
    let mut tilted = s.clone();
    let q = nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Vector3::x_axis(), 1.5)
        * nalgebra::UnitQuaternion::new_normalize(nalgebra::Quaternion::new(
            s.root_pose[6] as f64,
            s.root_pose[3] as f64,
            s.root_pose[4] as f64,
            s.root_pose[5] as f64,
        ));
    tilted.root_pose[3..7].copy_from_slice(&[q.i as f32, q.j as f32, q.k as f32, q.w as f32]);
    tilted.root_pose[2] += 0.2;
    let r = sim().rollout(&tilted, &preset("fig5"), 0.5, &RolloutOptions::default()).unwrap();
    assert_eq!(r.invalid, Some(Invalid::Tipped));
}

#[test]
fn bad_input_is_a_typed_error() {
    let s = settled();
    for d in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            sim().rollout(s, &preset("fig5"), d, &RolloutOptions::default()),
            Err(SimError::BadDuration(_))
        ));
    }
    for size in [[0.0, 1.0, 1.0], [1.0, -1.0, 1.0], [1.0, 1.0, f64::NAN]] {
        let o = Obstacle { center: [5.0, 0.0, 0.5], size, yaw_deg: 0.0 };
        let e = Simulator::new(Robot::nine_module(), SimConfig::default(), vec![o], None).err().unwrap();
        assert!(matches!(e, SimError::BadObstacle { index: 0, .. }), "{e}");
    }
    let b = Bounds { min: [1.0, 0.0], max: [0.0, 1.0] };
    assert!(matches!(
        Simulator::new(Robot::nine_module(), SimConfig::default(), vec![], Some(b)),
        Err(SimError::BadBounds(_))
    ));
    let cfg = SimConfig { dt: 0.0, ..Default::default() };
    assert!(matches!(Simulator::new(Robot::nine_module(), cfg, vec![], None), Err(SimError::BadConfig { .. })));
    let mut short = s.clone();
    short.joint_coords.pop();
    assert!(matches!(
        sim().rollout(&short, &preset("fig5"), 1.0, &RolloutOptions::default()),
        Err(SimError::StateMismatch { .. })
    ));
    assert!(sim().initial_state(Pose2 { x: f64::NAN, y: 0.0, theta_deg: 0.0 }).is_err());
    // Non-finite parameters cannot even be built.
    assert!(CoherentParams::new([f64::NAN; 6], [0.0; 6], [0.0; 5], 1.0).is_err());
}

#[test]
fn start_pose_places_module_one() {
    let p = Pose2 { x: 3.0, y: -2.0, theta_deg: 120.0 };
    let s = sim().initial_state(p).unwrap();
    let got = sim().pose(&s).unwrap();
    assert!((got.x - 3.0).abs() < 1e-4 && (got.y + 2.0).abs() < 1e-4, "{got:?}");
    assert!((got.theta_deg - 120.0).abs() < 1e-3, "{got:?}");
}
