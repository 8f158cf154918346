//! The clearance of `fig12_under_obstacle.ron`, checked in the physics: a flat alpha = 5 snake
//! crawls under the bar without touching it, the legged stance does not fit under it, and a
//! path's steps under the bar are found and classified by stance.

use mtran::{Scenario, System};
use mtran_core::input_set::InputSet;
use mtran_core::params::CoherentParams;
use mtran_sim::{Invalid, Pose2, RolloutOptions};
use std::path::Path;

fn system() -> System {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fig12_under_obstacle.ron");
    System::new(Scenario::load(path).unwrap()).unwrap()
}

/// Table I's fastest low snake (flat, alpha = 5, phi = 30, omega = 220; BENCHMARKS.md).
const LOW_SNAKE: usize = 65;

#[test]
fn the_flat_snake_crawls_under_the_bar_and_the_legged_stance_does_not_fit() {
    let system = system();
    let sim = &system.sim;
    // Module 1 right under the middle of the bar, flat.
    let under = sim.settle(Pose2 { x: 9.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
    let snake = InputSet::table1().get(LOW_SNAKE).unwrap();
    assert!(snake.alpha()[0] == 5.0 && snake.stance().is_flat(), "{snake:?}");
    let r = sim.rollout(&under, &snake, 4.0, &RolloutOptions::default()).unwrap();
    assert_eq!(r.invalid, None, "the alpha = 5 snake touches the bar (max height {:.2} u)", r.max_height);
    let (forward, _, _) = r.displacement();
    assert!(forward > 0.3, "the snake crawls under the bar: {forward:.2} u in 4 s");
    // The legged stance, raised from flat under the bar, hits it.
    let stance = CoherentParams::new([0.0; 6], [0.0, 10.0, 20.0, 40.0, -90.0, 90.0], [0.0; 5], 180.0).unwrap();
    let r = sim.rollout(&under, &stance, 3.0, &RolloutOptions::default()).unwrap();
    assert_eq!(
        r.invalid,
        Some(Invalid::Collision { obstacle: 0 }),
        "the legged stance fits under the bar (max height {:.2} u)",
        r.max_height
    );
}

#[test]
fn path_steps_under_the_bar_are_classified_by_stance() {
    // A two-step path: the start sits just before the bar, the first input crawls flat and
    // the second rises into the legged stance (which collides).
    let system = system();
    let start = {
        let s = system.sim.settle(Pose2 { x: 5.5, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
        let pose = system.sim.pose(&s).unwrap();
        mtran::Node { state: s, pose }
    };
    let snake = LOW_SNAKE;
    let legged = system.inputs.iter().position(|p| p.stance().is_legged() && p.alpha()[0] == 5.0).unwrap();
    let replay = system.replay(&start, [snake, legged], None);
    assert_eq!(replay.steps.len(), 2);
    let under = system.steps_under_overhead(&replay, &[snake, legged]);
    // The flat robot's front (x from 8) reaches under the bar during the first step.
    assert_eq!(under.first().map(|u| (u.step, u.flat)), Some((0, true)), "{under:?}");
    assert!(under.iter().all(|u| u.flat == (u.input == snake)), "{under:?}");
    // A path with no step under the bar reports none.
    let away = system.sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
    let pose = system.sim.pose(&away).unwrap();
    let replay = system.replay(&mtran::Node { state: away, pose }, [snake], None);
    assert!(system.steps_under_overhead(&replay, &[snake]).is_empty());
}

/// The input model's "near an overhead obstacle" context: fig12's bar is overhead, fig11's
/// wall stands on the ground; the robot's blocks are placed round Module 1 as it lies.
#[test]
fn the_bar_is_overhead_and_the_wall_is_not() {
    let fig12 = system();
    let over = fig12.overhead_obstacles();
    assert_eq!(over.len(), 1);
    assert_eq!(over[0].center[0], 9.0);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fig11_obstacle_front.ron");
    let fig11 = System::new(Scenario::load(path).unwrap()).unwrap();
    assert!(fig11.overhead_obstacles().is_empty());
    // Turned by 90 deg, the blocks keep their places relative to Module 1.
    let at = |theta_deg: f64| {
        let s = fig12.sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg }, 1.0, None).unwrap();
        let pose = fig12.sim.pose(&s).unwrap();
        fig12.block_offsets(&mtran::Node { state: s, pose })
    };
    let (a, b) = (at(0.0), at(90.0));
    assert_eq!(a.len(), 18, "nine modules of two blocks");
    let far = a.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
    println!("farthest block centre {far:.2} u from Module 1");
    assert!((1.0..=6.0).contains(&far), "{far:.2} u");
    for (p, q) in a.iter().zip(&b) {
        assert!((p[0] - q[0]).abs() < 0.05 && (p[1] - q[1]).abs() < 0.05, "{p:?} vs {q:?}");
    }
}
