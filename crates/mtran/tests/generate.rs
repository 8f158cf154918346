//! Generated problems: every family draws checked problems, each from its seed and index
//! alone; bad draws are rejected for the right reason; `bench` sweeps a folder of them.

use mtran::Scenario;
use mtran::generate::{Family, Rejection, check_problem, generate, to_ron};
use std::process::Command;

fn with_obstacles(obstacles: &str, goal: &str) -> Scenario {
    let text = format!(
        "Scenario(name: \"t\", robot: Builtin(\"nine_module\"), bounds: (min: (-6, -12), max: (24, 12)),
         start: (0, 0, 0), goal: (pose: {goal}, position_tolerance: 1.5, heading_tolerance_deg: 30),
         obstacles: [{obstacles}], inputs: Builtin(\"table1_evolved\"))"
    );
    Scenario::from_ron(&text, "t.ron").unwrap()
}

#[test]
fn every_family_draws_problems_that_pass_its_checks_each_from_its_seed_and_index_alone() {
    for family in Family::ALL {
        let set = generate(family, 3, 11).unwrap();
        assert_eq!(set.scenarios.len(), 3, "{family:?}");
        for s in &set.scenarios {
            assert_eq!(check_problem(s).unwrap(), None, "{}", s.name);
            assert!(!s.obstacles.is_empty(), "{}", s.name);
            let (x, y, _) = s.goal.pose;
            assert!((12.0..=20.0).contains(&x) && (-6.0..=6.0).contains(&y), "{}", s.name);
        }
        // Problem 1 is the same whether 2 or 3 are drawn, and the same seed draws the same.
        let two = generate(family, 2, 11).unwrap();
        assert_eq!(two.scenarios[1], set.scenarios[1], "{family:?}");
        let other = generate(family, 2, 12).unwrap();
        assert_ne!(other.scenarios[0].obstacles, set.scenarios[0].obstacles, "{family:?}: another seed");
        // What is written reads back as the problem checked.
        let s = &set.scenarios[0];
        assert_eq!(&Scenario::from_ron(&to_ron(s, family, 11), "x.ron").unwrap(), s);
    }
    assert!(Family::from_name("nope").unwrap_err().contains("walls, boxes"));
}

#[test]
fn a_blocked_start_a_goal_nothing_fits_in_and_a_field_without_a_way_are_rejected_for_what_they_are() {
    let goal = "(18, 0, 0)";
    let wall = |x: f64, y: f64, sy: f64| format!("(center: ({x}, {y}, 1.5), size: (1, {sy}, 3), yaw_deg: 0)");
    assert_eq!(check_problem(&with_obstacles(&wall(1.0, 0.0, 2.0), goal)).unwrap(), Some(Rejection::StartBlocked));
    let boxed = "(center: (18, 0, 1.5), size: (5, 5, 3), yaw_deg: 0)";
    assert_eq!(check_problem(&with_obstacles(boxed, goal)).unwrap(), Some(Rejection::GoalBlocked));
    // A wall across the whole field; with a gap 6 u wide there is a way.
    assert_eq!(check_problem(&with_obstacles(&wall(9.0, 0.0, 24.0), goal)).unwrap(), Some(Rejection::NoRoute));
    let gap = format!("{}, {}", wall(9.0, -7.5, 9.0), wall(9.0, 7.5, 9.0));
    assert_eq!(check_problem(&with_obstacles(&gap, goal)).unwrap(), None);
    // A wall 6 u thick with a corridor 4 u wide through it, into a room 4 u deep closed by
    // a second wall across the field: a pose facing along the room holds the robot, and its
    // narrowest stance's disc has a way there, but the robot (8 u long) cannot turn to it.
    let block =
        |x: f64, y: f64, sx: f64, sy: f64| format!("(center: ({x}, {y}, 1.5), size: ({sx}, {sy}, 3), yaw_deg: 0)");
    let pocket =
        format!("{}, {}, {}", block(9.0, 7.0, 6.0, 10.0), block(9.0, -7.0, 6.0, 10.0), block(16.5, 0.0, 1.0, 24.0));
    let along = "(14, 0, 90)";
    assert_eq!(check_problem(&with_obstacles(&pocket, along)).unwrap(), Some(Rejection::NoPoseRoute));
    // Under a bar 1.72 u up (the lowest crawl passes) there is a way; a bar 1 u up blocks.
    let bar = |z: f64| format!("(center: (9, 0, {z}), size: (2, 24, 1), yaw_deg: 0)");
    assert_eq!(check_problem(&with_obstacles(&bar(2.24), goal)).unwrap(), None);
    assert_eq!(check_problem(&with_obstacles(&bar(1.5), goal)).unwrap(), Some(Rejection::NoRoute));
}

#[test]
fn the_generate_command_writes_a_folder_that_bench_sweeps_and_refuses_bad_arguments() {
    let dir = std::env::temp_dir().join(format!("mtran-generate-{}", std::process::id()));
    let run = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_generate")).args(args).output().unwrap();
        (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned())
    };
    let set = dir.join("set");
    let (code, err) = run(&["--family", "gap", "--count", "2", "--seed", "5", "--out", set.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("2 gap problems written"), "{err}");
    let files: Vec<_> = std::fs::read_dir(&set).unwrap().collect();
    assert_eq!(files.len(), 2);
    for bad in [
        vec!["--family", "nope", "--count", "1", "--seed", "1", "--out", "x"],
        vec!["--family", "gap", "--count", "0", "--seed", "1", "--out", "x"],
        vec!["--family", "gap", "--seed", "1", "--out", "x"],
    ] {
        let (code, err) = run(&bad);
        assert_eq!(code, Some(2), "{bad:?}: {err}");
        assert!(err.contains("error"), "{err}");
    }
    // A sweep naming the folder runs every problem in it.
    let sweep = dir.join("sweep.ron");
    std::fs::write(
        &sweep,
        "(name: \"g\", scenarios: [\"set\"], planners: [(name: \"model\")], seeds: (first: 1, count: 1), max_iterations: Some(1))",
    )
    .unwrap();
    let spec = mtran::bench::BenchSpec::load(&sweep).unwrap();
    assert_eq!(spec.scenarios.len(), 2);
    assert!(spec.scenarios.iter().all(|s| s.starts_with("set") && s.extension().unwrap() == "ron"));
    let _ = std::fs::remove_dir_all(&dir);
}
