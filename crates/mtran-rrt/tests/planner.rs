//! The planner on a unicycle among discs: success rate, replayed paths, reproducibility,
//! termination.

use crate::unicycle::*;
use mtran_rrt::*;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// At least 95% of 50 seeds reach the goal within 3000 iterations, and every path replays
/// from the start into the goal region without touching a disc.
#[test]
fn reaches_the_goal_in_95_percent_of_seeds_and_paths_replay() {
    let inputs = inputs();
    let mut solved = 0;
    for seed in 0..50 {
        let (sol, data) = plan(seed, 1, &Termination::iterations(3000));
        if sol.status != PlannerStatus::Exact {
            continue;
        }
        solved += 1;
        // Replay the inputs from the start.
        let mut x = [0.0, 0.0, 0.0];
        for &v in &sol.path[1..] {
            let o = propagate(&x, &inputs[data.vertices[v].input.unwrap()], 1.0);
            assert!(o.valid, "seed {seed}: replayed step touches an obstacle");
            assert_eq!(o.state, data.vertices[v].state, "seed {seed}: replay differs");
            x = o.state;
        }
        assert!(goal().contains(x[0], x[1], x[2]), "seed {seed}: replay ends outside the goal");
    }
    println!("solved {solved}/50");
    assert!(solved >= 48, "solved {solved} of 50");
}

/// The same seed gives the identical tree for 1, 2 and 8 threads.
#[test]
fn same_tree_for_any_thread_count() {
    let term = Termination::iterations(400);
    let (s1, d1) = plan(7, 1, &term);
    for t in [2, 8] {
        let (s, d) = plan(7, t, &term);
        assert_eq!(d, d1, "{t} threads");
        assert_eq!(s.path, s1.path);
        assert_eq!(s.status, s1.status);
    }
    let (_, other) = plan(8, 1, &term);
    assert_ne!(other, d1, "another seed gives another tree");
}

#[test]
fn iteration_limit_stops_with_the_best_approximate_solution() {
    let (sol, data) = plan(3, 1, &Termination::iterations(5));
    assert_eq!(sol.stop, Some(Stop::Iterations));
    assert_eq!(sol.iterations, 5);
    match sol.status {
        PlannerStatus::Approximate { distance } => {
            // The path ends at the vertex nearest the goal.
            let key = |s: &State| BOUNDS.key_of(s[0], s[1], s[2]);
            let gk = BOUNDS.key_of(12.0, 0.0, 0.0);
            let best = data.vertices.iter().map(|v| dist2(&key(&v.state), &gk).sqrt()).fold(f64::INFINITY, f64::min);
            assert!((distance - best).abs() < 1e-12);
            let end = &data.vertices[*sol.path.last().unwrap()].state;
            assert!((dist2(&key(end), &gk).sqrt() - best).abs() < 1e-12);
        }
        s => panic!("{s:?}"),
    }
}

#[test]
fn time_limit_stops() {
    // A propagator slow enough that the time limit comes first.
    let slow = |s: &State, u: &Input, dt: f64| {
        std::thread::sleep(Duration::from_millis(2));
        propagate(s, u, dt)
    };
    let pose = |s: &State| (s[0], s[1], s[2]);
    let space = Se2Space::new(BOUNDS, pose);
    let goal = Se2Goal::new(goal(), &BOUNDS, pose);
    let inputs = inputs();
    let settings = PlannerSettings {
        dt: 1.0,
        termination: mtran_rrt::settings::Limits { seed: 1, threads: 1, ..PlannerSettings::paper().termination },
        rrt: mtran_rrt::settings::RrtSettings { candidates: 2, goal_bias: 0.0, ..PlannerSettings::paper().rrt },
        ..PlannerSettings::paper()
    };
    let rrt = Rrt::new(&space, &inputs, &slow, &goal).settings(settings);
    let (sol, data) =
        rrt.solve([0.0, 0.0, 0.0], &Termination::time(Duration::from_millis(100)).or_iterations(1_000_000));
    assert_eq!(sol.stop, Some(Stop::Time));
    assert!(sol.iterations > 2 && sol.iterations < 1000);
    assert!(matches!(sol.status, PlannerStatus::Approximate { .. }));
    assert!(data.vertices.len() > 1);
}

