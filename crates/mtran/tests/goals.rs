//! Goals a run cannot reach are said at once (no pose of the goal region fits, no way for
//! the robot's width, no way for its whole footprint); a run that gets nowhere stops as stuck; each
//! step physics refused is on record with why.

use mtran::{Overrides, Scenario, ScenarioError, Start, System};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn open_field_with(obstacles: &str, goal: &str) -> Scenario {
    let text = std::fs::read_to_string(root().join("scenarios/open_field.ron")).unwrap();
    let text = text
        .replace(
            "goal: (pose: (18, 0, 0), position_tolerance: 1.5, heading_tolerance_deg: 30),",
            &format!("goal: {goal},\n    obstacles: [{obstacles}],"),
        )
        .replace("planner: (seed: 1)", "planner: (seed: 1, max_iterations: 3)");
    Scenario::from_ron(&text, "goal.ron").unwrap()
}

#[test]
fn a_goal_region_no_stance_fits_is_refused_before_planning_naming_the_obstacle() {
    // A box 4 x 4 u over the whole goal region (the robot is about 3 u wide in every stance),
    // and an unrelated one elsewhere: the error names the box in the way, index 1.
    let s = open_field_with(
        "(center: (0, 9, 1.5), size: (1, 1, 3), yaw_deg: 0), (center: (18, 0, 1.5), size: (4, 4, 3), yaw_deg: 20)",
        "(pose: (18, 0, 0), position_tolerance: 1.5, heading_tolerance_deg: 30)",
    );
    let system = System::new(s).unwrap();
    let start = system.start(Start::Scenario).unwrap();
    let t0 = Instant::now();
    let e = system.run(start, &Overrides::default(), &mut |_| {}).err().expect("refused");
    let took = t0.elapsed();
    match &e {
        ScenarioError::UnreachableGoal { obstacle, stances, .. } => assert_eq!((*obstacle, *stances), (1, 4), "{e}"),
        other => panic!("{other}"),
    }
    let msg = e.to_string();
    assert!(msg.contains("obstacle 1") && msg.contains("cannot hold the robot"), "{msg}");
    assert!(took.as_secs_f64() < 5.0, "refused at once, not after planning: {took:?}");
    // The same region beside the box holds it.
    let s = open_field_with(
        "(center: (18, 6, 1.5), size: (4, 4, 3), yaw_deg: 20)",
        "(pose: (18, 0, 0), position_tolerance: 1.5, heading_tolerance_deg: 30)",
    );
    let system = System::new(s).unwrap();
    let start = system.start(Start::Scenario).unwrap();
    system.run(start, &Overrides::default(), &mut |_| {}).expect("plans");
}

