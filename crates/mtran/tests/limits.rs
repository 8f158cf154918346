//! The time limit and the cancel flag hold wherever the planner is: inside an extension whose
//! rollouts would take seconds, or a motion model's build, planning ends within one physics
//! step of the limit; a cancelled replay says so instead of confirming anything; the node
//! limit stops the model planner cleanly.

use mtran::model::{ModelError, MotionModel};
use mtran::mtran_rrt::{PlannerKind, PlannerStatus, Stop};
use mtran::{Overrides, Scenario, ScenarioError, Start, System};
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

fn fig11() -> Scenario {
    Scenario::load(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fig11_obstacle_front.ron")).unwrap()
}

/// fig11 for the RRT with 20 s steps and one thread: one extension is 8 rollouts of 20 s
/// simulated, many seconds of wall time.
fn slow_system() -> System {
    let mut scenario = fig11();
    scenario.planner.kind = PlannerKind::Rrt;
    scenario.planner.dt = 20.0;
    scenario.planner.termination.threads = 1;
    System::new(scenario).unwrap()
}

#[test]
fn a_time_limit_far_shorter_than_one_extension_holds() {
    let system = slow_system();
    let start = system.start(Start::Scenario).unwrap();
    let overrides = Overrides::default().with("time_limit", 0.05).unwrap();
    let run = system.run(start, &overrides, &mut |_| {}).unwrap();
    let sol = &run.solution;
    println!("stopped after {:?} ({} rollouts started)", sol.elapsed, sol.rollouts);
    assert_eq!(sol.stop, Some(Stop::Time));
    assert!(sol.elapsed.as_secs_f64() < 1.0, "planning took {:?} with a 0.05 s limit", sol.elapsed);
    // The batch the limit cut short is discarded: the tree is the start alone.
    assert_eq!(run.data.vertices.len(), 1);
    assert_eq!(sol.status, PlannerStatus::Timeout);
    assert!(!run.solved() && !run.replay.cancelled);
}

#[test]
fn a_cancel_flag_stops_planning_and_marks_the_replay() {
    let system = slow_system();
    let start = system.start(Start::Scenario).unwrap();
    let cancel = Arc::new(AtomicBool::new(true));
    let overrides = Overrides { cancel: Some(cancel.clone()), ..Default::default() };
    let run = system.run(start.clone(), &overrides, &mut |_| {}).unwrap();
    assert_eq!(run.solution.stop, Some(Stop::Cancelled));
    assert_eq!(run.solution.iterations, 0);
    // Cancelling the search leaves the replay to run unless it is cancelled too.
    assert!(!run.replay.cancelled);
    // A replay cancelled before its end confirms nothing, and says so.
    let replay = system.replay(&start, [0, 1, 2], Some(&cancel));
    assert!(replay.cancelled && !replay.reached_goal && !replay.confirms() && replay.steps.is_empty(), "{replay:?}");
    let plain = system.replay(&start, [], None);
    assert!(!plain.cancelled);
}

#[test]
fn the_model_planners_time_limit_holds_and_its_path_is_replayed() {
    // The model load and the first search alone take longer than 0.05 s.
    let system = System::new(fig11()).unwrap();
    let start = system.start(Start::Scenario).unwrap();
    let overrides = Overrides::default().with("time_limit", 0.05).unwrap();
    let run = system.run(start, &overrides, &mut |_| {}).unwrap();
    let sol = &run.solution;
    println!("stopped after {:?} ({} rollouts)", sol.elapsed, sol.rollouts);
    assert_eq!(sol.stop, Some(Stop::Time));
    assert!(sol.elapsed.as_secs_f64() < 1.0, "planning took {:?} with a 0.05 s limit", sol.elapsed);
    assert!(!run.solved() && !run.replay.cancelled);
    assert_eq!(run.replay.steps.len(), run.path_inputs().len());
}

#[test]
fn the_model_planners_replay_runs_beside_planning_and_is_the_same_as_after_it() {
    // With a second thread the replay re-simulates each step while the next is planned; with
    // one it runs after planning. Both confirm the same path bit for bit.
    let system = System::new(fig11()).unwrap();
    let start = system.start(Start::Scenario).unwrap();
    let run_with = |threads: usize, cancel_replay: Option<Arc<AtomicBool>>| {
        let overrides = Overrides { cancel_replay, ..Default::default() }
            .with("threads", threads)
            .unwrap()
            .with("max_iterations", 8)
            .unwrap();
        system.run(start.clone(), &overrides, &mut |_| {}).unwrap()
    };
    let (one, two) = (run_with(1, None), run_with(2, None));
    assert_eq!(one.path_inputs().len(), 8);
    assert_eq!(one.path_inputs(), two.path_inputs());
    assert!(!two.replay.cancelled && two.replay.steps.len() == 8);
    assert_eq!(one.replay.final_pose, two.replay.final_pose);
    let end = two.data.vertices[*two.solution.path.last().unwrap()].state.pose;
    assert_eq!(two.replay.final_pose, [end.x, end.y, end.theta_deg]);
    // A replay cancelled from the start confirms nothing while planning runs to its limit.
    let cancelled = run_with(2, Some(Arc::new(AtomicBool::new(true))));
    assert_eq!(cancelled.path_inputs(), one.path_inputs());
    assert!(cancelled.replay.cancelled && cancelled.replay.steps.is_empty() && !cancelled.solved());
}

#[test]
fn a_model_build_stops_at_the_time_limit_or_a_cancel_and_writes_nothing() {
    // 20 s steps have no shipped model: planning has to build one, far longer than the limit.
    let mut scenario = fig11();
    scenario.planner.dt = 20.0;
    let system = System::new(scenario).unwrap();
    let start = system.start(Start::Scenario).unwrap();
    let dir = std::env::temp_dir().join(format!("mtran-limits-{}", std::process::id()));
    let overrides = Overrides { model_dir: Some(dir.clone()), build_model: true, ..Default::default() }
        .with("time_limit", 0.3)
        .unwrap();
    let t0 = Instant::now();
    let err = system.run(start.clone(), &overrides, &mut |_| {}).err().expect("the build cannot finish in 0.3 s");
    let took = t0.elapsed().as_secs_f64();
    println!("{err} after {took:.3} s");
    assert!(matches!(err, ScenarioError::Model(ModelError::OutOfTime { seconds, .. }) if seconds == 0.3), "{err}");
    assert!(took < 1.3, "the build ran {took:.3} s with a 0.3 s limit");
    assert!(!dir.join(MotionModel::file_name(system.model_key())).exists(), "a cut build writes no model");
    // A cancel stops it as well, and says so.
    let cancel = Some(Arc::new(AtomicBool::new(true)));
    let err = system.run(start, &Overrides { cancel, ..overrides }, &mut |_| {}).err().expect("cancelled");
    assert!(matches!(err, ScenarioError::Model(ModelError::Cancelled)), "{err}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn the_model_planner_stops_cleanly_at_max_nodes() {
    let mut scenario = fig11();
    scenario.planner.termination.max_nodes = 4;
    let system = System::new(scenario).unwrap();
    let run = system.run(system.start(Start::Scenario).unwrap(), &Overrides::default(), &mut |_| {}).unwrap();
    assert_eq!(run.solution.stop, Some(Stop::Nodes));
    assert_eq!(run.data.vertices.len(), 4, "the start and three executed steps");
    assert_eq!(run.replay.steps.len(), 3);
    assert!(!run.solved() && !run.replay.cancelled);
}