#[test]
fn cancel_flag_stops() {
    let flag = Arc::new(AtomicBool::new(false));
    let f2 = flag.clone();
    let cancelling = move |s: &State, u: &Input, dt: f64| {
        f2.store(true, Ordering::Relaxed);
        propagate(s, u, dt)
    };
    let pose = |s: &State| (s[0], s[1], s[2]);
    let space = Se2Space::new(BOUNDS, pose);
    let goal = Se2Goal::new(goal(), &BOUNDS, pose);
    let inputs = inputs();
    let settings = PlannerSettings {
        termination: mtran_rrt::settings::Limits { seed: 2, threads: 1, ..PlannerSettings::paper().termination },
        ..PlannerSettings::paper()
    };
    let rrt = Rrt::new(&space, &inputs, &cancelling, &goal).settings(settings);
    let (sol, _) = rrt.solve([0.0, 0.0, 0.0], &Termination::iterations(1000).or_cancel(flag));
    assert_eq!(sol.stop, Some(Stop::Cancelled));
    assert_eq!(sol.iterations, 1);
}

#[test]
fn invalid_start_and_goal_are_reported() {
    let pose = |s: &State| (s[0], s[1], s[2]);
    let space = Se2Space::new(BOUNDS, pose);
    let inputs = inputs();
    let validity = |s: &State| !hits(s);
    let outside = Se2Goal::new(PoseGoal { position: [40.0, 0.0], ..goal() }, &BOUNDS, pose);
    let mut rrt =
        Rrt::new(&space, &inputs, &propagate, &outside).validity(&validity).settings(PlannerSettings::paper());
    assert_eq!(rrt.solve([0.0, 0.0, 0.0], &Termination::iterations(10)).0.status, PlannerStatus::InvalidGoal);
    let inside = Se2Goal::new(goal(), &BOUNDS, pose);
    rrt.goal = &inside;
    assert_eq!(rrt.solve([5.0, 0.0, 0.0], &Termination::iterations(10)).0.status, PlannerStatus::InvalidStart);
}

/// `max_nodes` stops planning cleanly: the tree holds exactly that many vertices (a batch is
/// cut where the limit falls), the path leads to the best of them, and a limit of one (the
/// start) runs no iteration.
#[test]
fn the_node_limit_stops_planning_with_that_many_vertices() {
    let pose = |s: &State| (s[0], s[1], s[2]);
    let space = Se2Space::new(BOUNDS, pose);
    let goal = Se2Goal::new(goal(), &BOUNDS, pose);
    let inputs = inputs();
    for max_nodes in [1, 7, 50] {
        let settings = PlannerSettings {
            dt: 1.0,
            termination: mtran_rrt::settings::Limits {
                seed: 5,
                threads: 1,
                max_nodes,
                ..PlannerSettings::default().termination
            },
            rrt: mtran_rrt::settings::RrtSettings { candidates: 4, ..PlannerSettings::default().rrt },
            ..Default::default()
        };
        let rrt = Rrt::new(&space, &inputs, &propagate, &goal).settings(settings);
        let (sol, data) = rrt.solve([0.0, 0.0, 0.0], &Termination::iterations(100_000));
        assert_eq!(sol.stop, Some(Stop::Nodes), "max_nodes {max_nodes}");
        assert_eq!(data.vertices.len(), max_nodes);
        assert_eq!(sol.iterations == 0, max_nodes == 1);
        let end = *sol.path.last().unwrap();
        assert!(end < max_nodes && data.path_to(end) == sol.path);
    }
}