#[test]
fn a_slot_narrower_than_the_robot_in_every_stance_is_refused_before_planning() {
    // A wall across the whole field at x = 9 with a slot at y = 0: the nine-module robot is
    // 3 u across in its narrowest stance.
    let wall = |slot: f64| {
        let half = (12.0 - slot / 2.0) / 2.0;
        format!(
            "(center: (9, {y}, 1.5), size: (1, {len}, 3), yaw_deg: 0), (center: (9, -{y}, 1.5), size: (1, {len}, 3), yaw_deg: 0)",
            y = slot / 2.0 + half,
            len = 2.0 * half
        )
    };
    let goal = "(pose: (18, 0, 0), position_tolerance: 1.5, heading_tolerance_deg: 30)";
    let system = System::new(open_field_with(&wall(2.0), goal)).unwrap();
    let start = system.start(Start::Scenario).unwrap();
    let t0 = Instant::now();
    let e = system.run(start, &Overrides::default(), &mut |_| {}).err().expect("refused");
    match &e {
        ScenarioError::NoRoute { width, stances } => {
            assert!((2.9..3.1).contains(width) && *stances == 4, "{e}")
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("3.00 u across"), "{e}");
    assert!(t0.elapsed().as_secs_f64() < 5.0, "refused at once: {:?}", t0.elapsed());
    // A slot 4 u wide lets it through: not refused.
    let system = System::new(open_field_with(&wall(4.0), goal)).unwrap();
    let start = system.start(Start::Scenario).unwrap();
    system.run(start, &Overrides::default(), &mut |_| {}).expect("plans");
}

#[test]
fn a_goal_the_robot_cannot_turn_to_in_the_room_it_has_is_refused_before_planning() {
    // A wall 6 u thick across the field (x from 4 to 10) with a corridor 4 u wide through
    // it, into a room closed by a second wall across the field: 4 u deep, so the robot
    // (about 8 u long and 3 u wide) fits in it facing along it (within 10 deg), but it
    // cannot turn to that: through the corridor it faces along the corridor, and it is
    // out of it only once it would be beyond the room's far wall.
    let block =
        |x: f64, y: f64, sx: f64, sy: f64| format!("(center: ({x}, {y}, 1.5), size: ({sx}, {sy}, 3), yaw_deg: 0)");
    let corridor = format!("{}, {}", block(7.0, 7.0, 6.0, 10.0), block(7.0, -7.0, 6.0, 10.0));
    let pocket = |far: f64| format!("{corridor}, {}", block(far, 0.0, 1.0, 24.0));
    let goal = |x: f64| format!("(pose: ({x}, 0, 90), position_tolerance: 1.5, heading_tolerance_deg: 10)");
    let system = System::new(open_field_with(&pocket(14.5), &goal(12.0))).unwrap();
    let start = system.start(Start::Scenario).unwrap();
    let t0 = Instant::now();
    let e = system.run(start, &Overrides::default(), &mut |_| {}).err().expect("refused");
    match &e {
        ScenarioError::NoPoseRoute { length, width, stances, .. } => {
            assert!(*length > 6.0 && (2.5..3.5).contains(width) && *stances == 4, "{e}")
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("turns it only where there is room"), "{e}");
    assert!(t0.elapsed().as_secs_f64() < 5.0, "refused at once: {:?}", t0.elapsed());
    // A room 9 u deep has room to turn in: not refused.
    let system = System::new(open_field_with(&pocket(19.5), &goal(14.5))).unwrap();
    let start = system.start(Start::Scenario).unwrap();
    system.run(start, &Overrides::default(), &mut |_| {}).expect("plans");
}

#[test]
fn the_plan_command_exits_2_for_an_unreachable_goal_and_3_for_a_stuck_run() {
    let dir = std::env::temp_dir().join(format!("mtran-goals-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/open_field.ron")).unwrap().replace(
        "goal: (pose: (18, 0, 0), position_tolerance: 1.5, heading_tolerance_deg: 30),",
        "goal: (pose: (18, 0, 0), position_tolerance: 1.5, heading_tolerance_deg: 30),\n    obstacles: [(center: (18, 0, 1.5), size: (5, 5, 3), yaw_deg: 0)],",
    );
    let f = dir.join("boxed.ron");
    std::fs::write(&f, text).unwrap();
    let plan = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_plan")).args(args).current_dir(root()).output().unwrap();
        (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned())
    };
    let (code, err) = plan(&[f.to_str().unwrap(), "--out", dir.join("a").to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.starts_with("error: ") && err.contains("obstacle 0") && err.lines().count() == 1, "{err}");
    // No progress is allowed to take any time at all: the run stops as stuck after its first
    // step, with its best path written and the reason in plan.json.
    let out = dir.join("b");
    let (code, err) = plan(&["scenarios/open_field.ron", "--stuck-seconds", "1e-9", "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(3), "{err}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("plan.json")).unwrap()).unwrap();
    assert_eq!(v["status"], "stuck");
    assert!(v["reason"].as_str().unwrap().contains("stuck_seconds"), "{}", v["reason"]);
    assert!(v["goal_distance"].as_f64().unwrap() > 1.5);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_step_physics_refuses_says_which_obstacle_it_touched_and_plan_json_lists_refused_steps() {
    use mtran::mtran_rrt::model::{Execution, StepExecutor, Verdict};
    // A wall right in front of the settled robot, behind an unrelated box: walking into it
    // is refused as touching obstacle 1.
    let s = open_field_with(
        "(center: (18, 9, 1.5), size: (1, 1, 3), yaw_deg: 0), (center: (4.6, 0, 1.5), size: (0.4, 6, 3), yaw_deg: 0)",
        "(pose: (18, 0, 0), position_tolerance: 1.5, heading_tolerance_deg: 30)",
    );
    let system = System::new(s).unwrap();
    let start = system.start(Start::Scenario).unwrap();
    let forward = mtran::mtran_core::input_set::InputSet::table1_evolved()
        .iter()
        .position(|p| p == mtran::mtran_core::params::CoherentParams::preset("fig5").unwrap())
        .expect("Table I's forward walk");
    match system.execute(&start, forward, 6.0, &|| false) {
        Execution::Done { verdict: Verdict::Blocked(why), .. } => assert_eq!(why, "touched obstacle 1"),
        Execution::Done { verdict, .. } => panic!("{verdict:?}"),
        _ => panic!("the step did not run"),
    }
    // plan.json lists every refused step with its reason (here there may be none).
    let run = system.run(start, &Overrides::default(), &mut |_| {}).unwrap();
    let v = run.plan_json(&system);
    assert_eq!(v["discarded"].as_array().unwrap().len(), run.data.count("discarded").unwrap());
}

#[test]
fn a_dead_end_beside_a_wall_is_left_by_a_step_back_and_without_one_the_run_is_stuck() {
    // (With `untrusted` off: without a step back, the walk would otherwise plan on with the
    // steps the model knows less well.)
    // A wall nearly along the way, left of it: the robot's strides take it beside the wall,
    // where every step physics tries swings a block into it (a problem of the generator's
    // tuning set, seed 1, its wall moved 0.02 u toward the way: with the blocks' corners in
    // the model, the robot passed the original wall without a dead end).
    let text = std::fs::read_to_string(root().join("scenarios/open_field.ron")).unwrap().replace(
        "goal: (pose: (18, 0, 0), position_tolerance: 1.5, heading_tolerance_deg: 30),",
        "goal: (pose: (17.296, -1.138, -31.03), position_tolerance: 1.5, heading_tolerance_deg: 30),
         obstacles: [(center: (9.044, 3.3, 1.5), size: (0.505, 5.070, 3.0), yaw_deg: 81.05)],",
    );
    let system = System::new(Scenario::from_ron(&text, "dead_end.ron").unwrap()).unwrap();
    let run_with = |backtracks: u64| {
        let overrides = Overrides::default()
            .with("seed", 1u64)
            .unwrap()
            .with("max_backtracks", backtracks)
            .unwrap()
            .with("untrusted", false)
            .unwrap();
        let settings = system.settings(&overrides).unwrap();
        let start = system.start(Start::Seeded(&settings)).unwrap();
        system.run(start, &overrides, &mut |_| {}).unwrap()
    };
    let run = run_with(8);
    let count = |r: &mtran::PlanRun, n: &str| r.data.count(n).unwrap();
    println!("{:?}, counts {:?}", run.solution.status, run.data.counts);
    assert!(run.solved(), "{:?}: {:?}", run.solution.status, run.solution.reason);
    assert!(count(&run, "backtracks") >= 1, "{:?}", run.data.counts);
    assert!(count(&run, "discarded") >= 1, "the dead end refused steps: {:?}", run.data.counts);
    let stuck = run_with(0);
    assert!(
        matches!(stuck.solution.status, mtran::mtran_rrt::PlannerStatus::Stuck { .. }),
        "{:?}",
        stuck.solution.status
    );
    let why = stuck.solution.reason.as_deref().unwrap_or_default();
    assert!(why.contains("no step the model trusts leads on") && why.contains("touched obstacle 0"), "{why}");
}
